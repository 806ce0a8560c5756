//! The rows on the FMI 3.0 CS functions and the FMI 2.0 ME functions: every misuse refused
//! with fmi*Error and an error line naming what was expected and what came.

use std::ffi::{CString, c_void};
use std::ptr;

use fmu_host::Status;
use fmu_host::ffi::*;
use fmu_host::fmi3::{Fmu3, log_message};
use fmu_host::fuzz::machine::{Call, Interface, State, allowed};
use fmu_host::log::LogSink;
use fmu_host::testing::*;

/// An FMI 3.0 CS instance with its sink (freed on drop).
struct Instance3<'a> {
    fmu: &'a Fmu3,
    raw: *mut c_void,
    sink: Box<LogSink>,
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        // SAFETY: the live instance, freed once, before its sink.
        unsafe { self.fmu.binding.fmi3FreeInstance(self.raw) }
    }
}

fn instantiate3<'a>(fmu: &'a Fmu3, token: &str) -> (Option<Instance3<'a>>, Box<LogSink>) {
    let sink = LogSink::new();
    let token = CString::new(token).expect("no NUL");
    // SAFETY: live strings and sink; the sink outlives the instance (`Instance3`).
    let raw = unsafe {
        fmu.binding.fmi3InstantiateCoSimulation(
            c"misuse3".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            false,
            false,
            ptr::null(),
            0,
            sink.environment(),
            Some(log_message),
            None,
        )
    };
    if raw.is_null() {
        return (None, sink);
    }
    let sink2 = LogSink::new();
    (Some(Instance3 { fmu, raw, sink }), sink2)
}

fn fmu3s() -> Vec<std::sync::Arc<Fmu3>> {
    fmus().iter().map(|f| Fmu3::expect(&f.id)).collect()
}

/// An FMI 3.0 instance of `fmu` in `state` (Instantiated, InitializationMode, StepMode or
/// Terminated).
fn in_state3(fmu: &Fmu3, state: State) -> Instance3<'_> {
    let (i, sink) = instantiate3(fmu, &fmu.description.instantiation_token);
    let i = i.unwrap_or_else(|| panic!("{}: {:?}", fmu.id(), sink.take()));
    let b = &fmu.binding;
    // SAFETY: a live instance; plain arguments and pointers to locals.
    unsafe {
        if state != State::Instantiated {
            assert_eq!(
                b.fmi3EnterInitializationMode(i.raw, false, 0.0, 0.0, false, 0.0),
                0
            );
        }
        if matches!(state, State::StepMode | State::Terminated) {
            assert_eq!(b.fmi3ExitInitializationMode(i.raw), 0);
        }
        if state == State::Terminated {
            assert_eq!(b.fmi3Terminate(i.raw), 0);
        }
    }
    i.sink.take();
    i
}

fn status(raw: u32) -> Status {
    Status::from_raw(raw as i32).unwrap_or_else(|| panic!("{raw} is no fmi3Status"))
}

/// Row "FMI 3.0: every life-cycle call in every wrong state": refused with
/// "<function>: not allowed in state <FMI 3.0 state>"; allowed ones are not refused for it.
#[test]
fn fmi3_life_cycle_calls_in_wrong_states_are_refused() {
    let mut refused = 0;
    for fmu in fmu3s() {
        for state in [
            State::Instantiated,
            State::InitializationMode,
            State::StepMode,
            State::Terminated,
        ] {
            for (name, call) in [
                ("fmi3EnterInitializationMode", Call::EnterInitializationMode),
                ("fmi3ExitInitializationMode", Call::ExitInitializationMode),
                ("fmi3Terminate", Call::Terminate),
                ("fmi3DoStep", Call::DoStep),
                ("fmi3GetFloat64", Call::GetValues),
            ] {
                let i = in_state3(&fmu, state);
                let b = &fmu.binding;
                let (mut e, mut t, mut r, mut l) = (0u8, 0u8, 0u8, 0.0);
                let vr = [0u32];
                let mut value = [0.0];
                // SAFETY: a live instance; pointers to locals.
                let raw = unsafe {
                    match call {
                        Call::EnterInitializationMode => {
                            b.fmi3EnterInitializationMode(i.raw, false, 0.0, 0.0, false, 0.0)
                        }
                        Call::ExitInitializationMode => b.fmi3ExitInitializationMode(i.raw),
                        Call::Terminate => b.fmi3Terminate(i.raw),
                        Call::DoStep => b.fmi3DoStep(
                            i.raw,
                            0.0,
                            H,
                            false,
                            (&raw mut e).cast(),
                            (&raw mut t).cast(),
                            (&raw mut r).cast(),
                            &mut l,
                        ),
                        _ => b.fmi3GetFloat64(i.raw, vr.as_ptr(), 1, value.as_mut_ptr(), 1),
                    }
                };
                let lines = i.sink.take();
                if allowed(Interface::Fmi3CoSimulation, call, state) {
                    assert!(
                        !lines
                            .iter()
                            .any(|l| l.text().contains("not allowed in state")),
                        "{} {name} in {state:?}: {lines:?}",
                        fmu.id()
                    );
                } else {
                    assert_refused(
                        &format!("{} {name} in {state:?}", fmu.id()),
                        status(raw),
                        &lines,
                        &[
                            &format!("{name}: not allowed in state {}", state.name()),
                            "; allowed in: ",
                        ],
                    );
                    refused += 1;
                }
            }
        }
    }
    // Of these 5 calls in these 4 states, FMI 3.0 forbids 13, for each FMU.
    assert_eq!(refused, fmus().len() * 13);
}

/// Row "FMI 3.0 arrays: nValues, types, time, Booleans, NULL outputs".
#[test]
fn fmi3_array_arguments_are_checked() {
    for fmu in fmu3s() {
        let i = in_state3(&fmu, State::StepMode);
        let b = &fmu.binding;
        let array = fmu
            .description
            .variables
            .iter()
            .find(|v| v.type_name == "Float64" && v.count > 1)
            .cloned();
        let mut values = [0.0f64; 16];
        if let Some(array) = array {
            let vr = [array.value_reference];
            let n = array.count - 1;
            // SAFETY: a live instance; 16 values behind the pointer.
            let raw = unsafe { b.fmi3GetFloat64(i.raw, vr.as_ptr(), 1, values.as_mut_ptr(), n) };
            assert_refused(
                &format!("{} nValues", fmu.id()),
                status(raw),
                &i.sink.take(),
                &[&format!(
                    "fmi3GetFloat64: nValues = {n}, but the 1 value references name {} values",
                    array.count
                )],
            );
        }
        let time = [0u32];
        // SAFETY: as above.
        let raw = unsafe { b.fmi3SetFloat64(i.raw, time.as_ptr(), 1, values.as_ptr(), 1) };
        assert_refused(
            &format!("{} time written", fmu.id()),
            status(raw),
            &i.sink.take(),
            &["fmi3SetFloat64: value reference 0 is time, the independent variable"],
        );
        let mut int = [0i32; 4];
        // SAFETY: as above.
        let raw = unsafe { b.fmi3GetInt32(i.raw, time.as_ptr(), 1, int.as_mut_ptr(), 1) };
        assert_refused(
            &format!("{} time as Int32", fmu.id()),
            status(raw),
            &i.sink.take(),
            &["fmi3GetInt32: value reference 0 is time, of type Float64"],
        );
        let unknown = [fmu.fmi2.description.vr_end() + 3];
        // SAFETY: as above.
        let raw = unsafe { b.fmi3GetFloat64(i.raw, unknown.as_ptr(), 1, values.as_mut_ptr(), 1) };
        assert_refused(
            &format!("{} unknown vr", fmu.id()),
            status(raw),
            &i.sink.take(),
            &[&format!(
                "fmi3GetFloat64: value reference {} is unknown",
                unknown[0]
            )],
        );
        if let Some(flag) = fmu
            .description
            .variables
            .iter()
            .find(|v| v.type_name == "Boolean" && v.causality != "output")
        {
            let vr = [flag.value_reference];
            let bytes = vec![2u8; flag.count];
            // SAFETY: `count` bytes, passed as C bools and never read as Rust ones.
            let raw = unsafe {
                b.fmi3SetBoolean(i.raw, vr.as_ptr(), 1, bytes.as_ptr().cast(), flag.count)
            };
            assert_refused(
                &format!("{} Boolean 2", fmu.id()),
                status(raw),
                &i.sink.take(),
                &["fmi3SetBoolean: values[0] = 2 is neither fmi3True (1) nor fmi3False (0)"],
            );
        }
        let (mut e, mut r, mut l) = (0u8, 0u8, 0.0);
        // SAFETY: a live instance; terminateSimulation NULL on purpose.
        let raw = unsafe {
            b.fmi3DoStep(
                i.raw,
                0.0,
                H,
                false,
                (&raw mut e).cast(),
                ptr::null_mut(),
                (&raw mut r).cast(),
                &mut l,
            )
        };
        assert_refused(
            &format!("{} NULL terminateSimulation", fmu.id()),
            status(raw),
            &i.sink.take(),
            &["fmi3DoStep: terminateSimulation is NULL; pass a pointer the FMU can write to"],
        );
    }
}

/// Row "FMI 3.0 instantiation: the FMI 2.0 GUID as token, Model Exchange of a CS-only FMU".
#[test]
fn fmi3_wrong_instantiations_are_refused() {
    for fmu in fmu3s() {
        let (i, sink) = instantiate3(&fmu, &fmu.fmi2.description.guid);
        assert!(i.is_none(), "{}: the FMI 2.0 GUID was accepted", fmu.id());
        assert!(has_error(
            &sink.take(),
            &[
                "fmi3InstantiateCoSimulation: instantiationToken",
                "does not match this binary's"
            ]
        ));
        if fmu.description.model_exchange {
            continue;
        }
        let token = CString::new(fmu.description.instantiation_token.as_str()).expect("no NUL");
        let sink = LogSink::new();
        // SAFETY: live strings and sink for the call.
        let raw = unsafe {
            fmu.binding.fmi3InstantiateModelExchange(
                c"me".as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                false,
                sink.environment(),
                Some(log_message),
            )
        };
        assert!(
            raw.is_null(),
            "{}: a CS-only FMU instantiated Model Exchange",
            fmu.id()
        );
        assert!(has_error(
            &sink.take(),
            &[
                "fmi3InstantiateModelExchange: ",
                "Co-Simulation FMU only, not Model Exchange"
            ]
        ));
    }
}

/// Row "FMI 2.0 instances and serialized states handed to FMI 3.0 functions".
#[test]
fn fmi2_instances_and_states_are_refused_by_fmi3_functions() {
    for fmu in fmu3s() {
        let mut theirs = ready(&fmu.fmi2, "fmi2-side");
        let (_, state) = theirs.get_state(ptr::null_mut());
        let bytes = theirs.serialize(state).expect("serializes");
        let _ = theirs.log();
        // SAFETY: a live FMI 2.0 instance of the same binary: refused by its header.
        let raw = unsafe { fmu.binding.fmi3Terminate(theirs.raw()) };
        assert_refused(
            &format!("{} FMI 2.0 instance", fmu.id()),
            status(raw),
            &theirs.log(),
            &[
                "fmi3Terminate: this component was instantiated from another FMU",
                "or through the other FMI version's functions",
            ],
        );
        let i = in_state3(&fmu, State::StepMode);
        let mut handle: *mut c_void = ptr::null_mut();
        // SAFETY: a live instance; `bytes.len()` bytes and a pointer to a local handle.
        let raw = unsafe {
            fmu.binding
                .fmi3DeserializeFMUState(i.raw, bytes.as_ptr(), bytes.len(), &mut handle)
        };
        assert_eq!(
            status(raw),
            Status::Error,
            "{}: FMI 2.0 bytes accepted",
            fmu.id()
        );
        assert!(has_error(&i.sink.take(), &["fmi3DeserializeFMUState: "]));
    }
}

/// An FMI 2.0 Model Exchange instance of the plant in `state`, with its sink.
fn model_exchange_in(state: State) -> (Component, Box<LogSink>) {
    let fmu = plant();
    let sink = LogSink::new();
    let callbacks = sink.callbacks(false);
    let guid = CString::new(fmu.description.guid.as_str()).expect("no NUL");
    let f = &fmu.library.f;
    let me = fmu.library.me.expect("ME functions");
    // SAFETY: live strings and callback table; the caller frees the instance before the sink.
    let c = unsafe {
        (f.instantiate)(
            c"misuse-me".as_ptr(),
            FMI2_MODEL_EXCHANGE,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    assert!(!c.is_null(), "{:?}", sink.take());
    // SAFETY: a live instance; plain arguments.
    unsafe {
        if state != State::Instantiated {
            assert_eq!(
                (f.setup_experiment)(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
                0
            );
            assert_eq!((f.enter_initialization_mode)(c), 0);
        }
        if matches!(
            state,
            State::EventMode | State::ContinuousTimeMode | State::Terminated
        ) {
            assert_eq!((f.exit_initialization_mode)(c), 0);
        }
        if state == State::ContinuousTimeMode {
            assert_eq!((me.enter_continuous_time_mode)(c), 0);
        }
        if state == State::Terminated {
            assert_eq!((f.terminate)(c), 0);
        }
    }
    sink.take();
    (c, sink)
}

/// Row "FMI 2.0 ME: every Model Exchange call in every wrong state" (the plant): refused
/// with "<function>: not allowed in state <state>"; allowed ones are not refused for it.
#[test]
fn model_exchange_calls_in_wrong_states_are_refused() {
    let fmu = plant();
    let nx = fmu.description.states.len();
    let me = fmu.library.me.expect("ME functions");
    let mut refused = 0;
    for state in [
        State::Instantiated,
        State::InitializationMode,
        State::EventMode,
        State::ContinuousTimeMode,
        State::Terminated,
    ] {
        for (name, call) in [
            ("fmi2EnterEventMode", Call::EnterEventMode),
            ("fmi2NewDiscreteStates", Call::UpdateDiscreteStates),
            ("fmi2EnterContinuousTimeMode", Call::EnterContinuousTimeMode),
            ("fmi2CompletedIntegratorStep", Call::CompletedIntegratorStep),
            ("fmi2SetTime", Call::SetTime),
            ("fmi2SetContinuousStates", Call::SetContinuousStates),
            ("fmi2GetDerivatives", Call::GetOdeVector),
            ("fmi2GetNominalsOfContinuousStates", Call::GetNominals),
            ("fmi2DoStep", Call::DoStep),
        ] {
            let (c, sink) = model_exchange_in(state);
            let mut x = vec![0.0; nx];
            let mut info = EventInfo::default();
            let (mut a, mut b) = (0, 0);
            // The states as read where they can be (a zero quaternion is no attitude).
            // SAFETY: a live instance; `nx` values behind the pointer.
            unsafe { (me.get_continuous_states)(c, x.as_mut_ptr(), nx) };
            sink.take();
            // SAFETY: a live instance; arguments of the lengths passed.
            let raw = unsafe {
                match call {
                    Call::EnterEventMode => (me.enter_event_mode)(c),
                    Call::UpdateDiscreteStates => (me.new_discrete_states)(c, &mut info),
                    Call::EnterContinuousTimeMode => (me.enter_continuous_time_mode)(c),
                    Call::CompletedIntegratorStep => {
                        (me.completed_integrator_step)(c, FMI2_TRUE, &mut a, &mut b)
                    }
                    Call::SetTime => (me.set_time)(c, 0.0),
                    Call::SetContinuousStates if state == State::Instantiated => {
                        (me.set_continuous_states)(c, x.as_ptr(), nx)
                    }
                    Call::SetContinuousStates => (me.set_continuous_states)(c, x.as_ptr(), nx),
                    Call::GetOdeVector => (me.get_derivatives)(c, x.as_mut_ptr(), nx),
                    Call::GetNominals => {
                        (me.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), nx)
                    }
                    _ => (fmu.library.f.do_step)(c, 0.0, H, FMI2_TRUE),
                }
            };
            let lines = sink.take();
            if allowed(Interface::Fmi2ModelExchange, call, state) {
                assert!(
                    !lines
                        .iter()
                        .any(|l| l.text().contains("not allowed in state")),
                    "{name} in {state:?}: {lines:?}"
                );
            } else {
                assert_refused(
                    &format!("{name} in {state:?}"),
                    Status::from_raw(raw).expect("a status"),
                    &lines,
                    &[
                        &format!("{name}: not allowed in state {}", state.name()),
                        "; allowed in: ",
                    ],
                );
                refused += 1;
            }
            // SAFETY: the live instance, freed once, before its sink.
            unsafe { (fmu.library.f.free_instance)(c) };
        }
    }
    // Of these 9 calls in these 5 states, FMI 2.0 ME forbids 29.
    assert_eq!(refused, 29);
}

/// Row "FMI 2.0 ME: wrong lengths, NULLs, non-finite time and states" (the plant).
#[test]
fn model_exchange_arguments_are_checked() {
    let fmu = plant();
    let nx = fmu.description.states.len();
    let me = fmu.library.me.expect("ME functions");
    let (c, sink) = model_exchange_in(State::ContinuousTimeMode);
    let mut x = vec![0.0; nx + 1];
    // SAFETY: a live instance; `nx + 1` values behind the pointer, NULLs on purpose.
    unsafe {
        assert_refused(
            "nx - 1",
            Status::from_raw((me.set_continuous_states)(c, x.as_ptr(), nx - 1)).expect("a status"),
            &sink.take(),
            &[&format!(
                "fmi2SetContinuousStates: nx = {}, but QuadrotorTool has {nx}",
                nx - 1
            )],
        );
        assert_refused(
            "derivatives NULL",
            Status::from_raw((me.get_derivatives)(c, ptr::null_mut(), nx)).expect("a status"),
            &sink.take(),
            &[&format!(
                "fmi2GetDerivatives: derivatives is NULL but its length is {nx}"
            )],
        );
        assert_refused(
            "ni + 1",
            Status::from_raw((me.get_event_indicators)(c, x.as_mut_ptr(), 2)).expect("a status"),
            &sink.take(),
            &["fmi2GetEventIndicators: ni = 2, but QuadrotorTool has 1"],
        );
        assert_refused(
            "time NaN",
            Status::from_raw((me.set_time)(c, f64::NAN)).expect("a status"),
            &sink.take(),
            &["fmi2SetTime: time = NaN must be a finite number"],
        );
        (me.get_continuous_states)(c, x.as_mut_ptr(), nx);
        x[0] = f64::INFINITY;
        assert_refused(
            "x[0] inf",
            Status::from_raw((me.set_continuous_states)(c, x.as_ptr(), nx)).expect("a status"),
            &sink.take(),
            &[
                "fmi2SetContinuousStates: x[0] = ",
                "must be a finite number",
            ],
        );
        assert_refused(
            "flags NULL",
            Status::from_raw((me.completed_integrator_step)(
                c,
                FMI2_TRUE,
                ptr::null_mut(),
                ptr::null_mut(),
            ))
            .expect("a status"),
            &sink.take(),
            &["fmi2CompletedIntegratorStep: enterEventMode or terminateSimulation is NULL"],
        );
        (fmu.library.f.free_instance)(c);
    }
}

/// Row "FMI 2.0 ME on Co-Simulation": fmi2ModelExchange refused by every FMU without
/// `<ModelExchange>`, and every ME function refused on a Co-Simulation instance.
#[test]
fn model_exchange_is_refused_on_co_simulation() {
    for fmu in fmus() {
        let me = fmu.library.me.expect("ME functions");
        if !fmu.description.model_exchange {
            let sink = LogSink::new();
            let callbacks = sink.callbacks(false);
            let guid = CString::new(fmu.description.guid.as_str()).expect("no NUL");
            // SAFETY: live strings and callback table.
            let c = unsafe {
                (fmu.library.f.instantiate)(
                    c"me".as_ptr(),
                    FMI2_MODEL_EXCHANGE,
                    guid.as_ptr(),
                    ptr::null(),
                    &callbacks,
                    FMI2_FALSE,
                    FMI2_FALSE,
                )
            };
            assert!(c.is_null());
            assert!(has_error(
                &sink.take(),
                &[
                    "fmi2Instantiate: ",
                    "is a Co-Simulation FMU only; Model Exchange (fmi2ModelExchange) was requested"
                ]
            ));
        }
        let i = ready(fmu, "cs");
        let c = i.raw();
        let mut x = [0.0f64; 64];
        let mut info = EventInfo::default();
        let (mut a, mut b) = (0, 0);
        // SAFETY: a live CS instance; 64 values behind the pointers.
        let calls: [(&str, RawStatus); 10] = unsafe {
            [
                ("fmi2EnterEventMode", (me.enter_event_mode)(c)),
                (
                    "fmi2NewDiscreteStates",
                    (me.new_discrete_states)(c, &mut info),
                ),
                (
                    "fmi2EnterContinuousTimeMode",
                    (me.enter_continuous_time_mode)(c),
                ),
                (
                    "fmi2CompletedIntegratorStep",
                    (me.completed_integrator_step)(c, FMI2_TRUE, &mut a, &mut b),
                ),
                ("fmi2SetTime", (me.set_time)(c, 0.0)),
                (
                    "fmi2SetContinuousStates",
                    (me.set_continuous_states)(c, x.as_ptr(), 1),
                ),
                (
                    "fmi2GetEventIndicators",
                    (me.get_event_indicators)(c, x.as_mut_ptr(), 1),
                ),
                (
                    "fmi2GetContinuousStates",
                    (me.get_continuous_states)(c, x.as_mut_ptr(), 1),
                ),
                (
                    "fmi2GetDerivatives",
                    (me.get_derivatives)(c, x.as_mut_ptr(), 1),
                ),
                (
                    "fmi2GetNominalsOfContinuousStates",
                    (me.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), 1),
                ),
            ]
        };
        let lines = i.log();
        for (name, raw) in calls {
            assert_eq!(
                Status::from_raw(raw),
                Some(Status::Error),
                "{} {name}",
                fmu.id
            );
            assert!(
                has_error(
                    &lines,
                    &[&format!(
                        "{name}: a Model Exchange function, but this instance was instantiated as fmi2CoSimulation"
                    )]
                ),
                "{} {name}: {lines:?}",
                fmu.id
            );
        }
    }
}
