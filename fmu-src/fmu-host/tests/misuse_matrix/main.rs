//! The misuse matrix (docs/misuse-matrix.md): one test per row, each over all six FMUs,
//! through the real C ABI of the built shared objects. Each asserts the status, that the
//! reason was logged (category, `"%s"` format, key phrases of the message), and where it
//! matters that nothing was changed and the instance is still usable.
//!
//! Here the rows on states and components; in `arguments` those on the calls' other
//! arguments and the status queries, in `values` those on values, steps and times, in
//! `fmu_states` those on state handles and serialized states.

mod arguments;
mod fmu_states;
mod interfaces;
mod values;

use std::ptr;

use fmu_host::Status;
use fmu_host::calls::call_plausibly;
use fmu_host::ffi::*;
use fmu_host::fuzz::{Function, Phase, allowed};
use fmu_host::testing::*;

/// The status an FMU returned, which must be one of FMI's.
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
