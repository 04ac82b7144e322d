//! `can-bridge`: run an FMU against a CAN bus, compute the bus load, decode live frames.
//! Every failure is one line on stderr and a non-zero exit status.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::{Args, Parser, Subcommand};

use can_bridge::bus;
use can_bridge::busload::{Bitrates, BusLoad};
use can_bridge::dbc::{Database, Layout};
use can_bridge::drive_fault::{FaultStats, OnDriveFault};
use can_bridge::fmu::Fmu;
use can_bridge::launch;
use can_bridge::mapping::{self, Mapping, Resolved};
use can_bridge::node::{Node, RunConfig};
use can_bridge::pacing::{Mode, Start};
use can_bridge::protocol::RoleKind;
use can_bridge::sensor_loss::{self, OnSensorLoss, SensorLoss};
use can_bridge::transport::{Freshness, Inbox, Intake};

#[derive(Parser)]
#[command(
    name = "can-bridge",
    version,
    about = "FMI 2.0 Co-Simulation FMU <-> SocketCAN gateway (hexapod controller and robot stand-in)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run HexapodController.fmu as the DBC node "Controller": sensor frames -> FMU inputs,
    /// FMU currents -> motor-driver command frames, plus the heartbeat.
    Controller(RunArgs),
    /// Stand in for the robot with HexapodPlant.fmu: command frames -> motor drivers (current
    /// limit, enable, watchdog) -> plant; plant outputs -> encoder and sensor frames.
    Robot(RunArgs),
    /// Run any FMU with a mapping file (--mapping is required).
    Gateway(RunArgs),
    /// Worst-case bus load of the layout (bit stuffing included).
    Busload(BusloadArgs),
    /// Print live frames of a bus as physical values through the DBC.
    Decode(DecodeArgs),
    /// Print the frame table of the DBC (markdown).
    Frames(FramesArgs),
    /// Print a mapping expanded (`foreach`) and resolved against the DBC: every signal <->
    /// variable link with the signal's message, scaling and range, and the driver settings.
    /// With --fmu the variables are checked against the FMU too. The one expansion of the
    /// mapping format: other tools (hexapod_cosim's bus quantisation) read this output.
    Mapping(MappingArgs),
    /// Write the EDS (CiA 306) of one motor driver as a CiA 402 drive, generated from the one
    /// object dictionary (can-bridge/src/canopen/od.rs); the shipped copy is can-bridge/eds/.
    Eds(EdsArgs),
}

/// How the controller talks to the motor drivers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum DrivesProtocol {
    /// The DBC protocol: heartbeat, motor command and driver status frames (E2E protected).
    Dbc,
    /// CANopen CiA 402 drives: NMT, SYNC, PDOs, SDO, EMCY (can-bridge/eds/HexapodDrive.eds);
    /// the other sensors on the DBC's CO_ messages.
    Canopen,
}

#[derive(Args)]
struct EdsArgs {
    /// The motor's torque constant K_t, N m/A (the rated torque 0x6076 is K_t x 10 A).
    #[arg(long, default_value_t = 1.0)]
    kt: f64,
    /// The driver's current limit, A (the max torque 0x6072; at most the rated 10 A).
    #[arg(long, default_value_t = 10.0)]
    current_limit: f64,
    /// Write to this file instead of standard output.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args)]
struct RunArgs {
    /// The FMU to run (FMI 2.0 Co-Simulation).
    #[arg(long)]
    fmu: PathBuf,
    /// The bus: a SocketCAN interface (vcan0, can0), or python-can's UDP multicast bus
    /// `udp_multicast[:GROUP[:PORT]]` (default 239.74.163.2:43113) on hosts without SocketCAN.
    #[arg(long)]
    bus: String,
    /// Mapping file (TOML); default: the shipped mapping of the role (FD with --fd).
    #[arg(long)]
    mapping: Option<PathBuf>,
    /// DBC file; default: the shipped hexapod.dbc.
    #[arg(long)]
    dbc: Option<PathBuf>,
    /// lockstep: step when the whole set of the cycle has arrived (deterministic, as fast as
    /// possible); realtime: paced by the wall clock.
    #[arg(long, value_enum, default_value = "realtime")]
    mode: Mode,
    /// Control period, s (default: the DBC cycle time of the node's messages).
    #[arg(long)]
    period: Option<f64>,
    /// Simulated time, s (default: the FMU's DefaultExperiment stop time).
    #[arg(long)]
    duration: Option<f64>,
    /// Write a CSV log of every cycle (time, inputs, outputs, recorded variables).
    #[arg(long)]
    log: Option<PathBuf>,
    /// Write the run summary (frame counts, drops, timing) as JSON.
    #[arg(long)]
    summary: Option<PathBuf>,
    /// Set an FMU parameter: NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Also log this FMU variable ("*" = every output; repeatable).
    #[arg(long)]
    record: Vec<String>,
    /// Use the CAN FD layout (default mapping and bus-load check).
    #[arg(long)]
    fd: bool,
    /// The motor drivers' protocol (selects the shipped mapping; a --mapping must agree).
    #[arg(long, value_enum, default_value = "dbc")]
    drives: DrivesProtocol,
    /// Nominal bit rate of the bus, bit/s (for the bus-load check).
    #[arg(long, default_value_t = 1_000_000.0)]
    bitrate: f64,
    /// CAN FD data bit rate, bit/s.
    #[arg(long, default_value_t = 5_000_000.0)]
    data_bitrate: f64,
    /// Longest wait for the other node, s: in lockstep for each cycle's frames; in real time
    /// for the start (the controller waits for the robot's first whole set of frames, and for
    /// CANopen drives to boot and take their configuration).
    #[arg(long, default_value_t = 10.0)]
    timeout: f64,
    /// Pass the FMU's log messages (loggingOn).
    #[arg(long)]
    fmu_logging: bool,
    /// Controller: what to do when a drive reports a fault mid-run (its watchdog tripped):
    /// stop the run with a non-zero exit (default), reset (acknowledge it and enable the drive
    /// again), or continue (the drive stays at zero current).
    #[arg(long, value_enum)]
    on_drive_fault: Option<OnDriveFault>,
    /// Controller, real time: what to do when the robot's sensor frames stop coming for
    /// --sensor-timeout periods: stop the run with a non-zero exit (default), or continue on
    /// the held values (counted, warned of at the end).
    #[arg(long, value_enum)]
    on_sensor_loss: Option<OnSensorLoss>,
    /// Controller, real time: consecutive periods on held sensor values that count as a lost
    /// robot (default 2, the shipped drivers' watchdog).
    #[arg(long)]
    sensor_timeout: Option<u64>,
    /// Real time: start the clock once the peer's first whole set of frames has come (peer:
    /// the controller's default, it waits for its robot at most --timeout) or at once (now: the
    /// robot's and the gateway's default).
    #[arg(long, value_enum)]
    start: Option<Start>,
    /// Robot, real time: end the run when the controller's run ends (its last set: DBC, the
    /// heartbeat's run_ends; CANopen, the NMT stop of every drive), cleanly, exit 0;
    /// --duration still bounds it.
    #[arg(long)]
    end_with_controller: bool,
}

#[derive(Args)]
struct BusloadArgs {
    #[arg(long, default_value_t = 1_000_000.0)]
    bitrate: f64,
    /// CAN FD data bit rate, bit/s.
    #[arg(long, default_value_t = 5_000_000.0)]
    data_bitrate: f64,
    /// Control period, s (default: the DBC cycle time).
    #[arg(long)]
    period: Option<f64>,
    /// The CAN FD layout.
    #[arg(long)]
    fd: bool,
    /// The drivers' protocol: with canopen, the CO_ messages and the drives' PDOs, SYNC and
    /// heartbeats (node IDs of the shipped mapping).
    #[arg(long, value_enum, default_value = "dbc")]
    drives: DrivesProtocol,
    #[arg(long)]
    dbc: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct DecodeArgs {
    /// The bus: a SocketCAN interface (vcan0) or `udp_multicast[:GROUP[:PORT]]`.
    #[arg(long)]
    bus: String,
    #[arg(long)]
    dbc: Option<PathBuf>,
    /// Stop after this many frames.
    #[arg(long)]
    count: Option<u64>,
    /// Stop after this many seconds.
    #[arg(long)]
    duration: Option<f64>,
    /// One JSON object per line.
    #[arg(long)]
    json: bool,
    /// The drivers' protocol on the bus: with canopen, the CO_ messages through the DBC and the
    /// CANopen frames (NMT, SYNC, PDOs, EMCY, SDO, heartbeats) by their COB-IDs.
    #[arg(long, value_enum, default_value = "dbc")]
    drives: DrivesProtocol,
}

#[derive(Args)]
struct MappingArgs {
    /// The role whose mapping is printed: controller, robot or gateway (gateway needs --mapping).
    #[arg(value_parser = ["controller", "robot", "gateway"])]
    role: String,
    /// Mapping file (TOML); default: the shipped mapping of the role (FD with --fd).
    #[arg(long)]
    mapping: Option<PathBuf>,
    /// The CAN FD layout's shipped mapping.
    #[arg(long)]
    fd: bool,
    /// The drivers' protocol (the shipped CANopen mapping with canopen).
    #[arg(long, value_enum, default_value = "dbc")]
    drives: DrivesProtocol,
    #[arg(long)]
    dbc: Option<PathBuf>,
    /// Check the variables against this FMU as well.
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct FramesArgs {
    #[arg(long)]
    dbc: Option<PathBuf>,
}

fn load_db(path: &Option<PathBuf>) -> Result<Database, String> {
    match path {
        Some(p) => Database::load(p).map_err(|e| e.to_string()),
        None => Ok(Database::hexapod()),
    }
}

fn positive(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && v > 0.0 { Ok(v) } else { Err(format!("--{name} must be a positive number, got {v}")) }
}

/// The mapping a command uses: `--mapping FILE`, else the role's shipped one (FD with `--fd`,
/// CANopen with `--drives canopen`), checked to be of the role, layout and protocol asked for.
fn choose_mapping(kind: &str, file: &Option<PathBuf>, fd: bool, drives: DrivesProtocol) -> Result<Mapping, String> {
    use DrivesProtocol::{Canopen, Dbc};
    let mapping = match (file, kind, fd, drives) {
        (Some(p), _, _, _) => Mapping::load(p)?,
        (None, _, true, Canopen) => {
            return Err("--fd and --drives canopen do not go together: the CANopen layout is classic CAN".into());
        }
        (None, "controller", false, Dbc) => Mapping::parse(mapping::CONTROLLER_MAPPING, "mappings/controller.toml")?,
        (None, "controller", true, _) => Mapping::parse(mapping::CONTROLLER_FD_MAPPING, "mappings/controller-fd.toml")?,
        (None, "controller", false, Canopen) => {
            Mapping::parse(mapping::CONTROLLER_CANOPEN_MAPPING, "mappings/controller-canopen.toml")?
        }
        (None, "robot", false, Dbc) => Mapping::parse(mapping::ROBOT_MAPPING, "mappings/robot.toml")?,
        (None, "robot", true, _) => Mapping::parse(mapping::ROBOT_FD_MAPPING, "mappings/robot-fd.toml")?,
        (None, "robot", false, Canopen) => {
            Mapping::parse(mapping::ROBOT_CANOPEN_MAPPING, "mappings/robot-canopen.toml")?
        }
        (None, _, _, _) => return Err("gateway needs --mapping FILE".into()),
    };
    if mapping.drives.is_some() != (drives == Canopen) {
        return Err(format!(
            "{}: {} but --drives is {}",
            mapping.source,
            if mapping.drives.is_some() {
                "the mapping has CANopen [drives]"
            } else {
                "the mapping has no CANopen [drives]"
            },
            if drives == Canopen { "canopen" } else { "dbc (the default)" }
        ));
    }
    let expected_role = match kind {
        "controller" => Some(RoleKind::Controller),
        "robot" => Some(RoleKind::Robot),
        _ => None,
    };
    if let Some(r) = expected_role
        && mapping.role != r
    {
        return Err(format!(
            "{}: role is {:?}, but `can-bridge {kind}` needs role \"{kind}\"",
            mapping.source, mapping.role
        ));
    }
    if fd && mapping.layout != Layout::Fd {
        return Err(format!("--fd given but {} uses the {} layout", mapping.source, mapping.layout));
    }
    Ok(mapping)
}

/// Real time, controller: a run of cycles on held sensor values this long is warned of (as long
/// as the shipped drivers' watchdog, which faults them after 2 periods without their controller).
const HELD_WARNING_PERIODS: u64 = sensor_loss::DEFAULT_TIMEOUT_PERIODS;

/// The controller's `--on-sensor-loss` and `--sensor-timeout`, refused where they do nothing.
fn sensor_loss(kind: &str, a: &RunArgs) -> Result<SensorLoss, String> {
    let given = a.on_sensor_loss.is_some() || a.sensor_timeout.is_some();
    if given && kind != "controller" {
        return Err(format!("--on-sensor-loss and --sensor-timeout are the controller's, not the {kind}'s"));
    }
    if given && a.mode != Mode::Realtime {
        return Err("--on-sensor-loss and --sensor-timeout apply in real time (in lockstep a missing set ends the \
                    run after --timeout)"
            .into());
    }
    let timeout_periods = a.sensor_timeout.unwrap_or(sensor_loss::DEFAULT_TIMEOUT_PERIODS);
    if timeout_periods == 0 {
        return Err("--sensor-timeout must be at least 1 period".into());
    }
    Ok(SensorLoss { policy: a.on_sensor_loss.unwrap_or_default(), timeout_periods })
}

fn run(kind: &str, a: RunArgs) -> Result<(), String> {
    let on_drive_fault = match (kind, a.on_drive_fault) {
        (_, None) => OnDriveFault::default(),
        ("controller", Some(p)) => p,
        (_, Some(_)) => {
            return Err(format!(
                "--on-drive-fault is the controller's (it answers its drives' faults), not the {kind}'s"
            ));
        }
    };
    let sensor_loss = sensor_loss(kind, &a)?;
    let db = load_db(&a.dbc)?;
    let mapping = choose_mapping(kind, &a.mapping, a.fd, a.drives)?;
    let rates = Bitrates { nominal: positive("bitrate", a.bitrate)?, data: positive("data-bitrate", a.data_bitrate)? };
    let p = launch::prepare(&db, &mapping, &a.fmu, kind, &a.set, a.period, a.duration, rates, a.fmu_logging)?;
    if let Some(w) = &p.warning {
        eprintln!("can-bridge: warning: {w}");
    }
    let bus = bus::open(&a.bus).map_err(|e| e.to_string())?;
    let cfg = RunConfig {
        mode: a.mode,
        period: p.period,
        duration: p.duration,
        timeout: Duration::from_secs_f64(positive("timeout", a.timeout)?),
        log: a.log.clone(),
        record: a.record.clone(),
        stop: Some(stop_on_signals()),
        on_drive_fault,
        sensor_loss,
        end_with_peer: match (kind, a.end_with_controller, a.mode) {
            (_, false, _) => false,
            ("robot", true, Mode::Realtime) => true,
            ("robot", true, Mode::Lockstep) => {
                return Err("--end-with-controller applies in real time (in lockstep the pair ends together)".into());
            }
            (_, true, _) => return Err(format!("--end-with-controller is the robot's, not the {kind}'s")),
        },
        start: match (a.start, a.mode) {
            (Some(_), Mode::Lockstep) => {
                return Err("--start applies in real time (in lockstep every cycle waits for the other node)".into());
            }
            (s, _) => s,
        },
    };
    let node = Node::new(&db, p.resolved, p.fmu, bus, cfg, mapping.driver)?;
    let summary = node.run()?;
    let json = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    if let Some(p) = &a.summary {
        std::fs::write(p, &json).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    eprintln!(
        "can-bridge {kind}: {} cycles of {} s in {:.2} s wall{}; {} frames rejected, {} of unknown ID, {} remote, {} error frames{}",
        summary.cycles,
        summary.period_s,
        summary.wall_time_s,
        if summary.start_wait_s >= 0.01 {
            format!(" (after {:.2} s of start-up)", summary.start_wait_s)
        } else {
            String::new()
        },
        summary.rejected_total,
        summary.unknown_id,
        summary.remote_frames,
        summary.error_frames,
        summary
            .timing
            .as_ref()
            .map(|t| format!(
                "; {} deadline misses, jitter max {:.3} ms, latency mean {:.3} ms max {:.3} ms",
                t.deadline_misses,
                t.jitter_max_s * 1e3,
                t.latency_mean_s * 1e3,
                t.latency_max_s * 1e3
            ))
            .unwrap_or_default()
    );
    if summary.ended_with_peer {
        eprintln!(
            "can-bridge {kind}: the controller's run ended at cycle {}: this run ends with it (--end-with-controller)",
            summary.cycles
        );
    }
    if summary.stopped_early {
        eprintln!("can-bridge {kind}: stopped by a signal after {} cycles", summary.cycles);
    }
    if summary.watchdog_fault_periods > 0 {
        eprintln!(
            "can-bridge {kind}: warning: the drivers' watchdog tripped at cycle {} ({} periods at zero current)",
            summary.first_watchdog_fault_cycle.unwrap_or(0),
            summary.watchdog_fault_periods
        );
    }
    // the log and the summary are written: a run stopped by a policy ends with its message (the
    // role looks at the drives' faults first)
    let fault_stop = summary.drive_faults.as_ref().and_then(|f| f.stopped_by.as_deref());
    let loss_stop = summary.held_sensor_cycles.as_ref().and_then(|h| h.stopped_by.as_deref());
    if let Some(m) = fault_stop.or(loss_stop) {
        return Err(format!("{m}; {} cycles ran", summary.cycles));
    }
    if let Some(h) = summary.held_sensor_cycles.as_ref().filter(|h| h.longest >= HELD_WARNING_PERIODS) {
        eprintln!(
            "can-bridge {kind}: warning: the robot's sensor frames did not come for {} cycles from cycle {} (the FMU \
             ran on held values; {} such cycles in all, {} of them begun late by the controller itself)",
            h.longest, h.longest_from_cycle, h.total, h.late
        );
    }
    match summary.drive_faults {
        Some(FaultStats { faults: n @ 1.., acknowledged, recovered, .. }) => {
            eprintln!(
                "can-bridge {kind}: warning: {n} drive fault(s) during the run, {acknowledged} acknowledged, \
                 {recovered} recovered"
            );
            Ok(())
        }
        _ => Ok(()),
    }
}

/// SIGINT and SIGTERM end a run cleanly (log flushed, summary written) instead of killing it.
fn stop_on_signals() -> &'static AtomicBool {
    static STOP: AtomicBool = AtomicBool::new(false);
    extern "C" fn on_signal(_: libc::c_int) {
        STOP.store(true, Ordering::Relaxed);
    }
    // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
    unsafe {
        libc::signal(libc::SIGINT, on_signal as *const () as libc::sighandler_t);
        libc::signal(libc::SIGTERM, on_signal as *const () as libc::sighandler_t);
    }
    &STOP
}

fn busload(a: BusloadArgs) -> Result<(), String> {
    let db = load_db(&a.dbc)?;
    let (layout, ids) = match (a.fd, a.drives) {
        (true, DrivesProtocol::Canopen) => return Err("--fd and --drives canopen do not go together".into()),
        (true, _) => (Layout::Fd, None),
        (false, DrivesProtocol::Dbc) => (Layout::Classic, None),
        (false, DrivesProtocol::Canopen) => {
            let m = Mapping::parse(mapping::ROBOT_CANOPEN_MAPPING, "mappings/robot-canopen.toml")?;
            (Layout::CanOpen, launch::drive_ids(&m))
        }
    };
    let period = match a.period {
        Some(p) => positive("period", p)?,
        None => launch::layout_period(&db, layout, None)?,
    };
    let owned = launch::budget(&db, layout, ids.as_deref(), period);
    let msgs: Vec<_> = owned.iter().map(|(m, s)| (m, *s)).collect();
    let load = BusLoad::of_shares(
        &msgs,
        period,
        Bitrates { nominal: positive("bitrate", a.bitrate)?, data: positive("data-bitrate", a.data_bitrate)? },
    );
    if a.json {
        println!("{}", serde_json::to_string_pretty(&load).map_err(|e| e.to_string())?);
    } else {
        print!("{}", load.to_markdown());
    }
    match load.verdict() {
        Err(e) => Err(e),
        Ok(Some(w)) => {
            eprintln!("can-bridge: warning: {w}");
            Ok(())
        }
        Ok(None) => Ok(()),
    }
}

fn write_eds(a: EdsArgs) -> Result<(), String> {
    if !(a.kt.is_finite() && a.kt > 0.0 && a.kt <= 100.0) {
        return Err(format!("--kt {}: the torque constant must be in (0, 100] N m/A", a.kt));
    }
    if !(a.current_limit.is_finite() && a.current_limit > 0.0 && a.current_limit <= 10.0) {
        return Err(format!("--current-limit {}: must be in (0, 10] A (the rated current)", a.current_limit));
    }
    let text = can_bridge::canopen::eds(&can_bridge::canopen::dictionary(a.kt, a.current_limit));
    match a.out {
        Some(path) => std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display())),
        None => {
            use std::io::Write;
            let _ = std::io::stdout().write_all(text.as_bytes());
            Ok(())
        }
    }
}

/// Print the frames on the bus, each checked as a real-time node checks it: the checksum over
/// the sender's cycle, placed by its heartbeat or status frames (`e2e`).
fn decode(a: DecodeArgs) -> Result<(), String> {
    let db = load_db(&a.dbc)?;
    // a bus carries one layout of identifiers: beside CANopen drives the CO_ messages (the
    // classic ones' identifiers are the drives' PDOs there)
    let all: Vec<usize> = match a.drives {
        DrivesProtocol::Dbc => [db.layout(Layout::Classic), db.layout(Layout::Fd)].concat(),
        DrivesProtocol::Canopen => db.layout(Layout::CanOpen),
    };
    let mut inbox = Inbox::new(&db, &all, Freshness::Realtime);
    let mut bus = bus::open(&a.bus).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let end = a.duration.map(|d| start + Duration::from_secs_f64(d.max(0.0)));
    let mut n = 0u64;
    let out = std::io::stdout();
    use std::io::Write;
    let mut out = out.lock();
    while a.count.is_none_or(|c| n < c) {
        let wait = end.map(|e| e.saturating_duration_since(Instant::now()));
        if wait.is_some_and(|w| w.is_zero()) {
            break;
        }
        let Some(r) = bus.recv(wait.or(Some(Duration::from_millis(500)))).map_err(|e| e.to_string())? else {
            continue;
        };
        n += 1;
        let t = r.at.saturating_duration_since(start).as_secs_f64();
        let f = &r.frame;
        if a.drives == DrivesProtocol::Canopen
            && !f.extended
            && let Some((text, fields)) = can_bridge::canopen::port::describe(f.id, &f.data)
        {
            let line = if a.json {
                let mut v = fields;
                v["t"] = serde_json::json!(t);
                v["id"] = serde_json::json!(f.id);
                v.to_string()
            } else {
                format!("{t:10.6} {:03X} {text}", f.id)
            };
            if writeln!(out, "{line}").is_err() {
                break;
            }
            continue;
        }
        let line = match inbox.intake(r.clone()) {
            kind @ (Intake::Remote | Intake::Error) => {
                let what = if kind == Intake::Remote { "remote" } else { "error" };
                if a.json {
                    serde_json::json!({"t": t, "id": f.id, what: true}).to_string()
                } else {
                    format!("{t:10.6} {:03X} {} frame", f.id, what.to_uppercase())
                }
            }
            Intake::Unknown => {
                if a.json {
                    serde_json::json!({"t": t, "id": f.id, "unknown": true, "data": hex(&f.data)}).to_string()
                } else {
                    format!("{t:10.6} {:03X} unknown [{}] {}", f.id, f.data.len(), hex(&f.data))
                }
            }
            Intake::Accepted { slot, cycle } => {
                let s = &mut inbox.slots[slot];
                let msg = &db.messages[s.msg];
                let values = s.queue.pop_back().map(|(v, _)| v).unwrap_or_default();
                if a.json {
                    let sigs: serde_json::Map<String, serde_json::Value> =
                        msg.signals.iter().zip(&values).map(|(s, v)| (s.name.clone(), serde_json::json!(v))).collect();
                    serde_json::json!({"t": t, "id": f.id, "message": msg.name, "cycle": cycle, "signals": sigs})
                        .to_string()
                } else {
                    let sigs: Vec<String> = msg
                        .data_signals()
                        .map(|i| format!("{}={}{}", msg.signals[i].name, values[i], unit(&msg.signals[i].unit)))
                        .collect();
                    format!("{t:10.6} {:03X} {} k={cycle} {}", f.id, msg.name, sigs.join(" "))
                }
            }
            Intake::Rejected { slot, reason } => {
                let msg = &db.messages[inbox.slots[slot].msg];
                if a.json {
                    serde_json::json!({"t": t, "id": f.id, "message": msg.name, "rejected": reason.name(), "data": hex(&f.data)})
                        .to_string()
                } else {
                    format!(
                        "{t:10.6} {:03X} {} REJECTED {} [{}] {}",
                        f.id,
                        msg.name,
                        reason.name(),
                        f.data.len(),
                        hex(&f.data)
                    )
                }
            }
        };
        if writeln!(out, "{line}").is_err() {
            break; // stdout closed (e.g. piped into head)
        }
    }
    Ok(())
}

fn unit(u: &str) -> String {
    if u.is_empty() { String::new() } else { format!(" {u}") }
}

fn hex(d: &[u8]) -> String {
    d.iter().map(|b| format!("{b:02X}")).collect::<Vec<_>>().join("")
}

fn print_mapping(a: MappingArgs) -> Result<(), String> {
    let db = load_db(&a.dbc)?;
    let mapping = choose_mapping(&a.role, &a.mapping, a.fd, a.drives)?;
    let resolved = match &a.fmu {
        Some(path) => {
            let fmu = Fmu::load(path, &a.role, false)?;
            Resolved::new(&mapping, &db, &|name, dir| fmu.variable(name, dir))?
        }
        None => {
            // Without an FMU every name is taken as a Real variable of the right direction;
            // distinct names get distinct value references, so "fed twice" is still found.
            let names = std::cell::RefCell::new(Vec::<String>::new());
            Resolved::new(&mapping, &db, &|name, _dir| {
                let mut names = names.borrow_mut();
                let vr = names.iter().position(|n| n == name).unwrap_or_else(|| {
                    names.push(name.to_owned());
                    names.len() - 1
                });
                Ok(mapping::Variable { name: name.to_owned(), vr: vr as u32, kind: mapping::VarKind::Real })
            })?
        }
    };
    let links = |list: &[mapping::Link]| -> Vec<serde_json::Value> {
        list.iter()
            .map(|l| {
                let m = &db.messages[l.message];
                let s = &m.signals[l.signal];
                serde_json::json!({
                    "variable": l.variable.name,
                    "message": m.name,
                    "signal": s.name,
                    "factor": s.factor,
                    "offset": s.offset,
                    "min": s.min,
                    "max": s.max,
                    "unit": s.unit,
                })
            })
            .collect()
    };
    let (mut rx, mut tx) = (links(&resolved.rx), links(&resolved.tx));
    // the CANopen drives' links: the PDO objects' scaling, as the signals' above
    if let Some(d) = &resolved.drives {
        use can_bridge::canopen::port::object_scaling;
        let link = |v: &mapping::Variable, pdo: &str, node: u8, index: u16| {
            let (factor, min, max, unit) = object_scaling(index);
            serde_json::json!({
                "variable": v.name, "message": format!("{pdo}_{node}"), "signal": format!("0x{index:04X}"),
                "factor": factor, "offset": 0.0, "min": min, "max": max, "unit": unit, "node_id": node,
            })
        };
        for l in &d.links {
            let n = l.node_id;
            if resolved.role == RoleKind::Robot {
                rx.push(link(&l.current, "RPDO1", n, 0x6071));
                tx.push(link(&l.angle, "TPDO1", n, 0x6064));
                tx.extend(l.rate.as_ref().map(|r| link(r, "TPDO2", n, 0x606C)));
            } else {
                rx.push(link(&l.angle, "TPDO1", n, 0x6064));
                tx.push(link(&l.current, "RPDO1", n, 0x6071));
            }
        }
    }
    if a.json {
        let out = serde_json::json!({
            "source": mapping.source,
            "node": mapping.node,
            "layout": mapping.layout.to_string(),
            "role": mapping.role.name(),
            "period_parameter": mapping.period_parameter,
            "parameters": mapping.parameters.iter().cloned().collect::<std::collections::BTreeMap<_, _>>(),
            "driver": mapping.driver,
            "drives": resolved.drives.as_ref().map(|d| serde_json::json!({"kt": d.kt, "node_ids": d.links.iter().map(|l| l.node_id).collect::<Vec<_>>()})),
            "rx": rx,
            "tx": tx,
        });
        println!("{}", serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?);
        return Ok(());
    }
    println!("{} (node {}, {} layout, role {})", mapping.source, mapping.node, mapping.layout, mapping.role.name());
    for (what, list, arrow) in [("rx", &rx, "->"), ("tx", &tx, "<-")] {
        println!("\n| {what} signal | | variable | factor | offset | range |\n|---|---|---|---:|---:|---|");
        for l in list {
            println!(
                "| {}.{} | {arrow} | {} | {} | {} | [{}, {}] {} |",
                l["message"].as_str().unwrap_or_default(),
                l["signal"].as_str().unwrap_or_default(),
                l["variable"].as_str().unwrap_or_default(),
                l["factor"],
                l["offset"],
                l["min"],
                l["max"],
                l["unit"].as_str().unwrap_or_default()
            );
        }
    }
    if let Some(d) = mapping.driver {
        println!("\ndriver: current limit {} A, watchdog {} periods", d.current_limit, d.watchdog_periods);
    }
    Ok(())
}

fn frames(a: FramesArgs) -> Result<(), String> {
    let db = load_db(&a.dbc)?;
    println!("| ID | message | sender | bytes | period | signals (resolution, range) |\n|---|---|---|---:|---:|---|");
    for m in &db.messages {
        let sigs: Vec<String> = m
            .data_signals()
            .map(|i| {
                let s = &m.signals[i];
                format!(
                    "{} ({} {}, [{}, {}])",
                    s.name,
                    s.factor,
                    if s.unit.is_empty() { "1" } else { &s.unit },
                    s.min,
                    s.max
                )
            })
            .collect();
        println!(
            "| 0x{:03X}{} | {} | {} | {} | {} | {} + Counter, CRC |",
            m.id,
            if m.fd { " (FD)" } else { "" },
            m.name,
            m.transmitter,
            m.len,
            m.cycle_time.map_or("-".into(), |c| format!("{} ms", c * 1e3)),
            sigs.join("; ")
        );
    }
    Ok(())
}

fn main() {
    // A closed stdout (`can-bridge frames | head`) ends the process quietly, as for any Unix
    // filter, instead of a panic in println!.
    // SAFETY: restoring the default disposition of SIGPIPE before any thread is started.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Controller(a) => run("controller", a),
        Command::Robot(a) => run("robot", a),
        Command::Gateway(a) => run("gateway", a),
        Command::Busload(a) => busload(a),
        Command::Decode(a) => decode(a),
        Command::Eds(a) => write_eds(a),
        Command::Frames(a) => frames(a),
        Command::Mapping(a) => print_mapping(a),
    };
    if let Err(e) = result {
        eprintln!("can-bridge: {e}");
        std::process::exit(1);
    }
}
