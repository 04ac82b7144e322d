//! The FMI 2.0 call rules as one table: in which state of the Co-Simulation state machine each
//! function may be called (FMI 2.0.4, section 4.2.4; the same table as Reference-FMUs'
//! `MASK_fmi2…` constants). [`crate::instance::Instance`] checks every call against it before
//! doing anything else.

use std::fmt::{self, Debug};

/// States of the FMI 2.0 Co-Simulation state machine (section 4.2.4). `stepInProgress` and
/// `stepCanceled` do not exist: steps are never asynchronous.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    /// `fmi2DoStep` returned `fmi2Discard`; the status functions tell the last good time.
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl State {
    const ALL: [State; 7] = [Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error, Fatal];

    /// The state's code in a serialized FMU state.
    pub(crate) fn code(self) -> u8 {
        Self::ALL.iter().position(|&s| s == self).expect("listed") as u8
    }

    pub(crate) fn from_code(code: u8) -> Option<Self> {
        Self::ALL.get(usize::from(code)).copied()
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        Debug::fmt(self, f)
    }
}

use State::*;

/// The functions whose calls an instance checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    DoStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

/// A set of states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct States(u8);

impl States {
    const fn of(states: &[State]) -> Self {
        let mut bits = 0u8;
        let mut k = 0;
        while k < states.len() {
            bits |= 1 << states[k] as u8;
            k += 1;
        }
        Self(bits)
    }

    pub const fn contains(self, state: State) -> bool {
        self.0 & (1 << state as u8) != 0
    }
}

/// Every state but Fatal.
const ALIVE: States = States::of(&[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error]);
/// Getters: from Initialization Mode on (in StepFailed and Error for debugging only).
const GET: States = States::of(&[InitializationMode, StepComplete, StepFailed, Terminated, Error]);
/// Setters (which variables: [`crate::instance::settable_in`]).
const SET: States = States::of(&[Instantiated, InitializationMode, StepComplete]);
/// The FMU-state functions.
const FMU_STATE: States = ALIVE;
/// The status functions: after a step.
const STATUS: States = States::of(&[StepComplete, StepFailed, Terminated]);

impl Function {
    /// The C name, as messages quote it.
    pub const fn name(self) -> &'static str {
        match self {
            Function::SetDebugLogging => "fmi2SetDebugLogging",
            Function::SetupExperiment => "fmi2SetupExperiment",
            Function::EnterInitializationMode => "fmi2EnterInitializationMode",
            Function::ExitInitializationMode => "fmi2ExitInitializationMode",
            Function::Terminate => "fmi2Terminate",
            Function::Reset => "fmi2Reset",
            Function::GetReal => "fmi2GetReal",
            Function::GetInteger => "fmi2GetInteger",
            Function::GetBoolean => "fmi2GetBoolean",
            Function::GetString => "fmi2GetString",
            Function::SetReal => "fmi2SetReal",
            Function::SetInteger => "fmi2SetInteger",
            Function::SetBoolean => "fmi2SetBoolean",
            Function::SetString => "fmi2SetString",
            Function::GetFmuState => "fmi2GetFMUstate",
            Function::SetFmuState => "fmi2SetFMUstate",
            Function::FreeFmuState => "fmi2FreeFMUstate",
            Function::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Function::SerializeFmuState => "fmi2SerializeFMUstate",
            Function::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Function::DoStep => "fmi2DoStep",
            Function::GetStatus => "fmi2GetStatus",
            Function::GetRealStatus => "fmi2GetRealStatus",
            Function::GetIntegerStatus => "fmi2GetIntegerStatus",
            Function::GetBooleanStatus => "fmi2GetBooleanStatus",
            Function::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states in which the function may be called: the one table.
    pub const fn allowed(self) -> States {
        match self {
            Function::SetDebugLogging | Function::Reset => ALIVE,
            Function::SetupExperiment | Function::EnterInitializationMode => States::of(&[Instantiated]),
            Function::ExitInitializationMode => States::of(&[InitializationMode]),
            Function::Terminate => States::of(&[StepComplete, StepFailed]),
            Function::GetReal | Function::GetInteger | Function::GetBoolean | Function::GetString => GET,
            Function::SetReal | Function::SetInteger | Function::SetBoolean | Function::SetString => SET,
            Function::GetFmuState
            | Function::SetFmuState
            | Function::FreeFmuState
            | Function::SerializedFmuStateSize
            | Function::SerializeFmuState
            | Function::DeSerializeFmuState => FMU_STATE,
            Function::DoStep => States::of(&[StepComplete]),
            Function::GetStatus
            | Function::GetRealStatus
            | Function::GetIntegerStatus
            | Function::GetBooleanStatus
            | Function::GetStringStatus => STATUS,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_follows_the_standard() {
        // FMI 2.0.4, 4.2.4: a few rows of the Co-Simulation table.
        assert!(Function::SetupExperiment.allowed().contains(Instantiated));
        assert!(!Function::SetupExperiment.allowed().contains(InitializationMode));
        assert!(Function::GetReal.allowed().contains(InitializationMode));
        assert!(!Function::GetReal.allowed().contains(Instantiated));
        assert!(Function::DoStep.allowed().contains(StepComplete));
        assert!(!Function::DoStep.allowed().contains(StepFailed));
        assert!(Function::Terminate.allowed().contains(StepFailed));
        for f in [Function::Reset, Function::GetReal, Function::SetFmuState, Function::DoStep] {
            assert!(!f.allowed().contains(Fatal), "{f:?} in Fatal");
        }
        assert_eq!(Function::GetFmuState.name(), "fmi2GetFMUstate");
    }
}
