//! The CiA 402 drive state machine (CiA 402-2, "Finite state automaton"): the controlword's
//! commands, the states and their statuswords. A drive applies torque only in
//! [`State::OperationEnabled`].
//!
//! Transitions (numbers as in CiA 402): 2 shutdown, 3 switch on, 3+4 switch on and enable at
//! once, 4 enable operation, 5 disable operation, 6 and 8 shutdown, 7, 9, 10 and 12 disable
//! voltage (7 and 10 also on quick stop), 11 quick stop, 13 and 14 a fault (through fault
//! reaction active, which ends at once: the torque is zero), 15 fault reset (a rising edge of
//! bit 7), 16 enable operation from quick stop active (quick stop option code 6: the drive
//! stays in quick stop active until told otherwise).

/// The states. `NotReadyToSwitchOn` and `FaultReactionActive` pass at once and are never seen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum State {
    SwitchOnDisabled,
    ReadyToSwitchOn,
    SwitchedOn,
    OperationEnabled,
    QuickStopActive,
    Fault,
}

/// Statusword bits besides the state pattern.
pub const SW_VOLTAGE_ENABLED: u16 = 1 << 4;
pub const SW_REMOTE: u16 = 1 << 9;
pub const SW_INTERNAL_LIMIT: u16 = 1 << 11;

/// Controlword bit 7: fault reset (on its rising edge).
pub const CW_FAULT_RESET: u16 = 1 << 7;
/// The controlword a master sends to enable operation (switch on, enable voltage, quick stop
/// off, enable operation).
pub const CW_ENABLE_OPERATION: u16 = 0x000F;
pub const CW_SHUTDOWN: u16 = 0x0006;
pub const CW_SWITCH_ON: u16 = 0x0007;
pub const CW_QUICK_STOP: u16 = 0x0002;
pub const CW_DISABLE_VOLTAGE: u16 = 0x0000;

impl State {
    /// The state's statusword pattern (bits 0-3, 5, 6; CiA 402 Table "State coding").
    pub fn statusword(self) -> u16 {
        match self {
            State::SwitchOnDisabled => 0x0040,
            State::ReadyToSwitchOn => 0x0021 | SW_VOLTAGE_ENABLED,
            State::SwitchedOn => 0x0023 | SW_VOLTAGE_ENABLED,
            State::OperationEnabled => 0x0027 | SW_VOLTAGE_ENABLED,
            State::QuickStopActive => 0x0007 | SW_VOLTAGE_ENABLED,
            State::Fault => 0x0008,
        }
    }

    /// The state a statusword shows (a master reading it), if it is one of the patterns.
    pub fn of_statusword(sw: u16) -> Option<State> {
        [
            State::SwitchOnDisabled,
            State::ReadyToSwitchOn,
            State::SwitchedOn,
            State::OperationEnabled,
            State::QuickStopActive,
            State::Fault,
        ]
        .into_iter()
        .find(|s| {
            let mask = if matches!(s, State::SwitchOnDisabled | State::Fault) { 0x4F } else { 0x6F };
            sw & mask == s.statusword() & mask
        })
    }
}

/// The commands of a controlword (CiA 402 Table "Command coding"; bit 7 is handled apart).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Command {
    Shutdown,
    SwitchOn,
    SwitchOnEnable,
    DisableVoltage,
    QuickStop,
    DisableOperation,
    EnableOperation,
}

fn command(cw: u16) -> Option<Command> {
    if cw & 0x0002 == 0 {
        return Some(Command::DisableVoltage);
    }
    if cw & 0x0006 == 0x0002 {
        return Some(Command::QuickStop);
    }
    match cw & 0x000F {
        0x0006 | 0x000E => Some(Command::Shutdown),
        0x0007 => Some(Command::SwitchOn),
        0x000F => Some(Command::SwitchOnEnable),
        _ => None,
    }
    .map(|c| match c {
        // from switched on / operation enabled, 0x7 and 0xF mean disable / enable operation
        Command::SwitchOn => Command::DisableOperation,
        Command::SwitchOnEnable => Command::EnableOperation,
        c => c,
    })
}

/// One drive's state machine.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Machine {
    pub state: State,
    /// The last controlword, for the fault reset's rising edge.
    last_cw: u16,
}

impl Default for Machine {
    fn default() -> Machine {
        Machine { state: State::SwitchOnDisabled, last_cw: 0 }
    }
}

impl Machine {
    /// Act on a controlword.
    pub fn controlword(&mut self, cw: u16) {
        let rising_reset = cw & CW_FAULT_RESET != 0 && self.last_cw & CW_FAULT_RESET == 0;
        self.last_cw = cw;
        if self.state == State::Fault {
            if rising_reset {
                self.state = State::SwitchOnDisabled; // 15
            }
            return;
        }
        if cw & CW_FAULT_RESET != 0 {
            return; // bit 7 outside fault: no command (CiA 402: fault reset has priority)
        }
        let Some(c) = command(cw) else { return };
        use Command::*;
        use State::*;
        self.state = match (self.state, c) {
            (SwitchOnDisabled, Shutdown) => ReadyToSwitchOn,              // 2
            (ReadyToSwitchOn, DisableOperation) => SwitchedOn,            // 3
            (ReadyToSwitchOn, EnableOperation) => OperationEnabled,       // 3 + 4
            (SwitchedOn, EnableOperation) => OperationEnabled,            // 4
            (OperationEnabled, DisableOperation) => SwitchedOn,           // 5
            (SwitchedOn | OperationEnabled, Shutdown) => ReadyToSwitchOn, // 6, 8
            (ReadyToSwitchOn | SwitchedOn, DisableVoltage | QuickStop) => SwitchOnDisabled, // 7, 10
            (OperationEnabled | QuickStopActive, DisableVoltage) => SwitchOnDisabled, // 9, 12
            (OperationEnabled, QuickStop) => QuickStopActive,             // 11
            (QuickStopActive, EnableOperation) => OperationEnabled,       // 16
            (s, _) => s,
        };
    }

    /// A fault (13, 14): the drive is in fault until a fault reset.
    pub fn fault(&mut self) {
        self.state = State::Fault;
    }

    /// May the drive apply torque?
    pub fn enabled(&self) -> bool {
        self.state == State::OperationEnabled
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_enable_sequence_and_back() {
        let mut m = Machine::default();
        assert_eq!(m.state.statusword() & 0x4F, 0x40);
        for (cw, s) in [
            (CW_SHUTDOWN, State::ReadyToSwitchOn),
            (CW_SWITCH_ON, State::SwitchedOn),
            (CW_ENABLE_OPERATION, State::OperationEnabled),
            (CW_SWITCH_ON, State::SwitchedOn),
            (CW_ENABLE_OPERATION, State::OperationEnabled),
            (CW_SHUTDOWN, State::ReadyToSwitchOn),
            (CW_ENABLE_OPERATION, State::OperationEnabled),
            (CW_DISABLE_VOLTAGE, State::SwitchOnDisabled),
        ] {
            m.controlword(cw);
            assert_eq!(m.state, s, "after {cw:#06x}");
            assert_eq!(State::of_statusword(m.state.statusword()), Some(s));
        }
        // enable operation without the preceding shutdown does nothing
        m.controlword(CW_ENABLE_OPERATION);
        assert_eq!(m.state, State::SwitchOnDisabled);
    }

    #[test]
    fn quick_stop_stays_until_enabled_or_disabled() {
        let mut m = Machine::default();
        for cw in [CW_SHUTDOWN, CW_ENABLE_OPERATION, CW_QUICK_STOP] {
            m.controlword(cw);
        }
        assert_eq!(m.state, State::QuickStopActive);
        assert!(!m.enabled());
        m.controlword(CW_QUICK_STOP);
        assert_eq!(m.state, State::QuickStopActive);
        m.controlword(CW_ENABLE_OPERATION);
        assert!(m.enabled());
        m.controlword(CW_QUICK_STOP);
        m.controlword(CW_DISABLE_VOLTAGE);
        assert_eq!(m.state, State::SwitchOnDisabled);
    }

    #[test]
    fn a_fault_is_left_only_by_a_rising_fault_reset() {
        let mut m = Machine::default();
        for cw in [CW_SHUTDOWN, CW_ENABLE_OPERATION] {
            m.controlword(cw);
        }
        m.fault();
        assert_eq!(State::of_statusword(m.state.statusword()), Some(State::Fault));
        m.controlword(CW_ENABLE_OPERATION);
        assert_eq!(m.state, State::Fault, "commands are ignored in fault");
        m.controlword(CW_ENABLE_OPERATION | CW_FAULT_RESET);
        assert_eq!(m.state, State::SwitchOnDisabled);
        // holding bit 7 is no second reset; a new fault needs a new edge
        m.controlword(CW_SHUTDOWN);
        m.fault();
        m.controlword(CW_FAULT_RESET);
        assert_eq!(m.state, State::SwitchOnDisabled, "bit 7 went 0 -> 1 (the shutdown had it 0)");
        m.fault();
        m.controlword(CW_FAULT_RESET);
        assert_eq!(m.state, State::Fault, "no edge: bit 7 was already 1");
        m.controlword(0);
        m.controlword(CW_FAULT_RESET);
        assert_eq!(m.state, State::SwitchOnDisabled);
    }
}
