// A toy model for the tests of the layer, shared by the unit tests (`src/testing.rs`) and
// the integration tests (`tests/common/mod.rs`) through `include!`; the including module
// imports the crate's items (`Model`, `VariableTable`, ...).
//
// A first-order lag  tau * dy/dt = gain * u - y  (solved exactly over each step), held
// while `enable` is false.

/// Value of `u` that makes its setter panic (to test the panic path).
pub const PANIC_INPUT: f64 = 666.0;
/// Inputs with a larger magnitude make `do_step` return a Discard.
pub const DISCARD_INPUT: f64 = 1000.0;
/// Inputs with a larger magnitude make `do_step` log a warning.
pub const WARN_INPUT: f64 = 100.0;

/// Value references of the toy's variables (table positions).
pub mod vr {
    pub const U: u32 = 0;
    pub const ENABLE: u32 = 1;
    pub const Y: u32 = 2;
    pub const ABOVE: u32 = 3;
    pub const STEPS: u32 = 4;
    pub const TAU: u32 = 5;
    pub const GAIN: u32 = 6;
    pub const SUBSTEPS: u32 = 7;
    pub const Y0: u32 = 8;
    pub const RATE: u32 = 9;
    pub const DYDT: u32 = 10;
    pub const COUNT: u32 = 11;
}

/// The toy declares its variables on its fields (`#[derive(Variables)]`), one of each kind.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize, Variables)]
pub struct Toy {
    /// Input, m.
    #[fmi(input, name = "u", unit = "m", check = panic_on, description = "input")]
    pub u: f64,
    #[fmi(input, name = "enable")]
    pub enable: bool,
    /// Output, m.
    #[fmi(output, name = "y", unit = "m", description = "output")]
    pub y: f64,
    /// y > 0.5 m.
    #[fmi(output, name = "above", description = "y > 0.5 m")]
    pub above: bool,
    #[fmi(output, name = "steps", description = "number of steps taken")]
    pub steps: i32,
    /// Time constant, s.
    #[fmi(parameter, name = "tau", unit = "s", min = 0.0, max = 1000.0, check = checks::positive,
          description = "time constant")]
    pub tau: f64,
    #[fmi(tunable, name = "gain", unit = "1")]
    pub gain: f64,
    #[fmi(parameter, name = "substeps", min = 1, max = 100)]
    pub substeps: i32,
    /// Initial output, m.
    #[fmi(parameter, name = "y0", unit = "m")]
    pub y0: f64,
    /// 1 / tau, 1/s (computed at initialisation).
    #[fmi(calculated_parameter, name = "rate", unit = "1/s", description = "1/tau")]
    pub rate: f64,
    /// dy/dt at the end of the last step, m/s.
    #[fmi(local, name = "dydt", unit = "m/s", description = "derivative of y")]
    pub dydt: f64,
}

/// The check of `u`: panics on [`PANIC_INPUT`] (to test the panic path).
fn panic_on(u: &f64) -> Result<(), String> {
    if *u == PANIC_INPUT {
        panic!("the toy panics on u = {u}");
    }
    Ok(())
}

impl Model for Toy {
    fn info() -> ModelInfo {
        ModelInfo {
            model_name: "Toy",
            model_identifier: "toy",
            description: "First-order lag <test> & \"quotes\"",
            package: Package { version: "1.0", authors: "fmi2-export tests", license: "Apache-2.0" },
            default_experiment: Some(DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.1 }),
            variable_step_size: true,
            dependencies: Dependencies::NONE,
        }
    }

    fn variables() -> VariableTable<Self> {
        VariableTable::declared()
    }

    fn new(_env: &Environment) -> ModelResult<Self> {
        Ok(Toy {
            u: 0.0,
            enable: true,
            y: 0.0,
            above: false,
            steps: 0,
            tau: 1.0,
            gain: 1.0,
            substeps: 10,
            y0: 0.0,
            rate: 1.0,
            dydt: 0.0,
        })
    }

    fn initialize(&mut self, start_time: f64, log: &mut Log) -> ModelResult {
        self.y = self.y0;
        self.rate = 1.0 / self.tau;
        self.above = self.y > 0.5;
        log.info(format!("initialized at t = {start_time} s with tau = {} s", self.tau));
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64, log: &mut Log) -> ModelResult {
        if self.u.abs() > DISCARD_INPUT {
            return Err(ModelError::discard(format!("input u = {} m is too large", self.u)));
        }
        if self.u.abs() > WARN_INPUT {
            // '%' and '#' test the escaping of logger messages (printf format, #r1# references).
            let percent = 100.0 * self.u.abs() / WARN_INPUT;
            log.warning(format!("input u = {} m is large ({percent}% of the warning limit, #1)", self.u));
        }
        if self.enable {
            let target = self.gain * self.u;
            let h = step / f64::from(self.substeps);
            for _ in 0..self.substeps {
                self.y = target + (self.y - target) * (-h / self.tau).exp();
            }
            self.dydt = (target - self.y) / self.tau;
        } else {
            self.dydt = 0.0;
        }
        self.above = self.y > 0.5;
        self.steps += 1;
        Ok(())
    }

    fn serialize(&self) -> Option<ModelResult<Vec<u8>>> {
        Some(state::encode(self))
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        state::decode(bytes)
    }
}

/// A model using a unit that is not in the catalogue.
#[derive(Debug, Clone)]
pub struct BadUnit;

impl Model for BadUnit {
    fn info() -> ModelInfo {
        ModelInfo { model_name: "BadUnit", model_identifier: "bad_unit", ..Toy::info() }
    }
    fn variables() -> VariableTable<Self> {
        let mut t = VariableTable::new();
        t.real("distance", |_: &BadUnit| 1.0).output().unit("furlong");
        t
    }
    fn new(_env: &Environment) -> ModelResult<Self> {
        Ok(BadUnit)
    }
    fn initialize(&mut self, _start_time: f64, _log: &mut Log) -> ModelResult {
        Ok(())
    }
    fn do_step(&mut self, _time: f64, _step: f64, _log: &mut Log) -> ModelResult {
        Ok(())
    }
}
