//! Project tasks: `cargo xtask fmus` builds both FMUs; `cargo xtask check-model-descriptions`
//! fails when `modelDescription/` differs from what the code generates; `cargo xtask mocks`
//! builds the test doubles (crate fmu-mocks).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

mod bench;
mod design;
mod robot;

use clap::{Parser, Subcommand};
use fmi2_export::model_description;
use hexapod_controller::Controller;
use hexapod_plant::Plant;

#[derive(Parser)]
#[command(about = "Tasks of the hexapod FMU project")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Build both FMUs (release) into OUT (default build/fmu) and write modelDescription/.
    Fmus {
        #[arg(long, default_value = "build/fmu")]
        out: PathBuf,
    },
    /// Fail when modelDescription/*.xml differs from what the code generates.
    CheckModelDescriptions,
    /// Build the mock FMUs of the tests (MockPlant, MockController; crate fmu-mocks) into OUT.
    Mocks {
        #[arg(long, default_value = "build/fmu-mock")]
        out: PathBuf,
    },
    /// Print the controller's LQI designs as JSON (A, B, C, Q, R of Eq. 13, P, F, F_e, F_x,
    /// closed-loop eigenvalues and every parameter used).
    Design {
        /// TOML file of controller parameters (FMU names), e.g. `"posture.Kt" = 1.0`.
        #[arg(long)]
        params: Option<PathBuf>,
    },
    /// Print the robot (bodies, joints, sole points, contact, initial state) as JSON: the one
    /// description other engines (the benchmark's MuJoCo model) are built from.
    Robot,
    /// Print speed figures: plant real-time factor standing and walking, controller step time
    /// (run with --release for meaningful numbers).
    Bench {
        /// Only this engine's figures (reduced or rapier; default: both).
        #[arg(long, value_parser = ["reduced", "rapier"])]
        engine: Option<String>,
        /// Set a plant parameter by its FMI name, e.g. contact.damping_depth=1e-6 (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        sets: Vec<String>,
    },
}

/// One FMU of the project: its model and the cdylib crate that exports it.
struct Fmu {
    identifier: &'static str,
    crate_name: &'static str,
    xml: fn() -> Result<String, String>,
}

const FMUS: [Fmu; 2] = [
    Fmu { identifier: "HexapodPlant", crate_name: "fmu-plant", xml: model_description::<Plant> },
    Fmu { identifier: "HexapodController", crate_name: "fmu-controller", xml: model_description::<Controller> },
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

/// Where cargo puts its build output (`CARGO_TARGET_DIR`, else the workspace's target/).
fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root().join("target"))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.task {
        Task::Fmus { out } => build_fmus(&root().join(out)),
        Task::CheckModelDescriptions => check_model_descriptions(),
        Task::Mocks { out } => build_mocks(&root().join(out)),
        Task::Bench { engine, sets } => bench::run(engine.as_deref(), &sets),
        Task::Robot => robot::run(),
        Task::Design { params } => design::run(params.as_deref()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

fn committed_path(fmu: &Fmu) -> PathBuf {
    root().join("modelDescription").join(format!("{}.xml", fmu.identifier))
}

fn check_model_descriptions() -> Result<(), String> {
    let mut stale = Vec::new();
    for fmu in &FMUS {
        let generated = (fmu.xml)()?;
        let path = committed_path(fmu);
        let committed = fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        if committed != generated {
            stale.push(path.display().to_string());
        }
    }
    if stale.is_empty() {
        println!("modelDescription/ is up to date");
        Ok(())
    } else {
        Err(format!(
            "{} differ(s) from the generated model description; run `cargo xtask fmus` and commit the result",
            stale.join(", ")
        ))
    }
}

/// `cargo build --release ARGS` in the workspace (the cargo that runs xtask); `what` names the
/// build in the error.
fn cargo_build(args: &[&str], what: &str) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root())
        .args(["build", "--release"])
        .args(args)
        .status()
        .map_err(|e| format!("cannot run cargo in {}: {e}", root().display()))?;
    if !status.success() {
        return Err(format!("cargo build of {what} failed"));
    }
    Ok(())
}

fn build_fmus(out: &Path) -> Result<(), String> {
    let packages: Vec<&str> = FMUS.iter().flat_map(|fmu| ["-p", fmu.crate_name]).collect();
    cargo_build(&packages, "the FMU libraries")?;
    fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    fs::create_dir_all(root().join("modelDescription")).map_err(|e| e.to_string())?;
    let target = target_dir();
    for fmu in &FMUS {
        let xml = (fmu.xml)()?;
        fs::write(committed_path(fmu), &xml).map_err(|e| e.to_string())?;
        let lib = target.join("release").join(format!("lib{}.so", fmu.crate_name.replace('-', "_")));
        let binary = fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
        accepts_guid(fmu.identifier, &xml, &binary, "fmus")?;
        let path = out.join(format!("{}.fmu", fmu.identifier));
        write_fmu(&path, &xml, fmu.identifier, &binary)?;
        println!("{} ({} kB)", path.display(), fs::metadata(&path).map(|m| m.len() / 1024).unwrap_or(0));
    }
    Ok(())
}

/// The mock FMUs: examples of fmu-mocks, one shared library each (`crate_name` is the
/// example's name here).
const MOCKS: [Fmu; 2] = [
    Fmu { identifier: "MockPlant", crate_name: "mock_plant", xml: model_description::<fmu_mocks::MockPlant> },
    Fmu {
        identifier: "MockController",
        crate_name: "mock_controller",
        xml: model_description::<fmu_mocks::MockController>,
    },
];

fn build_mocks(out: &Path) -> Result<(), String> {
    cargo_build(&["-p", "fmu-mocks", "--examples"], "the mock FMU libraries")?;
    fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let target = target_dir();
    for mock in &MOCKS {
        let lib = target.join("release").join("examples").join(format!("lib{}.so", mock.crate_name));
        let binary = fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
        let xml = (mock.xml)()?;
        accepts_guid(mock.identifier, &xml, &binary, "mocks")?;
        let path = out.join(format!("{}.fmu", mock.identifier));
        write_fmu(&path, &xml, mock.identifier, &binary)?;
        println!("{}", path.display());
    }
    Ok(())
}

/// The library `binary` instantiates (fmi-rs's importer, co-simulation) with the GUID of the
/// model description `xml` it is packaged with. The description is generated from this
/// program's build of the models and the library by the cargo build it starts: sources edited
/// in between give a library whose GUID differs, which every importer would refuse. This finds
/// it here, with a message saying what to do (run `cargo xtask <task>` again), instead of
/// packaging it.
fn accepts_guid(identifier: &str, xml: &str, binary: &[u8], task: &str) -> Result<(), String> {
    use fmi2_export::fmi_rs::fmi2::{CS, FMU2, PLATFORM, log::Logger, types::fmi2Status};
    use fmi2_export::fmi_rs::model_description::fmi2::ModelDescription;
    use std::sync::{Arc, Mutex};

    #[derive(Default)]
    struct Messages(Mutex<Vec<String>>);
    impl Logger for Messages {
        fn log_call(&self, _status: fmi2Status, _message: &str) {}
        fn log_message(&self, _status: fmi2Status, _category: &str, message: &str) {
            self.0.lock().unwrap_or_else(|e| e.into_inner()).push(message.to_owned());
        }
    }

    let guid = ModelDescription::from_string(xml).map_err(|e| format!("{identifier}: {e:?}"))?.guid;
    let dir = std::env::temp_dir().join(format!("xtask-guid-{identifier}-{}", std::process::id()));
    let bin = dir.join("binaries").join(PLATFORM);
    let result = (|| {
        fs::create_dir_all(&bin).map_err(|e| format!("{}: {e}", bin.display()))?;
        let so = bin.join(format!("{identifier}{}", std::env::consts::DLL_SUFFIX));
        fs::write(&so, binary).map_err(|e| format!("{}: {e}", so.display()))?;
        let log = Arc::new(Messages::default());
        match FMU2::<CS>::new(&dir, identifier, "guid-check", &guid, false, false, false, log.clone(), false) {
            Ok(_) => Ok(()),
            Err(e) => Err(format!(
                "{identifier}: the built library does not instantiate with the GUID {guid} of the generated \
                 model description ({e:?}; its log: {}). Were sources edited while it was built? Run \
                 `cargo xtask {task}` again.",
                log.0.lock().unwrap_or_else(|e| e.into_inner()).join(" | ")
            )),
        }
    })();
    let _ = fs::remove_dir_all(&dir);
    result
}

fn write_fmu(path: &Path, xml: &str, identifier: &str, binary: &[u8]) -> Result<(), String> {
    let file = fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let err = |e: zip::result::ZipError| format!("{}: {e}", path.display());
    zip.start_file("modelDescription.xml", options).map_err(err)?;
    zip.write_all(xml.as_bytes()).map_err(|e| e.to_string())?;
    zip.add_directory("binaries/", options).map_err(err)?;
    zip.add_directory("binaries/linux64/", options).map_err(err)?;
    zip.start_file(format!("binaries/linux64/{identifier}.so"), options.unix_permissions(0o755)).map_err(err)?;
    zip.write_all(binary).map_err(|e| e.to_string())?;
    zip.add_directory("resources/", options).map_err(err)?;
    zip.finish().map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::Model;

    /// The committed model descriptions are what the code generates.
    #[test]
    fn committed_model_descriptions_are_current() {
        check_model_descriptions().unwrap();
    }

    /// fmi-rs's validation finds no error in either generated model description.
    #[test]
    fn model_descriptions_validate() {
        for fmu in &FMUS {
            let xml = (fmu.xml)().unwrap();
            fmi2_export::xml::validate(&xml).unwrap_or_else(|e| panic!("{}: {e:?}", fmu.identifier));
        }
        for mock in &MOCKS {
            let xml = (mock.xml)().unwrap();
            fmi2_export::xml::validate(&xml).unwrap_or_else(|e| panic!("{}: {e:?}", mock.identifier));
        }
    }

    /// The packaging check refuses a library whose GUID is not the description's, and
    /// accepts the one that is (the plant's library as `make test` builds it first).
    #[test]
    fn packaging_refuses_a_library_of_another_description() {
        let lib = target_dir().join("release").join("libfmu_plant.so");
        let binary = fs::read(&lib)
            .unwrap_or_else(|e| panic!("{}: {e}; build the FMUs first (`cargo xtask fmus`)", lib.display()));
        let xml = (FMUS[0].xml)().unwrap();
        accepts_guid("HexapodPlant", &xml, &binary, "fmus").unwrap();
        let guid = fmi2_export::guid::<Plant>().unwrap();
        let other = xml.replace(&guid, "{00000000-0000-0000-0000-000000000000}");
        let err = accepts_guid("HexapodPlant", &other, &binary, "fmus").unwrap_err();
        assert!(err.contains("does not instantiate with the GUID") && err.contains("cargo xtask fmus"), "{err}");
    }

    #[test]
    fn both_fmus_are_co_simulation_with_their_identifier() {
        assert_eq!(Plant::info().model_identifier, "HexapodPlant");
        assert_eq!(Controller::info().model_identifier, "HexapodController");
    }
}
