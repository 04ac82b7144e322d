//! An FMI 2.0 Co-Simulation FMU, imported through `fmi-rs`.

use std::path::Path;
use std::sync::{Arc, Mutex};

use fmi_rs::fmi2::log::Logger;
use fmi_rs::fmi2::types::{fmi2Boolean, fmi2Status};
use fmi_rs::fmi2::{CS, FMU2};
use fmi_rs::model_description::fmi2::{Causality, ModelDescription, VariableType};

use crate::mapping::{Direction, VarKind, Variable};

/// FMU log messages go to stderr, prefixed with the instance; errors are kept for the report.
struct BridgeLogger {
    label: String,
    errors: Mutex<Vec<String>>,
}

impl Logger for BridgeLogger {
    fn log_call(&self, _status: fmi2Status, message: &str) {
        eprintln!("[{}] call {message}", self.label);
    }

    fn log_message(&self, status: fmi2Status, category: &str, message: &str) {
        let line = format!("[{}] {status:?} [{category}] {}", self.label, message.trim_end());
        eprintln!("{line}");
        if matches!(status, fmi2Status::Error | fmi2Status::Fatal | fmi2Status::Discard) {
            self.errors.lock().unwrap_or_else(|e| e.into_inner()).push(line);
        }
    }
}

/// A loaded, instantiated FMU.
pub struct Fmu {
    // field order: the instance is freed before the extracted files are removed
    instance: Arc<FMU2<CS>>,
    logger: Arc<BridgeLogger>,
    pub model_description: ModelDescription,
    _unzipdir: tempfile_dir::Dir,
    pub path: String,
}

mod tempfile_dir {
    /// The extraction folder of the FMU (removed on drop).
    pub struct Dir(#[allow(dead_code)] pub fmi_rs::fmi2::builder::FMU2Builder);
}

fn status_ok(s: fmi2Status) -> bool {
    matches!(s, fmi2Status::Ok | fmi2Status::Warning)
}

impl Fmu {
    /// Extract, read the model description, load the binary and instantiate for Co-Simulation.
    pub fn load(path: &Path, instance_name: &str, logging: bool) -> Result<Fmu, String> {
        let shown = path.display().to_string();
        if !path.is_file() {
            return Err(format!("cannot read FMU {shown}: no such file"));
        }
        let builder =
            fmi_rs::fmi2::builder::FMU2Builder::new(&path).map_err(|e| format!("cannot read FMU {shown}: {e}"))?;
        let md_path = builder.unzipdir.path().join("modelDescription.xml");
        let model_description = ModelDescription::from_path(&md_path).map_err(|e| format!("FMU {shown}: {e}"))?;
        // fmi-rs checks variable names with a flex/bison parser that keeps global state: two
        // threads validating at once crash (seen as SIGSEGV in yylex). One at a time.
        static VALIDATION: Mutex<()> = Mutex::new(());
        let problems = {
            let _one = VALIDATION.lock().unwrap_or_else(|e| e.into_inner());
            model_description.validate()
        };
        if !problems.is_empty() {
            let list: Vec<String> = problems.iter().map(|p| format!("{p:?}")).collect();
            return Err(format!("FMU {shown}: invalid modelDescription.xml: {}", list.join("; ")));
        }
        let cs = model_description
            .coSimulation
            .as_ref()
            .ok_or_else(|| format!("FMU {shown} has no Co-Simulation interface"))?;
        let logger = Arc::new(BridgeLogger { label: instance_name.to_owned(), errors: Mutex::new(Vec::new()) });
        let instance = FMU2::<CS>::new(
            builder.unzipdir.path(),
            &cs.modelIdentifier,
            instance_name,
            &model_description.guid,
            false,
            logging,
            false,
            logger.clone(),
            !cs.canNotUseMemoryManagementFunctions,
        )
        .map_err(|e| format!("cannot instantiate FMU {shown}: {e}"))?;
        Ok(Fmu { instance, logger, model_description, _unzipdir: tempfile_dir::Dir(builder), path: shown })
    }

    fn fail(&self, what: &str) -> String {
        let errors = self.logger.errors.lock().unwrap_or_else(|e| e.into_inner());
        let detail = errors.last().map(|m| format!(": {m}")).unwrap_or_default();
        format!("FMU {}: {what} failed{detail}", self.path)
    }

    fn check(&self, status: fmi2Status, what: &str) -> Result<(), String> {
        if status_ok(status) { Ok(()) } else { Err(self.fail(what)) }
    }

    /// A variable by name with the causality a mapping direction needs.
    pub fn variable(&self, name: &str, dir: Direction) -> Result<Variable, String> {
        let (var, causality) = self.any_variable(name)?;
        let ok = match dir {
            Direction::Input => matches!(causality, Causality::Input),
            Direction::Output => matches!(causality, Causality::Output | Causality::Local),
        };
        if !ok {
            let want = if dir == Direction::Input { "an input" } else { "an output" };
            return Err(format!("FMU variable '{name}' is not {want} (causality {causality:?})"));
        }
        Ok(var)
    }

    /// A variable by name, any causality (for start values and recording).
    pub fn any_variable(&self, name: &str) -> Result<(Variable, Causality), String> {
        let v = self
            .model_description
            .modelVariables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("the FMU has no variable '{name}'"))?;
        Ok((
            Variable { name: name.to_owned(), vr: v.valueReference, kind: kind_of(&v.variableType, name)? },
            v.causality,
        ))
    }

    /// All Real/Integer/Boolean outputs, in model-description order.
    pub fn outputs(&self) -> Vec<Variable> {
        self.model_description
            .modelVariables
            .iter()
            .filter(|v| matches!(v.causality, Causality::Output))
            .filter_map(|v| {
                kind_of(&v.variableType, &v.name).ok().map(|kind| Variable {
                    name: v.name.clone(),
                    vr: v.valueReference,
                    kind,
                })
            })
            .collect()
    }

    /// Set a start value (parameter or input) from text; the text is parsed by the variable's type.
    pub fn set_start(&self, name: &str, text: &str) -> Result<(), String> {
        let (var, causality) = self.any_variable(name)?;
        if !matches!(causality, Causality::Parameter | Causality::Input) {
            return Err(format!("FMU variable '{name}' is not a parameter or input (causality {causality:?})"));
        }
        let bad = |t: &str| format!("value '{text}' for '{name}' is not a{t}");
        match var.kind {
            VarKind::Real => {
                let v: f64 = text.trim().parse().map_err(|_| bad(" number"))?;
                self.set_real(&[var.vr], &[v])
            }
            VarKind::Integer => {
                let v: i32 = text.trim().parse().map_err(|_| bad("n integer"))?;
                self.check(self.instance.setInteger(&[var.vr], &[v]), &format!("setting {name}"))
            }
            VarKind::Boolean => {
                let v = match text.trim() {
                    "true" | "1" => 1,
                    "false" | "0" => 0,
                    _ => return Err(bad(" boolean (true/false)")),
                };
                self.check(self.instance.setBoolean(&[var.vr], &[v]), &format!("setting {name}"))
            }
        }
    }

    pub fn setup_and_initialize(&self, start: f64, stop: f64) -> Result<(), String> {
        self.check(self.instance.setupExperiment(None, start, Some(stop)), "fmi2SetupExperiment")?;
        self.check(self.instance.enterInitializationMode(), "fmi2EnterInitializationMode")?;
        self.check(self.instance.exitInitializationMode(), "fmi2ExitInitializationMode")
    }

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        self.check(self.instance.setReal(vrs, values), "fmi2SetReal")
    }

    /// Set typed values (`values` as f64: Integer rounded, Boolean = value != 0).
    pub fn set_values(&self, vars: &[Variable], values: &[f64]) -> Result<(), String> {
        for (v, &x) in vars.iter().zip(values) {
            let status = match v.kind {
                VarKind::Real => self.instance.setReal(&[v.vr], &[x]),
                VarKind::Integer => self.instance.setInteger(&[v.vr], &[x.round() as i32]),
                VarKind::Boolean => self.instance.setBoolean(&[v.vr], &[fmi2Boolean::from(x != 0.0)]),
            };
            self.check(status, &format!("setting {}", v.name))?;
        }
        Ok(())
    }

    /// Read typed values as f64.
    pub fn get_values(&self, vars: &[Variable], out: &mut [f64]) -> Result<(), String> {
        for (v, slot) in vars.iter().zip(out.iter_mut()) {
            *slot = match v.kind {
                VarKind::Real => {
                    let mut x = [0.0];
                    self.check(self.instance.getReal(&[v.vr], &mut x), &format!("getting {}", v.name))?;
                    x[0]
                }
                VarKind::Integer => {
                    let mut x = [0];
                    self.check(self.instance.getInteger(&[v.vr], &mut x), &format!("getting {}", v.name))?;
                    f64::from(x[0])
                }
                VarKind::Boolean => {
                    let mut x = [0];
                    self.check(self.instance.getBoolean(&[v.vr], &mut x), &format!("getting {}", v.name))?;
                    f64::from(u8::from(x[0] != 0))
                }
            };
        }
        Ok(())
    }

    pub fn do_step(&self, t: f64, h: f64) -> Result<(), String> {
        self.check(self.instance.doStep(t, h, 1), &format!("fmi2DoStep at t = {t} s"))
    }

    pub fn terminate(&self) -> Result<(), String> {
        self.check(self.instance.terminate(), "fmi2Terminate")
    }

    /// The `DefaultExperiment` stop time, if the FMU gives one (s).
    pub fn default_stop_time(&self) -> Option<f64> {
        self.model_description
            .defaultExperiment
            .as_ref()
            .and_then(|d| d.stopTime.as_deref())
            .and_then(|s| s.trim().parse().ok())
    }
}

fn kind_of(t: &VariableType, name: &str) -> Result<VarKind, String> {
    match t {
        VariableType::Real { .. } => Ok(VarKind::Real),
        VariableType::Integer { .. } | VariableType::Enumeration { .. } => Ok(VarKind::Integer),
        VariableType::Boolean { .. } => Ok(VarKind::Boolean),
        VariableType::String { .. } => Err(format!("FMU variable '{name}' is a String: a CAN signal cannot carry it")),
    }
}
