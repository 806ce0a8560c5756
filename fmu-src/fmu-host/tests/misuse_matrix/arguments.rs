//! Rows on the calls' arguments (NULL arrays, fmi2Instantiate's arguments, `%` in names,
//! log categories), unsupported functions and the status queries.

use std::ffi::{CString, c_int};
use std::ptr;

use fmu_host::calls::call_plausibly;
use fmu_host::ffi::*;
use fmu_host::fuzz::Function;
use fmu_host::library::Functions;
use fmu_host::log::LogSink;
use fmu_host::testing::*;
use fmu_host::{Instance, Status};

use super::status;

/// The calls of row "NULL arrays with n > 0": each function with its argument that is NULL
/// and what its refusal says after "<argument> is NULL".
const NULL_ARGUMENTS: [(Function, &str, &str); 24] = {
    use Function::*;
    [
        (GetReal, "vr", " but its length is 1"),
        (GetReal, "value", " but its length is 1"),
        (GetInteger, "vr", ""),
        (GetInteger, "value", ""),
        (GetBoolean, "vr", ""),
        (GetBoolean, "value", ""),
        (GetString, "value", ""),
        (GetString, "vr", ""),
        (SetReal, "vr", ""),
        (SetReal, "value", ""),
        (SetInteger, "value", ""),
        (SetBoolean, "value", ""),
        (SetString, "value", ""),
        (SetDebugLogging, "categories", " but its length is 2"),
        (GetFmuState, "FMUstate", ""),
        (SerializedFmuStateSize, "size", ""),
        (
            SerializeFmuState,
            "serializedState",
            " but its length is 100",
        ),
        (
            DeSerializeFmuState,
            "serializedState",
            " but its length is 100",
        ),
        (DeSerializeFmuState, "FMUstate", ""),
        (GetStatus, "value", ""),
        (GetRealStatus, "value", ""),
        (GetIntegerStatus, "value", ""),
        (GetBooleanStatus, "value", ""),
        (GetStringStatus, "value", ""),
    ]
};

/// Calls `function` on `c` with `argument` NULL and a length of one or more.
///
/// # Safety
/// `c` must be a live instance of the library of `f`.
unsafe fn call_with_null(
    f: &Functions,
    c: Component,
    function: Function,
    argument: &str,
) -> RawStatus {
    use Function::*;
    let vr = [0u32];
    let mut real = [0.0];
    let mut int: [c_int; 1] = [0];
    let mut strings: [FmiString; 1] = [ptr::null()];
    let null: FmuState = ptr::null_mut();
    // SAFETY: `c` is as the caller promises; every pointer is NULL or a local of the C type.
    unsafe {
        match (function, argument) {
            (GetReal, "vr") => (f.get_real)(c, ptr::null(), 1, real.as_mut_ptr()),
            (GetReal, "value") => (f.get_real)(c, vr.as_ptr(), 1, null.cast()),
            (GetInteger, "vr") => (f.get_integer)(c, ptr::null(), 1, int.as_mut_ptr()),
            (GetInteger, "value") => (f.get_integer)(c, vr.as_ptr(), 1, null.cast()),
            (GetBoolean, "vr") => (f.get_boolean)(c, ptr::null(), 1, int.as_mut_ptr()),
            (GetBoolean, "value") => (f.get_boolean)(c, vr.as_ptr(), 1, null.cast()),
            (GetString, "value") => (f.get_string)(c, vr.as_ptr(), 1, null.cast()),
            (GetString, "vr") => (f.get_string)(c, ptr::null(), 1, strings.as_mut_ptr()),
            (SetReal, "vr") => (f.set_real)(c, ptr::null(), 1, real.as_ptr()),
            (SetReal, "value") => (f.set_real)(c, vr.as_ptr(), 1, ptr::null()),
            (SetInteger, "value") => (f.set_integer)(c, vr.as_ptr(), 1, ptr::null()),
            (SetBoolean, "value") => (f.set_boolean)(c, vr.as_ptr(), 1, ptr::null()),
            (SetString, "value") => (f.set_string)(c, vr.as_ptr(), 1, ptr::null()),
            (SetDebugLogging, "categories") => (f.set_debug_logging)(c, 1, 2, ptr::null()),
            (GetFmuState, "FMUstate") => (f.get_fmu_state)(c, null.cast()),
            (SerializedFmuStateSize, "size") => (f.serialized_fmu_state_size)(c, null, null.cast()),
            (SerializeFmuState, "serializedState") => {
                (f.serialize_fmu_state)(c, null, null.cast(), 100)
            }
            (DeSerializeFmuState, "serializedState") => {
                (f.de_serialize_fmu_state)(c, ptr::null(), 100, &mut ptr::null_mut())
            }
            (DeSerializeFmuState, "FMUstate") => {
                (f.de_serialize_fmu_state)(c, [1u8].as_ptr().cast(), 1, null.cast())
            }
            (GetStatus, "value") => (f.get_status)(c, FMI2_DO_STEP_STATUS, null.cast()),
            (GetRealStatus, "value") => {
                (f.get_real_status)(c, FMI2_LAST_SUCCESSFUL_TIME, null.cast())
            }
            (GetIntegerStatus, "value") => {
                (f.get_integer_status)(c, FMI2_DO_STEP_STATUS, null.cast())
            }
            (GetBooleanStatus, "value") => (f.get_boolean_status)(c, FMI2_TERMINATED, null.cast()),
            (GetStringStatus, "value") => {
                (f.get_string_status)(c, FMI2_DO_STEP_STATUS, null.cast())
            }
            _ => unreachable!("no NULL-argument call of {function:?} with {argument} NULL"),
        }
    }
}

/// Row "NULL arrays with n > 0": refused, naming the argument; with n = 0 a NULL array is fine.
#[test]
fn null_arrays_with_a_length_are_refused_and_empty_calls_succeed() {
    for fmu in fmus() {
        let mut i = ready(fmu, "nulls");
        let c = i.raw();
        let f = fmu.library.f;
        for (function, argument, rest) in NULL_ARGUMENTS {
            // SAFETY: a live instance of this FMU.
            let s = status(unsafe { call_with_null(&f, c, function, argument) });
            assert_refused(
                &format!("{} {}", fmu.id, function.name()),
                s,
                &i.log(),
                &[&format!("{}: {argument} is NULL{rest}", function.name())],
            );
        }
        // n = 0 with NULL arrays: nothing to read, fmi2OK.
        // SAFETY: a live instance; zero-length arrays are not read.
        let empty = unsafe {
            [
                (f.get_real)(c, ptr::null(), 0, ptr::null_mut()),
                (f.get_integer)(c, ptr::null(), 0, ptr::null_mut()),
                (f.get_boolean)(c, ptr::null(), 0, ptr::null_mut()),
                (f.get_string)(c, ptr::null(), 0, ptr::null_mut()),
                (f.set_real)(c, ptr::null(), 0, ptr::null()),
                (f.set_integer)(c, ptr::null(), 0, ptr::null()),
                (f.set_boolean)(c, ptr::null(), 0, ptr::null()),
                (f.set_string)(c, ptr::null(), 0, ptr::null()),
                (f.set_debug_logging)(c, 0, 0, ptr::null()),
                (f.free_fmu_state)(c, ptr::null_mut()),
            ]
        };
        assert!(
            empty.iter().all(|&s| s == 0),
            "{}: {empty:?} {:?}",
            fmu.id,
            i.log()
        );
        assert_eq!(i.do_step(0.0, H), Status::Ok, "{}: still usable", fmu.id);
    }
}

fn instantiate_raw(
    fmu: &fmu_host::Fmu,
    name: Option<&CString>,
    fmu_type: c_int,
    guid: Option<&CString>,
    callbacks: Option<&CallbackFunctions>,
) -> Component {
    // SAFETY: NULL or live strings and callback table for the call.
    unsafe {
        (fmu.library.f.instantiate)(
            name.map_or(ptr::null(), |n| n.as_ptr()),
            fmu_type,
            guid.map_or(ptr::null(), |g| g.as_ptr()),
            ptr::null(),
            callbacks.map_or(ptr::null(), |c| c as *const _),
            FMI2_FALSE,
            FMI2_FALSE,
        )
    }
}

/// instanceName, fmuType, fmuGUID, and the phrases the refusal must contain.
type InstantiateCase<'a> = (
    Option<&'a CString>,
    c_int,
    Option<&'a CString>,
    &'a [&'a str],
);

/// Rows "fmi2Instantiate: NULL or empty strings, wrong fmuType, wrong GUID, NULL callbacks".
#[test]
fn instantiate_refuses_bad_arguments_with_a_reason() {
    for fmu in fmus() {
        let guid = CString::new(fmu.description.guid.as_str()).unwrap();
        let name = CString::new("inst").unwrap();
        let empty = CString::new("").unwrap();
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        let cases: [InstantiateCase; 7] = [
            (
                None,
                1,
                Some(&guid),
                &["fmi2Instantiate: instanceName must be a non-empty UTF-8 string"],
            ),
            (
                Some(&empty),
                1,
                Some(&guid),
                &["fmi2Instantiate: instanceName must be a non-empty UTF-8 string"],
            ),
            (
                Some(&name),
                FMI2_MODEL_EXCHANGE,
                Some(&guid),
                &["is a Co-Simulation FMU only; Model Exchange (fmi2ModelExchange) was requested"],
            ),
            (
                Some(&name),
                7,
                Some(&guid),
                &["is a Co-Simulation FMU only; fmuType 7 was requested"],
            ),
            (
                Some(&name),
                1,
                None,
                &["fmuGUID None does not match this binary's GUID"],
            ),
            (
                Some(&name),
                1,
                Some(&empty),
                &["fmuGUID Some(\"\") does not match this binary's GUID"],
            ),
            (
                Some(&name),
                1,
                Some(&wrong),
                &[
                    "does not match this binary's GUID",
                    "come from different builds",
                ],
            ),
        ];
        for (n, t, g, phrases) in cases {
            if t == FMI2_MODEL_EXCHANGE && fmu.description.model_exchange {
                // Accepted by the FMUs that declare <ModelExchange> (the plant).
                let sink = LogSink::new();
                let callbacks = sink.callbacks(false);
                let c = instantiate_raw(fmu, n, t, g, Some(&callbacks));
                assert!(
                    !c.is_null(),
                    "{}: fmi2ModelExchange refused: {:?}",
                    fmu.id,
                    sink.take()
                );
                // SAFETY: the live instance just made.
                unsafe { (fmu.library.f.free_instance)(c) };
                continue;
            }
            let sink = LogSink::new();
            let callbacks = sink.callbacks(false);
            let c = instantiate_raw(fmu, n, t, g, Some(&callbacks));
            assert!(c.is_null(), "{}: {phrases:?}", fmu.id);
            assert_refused(
                &format!("{} fmi2Instantiate", fmu.id),
                Status::Error,
                &sink.take(),
                phrases,
            );
        }
        // NULL callbacks, NULL logger: NULL, and nowhere to log.
        assert!(instantiate_raw(fmu, Some(&name), 1, Some(&guid), None).is_null());
        let sink = LogSink::new();
        let mut callbacks = sink.callbacks(true);
        callbacks.logger = None;
        assert!(instantiate_raw(fmu, Some(&name), 1, Some(&guid), Some(&callbacks)).is_null());
        // With or without the memory callbacks, and a NULL resourceLocation: an instance.
        for memory in [false, true] {
            let sink = LogSink::new();
            let callbacks = sink.callbacks(memory);
            let c = instantiate_raw(fmu, Some(&name), 1, Some(&guid), Some(&callbacks));
            assert!(!c.is_null(), "{}: {:?}", fmu.id, sink.take());
            // SAFETY: the live instance just made, freed once.
            unsafe { (fmu.library.f.free_instance)(c) };
            assert!(sink.take().iter().all(|l| l.status == 0));
        }
    }
}

/// Row "% in names and messages": the FMU calls the logger with "%s", so printf
/// directives in an instance name or a category arrive as text, never interpreted.
#[test]
fn percent_signs_arrive_unchanged() {
    for fmu in fmus() {
        let name = "inst-%s%n%x%%";
        let mut i = Instance::new(fmu, name, true).expect("instantiates");
        assert_refused(
            "a %-category",
            i.set_debug_logging(true, &["%s%n%s"]),
            &i.log(),
            &["unknown log category \"%s%n%s\""],
        );
        assert_eq!(i.setup_experiment(0.0, None), Status::Ok);
        let lines = i.log();
        assert!(!lines.is_empty(), "logAll is on");
        for l in &lines {
            assert_eq!(l.format.as_deref(), Some("%s"), "{l}");
            assert_eq!(l.instance_name.as_deref(), Some(name), "{l}");
        }
    }
}

/// Row "fmi2SetDebugLogging with NULL, empty or unknown categories".
#[test]
fn set_debug_logging_refuses_null_empty_and_unknown_categories() {
    for fmu in fmus() {
        let mut i = ready(fmu, "logging");
        assert_refused(
            "empty",
            i.set_debug_logging(true, &[""]),
            &i.log(),
            &["fmi2SetDebugLogging: unknown log category \"\"; the categories are logEvents"],
        );
        assert_refused(
            "unknown",
            i.set_debug_logging(true, &["logEvents", "LOGALL"]),
            &i.log(),
            &["unknown log category \"LOGALL\""],
        );
        let names = [c"logEvents".as_ptr(), ptr::null()];
        // SAFETY: a live instance and two category pointers, one NULL.
        let s = status(unsafe { (fmu.library.f.set_debug_logging)(i.raw(), 1, 2, names.as_ptr()) });
        assert_refused(
            "NULL element",
            s,
            &i.log(),
            &["fmi2SetDebugLogging: categories[1] is NULL or not UTF-8"],
        );
        assert_eq!(
            i.set_debug_logging(true, &fmu_host::log::CATEGORIES),
            Status::Ok
        );
    }
}

/// Row "unsupported optional functions": refused with the capability the
/// modelDescription declares.
#[test]
fn unsupported_functions_are_refused() {
    for fmu in fmus() {
        let i = ready(fmu, "unsupported");
        for (function, phrase) in [
            (
                Function::GetDirectionalDerivative,
                "not supported: the modelDescription declares providesDirectionalDerivative=\"false\"",
            ),
            (
                Function::SetRealInputDerivatives,
                "not supported: the modelDescription declares canInterpolateInputs=\"false\"",
            ),
            (
                Function::GetRealOutputDerivatives,
                "not supported: the modelDescription declares maxOutputDerivativeOrder=\"0\"",
            ),
        ] {
            // SAFETY: a live instance.
            let s = status(unsafe { call_plausibly(fmu, function, i.raw(), H) }.unwrap());
            if function == Function::GetDirectionalDerivative
                && fmu.description.provides_directional_derivative
            {
                // The plant provides them (values checked in tests/test_model_exchange.py):
                // the plausible call's known, a parameter, is refused with the reason.
                assert_refused(
                    function.name(),
                    s,
                    &i.log(),
                    &["the knowns are the continuous states"],
                );
                continue;
            }
            assert_refused(
                function.name(),
                s,
                &i.log(),
                &[&format!("{}: {phrase}", function.name())],
            );
        }
    }
}

/// One status query (`function` is one of the five fmi2Get*Status) of `kind` into a local.
///
/// # Safety
/// `c` must be a live instance of the library of `f`.
unsafe fn status_query(f: &Functions, c: Component, function: Function, kind: c_int) -> RawStatus {
    let (mut int, mut real, mut text): (c_int, f64, FmiString) = (0, 0.0, ptr::null());
    // SAFETY: `c` is as the caller promises; the value pointer is a local of the C type.
    unsafe {
        match function {
            Function::GetStatus => (f.get_status)(c, kind, &mut int),
            Function::GetRealStatus => (f.get_real_status)(c, kind, &mut real),
            Function::GetIntegerStatus => (f.get_integer_status)(c, kind, &mut int),
            Function::GetBooleanStatus => (f.get_boolean_status)(c, kind, &mut int),
            Function::GetStringStatus => (f.get_string_status)(c, kind, &mut text),
            other => unreachable!("{other:?} is no status query"),
        }
    }
}

/// Row "status queries": fmi2LastSuccessfulTime and fmi2Terminated answer; the asynchronous
/// kinds and the wrong-type kinds are fmi2Discard with a line; a kind out of range fmi2Error.
#[test]
fn status_queries_answer_or_say_why_not() {
    for fmu in fmus() {
        let mut i = ready(fmu, "status");
        let f = fmu.library.f;
        let c = i.raw();
        assert_eq!(i.real_status(FMI2_LAST_SUCCESSFUL_TIME), (Status::Ok, 0.0));
        assert_eq!(i.boolean_status(FMI2_TERMINATED), (Status::Ok, FMI2_FALSE));
        use Function::*;
        let discards = [
            (
                GetStatus,
                FMI2_DO_STEP_STATUS,
                "fmi2DoStepStatus and fmi2PendingStatus exist only after fmi2DoStep returned fmi2Pending",
            ),
            (
                GetStringStatus,
                FMI2_PENDING_STATUS,
                "exist only after fmi2DoStep returned fmi2Pending",
            ),
            (
                GetRealStatus,
                FMI2_TERMINATED,
                "fmi2Terminated is not available here; ask fmi2GetBooleanStatus",
            ),
            (
                GetBooleanStatus,
                FMI2_LAST_SUCCESSFUL_TIME,
                "fmi2LastSuccessfulTime is not available here; ask fmi2GetRealStatus",
            ),
            (GetIntegerStatus, FMI2_TERMINATED, "is not available here"),
        ];
        for (function, kind, phrase) in discards {
            // SAFETY: a live instance of this FMU.
            let s = status(unsafe { status_query(&f, c, function, kind) });
            let function = function.name();
            assert_eq!(s, Status::Discard, "{} {function}", fmu.id);
            let lines = i.log();
            assert!(
                lines.iter().any(|l| l.status == 2
                    && l.category() == "logStatusDiscard"
                    && l.text().starts_with(function)
                    && l.text().contains(phrase)),
                "{} {function}: {lines:?}",
                fmu.id
            );
        }
        let mut out: c_int = 0;
        // SAFETY: as above.
        let s = status(unsafe { (f.get_status)(c, 7, &mut out) });
        assert_refused(
            "kind 7",
            s,
            &i.log(),
            &["fmi2GetStatus: status kind 7 is not an fmi2StatusKind"],
        );
    }
}
