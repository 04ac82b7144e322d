//! Tests through the C functions that `export_fmi2!` generates, called directly as an
//! importer would, with a logger callback that records every message.

mod common;

use std::ffi::{CStr, CString, c_char};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use common::{DISCARD_INPUT, PANIC_INPUT, Toy, WARN_INPUT, vr};
use fmi2_export::ffi::CallbackFunctions;
use fmi2_export::fmi_rs::fmi2::types::*;

fmi2_export::export_fmi2!(Toy);
use fmi2_functions::*;

use fmi2Status::{Discard, Error, Fatal, Ok as OK, Warning};

/// (status, category, message) as received by the logger.
type Record = (fmi2Status, String, String);
type Records = Mutex<Vec<Record>>;

unsafe fn text(s: fmi2String) -> String {
    if s.is_null() { "<null>".into() } else { unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned() }
}

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    // No assertions here: a panic cannot unwind out of an extern "C" function.
    let records = unsafe { &*(env as *const Records) };
    let _ = unsafe { text(instance_name) };
    if let Ok(mut records) = records.lock() {
        records.push((status, unsafe { text(category) }, unsafe { text(message) }));
    }
}

fn guid() -> CString {
    CString::new(fmi2_export::guid::<Toy>().unwrap()).unwrap()
}

/// One instance plus its recorded log.
struct Fmu {
    c: fmi2Component,
    log: Box<Records>,
}

impl Fmu {
    fn new(logging_on: bool) -> Self {
        let (c, log) = instantiate(Some("toy1"), fmi2Type::CoSimulation, Some(&guid()), None, logging_on);
        assert!(!c.is_null(), "instantiation failed: {:?}", log.lock().unwrap());
        Self { c, log }
    }

    /// Instantiated, experiment set up (0 s to 10 s), initialised: state StepComplete.
    fn initialized() -> Self {
        let f = Self::new(false);
        unsafe {
            assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 1, 10.0), OK);
            assert_eq!(fmi2EnterInitializationMode(f.c), OK);
            assert_eq!(fmi2ExitInitializationMode(f.c), OK);
        }
        f
    }

    fn take_log(&self) -> Vec<Record> {
        std::mem::take(&mut *self.log.lock().unwrap())
    }

    fn assert_logged(&self, status: fmi2Status, needle: &str) {
        let log = self.take_log();
        assert!(
            log.iter()
                .any(|(s, cat, m)| *s == status && m.contains(needle) && category_of(status).is_none_or(|c| c == cat)),
            "no {status:?} message containing {needle:?} in {log:#?}"
        );
    }

    fn set_real(&self, vr: u32, v: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr, 1, &v) }
    }
    fn get_real(&self, vr: u32) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        (unsafe { fmi2GetReal(self.c, &vr, 1, &mut v) }, v)
    }
    fn real(&self, vr: u32) -> f64 {
        let (s, v) = self.get_real(vr);
        assert_eq!(s, OK, "{:?}", self.take_log());
        v
    }
    fn integer(&self, vr: u32) -> i32 {
        let mut v = -1;
        assert_eq!(unsafe { fmi2GetInteger(self.c, &vr, 1, &mut v) }, OK, "{:?}", self.take_log());
        v
    }
    fn boolean(&self, vr: u32) -> bool {
        let mut v = -1;
        assert_eq!(unsafe { fmi2GetBoolean(self.c, &vr, 1, &mut v) }, OK, "{:?}", self.take_log());
        assert!(v == fmi2True || v == fmi2False);
        v == fmi2True
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

fn category_of(status: fmi2Status) -> Option<&'static str> {
    match status {
        Warning => Some("logStatusWarning"),
        Discard => Some("logStatusDiscard"),
        Error => Some("logStatusError"),
        Fatal => Some("logStatusFatal"),
        _ => None,
    }
}

/// Calls fmi2Instantiate with a callbacks struct that lives only during the call (the FMU
/// must copy it).
fn instantiate(
    name: Option<&str>,
    ty: fmi2Type,
    guid: Option<&CStr>,
    resources: Option<&str>,
    logging_on: bool,
) -> (fmi2Component, Box<Records>) {
    let log: Box<Records> = Box::default();
    let name = name.map(|n| CString::new(n).unwrap());
    let resources = resources.map(|r| CString::new(r).unwrap());
    let callbacks = Box::new(fmi2CallbackFunctions {
        logger: record,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &*log as *const Records as *mut _,
    });
    let c = unsafe {
        fmi2Instantiate(
            name.as_ref().map_or(null(), |n| n.as_ptr()),
            ty,
            guid.map_or(null(), |g| g.as_ptr()),
            resources.as_ref().map_or(null(), |r| r.as_ptr()),
            &*callbacks,
            fmi2False,
            if logging_on { fmi2True } else { fmi2False },
        )
    };
    drop(callbacks);
    (c, log)
}

#[test]
fn version_and_platform() {
    unsafe {
        assert_eq!(text(fmi2GetVersion()), "2.0");
        assert_eq!(text(fmi2GetTypesPlatform()), "default");
    }
}

#[test]
fn full_run_matches_the_analytic_solution() {
    let f = Fmu::new(false);
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 1, 1e-6, 0.0, 1, 10.0), OK);
        assert_eq!(f.set_real(vr::TAU, 2.0), OK, "parameter in Instantiated");
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(f.set_real(vr::Y0, 0.25), OK, "parameter in InitializationMode");
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    assert_eq!(f.real(vr::RATE), 0.5);
    assert_eq!(f.real(vr::Y), 0.25);
    assert_eq!(f.set_real(vr::U, 1.0), OK);
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(f.step(t, 0.1), OK);
        t += 0.1;
    }
    let expected = 1.0 - 0.75 * (-t / 2.0f64).exp();
    assert!((f.real(vr::Y) - expected).abs() < 1e-12, "{} vs {expected}", f.real(vr::Y));
    assert_eq!(f.integer(vr::STEPS), 10);
    assert!(expected > 0.5 && f.boolean(vr::ABOVE), "y = {expected} m > 0.5 m");
    // Arrays of several value references.
    let vrs = [vr::Y, vr::TAU, vr::GAIN];
    let mut values = [0.0; 3];
    assert_eq!(unsafe { fmi2GetReal(f.c, vrs.as_ptr(), 3, values.as_mut_ptr()) }, OK);
    assert_eq!(values[1..], [2.0, 1.0]);
    let bvrs = [vr::ENABLE, vr::ABOVE];
    let mut b = [7; 2];
    assert_eq!(unsafe { fmi2GetBoolean(f.c, bvrs.as_ptr(), 2, b.as_mut_ptr()) }, OK);
    assert_eq!(b, [fmi2True, fmi2True]);
    unsafe {
        assert_eq!(fmi2Terminate(f.c), OK);
    }
    assert_eq!(f.integer(vr::STEPS), 10, "getters work in Terminated");
    assert!(f.take_log().is_empty(), "nothing logged with logging off and no errors");
}

#[test]
fn state_machine_misuse_is_an_error_with_a_message() {
    let f = Fmu::new(false);
    assert_eq!(f.step(0.0, 0.1), Error);
    f.assert_logged(Error, "fmi2DoStep: not allowed in state Instantiated");
    // fmi2Error leaves the instance in state Error: only reset/free/getters help.
    assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, Error);
    f.assert_logged(Error, "fmi2EnterInitializationMode: not allowed in state Error");
    assert_eq!(f.get_real(vr::Y).0, OK, "getters are allowed in state Error");
    assert_eq!(unsafe { fmi2Reset(f.c) }, OK);

    let (s, _) = f.get_real(vr::Y);
    assert_eq!(s, Error);
    f.assert_logged(Error, "fmi2GetReal: not allowed in state Instantiated");
    unsafe { fmi2Reset(f.c) };
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, Error);
    f.assert_logged(Error, "fmi2ExitInitializationMode: not allowed in state Instantiated");
    unsafe { fmi2Reset(f.c) };
    assert_eq!(unsafe { fmi2Terminate(f.c) }, Error);
    f.assert_logged(Error, "fmi2Terminate: not allowed in state Instantiated");

    let f = Fmu::initialized();
    assert_eq!(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) }, Error);
    f.assert_logged(Error, "fmi2SetupExperiment: not allowed in state StepComplete");

    let f = Fmu::initialized();
    assert_eq!(unsafe { fmi2Terminate(f.c) }, OK);
    assert_eq!(f.step(0.0, 0.1), Error);
    f.assert_logged(Error, "fmi2DoStep: not allowed in state Terminated");
}

#[test]
fn guid_mismatch_and_bad_arguments_give_null() {
    let wrong = CString::new("{00000000-0000-0000-0000-000000000001}").unwrap();
    let (c, log) = instantiate(Some("toy1"), fmi2Type::CoSimulation, Some(&wrong), None, false);
    assert!(c.is_null());
    let log = log.lock().unwrap();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(log[0].0, Error);
    assert_eq!(log[0].1, "logStatusError");
    assert!(log[0].2.contains("does not match the GUID"), "{}", log[0].2);

    let (c, log) = instantiate(Some("toy1"), fmi2Type::ModelExchange, Some(&guid()), None, false);
    assert!(c.is_null());
    assert!(log.lock().unwrap()[0].2.contains("Co-Simulation only"));

    let (c, log) = instantiate(Some("toy1"), fmi2Type::CoSimulation, None, None, false);
    assert!(c.is_null());
    assert!(log.lock().unwrap()[0].2.contains("fmuGUID is NULL"));

    let (c, log) = instantiate(None, fmi2Type::CoSimulation, Some(&guid()), None, false);
    assert!(c.is_null());
    assert!(log.lock().unwrap()[0].2.contains("instanceName is NULL"));

    for blank in ["", "  \t"] {
        let (c, log) = instantiate(Some(blank), fmi2Type::CoSimulation, Some(&guid()), None, false);
        assert!(c.is_null(), "instanceName {blank:?}");
        assert!(log.lock().unwrap()[0].2.contains("is empty; the importer must name the instance"));
    }

    let c = unsafe { fmi2Instantiate(c"x".as_ptr(), fmi2Type::CoSimulation, guid().as_ptr(), null(), null(), 0, 0) };
    assert!(c.is_null(), "NULL callbacks");
}

/// FMI 2.0, 4.2.4: outputs and calculated parameters (the initial unknowns) may be read in
/// Initialization Mode; they are what the model will have at the start time, given what was
/// set so far, and exiting does not change them.
#[test]
fn initial_unknowns_are_valid_in_initialization_mode() {
    let f = Fmu::new(false);
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 2.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
    }
    assert_eq!(f.set_real(vr::Y0, 0.75), OK);
    assert_eq!(f.set_real(vr::TAU, 0.5), OK);
    assert_eq!(f.real(vr::Y), 0.75);
    assert_eq!(f.real(vr::RATE), 2.0);
    assert!(f.boolean(vr::ABOVE));
    // A later set is taken into account by the next read.
    assert_eq!(f.set_real(vr::TAU, 0.25), OK);
    assert_eq!(f.real(vr::RATE), 4.0);
    assert!(f.take_log().is_empty(), "the initialisation is logged once, at exit, not per read");
    unsafe {
        assert_eq!(fmi2SetDebugLogging(f.c, fmi2True, 0, null()), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    assert_eq!(f.real(vr::RATE).to_bits(), 4.0f64.to_bits());
    assert_eq!(f.real(vr::Y).to_bits(), 0.75f64.to_bits());
    let log = f.take_log();
    assert_eq!(log.iter().filter(|(_, _, m)| m.contains("initialized at t = 2 s")).count(), 1, "{log:?}");
}

/// The last line of defence: a step that would leave a non-finite output is an error naming it.
#[test]
fn a_non_finite_output_is_never_returned_with_ok() {
    let f = Fmu::initialized();
    assert_eq!(f.set_real(vr::GAIN, 1e308), OK);
    assert_eq!(f.set_real(vr::U, 99.0), OK);
    assert_eq!(f.step(0.0, 1.0), Error);
    f.assert_logged(Error, "fmi2DoStep: step from 0.0 s by 1.0 s failed: output 'y' would be NaN");
}

#[test]
fn resource_location_that_is_not_a_file_uri_is_a_warning() {
    let (c, log) =
        instantiate(Some("toy1"), fmi2Type::CoSimulation, Some(&guid()), Some("http://example.com/r"), false);
    assert!(!c.is_null());
    let records = log.lock().unwrap().clone();
    assert!(
        records.iter().any(|r| r.0 == Warning && r.1 == "logStatusWarning" && r.2.contains("not a file: URI")),
        "{records:?}"
    );
    unsafe { fmi2FreeInstance(c) };
    let (c, log) =
        instantiate(Some("toy1"), fmi2Type::CoSimulation, Some(&guid()), Some("file:///tmp/a%20b/resources/"), false);
    assert!(!c.is_null());
    assert!(log.lock().unwrap().is_empty());
    unsafe { fmi2FreeInstance(c) };
}

/// An input value that is not finite or outside its range is a faulty sample: it is not taken
/// (the input keeps its value), the call warns, and the instance goes on.
#[test]
fn faulty_input_samples_are_held_with_a_warning() {
    let f = Fmu::initialized();
    assert_eq!(f.set_real(vr::U, 0.25), OK);
    for (value, needle) in [
        (f64::NAN, "value NaN for variable 'u' is not finite (vr 0); the input keeps its previous value"),
        (f64::INFINITY, "value inf for variable 'u' is not finite"),
        (f64::NEG_INFINITY, "value -inf for variable 'u' is not finite"),
    ] {
        assert_eq!(f.set_real(vr::U, value), Warning, "{needle}");
        f.assert_logged(Warning, needle);
        assert_eq!(f.real(vr::U), 0.25);
    }
    // The other values of the same call are taken.
    let vrs = [vr::U, vr::GAIN];
    let values = [f64::NAN, 2.0];
    assert_eq!(unsafe { fmi2SetReal(f.c, vrs.as_ptr(), 2, values.as_ptr()) }, Warning);
    assert_eq!((f.real(vr::U), f.real(vr::GAIN)), (0.25, 2.0));
    assert_eq!(f.step(0.0, 0.1), OK);
}

#[test]
fn non_finite_and_out_of_range_reals_are_rejected() {
    for (vr, value, needle) in [
        (vr::TAU, f64::NAN, "value NaN for variable 'tau' is not finite"),
        (vr::TAU, f64::INFINITY, "value inf for variable 'tau' is not finite"),
        (vr::TAU, 2000.0, "value 2000.0 for variable 'tau' is outside [0.0, 1000.0] s"),
        (vr::TAU, -1.0, "value -1.0 for variable 'tau' is outside [0.0, 1000.0] s"),
    ] {
        let f = Fmu::new(false);
        assert_eq!(f.set_real(vr, value), Error, "{needle}");
        f.assert_logged(Error, needle);
    }
    // An Integer outside [min, max].
    let f = Fmu::new(false);
    assert_eq!(unsafe { fmi2SetInteger(f.c, &vr::SUBSTEPS, 1, &0) }, Error);
    f.assert_logged(Error, "value 0 for variable 'substeps' is outside [1, 100]");
    // Between steps, too; a rejected call changes nothing, not even the valid values.
    let f = Fmu::initialized();
    let vrs = [vr::U, vr::GAIN];
    let values = [0.5, f64::NAN];
    assert_eq!(unsafe { fmi2SetReal(f.c, vrs.as_ptr(), 2, values.as_ptr()) }, Error);
    f.assert_logged(Error, "value NaN for variable 'gain' is not finite (vr 6)");
    assert_eq!(f.real(vr::U), 0.0);
}

#[test]
fn model_setter_error_is_reported() {
    let f = Fmu::new(false);
    assert_eq!(f.set_real(vr::TAU, 0.0), Error);
    f.assert_logged(Error, "fmi2SetReal: setting 'tau' (vr 5) to 0.0 failed: tau must be > 0, got 0");
}

#[test]
fn unknown_value_references_and_type_mismatches() {
    let f = Fmu::initialized();
    assert_eq!(f.get_real(99).0, Error);
    f.assert_logged(Error, "fmi2GetReal: unknown value reference 99");

    let f = Fmu::initialized();
    assert_eq!(f.get_real(vr::STEPS).0, Error);
    f.assert_logged(Error, "value reference 4 is the Integer variable 'steps', not a Real variable");

    let f = Fmu::initialized();
    let mut i = 0;
    assert_eq!(unsafe { fmi2GetInteger(f.c, &vr::Y, 1, &mut i) }, Error);
    f.assert_logged(Error, "value reference 2 is the Real variable 'y', not a Integer variable");

    let f = Fmu::initialized();
    assert_eq!(unsafe { fmi2SetBoolean(f.c, &vr::U, 1, &fmi2True) }, Error);
    f.assert_logged(Error, "fmi2SetBoolean: value reference 0 is the Real variable 'u'");

    let f = Fmu::initialized();
    let mut s: fmi2String = null();
    assert_eq!(unsafe { fmi2GetString(f.c, &0, 1, &mut s) }, Error);
    f.assert_logged(Error, "fmi2GetString: unknown value reference 0 (the model has no String variables)");

    let f = Fmu::initialized();
    let v = c"x".as_ptr();
    assert_eq!(unsafe { fmi2SetString(f.c, &vr::U, 1, &v) }, Error);
    f.assert_logged(Error, "fmi2SetString: unknown value reference 0");
}

#[test]
fn empty_calls_with_null_arrays_are_ok_and_null_data_is_an_error() {
    let f = Fmu::initialized();
    unsafe {
        assert_eq!(fmi2GetReal(f.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2GetInteger(f.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2GetBoolean(f.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2GetString(f.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetReal(f.c, null(), 0, null()), OK);
        assert_eq!(fmi2SetInteger(f.c, null(), 0, null()), OK);
        assert_eq!(fmi2SetBoolean(f.c, null(), 0, null()), OK);
        assert_eq!(fmi2SetString(f.c, null(), 0, null()), OK);
    }
    assert!(f.take_log().is_empty());
    assert_eq!(unsafe { fmi2GetReal(f.c, &vr::Y, 1, null_mut()) }, Error);
    f.assert_logged(Error, "fmi2GetReal: value is NULL");
    let f = Fmu::initialized();
    assert_eq!(unsafe { fmi2SetReal(f.c, null(), 1, &1.0) }, Error);
    f.assert_logged(Error, "fmi2SetReal: vr is NULL");
    let f = Fmu::initialized();
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, null_mut()) }, Error);
    f.assert_logged(Error, "fmi2GetFMUstate: FMUstate is NULL");
    let f = Fmu::initialized();
    assert_eq!(unsafe { fmi2GetRealStatus(f.c, fmi2StatusKind::LastSuccessfulTime, null_mut()) }, Error);
    f.assert_logged(Error, "fmi2GetRealStatus: value is NULL");
}

#[test]
fn null_component_is_an_error_and_free_of_null_is_a_no_op() {
    unsafe {
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 1.0, 0), Error);
        assert_eq!(fmi2SetReal(null_mut(), null(), 0, null()), Error);
        assert_eq!(fmi2Reset(null_mut()), Error);
        assert_eq!(fmi2SetDebugLogging(null_mut(), 1, 0, null()), Error);
        fmi2FreeInstance(null_mut());
        // A pointer to something that is not an instance.
        let mut junk = [0u64; 64];
        assert_eq!(fmi2Terminate(junk.as_mut_ptr().cast()), Error);
        fmi2FreeInstance(junk.as_mut_ptr().cast());
    }
}

#[test]
fn setters_follow_the_state_rules() {
    // Outputs, locals and calculated parameters are never settable.
    let f = Fmu::new(false);
    for (vr, name) in [(vr::Y, "y"), (vr::RATE, "rate"), (vr::DYDT, "dydt")] {
        unsafe { fmi2Reset(f.c) };
        assert_eq!(f.set_real(vr, 1.0), Error);
        f.assert_logged(Error, &format!("variable '{name}' (vr {vr}"));
    }
    // Between steps: inputs and tunable parameters only.
    let f = Fmu::initialized();
    assert_eq!(f.set_real(vr::U, 1.0), OK);
    assert_eq!(f.set_real(vr::GAIN, 2.0), OK);
    assert_eq!(unsafe { fmi2SetBoolean(f.c, &vr::ENABLE, 1, &fmi2False) }, OK);
    assert!(!f.boolean(vr::ENABLE));
    assert_eq!(f.set_real(vr::TAU, 3.0), Error);
    f.assert_logged(
        Error,
        "fmi2SetReal: variable 'tau' (vr 5, causality parameter, variability fixed, initial exact) cannot be set in state StepComplete",
    );
    let f = Fmu::initialized();
    assert_eq!(unsafe { fmi2SetInteger(f.c, &vr::SUBSTEPS, 1, &5) }, Error);
    // Nothing is settable after terminate.
    let f = Fmu::initialized();
    unsafe { fmi2Terminate(f.c) };
    assert_eq!(f.set_real(vr::U, 1.0), Error);
    f.assert_logged(Error, "fmi2SetReal: not allowed in state Terminated");
}

#[test]
fn do_step_checks_its_arguments() {
    let cases: [(f64, f64, &str); 7] = [
        (0.5, 0.1, "currentCommunicationPoint = 0.5 s is not the current communication point 0.0 s"),
        (-0.1, 0.1, "is not the current communication point"),
        (f64::NAN, 0.1, "currentCommunicationPoint = NaN"),
        (0.0, 0.0, "communicationStepSize = 0.0 s must be finite and positive"),
        (0.0, -0.1, "communicationStepSize = -0.1 s must be finite and positive"),
        (0.0, f64::NAN, "communicationStepSize = NaN s must be finite and positive"),
        (0.0, 20.0, "the step would end at 20.0 s, after the stop time 10.0 s"),
    ];
    for (t, h, needle) in cases {
        let f = Fmu::initialized();
        assert_eq!(f.step(t, h), Error, "{needle}");
        f.assert_logged(Error, needle);
    }
    // Rounding of the importer's time is tolerated; the time then follows the importer.
    let f = Fmu::initialized();
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(f.step(0.1 + 1e-12, 0.2), OK);
    assert_eq!(f.step(0.3 + 1e-12, 0.1), OK);
    // The stop time itself can be reached (with rounding).
    let f = Fmu::initialized();
    let mut t = 0.0;
    for _ in 0..100 {
        assert_eq!(f.step(t, 0.1), OK, "t = {t}");
        t += 0.1;
    }
    assert!((t - 10.0).abs() < 1e-9);
}

#[test]
fn discarded_step_and_status_functions() {
    let f = Fmu::initialized();
    assert_eq!(f.step(0.0, 0.5), OK);
    assert_eq!(f.set_real(vr::U, 2.0 * DISCARD_INPUT), OK);
    assert_eq!(f.step(0.5, 0.5), Discard);
    f.assert_logged(Discard, "fmi2DoStep: step from 0.5 s by 0.5 s discarded: input u = 2000 m is too large");
    let mut time = 0.0;
    assert_eq!(unsafe { fmi2GetRealStatus(f.c, fmi2StatusKind::LastSuccessfulTime, &mut time) }, OK);
    assert_eq!(time, 0.5);
    let mut terminated = 7;
    assert_eq!(unsafe { fmi2GetBooleanStatus(f.c, fmi2StatusKind::Terminated, &mut terminated) }, OK);
    assert_eq!(terminated, fmi2False);
    let mut i = 0;
    assert_eq!(unsafe { fmi2GetIntegerStatus(f.c, fmi2StatusKind::LastSuccessfulTime, &mut i) }, Discard);
    assert_eq!(unsafe { fmi2GetRealStatus(f.c, fmi2StatusKind::Terminated, &mut time) }, Discard);
    assert_eq!(f.real(vr::Y), f.real(vr::Y), "getters work in StepFailed");
    f.take_log();
    // No new step after a discarded one.
    assert_eq!(f.step(0.5, 0.5), Error);
    f.assert_logged(Error, "fmi2DoStep: not allowed in state StepFailed");

    let f = Fmu::initialized();
    f.set_real(vr::U, 2.0 * DISCARD_INPUT);
    assert_eq!(f.step(0.0, 0.5), Discard);
    assert_eq!(unsafe { fmi2Terminate(f.c) }, OK, "terminate after a discarded step");

    // FMI 2.0.4, 4.2.3: a status that cannot be retrieved is fmi2Discard, and the instance
    // stays usable.
    let f = Fmu::initialized();
    let mut status = OK;
    assert_eq!(unsafe { fmi2GetStatus(f.c, fmi2StatusKind::DoStepStatus, &mut status) }, Discard);
    f.assert_logged(Discard, "fmi2GetStatus: fmi2DoStepStatus is not available: there are no asynchronous steps");
    let mut s: fmi2String = null();
    assert_eq!(unsafe { fmi2GetStringStatus(f.c, fmi2StatusKind::PendingStatus, &mut s) }, Discard);
    assert_eq!(unsafe { fmi2GetStatus(f.c, fmi2StatusKind::PendingStatus, &mut status) }, Discard);
    assert_eq!(f.step(0.0, 0.5), OK, "the instance is still usable");
    let f = Fmu::new(false);
    assert_eq!(unsafe { fmi2GetRealStatus(f.c, fmi2StatusKind::LastSuccessfulTime, &mut time) }, Error);
    f.assert_logged(Error, "fmi2GetRealStatus: not allowed in state Instantiated");
}

#[test]
fn model_warnings_are_always_logged_and_give_fmi2_warning() {
    let f = Fmu::initialized();
    assert_eq!(f.set_real(vr::U, 2.0 * WARN_INPUT), OK);
    assert_eq!(f.step(0.0, 0.1), Warning);
    f.assert_logged(Warning, "fmi2DoStep: input u = 200 m is large");
    assert_eq!(f.step(0.1, 0.1), Warning, "a warning does not stop the simulation");
}

#[test]
fn reset_restores_the_start_values() {
    let f = Fmu::new(false);
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 2.0, 0, 0.0), OK);
        assert_eq!(f.set_real(vr::TAU, 3.0), OK);
        assert_eq!(fmi2SetInteger(f.c, &vr::SUBSTEPS, 1, &4), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    assert_eq!(f.set_real(vr::U, 1.0), OK);
    assert_eq!(f.step(2.0, 0.5), OK);
    assert!(f.real(vr::Y) > 0.0);
    assert_eq!(unsafe { fmi2Reset(f.c) }, OK);
    assert_eq!(f.get_real(vr::Y).0, Error, "back in Instantiated");
    unsafe { fmi2Reset(f.c) };
    f.take_log();
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
    }
    assert_eq!(f.real(vr::TAU), 1.0);
    assert_eq!(f.real(vr::U), 0.0);
    assert_eq!(f.integer(vr::SUBSTEPS), 10);
    assert_eq!(f.integer(vr::STEPS), 0);
    unsafe { assert_eq!(fmi2ExitInitializationMode(f.c), OK) };
    assert_eq!(f.step(2.0, 0.1), Error, "the start time is 0 again after reset");
    unsafe { fmi2Reset(f.c) };
    unsafe {
        fmi2EnterInitializationMode(f.c);
        fmi2ExitInitializationMode(f.c);
    }
    assert_eq!(f.step(0.0, 0.1), OK);
}

#[test]
fn fmu_state_round_trip() {
    let f = Fmu::initialized();
    f.set_real(vr::U, 1.0);
    for k in 0..5 {
        assert_eq!(f.step(f64::from(k) * 0.1, 0.1), OK);
    }
    let mut state: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut state) }, OK);
    assert!(!state.is_null());
    let y5 = f.real(vr::Y);
    for k in 5..10 {
        assert_eq!(f.step(f64::from(k) * 0.1, 0.1), OK);
    }
    let y10 = f.real(vr::Y);
    assert_ne!(y5, y10);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, state) }, OK);
    assert_eq!(f.real(vr::Y), y5);
    assert_eq!(f.integer(vr::STEPS), 5);
    // Time is restored, too: the next step starts at 0.5 s.
    assert_eq!(f.step(0.5, 0.1), OK);
    // Restoring out of StepFailed resumes the simulation.
    f.set_real(vr::U, 2.0 * DISCARD_INPUT);
    assert_eq!(f.step(0.6, 0.1), Discard);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, state) }, OK);
    assert_eq!(f.step(0.5, 0.1), OK, "u was restored to 1, state to StepComplete");
    // Overwriting an existing state keeps the pointer.
    let before = state;
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut state) }, OK);
    assert_eq!(state, before);
    assert_eq!(unsafe { fmi2FreeFMUstate(f.c, &mut state) }, OK);
    assert!(state.is_null());
    assert_eq!(unsafe { fmi2FreeFMUstate(f.c, &mut state) }, OK, "freeing NULL is ignored");
    f.take_log();
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, before) }, Error);
    f.assert_logged(Error, "was not created by this instance or has been freed");
    // States left allocated are freed with the instance (checked by leak-free drop).
    let mut leftover: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut leftover) }, OK);
}

#[test]
fn panic_in_the_model_is_fatal_and_logged() {
    let f = Fmu::initialized();
    assert_eq!(f.set_real(vr::U, PANIC_INPUT), Fatal);
    let log = f.take_log();
    assert!(
        log.iter().any(|(s, c, m)| *s == Fatal
            && c == "logStatusFatal"
            && m.contains("fmi2SetReal: the model panicked: the toy panics on u = 666")),
        "{log:?}"
    );
    assert_eq!(f.step(0.0, 0.1), Error);
    f.assert_logged(Error, "fmi2DoStep: not allowed in state Fatal");
    assert_eq!(unsafe { fmi2Reset(f.c) }, Error, "no way back from Fatal");
    // fmi2FreeInstance in Drop still works.
}

#[test]
fn debug_logging_filters_categories() {
    let f = Fmu::new(false);
    unsafe {
        fmi2EnterInitializationMode(f.c);
        fmi2ExitInitializationMode(f.c);
    }
    assert!(f.take_log().is_empty(), "logging off: no calls, no model info");

    let calls = [c"logCalls".as_ptr()];
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, calls.as_ptr()) }, OK);
    assert_eq!(f.step(0.0, 0.1), OK);
    let log = f.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(log[0].0, OK);
    assert_eq!(log[0].1, "logCalls");
    assert!(
        log[0].2.starts_with("fmi2DoStep(currentCommunicationPoint = 0.0, communicationStepSize = 0.1"),
        "{}",
        log[0].2
    );

    // logEvents is still off: the model's info message of initialize is not sent.
    unsafe {
        fmi2Reset(f.c);
        fmi2EnterInitializationMode(f.c);
        fmi2ExitInitializationMode(f.c);
    }
    let log = f.take_log();
    assert!(log.iter().all(|r| r.1 == "logCalls"), "{log:?}");
    assert_eq!(log.len(), 3);

    // nCategories == 0: all categories.
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2False, 0, null()) }, OK);
    f.take_log();
    unsafe { fmi2Reset(f.c) };
    assert!(f.take_log().is_empty());
    let events = [c"logEvents".as_ptr()];
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, events.as_ptr()) }, OK);
    unsafe {
        fmi2EnterInitializationMode(f.c);
        fmi2ExitInitializationMode(f.c);
    }
    let log = f.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!((log[0].0, log[0].1.as_str()), (OK, "logEvents"));
    assert_eq!(log[0].2, "initialized at t = 0 s with tau = 1 s");

    // logAll switches everything; errors are logged even with everything off.
    let all = [c"logAll".as_ptr()];
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, all.as_ptr()) }, OK);
    assert_eq!(f.step(0.1, 0.1), Error);
    let log = f.take_log();
    assert_eq!(log.iter().map(|r| r.1.as_str()).collect::<Vec<_>>(), ["logCalls", "logStatusError"]);
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2False, 1, all.as_ptr()) }, OK);
    f.take_log();
    assert_eq!(unsafe { fmi2DoStep(f.c, 0.0, 0.1, 0) }, Error);
    assert_eq!(f.take_log().len(), 1, "the error only");

    // Unknown categories are an error (and the message escapes # and %).
    let bad = [c"logCalls".as_ptr(), c"log#1%d".as_ptr()];
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 2, bad.as_ptr()) }, Error);
    f.assert_logged(Error, "fmi2SetDebugLogging: unknown log category 'log##1%%d'");
    let with_null = [null::<c_char>()];
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, with_null.as_ptr()) }, Error);
}

#[test]
fn logging_on_at_instantiation_traces_every_call() {
    let f = Fmu::new(true);
    let log = f.take_log();
    assert_eq!(log.len(), 1);
    assert!(
        log[0].2.starts_with("fmi2Instantiate(instanceName = Some(\"toy1\"), fmuType = fmi2CoSimulation"),
        "{log:?}"
    );
    let (s, _) = f.get_real(vr::U);
    assert_eq!(s, Error);
    let log = f.take_log();
    assert_eq!(log.len(), 2);
    assert_eq!(log[0].2, "fmi2GetReal(vr = [0])");
}

/// Serialize at 0.5 s in one instance, deserialize into another, continue: the same bits as
/// the uninterrupted run. Bad blobs are refused with fmi2Error and a message.
#[test]
fn serialized_fmu_states_resume_bit_exactly_in_another_instance() {
    let run = |f: &Fmu, from: u32, to: u32| {
        for k in from..to {
            assert_eq!(f.step(f64::from(k) * 0.1, 0.1), OK);
        }
    };
    let a = Fmu::initialized();
    a.set_real(vr::U, 1.0);
    run(&a, 0, 5);
    let mut state: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(a.c, &mut state) }, OK);
    let mut size = 0;
    assert_eq!(unsafe { fmi2SerializedFMUstateSize(a.c, state, &mut size) }, OK);
    let mut blob = vec![0u8; size];
    assert_eq!(unsafe { fmi2SerializeFMUstate(a.c, state, blob.as_mut_ptr().cast(), size) }, OK);
    run(&a, 5, 10);

    let b = Fmu::new(false);
    let mut restored: fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(b.c, blob.as_ptr().cast(), size, &mut restored) },
        OK,
        "{:?}",
        b.take_log()
    );
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, OK);
    assert_eq!(b.integer(vr::STEPS), 5);
    run(&b, 5, 10);
    assert_eq!(b.real(vr::Y).to_bits(), a.real(vr::Y).to_bits());
    assert_eq!(unsafe { fmi2FreeFMUstate(b.c, &mut restored) }, OK);
    assert_eq!(unsafe { fmi2SerializeFMUstate(a.c, state, blob.as_mut_ptr().cast(), size - 1) }, Error);
    a.assert_logged(Error, "but the serialized FMU state has");

    let mut corrupted = blob.clone();
    *corrupted.last_mut().unwrap() ^= 0x40;
    for (bad, needle) in [
        (&blob[..size / 2], "corrupted or truncated"),
        (&blob[..4], "truncated"),
        (&corrupted[..], "checksum mismatch"),
        (&b"not a state at all"[..], "wrong magic"),
    ] {
        let c = Fmu::new(false);
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(unsafe { fmi2DeSerializeFMUstate(c.c, bad.as_ptr().cast(), bad.len(), &mut s) }, Error, "{needle}");
        c.assert_logged(Error, needle);
        assert!(s.is_null());
    }
}

#[test]
fn unsupported_functions_are_errors() {
    type Call = fn(fmi2Component) -> fmi2Status;
    let calls: [(Call, &str); 4] = [
        (
            |c| unsafe { fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()) },
            "fmi2GetDirectionalDerivative: not supported",
        ),
        (
            |c| unsafe { fmi2SetRealInputDerivatives(c, null(), 0, null(), null()) },
            "fmi2SetRealInputDerivatives: not supported",
        ),
        (
            |c| unsafe { fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut()) },
            "fmi2GetRealOutputDerivatives: not supported",
        ),
        (|c| unsafe { fmi2CancelStep(c) }, "fmi2CancelStep: not supported"),
    ];
    for (call, needle) in calls {
        let f = Fmu::initialized();
        assert_eq!(call(f.c), Error, "{needle}");
        f.assert_logged(Error, needle);
    }
}

#[test]
fn null_logger_is_never_called() {
    let callbacks = CallbackFunctions {
        logger: None,
        allocate_memory: null(),
        free_memory: null(),
        step_finished: null(),
        component_environment: null_mut(),
    };
    let c = unsafe {
        fmi2Instantiate(
            c"toy1".as_ptr(),
            fmi2Type::CoSimulation,
            guid().as_ptr(),
            null(),
            (&callbacks as *const CallbackFunctions).cast(),
            0,
            1,
        )
    };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), Error);
        assert_eq!(fmi2Reset(c), OK);
        let vr = vr::U;
        assert_eq!(fmi2SetReal(c, &vr, 1, &PANIC_INPUT), Fatal);
        fmi2FreeInstance(c);
    }
    let wrong = c"{wrong}";
    let c = unsafe {
        fmi2Instantiate(
            c"toy1".as_ptr(),
            fmi2Type::CoSimulation,
            wrong.as_ptr(),
            null(),
            (&callbacks as *const CallbackFunctions).cast(),
            0,
            0,
        )
    };
    assert!(c.is_null());
}

#[test]
fn two_instances_are_independent() {
    let a = Fmu::initialized();
    let b = Fmu::initialized();
    a.set_real(vr::U, 1.0);
    assert_eq!(a.step(0.0, 1.0), OK);
    assert_eq!(b.step(0.0, 1.0), OK);
    assert!(a.real(vr::Y) > 0.5);
    assert_eq!(b.real(vr::Y), 0.0);
    assert_eq!(a.step(0.0, 1.0), Error, "a is at 1 s");
    assert_eq!(b.step(1.0, 1.0), OK, "b is unaffected by a's error");
}
