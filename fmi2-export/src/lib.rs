//! A generic FMI 2.0 Co-Simulation export layer. It knows nothing of any particular model:
//! a model implements [`Model`] (a variable table and a few hooks) and a cdylib crate calls
//! [`export_fmi2!`] once to get every FMI 2.0 common and Co-Simulation C function.
//!
//! * [`model`], [`variables`]: what a model provides;
//! * [`declare`]: variables declared on struct fields (`#[derive(Variables)]`);
//! * [`units`]: the SI units a variable may carry;
//! * [`state`]: serialized FMU states;
//! * [`xml`]: `modelDescription.xml` and its content-derived GUID;
//! * [`grid`]: a model's fixed internal time grid, anchored to absolute time;
//! * [`logger`]: log categories and the logger of an instance;
//! * [`rules`]: the FMI call rules as one table (function → allowed states);
//! * [`instance`]: the FMI 2.0 Co-Simulation state machine (safe Rust);
//! * [`ffi`]: the C functions behind the symbols that [`export_fmi2!`] generates.

// `#[derive(Variables)]` names this crate `::fmi2_export`, also in its own unit tests.
extern crate self as fmi2_export;

pub mod declare;
pub mod error;
pub mod ffi;
pub mod grid;
pub mod instance;
pub mod logger;
pub mod model;
pub mod rules;
pub mod state;
pub mod units;
pub mod variables;
pub mod xml;

#[cfg(test)]
mod testing;

/// The FMI type definitions used by the generated functions (`fmi_rs::fmi2::types`).
pub use fmi_rs;

pub use declare::{At, Codec, FieldDecl, FmiType, Labels, OneBased, Plain, Scalar, Variables, checks};
/// `#[derive(Variables)]`: see [`declare`] and the crate `fmi2-export-derive`.
pub use fmi2_export_derive::Variables;
pub use grid::Grid;
pub use instance::{Instance, State, set_by_name};
pub use logger::Logger;
pub use model::{
    DefaultExperiment, Dependencies, Environment, Log, LogLevel, Model, ModelError, ModelInfo, ModelResult, Package,
    Severity,
};
pub use variables::{Access, Causality, Initial, VarBuilder, VarType, Variability, Variable, VariableTable};
pub use xml::{guid, model_description};
