//! The FMI 2.0 call-sequence state machines as data: Co-Simulation (FMI 2.0.x, section 4.2.4)
//! and Model Exchange (section 3.2.3).
//!
//! One bit per state, one mask of allowed states per function ([`allowed`]), one test at entry
//! ([`check`]). The two interfaces share the states Instantiated, InitializationMode,
//! Terminated, Error and Fatal; the step states are CS only, EventMode and ContinuousTimeMode
//! ME only. A function of one interface only ([`Function::interface`]) is refused on an instance
//! of the other whatever its state. The tables are the standard's "state table of allowed
//! function calls" for each interface; the unit tests repeat them row by row in the standard's
//! own layout.

use super::FmiError;

/// A state of an FMI 2.0 CS slave. The discriminant is the state's bit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum State {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepInProgress = 1 << 3,
    StepFailed = 1 << 4,
    StepCanceled = 1 << 5,
    Terminated = 1 << 6,
    Error = 1 << 7,
    Fatal = 1 << 8,
    /// Model Exchange: after fmi2ExitInitializationMode and fmi2EnterEventMode.
    EventMode = 1 << 9,
    /// Model Exchange: between fmi2EnterContinuousTimeMode and the next event.
    ContinuousTimeMode = 1 << 10,
}

/// Which interface an instance was instantiated for (`fmuType`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl State {
    /// The Model Exchange states, in the column order of the standard's ME table (section
    /// 3.2.3): instantiated, initialization mode, continuous-time mode, event mode,
    /// terminated, error, fatal.
    pub const ME: [State; 7] = [
        State::Instantiated,
        State::InitializationMode,
        State::ContinuousTimeMode,
        State::EventMode,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
    /// Every CS state, in the column order of the standard's table (start/end is not an
    /// instance state: no instance exists there).
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
    /// This state's bit.
    pub fn bit(self) -> u16 {
        self as u16
    }
}

/// The FMI 2.0 functions a CS FMU exports (those that take an instance).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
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
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    // Model Exchange only (section 3.2).
    SetTime,
    SetContinuousStates,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

impl Function {
    /// The C name, for log messages.
    pub fn name(self) -> &'static str {
        use Function::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFmuState => "fmi2GetFMUstate",
            SetFmuState => "fmi2SetFMUstate",
            FreeFmuState => "fmi2FreeFMUstate",
            SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            SerializeFmuState => "fmi2SerializeFMUstate",
            DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
            SetTime => "fmi2SetTime",
            SetContinuousStates => "fmi2SetContinuousStates",
            EnterEventMode => "fmi2EnterEventMode",
            NewDiscreteStates => "fmi2NewDiscreteStates",
            EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            GetDerivatives => "fmi2GetDerivatives",
            GetEventIndicators => "fmi2GetEventIndicators",
            GetContinuousStates => "fmi2GetContinuousStates",
            GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The interface this function belongs to, `None` for the common functions (FMI 2.0
    /// sections 2.1, 3.2 and 4.2).
    pub fn interface(self) -> Option<Interface> {
        use Function::*;
        match self {
            SetRealInputDerivatives
            | GetRealOutputDerivatives
            | DoStep
            | CancelStep
            | GetStatus
            | GetRealStatus
            | GetIntegerStatus
            | GetBooleanStatus
            | GetStringStatus => Some(Interface::CoSimulation),
            SetTime
            | SetContinuousStates
            | EnterEventMode
            | NewDiscreteStates
            | EnterContinuousTimeMode
            | CompletedIntegratorStep
            | GetDerivatives
            | GetEventIndicators
            | GetContinuousStates
            | GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }
}

const INST: u16 = State::Instantiated as u16;
const INIT: u16 = State::InitializationMode as u16;
const DONE: u16 = State::StepComplete as u16;
const PROG: u16 = State::StepInProgress as u16;
const FAIL: u16 = State::StepFailed as u16;
const CANC: u16 = State::StepCanceled as u16;
const TERM: u16 = State::Terminated as u16;
const ERR: u16 = State::Error as u16;
const EVT: u16 = State::EventMode as u16;
const CONT: u16 = State::ContinuousTimeMode as u16;

/// The states in which `f` may be called. Where the standard allows a getter "for debugging
/// only" (footnotes 7 and 8 of the table), the call is allowed.
pub fn allowed(f: Function) -> u16 {
    use Function::*;
    // Reference-FMUs' MASK_fmi2FreeInstance: every state but StepInProgress and Fatal.
    const LIFE: u16 = INST | INIT | DONE | FAIL | CANC | TERM | ERR | EVT | CONT;
    const GET: u16 = INIT | DONE | FAIL | CANC | TERM | ERR | EVT | CONT;
    const STATUS: u16 = DONE | PROG | FAIL | TERM;
    const ME_RUN: u16 = EVT | CONT;
    match f {
        SetDebugLogging => LIFE | PROG,
        FreeInstance | Reset => LIFE,
        SetupExperiment | EnterInitializationMode => INST,
        ExitInitializationMode => INIT,
        Terminate => DONE | FAIL | ME_RUN,
        GetReal | GetInteger | GetBoolean | GetString => GET,
        // Footnotes 1, 3, 6 (CS) and 1, 3, 4, 5 (ME): which variables may be set in each state
        // is checked per variable.
        SetReal | SetInteger | SetBoolean | SetString => INST | INIT | DONE | ME_RUN,
        GetFmuState | SetFmuState | FreeFmuState => LIFE,
        SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => LIFE,
        GetDirectionalDerivative => GET,
        SetRealInputDerivatives => INST | INIT | DONE,
        GetRealOutputDerivatives => DONE | FAIL | CANC | TERM | ERR,
        DoStep => DONE,
        CancelStep => PROG,
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => STATUS,
        SetTime | EnterEventMode => ME_RUN,
        SetContinuousStates | CompletedIntegratorStep => CONT,
        NewDiscreteStates | EnterContinuousTimeMode => EVT,
        GetDerivatives => ME_RUN | TERM | ERR,
        GetEventIndicators | GetContinuousStates => INIT | ME_RUN | TERM | ERR,
        GetNominalsOfContinuousStates => INST | ME_RUN | TERM | ERR,
    }
}

/// Refuse `f` on an instance of the other interface, with a reason.
pub fn check_interface(f: Function, interface: Interface) -> Result<(), FmiError> {
    match f.interface() {
        Some(i) if i != interface => Err(FmiError::error(format!(
            "not available: this instance was instantiated for {interface:?} and the function is {i:?} only"
        ))),
        _ => Ok(()),
    }
}

/// Refuse `f` in `state` with the standard's wording.
pub fn check(f: Function, state: State) -> Result<(), FmiError> {
    if allowed(f) & state.bit() != 0 {
        Ok(())
    } else {
        // The caller's `Instance::fail` prefixes the function name.
        Err(FmiError::error(format!(
            "illegal call sequence: not allowed in state {state:?}"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Function::*;

    /// The FMI 2.0.x Co-Simulation state table (section 4.2.4), transcribed column by column:
    /// instantiated, initialization mode, stepComplete, stepInProgress, stepFailed,
    /// stepCanceled, terminated, error, fatal. `x` = allowed, a digit = allowed with that
    /// footnote (the value is meaningful only for debugging, or only for some variables),
    /// `-` = not allowed. The start/end column (only fmi2GetTypesPlatform, fmi2GetVersion and
    /// fmi2Instantiate) has no instance and is not part of the mask.
    const TABLE: &[(Function, &str)] = &[
        (SetDebugLogging, "xxxxxxxx-"),
        (FreeInstance, "xxx-xxxx-"),
        (SetupExperiment, "x--------"),
        (EnterInitializationMode, "x--------"),
        (ExitInitializationMode, "-x-------"),
        (Terminate, "--x-x----"),
        (Reset, "xxx-xxxx-"),
        (GetReal, "-2x-87x7-"),
        (GetInteger, "-2x-87x7-"),
        (GetBoolean, "-2x-87x7-"),
        (GetString, "-2x-87x7-"),
        (SetReal, "136------"),
        (SetInteger, "136------"),
        (SetBoolean, "136------"),
        (SetString, "136------"),
        (GetFmuState, "xxx-87x7-"),
        (SetFmuState, "xxx-xxxx-"),
        (FreeFmuState, "xxx-xxxx-"),
        (SerializedFmuStateSize, "xxx-xxxx-"),
        (SerializeFmuState, "xxx-xxxx-"),
        (DeSerializeFmuState, "xxx-xxxx-"),
        (GetDirectionalDerivative, "-xx-87x7-"),
        (SetRealInputDerivatives, "xxx------"),
        (GetRealOutputDerivatives, "--x-8xx7-"),
        (DoStep, "--x------"),
        (CancelStep, "---x-----"),
        (GetStatus, "--xxx-x--"),
        (GetRealStatus, "--xxx-x--"),
        (GetIntegerStatus, "--xxx-x--"),
        (GetBooleanStatus, "--xxx-x--"),
        (GetStringStatus, "--xxx-x--"),
    ];

    #[test]
    fn table_matches_the_standard_row_by_row() {
        assert_eq!(
            TABLE.len(),
            31,
            "one row per function that takes an instance"
        );
        for (f, row) in TABLE {
            for (state, mark) in State::ALL.iter().zip(row.chars()) {
                let expected = mark != '-';
                let got = check(*f, *state).is_ok();
                assert_eq!(got, expected, "{} in {state:?}", f.name());
            }
        }
    }

    /// The FMI 2.0.x Model Exchange state table (section 3.2.3), column by column:
    /// instantiated, initialization mode, continuous-time mode, event mode, terminated, error,
    /// fatal; marks as in [`TABLE`] (footnotes 1-5: per variable, 7: for debugging only). The
    /// Co-Simulation-only functions are refused by interface, not by state, and are not rows.
    const ME_TABLE: &[(Function, &str)] = &[
        (SetDebugLogging, "xxxxxx-"),
        (FreeInstance, "xxxxxx-"),
        (SetupExperiment, "x------"),
        (EnterInitializationMode, "x------"),
        (ExitInitializationMode, "-x-----"),
        (Terminate, "--xx---"),
        (Reset, "xxxxxx-"),
        (GetReal, "-2xxx7-"),
        (GetInteger, "-2xxx7-"),
        (GetBoolean, "-2xxx7-"),
        (GetString, "-2xxx7-"),
        (SetReal, "1345---"),
        (SetInteger, "1345---"),
        (SetBoolean, "1345---"),
        (SetString, "1345---"),
        (GetFmuState, "xxxxx7-"),
        (SetFmuState, "xxxxxx-"),
        (FreeFmuState, "xxxxxx-"),
        (SerializedFmuStateSize, "xxxxxx-"),
        (SerializeFmuState, "xxxxxx-"),
        (DeSerializeFmuState, "xxxxxx-"),
        (GetDirectionalDerivative, "-xxxx7-"),
        (EnterEventMode, "--xx---"),
        (NewDiscreteStates, "---x---"),
        (EnterContinuousTimeMode, "---x---"),
        (CompletedIntegratorStep, "--x----"),
        (SetTime, "--xx---"),
        (SetContinuousStates, "--x----"),
        (GetEventIndicators, "-xxxx7-"),
        (GetContinuousStates, "-xxxx7-"),
        (GetDerivatives, "--xxx7-"),
        (GetNominalsOfContinuousStates, "x-xxx7-"),
    ];

    #[test]
    fn me_table_matches_the_standard_row_by_row() {
        assert_eq!(
            ME_TABLE.len(),
            32,
            "one row per ME function that takes an instance"
        );
        for (f, row) in ME_TABLE {
            assert_ne!(f.interface(), Some(Interface::CoSimulation), "{}", f.name());
            assert!(check_interface(*f, Interface::ModelExchange).is_ok());
            for (state, mark) in State::ME.iter().zip(row.chars()) {
                let expected = mark != '-';
                let got = check(*f, *state).is_ok();
                assert_eq!(got, expected, "{} in {state:?}", f.name());
            }
        }
    }

    #[test]
    fn functions_of_the_other_interface_are_refused_with_a_reason() {
        for (f, _) in ME_TABLE {
            let cs = check_interface(*f, Interface::CoSimulation);
            assert_eq!(cs.is_err(), f.interface() == Some(Interface::ModelExchange));
        }
        for (f, _) in TABLE {
            let me = check_interface(*f, Interface::ModelExchange);
            assert_eq!(me.is_err(), f.interface() == Some(Interface::CoSimulation));
            // The CS-only functions are also refused in every ME state.
            if f.interface() == Some(Interface::CoSimulation) {
                for s in [State::EventMode, State::ContinuousTimeMode] {
                    assert!(check(*f, s).is_err(), "{} in {s:?}", f.name());
                }
            }
        }
        let e = check_interface(SetTime, Interface::CoSimulation).unwrap_err();
        assert!(e.message.contains("CoSimulation"), "{}", e.message);
    }

    #[test]
    fn nothing_is_allowed_after_fatal() {
        for (f, _) in TABLE.iter().chain(ME_TABLE) {
            assert!(check(*f, State::Fatal).is_err(), "{}", f.name());
        }
    }

    #[test]
    fn refusal_names_the_state_and_leaves_the_function_to_the_caller() {
        // `Instance::fail` prefixes the function name; the message must not name it again
        // (see the exports test terminate_after_terminate_is_refused_naming_the_function_once).
        let e = check(DoStep, State::Instantiated).unwrap_err();
        assert_eq!(e.status, super::super::Status::Error);
        assert_eq!(
            e.message,
            "illegal call sequence: not allowed in state Instantiated"
        );
    }
}
