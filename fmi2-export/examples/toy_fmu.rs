//! The toy model of the tests as a real FMU binary (a `cdylib`): `tests/cdylib.rs` loads it
//! with the FMI importer of `fmi-rs`. This is also the whole of what a model's FMU crate
//! needs in its `lib.rs`.

#[path = "../tests/common/mod.rs"]
mod common;

fmi2_export::export_fmi2!(common::Toy);
