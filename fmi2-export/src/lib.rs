//! A generic FMI 2.0 Co-Simulation export layer. It knows nothing of any particular model:
//! a model implements [`Model`] (a variable table and a few hooks) and a cdylib crate calls
//! [`export_fmi2!`] once to get every FMI 2.0 common and Co-Simulation C function.

pub mod model;
pub mod variables;

pub use model::{DefaultExperiment, Environment, Log, LogLevel, Model, ModelError, ModelInfo, ModelResult, Severity};
pub use variables::{Access, Causality, Initial, VarBuilder, VarType, Variability, Variable, VariableTable};
