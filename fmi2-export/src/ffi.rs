//! The C side: generic implementations of every FMI 2.0 common and Co-Simulation function.
//!
//! [`export_fmi2!`](crate::export_fmi2) generates the `#[no_mangle]` symbols in the cdylib,
//! each a one-line call of a function here. These functions
//!
//! * check the component pointer (NULL or not made by this layer → `fmi2Error`),
//! * turn `(pointer, length)` pairs into slices (`n == 0` accepts NULL; NULL with `n > 0`
//!   → `fmi2Error`, logged),
//! * call the [`Instance`] method inside `catch_unwind`: no panic crosses the C boundary; a
//!   panic is logged with `fmi2Fatal`, puts the instance into state Fatal and returns
//!   `fmi2Fatal` (`fmi2Instantiate` returns NULL).
//!
//! # Safety
//!
//! All functions are `unsafe`: the caller (the importer, through the generated symbols)
//! must pass pointers that are valid as the FMI 2.0 standard requires.

use std::borrow::Cow;
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use fmi_rs::fmi2::types::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2ComponentEnvironment, fmi2FMUstate, fmi2False,
    fmi2Integer, fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2True, fmi2Type, fmi2ValueReference,
};

use crate::instance::{Instance, Outcome, Value, panic_message, status};
use crate::logger::{Category, Logger, escape_message};
use crate::model::Model;

/// `fmi2GetTypesPlatform`: `"default"`.
pub fn get_types_platform() -> fmi2String {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
pub fn get_version() -> fmi2String {
    c"2.0".as_ptr()
}

/// The logger callback of the C API as C declares it (variadic: `message` is a printf
/// format). `fmi_rs` declares it without the `...`; calling with the fixed arguments only
/// is ABI-compatible with both.
pub type CLogger = unsafe extern "C" fn(
    component_environment: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    ...
);

/// `fmi2CallbackFunctions` with a nullable logger (an importer may pass NULL, which a Rust
/// function pointer cannot hold) and opaque memory callbacks (the layer never uses them:
/// `canNotUseMemoryManagementFunctions="true"`).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    pub logger: Option<CLogger>,
    pub allocate_memory: *const c_void,
    pub free_memory: *const c_void,
    pub step_finished: *const c_void,
    pub component_environment: fmi2ComponentEnvironment,
}

const _: () = {
    assert!(size_of::<CallbackFunctions>() == size_of::<fmi2CallbackFunctions>());
    assert!(align_of::<CallbackFunctions>() == align_of::<fmi2CallbackFunctions>());
};

/// The logger of an instance that calls the importer's callback (`functions` copied by the
/// caller): messages escaped for the printf format and the `#r12#` references, as C strings.
fn c_logger(functions: &CallbackFunctions, instance_name: &str) -> Logger {
    let Some(logger) = functions.logger else { return Logger::silent(instance_name) };
    let environment = functions.component_environment;
    let name = CString::new(instance_name.replace('\0', "\\0")).unwrap_or_default();
    Logger::from_fn(instance_name, move |status, category, message| {
        let text = CString::new(escape_message(message)).unwrap_or_default();
        let category = Category::by_name(category).map_or(c"logEvents", Category::c_name);
        // SAFETY: the importer guarantees that its logger may be called with its environment
        // and NUL-terminated strings until fmi2FreeInstance.
        unsafe { logger(environment, name.as_ptr(), status, category.as_ptr(), text.as_ptr()) }
    })
}

/// A C string argument; `None` for NULL. Invalid UTF-8 is replaced (U+FFFD).
unsafe fn opt_str<'a>(s: fmi2String) -> Option<Cow<'a, str>> {
    if s.is_null() { None } else { Some(unsafe { CStr::from_ptr(s) }.to_string_lossy()) }
}

/// An input array; `n == 0` gives an empty slice whatever the pointer.
unsafe fn input<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// An output array; `n == 0` gives an empty slice whatever the pointer.
unsafe fn output<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// The instance behind `c`, if it looks like one of ours.
unsafe fn instance<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    let instance = unsafe { c.cast::<Instance<M>>().as_mut()? };
    instance.is_valid().then_some(instance)
}

/// Runs `body` on the instance behind `c`, converting a panic into `fmi2Fatal`.
unsafe fn with<M: Model>(
    c: fmi2Component,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    if unsafe { instance::<M>(c) }.is_none() {
        // Nothing to log with: there is no (valid) instance and hence no logger.
        return fmi2Status::Error;
    }
    let p = c.cast::<Instance<M>>();
    // SAFETY: `p` was checked above; the FMI standard forbids concurrent calls on one
    // instance, so this is the only reference.
    match catch_unwind(AssertUnwindSafe(|| body(unsafe { &mut *p }))) {
        Ok(outcome) => status(outcome),
        Err(payload) => {
            // Reporting calls the importer's logger (or a Rust closure): guard it as well.
            let _ = catch_unwind(AssertUnwindSafe(|| unsafe { &mut *p }.panicked(function, &*payload)));
            fmi2Status::Fatal
        }
    }
}

/// Logs `what is NULL` as an error.
fn null(instance: &mut Instance<impl Model>, function: &str, what: &str) -> Outcome {
    Err(instance.fail(function, format!("{what} is NULL")))
}

// --------------------------------------------------------------------- common functions

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    unsafe {
        with::<M>(c, F, |i| {
            let Some(pointers) = input(categories, n_categories) else { return null(i, F, "categories") };
            let mut names = Vec::with_capacity(pointers.len());
            for &p in pointers {
                match opt_str(p) {
                    Some(name) => names.push(name),
                    None => return null(i, F, "an entry of categories"),
                }
            }
            let names: Vec<&str> = names.iter().map(|n| n.as_ref()).collect();
            i.set_debug_logging(logging_on != fmi2False, &names)
        })
    }
}

/// `fmi2Instantiate`. Returns NULL (after logging why, if a logger was given) for a NULL
/// instance name, a Model Exchange request, a GUID that is not [`crate::xml::guid`] of `M`,
/// a failing `M::new` or a panic.
///
/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    const F: &str = "fmi2Instantiate";
    if functions.is_null() {
        return ptr::null_mut();
    }
    // SAFETY: same layout (checked at compile time in `instance`); the copy is kept, so the
    // importer's struct need not outlive this call.
    let callbacks = unsafe { functions.cast::<CallbackFunctions>().read() };
    let name = unsafe { opt_str(instance_name) };
    let shown_name = name.as_deref().unwrap_or("");
    let result = catch_unwind(AssertUnwindSafe(|| {
        let guid = unsafe { opt_str(fmu_guid) };
        let resources = unsafe { opt_str(fmu_resource_location) };
        Instance::<M>::instantiate(
            name.as_deref(),
            fmu_type,
            guid.as_deref(),
            resources.as_deref(),
            c_logger(&callbacks, shown_name),
            logging_on != fmi2False,
        )
    }));
    match result {
        Ok(Some(instance)) => Box::into_raw(instance).cast(),
        Ok(None) => ptr::null_mut(),
        Err(payload) => {
            let _ = catch_unwind(AssertUnwindSafe(|| {
                let message = format!("{F}: the model panicked: {}", panic_message(&*payload));
                c_logger(&callbacks, shown_name).log(fmi2Status::Fatal, Category::StatusFatal, &message);
            }));
            ptr::null_mut()
        }
    }
}

/// `fmi2FreeInstance`: NULL (or a pointer not made by this layer) is ignored.
///
/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    const F: &str = "fmi2FreeInstance";
    let Some(instance) = (unsafe { instance::<M>(c) }) else { return };
    let logger = instance.take_logger();
    if logger.enabled(Category::Calls) {
        logger.log(fmi2Status::Ok, Category::Calls, &format!("{F}()"));
    }
    instance.invalidate();
    // SAFETY: made by Box::into_raw in `instantiate`; the importer does not use it again.
    let boxed = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
    if let Err(payload) = catch_unwind(AssertUnwindSafe(move || drop(boxed))) {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            let message = format!("{F}: the model panicked while being dropped: {}", panic_message(&*payload));
            logger.log(fmi2Status::Fatal, Category::StatusFatal, &message);
        }));
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2SetupExperiment", |i| {
            i.setup_experiment(
                (tolerance_defined != fmi2False).then_some(tolerance),
                start_time,
                (stop_time_defined != fmi2False).then_some(stop_time),
            )
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2EnterInitializationMode", |i| i.enter_initialization_mode()) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode()) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2Terminate", |i| i.terminate()) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2Reset", |i| i.reset()) }
}

// --------------------------------------------------------------------- get / set

/// fmi2Get<Type> of the model's value type `T`, written to the importer's array of `C`.
unsafe fn get<M: Model, T: Value<M>, C>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut C,
    to_c: fn(T) -> C,
) -> fmi2Status {
    let f = T::GET.name();
    unsafe {
        with::<M>(c, f, |i| {
            let Some(vr) = input(vr, nvr) else { return null(i, f, "vr") };
            let Some(value) = output(value, nvr) else { return null(i, f, "value") };
            let mut values = vec![T::default(); nvr];
            let status = i.get(vr, &mut values)?;
            for (out, v) in value.iter_mut().zip(values) {
                *out = to_c(v);
            }
            Ok(status)
        })
    }
}

/// fmi2Set<Type> of the model's value type `T`, read from the importer's array of `C`.
unsafe fn set<M: Model, T: Value<M>, C: Copy>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const C,
    from_c: fn(C) -> T,
) -> fmi2Status {
    let f = T::SET.name();
    unsafe {
        with::<M>(c, f, |i| {
            let Some(vr) = input(vr, nvr) else { return null(i, f, "vr") };
            let Some(value) = input(value, nvr) else { return null(i, f, "value") };
            let values: Vec<T> = value.iter().map(|&v| from_c(v)).collect();
            i.set(vr, &values)
        })
    }
}

fn to_fmi2_boolean(v: bool) -> fmi2Boolean {
    if v { fmi2True } else { fmi2False }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe { get::<M, f64, _>(c, vr, nvr, value, |v| v) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe { get::<M, i32, _>(c, vr, nvr, value, |v| v) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe { get::<M, bool, _>(c, vr, nvr, value, to_fmi2_boolean) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe { set::<M, f64, _>(c, vr, nvr, value, |v| v) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe { set::<M, i32, _>(c, vr, nvr, value, |v| v) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe { set::<M, bool, _>(c, vr, nvr, value, |v| v != fmi2False) }
}

/// The layer has no String variables: the calls check their arguments and refuse every
/// value reference.
///
/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    unsafe {
        with::<M>(c, F, |i| {
            let Some(vr) = input(vr, nvr) else { return null(i, F, "vr") };
            if output(value, nvr).is_none() {
                return null(i, F, "value");
            }
            i.get_string(vr)
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetString";
    unsafe {
        with::<M>(c, F, |i| {
            let Some(vr) = input(vr, nvr) else { return null(i, F, "vr") };
            if input(value, nvr).is_none() {
                return null(i, F, "value");
            }
            i.set_string(vr)
        })
    }
}

// --------------------------------------------------------------------- FMU state

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    unsafe {
        with::<M>(c, F, |i| match state.as_mut() {
            Some(state) => i.get_fmu_state(state),
            None => null(i, F, "FMUstate"),
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe { with::<M>(c, "fmi2SetFMUstate", |i| i.set_fmu_state(state)) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    unsafe {
        with::<M>(c, F, |i| match state.as_mut() {
            Some(state) => i.free_fmu_state(state),
            None => null(i, F, "FMUstate"),
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    unsafe {
        with::<M>(c, F, |i| match size.as_mut() {
            Some(size) => i.serialized_fmu_state_size(state, size),
            None => null(i, F, "size"),
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    unsafe {
        with::<M>(c, F, |i| match output(bytes.cast::<u8>(), size) {
            Some(out) => i.serialize_fmu_state(state, out),
            None => null(i, F, "serializedState"),
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    unsafe {
        with::<M>(c, F, |i| {
            let Some(bytes) = input(bytes.cast::<u8>(), size) else { return null(i, F, "serializedState") };
            match state.as_mut() {
                Some(state) => i.deserialize_fmu_state(bytes, state),
                None => null(i, F, "FMUstate"),
            }
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    _unknown: *const fmi2ValueReference,
    _n_unknown: usize,
    _known: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    unsafe {
        with::<M>(c, F, |i| i.not_supported(F, "directional derivatives (providesDirectionalDerivative=\"false\")"))
    }
}

// --------------------------------------------------------------------- Co-Simulation

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    unsafe { with::<M>(c, F, |i| i.not_supported(F, "input derivatives (canInterpolateInputs=\"false\")")) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    unsafe { with::<M>(c, F, |i| i.not_supported(F, "output derivatives (maxOutputDerivativeOrder=\"0\")")) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2DoStep", |i| {
            i.do_step(
                current_communication_point,
                communication_step_size,
                no_set_fmu_state_prior_to_current_point != fmi2False,
            )
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2CancelStep";
    unsafe { with::<M>(c, F, |i| i.not_supported(F, "cancelling steps (steps are never asynchronous)")) }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_status<M: Model>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    const F: &str = "fmi2GetStatus";
    unsafe {
        with::<M>(c, F, |i| match value.as_mut() {
            Some(v) => i.get_status(s, v),
            None => null(i, F, "value"),
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    unsafe {
        with::<M>(c, F, |i| match value.as_mut() {
            Some(v) => i.get_real_status(s, v),
            None => null(i, F, "value"),
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_integer_status<M: Model>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
    const F: &str = "fmi2GetIntegerStatus";
    unsafe {
        with::<M>(c, F, |i| match value.as_mut() {
            Some(v) => i.get_integer_status(s, v),
            None => null(i, F, "value"),
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_boolean_status<M: Model>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    unsafe {
        with::<M>(c, F, |i| {
            let Some(out) = value.as_mut() else { return null(i, F, "value") };
            let mut v = false;
            let status = i.get_boolean_status(s, &mut v)?;
            *out = to_fmi2_boolean(v);
            Ok(status)
        })
    }
}

/// # Safety
/// As the FMI 2.0 standard requires of the importer (see the [module](self) documentation).
pub unsafe fn get_string_status<M: Model>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
    const F: &str = "fmi2GetStringStatus";
    unsafe {
        with::<M>(c, F, |i| match value.as_mut() {
            Some(v) => i.get_string_status(s, v as &mut *const c_char),
            None => null(i, F, "value"),
        })
    }
}

/// Generates every FMI 2.0 common and Co-Simulation function for the model type `$model`
/// (which implements [`Model`](crate::Model)) in the calling crate, normally a `cdylib`:
///
/// ```ignore
/// fmi2_export::export_fmi2!(my_model::Plant);
/// ```
///
/// The functions are `#[unsafe(no_mangle)] pub unsafe extern "C"`, in a generated module
/// `fmi2_functions` (so that the calling crate's names do not mix with the FMI types), and
/// each signature is checked at compile time against the `fmi2XxxTYPE` of `fmi-rs`
/// (through the re-export `fmi2_export::fmi_rs`: the calling crate needs no dependency of
/// its own). Invoke it once per shared library.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[doc(hidden)]
        type __Fmi2ExportModel = $model;

        /// The FMI 2.0 functions of the model, generated by `fmi2_export::export_fmi2!`.
        pub mod fmi2_functions {
        use $crate::fmi_rs::fmi2::types::*;
        use super::__Fmi2ExportModel as M;

        $crate::__fmi2_fn!(fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE() -> fmi2String
            => $crate::ffi::get_types_platform());
        $crate::__fmi2_fn!(fmi2GetVersion: fmi2GetVersionTYPE() -> fmi2String
            => $crate::ffi::get_version());
        $crate::__fmi2_fn!(fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status
            => $crate::ffi::set_debug_logging::<M>(c, on, n, cats));
        $crate::__fmi2_fn!(fmi2Instantiate: fmi2InstantiateTYPE(name: fmi2String, ty: fmi2Type, guid: fmi2String, res: fmi2String, f: *const fmi2CallbackFunctions, vis: fmi2Boolean, on: fmi2Boolean) -> fmi2Component
            => $crate::ffi::instantiate::<M>(name, ty, guid, res, f, vis, on));
        $crate::__fmi2_fn!(fmi2FreeInstance: fmi2FreeInstanceTYPE(c: fmi2Component) -> ()
            => $crate::ffi::free_instance::<M>(c));
        $crate::__fmi2_fn!(fmi2SetupExperiment: fmi2SetupExperimentTYPE(c: fmi2Component, tol_def: fmi2Boolean, tol: fmi2Real, start: fmi2Real, stop_def: fmi2Boolean, stop: fmi2Real) -> fmi2Status
            => $crate::ffi::setup_experiment::<M>(c, tol_def, tol, start, stop_def, stop));
        $crate::__fmi2_fn!(fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE(c: fmi2Component) -> fmi2Status
            => $crate::ffi::enter_initialization_mode::<M>(c));
        $crate::__fmi2_fn!(fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE(c: fmi2Component) -> fmi2Status
            => $crate::ffi::exit_initialization_mode::<M>(c));
        $crate::__fmi2_fn!(fmi2Terminate: fmi2TerminateTYPE(c: fmi2Component) -> fmi2Status
            => $crate::ffi::terminate::<M>(c));
        $crate::__fmi2_fn!(fmi2Reset: fmi2ResetTYPE(c: fmi2Component) -> fmi2Status
            => $crate::ffi::reset::<M>(c));
        $crate::__fmi2_fn!(fmi2GetReal: fmi2GetRealTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status
            => $crate::ffi::get_real::<M>(c, vr, n, v));
        $crate::__fmi2_fn!(fmi2GetInteger: fmi2GetIntegerTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Integer) -> fmi2Status
            => $crate::ffi::get_integer::<M>(c, vr, n, v));
        $crate::__fmi2_fn!(fmi2GetBoolean: fmi2GetBooleanTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Boolean) -> fmi2Status
            => $crate::ffi::get_boolean::<M>(c, vr, n, v));
        $crate::__fmi2_fn!(fmi2GetString: fmi2GetStringTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2String) -> fmi2Status
            => $crate::ffi::get_string::<M>(c, vr, n, v));
        $crate::__fmi2_fn!(fmi2SetReal: fmi2SetRealTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status
            => $crate::ffi::set_real::<M>(c, vr, n, v));
        $crate::__fmi2_fn!(fmi2SetInteger: fmi2SetIntegerTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> fmi2Status
            => $crate::ffi::set_integer::<M>(c, vr, n, v));
        $crate::__fmi2_fn!(fmi2SetBoolean: fmi2SetBooleanTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> fmi2Status
            => $crate::ffi::set_boolean::<M>(c, vr, n, v));
        $crate::__fmi2_fn!(fmi2SetString: fmi2SetStringTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> fmi2Status
            => $crate::ffi::set_string::<M>(c, vr, n, v));
        $crate::__fmi2_fn!(fmi2GetFMUstate: fmi2GetFMUstateTYPE(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status
            => $crate::ffi::get_fmu_state::<M>(c, s));
        $crate::__fmi2_fn!(fmi2SetFMUstate: fmi2SetFMUstateTYPE(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status
            => $crate::ffi::set_fmu_state::<M>(c, s));
        $crate::__fmi2_fn!(fmi2FreeFMUstate: fmi2FreeFMUstateTYPE(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status
            => $crate::ffi::free_fmu_state::<M>(c, s));
        $crate::__fmi2_fn!(fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status
            => $crate::ffi::serialized_fmu_state_size::<M>(c, s, size));
        $crate::__fmi2_fn!(fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE(c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte, size: usize) -> fmi2Status
            => $crate::ffi::serialize_fmu_state::<M>(c, s, b, size));
        $crate::__fmi2_fn!(fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE(c: fmi2Component, b: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status
            => $crate::ffi::de_serialize_fmu_state::<M>(c, b, size, s));
        $crate::__fmi2_fn!(fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE(c: fmi2Component, u: *const fmi2ValueReference, nu: usize, k: *const fmi2ValueReference, nk: usize, dk: *const fmi2Real, du: *mut fmi2Real) -> fmi2Status
            => $crate::ffi::get_directional_derivative::<M>(c, u, nu, k, nk, dk, du));
        $crate::__fmi2_fn!(fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, o: *const fmi2Integer, v: *const fmi2Real) -> fmi2Status
            => $crate::ffi::set_real_input_derivatives::<M>(c, vr, n, o, v));
        $crate::__fmi2_fn!(fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, o: *const fmi2Integer, v: *mut fmi2Real) -> fmi2Status
            => $crate::ffi::get_real_output_derivatives::<M>(c, vr, n, o, v));
        $crate::__fmi2_fn!(fmi2DoStep: fmi2DoStepTYPE(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean) -> fmi2Status
            => $crate::ffi::do_step::<M>(c, t, h, no_prior));
        $crate::__fmi2_fn!(fmi2CancelStep: fmi2CancelStepTYPE(c: fmi2Component) -> fmi2Status
            => $crate::ffi::cancel_step::<M>(c));
        $crate::__fmi2_fn!(fmi2GetStatus: fmi2GetStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status
            => $crate::ffi::get_status::<M>(c, s, v));
        $crate::__fmi2_fn!(fmi2GetRealStatus: fmi2GetRealStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status
            => $crate::ffi::get_real_status::<M>(c, s, v));
        $crate::__fmi2_fn!(fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Integer) -> fmi2Status
            => $crate::ffi::get_integer_status::<M>(c, s, v));
        $crate::__fmi2_fn!(fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status
            => $crate::ffi::get_boolean_status::<M>(c, s, v));
        $crate::__fmi2_fn!(fmi2GetStringStatus: fmi2GetStringStatusTYPE(c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2String) -> fmi2Status
            => $crate::ffi::get_string_status::<M>(c, s, v));
        }
    };
}

/// One generated function and its compile-time signature check (used by `export_fmi2!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_fn {
    ($name:ident : $ty:ident ($($arg:ident : $argty:ty),*) -> $ret:ty => $body:expr) => {
        #[doc = concat!("FMI 2.0 `", stringify!($name), "`, generated by `fmi2_export::export_fmi2!`.")]
        ///
        /// # Safety
        ///
        /// The arguments must be valid as the FMI 2.0 standard requires.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, unused_unsafe, clippy::unused_unit)]
        pub unsafe extern "C" fn $name($($arg: $argty),*) -> $ret {
            unsafe { $body }
        }
        const _: $ty = $name;
    };
}
