//! Rows on values (unknown and wrong-type value references, Booleans, non-finite and
//! out-of-range values, what may be set when), step sizes, communication points and times.

use std::ptr;

use fmu_host::ffi::*;
use fmu_host::fuzz::Phase;
use fmu_host::model_description::{BaseType, Causality, Initial, ScalarVariable, Variability};
use fmu_host::testing::*;
use fmu_host::{Instance, Status};

use super::status;

/// Sets `v`, an Integer or a Real, to `x`.
fn set_number(i: &mut Instance, v: &ScalarVariable, x: f64) -> Status {
    match v.base_type {
        BaseType::Integer => i.set_integer(&[v.value_reference], &[x as i32]),
        _ => i.set_real(&[v.value_reference], &[x]),
    }
}

/// The value of `v`, an Integer or a Real.
fn get_number(i: &mut Instance, v: &ScalarVariable) -> f64 {
    match v.base_type {
        BaseType::Integer => f64::from(i.get_integer(&[v.value_reference]).1[0]),
        _ => i.get_real(&[v.value_reference]).1[0],
    }
}

/// fmi2ExitInitializationMode succeeds: the refusal before it left the instance usable.
#[track_caller]
fn assert_initializes(i: &mut Instance, id: &str) {
    assert_eq!(
        i.exit_initialization_mode(),
        Status::Ok,
        "{id}: {:?}",
        i.log()
    );
}

/// fmi2Get and fmi2Set of `vr` as a Real, an Integer and a Boolean are each refused,
/// logging the function's name and `phrase`.
fn assert_get_and_set_refused(i: &mut Instance, vr: u32, phrase: &str) {
    type Call = fn(&mut Instance, u32) -> Status;
    let calls: [(&str, Call); 6] = [
        ("fmi2GetReal", |i, vr| i.get_real(&[vr]).0),
        ("fmi2SetReal", |i, vr| i.set_real(&[vr], &[1.0])),
        ("fmi2GetInteger", |i, vr| i.get_integer(&[vr]).0),
        ("fmi2SetInteger", |i, vr| i.set_integer(&[vr], &[1])),
        ("fmi2GetBoolean", |i, vr| i.get_boolean(&[vr]).0),
        ("fmi2SetBoolean", |i, vr| i.set_boolean(&[vr], &[true])),
    ];
    for (function, call) in calls {
        let status = call(i, vr);
        assert_refused(
            function,
            status,
            &i.log(),
            &[&format!("{function}: "), phrase],
        );
    }
}

/// fmi2GetString of one value reference into one slot (the wrapper has no String calls:
/// these FMUs have no String variables).
fn get_string(i: &Instance, vr: u32) -> Status {
    let mut out: [FmiString; 1] = [ptr::null()];
    // SAFETY: a live instance, one vr, one output slot.
    status(unsafe { (i.fmu().library.f.get_string)(i.raw(), [vr].as_ptr(), 1, out.as_mut_ptr()) })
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
            assert_get_and_set_refused(&mut i, vr, &phrase);
            assert_refused(
                "fmi2GetString",
                get_string(&i, vr),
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
        assert_refused(
            "fmi2GetString",
            get_string(&i, vr),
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
        assert_eq!(
            set_number(&mut i, v, value),
            Status::Ok,
            "{id}: {:?}",
            i.log()
        );
        assert_refused(
            &format!("{id} {name} = {value}"),
            i.exit_initialization_mode(),
            &i.log(),
            &[
                &format!("fmi2ExitInitializationMode: {phrase}"),
                "The instance stays in InitializationMode",
            ],
        );
        assert_eq!(set_number(&mut i, v, old.parse().unwrap()), Status::Ok);
        assert_initializes(&mut i, id);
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
        let start: f64 = v.start.clone().unwrap().parse().unwrap();
        let refused = set_number(&mut i, v, value);
        let kept = get_number(&mut i, v);
        assert_refused(
            &format!("{id} {name} = {value}"),
            refused,
            &i.log(),
            &[phrase],
        );
        assert_eq!(kept, start, "{id}: {name} keeps its start value");
        assert_initializes(&mut i, id);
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
