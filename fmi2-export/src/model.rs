//! What a model provides to the FMI layer: a variable table and a handful of hooks.
//!
//! A model is plain Rust: it never sees a C pointer, a status code of the C API or the
//! FMI state machine. The layer (see [`crate::instance`]) owns all of that.

use std::path::PathBuf;

pub use crate::error::{ModelError, ModelResult, Severity};
use crate::variables::VariableTable;

/// Information the layer hands to a model when it is created.
#[derive(Debug, Clone, Default)]
pub struct Environment {
    /// The FMU's `resources/` folder, decoded from `fmuResourceLocation` (a `file:` URI);
    /// `None` when the importer passed none.
    pub resource_dir: Option<PathBuf>,
    /// The instance name the importer chose.
    pub instance_name: String,
}

/// Messages a model wants logged; the layer forwards them to the logger callback after the
/// hook returns (category `logEvents` for info, `logStatusWarning` for warnings).
#[derive(Debug, Default)]
pub struct Log {
    pub(crate) entries: Vec<(LogLevel, String)>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogLevel {
    Info,
    Warning,
}

impl Log {
    pub fn info(&mut self, message: impl Into<String>) {
        self.entries.push((LogLevel::Info, message.into()));
    }
    pub fn warning(&mut self, message: impl Into<String>) {
        self.entries.push((LogLevel::Warning, message.into()));
    }
    pub fn take(&mut self) -> Vec<(LogLevel, String)> {
        std::mem::take(&mut self.entries)
    }
}

/// `DefaultExperiment` of the model description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// Static facts about a model that go into `modelDescription.xml`. The `generationTool`
/// attribute is this layer's own name and version.
#[derive(Debug, Clone)]
pub struct ModelInfo {
    pub model_name: &'static str,
    /// Also the name of the shared library in `binaries/<platform>/`.
    pub model_identifier: &'static str,
    pub description: &'static str,
    /// The model's package: its version, authors and license ([`package!`](crate::package)).
    pub package: Package,
    pub default_experiment: Option<DefaultExperiment>,
    /// `canHandleVariableCommunicationStepSize`.
    pub variable_step_size: bool,
    /// What the outputs depend on (`dependencies` of `<ModelStructure>`).
    pub dependencies: Dependencies,
}

/// A model's package facts: `version`, `author` (also the `copyright` holder) and `license`
/// of `modelDescription.xml`, usually the model crate's own from its Cargo.toml
/// ([`package!`](crate::package)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Package {
    pub version: &'static str,
    pub authors: &'static str,
    pub license: &'static str,
}

/// The calling crate's [`Package`]: `version`, `authors` and `license` from its Cargo.toml.
#[macro_export]
macro_rules! package {
    () => {
        $crate::Package {
            version: env!("CARGO_PKG_VERSION"),
            authors: env!("CARGO_PKG_AUTHORS"),
            license: env!("CARGO_PKG_LICENSE"),
        }
    };
}

/// What the outputs depend on, declared in `<ModelStructure>` so that an importer need not
/// assume that every output depends on every input (an algebraic loop around every FMU).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dependencies {
    /// At communication points: whether an output can change when an input is set, without
    /// a step (direct feedthrough). `false` declares `dependencies=""` on every output.
    pub feedthrough: bool,
    /// In Initialization Mode: whether the initial unknowns depend on the inputs. They are
    /// always declared to depend on every variable with initial exact (the parameters).
    pub initial_on_inputs: bool,
}

impl Dependencies {
    /// No output depends directly on an input, in either mode.
    pub const NONE: Self = Self { feedthrough: false, initial_on_inputs: false };
    /// Every output may depend on every input (what an importer assumes when nothing is declared).
    pub const ALL: Self = Self { feedthrough: true, initial_on_inputs: true };
}

/// A co-simulation model.
///
/// `Clone` is required so that the layer can implement `fmi2GetFMUstate` /
/// `fmi2SetFMUstate` by snapshotting the whole model, without any model code.
pub trait Model: Clone + Send + 'static {
    fn info() -> ModelInfo;

    /// The one declaration of every variable. Value references are the table positions;
    /// the dispatch of get/set and `modelDescription.xml` are both derived from it.
    /// Start values are read from a freshly created model, so they are never written twice.
    fn variables() -> VariableTable<Self>;

    /// A model in its start state: every variable at its start value.
    fn new(env: &Environment) -> ModelResult<Self>;

    /// Called by `fmi2ExitInitializationMode`, after all parameters and start values
    /// have been set; `start_time` is the `tStart` of `fmi2SetupExperiment`.
    fn initialize(&mut self, start_time: f64, log: &mut Log) -> ModelResult;

    /// Advances the model from `time` by `step` seconds. The layer has already checked that
    /// `time` is the end of the previous step and that `step` is finite and positive.
    fn do_step(&mut self, time: f64, step: f64, log: &mut Log) -> ModelResult;

    /// `fmi2SerializeFMUstate`: the model's whole state as bytes ([`crate::state::encode`]
    /// does it for a serde type); the layer adds the header ([`crate::state`]). `None` (the
    /// default): the model cannot, and the model description says canSerializeFMUstate="false".
    /// Decided on a model in its start state; an `Err` refuses one particular state.
    fn serialize(&self) -> Option<ModelResult<Vec<u8>>> {
        None
    }

    /// The inverse of [`Model::serialize`]: the model from its bytes.
    fn deserialize(_bytes: &[u8]) -> ModelResult<Self> {
        Err(ModelError::error("this model cannot deserialize FMU states"))
    }
}
