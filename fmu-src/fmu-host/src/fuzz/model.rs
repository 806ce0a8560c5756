//! The model of the FMI 2.0 Co-Simulation state machine that the fuzzer holds an FMU to:
//! the states and functions, which call each state allows, what the model knows of each
//! instance, and the predictions (status and reasons) that the oracle checks.

use crate::ffi::*;
use crate::library::FUNCTION_NAMES;
use crate::log::{CATEGORIES, LogSink};
use crate::model_description::BaseType;
use crate::state_bytes;

/// The FMI states of a synchronous Co-Simulation slave (FMI 2.0, 4.2.4); `Error` is the
/// state after a caught panic (or a restored state saved in it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

impl Phase {
    pub const ALL: [Phase; 6] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::Terminated,
        Phase::Error,
    ];

    pub fn name(self) -> &'static str {
        state_bytes::PHASES[self as usize]
    }

    pub(super) fn from_index(i: u8) -> Phase {
        Phase::ALL[usize::from(i)]
    }
}

/// Declares [`Function`] and its `ALL`, in the order of [`FUNCTION_NAMES`], from one list.
macro_rules! functions {
    ($($function:ident),* $(,)?) => {
        /// The 34 functions of FMI 2.0 CS, in the order of [`FUNCTION_NAMES`].
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Function {
            $($function),*
        }

        impl Function {
            pub const ALL: [Function; 34] = [$(Function::$function),*];
        }
    };
}

functions!(
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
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
);

impl Function {
    pub fn name(self) -> &'static str {
        FUNCTION_NAMES[self as usize]
    }

    /// The type of the values of fmi2Get/Set{Real,Integer,Boolean}.
    pub(super) fn value_type(self) -> BaseType {
        match self {
            Function::GetReal | Function::SetReal => BaseType::Real,
            Function::GetInteger | Function::SetInteger => BaseType::Integer,
            Function::GetBoolean | Function::SetBoolean => BaseType::Boolean,
            _ => unreachable!("{self:?} gets or sets no values"),
        }
    }

    /// Whether the function takes an instance (all but the two platform queries and
    /// fmi2Instantiate).
    pub fn takes_component(self) -> bool {
        !matches!(
            self,
            Function::GetTypesPlatform | Function::GetVersion | Function::Instantiate
        )
    }
}

/// Whether FMI 2.0 CS allows `function` in `phase` (FMI 2.0.x, section 4.2.4, the state
/// machine of a Co-Simulation slave and its table of permitted calls), for an FMU that
/// steps synchronously (no StepInProgress or StepCanceled). The export layer's masks in
/// `fmu-export/src/instance.rs` implement the same table; this is the independent copy that
/// the fuzzer and the misuse tests hold it to.
pub fn allowed(function: Function, phase: Phase) -> bool {
    use Function::*;
    use Phase::*;
    match function {
        GetTypesPlatform | GetVersion | Instantiate => true,
        SetDebugLogging | FreeInstance | Reset => true,
        SetupExperiment | EnterInitializationMode => phase == Instantiated,
        ExitInitializationMode => phase == InitializationMode,
        Terminate => matches!(phase, StepComplete | StepFailed),
        GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => {
            phase != Instantiated
        }
        SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => {
            matches!(phase, Instantiated | InitializationMode | StepComplete)
        }
        GetFmuState
        | SetFmuState
        | FreeFmuState
        | SerializedFmuStateSize
        | SerializeFmuState
        | DeSerializeFmuState => true,
        GetRealOutputDerivatives => matches!(phase, StepComplete | StepFailed | Terminated | Error),
        DoStep => phase == StepComplete,
        // Only while an asynchronous step is in progress, which never happens here.
        CancelStep => false,
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
            matches!(phase, StepComplete | StepFailed | Terminated)
        }
    }
}

/// The export layer's tolerance for a communication point (`instance.rs`, `is_close`).
pub fn is_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

/// What an instance's model knows about it.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Snap {
    pub(super) phase: Phase,
    /// `None` after an fmi2Discard until fmi2GetRealStatus tells it.
    pub(super) time: Option<f64>,
    pub(super) start_time: f64,
    pub(super) stop_time: Option<f64>,
    pub(super) terminated: bool,
    /// A parameter was set since instantiation or reset: initialization may be refused.
    pub(super) dirty: bool,
    /// Values outside the sane range were set, or the state was forged: outputs may be
    /// non-finite (and are then refused with fmi2Error).
    pub(super) wild: bool,
    /// The value (bit pattern) of each parameter and input, by value reference.
    pub(super) known: Vec<Option<u64>>,
}

/// Categories as the export layer's logger keeps them: with loggingOn all, without it only
/// the warning and discard categories (errors are always logged).
pub(super) fn initial_categories(on: bool) -> [bool; 6] {
    if on {
        [true; 6]
    } else {
        [false, true, true, false, false, false]
    }
}

pub(super) fn category_enabled(categories: &[bool; 6], name: &str) -> bool {
    match name {
        "logStatusError" | "logStatusFatal" => true,
        other => CATEGORIES
            .iter()
            .position(|c| *c == other)
            .is_some_and(|i| categories[i]),
    }
}

pub(super) struct Live {
    pub(super) component: Component,
    pub(super) name: String,
    /// `None` when the instance was given a NULL componentEnvironment: its lines are lost.
    pub(super) sink: Option<Box<LogSink>>,
    pub(super) snap: Snap,
    pub(super) categories: [bool; 6],
    /// Valid state handles of this instance, with the model's snapshot of each.
    pub(super) handles: Vec<(usize, Snap)>,
}

#[derive(Clone)]
pub(super) enum BlobKind {
    /// Serialized by this FMU: deserializes to the snapshot.
    Own(Snap),
    /// Serialized by another FMU.
    Foreign,
}

pub(super) struct Blob {
    pub(super) bytes: Vec<u8>,
    pub(super) kind: BlobKind,
}

/// What deserializing some bytes must do.
pub(super) enum Decode {
    /// Decode to this snapshot.
    Accept(Snap),
    /// Decode (to this snapshot, or to whatever the header says) or be refused: the
    /// parameters inside decide.
    AcceptOrRefuse(Option<Snap>),
    Refuse,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Target {
    Live(usize),
    Null,
    Foreign,
    Fake(usize),
}

#[derive(Clone, Debug)]
pub(super) enum Expect {
    Is(Status),
    OneOf(Vec<Status>),
}

impl Expect {
    pub(super) fn admits(&self, s: Status) -> bool {
        match self {
            Expect::Is(e) => *e == s,
            Expect::OneOf(set) => set.contains(&s),
        }
    }
}

/// A prediction: the status(es) and, for fmi2Error, the reasons that apply: an error line
/// must contain one of them (when several checks fail, the order in which the export layer
/// makes them decides which one it names).
pub(super) struct Prediction {
    pub(super) expect: Expect,
    pub(super) reasons: Vec<String>,
}

pub(super) fn ok() -> Prediction {
    Prediction {
        expect: Expect::Is(Status::Ok),
        reasons: Vec::new(),
    }
}

pub(super) fn error(reason: impl Into<String>) -> Prediction {
    error_any(vec![reason.into()])
}

pub(super) fn error_any(reasons: Vec<String>) -> Prediction {
    Prediction {
        expect: Expect::Is(Status::Error),
        reasons,
    }
}

pub(super) fn one_of(set: &[Status]) -> Prediction {
    Prediction {
        expect: Expect::OneOf(set.to_vec()),
        reasons: Vec::new(),
    }
}

pub(super) fn refused_by_state(phase: Phase) -> Prediction {
    error(format!("not allowed in state {}", phase.name()))
}
