//! One FMU instance: the FMI 2.0 Co-Simulation state machine around a [`Model`].
//!
//! [`Instance`] is safe Rust: the C layer ([`crate::ffi`]) turns pointers into slices and
//! calls the methods below, one per FMI function. Each method
//!
//! 1. traces the call (category `logCalls`, only when debug logging is on for it),
//! 2. checks that the call is allowed in the current [`State`] (FMI 2.0, section 4.2.4; the
//!    one table of [`crate::rules`]),
//! 3. checks its arguments (value references, types, finite values, min/max, ...),
//! 4. calls the model and forwards the model's [`Log`] entries.
//!
//! Every rejected call returns `fmi2Error` and logs why, e.g.
//! `fmi2DoStep: not allowed in state Instantiated`. As the standard defines `fmi2Error`
//! ("the simulation cannot be continued with this FMU instance"), the instance then is in
//! state [`State::Error`]; from there only getters (for debugging), `fmi2SetFMUstate`,
//! `fmi2Reset` and `fmi2FreeInstance` help. A panic inside the model (caught by the C layer)
//! puts it into [`State::Fatal`], where every call but `fmi2FreeInstance` is refused.
//!
//! Messages to the logger callback: errors, discards, warnings and fatal errors are always
//! sent, so that the user sees why a call failed; `logCalls` and `logEvents` (the model's
//! information messages) only when `fmi2SetDebugLogging` (or `loggingOn` of
//! `fmi2Instantiate`) enabled them.

use std::any::Any;
use std::collections::HashMap;
use std::ffi::c_char;
use std::fmt::{self, Debug};
use std::path::PathBuf;

use fmi_rs::fmi2::types::{fmi2FMUstate, fmi2Status, fmi2StatusKind, fmi2Type};

use crate::logger::{Category, LOG_CATEGORIES, Logger};

use crate::model::{Environment, Log, LogLevel, Model, ModelError, Severity};
use crate::rules::Function;
pub use crate::rules::State;
use crate::state;
use crate::variables::{Access, Causality, Getter, Initial, Setter, VarType, Variability, Variable, VariableTable};

use State::*;

/// How an FMI call ends: `Ok(status)` when it ran to its end, `Err(status)` when it stopped
/// early (a broken call rule, a refused argument, a model error), so that `?` ends a call.
/// Either way the importer gets the status ([`status`]).
pub type Outcome = Result<fmi2Status, fmi2Status>;

/// The status an importer gets for an outcome.
pub fn status(outcome: Outcome) -> fmi2Status {
    outcome.unwrap_or_else(|s| s)
}

/// Whether `var` may be set in `state` (FMI 2.0, table of section 4.2.4, notes 1, 3, 6):
/// * Instantiated: inputs and every non-constant variable with initial exact or approx;
/// * InitializationMode: inputs and every non-constant variable with initial exact;
/// * StepComplete: inputs and tunable parameters.
///
/// Outputs, locals and calculated parameters with initial calculated are never settable.
pub fn settable_in<M>(var: &Variable<M>, state: State) -> bool {
    if var.variability == Variability::Constant || !var.access.settable() {
        return false;
    }
    let input = var.causality == Causality::Input;
    let initial = var.effective_initial();
    match state {
        Instantiated => input || matches!(initial, Some(Initial::Exact | Initial::Approx)),
        InitializationMode => input || initial == Some(Initial::Exact),
        StepComplete => input || (var.causality == Causality::Parameter && var.variability == Variability::Tunable),
        _ => false,
    }
}

/// Decodes `fmuResourceLocation`: `file:///path`, `file:/path` and `file://localhost/path`
/// with percent-escapes. `Ok(None)` for an empty location; `Err` for anything else.
pub fn decode_file_uri(uri: &str) -> Result<Option<PathBuf>, String> {
    if uri.is_empty() {
        return Ok(None);
    }
    let Some(rest) = uri.strip_prefix("file:").or_else(|| uri.strip_prefix("FILE:")) else {
        return Err(format!("fmuResourceLocation '{uri}' is not a file: URI"));
    };
    let path = if let Some(authority_and_path) = rest.strip_prefix("//") {
        let (host, path) =
            authority_and_path.split_at(authority_and_path.find('/').unwrap_or(authority_and_path.len()));
        if host.is_empty() || host.eq_ignore_ascii_case("localhost") {
            path.to_owned()
        } else if cfg!(windows) {
            format!("//{host}{path}")
        } else {
            return Err(format!("fmuResourceLocation '{uri}' names the remote host '{host}'"));
        }
    } else {
        rest.to_owned()
    };
    if !path.starts_with('/') {
        return Err(format!("fmuResourceLocation '{uri}' has no absolute path"));
    }
    let bytes =
        percent_decode(&path).ok_or_else(|| format!("fmuResourceLocation '{uri}' has an invalid percent escape"))?;
    let mut decoded = bytes_to_path(bytes).ok_or_else(|| format!("fmuResourceLocation '{uri}' is not valid UTF-8"))?;
    if cfg!(windows) {
        // file:///C:/dir -> C:/dir
        let s = decoded.to_string_lossy().into_owned();
        let b = s.as_bytes();
        if b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
            decoded = PathBuf::from(&s[1..]);
        }
    }
    Ok(Some(decoded))
}

fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3)?;
            let hex = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Some(out)
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    use std::os::unix::ffi::OsStringExt;
    Some(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    String::from_utf8(bytes).ok().map(PathBuf::from)
}

/// Text of a panic payload.
pub fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(panic payload is not a string)".to_owned()
    }
}

/// `fmi2GetFMUstate`: everything needed to resume, the model included.
#[derive(Clone)]
struct Snapshot<M> {
    model: M,
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// The serialized form, once fmi2SerializedFMUstateSize computed it.
    bytes: Option<Vec<u8>>,
}

/// Accessors of one scalar type, so that get/set are written once for Real/Integer/Boolean.
/// The value types of fmi2Get/Set<Type>: Real (f64), Integer (i32), Boolean (bool).
pub trait Value<M>: Copy + Debug + Default + Sized {
    const TYPE: VarType;
    /// fmi2Get<Type> and fmi2Set<Type>.
    const GET: Function;
    const SET: Function;
    fn getter(access: &Access<M>) -> Option<&Getter<M, Self>>;
    /// `None`: another type; `Some(None)`: no setter.
    fn setter(access: &Access<M>) -> Option<Option<&Setter<M, Self>>>;
    /// Checks a value to be set against the variable's declaration.
    fn check(self, var: &Variable<M>) -> Result<(), String>;
}

/// Sets the variable `name` of `model` from its text (a Real, an Integer, or `true`/`false`)
/// with the checks an fmi2Set call applies to the value (finite, within the declared range, the
/// variable's own check): for tools and benchmarks that configure a model without an importer.
pub fn set_by_name<M>(table: &VariableTable<M>, model: &mut M, name: &str, text: &str) -> Result<(), String> {
    fn apply<M, T: Value<M>>(var: &Variable<M>, model: &mut M, value: T) -> Result<(), String> {
        let set = T::setter(&var.access).flatten().ok_or_else(|| format!("variable '{}' cannot be set", var.name))?;
        value.check(var)?;
        set(model, value).map_err(|e| format!("variable '{}': {e}", var.name))
    }
    let (_, var) = table.by_name(name).ok_or_else(|| format!("no variable '{name}'"))?;
    let bad =
        |e: &dyn std::fmt::Display| format!("'{text}' for variable '{name}' ({}): {e}", var.access.var_type().as_str());
    match var.access.var_type() {
        VarType::Real => apply(var, model, text.parse::<f64>().map_err(|e| bad(&e))?),
        VarType::Integer => apply(var, model, text.parse::<i32>().map_err(|e| bad(&e))?),
        VarType::Boolean => apply(var, model, text.parse::<bool>().map_err(|e| bad(&e))?),
    }
}

fn range_text<M>(var: &Variable<M>) -> String {
    let show = |v: f64| match var.access.var_type() {
        VarType::Integer => format!("{}", v as i64),
        _ => format!("{v:?}"),
    };
    let lo = var.min.map_or("-inf".to_owned(), show);
    let hi = var.max.map_or("inf".to_owned(), show);
    format!("[{lo}, {hi}]{}", var.unit.map(|u| format!(" {u}")).unwrap_or_default())
}

fn in_range<M>(var: &Variable<M>, v: f64) -> bool {
    var.min.is_none_or(|lo| v >= lo) && var.max.is_none_or(|hi| v <= hi)
}

impl<M> Value<M> for f64 {
    const TYPE: VarType = VarType::Real;
    const GET: Function = Function::GetReal;
    const SET: Function = Function::SetReal;
    fn getter(access: &Access<M>) -> Option<&Getter<M, Self>> {
        match access {
            Access::Real { get, .. } => Some(get),
            _ => None,
        }
    }
    fn setter(access: &Access<M>) -> Option<Option<&Setter<M, Self>>> {
        match access {
            Access::Real { set, .. } => Some(set.as_ref()),
            _ => None,
        }
    }
    fn check(self, var: &Variable<M>) -> Result<(), String> {
        if !self.is_finite() {
            Err(format!("value {self:?} for variable '{}' is not finite", var.name))
        } else if !in_range(var, self) {
            Err(format!("value {self:?} for variable '{}' is outside {}", var.name, range_text(var)))
        } else {
            Ok(())
        }
    }
}

impl<M> Value<M> for i32 {
    const TYPE: VarType = VarType::Integer;
    const GET: Function = Function::GetInteger;
    const SET: Function = Function::SetInteger;
    fn getter(access: &Access<M>) -> Option<&Getter<M, Self>> {
        match access {
            Access::Integer { get, .. } => Some(get),
            _ => None,
        }
    }
    fn setter(access: &Access<M>) -> Option<Option<&Setter<M, Self>>> {
        match access {
            Access::Integer { set, .. } => Some(set.as_ref()),
            _ => None,
        }
    }
    fn check(self, var: &Variable<M>) -> Result<(), String> {
        if in_range(var, f64::from(self)) {
            Ok(())
        } else {
            Err(format!("value {self} for variable '{}' is outside {}", var.name, range_text(var)))
        }
    }
}

impl<M> Value<M> for bool {
    const TYPE: VarType = VarType::Boolean;
    const GET: Function = Function::GetBoolean;
    const SET: Function = Function::SetBoolean;
    fn getter(access: &Access<M>) -> Option<&Getter<M, Self>> {
        match access {
            Access::Boolean { get, .. } => Some(get),
            _ => None,
        }
    }
    fn setter(access: &Access<M>) -> Option<Option<&Setter<M, Self>>> {
        match access {
            Access::Boolean { set, .. } => Some(set.as_ref()),
            _ => None,
        }
    }
    fn check(self, _var: &Variable<M>) -> Result<(), String> {
        Ok(())
    }
}

/// Looks `vr` up as a variable of type `T`.
fn lookup<M, T: Value<M>>(table: &VariableTable<M>, vr: u32) -> Result<&Variable<M>, String> {
    let var = table.get(vr).ok_or_else(|| {
        format!(
            "unknown value reference {vr} (the model has {} variables, value references 0 to {})",
            table.len(),
            table.len().saturating_sub(1)
        )
    })?;
    if var.access.var_type() != T::TYPE {
        return Err(format!(
            "value reference {vr} is the {} variable '{}', not a {} variable",
            var.access.var_type().as_str(),
            var.name,
            T::TYPE.as_str()
        ));
    }
    Ok(var)
}

/// The last line of defence: no non-finite output or calculated parameter leaves the FMU
/// with fmi2OK. An error names the first such variable.
fn finite_outputs<M>(table: &VariableTable<M>, model: &M) -> Result<(), ModelError> {
    for var in table.variables() {
        if !matches!(var.causality, Causality::Output | Causality::CalculatedParameter) {
            continue;
        }
        if let Access::Real { get, .. } = &var.access {
            let v = get(model);
            if !v.is_finite() {
                return Err(ModelError::error(format!("{} '{}' would be {v:?}", var.causality.as_str(), var.name)));
            }
        }
    }
    Ok(())
}

/// A short text of an argument list for the call trace.
fn list<T: Debug>(items: &[T]) -> String {
    const MAX: usize = 32;
    let shown: Vec<String> = items.iter().take(MAX).map(|v| format!("{v:?}")).collect();
    let more = if items.len() > MAX { format!(", ... ({} in all)", items.len()) } else { String::new() };
    format!("[{}{more}]", shown.join(", "))
}

const MAGIC: u64 = u64::from_be_bytes(*b"FMI2EXPT");

/// An FMU instance; `fmi2Component` points to one (boxed).
#[repr(C)]
pub struct Instance<M: Model> {
    /// Checked by the C layer to catch foreign or freed component pointers early.
    magic: u64,
    env: Environment,
    logger: Logger,
    table: VariableTable<M>,
    model: M,
    state: State,
    /// Current communication point, s: the end of the last successful step.
    time: f64,
    /// `tStart` of fmi2SetupExperiment, s.
    start_time: f64,
    /// `tStop` of fmi2SetupExperiment when defined, s.
    stop_time: Option<f64>,
    /// FMU states handed out by fmi2GetFMUstate, by address; only these are accepted back.
    snapshots: HashMap<usize, Box<Snapshot<M>>>,
    /// Initialization Mode: the model as fmi2ExitInitializationMode will make it from the
    /// values set so far, with the log of that initialisation. Built when a value is read
    /// (the initial unknowns are valid in this mode), dropped by every set.
    preview: Option<Box<(M, Log)>>,
}

impl<M: Model> Instance<M> {
    /// `fmi2Instantiate`: checks the arguments, creates the model with `M::new`.
    /// `guid` must equal [`crate::xml::guid`] of `M`. Problems are logged through `logger`
    /// and give `None`; an unusable `fmuResourceLocation` is only a warning.
    pub fn instantiate(
        instance_name: Option<&str>,
        fmu_type: fmi2Type,
        guid: Option<&str>,
        resource_location: Option<&str>,
        mut logger: Logger,
        logging_on: bool,
    ) -> Option<Box<Self>> {
        const F: &str = "fmi2Instantiate";
        logger.set_all(logging_on);
        if logger.enabled(Category::Calls) {
            logger.log(
                fmi2Status::Ok,
                Category::Calls,
                &format!(
                    "{F}(instanceName = {instance_name:?}, fmuType = {fmu_type:?}, fmuGUID = {guid:?}, fmuResourceLocation = {resource_location:?}, loggingOn = {logging_on})"
                ),
            );
        }
        let error = |message: String| {
            logger.log(fmi2Status::Error, Category::StatusError, &format!("{F}: {message}"));
            None
        };
        let Some(instance_name) = instance_name else {
            return error("instanceName is NULL".into());
        };
        if instance_name.trim().is_empty() {
            return error(format!("instanceName {instance_name:?} is empty; the importer must name the instance"));
        }
        if fmu_type != fmi2Type::CoSimulation {
            return error(format!("fmuType is {fmu_type:?}; this FMU supports Co-Simulation only"));
        }
        let expected = match crate::xml::guid::<M>() {
            Ok(g) => g,
            Err(e) => return error(format!("cannot derive the model description: {e}")),
        };
        match guid {
            Some(g) if g == expected => {}
            Some(g) => {
                return error(format!(
                    "fmuGUID '{g}' does not match the GUID '{expected}' of this binary; the modelDescription.xml belongs to another version of the model"
                ));
            }
            None => return error("fmuGUID is NULL".into()),
        }
        let resource_dir = match resource_location.map(decode_file_uri).transpose() {
            Ok(dir) => dir.flatten(),
            Err(e) => {
                logger.log(
                    fmi2Status::Warning,
                    Category::StatusWarning,
                    &format!("{F}: {e}; the model gets no resource folder"),
                );
                None
            }
        };
        let env = Environment { resource_dir, instance_name: instance_name.to_owned() };
        let model = match M::new(&env) {
            Ok(m) => m,
            Err(e) => return error(format!("the model could not be created: {e}")),
        };
        Some(Box::new(Self {
            magic: MAGIC,
            env,
            logger,
            table: M::variables(),
            model,
            state: Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            snapshots: HashMap::new(),
            preview: None,
        }))
    }

    /// Whether `self` looks like an instance made by [`Instance::instantiate`].
    pub fn is_valid(&self) -> bool {
        self.magic == MAGIC
    }

    pub(crate) fn invalidate(&mut self) {
        self.magic = 0;
    }

    pub fn state(&self) -> State {
        self.state
    }

    /// Current communication point, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    pub fn environment(&self) -> &Environment {
        &self.env
    }

    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    /// Takes the logger out (leaving a silent one), for `fmi2FreeInstance` to report a
    /// panic while the model is dropped.
    pub(crate) fn take_logger(&mut self) -> Logger {
        let name = self.logger.instance_name().to_owned();
        std::mem::replace(&mut self.logger, Logger::silent(&name))
    }

    // ----------------------------------------------------------------- helpers

    /// Logs a trace of the call (category `logCalls`); `args` is only evaluated when enabled.
    fn trace(&self, function: &str, args: impl FnOnce() -> String) {
        if self.logger.enabled(Category::Calls) {
            self.logger.log(fmi2Status::Ok, Category::Calls, &format!("{function}({})", args()));
        }
    }

    /// Logs `function: message` with `status` and returns `status`. `fmi2Error` moves the
    /// instance to state Error (unless it is Fatal), `fmi2Fatal` to Fatal.
    pub fn report(&mut self, function: &str, status: fmi2Status, message: impl fmt::Display) -> fmi2Status {
        let category = Category::of_status(status).unwrap_or(Category::Events);
        self.logger.log(status, category, &format!("{function}: {message}"));
        match status {
            fmi2Status::Error if self.state != Fatal => self.state = Error,
            fmi2Status::Fatal => self.state = Fatal,
            _ => {}
        }
        status
    }

    /// Rejects the call with `fmi2Error`.
    pub fn fail(&mut self, function: &str, message: impl fmt::Display) -> fmi2Status {
        self.report(function, fmi2Status::Error, message)
    }

    /// [`Self::fail`] as the outcome that ends the call (`?`, `return`).
    fn refuse(&mut self, function: &str, message: impl fmt::Display) -> Outcome {
        Err(self.fail(function, message))
    }

    /// `fmi2Fatal` after a panic inside the model, with the panic message.
    pub fn panicked(&mut self, function: &str, payload: &(dyn Any + Send)) -> fmi2Status {
        let message = panic_message(payload);
        self.report(
            function,
            fmi2Status::Fatal,
            format!("the model panicked: {message}; the instance is unusable (state Fatal)"),
        )
    }

    /// A function the layer does not implement; logs and returns `fmi2Error`.
    pub fn not_supported(&mut self, function: &str, what: &str) -> Outcome {
        self.trace(function, String::new);
        self.refuse(function, format!("not supported: {what}"))
    }

    /// Traces the call (category `logCalls`; `args` only evaluated when enabled) and checks
    /// it against the call rules of [`crate::rules`].
    fn begin(&mut self, function: Function, args: impl FnOnce() -> String) -> Result<(), fmi2Status> {
        self.trace(function.name(), args);
        if function.allowed().contains(self.state) {
            Ok(())
        } else {
            Err(self.fail(function.name(), format!("not allowed in state {}", self.state)))
        }
    }

    /// Forwards the model's log entries; returns whether a warning was among them.
    fn forward(&mut self, function: &str, log: &mut Log) -> bool {
        let mut warned = false;
        for (level, message) in log.take() {
            match level {
                LogLevel::Info => self.logger.log(fmi2Status::Ok, Category::Events, &message),
                LogLevel::Warning => {
                    warned = true;
                    self.logger.log(fmi2Status::Warning, Category::StatusWarning, &format!("{function}: {message}"));
                }
            }
        }
        warned
    }

    /// The outcome of a model hook's result (after its log was forwarded).
    fn model_result(&mut self, function: &str, result: Result<(), ModelError>, warned: bool) -> Outcome {
        match result {
            Ok(()) if warned => Ok(fmi2Status::Warning),
            Ok(()) => Ok(fmi2Status::Ok),
            Err(e) => Err(match e.severity {
                Severity::Discard => self.report(function, fmi2Status::Discard, e.message),
                Severity::Error => self.fail(function, e.message),
            }),
        }
    }

    // ----------------------------------------------------------------- common functions

    /// `fmi2SetDebugLogging`: switches the `fmi2OK` messages of `categories` (all when
    /// empty; `logAll` switches all). Unknown names are an error, and nothing is changed.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Outcome {
        const F: &str = "fmi2SetDebugLogging";
        self.begin(Function::SetDebugLogging, || format!("loggingOn = {logging_on}, categories = {categories:?}"))?;
        let mut parsed = Vec::with_capacity(categories.len());
        for name in categories {
            match Category::by_name(name) {
                Some(c) => parsed.push(c),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                    return self.refuse(F, format!("unknown log category '{name}' (known: {})", known.join(", ")));
                }
            }
        }
        if parsed.is_empty() {
            self.logger.set_all(logging_on);
        }
        for c in parsed {
            if c == Category::All {
                self.logger.set_all(logging_on);
            } else {
                self.logger.set(c, logging_on);
            }
        }
        Ok(fmi2Status::Ok)
    }

    /// `fmi2SetupExperiment`: start time (s) and optional stop time (s); the tolerance is
    /// accepted and ignored (the model integrates with its own fixed scheme).
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Outcome {
        const F: &str = "fmi2SetupExperiment";
        self.begin(Function::SetupExperiment, || {
            format!("tolerance = {tolerance:?}, startTime = {start_time:?}, stopTime = {stop_time:?}")
        })?;
        if !start_time.is_finite() {
            return self.refuse(F, format!("startTime = {start_time:?} is not finite"));
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return self
                .refuse(F, format!("stopTime = {stop:?} must be finite and not before startTime = {start_time:?}"));
        }
        if let Some(tol) = tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            return self.refuse(F, format!("tolerance = {tol:?} must be finite and positive"));
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.time = start_time;
        Ok(fmi2Status::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.begin(Function::EnterInitializationMode, String::new)?;
        self.time = self.start_time;
        self.state = InitializationMode;
        Ok(fmi2Status::Ok)
    }

    /// Calls `model.initialize(start_time)` (or takes the model that a read in
    /// Initialization Mode already initialised from the same values: the same bits); on
    /// success the instance is in StepComplete at time = start time. A `Discard` from the
    /// model keeps InitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        const F: &str = "fmi2ExitInitializationMode";
        self.begin(Function::ExitInitializationMode, String::new)?;
        let (result, mut log) = match self.preview.take() {
            Some(preview) => {
                let (model, log) = *preview;
                self.model = model;
                (Ok(()), log)
            }
            None => {
                let mut log = Log::default();
                let result = self.model.initialize(self.start_time, &mut log);
                let result = result.and_then(|()| finite_outputs(&self.table, &self.model));
                (result, log)
            }
        };
        let warned = self.forward(F, &mut log);
        let status = self.model_result(F, result, warned)?;
        self.state = StepComplete;
        self.time = self.start_time;
        Ok(status)
    }

    pub fn terminate(&mut self) -> Outcome {
        self.begin(Function::Terminate, String::new)?;
        self.state = Terminated;
        Ok(fmi2Status::Ok)
    }

    /// Recreates the model with `M::new` (start values), back to Instantiated at time 0.
    /// Debug-logging switches and FMU states are kept.
    pub fn reset(&mut self) -> Outcome {
        const F: &str = "fmi2Reset";
        self.begin(Function::Reset, String::new)?;
        match M::new(&self.env) {
            Ok(model) => {
                self.model = model;
                self.preview = None;
                self.state = Instantiated;
                self.time = 0.0;
                self.start_time = 0.0;
                self.stop_time = None;
                Ok(fmi2Status::Ok)
            }
            Err(e) => self.refuse(F, format!("the model could not be recreated: {e}")),
        }
    }

    // ----------------------------------------------------------------- get / set

    /// `fmi2Get<Type>` of value type `T`.
    pub fn get<T: Value<M>>(&mut self, vrs: &[u32], values: &mut [T]) -> Outcome {
        let function = T::GET.name();
        self.begin(T::GET, || format!("vr = {}", list(vrs)))?;
        if vrs.len() != values.len() {
            return self.refuse(function, format!("{} value references but {} values", vrs.len(), values.len()));
        }
        // In Initialization Mode the computed variables (outputs, calculated parameters, locals)
        // are those the model will have at the start time; parameters and inputs are as set.
        let computed = |var: &Variable<M>| !matches!(var.causality, Causality::Parameter | Causality::Input);
        if vrs.iter().any(|&vr| self.table.get(vr).is_some_and(computed)) {
            self.ensure_preview(function)?;
        }
        let mut failure = None;
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            match lookup::<M, T>(&self.table, vr) {
                Ok(var) => {
                    let model = match &self.preview {
                        Some(p) if computed(var) => &p.0,
                        _ => &self.model,
                    };
                    *value = T::getter(&var.access).expect("type checked by lookup")(model)
                }
                Err(e) => {
                    failure = Some(e);
                    break;
                }
            }
        }
        match failure {
            Some(e) => self.refuse(function, e),
            None => Ok(fmi2Status::Ok),
        }
    }

    /// In Initialization Mode, initialises a copy of the model from the values set so far
    /// (once per set), so that outputs and calculated parameters can be read before
    /// fmi2ExitInitializationMode (FMI 2.0, 4.2.4: the initial unknowns are valid then).
    fn ensure_preview(&mut self, function: &str) -> Result<(), fmi2Status> {
        if self.state != InitializationMode || self.preview.is_some() {
            return Ok(());
        }
        let mut model = self.model.clone();
        let mut log = Log::default();
        let result = model.initialize(self.start_time, &mut log).and_then(|()| finite_outputs(&self.table, &model));
        match result {
            Ok(()) => {
                self.preview = Some(Box::new((model, log)));
                Ok(())
            }
            Err(e) => {
                let warned = self.forward(function, &mut log);
                let e = ModelError {
                    message: format!(
                        "the values at the start time cannot be computed from the values set so far: {}",
                        e.message
                    ),
                    ..e
                };
                self.model_result(function, Err(e), warned).map(|_| ())
            }
        }
    }

    /// `fmi2Set<Type>` of value type `T`: every value is checked before any is set.
    pub fn set<T: Value<M>>(&mut self, vrs: &[u32], values: &[T]) -> Outcome {
        let function = T::SET.name();
        self.begin(T::SET, || format!("vr = {}, value = {}", list(vrs), list(values)))?;
        if vrs.len() != values.len() {
            return self.refuse(function, format!("{} value references but {} values", vrs.len(), values.len()));
        }
        // Check every value first, so that a rejected call changes nothing. An input value
        // outside its declared range (or not finite) is not an error but a faulty sample: it
        // is not taken, the input keeps its previous value, and the call returns fmi2Warning.
        let mut held: Vec<(usize, String)> = Vec::new();
        for (k, (&vr, &value)) in vrs.iter().zip(values).enumerate() {
            // Ok(None): take the value; Ok(Some(why)): hold the input; Err: refuse the call.
            let verdict = lookup::<M, T>(&self.table, vr).and_then(|var| {
                if !settable_in(var, self.state) {
                    let initial = var.effective_initial().map_or("none", Initial::as_str);
                    return Err(format!(
                        "variable '{}' (vr {vr}, causality {}, variability {}, initial {initial}) cannot be set in state {}",
                        var.name,
                        var.causality.as_str(),
                        var.variability.as_str(),
                        self.state
                    ));
                }
                match value.check(var) {
                    Ok(()) => Ok(None),
                    Err(e) if var.causality == Causality::Input => {
                        Ok(Some(format!("{e} (vr {vr}); the input keeps its previous value")))
                    }
                    Err(e) => Err(format!("{e} (vr {vr})")),
                }
            });
            match verdict {
                Ok(None) => {}
                Ok(Some(why)) => held.push((k, why)),
                Err(e) => return self.refuse(function, e),
            }
        }
        self.preview = None;
        for (k, (&vr, &value)) in vrs.iter().zip(values).enumerate() {
            if held.iter().any(|&(h, _)| h == k) {
                continue;
            }
            let Some(var) = self.table.get(vr) else { unreachable!("checked above") };
            let Some(Some(set)) = T::setter(&var.access) else { unreachable!("checked above") };
            if let Err(e) = set(&mut self.model, value) {
                let name = var.name.clone();
                let e = ModelError {
                    message: format!("setting '{name}' (vr {vr}) to {value:?} failed: {}", e.message),
                    ..e
                };
                return self.model_result(function, Err(e), false);
            }
        }
        if held.is_empty() {
            return Ok(fmi2Status::Ok);
        }
        for (_, message) in &held {
            self.logger.log(fmi2Status::Warning, Category::StatusWarning, &format!("{function}: {message}"));
        }
        Ok(fmi2Status::Warning)
    }

    /// The layer has no String variables: every value reference is unknown.
    pub fn get_string(&mut self, vr: &[u32]) -> Outcome {
        const F: &str = "fmi2GetString";
        self.begin(Function::GetString, || format!("vr = {}", list(vr)))?;
        match vr.first() {
            Some(vr) => self.refuse(F, format!("unknown value reference {vr} (the model has no String variables)")),
            None => Ok(fmi2Status::Ok),
        }
    }

    /// The layer has no String variables: every value reference is unknown.
    pub fn set_string(&mut self, vr: &[u32]) -> Outcome {
        const F: &str = "fmi2SetString";
        self.begin(Function::SetString, || format!("vr = {}", list(vr)))?;
        match vr.first() {
            Some(vr) => self.refuse(F, format!("unknown value reference {vr} (the model has no String variables)")),
            None => Ok(fmi2Status::Ok),
        }
    }

    // ----------------------------------------------------------------- FMU state

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            bytes: None,
        }
    }

    /// `fmi2GetFMUstate`: a copy of the model, time and state. `*state` NULL → a new FMU
    /// state; otherwise it must be one of this instance's, and is overwritten.
    pub fn get_fmu_state(&mut self, state: &mut fmi2FMUstate) -> Outcome {
        const F: &str = "fmi2GetFMUstate";
        self.begin(Function::GetFmuState, || format!("FMUstate = {:p}", *state))?;
        let snapshot = self.snapshot();
        self.store(F, state, snapshot)
    }

    /// Keeps `snapshot` as FMU state `*state`: a new one when `*state` is NULL, else `*state`
    /// (one of this instance's; FMI 2.0, 2.1.8) overwritten.
    fn store(&mut self, function: &str, state: &mut fmi2FMUstate, snapshot: Snapshot<M>) -> Outcome {
        if state.is_null() {
            let boxed = Box::new(snapshot);
            let address = &*boxed as *const Snapshot<M> as usize;
            self.snapshots.insert(address, boxed);
            *state = address as fmi2FMUstate;
            Ok(fmi2Status::Ok)
        } else if let Some(existing) = self.snapshots.get_mut(&(*state as usize)) {
            **existing = snapshot;
            Ok(fmi2Status::Ok)
        } else {
            self.refuse(function, format!("FMUstate {:p} was not created by this instance or has been freed", *state))
        }
    }

    /// `fmi2SetFMUstate`: restores model, time and state machine state of the snapshot.
    pub fn set_fmu_state(&mut self, state: fmi2FMUstate) -> Outcome {
        const F: &str = "fmi2SetFMUstate";
        self.begin(Function::SetFmuState, || format!("FMUstate = {state:p}"))?;
        match self.snapshots.get(&(state as usize)) {
            Some(s) => {
                let s = (**s).clone();
                self.preview = None;
                self.model = s.model;
                self.state = s.state;
                self.time = s.time;
                self.start_time = s.start_time;
                self.stop_time = s.stop_time;
                Ok(fmi2Status::Ok)
            }
            None if state.is_null() => self.refuse(F, "FMUstate is NULL"),
            None => self.refuse(F, format!("FMUstate {state:p} was not created by this instance or has been freed")),
        }
    }

    /// `fmi2FreeFMUstate`: NULL is ignored; `*state` is set to NULL.
    pub fn free_fmu_state(&mut self, state: &mut fmi2FMUstate) -> Outcome {
        const F: &str = "fmi2FreeFMUstate";
        self.begin(Function::FreeFmuState, || format!("FMUstate = {:p}", *state))?;
        if state.is_null() {
            return Ok(fmi2Status::Ok);
        }
        match self.snapshots.remove(&(*state as usize)) {
            Some(_) => {
                *state = std::ptr::null_mut();
                Ok(fmi2Status::Ok)
            }
            None => self.refuse(F, format!("FMUstate {:p} was not created by this instance or has been freed", *state)),
        }
    }

    /// The serialized form of FMU state `state` (computed once, kept with the state).
    fn serialized(&mut self, function: &str, state: fmi2FMUstate) -> Result<&[u8], fmi2Status> {
        let guid = match crate::xml::guid::<M>() {
            Ok(g) => g,
            Err(e) => return Err(self.fail(function, format!("cannot derive the model description: {e}"))),
        };
        let Some(snapshot) = self.snapshots.get(&(state as usize)) else {
            let why = if state.is_null() {
                "FMUstate is NULL".to_owned()
            } else {
                format!("FMUstate {state:p} was not created by this instance or has been freed")
            };
            return Err(self.fail(function, why));
        };
        if snapshot.bytes.is_none() {
            let model = match snapshot.model.serialize() {
                Some(Ok(bytes)) => bytes,
                Some(Err(e)) => {
                    return Err(self.fail(function, format!("this FMU state cannot be serialized: {}", e.message)));
                }
                None => {
                    return Err(self.fail(
                        function,
                        "not supported: serialization of FMU states (canSerializeFMUstate=\"false\")",
                    ));
                }
            };
            let layer = state::LayerState {
                state: snapshot.state.code(),
                time: snapshot.time,
                start_time: snapshot.start_time,
                stop_time: snapshot.stop_time,
            };
            let blob = state::write(&guid, layer, &model);
            if let Some(s) = self.snapshots.get_mut(&(state as usize)) {
                s.bytes = Some(blob);
            }
        }
        Ok(self.snapshots[&(state as usize)].bytes.as_deref().expect("just computed"))
    }

    /// `fmi2SerializedFMUstateSize`.
    pub fn serialized_fmu_state_size(&mut self, state: fmi2FMUstate, size: &mut usize) -> Outcome {
        const F: &str = "fmi2SerializedFMUstateSize";
        self.begin(Function::SerializedFmuStateSize, || format!("FMUstate = {state:p}"))?;
        match self.serialized(F, state) {
            Ok(bytes) => {
                *size = bytes.len();
                Ok(fmi2Status::Ok)
            }
            Err(s) => Err(s),
        }
    }

    /// `fmi2SerializeFMUstate`: `out` must have the size fmi2SerializedFMUstateSize gave.
    pub fn serialize_fmu_state(&mut self, state: fmi2FMUstate, out: &mut [u8]) -> Outcome {
        const F: &str = "fmi2SerializeFMUstate";
        self.begin(Function::SerializeFmuState, || format!("FMUstate = {state:p}, size = {}", out.len()))?;
        let n = out.len();
        match self.serialized(F, state) {
            Ok(bytes) if bytes.len() == n => {
                out.copy_from_slice(bytes);
                Ok(fmi2Status::Ok)
            }
            Ok(bytes) => {
                let len = bytes.len();
                self.refuse(
                    F,
                    format!("size = {n}, but the serialized FMU state has {len} bytes (fmi2SerializedFMUstateSize)"),
                )
            }
            Err(s) => Err(s),
        }
    }

    /// `fmi2DeSerializeFMUstate`: an FMU state of this instance from `bytes` (a new one when
    /// `*state` is NULL, else `*state`, which must be one of this instance's, overwritten).
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8], state: &mut fmi2FMUstate) -> Outcome {
        const F: &str = "fmi2DeSerializeFMUstate";
        self.begin(Function::DeSerializeFmuState, || format!("size = {}", bytes.len()))?;
        let guid = match crate::xml::guid::<M>() {
            Ok(g) => g,
            Err(e) => return self.refuse(F, format!("cannot derive the model description: {e}")),
        };
        let (layer, model) = match state::read(bytes, &guid) {
            Ok(parts) => parts,
            Err(e) => return self.refuse(F, e),
        };
        let Some(machine) = State::from_code(layer.state) else {
            return self
                .refuse(F, format!("the serialized FMU state has an unknown state-machine code {}", layer.state));
        };
        let model = match M::deserialize(model) {
            Ok(m) => m,
            Err(e) => return self.refuse(F, format!("the model state cannot be restored: {}", e.message)),
        };
        let snapshot = Snapshot {
            model,
            state: machine,
            time: layer.time,
            start_time: layer.start_time,
            stop_time: layer.stop_time,
            bytes: Some(bytes.to_vec()),
        };
        self.store(F, state, snapshot)
    }

    /// Number of FMU states currently allocated (for tests and diagnostics).
    pub fn fmu_state_count(&self) -> usize {
        self.snapshots.len()
    }

    // ----------------------------------------------------------------- Co-Simulation

    /// `fmi2DoStep`: `current` (s) must be the current communication point (relative
    /// tolerance 1e-9), `step` (s) finite and positive, and the step must not pass the stop
    /// time. A model `Discard` leaves the time unchanged and the state StepFailed.
    pub fn do_step(&mut self, current: f64, step: f64, no_set_fmu_state_prior: bool) -> Outcome {
        const F: &str = "fmi2DoStep";
        self.begin(Function::DoStep, || {
            format!(
                "currentCommunicationPoint = {current:?}, communicationStepSize = {step:?}, noSetFMUStatePriorToCurrentPoint = {no_set_fmu_state_prior}"
            )
        })?;
        let tolerance = |t: f64| 1e-9 * t.abs().max(1.0);
        if !current.is_finite() || (current - self.time).abs() > tolerance(self.time) {
            return self.refuse(
                F,
                format!(
                    "currentCommunicationPoint = {current:?} s is not the current communication point {:?} s (the end of the previous step)",
                    self.time
                ),
            );
        }
        if !(step.is_finite() && step > 0.0) {
            return self.refuse(F, format!("communicationStepSize = {step:?} s must be finite and positive"));
        }
        let end = current + step;
        if let Some(stop) = self.stop_time
            && end > stop + tolerance(stop)
        {
            return self.refuse(F, format!("the step would end at {end:?} s, after the stop time {stop:?} s"));
        }
        let mut log = Log::default();
        let result =
            self.model.do_step(current, step, &mut log).and_then(|()| finite_outputs(&self.table, &self.model));
        let warned = self.forward(F, &mut log);
        match result {
            Ok(()) => {
                self.time = end;
                Ok(if warned { fmi2Status::Warning } else { fmi2Status::Ok })
            }
            Err(e) if e.severity == Severity::Discard => {
                self.state = StepFailed;
                Err(self.report(
                    F,
                    fmi2Status::Discard,
                    format!("step from {current:?} s by {step:?} s discarded: {}", e.message),
                ))
            }
            Err(e) => self.refuse(F, format!("step from {current:?} s by {step:?} s failed: {}", e.message)),
        }
    }

    fn status_call(&mut self, function: Function, kind: fmi2StatusKind) -> Result<(), fmi2Status> {
        self.begin(function, || format!("s = {kind:?}"))
    }

    /// The answer for a status kind this function does not provide: fmi2Discard, as FMI
    /// 2.0.4 (4.2.3) prescribes when "the status cannot be retrieved"; the instance stays
    /// usable. fmi2DoStepStatus and fmi2PendingStatus never have an answer: steps are never
    /// asynchronous.
    fn no_status(&mut self, function: &str, kind: fmi2StatusKind) -> Outcome {
        let why = match kind {
            fmi2StatusKind::DoStepStatus | fmi2StatusKind::PendingStatus => "there are no asynchronous steps",
            _ => "it is not provided by this function",
        };
        Err(self.report(function, fmi2Status::Discard, format!("{kind:?} is not available: {why}")))
    }

    pub fn get_status(&mut self, kind: fmi2StatusKind, _value: &mut fmi2Status) -> Outcome {
        const F: &str = "fmi2GetStatus";
        self.status_call(Function::GetStatus, kind)?;
        self.no_status(F, kind)
    }

    /// `fmi2LastSuccessfulTime`: end of the last successful step, s.
    pub fn get_real_status(&mut self, kind: fmi2StatusKind, value: &mut f64) -> Outcome {
        const F: &str = "fmi2GetRealStatus";
        self.status_call(Function::GetRealStatus, kind)?;
        if kind == fmi2StatusKind::LastSuccessfulTime {
            *value = self.time;
            return Ok(fmi2Status::Ok);
        }
        self.no_status(F, kind)
    }

    pub fn get_integer_status(&mut self, kind: fmi2StatusKind, _value: &mut i32) -> Outcome {
        const F: &str = "fmi2GetIntegerStatus";
        self.status_call(Function::GetIntegerStatus, kind)?;
        self.no_status(F, kind)
    }

    /// `fmi2Terminated`: always false (the model never asks to end the simulation).
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind, value: &mut bool) -> Outcome {
        const F: &str = "fmi2GetBooleanStatus";
        self.status_call(Function::GetBooleanStatus, kind)?;
        if kind == fmi2StatusKind::Terminated {
            *value = false;
            return Ok(fmi2Status::Ok);
        }
        self.no_status(F, kind)
    }

    pub fn get_string_status(&mut self, kind: fmi2StatusKind, _value: &mut *const c_char) -> Outcome {
        const F: &str = "fmi2GetStringStatus";
        self.status_call(Function::GetStringStatus, kind)?;
        self.no_status(F, kind)
    }
}

#[cfg(test)]
mod tests {
    use std::cell::RefCell;
    use std::rc::Rc;

    use super::*;
    use crate::testing::{Toy, vr};

    #[test]
    fn file_uris() {
        let dir = |uri: &str| decode_file_uri(uri).map(|p| p.map(|p| p.to_string_lossy().into_owned()));
        assert_eq!(dir("file:///tmp/fmu/resources/"), Ok(Some("/tmp/fmu/resources/".into())));
        assert_eq!(dir("file:/tmp/fmu/resources"), Ok(Some("/tmp/fmu/resources".into())));
        assert_eq!(dir("file://localhost/tmp/a%20b/r%C3%A9s"), Ok(Some("/tmp/a b/rés".into())));
        assert_eq!(dir(""), Ok(None));
        assert!(dir("http://example.com/x").unwrap_err().contains("not a file: URI"));
        assert!(dir("file:///tmp/bad%2").unwrap_err().contains("invalid percent escape"));
        assert!(dir("file:///tmp/bad%zz").is_err());
        assert!(dir("file:relative/path").is_err());
        if !cfg!(windows) {
            assert!(dir("file://server/share").unwrap_err().contains("remote host"));
        }
    }

    #[test]
    fn panic_payloads() {
        let s = std::panic::catch_unwind(|| panic!("static")).unwrap_err();
        assert_eq!(panic_message(&*s), "static");
        let s = std::panic::catch_unwind(|| panic!("formatted {}", 1)).unwrap_err();
        assert_eq!(panic_message(&*s), "formatted 1");
        let s = std::panic::catch_unwind(|| std::panic::panic_any(7)).unwrap_err();
        assert!(panic_message(&*s).contains("not a string"));
    }

    #[test]
    fn settable_variables_per_state() {
        let table = Toy::variables();
        let settable = |state| -> Vec<&str> {
            table.variables().iter().filter(|v| settable_in(v, state)).map(|v| v.name.as_str()).collect()
        };
        let parameters_and_inputs = ["u", "enable", "tau", "gain", "substeps", "y0"];
        assert_eq!(settable(Instantiated), parameters_and_inputs);
        assert_eq!(settable(InitializationMode), parameters_and_inputs);
        assert_eq!(settable(StepComplete), ["u", "enable", "gain"]);
        for state in [StepFailed, Terminated, Error, Fatal] {
            assert!(settable(state).is_empty(), "{state}");
        }
    }

    #[test]
    fn set_by_name_parses_checks_and_sets() {
        let table = Toy::variables();
        let mut toy = Toy::new(&Environment::default()).unwrap();
        assert_eq!(set_by_name(&table, &mut toy, "tau", "0.25"), Ok(()));
        assert_eq!(toy.tau, 0.25);
        assert_eq!(set_by_name(&table, &mut toy, "substeps", "7"), Ok(()));
        assert_eq!(toy.substeps, 7);
        assert_eq!(set_by_name(&table, &mut toy, "enable", "false"), Ok(()));
        assert!(!toy.enable);
        let err = |name: &str, text: &str, toy: &mut Toy| set_by_name(&table, toy, name, text).unwrap_err();
        assert!(err("tau", "2000", &mut toy).contains("outside [0.0, 1000.0] s"));
        assert!(err("tau", "0", &mut toy).contains("tau"), "the variable's own check (positive)");
        assert!(err("tau", "NaN", &mut toy).contains("not finite"));
        assert!(err("tau", "fast", &mut toy).contains("(Real)"));
        assert!(err("substeps", "1.5", &mut toy).contains("(Integer)"));
        assert!(err("enable", "yes", &mut toy).contains("(Boolean)"));
        assert!(err("y", "1", &mut toy).contains("cannot be set"));
        assert!(err("nope", "1", &mut toy).contains("no variable 'nope'"));
        assert_eq!((toy.tau, toy.substeps), (0.25, 7), "a refused value changes nothing");
    }

    type Records = Rc<RefCell<Vec<(fmi2Status, String, String)>>>;

    fn instance(logging_on: bool) -> (Box<Instance<Toy>>, Records) {
        let records = Records::default();
        let sink = records.clone();
        let logger = Logger::from_fn("toy", move |s, c, m| sink.borrow_mut().push((s, c.to_owned(), m.to_owned())));
        let guid = crate::xml::guid::<Toy>().unwrap();
        let i = Instance::instantiate(Some("toy"), fmi2Type::CoSimulation, Some(&guid), None, logger, logging_on);
        (i.expect("instance"), records)
    }

    #[test]
    fn rust_level_run() {
        let (mut i, log) = instance(false);
        assert_eq!(i.state(), Instantiated);
        assert_eq!(i.environment().instance_name, "toy");
        assert_eq!(i.environment().resource_dir, None);
        assert_eq!(i.setup_experiment(Some(1e-4), 1.0, None), Ok(fmi2Status::Ok));
        assert_eq!(i.enter_initialization_mode(), Ok(fmi2Status::Ok));
        assert_eq!(i.set(&[vr::U, vr::TAU], &[1.0, 0.5]), Ok(fmi2Status::Ok));
        assert_eq!(i.exit_initialization_mode(), Ok(fmi2Status::Ok));
        assert_eq!((i.state(), i.time()), (StepComplete, 1.0));
        assert_eq!(i.do_step(1.0, 0.25, false), Ok(fmi2Status::Ok));
        assert_eq!(i.do_step(1.25, 0.25, false), Ok(fmi2Status::Ok));
        assert_eq!(i.time(), 1.5);
        let mut y = [0.0];
        assert_eq!(i.get(&[vr::Y], &mut y), Ok(fmi2Status::Ok));
        assert!((y[0] - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
        assert_eq!(i.model().steps, 2);
        assert!(log.borrow().is_empty());
        // Mismatched slice lengths (only possible from Rust) are an error, not a panic.
        assert_eq!(i.get(&[vr::Y, vr::U], &mut y), Err(fmi2Status::Error));
        assert_eq!(i.state(), Error);
        assert!(log.borrow()[0].2.contains("2 value references but 1 values"));
    }

    #[test]
    fn fmu_states_are_owned_by_the_instance() {
        let (mut i, _log) = instance(false);
        let mut a: fmi2FMUstate = std::ptr::null_mut();
        let mut b: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(i.get_fmu_state(&mut a), Ok(fmi2Status::Ok));
        assert_eq!(i.get_fmu_state(&mut b), Ok(fmi2Status::Ok));
        assert_ne!(a, b);
        assert_eq!(i.fmu_state_count(), 2);
        assert_eq!(i.free_fmu_state(&mut a), Ok(fmi2Status::Ok));
        assert_eq!(i.fmu_state_count(), 1);
        // A foreign pointer is refused without being dereferenced.
        let mut foreign = 0x1234usize as fmi2FMUstate;
        assert_eq!(i.free_fmu_state(&mut foreign), Err(fmi2Status::Error));
        assert_eq!(i.fmu_state_count(), 1);
    }

    #[test]
    fn debug_logging_switches() {
        let (mut i, log) = instance(true);
        assert!(i.logger().enabled(Category::Calls) && i.logger().enabled(Category::Events));
        log.borrow_mut().clear();
        assert_eq!(i.set_debug_logging(false, &["logCalls"]), Ok(fmi2Status::Ok));
        assert!(!i.logger().enabled(Category::Calls) && i.logger().enabled(Category::Events));
        assert_eq!(i.set_debug_logging(false, &[]), Ok(fmi2Status::Ok));
        assert!(!i.logger().enabled(Category::Events));
        assert_eq!(i.set_debug_logging(true, &["logEvents", "nope"]), Err(fmi2Status::Error));
        assert!(!i.logger().enabled(Category::Events), "nothing changes on an unknown category");
        assert!(log.borrow().last().unwrap().2.contains("unknown log category 'nope'"));
    }
}
