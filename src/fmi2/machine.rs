//! The FMI 2.0 Co-Simulation call-sequence state machine as data (FMI 2.0.x, section 4.2.4).
//!
//! One bit per state, one mask of allowed states per function ([`allowed`]), one test at entry
//! ([`check`]). The table is the standard's "state table of allowed function calls" for
//! Co-Simulation; the unit test below repeats it row by row in the standard's own layout.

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
}

impl State {
    /// Every state, in the column order of the standard's table (start/end is not an instance
    /// state: no instance exists there).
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

/// The states in which `f` may be called. Where the standard allows a getter "for debugging
/// only" (footnotes 7 and 8 of the table), the call is allowed.
pub fn allowed(f: Function) -> u16 {
    use Function::*;
    // Reference-FMUs' MASK_fmi2FreeInstance: every state but StepInProgress and Fatal.
    const LIFE: u16 = INST | INIT | DONE | FAIL | CANC | TERM | ERR;
    const GET: u16 = INIT | DONE | FAIL | CANC | TERM | ERR;
    const STATUS: u16 = DONE | PROG | FAIL | TERM;
    match f {
        SetDebugLogging => LIFE | PROG,
        FreeInstance | Reset => LIFE,
        SetupExperiment | EnterInitializationMode => INST,
        ExitInitializationMode => INIT,
        Terminate => DONE | FAIL,
        GetReal | GetInteger | GetBoolean | GetString => GET,
        // Footnotes 1, 3, 6: which variables may be set in each state is checked per variable.
        SetReal | SetInteger | SetBoolean | SetString => INST | INIT | DONE,
        GetFmuState | SetFmuState | FreeFmuState => LIFE,
        SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => LIFE,
        GetDirectionalDerivative => GET,
        SetRealInputDerivatives => INST | INIT | DONE,
        GetRealOutputDerivatives => DONE | FAIL | CANC | TERM | ERR,
        DoStep => DONE,
        CancelStep => PROG,
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => STATUS,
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

    #[test]
    fn nothing_is_allowed_after_fatal() {
        for (f, _) in TABLE {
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
