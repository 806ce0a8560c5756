//! The misuse matrix (docs/misuse-matrix.md): one test per row, each over all six FMUs,
//! through the real C ABI of the built shared objects. Each asserts the status, that the
//! reason was logged (category, `"%s"` format, key phrases of the message), and where it
//! matters that nothing was changed and the instance is still usable.

mod common;

use std::ffi::{CString, c_int};
use std::ptr;

use common::*;
use fmi2_host::calls::call_plausibly;
use fmi2_host::ffi::*;
use fmi2_host::fuzz::{Function, Phase, allowed};
use fmi2_host::log::LogSink;
use fmi2_host::model_description::{BaseType, Causality, Initial, Variability};
use fmi2_host::state_bytes;
use fmi2_host::{Instance, Status};

fn status(raw: RawStatus) -> Status {
    Status::from_raw(raw).unwrap_or_else(|| panic!("{raw} is no fmi2Status"))
}

/// Row "every FMI call in every wrong state": refused with fmi2Error and
/// "<function>: not allowed in state <state>; allowed in: ..."; and the same call in a state
/// that allows it is not refused for its state.
#[test]
fn every_call_in_every_wrong_state_is_refused() {
    let mut refused = 0;
    for fmu in fmus() {
        for phase in Phase::ALL {
            for function in Function::ALL {
                let (mut i, t) = in_phase(fmu, phase, &format!("{function:?}-in-{phase:?}"));
                // SAFETY: a live instance of this FMU.
                let Some(raw) = (unsafe { call_plausibly(fmu, function, i.raw(), t) }) else {
                    continue;
                };
                let s = status(raw);
                let lines = i.log();
                let by_state =
                    format!("{}: not allowed in state {}", function.name(), phase.name());
                if allowed(function, phase) {
                    assert!(
                        !lines
                            .iter()
                            .any(|l| l.text().contains("not allowed in state")),
                        "{}: {} in {phase:?} is allowed by FMI 2.0 but was refused: {lines:?}",
                        fmu.id,
                        function.name()
                    );
                } else {
                    assert_refused(
                        &format!("{} {} in {phase:?}", fmu.id, function.name()),
                        s,
                        &lines,
                        &[&by_state, "; allowed in: "],
                    );
                    refused += 1;
                    // Still usable: the instance logs and can be reset.
                    assert_eq!(i.reset(), Status::Ok);
                }
                let _ = i.set_debug_logging(false, &[]);
            }
        }
    }
    println!("{refused} wrong-state calls refused over the six FMUs");
    // 67 (function, state) pairs that FMI 2.0 forbids, for each FMU.
    assert_eq!(refused, fmus().len() * 67);
}

/// Row "fmi2CancelStep": refused in every state (no asynchronous step exists).
#[test]
fn cancel_step_is_refused_in_every_state() {
    for fmu in fmus() {
        for phase in Phase::ALL {
            let (i, _) = in_phase(fmu, phase, "cancel");
            // SAFETY: a live instance.
            let s = status(unsafe { (fmu.library.f.cancel_step)(i.raw()) });
            assert_refused(
                "fmi2CancelStep",
                s,
                &i.log(),
                &[
                    "fmi2CancelStep: not allowed in state",
                    "no state of a synchronously stepping FMU",
                ],
            );
        }
    }
}

/// Row "fmi2FreeInstance in any state": allowed in every state, logs no error.
#[test]
fn free_instance_is_allowed_in_every_state() {
    for fmu in fmus() {
        for phase in Phase::ALL {
            let (i, _) = in_phase(fmu, phase, "free");
            let sink = i.free();
            let lines = sink.take();
            assert!(
                lines.iter().all(|l| l.status == 0),
                "{} {phase:?}: {lines:?}",
                fmu.id
            );
        }
    }
}

/// Row "NULL component": every function returns fmi2Error (fmi2FreeInstance does nothing);
/// there is no logger to tell.
#[test]
fn a_null_component_is_refused_by_every_function() {
    for fmu in fmus() {
        for function in Function::ALL {
            // SAFETY: NULL is a valid (refused) component.
            if let Some(raw) = unsafe { call_plausibly(fmu, function, ptr::null_mut(), 0.0) } {
                assert_eq!(status(raw), Status::Error, "{} {}", fmu.id, function.name());
            }
        }
        // SAFETY: fmi2FreeInstance(NULL) is a no-op.
        unsafe { (fmu.library.f.free_instance)(ptr::null_mut()) };
    }
}

/// Row "memory that is no instance": refused by its header, nothing written into it.
#[test]
fn memory_that_is_no_instance_is_refused_and_left_alone() {
    for fmu in fmus() {
        for pattern in [0u64, 0x0123_4567_89AB_CDEF] {
            let mut block = [pattern; 32];
            let c = fake_component(&mut block);
            for function in Function::ALL {
                // SAFETY: 256 readable bytes that are no instance.
                if let Some(raw) = unsafe { call_plausibly(fmu, function, c, 0.0) } {
                    assert_eq!(status(raw), Status::Error, "{} {}", fmu.id, function.name());
                }
            }
            // SAFETY: as above; refused by the header check.
            unsafe { (fmu.library.f.free_instance)(c) };
            assert!(
                block.iter().all(|&w| w == pattern),
                "{}: the block was written",
                fmu.id
            );
        }
    }
}

/// Row "a component of another FMU": refused with a line on that instance's own logger,
/// which goes on working; fmi2FreeInstance does not free it.
#[test]
fn a_component_of_another_fmu_is_refused_by_every_function() {
    for fmu in fmus() {
        let them = other(fmu);
        let mut theirs = ready(&them, "theirs");
        for function in Function::ALL {
            // SAFETY: a live instance of another FMU of this layer.
            let Some(raw) = (unsafe { call_plausibly(fmu, function, theirs.raw(), H) }) else {
                continue;
            };
            assert_refused(
                &format!(
                    "{} {} with a {} component",
                    fmu.id,
                    function.name(),
                    them.id
                ),
                status(raw),
                &theirs.log(),
                &[
                    &format!(
                        "{}: this component was instantiated from another FMU, not from {}",
                        function.name(),
                        fmu.id
                    ),
                    "pass each FMU its own instances",
                ],
            );
        }
        // SAFETY: the other FMU's live instance: refused, not freed.
        unsafe { (fmu.library.f.free_instance)(theirs.raw()) };
        assert!(has_error(
            &theirs.log(),
            &["fmi2FreeInstance: this component was instantiated from another FMU"]
        ));
        assert_eq!(
            theirs.do_step(0.0, H),
            Status::Ok,
            "the other FMU's instance still works"
        );
    }
}

/// Row "NULL arrays with n > 0": refused, naming the argument; with n = 0 a NULL array is fine.
#[test]
fn null_arrays_with_a_length_are_refused_and_empty_calls_succeed() {
    for fmu in fmus() {
        let mut i = ready(fmu, "nulls");
        let c = i.raw();
        let f = fmu.library.f;
        let vr = [0u32];
        let real = [0.0];
        let int: [c_int; 1] = [0];
        let strings: [FmiString; 1] = [ptr::null()];
        type Case<'a> = (&'a str, &'a str, Box<dyn Fn() -> RawStatus + 'a>);
        let cases: Vec<Case> = vec![
            (
                "fmi2GetReal",
                "vr is NULL but its length is 1",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_real)(c, ptr::null(), 1, real.as_ptr().cast_mut()) }
                }),
            ),
            (
                "fmi2GetReal",
                "value is NULL but its length is 1",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_real)(c, vr.as_ptr(), 1, ptr::null_mut()) }
                }),
            ),
            (
                "fmi2GetInteger",
                "vr is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_integer)(c, ptr::null(), 1, int.as_ptr().cast_mut()) }
                }),
            ),
            (
                "fmi2GetInteger",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_integer)(c, vr.as_ptr(), 1, ptr::null_mut()) }
                }),
            ),
            (
                "fmi2GetBoolean",
                "vr is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_boolean)(c, ptr::null(), 1, int.as_ptr().cast_mut()) }
                }),
            ),
            (
                "fmi2GetBoolean",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_boolean)(c, vr.as_ptr(), 1, ptr::null_mut()) }
                }),
            ),
            (
                "fmi2GetString",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_string)(c, vr.as_ptr(), 1, ptr::null_mut()) }
                }),
            ),
            (
                "fmi2GetString",
                "vr is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_string)(c, ptr::null(), 1, strings.as_ptr().cast_mut()) }
                }),
            ),
            (
                "fmi2SetReal",
                "vr is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.set_real)(c, ptr::null(), 1, real.as_ptr()) }
                }),
            ),
            (
                "fmi2SetReal",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.set_real)(c, vr.as_ptr(), 1, ptr::null()) }
                }),
            ),
            (
                "fmi2SetInteger",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.set_integer)(c, vr.as_ptr(), 1, ptr::null()) }
                }),
            ),
            (
                "fmi2SetBoolean",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.set_boolean)(c, vr.as_ptr(), 1, ptr::null()) }
                }),
            ),
            (
                "fmi2SetString",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.set_string)(c, vr.as_ptr(), 1, ptr::null()) }
                }),
            ),
            (
                "fmi2SetDebugLogging",
                "categories is NULL but its length is 2",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.set_debug_logging)(c, 1, 2, ptr::null()) }
                }),
            ),
            (
                "fmi2GetFMUstate",
                "FMUstate is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_fmu_state)(c, ptr::null_mut()) }
                }),
            ),
            (
                "fmi2SerializedFMUstateSize",
                "size is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.serialized_fmu_state_size)(c, ptr::null_mut(), ptr::null_mut()) }
                }),
            ),
            (
                "fmi2SerializeFMUstate",
                "serializedState is NULL but its length is 100",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.serialize_fmu_state)(c, ptr::null_mut(), ptr::null_mut(), 100) }
                }),
            ),
            (
                "fmi2DeSerializeFMUstate",
                "serializedState is NULL but its length is 100",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.de_serialize_fmu_state)(c, ptr::null(), 100, &mut ptr::null_mut()) }
                }),
            ),
            (
                "fmi2DeSerializeFMUstate",
                "FMUstate is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe {
                        (f.de_serialize_fmu_state)(c, [1u8].as_ptr().cast(), 1, ptr::null_mut())
                    }
                }),
            ),
            (
                "fmi2GetStatus",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_status)(c, FMI2_DO_STEP_STATUS, ptr::null_mut()) }
                }),
            ),
            (
                "fmi2GetRealStatus",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_real_status)(c, FMI2_LAST_SUCCESSFUL_TIME, ptr::null_mut()) }
                }),
            ),
            (
                "fmi2GetIntegerStatus",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_integer_status)(c, FMI2_DO_STEP_STATUS, ptr::null_mut()) }
                }),
            ),
            (
                "fmi2GetBooleanStatus",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_boolean_status)(c, FMI2_TERMINATED, ptr::null_mut()) }
                }),
            ),
            (
                "fmi2GetStringStatus",
                "value is NULL",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_string_status)(c, FMI2_DO_STEP_STATUS, ptr::null_mut()) }
                }),
            ),
        ];
        for (function, phrase, call) in &cases {
            let s = status(call());
            assert_refused(
                &format!("{} {function}", fmu.id),
                s,
                &i.log(),
                &[&format!("{function}: {phrase}")],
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
    fmu: &fmi2_host::Fmu,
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
            i.set_debug_logging(true, &fmi2_host::log::CATEGORIES),
            Status::Ok
        );
    }
}

/// Row "unknown value references": refused for every type, get and set.
#[test]
fn unknown_value_references_are_refused() {
    for fmu in fmus() {
        let mut i = ready(fmu, "unknown-vr");
        let end = fmu.description.vr_end();
        for vr in [end, end + 1000, u32::MAX] {
            let phrase = format!(
                "value reference {vr} is unknown: {} has value references 0 to {}",
                fmu.id,
                end - 1
            );
            let (s, _) = i.get_real(&[vr]);
            assert_refused("fmi2GetReal", s, &i.log(), &["fmi2GetReal: ", &phrase]);
            assert_refused(
                "fmi2SetReal",
                i.set_real(&[vr], &[1.0]),
                &i.log(),
                &["fmi2SetReal: ", &phrase],
            );
            let (s, _) = i.get_integer(&[vr]);
            assert_refused("fmi2GetInteger", s, &i.log(), &[&phrase]);
            assert_refused(
                "fmi2SetInteger",
                i.set_integer(&[vr], &[1]),
                &i.log(),
                &[&phrase],
            );
            let (s, _) = i.get_boolean(&[vr]);
            assert_refused("fmi2GetBoolean", s, &i.log(), &[&phrase]);
            assert_refused(
                "fmi2SetBoolean",
                i.set_boolean(&[vr], &[true]),
                &i.log(),
                &[&phrase],
            );
            let mut out: [FmiString; 1] = [ptr::null()];
            // SAFETY: a live instance, one vr, one output slot.
            let s = status(unsafe {
                (fmu.library.f.get_string)(i.raw(), [vr].as_ptr(), 1, out.as_mut_ptr())
            });
            assert_refused(
                "fmi2GetString",
                s,
                &i.log(),
                &[&format!(
                    "value reference {vr} is unknown; {} has no String variables",
                    fmu.id
                )],
            );
        }
        // A good vr with a bad one after it: all or nothing.
        let good = fmu
            .description
            .of_type(BaseType::Real)
            .next()
            .unwrap()
            .value_reference;
        let (s, _) = i.get_real(&[good, end]);
        assert_eq!(s, Status::Error);
        i.log();
        assert_eq!(i.do_step(0.0, H), Status::Ok);
    }
}

/// Row "a value reference of another type": refused, naming the variable and its type.
#[test]
fn value_references_of_another_type_are_refused() {
    for fmu in fmus() {
        let mut i = ready(fmu, "wrong-type");
        let real = fmu.description.of_type(BaseType::Real).next().unwrap();
        let vr = real.value_reference;
        let phrase = format!(
            "value reference {vr} is {} of type Real, not Integer: use fmi2GetReal/fmi2SetReal",
            real.name
        );
        let (s, _) = i.get_integer(&[vr]);
        assert_refused(
            "fmi2GetInteger",
            s,
            &i.log(),
            &["fmi2GetInteger: ", &phrase],
        );
        assert_refused(
            "fmi2SetInteger",
            i.set_integer(&[vr], &[1]),
            &i.log(),
            &[&phrase],
        );
        let (s, _) = i.get_boolean(&[vr]);
        assert_refused(
            "fmi2GetBoolean",
            s,
            &i.log(),
            &[&format!("is {} of type Real, not Boolean", real.name)],
        );
        let mut out: [FmiString; 1] = [ptr::null()];
        // SAFETY: a live instance, one vr, one output slot.
        let s = status(unsafe {
            (fmu.library.f.get_string)(i.raw(), [vr].as_ptr(), 1, out.as_mut_ptr())
        });
        assert_refused(
            "fmi2GetString",
            s,
            &i.log(),
            &[&format!(
                "value reference {vr} is {} of type Real, not String: {} has no String variables",
                real.name, fmu.id
            )],
        );
        if let Some(int) = fmu.description.of_type(BaseType::Integer).next() {
            let (s, _) = i.get_real(&[int.value_reference]);
            assert_refused(
                "fmi2GetReal of an Integer",
                s,
                &i.log(),
                &[&format!(
                    "is {} of type Integer, not Real: use fmi2GetInteger/fmi2SetInteger",
                    int.name
                )],
            );
        }
        if let Some(b) = fmu.description.of_type(BaseType::Boolean).next() {
            let (s, _) = i.get_real(&[b.value_reference]);
            assert_refused(
                "fmi2GetReal of a Boolean",
                s,
                &i.log(),
                &[&format!("is {} of type Boolean, not Real", b.name)],
            );
        }
    }
}

/// Row "a Boolean that is neither fmi2True nor fmi2False".
#[test]
fn a_boolean_that_is_neither_true_nor_false_is_refused() {
    for fmu in fmus() {
        let i = ready(fmu, "boolean");
        let vr = fmu
            .description
            .of_type(BaseType::Boolean)
            .next()
            .map_or(0, |v| v.value_reference);
        // SAFETY: a live instance, one vr and one value.
        let s =
            status(unsafe { (fmu.library.f.set_boolean)(i.raw(), [vr].as_ptr(), 1, [2].as_ptr()) });
        let lines = i.log();
        assert_eq!(s, Status::Error, "{}: {lines:?}", fmu.id);
        // The FMUs with a Boolean variable name the value; the others refuse the vr first.
        if fmu.description.of_type(BaseType::Boolean).next().is_some() {
            assert!(
                has_error(&lines, &["= 2 is neither fmi2True (1) nor fmi2False (0)"]),
                "{lines:?}"
            );
        } else {
            assert!(
                has_error(&lines, &["fmi2SetBoolean: value reference 0 is"]),
                "{lines:?}"
            );
        }
    }
}

/// Row "NaN or ±Inf for an input or a parameter": refused, the old value kept.
#[test]
fn non_finite_inputs_and_parameters_are_refused_and_nothing_is_written() {
    for fmu in fmus() {
        let parameter = first_var(fmu, |v| {
            v.base_type == BaseType::Real && v.causality == Causality::Parameter
        })
        .unwrap();
        let input = first_var(fmu, |v| {
            v.base_type == BaseType::Real && v.causality == Causality::Input
        });
        for (bad, shown) in [
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            // A parameter, before initialization.
            let (mut i, _) = in_phase(fmu, Phase::InitializationMode, "nan-parameter");
            let vr = parameter.value_reference;
            let before = i.reals(&[vr]);
            assert_refused(
                "parameter",
                i.set_real(&[vr], &[bad]),
                &i.log(),
                &[&format!(
                    "fmi2SetReal: value[0]: {} (value reference {vr}) = {shown}: values must be finite numbers",
                    parameter.name
                )],
            );
            assert_eq!(i.reals(&[vr])[0].to_bits(), before[0].to_bits());
            // An input, after; a good value in front of it is not written either.
            if let Some(input) = input {
                let mut i = ready(fmu, "nan-input");
                let vr = input.value_reference;
                let before = i.reals(&[vr]);
                assert_refused(
                    "input",
                    i.set_real(&[vr, vr], &[0.5, bad]),
                    &i.log(),
                    &[&format!(
                        "value[1]: {} (value reference {vr}) = {shown}: values must be finite numbers",
                        input.name
                    )],
                );
                assert_eq!(
                    i.reals(&[vr])[0].to_bits(),
                    before[0].to_bits(),
                    "{}: all or nothing",
                    fmu.id
                );
                assert_eq!(i.do_step(0.0, H), Status::Ok);
            }
        }
    }
}

/// Row "h <= 0 or not finite": refused, time unchanged.
#[test]
fn a_step_size_that_is_not_positive_and_finite_is_refused() {
    for fmu in fmus() {
        let mut i = ready(fmu, "h");
        for (h, shown) in [
            (0.0, "0"),
            (-1e-3, "-0.001"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (-0.0, "-0"),
        ] {
            assert_refused(
                &format!("h = {h}"),
                i.do_step(0.0, h),
                &i.log(),
                &[&format!(
                    "fmi2DoStep: communicationStepSize = {shown} must be a finite number > 0"
                )],
            );
        }
        assert_eq!(i.real_status(FMI2_LAST_SUCCESSFUL_TIME), (Status::Ok, 0.0));
        assert_eq!(i.do_step(0.0, H), Status::Ok);
    }
}

/// Row "a communication point that is not the instance's time": refused; off by round-off
/// of the importer's time arithmetic is accepted.
#[test]
fn a_mismatched_communication_point_is_refused() {
    for fmu in fmus() {
        let mut i = ready(fmu, "cp");
        assert_eq!(i.do_step(0.0, 0.1), Status::Ok);
        for (cp, shown) in [
            (0.2, "0.2"),
            (0.0, "0"),
            (0.1 + 1e-9, "0.100000001"),
            (f64::NAN, "NaN"),
        ] {
            assert_refused(
                &format!("cp {cp}"),
                i.do_step(cp, H),
                &i.log(),
                &[
                    &format!(
                        "fmi2DoStep: currentCommunicationPoint = {shown} but the instance is at t = 0.1"
                    ),
                    "restore a saved state first",
                ],
            );
        }
        // 0.1 + 0.2 is not 0.3 in binary, but it is the same communication point.
        assert_eq!(i.do_step(0.1, 0.2), Status::Ok);
        assert_eq!(i.do_step(0.3, H), Status::Ok, "{:?}", i.log());
    }
}

/// Row "a step past stopTime", and "fmi2SetupExperiment with a bad start or stop time".
#[test]
fn times_outside_the_experiment_are_refused() {
    for fmu in fmus() {
        let mut i = Instance::expect(fmu, "stop");
        assert_refused(
            "start NaN",
            i.setup_experiment(f64::NAN, None),
            &i.log(),
            &["fmi2SetupExperiment: startTime = NaN must be a finite number"],
        );
        assert_refused(
            "stop < start",
            i.setup_experiment(1.0, Some(0.5)),
            &i.log(),
            &["fmi2SetupExperiment: stopTime = 0.5 must be a finite number >= startTime = 1"],
        );
        assert_eq!(i.setup_experiment(0.0, Some(0.01)), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        assert_refused(
            "past stop",
            i.do_step(0.0, 0.02),
            &i.log(),
            &[
                "fmi2DoStep: a step to t = 0.02 goes past stopTime = 0.01 set in fmi2SetupExperiment",
            ],
        );
        assert_eq!(i.do_step(0.0, 0.01), Status::Ok);
    }
}

/// Row "parameters out of range", inside the declared min/max: accepted by fmi2Set*,
/// refused at fmi2ExitInitializationMode with the parameter's name and what to change; the
/// instance stays in InitializationMode and initializes once the value is fixed.
#[test]
fn out_of_range_parameters_are_refused_at_initialization() {
    let cases: [(&str, &str, f64, &str); 3] = [
        (
            "QuadrotorTool",
            "m",
            0.0,
            "parameter m refused: m = 0 must be a finite number > 0",
        ),
        ("ToolTipTracker", "d[3]", 0.0, "parameter d[3] refused"),
        (
            "ToolRotator",
            "omega_ratio",
            0.0,
            "parameter omega_ratio refused: omega_ratio = 0 must be a finite number > 0",
        ),
    ];
    for (id, name, value, phrase) in cases {
        let fmu = fmu(id);
        let (mut i, _) = in_phase(&fmu, Phase::InitializationMode, "range");
        let v = fmu.description.variable(name).unwrap();
        let old = v.start.clone().unwrap();
        let set = |i: &mut Instance, x: f64| match v.base_type {
            BaseType::Integer => i.set_integer(&[v.value_reference], &[x as i32]),
            _ => i.set_real(&[v.value_reference], &[x]),
        };
        assert_eq!(set(&mut i, value), Status::Ok, "{id}: {:?}", i.log());
        assert_refused(
            &format!("{id} {name} = {value}"),
            i.exit_initialization_mode(),
            &i.log(),
            &[
                &format!("fmi2ExitInitializationMode: {phrase}"),
                "The instance stays in InitializationMode",
            ],
        );
        assert_eq!(set(&mut i, old.parse().unwrap()), Status::Ok);
        assert_eq!(
            i.exit_initialization_mode(),
            Status::Ok,
            "{id}: {:?}",
            i.log()
        );
    }
}

/// Row "parameters outside the declared min/max": refused by fmi2Set* itself, naming the
/// variable and the bound, with the old value kept; initialization then succeeds.
#[test]
fn parameters_outside_their_declared_range_are_refused_when_set() {
    let cases: [(&str, &str, f64, &str); 5] = [
        (
            "QuadrotorTool",
            "m",
            -1.0,
            "fmi2SetReal: value[0]: m (value reference 0) = -1 is below its minimum 0",
        ),
        (
            "ToolRotator",
            "axis",
            3.0,
            "fmi2SetInteger: value[0]: axis (value reference 0) = 3 is outside its range 1 to 2",
        ),
        (
            "ToolTipTrajectory",
            "shape",
            4.0,
            "fmi2SetInteger: value[0]: shape (value reference 0) = 4 is outside its range 1 to 3",
        ),
        (
            "Worksite",
            "K",
            -1.0,
            "fmi2SetReal: value[0]: K (value reference 0) = -1 is below its minimum 0",
        ),
        (
            "RotorMixer",
            "arm_length",
            -1.0,
            "fmi2SetReal: value[0]: arm_length (value reference 0) = -1 is below its minimum 0",
        ),
    ];
    for (id, name, value, phrase) in cases {
        let fmu = fmu(id);
        let (mut i, _) = in_phase(&fmu, Phase::InitializationMode, "range");
        let v = fmu.description.variable(name).unwrap();
        let vr = v.value_reference;
        let start: f64 = v.start.clone().unwrap().parse().unwrap();
        let (refused, kept) = match v.base_type {
            BaseType::Integer => (
                i.set_integer(&[vr], &[value as i32]),
                i.get_integer(&[vr])
                    .1
                    .iter()
                    .map(|&x| f64::from(x))
                    .collect(),
            ),
            _ => (i.set_real(&[vr], &[value]), i.get_real(&[vr]).1),
        };
        assert_refused(
            &format!("{id} {name} = {value}"),
            refused,
            &i.log(),
            &[phrase],
        );
        assert_eq!(kept, vec![start], "{id}: {name} keeps its start value");
        assert_eq!(
            i.exit_initialization_mode(),
            Status::Ok,
            "{id}: {:?}",
            i.log()
        );
    }
}

/// Row "fixed parameters set after initialization", and "outputs set": refused, naming
/// the variable, the state and the remedy.
#[test]
fn fixed_parameters_and_outputs_cannot_be_set_after_initialization() {
    for fmu in fmus() {
        let mut i = ready(fmu, "fixed");
        let p = first_var(fmu, |v| {
            v.causality == Causality::Parameter
                && v.variability == Variability::Fixed
                && v.base_type == BaseType::Real
        })
        .unwrap();
        let vr = p.value_reference;
        assert_refused(
            "fixed parameter",
            i.set_real(&[vr], &[p.start_real().unwrap()]),
            &i.log(),
            &[&format!(
                "fmi2SetReal: {} (value reference {vr}) is a fixed parameter: it can be set only before fmi2ExitInitializationMode, and the instance is in StepComplete; call fmi2Reset to change it",
                p.name
            )],
        );
        let out = first_var(fmu, |v| {
            v.causality == Causality::Output
                && v.initial != Some(Initial::Exact)
                && v.base_type == BaseType::Real
        })
        .unwrap();
        for phase_instance in [Instance::expect(fmu, "out-before"), i] {
            let mut phase_instance = phase_instance;
            assert_refused(
                "calculated output",
                phase_instance.set_real(&[out.value_reference], &[0.0]),
                &phase_instance.log(),
                &[&format!(
                    "{} (value reference {}) is an output computed by the FMU and cannot be set",
                    out.name, out.value_reference
                )],
            );
        }
        if let Some(exact) = first_var(fmu, |v| {
            v.causality == Causality::Output && v.initial == Some(Initial::Exact)
        }) {
            let mut j = ready(fmu, "exact");
            assert_refused(
                "exact output after init",
                j.set_real(&[exact.value_reference], &[0.0]),
                &j.log(),
                &[&format!(
                    "{} (value reference {}) is an output; its start value can be set only before fmi2ExitInitializationMode",
                    exact.name, exact.value_reference
                )],
            );
        }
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
            assert_refused(
                function.name(),
                s,
                &i.log(),
                &[&format!("{}: {phrase}", function.name())],
            );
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
        type Query<'a> = (&'a str, Box<dyn Fn() -> RawStatus + 'a>, &'a str);
        let out = std::cell::Cell::new(0);
        let discards: [Query; 5] = [
            (
                "fmi2GetStatus",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_status)(c, FMI2_DO_STEP_STATUS, out.as_ptr()) }
                }),
                "fmi2DoStepStatus and fmi2PendingStatus exist only after fmi2DoStep returned fmi2Pending",
            ),
            (
                "fmi2GetStringStatus",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_string_status)(c, FMI2_PENDING_STATUS, &mut ptr::null()) }
                }),
                "exist only after fmi2DoStep returned fmi2Pending",
            ),
            (
                "fmi2GetRealStatus",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_real_status)(c, FMI2_TERMINATED, &mut 0.0) }
                }),
                "fmi2Terminated is not available here; ask fmi2GetBooleanStatus",
            ),
            (
                "fmi2GetBooleanStatus",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_boolean_status)(c, FMI2_LAST_SUCCESSFUL_TIME, out.as_ptr()) }
                }),
                "fmi2LastSuccessfulTime is not available here; ask fmi2GetRealStatus",
            ),
            (
                "fmi2GetIntegerStatus",
                Box::new(|| {
                    // SAFETY: a live instance; every pointer is NULL or a local of the C type.
                    unsafe { (f.get_integer_status)(c, FMI2_TERMINATED, out.as_ptr()) }
                }),
                "is not available here",
            ),
        ];
        for (function, call, phrase) in &discards {
            assert_eq!(status(call()), Status::Discard, "{} {function}", fmu.id);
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

/// Row "a freed instance's state handle reused", "a freed state handle", "another
/// instance's handle": refused (the handle is looked up, never dereferenced).
#[test]
fn state_handles_that_are_freed_or_not_this_instances_are_refused() {
    for fmu in fmus() {
        let mut a = ready(fmu, "a");
        let (_, handle) = a.get_state(ptr::null_mut());
        let mut b = ready(fmu, "b");
        let (_, own) = b.get_state(ptr::null_mut());
        // Another instance's live handle.
        let phrase = "was not made by this instance (b) or was already freed";
        assert_refused(
            "another's",
            b.set_state(handle),
            &b.log(),
            &["fmi2SetFMUstate: the FMU state", phrase],
        );
        // A freed instance's handle.
        drop(a);
        assert_ne!(handle, own);
        assert_refused("freed instance's", b.set_state(handle), &b.log(), &[phrase]);
        let mut h = handle;
        assert_refused(
            "free it",
            b.free_state(&mut h),
            &b.log(),
            &["fmi2FreeFMUstate: the FMU state", phrase],
        );
        assert_eq!(h, handle, "a refused free leaves the handle");
        assert_eq!(b.serialize(handle), Err(Status::Error));
        assert!(has_error(
            &b.log(),
            &["fmi2SerializedFMUstateSize: the FMU state", phrase]
        ));
        let (s, _) = b.get_state(handle);
        assert_refused(
            "get into it",
            s,
            &b.log(),
            &["fmi2GetFMUstate: the FMU state", phrase],
        );
        // Its own handle, freed and reused.
        let mut h = own;
        assert_eq!(b.free_state(&mut h), Status::Ok);
        assert!(h.is_null(), "fmi2FreeFMUstate sets the handle to NULL");
        assert_refused("freed", b.set_state(own), &b.log(), &[phrase]);
        assert_refused(
            "NULL",
            b.set_state(ptr::null_mut()),
            &b.log(),
            &["fmi2SetFMUstate: the FMU state is NULL"],
        );
        assert_eq!(b.do_step(0.0, H), Status::Ok);
    }
}

fn serialized(fmu: &std::sync::Arc<fmi2_host::Fmu>) -> (Instance, Vec<u8>) {
    let mut i = ready(fmu, "bytes");
    assert_eq!(i.do_step(0.0, H), Status::Ok);
    let (_, s) = i.get_state(ptr::null_mut());
    let bytes = i.serialize(s).unwrap();
    (i, bytes)
}

fn deserialize_refused(i: &mut Instance, bytes: &[u8], phrases: &[&str], what: &str) {
    let (s, handle) = i.deserialize(bytes, ptr::null_mut());
    assert!(handle.is_null(), "{what}: a refused state gives no handle");
    let lines = i.log();
    assert_refused(
        what,
        s,
        &lines,
        &[&["fmi2DeSerializeFMUstate: "], phrases].concat(),
    );
}

/// Row "serialized bytes truncated": every prefix is refused.
#[test]
fn truncated_serialized_states_are_refused() {
    for fmu in fmus() {
        let (mut i, bytes) = serialized(fmu);
        for n in 0..bytes.len() {
            let (s, handle) = i.deserialize(&bytes[..n], ptr::null_mut());
            assert_eq!(s, Status::Error, "{}: {n} of {} bytes", fmu.id, bytes.len());
            assert!(handle.is_null());
            let lines = i.log();
            assert!(
                has_error(&lines, &["is truncated"])
                    || has_error(&lines, &["wrong magic number"])
                    || has_error(&lines, &["is corrupted"]),
                "{}: {n} bytes: {lines:?}",
                fmu.id
            );
        }
        deserialize_refused(
            &mut i,
            &bytes[..bytes.len() - 1],
            &["the serialized state is truncated"],
            "one byte short",
        );
        let mut longer = bytes.clone();
        longer.push(0);
        deserialize_refused(
            &mut i,
            &longer,
            &["the serialized state has 1 bytes after its checksum"],
            "one byte more",
        );
        assert_eq!(
            i.deserialize(&bytes, ptr::null_mut()).0,
            Status::Ok,
            "the intact bytes"
        );
    }
}

/// Row "serialized bytes bit-flipped": every single-bit flip is refused (CRC-32 catches
/// every one; flips in the header fail its own checks first).
#[test]
fn every_single_bit_flip_of_a_serialized_state_is_refused() {
    let mut total = 0;
    for fmu in fmus() {
        let (mut i, bytes) = serialized(fmu);
        for bit in 0..bytes.len() * 8 {
            let flipped = state_bytes::with_bit_flipped(&bytes, bit);
            let (s, handle) = i.deserialize(&flipped, ptr::null_mut());
            assert_eq!(
                s,
                Status::Error,
                "{}: bit {bit} flipped was accepted",
                fmu.id
            );
            assert!(handle.is_null());
            assert!(has_error(&i.log(), &["fmi2DeSerializeFMUstate: "]));
            total += 1;
        }
        deserialize_refused(
            &mut i,
            &state_bytes::with_bit_flipped(&bytes, bytes.len() * 8 - 40),
            &["the serialized state is corrupted: checksum"],
            "payload bit",
        );
        deserialize_refused(
            &mut i,
            &state_bytes::with_bit_flipped(&bytes, 0),
            &["wrong magic number"],
            "magic bit",
        );
    }
    println!("{total} single-bit flips refused");
}

/// Row "serialized bytes of another FMU", "another format version", "another GUID".
#[test]
fn serialized_states_of_another_fmu_version_or_interface_are_refused() {
    for fmu in fmus() {
        let (mut i, bytes) = serialized(fmu);
        let them = other(fmu);
        let (_, theirs) = serialized(&them);
        deserialize_refused(
            &mut i,
            &theirs,
            &[&format!(
                "the serialized state belongs to the FMU \"{}\", not to \"{}\"",
                them.id, fmu.id
            )],
            "another FMU's",
        );
        for version in [0u16, 2, u16::MAX] {
            deserialize_refused(
                &mut i,
                &state_bytes::with_version(&bytes, version),
                &[&format!(
                    "the serialized state has format version {version}, this FMU reads version 1"
                )],
                "another version",
            );
        }
        // The same FMU with another interface (GUID), checksum fixed.
        let layout = state_bytes::layout(&bytes).unwrap();
        let mut other_guid = bytes.clone();
        let at = layout.payload - 4 - layout.guid.len() + 1;
        other_guid[at] = if other_guid[at] == b'0' { b'1' } else { b'0' };
        state_bytes::fix_checksum(&mut other_guid);
        deserialize_refused(
            &mut i,
            &other_guid,
            &["this FMU has GUID", "its interface differs"],
            "another GUID",
        );
        deserialize_refused(
            &mut i,
            b"not a state at all",
            &["wrong magic number"],
            "garbage",
        );
        deserialize_refused(&mut i, &[], &["the serialized state is truncated"], "empty");
    }
}

/// Row "fmi2SerializeFMUstate into a buffer that is too small".
#[test]
fn serialize_refuses_a_buffer_that_is_too_small() {
    for fmu in fmus() {
        let mut i = ready(fmu, "small");
        let (_, s) = i.get_state(ptr::null_mut());
        let mut size = 0usize;
        // SAFETY: a live instance, its handle, a local size.
        assert_eq!(
            unsafe { (fmu.library.f.serialized_fmu_state_size)(i.raw(), s, &mut size) },
            0
        );
        let mut buffer = vec![0u8; size - 1];
        // SAFETY: `size - 1` writable bytes.
        let raw = unsafe {
            (fmu.library.f.serialize_fmu_state)(i.raw(), s, buffer.as_mut_ptr().cast(), size - 1)
        };
        assert_refused(
            "too small",
            status(raw),
            &i.log(),
            &[&format!(
                "fmi2SerializeFMUstate: the buffer holds {} bytes but the state needs {size}",
                size - 1
            )],
        );
        assert!(buffer.iter().all(|&b| b == 0), "nothing written");
    }
}

/// Row "a restored state of the wrong FMI state": a forged state (valid checksum) puts
/// the instance into StepFailed or Error, where the state machine still holds.
#[test]
fn forged_states_put_the_instance_into_a_state_where_the_rules_still_hold() {
    for fmu in fmus() {
        for phase in [Phase::StepFailed, Phase::Error] {
            let (mut i, t) = in_phase(fmu, phase, "forged");
            assert_refused(
                "step",
                i.do_step(t, H),
                &i.log(),
                &[&format!(
                    "fmi2DoStep: not allowed in state {}",
                    phase.name()
                )],
            );
            assert!(i.get_real(&[0]).0 <= Status::Error);
            i.log();
            assert_eq!(i.reset(), Status::Ok);
            assert_eq!(i.initialize(0.0, |_| Status::Ok), Status::Ok);
        }
    }
}
