//! Putting a node together: mapping + DBC + FMU + parameters, checked before the bus is touched.

use std::path::Path;

use crate::busload::{Bitrates, BusLoad};
use crate::dbc::{Database, Layout, MessageDef};
use crate::fmu::Fmu;
use crate::mapping::{Mapping, Resolved};

/// A node ready to run: the FMU instantiated with its start values, the mapping resolved.
pub struct Prepared {
    pub fmu: Fmu,
    pub resolved: Resolved,
    /// Control period, s.
    pub period: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// A bus-load warning (above 50 %), if any.
    pub warning: Option<String>,
}

/// The control period of a layout: the shortest DBC cycle time of the messages `node` sends
/// (all messages when `node` is `None`, or when it sends none of the layout: the CANopen master,
/// whose frames are the PDOs).
pub fn layout_period(db: &Database, layout: Layout, node: Option<&str>) -> Result<f64, String> {
    let msgs: Vec<&MessageDef> = db.layout(layout).into_iter().map(|m| &db.messages[m]).collect();
    let own: Vec<&MessageDef> = msgs.iter().copied().filter(|m| node.is_none_or(|n| m.transmitter == n)).collect();
    (if own.is_empty() { msgs } else { own })
        .into_iter()
        .filter_map(|m| m.cycle_time)
        .reduce(f64::min)
        .ok_or_else(|| "the DBC gives no GenMsgCycleTime: pass --period".to_string())
}

/// The frames of one period for the bus-load budget, each with its share of the periods: the
/// layout's DBC messages (every period) and, with CANopen drives (their node IDs), the drives'
/// PDOs, SYNC and heartbeats.
pub fn budget(db: &Database, layout: Layout, drives: Option<&[u8]>, period: f64) -> Vec<(MessageDef, f64)> {
    let mut msgs: Vec<(MessageDef, f64)> =
        db.layout(layout).into_iter().map(|m| (db.messages[m].clone(), 1.0)).collect();
    if let Some(ids) = drives {
        msgs.extend(crate::canopen::port::period_frames(ids, period));
    }
    msgs
}

/// The node IDs of a mapping's CANopen drives.
pub fn drive_ids(mapping: &Mapping) -> Option<Vec<u8>> {
    mapping.drives.as_ref().map(|d| (0..d.joints.len()).map(|i| d.first_node_id + i as u8).collect())
}

/// Load the FMU, resolve the mapping and set the start values (mapping `[parameters]`, then
/// `sets` as NAME=VALUE, then the period parameter). Refuses a layout whose worst-case bus load is
/// above 100 %.
#[allow(clippy::too_many_arguments)]
pub fn prepare(
    db: &Database,
    mapping: &Mapping,
    fmu_path: &Path,
    instance: &str,
    sets: &[String],
    period: Option<f64>,
    duration: Option<f64>,
    rates: Bitrates,
    fmu_logging: bool,
) -> Result<Prepared, String> {
    let period = match period {
        Some(p) => p,
        None => layout_period(db, mapping.layout, Some(&mapping.node))?,
    };
    if !(period.is_finite() && period > 0.0) {
        return Err(format!("the period must be a positive number of seconds, got {period}"));
    }
    let owned = budget(db, mapping.layout, drive_ids(mapping).as_deref(), period);
    let msgs: Vec<(&MessageDef, f64)> = owned.iter().map(|(m, s)| (m, *s)).collect();
    let warning = BusLoad::of_shares(&msgs, period, rates).verdict().map_err(|e| format!("refusing to start: {e}"))?;
    let fmu = Fmu::load(fmu_path, instance, fmu_logging)?;
    let resolved = Resolved::new(mapping, db, &|name, dir| fmu.variable(name, dir))?;
    for (name, value) in &mapping.parameters {
        fmu.set_start(name, value).map_err(|e| format!("{}: [parameters]: {e}", mapping.source))?;
    }
    let mut given = Vec::new();
    for item in sets {
        let (name, value) = item.split_once('=').ok_or_else(|| format!("--set '{item}': expected NAME=VALUE"))?;
        fmu.set_start(name.trim(), value)?;
        given.push((name.trim().to_owned(), value.trim().to_owned()));
    }
    if let Some(p) = &mapping.period_parameter {
        if let Some((_, v)) = given.iter().find(|(n, _)| n == p)
            && v.parse::<f64>().ok() != Some(period)
        {
            return Err(format!(
                "--set {p}={v} contradicts the bridge period {period} s (the mapping ties {p} to the period)"
            ));
        }
        fmu.set_start(p, &format!("{period:?}"))?;
    }
    let duration = match duration {
        Some(d) if d.is_finite() && d > 0.0 => d,
        Some(d) => return Err(format!("the duration must be a positive number of seconds, got {d}")),
        None => fmu.default_stop_time().ok_or("the FMU gives no default stop time: pass --duration")?,
    };
    Ok(Prepared { fmu, resolved, period, duration, warning })
}
