//! The C types and function types of FMI 2.0, Co-Simulation and Model Exchange
//! (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), seen from the importer's side.
//!
//! Statuses are kept as the raw `c_int` the FMU returns: an importer cannot trust a foreign
//! binary to return one of the enum's values, and turning an out-of-range integer into a Rust
//! enum would be undefined behaviour. [`Status::from_raw`] checks it.

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type Component = *mut c_void;
pub type ComponentEnvironment = *mut c_void;
pub type FmuState = *mut c_void;
pub type ValueReference = c_uint;
pub type Real = f64;
pub type Integer = c_int;
pub type Boolean = c_int;
pub type FmiString = *const c_char;
pub type Byte = c_char;
/// An `fmi2Status` as it came back from the FMU.
pub type RawStatus = c_int;

pub const FMI2_TRUE: Boolean = 1;
pub const FMI2_FALSE: Boolean = 0;
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind`.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
pub const FMI2_PENDING_STATUS: c_int = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
pub const FMI2_TERMINATED: c_int = 3;

/// `fmi2Status`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Status {
    pub const ALL: [Status; 6] = [
        Status::Ok,
        Status::Warning,
        Status::Discard,
        Status::Error,
        Status::Fatal,
        Status::Pending,
    ];

    pub fn from_raw(raw: RawStatus) -> Option<Status> {
        usize::try_from(raw)
            .ok()
            .and_then(|i| Status::ALL.get(i).copied())
    }

    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2CallbackLogger`: variadic, printf-style.
pub type CallbackLogger = Option<
    unsafe extern "C" fn(ComponentEnvironment, FmiString, RawStatus, FmiString, FmiString, ...),
>;
pub type CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type StepFinished = Option<unsafe extern "C" fn(ComponentEnvironment, RawStatus)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CallbackFunctions {
    pub logger: CallbackLogger,
    pub allocate_memory: CallbackAllocateMemory,
    pub free_memory: CallbackFreeMemory,
    pub step_finished: StepFinished,
    pub component_environment: ComponentEnvironment,
}

unsafe extern "C" {
    /// The C logger of `src/logger.c`: formats the message and hands it to the `LogSink`
    /// that `componentEnvironment` points to.
    pub fn fmu_host_logger(
        environment: ComponentEnvironment,
        instance_name: FmiString,
        status: RawStatus,
        category: FmiString,
        message: FmiString,
        ...
    );
    /// libc's, for the optional memory callbacks (these FMUs declare that they do not use them).
    pub fn calloc(count: usize, size: usize) -> *mut c_void;
    pub fn free(pointer: *mut c_void);
}

pub type GetTypesPlatformFn = unsafe extern "C" fn() -> *const c_char;
pub type GetVersionFn = unsafe extern "C" fn() -> *const c_char;
pub type SetDebugLoggingFn =
    unsafe extern "C" fn(Component, Boolean, usize, *const FmiString) -> RawStatus;
pub type InstantiateFn = unsafe extern "C" fn(
    FmiString,
    c_int,
    FmiString,
    FmiString,
    *const CallbackFunctions,
    Boolean,
    Boolean,
) -> Component;
pub type FreeInstanceFn = unsafe extern "C" fn(Component);
pub type SetupExperimentFn =
    unsafe extern "C" fn(Component, Boolean, Real, Real, Boolean, Real) -> RawStatus;
/// `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`, `fmi2Terminate`,
/// `fmi2Reset`, `fmi2CancelStep`.
pub type ComponentFn = unsafe extern "C" fn(Component) -> RawStatus;
/// `fmi2GetReal`, `fmi2GetInteger`, `fmi2GetBoolean`, `fmi2GetString`: `T` is the value type.
pub type GetValuesFn<T> =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *mut T) -> RawStatus;
/// `fmi2SetReal`, `fmi2SetInteger`, `fmi2SetBoolean`, `fmi2SetString`.
pub type SetValuesFn<T> =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const T) -> RawStatus;
pub type GetFmuStateFn = unsafe extern "C" fn(Component, *mut FmuState) -> RawStatus;
pub type SetFmuStateFn = unsafe extern "C" fn(Component, FmuState) -> RawStatus;
pub type FreeFmuStateFn = unsafe extern "C" fn(Component, *mut FmuState) -> RawStatus;
pub type SerializedFmuStateSizeFn =
    unsafe extern "C" fn(Component, FmuState, *mut usize) -> RawStatus;
pub type SerializeFmuStateFn =
    unsafe extern "C" fn(Component, FmuState, *mut Byte, usize) -> RawStatus;
pub type DeSerializeFmuStateFn =
    unsafe extern "C" fn(Component, *const Byte, usize, *mut FmuState) -> RawStatus;
pub type GetDirectionalDerivativeFn = unsafe extern "C" fn(
    Component,
    *const ValueReference,
    usize,
    *const ValueReference,
    usize,
    *const Real,
    *mut Real,
) -> RawStatus;
pub type SetRealInputDerivativesFn = unsafe extern "C" fn(
    Component,
    *const ValueReference,
    usize,
    *const Integer,
    *const Real,
) -> RawStatus;
pub type GetRealOutputDerivativesFn = unsafe extern "C" fn(
    Component,
    *const ValueReference,
    usize,
    *const Integer,
    *mut Real,
) -> RawStatus;
pub type DoStepFn = unsafe extern "C" fn(Component, Real, Real, Boolean) -> RawStatus;
pub type GetStatusFn = unsafe extern "C" fn(Component, c_int, *mut RawStatus) -> RawStatus;
pub type GetRealStatusFn = unsafe extern "C" fn(Component, c_int, *mut Real) -> RawStatus;
pub type GetIntegerStatusFn = unsafe extern "C" fn(Component, c_int, *mut Integer) -> RawStatus;
pub type GetBooleanStatusFn = unsafe extern "C" fn(Component, c_int, *mut Boolean) -> RawStatus;
pub type GetStringStatusFn = unsafe extern "C" fn(Component, c_int, *mut FmiString) -> RawStatus;

/// `fmi2EventInfo`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: Boolean,
    pub terminate_simulation: Boolean,
    pub nominals_of_continuous_states_changed: Boolean,
    pub values_of_continuous_states_changed: Boolean,
    pub next_event_time_defined: Boolean,
    pub next_event_time: Real,
}

pub type NewDiscreteStatesFn = unsafe extern "C" fn(Component, *mut EventInfo) -> RawStatus;
pub type CompletedIntegratorStepFn =
    unsafe extern "C" fn(Component, Boolean, *mut Boolean, *mut Boolean) -> RawStatus;
pub type SetTimeFn = unsafe extern "C" fn(Component, Real) -> RawStatus;
pub type SetContinuousStatesFn = unsafe extern "C" fn(Component, *const Real, usize) -> RawStatus;
/// `fmi2GetEventIndicators`, `fmi2GetContinuousStates`, `fmi2GetDerivatives`,
/// `fmi2GetNominalsOfContinuousStates`.
pub type GetVectorFn = unsafe extern "C" fn(Component, *mut Real, usize) -> RawStatus;
