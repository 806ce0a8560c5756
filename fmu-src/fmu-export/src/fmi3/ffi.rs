//! The C types of the FMI 3.0 standard (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`) that
//! the FMI 3.0 front end uses, written out for the same reason as `crate::ffi`.

use std::ffi::c_int;

/// `fmi3Instance`, `fmi3InstanceEnvironment`, `fmi3FMUState`, `fmi3ValueReference`,
/// `fmi3Float64` and `fmi3String` are the C types of FMI 2.0's `fmi2Component`,
/// `fmi2ComponentEnvironment`, `fmi2FMUstate`, `fmi2ValueReference`, `fmi2Real` and
/// `fmi2String` (`void*`, `unsigned int`, `double`, `const char*`): defined once.
pub use crate::ffi::{
    Component as Instance, ComponentEnvironment as InstanceEnvironment, FmiString,
    FmuStateHandle as FmuState, Real as Float64, ValueReference,
};

/// `fmi3Int32`.
pub type Int32 = i32;
/// `fmi3Boolean` is C's `bool`: read as a byte, because an importer may pass any byte and a
/// Rust `bool` other than 0 or 1 is undefined behaviour.
pub type Boolean = u8;
/// `fmi3Byte`.
pub type Byte = u8;

pub const FMI3_TRUE: Boolean = 1;
pub const FMI3_FALSE: Boolean = 0;

/// `fmi3Status`: the values of `fmi2Status` without `fmi2Pending`, so the instance's status
/// is passed on as its number.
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
