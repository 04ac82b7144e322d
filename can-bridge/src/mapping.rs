//! The mapping file: which DBC signal feeds which FMU input, which FMU output fills which signal.
//!
//! ```toml
//! node = "Controller"            # the DBC node this bridge plays (it sends that node's messages)
//! layout = "classic"             # classic | fd: which messages of the DBC are used
//! role = "controller"            # plain | controller | robot: the protocol behaviour (protocol.rs, role/)
//! period_parameter = "control.period"   # optional: FMU parameter set to the bridge's period (s)
//!
//! [parameters]                   # optional FMU start values
//! "control.mode" = 3
//!
//! [[rx]]                         # DBC signal -> FMU input
//! signal = "leg{i}_{joint}_angle"            # bare signal name, or Message.signal
//! variable = "leg[{i}].{joint}.angle"
//! foreach = { i = [1, 2, 3, 4, 5, 6], joint = ["rotating", "thigh", "shank"] }
//!
//! [[tx]]                         # FMU output -> DBC signal
//! signal = "leg{i}_{joint}_current"
//! variable = "leg[{i}].{joint}.current"
//! foreach = { i = [1, 2, 3, 4, 5, 6], joint = ["rotating", "thigh", "shank"] }
//!
//! [driver]                       # role = "robot" only: the motor-driver behaviour
//! current_limit = 10.0           # A, |command| above it is limited (and reported)
//! watchdog_periods = 2           # periods without a valid command set -> zero current + fault
//! ```
//!
//! With CANopen drives (`layout = "canopen"`, `--drives canopen`), a `[drives]` table names
//! the drives; the DBC then carries only the sensor messages of that layout:
//!
//! ```toml
//! [drives]                       # one CiA 402 drive per expansion, node IDs counting up
//! first_node_id = 1
//! current = "leg[{i}].{joint}.current"   # robot: FMU input (target torque 0x6071); controller: output
//! angle = "leg[{i}].{joint}.angle"       # robot: FMU output (position actual 0x6064); controller: input
//! rate = "leg[{i}].{joint}.rate"         # robot only, optional: FMU output (velocity actual 0x606C)
//! foreach = { i = [1, 2, 3, 4, 5, 6], joint = ["rotating", "thigh", "shank"] }
//! kt = 1.0                       # optional: the motors' torque constant (N m/A, 0x6076), default 1
//! ```
//!
//! `foreach` expands an entry over the cartesian product of its lists, replacing `{key}`.
//! Everything is checked at start-up against the DBC and the FMU's model description: unknown
//! signals or variables, a signal of the wrong direction, a variable of the wrong causality, a
//! signal or input mapped twice, and a transmitted signal nobody fills are errors naming them.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::Path;

use serde::Deserialize;

use crate::dbc::{Database, Layout};
use crate::protocol::RoleKind;

/// The mappings shipped for the two hexapod roles.
pub const CONTROLLER_MAPPING: &str = include_str!("../mappings/controller.toml");
pub const ROBOT_MAPPING: &str = include_str!("../mappings/robot.toml");
pub const CONTROLLER_FD_MAPPING: &str = include_str!("../mappings/controller-fd.toml");
pub const ROBOT_FD_MAPPING: &str = include_str!("../mappings/robot-fd.toml");
pub const CONTROLLER_CANOPEN_MAPPING: &str = include_str!("../mappings/controller-canopen.toml");
pub const ROBOT_CANOPEN_MAPPING: &str = include_str!("../mappings/robot-canopen.toml");

/// Motor-driver settings (role robot).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct DriverConfig {
    /// A, commands are limited to ±current_limit.
    pub current_limit: f64,
    /// Consecutive periods without a valid command set after which the drivers force zero
    /// current and latch the watchdog fault.
    pub watchdog_periods: u32,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct EntryFile {
    signal: String,
    variable: String,
    #[serde(default)]
    foreach: BTreeMap<String, Vec<toml::Value>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct DrivesFile {
    first_node_id: u8,
    current: String,
    angle: String,
    rate: Option<String>,
    #[serde(default)]
    foreach: BTreeMap<String, Vec<toml::Value>>,
    kt: Option<f64>,
}

/// The CANopen drives of a mapping, expanded.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivesSpec {
    pub first_node_id: u8,
    /// N m/A.
    pub kt: f64,
    /// Per drive: the variables of its current, angle and rate.
    pub joints: Vec<(String, String, Option<String>)>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct MappingFile {
    node: String,
    #[serde(default = "default_layout")]
    layout: Layout,
    #[serde(default = "default_role")]
    role: RoleKind,
    period_parameter: Option<String>,
    #[serde(default)]
    parameters: BTreeMap<String, toml::Value>,
    #[serde(default)]
    rx: Vec<EntryFile>,
    #[serde(default)]
    tx: Vec<EntryFile>,
    driver: Option<DriverConfig>,
    drives: Option<DrivesFile>,
}

fn default_layout() -> Layout {
    Layout::Classic
}

fn default_role() -> RoleKind {
    RoleKind::Plain
}

/// A parsed mapping (templates expanded), not yet checked against a DBC or FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Mapping {
    pub source: String,
    pub node: String,
    pub layout: Layout,
    pub role: RoleKind,
    pub period_parameter: Option<String>,
    /// FMU start values as text (as a user would write them on the command line).
    pub parameters: Vec<(String, String)>,
    /// (signal, variable)
    pub rx: Vec<(String, String)>,
    pub tx: Vec<(String, String)>,
    pub driver: Option<DriverConfig>,
    pub drives: Option<DrivesSpec>,
}

fn value_text(v: &toml::Value) -> Result<String, String> {
    Ok(match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => format!("{f:?}"),
        toml::Value::Boolean(b) => b.to_string(),
        other => return Err(format!("{other} is not a string, number or boolean")),
    })
}

/// Expand templates over the cartesian product of `foreach`'s lists, replacing `{key}`: one
/// row of expanded texts per combination, the first key varying slowest (as written). The one
/// expansion of the mapping format.
fn expand_templates(
    templates: &[&str],
    foreach: &BTreeMap<String, Vec<toml::Value>>,
    what: &str,
    source: &str,
) -> Result<Vec<Vec<String>>, String> {
    let keys: Vec<&String> = foreach.keys().collect();
    let lists: Vec<Vec<String>> = foreach
        .values()
        .map(|l| l.iter().map(value_text).collect::<Result<Vec<_>, _>>())
        .collect::<Result<_, _>>()
        .map_err(|m| format!("{source}: [[{what}]] foreach: {m}"))?;
    if lists.iter().any(Vec::is_empty) {
        return Err(format!("{source}: [[{what}]] {}: a foreach list is empty", templates[0]));
    }
    let total: usize = lists.iter().map(Vec::len).product();
    let mut out = Vec::with_capacity(total);
    for n in 0..total {
        let mut rest = n;
        let mut row: Vec<String> = templates.iter().map(|t| t.to_string()).collect();
        for (k, list) in keys.iter().zip(&lists).rev() {
            let v = &list[rest % list.len()];
            rest /= list.len();
            for text in &mut row {
                *text = text.replace(&format!("{{{k}}}"), v);
            }
        }
        if let Some(text) = row.iter().find(|t| t.contains('{') || t.contains('}')) {
            return Err(format!("{source}: [[{what}]] '{text}': a {{placeholder}} has no foreach list"));
        }
        out.push(row);
    }
    Ok(out)
}

fn expand(entries: &[EntryFile], what: &str, source: &str) -> Result<Vec<(String, String)>, String> {
    let mut out = Vec::new();
    for e in entries {
        for row in expand_templates(&[&e.signal, &e.variable], &e.foreach, what, source)? {
            let [sig, var]: [String; 2] = row.try_into().expect("two templates");
            out.push((sig, var));
        }
    }
    Ok(out)
}

fn expand_drives(d: &DrivesFile, source: &str) -> Result<DrivesSpec, String> {
    let mut templates = vec![d.current.as_str(), d.angle.as_str()];
    templates.extend(d.rate.as_deref());
    let joints: Vec<(String, String, Option<String>)> = expand_templates(&templates, &d.foreach, "drives", source)?
        .into_iter()
        .map(|mut row| {
            let rate = (row.len() == 3).then(|| row.pop().unwrap_or_default());
            let angle = row.pop().unwrap_or_default();
            let current = row.pop().unwrap_or_default();
            (current, angle, rate)
        })
        .collect();
    let last = usize::from(d.first_node_id) + joints.len() - 1;
    if d.first_node_id == 0 || last > 127 {
        return Err(format!("{source}: [drives]: node IDs {}..={last} are not all within 1..=127", d.first_node_id));
    }
    let kt = d.kt.unwrap_or(1.0);
    if !(kt.is_finite() && kt > 0.0 && kt <= 100.0) {
        return Err(format!("{source}: [drives] kt = {kt}: the torque constant must be in (0, 100] N m/A"));
    }
    Ok(DrivesSpec { first_node_id: d.first_node_id, kt, joints })
}

impl Mapping {
    pub fn parse(text: &str, source: &str) -> Result<Mapping, String> {
        let f: MappingFile = toml::from_str(text).map_err(|e| format!("{source}: {e}"))?;
        let parameters = f
            .parameters
            .iter()
            .map(|(k, v)| value_text(v).map(|t| (k.clone(), t)).map_err(|m| format!("{source}: parameter {k}: {m}")))
            .collect::<Result<_, _>>()?;
        if f.role == RoleKind::Robot && f.driver.is_none() {
            return Err(format!("{source}: role \"robot\" needs a [driver] table (current_limit, watchdog_periods)"));
        }
        if f.role != RoleKind::Robot && f.driver.is_some() {
            return Err(format!("{source}: [driver] is only for role \"robot\""));
        }
        match (&f.drives, f.layout == Layout::CanOpen) {
            (Some(_), false) => {
                return Err(format!("{source}: [drives] (CANopen drives) needs layout = \"canopen\""));
            }
            (None, true) if f.role != RoleKind::Plain => {
                return Err(format!("{source}: layout \"canopen\" needs a [drives] table (the CANopen drives)"));
            }
            (Some(_), true) if f.role == RoleKind::Plain => {
                return Err(format!("{source}: [drives] is for the roles \"robot\" and \"controller\""));
            }
            (Some(d), true) if f.role == RoleKind::Controller && d.rate.is_some() => {
                return Err(format!("{source}: [drives] rate is the robot's (velocity actual), not the controller's"));
            }
            _ => {}
        }
        if let Some(d) = f.driver
            && !(d.current_limit.is_finite() && d.current_limit > 0.0 && d.watchdog_periods >= 1)
        {
            return Err(format!("{source}: [driver] needs current_limit > 0 A and watchdog_periods >= 1"));
        }
        Ok(Mapping {
            source: source.to_owned(),
            node: f.node,
            layout: f.layout,
            role: f.role,
            period_parameter: f.period_parameter,
            parameters,
            rx: expand(&f.rx, "rx", source)?,
            tx: expand(&f.tx, "tx", source)?,
            driver: f.driver,
            drives: f.drives.as_ref().map(|d| expand_drives(d, source)).transpose()?,
        })
    }

    pub fn load(path: &Path) -> Result<Mapping, String> {
        let text =
            std::fs::read_to_string(path).map_err(|e| format!("cannot read mapping file {}: {e}", path.display()))?;
        Mapping::parse(&text, &path.display().to_string())
    }
}

/// A variable of the FMU, as the mapping needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub kind: VarKind,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarKind {
    Real,
    Integer,
    Boolean,
}

/// Direction a variable must have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Input,
    Output,
}

/// One signal <-> variable link.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    pub message: usize,
    pub signal: usize,
    pub variable: Variable,
}

/// One CANopen drive of a resolved mapping: its node ID and FMU variables.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveLink {
    pub node_id: u8,
    pub current: Variable,
    pub angle: Variable,
    pub rate: Option<Variable>,
}

/// The CANopen drives of a resolved mapping.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedDrives {
    pub kt: f64,
    pub links: Vec<DriveLink>,
}

/// A mapping checked against a DBC and an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    pub node: String,
    pub role: RoleKind,
    /// Messages of the layout sent by other nodes (this node's receive set), in DBC order.
    pub rx_messages: Vec<usize>,
    /// Messages of the layout this node sends, in DBC order.
    pub tx_messages: Vec<usize>,
    pub rx: Vec<Link>,
    pub tx: Vec<Link>,
    /// Role signals ([`crate::protocol`]): name -> (message, signal), for the ones present in the
    /// layout.
    pub role_tx: HashMap<&'static str, (usize, usize)>,
    pub role_rx: HashMap<&'static str, (usize, usize)>,
    /// `--drives canopen`: the drives (their frames are the PDOs, not DBC messages).
    pub drives: Option<ResolvedDrives>,
}

impl Resolved {
    /// The FMU inputs the CANopen side feeds, in its order: the robot's currents, the
    /// controller's angles ([`crate::canopen::port`]).
    pub fn port_inputs(&self) -> Vec<Variable> {
        let Some(d) = &self.drives else { return Vec::new() };
        match self.role {
            RoleKind::Robot => d.links.iter().map(|l| l.current.clone()).collect(),
            _ => d.links.iter().map(|l| l.angle.clone()).collect(),
        }
    }

    /// The FMU outputs the CANopen side reads, in its order: the robot's angle and rate of each
    /// drive, the controller's currents.
    pub fn port_outputs(&self) -> Vec<Variable> {
        let Some(d) = &self.drives else { return Vec::new() };
        match self.role {
            RoleKind::Robot => {
                d.links.iter().flat_map(|l| std::iter::once(l.angle.clone()).chain(l.rate.clone())).collect()
            }
            _ => d.links.iter().map(|l| l.current.clone()).collect(),
        }
    }

    /// Check `mapping` against the DBC and the FMU's variables (`lookup(name, direction)` returns
    /// the variable or why it does not fit).
    pub fn new(
        mapping: &Mapping,
        db: &Database,
        lookup: &dyn Fn(&str, Direction) -> Result<Variable, String>,
    ) -> Result<Resolved, String> {
        let src = &mapping.source;
        if !db.nodes.contains(&mapping.node) {
            return Err(format!(
                "{src}: node '{}' is not in {} (nodes: {})",
                mapping.node,
                db.source,
                db.nodes.join(", ")
            ));
        }
        let layout = db.layout(mapping.layout);
        let tx_messages: Vec<usize> =
            layout.iter().copied().filter(|&m| db.messages[m].transmitter == mapping.node).collect();
        let rx_messages: Vec<usize> =
            layout.iter().copied().filter(|&m| db.messages[m].transmitter != mapping.node).collect();
        if tx_messages.is_empty() && mapping.drives.is_none() {
            return Err(format!("{src}: node {} sends no message of the {} layout", mapping.node, mapping.layout));
        }
        let mut errors = Vec::new();
        let mut link = |list: &[(String, String)], msgs: &[usize], dir: Direction, what: &str| -> Vec<Link> {
            let mut links = Vec::new();
            let mut seen_sig = HashSet::new();
            let mut seen_var = HashSet::new();
            for (sig, var) in list {
                let found = db.find_signal(msgs, sig).map_err(|e| {
                    let other = if dir == Direction::Input { "sent by this node" } else { "sent by another node" };
                    let elsewhere: Vec<usize> = layout.iter().copied().filter(|m| !msgs.contains(m)).collect();
                    if db.find_signal(&elsewhere, sig).is_ok() {
                        format!("[[{what}]] signal '{sig}' is {other}")
                    } else {
                        format!("[[{what}]] {e}")
                    }
                });
                let variable = lookup(var, dir).map_err(|e| format!("[[{what}]] {e}"));
                match (found, variable) {
                    (Ok((m, s)), Ok(v)) => {
                        if !seen_sig.insert((m, s)) {
                            errors.push(format!("[[{what}]] signal '{sig}' is mapped twice"));
                        }
                        if dir == Direction::Input && !seen_var.insert(v.vr) {
                            errors.push(format!("[[{what}]] input '{var}' is fed twice"));
                        }
                        if db.messages[m].is_e2e(s) {
                            errors.push(format!("[[{what}]] '{sig}' is an E2E signal, the bridge fills it"));
                        }
                        links.push(Link { message: m, signal: s, variable: v });
                    }
                    (a, b) => {
                        errors.extend(a.err());
                        errors.extend(b.err());
                    }
                }
            }
            links
        };
        let rx = link(&mapping.rx, &rx_messages, Direction::Input, "rx");
        let tx = link(&mapping.tx, &tx_messages, Direction::Output, "tx");
        let role = mapping.role;
        let mut role_tx = HashMap::new();
        let canopen = mapping.drives.is_some();
        for sig in role.sends(canopen) {
            match db.find_signal(&tx_messages, sig.name) {
                Ok(ms) => {
                    role_tx.insert(sig.name, ms);
                }
                Err(e) if sig.required => {
                    errors.push(format!("role {role:?} needs signal '{}' in its messages: {e}", sig.name))
                }
                Err(_) => {}
            }
        }
        let mut role_rx = HashMap::new();
        for sig in role.reads(canopen) {
            match db.find_signal(&rx_messages, sig.name) {
                Ok(ms) => {
                    role_rx.insert(sig.name, ms);
                }
                Err(e) if sig.required => errors.push(format!(
                    "role {} needs signal '{}' from the {}: {e}",
                    role.name(),
                    sig.name,
                    role.peer()
                )),
                Err(_) => {}
            }
        }
        // every data signal this node sends must have a source
        for &m in &tx_messages {
            let msg = &db.messages[m];
            for s in msg.data_signals() {
                let fed = tx.iter().any(|l| l.message == m && l.signal == s) || role_tx.values().any(|&v| v == (m, s));
                if !fed {
                    errors.push(format!(
                        "signal {}.{} is sent but nothing fills it (map an FMU output to it)",
                        msg.name, msg.signals[s].name
                    ));
                }
                if role_tx.values().any(|&v| v == (m, s)) && tx.iter().any(|l| l.message == m && l.signal == s) {
                    errors.push(format!(
                        "signal {}.{} is filled by the role and mapped too",
                        msg.name, msg.signals[s].name
                    ));
                }
            }
        }
        let drives = mapping.drives.as_ref().map(|spec| {
            let robot = role == RoleKind::Robot;
            let (cur_dir, angle_dir) =
                if robot { (Direction::Input, Direction::Output) } else { (Direction::Output, Direction::Input) };
            let mut var = |name: &str, dir| lookup(name, dir).map_err(|e| errors.push(format!("[drives] {e}"))).ok();
            let links = spec
                .joints
                .iter()
                .enumerate()
                .filter_map(|(i, (c, a, r))| {
                    let (current, angle) = (var(c, cur_dir), var(a, angle_dir));
                    // a rate template whose variable is not found drops the link (its error is kept)
                    let rate = match r.as_ref().map(|r| var(r, Direction::Output)) {
                        None => None,
                        Some(found) => Some(found?),
                    };
                    Some(DriveLink { node_id: spec.first_node_id + i as u8, current: current?, angle: angle?, rate })
                })
                .collect();
            ResolvedDrives { kt: spec.kt, links }
        });
        if let Some(d) = &drives {
            let mut seen = HashSet::new();
            for l in &d.links {
                let inputs = if role == RoleKind::Robot { vec![&l.current] } else { vec![&l.angle] };
                for v in inputs {
                    if !seen.insert(v.vr) || rx.iter().any(|x| x.variable.vr == v.vr) {
                        errors.push(format!("[drives] input '{}' is fed twice", v.name));
                    }
                }
            }
        }
        if !errors.is_empty() {
            return Err(format!("{src} does not fit {} and the FMU: {}", db.source, errors.join("; ")));
        }
        Ok(Resolved {
            node: mapping.node.clone(),
            role: mapping.role,
            rx_messages,
            tx_messages,
            rx,
            tx,
            role_tx,
            role_rx,
            drives,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lookup(names: &'static [&'static str]) -> impl Fn(&str, Direction) -> Result<Variable, String> {
        move |n: &str, _d| {
            names
                .iter()
                .position(|&x| x == n)
                .map(|i| Variable { name: n.to_owned(), vr: i as u32, kind: VarKind::Real })
                .ok_or_else(|| format!("the FMU has no variable '{n}'"))
        }
    }

    #[test]
    fn foreach_expands_in_order() {
        let m = Mapping::parse(
            "node = \"Controller\"\n[[tx]]\nsignal = \"s{a}{b}\"\nvariable = \"v[{a}].{b}\"\nforeach = { a = [1, 2], b = [\"x\", \"y\"] }\n",
            "t.toml",
        )
        .unwrap();
        let sigs: Vec<&str> = m.tx.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(sigs, ["s1x", "s1y", "s2x", "s2y"]);
        assert_eq!(m.tx[3].1, "v[2].y");
        let err = Mapping::parse("node = \"A\"\n[[rx]]\nsignal = \"s{c}\"\nvariable = \"v\"\n", "t.toml").unwrap_err();
        assert!(err.contains("placeholder"), "{err}");
        let err = Mapping::parse("node = \"A\"\nbogus = 1\n", "t.toml").unwrap_err();
        assert!(err.contains("bogus"), "{err}");
    }

    #[test]
    fn unknown_names_are_reported_all_at_once() {
        let db = Database::hexapod();
        let m = Mapping::parse(
            "node = \"Controller\"\nrole = \"controller\"\n[[rx]]\nsignal = \"pitchh\"\nvariable = \"body.pitch\"\n[[rx]]\nsignal = \"roll\"\nvariable = \"body.rol\"\n[[tx]]\nsignal = \"pitch\"\nvariable = \"body.pitch\"\n",
            "t.toml",
        )
        .unwrap();
        let err = Resolved::new(&m, &db, &lookup(&["body.pitch"])).unwrap_err();
        assert!(err.contains("unknown signal 'pitchh'"), "{err}");
        assert!(err.contains("no variable 'body.rol'"), "{err}");
        assert!(err.contains("signal 'pitch' is sent by another node"), "{err}");
        assert!(err.contains("MotorCmd_L1.leg1_rotating_current is sent but nothing fills it"), "{err}");
    }

    #[test]
    fn drives_tables_are_checked() {
        let drives = |extra: &str| {
            format!(
                "node = \"Robot\"\nrole = \"robot\"\nlayout = \"canopen\"\n[driver]\ncurrent_limit = 10.0\nwatchdog_periods = 2\n\
                 [drives]\nfirst_node_id = 1\ncurrent = \"j{{n}}.current\"\nangle = \"j{{n}}.angle\"\nforeach = {{ n = [1, 2] }}\n{extra}"
            )
        };
        let m = Mapping::parse(&drives(""), "t.toml").unwrap();
        let d = m.drives.unwrap();
        assert_eq!((d.first_node_id, d.kt, d.joints.len()), (1, 1.0, 2));
        assert_eq!(d.joints[1], ("j2.current".into(), "j2.angle".into(), None));
        let err = |text: &str| Mapping::parse(text, "t.toml").unwrap_err();
        assert!(err(&drives("kt = -1.0")).contains("torque constant"));
        assert!(err(&drives("").replace("first_node_id = 1", "first_node_id = 127")).contains("within 1..=127"));
        assert!(err(&drives("").replace("layout = \"canopen\"", "layout = \"classic\"")).contains("needs layout"));
        assert!(err("node = \"Robot\"\nrole = \"robot\"\nlayout = \"canopen\"\n[driver]\ncurrent_limit = 1.0\nwatchdog_periods = 1\n")
            .contains("needs a [drives] table"));
        let ctrl = drives("rate = \"j{n}.rate\"").replace("role = \"robot\"", "role = \"controller\"");
        let ctrl = ctrl.replace("[driver]\ncurrent_limit = 10.0\nwatchdog_periods = 2\n", "");
        assert!(err(&ctrl).contains("rate is the robot's"));
        // resolved (the shipped robot mapping, every name a variable): the port's order
        let db = Database::hexapod();
        let m = Mapping::parse(ROBOT_CANOPEN_MAPPING, "robot-canopen").unwrap();
        let vr = std::cell::Cell::new(0);
        let any = |name: &str, _: Direction| {
            vr.set(vr.get() + 1);
            Ok(Variable { name: name.to_owned(), vr: vr.get(), kind: VarKind::Real })
        };
        let r = Resolved::new(&m, &db, &any).unwrap();
        let names = |v: Vec<Variable>| v.into_iter().map(|v| v.name).collect::<Vec<_>>();
        assert_eq!(names(r.port_inputs())[..2], ["leg[1].rotating.current", "leg[1].thigh.current"]);
        assert_eq!(
            names(r.port_outputs())[..3],
            ["leg[1].rotating.angle", "leg[1].rotating.rate", "leg[1].thigh.angle"]
        );
        assert_eq!(r.drives.as_ref().unwrap().links[17].node_id, 18);
        assert!(r.rx.is_empty() && r.tx.len() == 12);
    }

    #[test]
    fn shipped_mappings_parse() {
        for (text, name) in [
            (CONTROLLER_MAPPING, "controller"),
            (ROBOT_MAPPING, "robot"),
            (CONTROLLER_FD_MAPPING, "controller-fd"),
            (ROBOT_FD_MAPPING, "robot-fd"),
            (CONTROLLER_CANOPEN_MAPPING, "controller-canopen"),
            (ROBOT_CANOPEN_MAPPING, "robot-canopen"),
        ] {
            let m = Mapping::parse(text, name).unwrap();
            let drives = m.drives.as_ref().map_or(0, |d| d.joints.len());
            assert!(m.rx.len() + m.tx.len() + 2 * drives == 48 && drives.is_multiple_of(18), "{name}");
        }
    }
}
