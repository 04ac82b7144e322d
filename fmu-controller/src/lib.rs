//! HexapodController.fmu: the FMI 2.0 Co-Simulation C ABI around `hexapod_controller::Controller`.
fmi2_export::export_fmi2!(hexapod_controller::Controller);
