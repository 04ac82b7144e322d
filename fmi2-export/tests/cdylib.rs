//! End-to-end: the toy model built as a shared library (`examples/toy_fmu.rs`), laid out as
//! an extracted FMU and driven by an independent importer, the one of `fmi-rs` (symbol
//! look-up with libloading, its C logger proxy that formats messages with `vsnprintf`, its
//! simulation loop).

mod common;

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use common::{Toy, WARN_INPUT, vr};
use fmi_rs::fmi2::types::{fmi2Status, fmi2StatusKind};
use fmi_rs::fmi2::{CS, FMU2, PLATFORM, log::Logger};
use fmi_rs::model_description::fmi2::ModelDescription;
use fmi2_export::fmi_rs;

/// The shared library of `examples/toy_fmu.rs`, next to this test's executable.
fn library() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().unwrap().parent().unwrap();
    let name = format!("{}toy_fmu{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
    let path = profile_dir.join("examples").join(name);
    assert!(
        path.exists(),
        "{} is missing: run `cargo test -p fmi2-export` (which builds the examples) rather than only this test",
        path.display()
    );
    path
}

/// An extracted FMU in a fresh folder: modelDescription.xml, binaries/<platform>/toy.<ext>,
/// resources/.
fn unzipdir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fmi2-export-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let bin = dir.join("binaries").join(PLATFORM);
    std::fs::create_dir_all(&bin).unwrap();
    std::fs::create_dir_all(dir.join("resources")).unwrap();
    let file = format!("toy{}", std::env::consts::DLL_SUFFIX);
    std::fs::copy(library(), bin.join(file)).unwrap();
    std::fs::write(dir.join("modelDescription.xml"), fmi2_export::model_description::<Toy>().unwrap()).unwrap();
    dir
}

#[derive(Default)]
struct Recording(Mutex<Vec<(fmi2Status, String, String)>>);

impl Logger for Recording {
    fn log_call(&self, _status: fmi2Status, _message: &str) {}
    fn log_message(&self, status: fmi2Status, category: &str, message: &str) {
        self.0.lock().unwrap().push((status, category.to_owned(), message.to_owned()));
    }
}

fn load(dir: &std::path::Path, guid: &str, log: Arc<Recording>) -> Option<Arc<FMU2<CS>>> {
    FMU2::<CS>::new(dir, "toy", "toy1", guid, false, false, false, log, false).ok()
}

#[test]
fn fmi_rs_importer_runs_the_shared_library() {
    let dir = unzipdir("run");
    let text = std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap();
    assert_eq!(fmi2_export::xml::validate(&text), Ok(()));
    let md = ModelDescription::from_string(&text).unwrap();
    let log = Arc::new(Recording::default());
    let fmu = load(&dir, &md.guid, log.clone()).expect("instantiation");
    assert_eq!(fmu.getVersion(), "2.0");
    assert_eq!(fmu.getTypesPlatform(), "default");
    assert_eq!(fmu.setupExperiment(None, 0.0, Some(10.0)), fmi2Status::Ok);
    assert_eq!(fmu.setReal(&[vr::TAU], &[2.0]), fmi2Status::Ok);
    assert_eq!(fmu.enterInitializationMode(), fmi2Status::Ok);
    assert_eq!(fmu.exitInitializationMode(), fmi2Status::Ok);
    assert_eq!(fmu.setReal(&[vr::U], &[1.0]), fmi2Status::Ok);
    let mut t = 0.0;
    for _ in 0..20 {
        assert_eq!(fmu.doStep(t, 0.05, 1), fmi2Status::Ok);
        t += 0.05;
    }
    let mut y = [0.0];
    assert_eq!(fmu.getReal(&[vr::Y], &mut y), fmi2Status::Ok);
    assert!((y[0] - (1.0 - (-0.5f64).exp())).abs() < 1e-12, "y = {}", y[0]);
    let mut steps = [0];
    assert_eq!(fmu.getInteger(&[vr::STEPS], &mut steps), fmi2Status::Ok);
    assert_eq!(steps[0], 20);

    // A message with '%' and '#' goes through the importer's printf-style formatting intact.
    assert_eq!(fmu.setReal(&[vr::U], &[2.0 * WARN_INPUT]), fmi2Status::Ok);
    assert_eq!(fmu.doStep(t, 0.05, 1), fmi2Status::Warning);
    let records = log.0.lock().unwrap().clone();
    assert_eq!(records.len(), 1, "{records:?}");
    assert_eq!(records[0].0, fmi2Status::Warning);
    assert_eq!(records[0].1, "logStatusWarning");
    assert_eq!(records[0].2, "fmi2DoStep: input u = 200 m is large (200% of the warning limit, ##1)");

    // Errors are logged with logging off.
    assert_eq!(fmu.doStep(0.0, 0.05, 1), fmi2Status::Error);
    assert!(log.0.lock().unwrap().last().unwrap().2.contains("is not the current communication point"));
    let mut last = 0.0;
    assert_eq!(fmu.getRealStatus(&fmi2StatusKind::LastSuccessfulTime, &mut last), fmi2Status::Error, "state Error");
    assert_eq!(fmu.reset(), fmi2Status::Ok);
    drop(fmu);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fmi_rs_importer_is_refused_a_stale_model_description() {
    let dir = unzipdir("stale");
    let log = Arc::new(Recording::default());
    assert!(load(&dir, "{00000000-0000-0000-0000-000000000000}", log.clone()).is_none());
    let records = log.0.lock().unwrap().clone();
    assert_eq!(records.len(), 1, "{records:?}");
    assert!(records[0].2.contains("does not match the GUID"), "{records:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fmi_rs_simulation_loop() {
    use fmi_rs::sim::fmi2::{SimulationSettings, Trajectories, VariableValue, cs::simulate, recorder::Recorder};
    let dir = unzipdir("sim");
    let md = Arc::new(ModelDescription::from_path(&dir.join("modelDescription.xml")).unwrap());
    let y_index = md.variable_index_by_name("y").unwrap();
    #[allow(clippy::arc_with_non_send_sync)] // fmi-rs's simulate takes an Arc<Recorder>; one thread here
    let recorder = Arc::new(Recorder::new(Trajectories::new(md.clone(), vec![y_index])));
    let log_file = dir.join("log.txt");
    let settings = SimulationSettings {
        unzipdir: dir.clone(),
        model_description: md,
        start_time: 0.0,
        stop_time: 1.0,
        logging_on: true,
        set_stop_time: true,
        output_interval: 0.01,
        log_time_scale: false,
        tolerance: 1e-6,
        set_tolerance: false,
        start_values: vec![("u".into(), "1".into()), ("tau".into(), "0.5".into())],
        log_fmi_calls: false,
        input_file: None,
        early_return_allowed: false,
        event_mode_used: false,
        log_file: Some(log_file.clone()),
        initial_fmu_state_file: None,
        final_fmu_state_file: None,
    };
    simulate(&settings, None, recorder.clone()).expect("simulation");
    let recorder = Arc::into_inner(recorder).unwrap();
    let trajectories = recorder.into_trajectories();
    assert_eq!(trajectories.time.len(), 101);
    let last = trajectories.rows.last().unwrap();
    let VariableValue::Real(y) = last[0] else { panic!("{last:?}") };
    assert!((y - (1.0 - (-2.0f64).exp())).abs() < 1e-9, "y(1 s) = {y}");
    // loggingOn: the trace of the calls and the model's info message reach the log file.
    let text = std::fs::read_to_string(&log_file).unwrap();
    assert!(text.contains("[logCalls] fmi2DoStep(currentCommunicationPoint = 0.99"), "{text}");
    assert!(text.contains("[logEvents] initialized at t = 0 s with tau = 0.5 s"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
