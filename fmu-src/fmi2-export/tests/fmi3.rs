//! The FMI 3.0 front end on a small model, through its C-side functions (the ones
//! `export_fmi3!` exports under C names): arrays and `nValues`, the state machine under FMI
//! 3.0's names, the escape as `terminateSimulation`, FMU states and the two front ends
//! refusing each other's instances.

use std::ffi::{CStr, c_char, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmi2_export::exports::StaticFmu;
use fmi2_export::fmi3::exports as x;
use fmi2_export::fmi3::ffi::{FMI3_FALSE, FMI3_TRUE, FmuState, Instance, Status};

#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
pub mod common; // shared by the test binaries, each using part of it

const OK: Status = 0;
const WARNING: Status = 1;
const DISCARD: Status = 2;
const ERROR: Status = 3;

pub mod decay; // likewise
use decay::Decay;
use decay::fmi3::{MODE, P, STOPPED, U, X, Y};

static FMU: StaticFmu<Decay> = StaticFmu::new();

type Lines = Mutex<Vec<(Status, String)>>;

unsafe extern "C" fn record(
    environment: *mut c_void,
    status: Status,
    _category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the layer passes a NUL-terminated message and the `Lines` given as environment.
    unsafe {
        let lines = &*(environment as *const Lines);
        lines.lock().unwrap().push((
            status,
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        ));
    }
}

/// An FMI 3.0 instance whose log lines go to `lines`.
fn instantiate(lines: &Lines, token: &str) -> Instance {
    let token = std::ffi::CString::new(token).unwrap();
    // SAFETY: valid strings, no intermediate variables, a live `Lines` as the environment.
    unsafe {
        x::instantiate_co_simulation::<Decay>(
            &FMU,
            c"decay".as_ptr(),
            token.as_ptr(),
            null(),
            FMI3_FALSE,
            FMI3_FALSE,
            FMI3_FALSE,
            FMI3_FALSE,
            null(),
            0,
            lines as *const Lines as *mut c_void,
            Some(record),
            None,
        )
    }
}

fn token() -> String {
    FMU.fmi3.token.clone()
}

fn initialized(lines: &Lines) -> Instance {
    let i = instantiate(lines, &token());
    assert!(!i.is_null());
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(
            x::enter_initialization_mode::<Decay>(&FMU, i, FMI3_FALSE, 0.0, 0.0, FMI3_TRUE, 1.0),
            OK
        );
        assert_eq!(x::exit_initialization_mode::<Decay>(&FMU, i), OK);
    }
    i
}

fn get(i: Instance, vrs: &[u32], n: usize) -> (Status, Vec<f64>) {
    let mut values = vec![f64::NAN; n];
    // SAFETY: `n` writable values.
    let status = unsafe {
        x::get_float64::<Decay>(&FMU, i, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), n)
    };
    (status, values)
}

fn set(i: Instance, vrs: &[u32], values: &[f64], n: usize) -> Status {
    // SAFETY: `values` holds at least `n` values (the tests pass n <= len).
    unsafe { x::set_float64::<Decay>(&FMU, i, vrs.as_ptr(), vrs.len(), values.as_ptr(), n) }
}

fn step(i: Instance, t: f64, h: f64) -> (Status, bool, f64) {
    let (mut event, mut terminate, mut early, mut last) = (9u8, 9u8, 9u8, f64::NAN);
    // SAFETY: four writable outputs.
    let status = unsafe {
        x::do_step::<Decay>(
            &FMU,
            i,
            t,
            h,
            FMI3_TRUE,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
    };
    assert_eq!((event, early), (FMI3_FALSE, FMI3_FALSE));
    (status, terminate == FMI3_TRUE, last)
}

fn free(i: Instance) {
    // SAFETY: a live instance, not used afterwards.
    unsafe { x::free_instance::<Decay>(&FMU, i) }
}

fn logged(lines: &Lines, phrase: &str) -> bool {
    lines
        .lock()
        .unwrap()
        .iter()
        .any(|(_, m)| m.contains(phrase))
}

// FMI 3.0 value references: 0 time, then one per declaration (`decay::fmi3`).
const TIME: u32 = 0;

#[test]
fn each_declaration_is_one_fmi3_variable_and_the_token_fingerprints_the_xml() {
    let names: Vec<(&str, usize)> = FMU.fmi3.arrays.iter().map(|a| (a.name, a.count)).collect();
    assert_eq!(
        names,
        [
            ("p", 1),
            ("mode", 1),
            ("u", 1),
            ("x", 2),
            ("y", 1),
            ("stopped", 1)
        ]
    );
    let xml = &FMU.fmi3.xml;
    assert!(xml.contains("fmiVersion=\"3.0\""));
    assert!(xml.contains(&format!("instantiationToken=\"{}\"", FMU.fmi3.token)));
    assert!(xml.contains("<Float64 name=\"time\" valueReference=\"0\""));
    assert!(xml.contains("<Float64 name=\"x\" valueReference=\"4\" description=\"state\" causality=\"output\" variability=\"continuous\" initial=\"exact\" unit=\"m\" start=\"1 -2\">\n      <Dimension start=\"2\"/>"));
    assert!(xml.contains("<Int32 name=\"mode\" valueReference=\"2\""));
    assert!(xml.contains(
        "<Output valueReference=\"5\" dependencies=\"3\" dependenciesKind=\"dependent\"/>"
    ));
    assert!(xml.contains("<Output valueReference=\"4\" dependencies=\"\"/>"));
    assert!(xml.contains("<InitialUnknown valueReference=\"5\"/>"));
    assert_ne!(
        FMU.fmi3.token, FMU.description.guid,
        "each front end has its own identity"
    );
    let placeholder = fmi2_export::model_description::fingerprinted_text(xml, &FMU.fmi3.token);
    assert_eq!(
        fmi2_export::model_description::fingerprint(&placeholder),
        FMU.fmi3.token
    );
}

#[test]
fn calls_in_the_wrong_state_are_refused_in_fmi3_words() {
    let lines = Lines::default();
    let i = instantiate(&lines, &token());
    assert_eq!(step(i, 0.0, 0.1).0, ERROR);
    assert!(
        logged(&lines, "fmi3DoStep: not allowed in state Instantiated"),
        "{lines:?}"
    );
    assert_eq!(get(i, &[X], 2).0, ERROR, "no reading before initialization");
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(x::exit_initialization_mode::<Decay>(&FMU, i), ERROR);
        assert_eq!(x::terminate::<Decay>(&FMU, i), ERROR);
    }
    assert!(
        lines
            .lock()
            .unwrap()
            .iter()
            .all(|(_, m)| !m.contains("fmi2") && !m.contains("StepComplete")),
        "{lines:?}"
    );
    free(i);
}

#[test]
fn arrays_are_read_and_written_whole_and_n_values_is_checked() {
    let lines = Lines::default();
    let i = initialized(&lines);
    assert_eq!(get(i, &[X, TIME, P], 4), (OK, vec![1.0, -2.0, 0.0, 0.5]));
    assert_eq!(get(i, &[X], 1).0, ERROR);
    assert!(
        logged(
            &lines,
            "nValues = 1, but the 1 value references name 2 values"
        ),
        "{lines:?}"
    );
    assert_eq!(set(i, &[U], &[3.0], 1), OK);
    assert_eq!(
        get(i, &[Y], 1),
        (OK, vec![2.0 * 1.0 + 3.0]),
        "direct feedthrough"
    );
    assert_eq!(set(i, &[U, U], &[1.0, 2.0], 1), ERROR, "nothing is written");
    assert_eq!(get(i, &[U], 1), (OK, vec![3.0]));
    assert_eq!(set(i, &[TIME], &[1.0], 1), ERROR);
    assert!(logged(&lines, "time, the independent variable"));
    assert_eq!(set(i, &[99], &[1.0], 1), ERROR);
    assert!(logged(&lines, "value reference 99 is unknown"));
    assert_eq!(set(i, &[MODE], &[1.0], 1), ERROR);
    assert!(logged(
        &lines,
        "mode of type Int32, not Float64: use fmi3GetInt32/fmi3SetInt32"
    ));
    assert_eq!(set(i, &[U], &[f64::NAN], 1), ERROR);
    assert_eq!(
        set(i, &[P], &[1.0], 1),
        ERROR,
        "a fixed parameter after initialization"
    );
    let (mut mode, mut flag) = ([0i32], [7u8]);
    // SAFETY: one writable value each; a C bool of 2 is refused before it is read as a bool.
    unsafe {
        assert_eq!(
            x::get_int32::<Decay>(&FMU, i, [MODE].as_ptr(), 1, mode.as_mut_ptr(), 1),
            OK
        );
        assert_eq!(
            x::get_boolean::<Decay>(&FMU, i, [STOPPED].as_ptr(), 1, flag.as_mut_ptr(), 1),
            OK
        );
        assert_eq!(
            x::set_boolean::<Decay>(&FMU, i, [STOPPED].as_ptr(), 1, [2u8].as_ptr(), 1),
            ERROR
        );
    }
    assert_eq!((mode, flag), ([1], [FMI3_FALSE]));
    free(i);
}

#[test]
fn refusals_of_the_shared_instance_name_fmi3_value_references() {
    let lines = Lines::default();
    let i = initialized(&lines);
    let (p2, x1_2) = (decay::fmi2::P, decay::fmi2::X);
    assert_ne!(
        (p2, x1_2),
        (P, X),
        "the test needs the two numberings to differ"
    );
    assert_eq!(set(i, &[P], &[1.0], 1), ERROR);
    assert!(
        logged(
            &lines,
            "fmi3SetFloat64: p (value reference 1) is a fixed parameter"
        ),
        "{lines:?}"
    );
    assert_eq!(set(i, &[X], &[f64::NAN, 0.0], 2), ERROR);
    assert!(
        logged(
            &lines,
            "value[0]: x[1] (value reference 4, element 1 of 2) = NaN: values must be finite numbers"
        ),
        "{lines:?}"
    );
    assert_eq!(set(i, &[U, X], &[0.0, 0.5, 0.5], 3), ERROR);
    assert!(
        logged(
            &lines,
            "x[1] (value reference 4, element 1 of 2) is an output"
        ),
        "{lines:?}"
    );
    for fmi2_named in [
        format!("p (value reference {p2})"),
        format!("x[1] (value reference {x1_2})"),
    ] {
        assert!(!logged(&lines, &fmi2_named), "{fmi2_named}: {lines:?}");
    }
    free(i);
}

#[test]
fn the_end_of_the_motion_is_terminate_simulation_with_the_last_good_time() {
    let lines = Lines::default();
    let i = initialized(&lines);
    assert_eq!(step(i, 0.0, 0.1), (OK, false, 0.1));
    let mut saved: FmuState = null_mut();
    // SAFETY: a live instance and a writable handle.
    assert_eq!(
        unsafe { x::get_fmu_state::<Decay>(&FMU, i, &mut saved) },
        OK
    );
    assert_eq!(set(i, &[U], &[101.0], 1), OK);
    assert_eq!(step(i, 0.1, 0.2), (DISCARD, true, 0.1 + 0.1));
    assert!(logged(&lines, "terminateSimulation is true"), "{lines:?}");
    assert_eq!(
        step(i, 0.2, 0.1).0,
        ERROR,
        "no step after terminateSimulation"
    );
    assert!(
        logged(&lines, "not allowed in state StepDiscarded"),
        "{lines:?}"
    );
    // SAFETY: the saved state of this instance.
    assert_eq!(unsafe { x::set_fmu_state::<Decay>(&FMU, i, saved) }, OK);
    assert_eq!(step(i, 0.1, 0.1), (OK, false, 0.2));
    // SAFETY: live instance, then a freed handle.
    unsafe {
        assert_eq!(x::terminate::<Decay>(&FMU, i), OK);
        assert_eq!(x::reset::<Decay>(&FMU, i), OK);
        assert_eq!(x::free_fmu_state::<Decay>(&FMU, i, &mut saved), OK);
    }
    assert!(saved.is_null());
    free(i);
}

#[test]
fn the_instantiation_token_event_mode_and_the_other_front_end_are_checked() {
    let lines = Lines::default();
    assert!(
        instantiate(&lines, &FMU.description.guid).is_null(),
        "the FMI 2.0 GUID is not the token"
    );
    assert!(logged(&lines, "instantiationToken"));
    // An FMI 2.0 instance passed to an FMI 3.0 function is refused, and the reverse.
    let fmi2_lines = common::Lines::default();
    let callbacks = common::callbacks(&fmi2_lines);
    let guid = std::ffi::CString::new(FMU.description.guid.clone()).unwrap();
    // SAFETY: valid arguments; the FMI 2.0 instance is freed by its own front end.
    unsafe {
        let fmi2 = fmi2_export::exports::instantiate::<Decay>(
            &FMU,
            c"two".as_ptr(),
            fmi2_export::ffi::FMI2_CO_SIMULATION,
            guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert!(!fmi2.is_null());
        assert_eq!(x::reset::<Decay>(&FMU, fmi2), ERROR);
        let (status, _, message) = common::last(&fmi2_lines);
        assert_eq!(status, fmi2_export::ffi::Status::Error);
        assert!(
            message.contains("fmi3Reset: this component was instantiated from another FMU"),
            "logged through the instance's own (FMI 2.0) logger: {message}"
        );
        let fmi3 = initialized(&lines);
        assert_eq!(
            fmi2_export::exports::reset::<Decay>(&FMU, fmi3) as i32,
            ERROR
        );
        assert!(
            logged(&lines, "or through the other FMI version's functions"),
            "{lines:?}"
        );
        free(fmi3);
        fmi2_export::exports::free_instance::<Decay>(&FMU, fmi2);
    }
}

#[test]
fn a_warning_at_initialization_is_fmi3_warning() {
    let lines = Lines::default();
    let i = instantiate(&lines, &token());
    assert_eq!(set(i, &[P], &[0.0], 1), OK);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(
            x::enter_initialization_mode::<Decay>(&FMU, i, FMI3_FALSE, 0.0, 0.0, FMI3_FALSE, 0.0),
            OK
        );
        assert_eq!(x::exit_initialization_mode::<Decay>(&FMU, i), WARNING);
    }
    assert!(
        logged(&lines, "fmi3ExitInitializationMode: p = 0: nothing decays"),
        "{lines:?}"
    );
    free(i);
}
