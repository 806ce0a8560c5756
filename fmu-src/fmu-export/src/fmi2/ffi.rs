//! The C types of the FMI 2.0 standard (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`).
//!
//! Written out here instead of taken from `fmi-sys`: that crate needs bindgen and libclang
//! at build time and leaks an exported `callback_log` symbol into every cdylib, while an FMU
//! must export the FMI functions and nothing else. They are proven against the official
//! headers, as fmi-sys's bindgen reads them, at compile time in a test crate that ships
//! nothing: `fmu-src/fmi-crate-tests/tests/c_abi.rs` checks every typedef, the signature of
//! each of the 44 exports, `fmi2CallbackFunctions`' fields, size, alignment and offsets, and
//! the values of the enums and `fmi2True`/`fmi2False`.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the instance pointer handed to the importer.
pub type Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's opaque pointer, passed back to its callbacks.
pub type ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque handle to a saved FMU state.
pub type FmuStateHandle = *mut c_void;
/// `fmi2ValueReference`.
pub type ValueReference = c_uint;
/// `fmi2Real`.
pub type Real = f64;
/// `fmi2Integer`.
pub type Integer = c_int;
/// `fmi2Boolean`: `fmi2True` = 1, `fmi2False` = 0.
pub type Boolean = c_int;
/// `fmi2String`.
pub type FmiString = *const c_char;
/// `fmi2Byte`.
pub type Byte = c_char;

pub const FMI2_TRUE: Boolean = 1;
pub const FMI2_FALSE: Boolean = 0;

/// `fmi2Status`: the core's [`Status`](crate::core::status::Status), numbered as the
/// standard numbers it.
pub use crate::core::status::Status;

/// `fmi2Type` values. Incoming enums arrive as plain integers: an importer may pass anything.
/// The header's C enums are `unsigned int` under gcc and clang, `int` under MSVC: the same size
/// and argument passing as `c_int`.
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` values.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
pub const FMI2_PENDING_STATUS: c_int = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
pub const FMI2_TERMINATED: c_int = 3;

/// `fmi2CallbackLogger`: printf-style and variadic.
pub type CallbackLogger = Option<
    unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString, ...),
>;
/// `fmi2CallbackAllocateMemory`.
pub type CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished`.
pub type StepFinished = Option<unsafe extern "C" fn(ComponentEnvironment, Status)>;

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

/// `fmi2EventInfo`, filled by `fmi2NewDiscreteStates`.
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
