//! The C types of the FMI 3.0 standard (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`) that
//! this front end uses, written out for the same reason as FMI 2.0's
//! ([`fmi2::ffi`](crate::fmi2::ffi)) and proven against the official headers in
//! `fmu-src/fmi-crate-tests/tests/c_abi.rs`.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi3Instance`: the handle of an instance, as the importer holds it.
pub type InstanceHandle = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's opaque pointer, passed back to its callbacks.
pub type InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: an opaque handle to a saved FMU state.
pub type FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type ValueReference = c_uint;
/// `fmi3Float64`.
pub type Float64 = f64;
/// `fmi3Int32`.
pub type Int32 = i32;
/// `fmi3Boolean` is C's `bool`: read as a byte, because an importer may pass any byte and a
/// Rust `bool` other than 0 or 1 is undefined behaviour.
pub type Boolean = u8;
/// `fmi3String`.
pub type FmiString = *const c_char;
/// `fmi3Byte`.
pub type Byte = u8;

pub const FMI3_TRUE: Boolean = 1;
pub const FMI3_FALSE: Boolean = 0;

/// `fmi3Status`: the core's [`Status`](crate::core::status::Status) as its number (FMI 3.0
/// has no Pending).
pub type Status = c_int;

/// `fmi3LogMessageCallback`.
pub type LogMessageCallback =
    Option<unsafe extern "C" fn(InstanceEnvironment, Status, FmiString, FmiString)>;
/// `fmi3IntermediateUpdateCallback`, never called: `providesIntermediateUpdate="false"`.
pub type IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        InstanceEnvironment,
        Float64,
        Boolean,
        Boolean,
        Boolean,
        Boolean,
        *mut Boolean,
        *mut Float64,
    ),
>;
/// `fmi3ClockUpdateCallback`, never called.
pub type ClockUpdateCallback = Option<unsafe extern "C" fn(InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback` and `fmi3UnlockPreemptionCallback`, never called.
pub type PreemptionCallback = Option<unsafe extern "C" fn()>;
