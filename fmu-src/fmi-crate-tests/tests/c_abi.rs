//! The export layer's C ABI proven against the official FMI 2.0 and FMI 3.0 headers, as
//! `fmi-sys`'s bindgen translates them (`fmi2Functions.h`, `fmi2FunctionTypes.h`,
//! `fmi2TypesPlatform.h`; for FMI 3.0 `fmi3Functions.h`).
//!
//! The proof is the compilation of this file: `export_fmi2!` instantiates the 44 functions
//! here for the plant, exactly as in the shipped `QuadrotorTool` cdylib, and each one must
//! coerce to the header's `fmi2…TYPE`; every typedef of `fmu_export::fmi2::ffi` must be the
//! header's type; the callback struct must have the header's fields, size, alignment and
//! offsets; the status and kind enums the header's values. The `const` items fail the build
//! on any difference. The macro is instantiated in this test binary, never in a shipped
//! library: `fmi-sys` would add its exported `callback_log` symbol to it. The second part
//! does the same for the FMI 3.0 front end (`export_fmi3!`) against `fmi3Functions.h`.

use std::ffi::{CStr, c_char, c_int, c_uint, c_void};
use std::mem::{align_of, offset_of, size_of};

use fmi_sys::fmi2 as header;
use fmu_export::fmi2::ffi;

fmu_export::export_fmi2!(quadtool_fmus::plant::QuadrotorTool);

/// `Self` is passed, returned and stored exactly like the header's `H`.
trait SameAbi<H> {}

macro_rules! identical {
    ($($t:ty),*) => { $(impl SameAbi<$t> for $t {})* };
}
identical!(c_int, c_uint, f64, usize, c_char, c_void, ());

impl<A: SameAbi<B>, B> SameAbi<*const B> for *const A {}
impl<A: SameAbi<B>, B> SameAbi<*mut B> for *mut A {}
impl<A: SameAbi<B>, B> SameAbi<Option<B>> for Option<A> {}

/// `fmi2Status` is a C enum, which bindgen gives as `c_uint`; `ffi::Status` is its
/// `#[repr(C)]` twin, whose size and values are asserted below.
impl SameAbi<header::fmi2Status> for ffi::Status {}

/// The incoming C enums `fmi2Type` and `fmi2StatusKind` (bindgen: `c_uint`) are taken as
/// `c_int`, so that any value an importer passes is representable and refused by value: the
/// same size, alignment and register class. Every typedef is checked for identity below, so
/// this pair cannot hide a signedness change of `fmi2ValueReference` or `fmi2Integer`.
impl SameAbi<c_uint> for c_int {}

/// C function pointers of the same arity whose arguments and result have the same ABI.
macro_rules! same_abi_functions {
    ($(($($a:ident $b:ident),*))*) => {$(
        impl<R: SameAbi<S>, S, $($a: SameAbi<$b>, $b),*> SameAbi<unsafe extern "C" fn($($b),*) -> S>
            for unsafe extern "C" fn($($a),*) -> R {}
    )*};
}
same_abi_functions! {
    ()
    (A1 B1)
    (A1 B1, A2 B2)
    (A1 B1, A2 B2, A3 B3)
    (A1 B1, A2 B2, A3 B3, A4 B4)
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5)
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6)
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7)
}

/// The logger, the one variadic function type of the API.
impl<A1, B1, A2, B2, A3, B3, A4, B4, A5, B5> SameAbi<unsafe extern "C" fn(B1, B2, B3, B4, B5, ...)>
    for unsafe extern "C" fn(A1, A2, A3, A4, A5, ...)
where
    A1: SameAbi<B1>,
    A2: SameAbi<B2>,
    A3: SameAbi<B3>,
    A4: SameAbi<B4>,
    A5: SameAbi<B5>,
{
}

/// Compiles only if `Ours` has the ABI of `Header`.
const fn same_abi<Ours: SameAbi<Header>, Header>(_: &Ours) {}

/// `A` and `B` are the same type.
trait Is<T> {}
impl<T> Is<T> for T {}
const fn same_type<A: Is<B>, B>() {}

// Every typedef of ffi.rs is the header's own.
const _: () = {
    same_type::<ffi::Component, header::fmi2Component>();
    same_type::<ffi::ComponentEnvironment, header::fmi2ComponentEnvironment>();
    same_type::<ffi::FmuStateHandle, header::fmi2FMUstate>();
    same_type::<ffi::ValueReference, header::fmi2ValueReference>();
    same_type::<ffi::Real, header::fmi2Real>();
    same_type::<ffi::Integer, header::fmi2Integer>();
    same_type::<ffi::Boolean, header::fmi2Boolean>();
    same_type::<ffi::FmiString, header::fmi2String>();
    same_type::<ffi::Byte, header::fmi2Byte>();
};

/// Proves each listed export of `$functions` against its type in `$header` and lists the
/// names proven, in the header's order, as `$proven`.
macro_rules! exports_match_header {
    (
        $header:ident, $functions:ident, $proven:ident;
        $($function:ident: $header_type:ident($($argument:tt),*);)*
    ) => {
        $(
            const _: () = same_abi::<_, $header::$header_type>(&Some(
                $functions::$function as unsafe extern "C" fn($($argument),*) -> _,
            ));
        )*
        /// The exports whose signatures are proven above, in the header's order.
        const $proven: &[&str] = &[$(stringify!($function)),*];
    };
}

exports_match_header! {
    header, fmi2_functions, PROVEN_EXPORTS;
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE();
    fmi2GetVersion: fmi2GetVersionTYPE();
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE(_, _, _, _);
    fmi2Instantiate: fmi2InstantiateTYPE(_, _, _, _, _, _, _);
    fmi2FreeInstance: fmi2FreeInstanceTYPE(_);
    fmi2SetupExperiment: fmi2SetupExperimentTYPE(_, _, _, _, _, _);
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE(_);
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE(_);
    fmi2Terminate: fmi2TerminateTYPE(_);
    fmi2Reset: fmi2ResetTYPE(_);
    fmi2GetReal: fmi2GetRealTYPE(_, _, _, _);
    fmi2GetInteger: fmi2GetIntegerTYPE(_, _, _, _);
    fmi2GetBoolean: fmi2GetBooleanTYPE(_, _, _, _);
    fmi2GetString: fmi2GetStringTYPE(_, _, _, _);
    fmi2SetReal: fmi2SetRealTYPE(_, _, _, _);
    fmi2SetInteger: fmi2SetIntegerTYPE(_, _, _, _);
    fmi2SetBoolean: fmi2SetBooleanTYPE(_, _, _, _);
    fmi2SetString: fmi2SetStringTYPE(_, _, _, _);
    fmi2GetFMUstate: fmi2GetFMUstateTYPE(_, _);
    fmi2SetFMUstate: fmi2SetFMUstateTYPE(_, _);
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE(_, _);
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE(_, _, _);
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE(_, _, _, _);
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE(_, _, _, _);
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE(_, _, _, _, _, _, _);
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE(_, _, _, _, _);
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE(_, _, _, _, _);
    fmi2DoStep: fmi2DoStepTYPE(_, _, _, _);
    fmi2CancelStep: fmi2CancelStepTYPE(_);
    fmi2GetStatus: fmi2GetStatusTYPE(_, _, _);
    fmi2GetRealStatus: fmi2GetRealStatusTYPE(_, _, _);
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE(_, _, _);
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE(_, _, _);
    fmi2GetStringStatus: fmi2GetStringStatusTYPE(_, _, _);
    fmi2EnterEventMode: fmi2EnterEventModeTYPE(_);
    fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE(_, _);
    fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE(_);
    fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE(_, _, _, _);
    fmi2SetTime: fmi2SetTimeTYPE(_, _);
    fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE(_, _, _);
    fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE(_, _, _);
    fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE(_, _, _);
    fmi2GetDerivatives: fmi2GetDerivativesTYPE(_, _, _);
    fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE(_, _, _);
}

/// `fmi2NewDiscreteStates` fills an `fmi2EventInfo`: the header's fields, offsets and size.
impl SameAbi<header::fmi2EventInfo> for ffi::EventInfo {}

const _: () = {
    type Ours = ffi::EventInfo;
    type Theirs = header::fmi2EventInfo;
    assert!(size_of::<Ours>() == size_of::<Theirs>());
    assert!(align_of::<Ours>() == align_of::<Theirs>());
    assert!(
        offset_of!(Ours, new_discrete_states_needed) == offset_of!(Theirs, newDiscreteStatesNeeded)
    );
    assert!(offset_of!(Ours, terminate_simulation) == offset_of!(Theirs, terminateSimulation));
    assert!(
        offset_of!(Ours, nominals_of_continuous_states_changed)
            == offset_of!(Theirs, nominalsOfContinuousStatesChanged)
    );
    assert!(
        offset_of!(Ours, values_of_continuous_states_changed)
            == offset_of!(Theirs, valuesOfContinuousStatesChanged)
    );
    assert!(offset_of!(Ours, next_event_time_defined) == offset_of!(Theirs, nextEventTimeDefined));
    assert!(offset_of!(Ours, next_event_time) == offset_of!(Theirs, nextEventTime));
};

/// `fmi2Instantiate` takes a pointer to the callback struct, proven field by field below.
impl SameAbi<header::fmi2CallbackFunctions> for ffi::CallbackFunctions {}

// fmi2CallbackFunctions: the same five fields, in the same order, of the same types, at the
// same offsets. The destructuring patterns are exhaustive: a field more on either side fails.
const _: () = {
    type Ours = ffi::CallbackFunctions;
    type Theirs = header::fmi2CallbackFunctions;
    assert!(size_of::<Ours>() == size_of::<Theirs>());
    assert!(align_of::<Ours>() == align_of::<Theirs>());
    assert!(offset_of!(Ours, logger) == offset_of!(Theirs, logger));
    assert!(offset_of!(Ours, allocate_memory) == offset_of!(Theirs, allocateMemory));
    assert!(offset_of!(Ours, free_memory) == offset_of!(Theirs, freeMemory));
    assert!(offset_of!(Ours, step_finished) == offset_of!(Theirs, stepFinished));
    assert!(offset_of!(Ours, component_environment) == offset_of!(Theirs, componentEnvironment));
};

const fn callback_fields_match(ours: &ffi::CallbackFunctions) {
    let ffi::CallbackFunctions {
        logger,
        allocate_memory,
        free_memory,
        step_finished,
        component_environment,
    } = ours;
    same_abi::<_, header::fmi2CallbackLogger>(logger);
    same_abi::<_, header::fmi2CallbackAllocateMemory>(allocate_memory);
    same_abi::<_, header::fmi2CallbackFreeMemory>(free_memory);
    same_abi::<_, header::fmi2StepFinished>(step_finished);
    same_abi::<_, header::fmi2ComponentEnvironment>(component_environment);
}

const fn header_has_these_callback_fields(theirs: &header::fmi2CallbackFunctions) {
    let header::fmi2CallbackFunctions {
        logger: _,
        allocateMemory: _,
        freeMemory: _,
        stepFinished: _,
        componentEnvironment: _,
    } = theirs;
}

// The compiler checks both functions; these references keep them from being dead code.
const _: fn(&ffi::CallbackFunctions) = callback_fields_match;
const _: fn(&header::fmi2CallbackFunctions) = header_has_these_callback_fields;

// fmi2Status, fmi2Boolean, fmi2Type and fmi2StatusKind: the header's sizes and values.
const _: () = {
    assert!(size_of::<ffi::Status>() == size_of::<header::fmi2Status>());
    assert!(align_of::<ffi::Status>() == align_of::<header::fmi2Status>());
    assert!(ffi::Status::Ok as header::fmi2Status == header::fmi2Status_fmi2OK);
    assert!(ffi::Status::Warning as header::fmi2Status == header::fmi2Status_fmi2Warning);
    assert!(ffi::Status::Discard as header::fmi2Status == header::fmi2Status_fmi2Discard);
    assert!(ffi::Status::Error as header::fmi2Status == header::fmi2Status_fmi2Error);
    assert!(ffi::Status::Fatal as header::fmi2Status == header::fmi2Status_fmi2Fatal);
    assert!(ffi::Status::Pending as header::fmi2Status == header::fmi2Status_fmi2Pending);

    assert!(ffi::FMI2_TRUE as i64 == header::fmi2True as i64);
    assert!(ffi::FMI2_FALSE as i64 == header::fmi2False as i64);

    assert!(size_of::<c_int>() == size_of::<header::fmi2Type>());
    assert!(ffi::FMI2_MODEL_EXCHANGE as i64 == header::fmi2Type_fmi2ModelExchange as i64);
    assert!(ffi::FMI2_CO_SIMULATION as i64 == header::fmi2Type_fmi2CoSimulation as i64);

    assert!(size_of::<c_int>() == size_of::<header::fmi2StatusKind>());
    assert!(ffi::FMI2_DO_STEP_STATUS as i64 == header::fmi2StatusKind_fmi2DoStepStatus as i64);
    assert!(ffi::FMI2_PENDING_STATUS as i64 == header::fmi2StatusKind_fmi2PendingStatus as i64);
    assert!(
        ffi::FMI2_LAST_SUCCESSFUL_TIME as i64
            == header::fmi2StatusKind_fmi2LastSuccessfulTime as i64
    );
    assert!(ffi::FMI2_TERMINATED as i64 == header::fmi2StatusKind_fmi2Terminated as i64);
};

#[test]
fn the_proven_exports_are_the_44_fmi2_functions_the_fmus_ship() {
    // The nm test of tests/fmi_import.rs checks each dist/*.fmu against the same list.
    let expected: Vec<&str> = fmu_host::library::FUNCTION_NAMES
        .into_iter()
        .chain(fmu_host::library::MODEL_EXCHANGE_FUNCTION_NAMES)
        .collect();
    assert_eq!(PROVEN_EXPORTS, expected);
}

#[test]
fn types_platform_and_version_are_the_header_macros() {
    // fmi2TypesPlatform.h: #define fmi2TypesPlatform "default"; fmi2Functions.h: fmi2Version "2.0".
    let platform = CStr::from_bytes_with_nul(header::fmi2TypesPlatform).unwrap();
    let version = CStr::from_bytes_with_nul(header::fmi2Version).unwrap();
    // SAFETY: both return pointers to static NUL-terminated strings.
    let (ours_platform, ours_version) = unsafe {
        (
            CStr::from_ptr(fmi2_functions::fmi2GetTypesPlatform()),
            CStr::from_ptr(fmi2_functions::fmi2GetVersion()),
        )
    };
    assert_eq!(ours_platform, platform);
    assert_eq!(ours_version, version);
}

// ----- FMI 3.0: the same binary's fmi3 functions against fmi-sys's bindgen of fmi3Functions.h

use fmi_sys::fmi3 as header3;
use fmu_export::fmi3::ffi as ffi3;

fmu_export::export_fmi3!(quadtool_fmus::plant::QuadrotorTool);

// fmi3Int8 and fmi3UInt8: one of them is `c_char`, listed above.
#[cfg(not(any(target_arch = "aarch64", target_arch = "arm")))]
identical!(u8);
#[cfg(any(target_arch = "aarch64", target_arch = "arm"))]
identical!(i8);
identical!(f32, i16, u16, i64, u64);

/// `fmi3Boolean` and `fmi3Clock` are C `bool`; the layer takes them as a byte (`u8`), the
/// same size, alignment and register class, so that a byte other than 0 or 1 from an
/// importer is refused instead of being undefined behaviour in Rust.
impl SameAbi<bool> for u8 {}

same_abi_functions! {
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7, A8 B8)
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7, A8 B8, A9 B9)
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7, A8 B8, A9 B9, A10 B10)
    (A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7, A8 B8, A9 B9, A10 B10, A11 B11, A12 B12)
}

const _: () = {
    same_type::<ffi3::InstanceHandle, header3::fmi3Instance>();
    same_type::<ffi3::InstanceEnvironment, header3::fmi3InstanceEnvironment>();
    same_type::<ffi3::FmuState, header3::fmi3FMUState>();
    same_type::<ffi3::ValueReference, header3::fmi3ValueReference>();
    same_type::<ffi3::Float64, header3::fmi3Float64>();
    same_type::<ffi3::Int32, header3::fmi3Int32>();
    same_type::<ffi3::FmiString, header3::fmi3String>();
    same_type::<ffi3::Byte, header3::fmi3Byte>();
    same_abi::<ffi3::Boolean, header3::fmi3Boolean>(&0);
    same_abi::<ffi3::LogMessageCallback, header3::fmi3LogMessageCallback>(&None);
    same_abi::<ffi3::IntermediateUpdateCallback, header3::fmi3IntermediateUpdateCallback>(&None);
    same_abi::<ffi3::ClockUpdateCallback, header3::fmi3ClockUpdateCallback>(&None);
    same_abi::<ffi3::PreemptionCallback, header3::fmi3LockPreemptionCallback>(&None);
    same_abi::<ffi3::PreemptionCallback, header3::fmi3UnlockPreemptionCallback>(&None);
    assert!(size_of::<header3::fmi3Status>() == size_of::<ffi3::Status>());
    assert!(header3::fmi3Status_fmi3OK as ffi3::Status == 0);
    assert!(
        header3::fmi3Status_fmi3Discard as ffi3::Status == ffi::Status::Discard as ffi3::Status
    );
    assert!(header3::fmi3Status_fmi3Error as ffi3::Status == ffi::Status::Error as ffi3::Status);
};

exports_match_header! {
    header3, fmi3_functions, PROVEN_FMI3_EXPORTS;
    fmi3GetVersion: fmi3GetVersionTYPE();
    fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE(_, _, _, _);
    fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE(_, _, _, _, _, _, _);
    fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE(_, _, _, _, _, _, _, _, _, _, _, _);
    fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE(_, _, _, _, _, _, _, _, _, _);
    fmi3FreeInstance: fmi3FreeInstanceTYPE(_);
    fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE(_, _, _, _, _, _);
    fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE(_);
    fmi3EnterEventMode: fmi3EnterEventModeTYPE(_);
    fmi3Terminate: fmi3TerminateTYPE(_);
    fmi3Reset: fmi3ResetTYPE(_);
    fmi3GetFloat32: fmi3GetFloat32TYPE(_, _, _, _, _);
    fmi3GetFloat64: fmi3GetFloat64TYPE(_, _, _, _, _);
    fmi3GetInt8: fmi3GetInt8TYPE(_, _, _, _, _);
    fmi3GetUInt8: fmi3GetUInt8TYPE(_, _, _, _, _);
    fmi3GetInt16: fmi3GetInt16TYPE(_, _, _, _, _);
    fmi3GetUInt16: fmi3GetUInt16TYPE(_, _, _, _, _);
    fmi3GetInt32: fmi3GetInt32TYPE(_, _, _, _, _);
    fmi3GetUInt32: fmi3GetUInt32TYPE(_, _, _, _, _);
    fmi3GetInt64: fmi3GetInt64TYPE(_, _, _, _, _);
    fmi3GetUInt64: fmi3GetUInt64TYPE(_, _, _, _, _);
    fmi3GetBoolean: fmi3GetBooleanTYPE(_, _, _, _, _);
    fmi3GetString: fmi3GetStringTYPE(_, _, _, _, _);
    fmi3GetBinary: fmi3GetBinaryTYPE(_, _, _, _, _, _);
    fmi3GetClock: fmi3GetClockTYPE(_, _, _, _);
    fmi3SetFloat32: fmi3SetFloat32TYPE(_, _, _, _, _);
    fmi3SetFloat64: fmi3SetFloat64TYPE(_, _, _, _, _);
    fmi3SetInt8: fmi3SetInt8TYPE(_, _, _, _, _);
    fmi3SetUInt8: fmi3SetUInt8TYPE(_, _, _, _, _);
    fmi3SetInt16: fmi3SetInt16TYPE(_, _, _, _, _);
    fmi3SetUInt16: fmi3SetUInt16TYPE(_, _, _, _, _);
    fmi3SetInt32: fmi3SetInt32TYPE(_, _, _, _, _);
    fmi3SetUInt32: fmi3SetUInt32TYPE(_, _, _, _, _);
    fmi3SetInt64: fmi3SetInt64TYPE(_, _, _, _, _);
    fmi3SetUInt64: fmi3SetUInt64TYPE(_, _, _, _, _);
    fmi3SetBoolean: fmi3SetBooleanTYPE(_, _, _, _, _);
    fmi3SetString: fmi3SetStringTYPE(_, _, _, _, _);
    fmi3SetBinary: fmi3SetBinaryTYPE(_, _, _, _, _, _);
    fmi3SetClock: fmi3SetClockTYPE(_, _, _, _);
    fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE(_, _, _);
    fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE(_, _, _, _, _, _, _);
    fmi3GetFMUState: fmi3GetFMUStateTYPE(_, _);
    fmi3SetFMUState: fmi3SetFMUStateTYPE(_, _);
    fmi3FreeFMUState: fmi3FreeFMUStateTYPE(_, _);
    fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE(_, _, _);
    fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE(_, _, _, _);
    fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE(_, _, _, _);
    fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE(_, _, _, _, _, _, _, _, _);
    fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE(_, _, _, _, _, _, _, _, _);
    fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE(_);
    fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE(_);
    fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE(_, _, _, _, _);
    fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE(_, _, _, _, _, _);
    fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE(_, _, _, _);
    fmi3GetShiftFraction: fmi3GetShiftFractionTYPE(_, _, _, _, _);
    fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE(_, _, _, _);
    fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE(_, _, _, _, _);
    fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE(_, _, _, _);
    fmi3SetShiftFraction: fmi3SetShiftFractionTYPE(_, _, _, _, _);
    fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE(_);
    fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE(_, _, _, _, _, _, _);
    fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE(_);
    fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE(_, _, _, _);
    fmi3SetTime: fmi3SetTimeTYPE(_, _);
    fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE(_, _, _);
    fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE(_, _, _);
    fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE(_, _, _);
    fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE(_, _, _);
    fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE(_, _, _);
    fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE(_, _);
    fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE(_, _);
    fmi3EnterStepMode: fmi3EnterStepModeTYPE(_);
    fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE(_, _, _, _, _, _);
    fmi3DoStep: fmi3DoStepTYPE(_, _, _, _, _, _, _, _);
    fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE(_, _, _);
}

#[test]
fn every_function_of_fmi3_functions_h_is_proven() {
    // fmi3FunctionTypes.h declares 75 function types; each is listed once above.
    let mut names = PROVEN_FMI3_EXPORTS.to_vec();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 75);
}
