//! MockController.fmu's shared library.
fmi2_export::export_fmi2!(fmu_mocks::MockController);
