//! HexapodPlant.fmu: the FMI 2.0 Co-Simulation C ABI around `hexapod_plant::Plant`.
fmi2_export::export_fmi2!(hexapod_plant::Plant);
