//! The export layer on a small model, through its FMI 2.0 functions called in process: the
//! variable table, the modelDescription writer, the state machine, value access and saved
//! states. (The FMI 3.0 front end is tested in `fmi3.rs`.)
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use std::ffi::CString;
use std::ptr::{null, null_mut};
use std::sync::LazyLock;

use fmu_export::Model;
use fmu_export::core::fmu_state::{self as state, Snapshot};
use fmu_export::core::machine::Phase;
use fmu_export::fmi2::ffi::{Component, FMI2_CO_SIMULATION, FmuStateHandle, Status};
use fmu_export::fmi2::{self, Fmu, WORDS};

pub mod common; // shared by the test binaries, each using part of it

pub mod decay; // likewise
use decay::Decay;
use decay::fmi2::{MODE, P, STOPPED, U, X as X1, Y};

static FMU: LazyLock<Fmu<Decay>> = LazyLock::new(Fmu::new);

/// An FMI 2.0 instance of `Decay` made by `fmi2Instantiate`, its calls those of the C
/// API with slices for arrays.
struct Instance {
    c: Component,
    _lines: Box<common::Lines>,
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the live instance, not used afterwards.
        unsafe { fmi2::free_instance(&FMU, self.c) }
    }
}

impl Instance {
    fn phase(&self) -> Phase {
        self.core().phase()
    }

    fn time(&self) -> f64 {
        self.core().time()
    }

    fn core(&self) -> &fmu_export::core::instance::Instance<Decay> {
        // SAFETY: `c` is a live instance of this FMU and front end.
        unsafe { fmu_export::core::boundary::instance((&WORDS, &FMU.identity), self.c, "test") }
            .expect("a live instance")
    }

    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        let (defined, stop) = (i32::from(stop_time.is_some()), stop_time.unwrap_or(0.0));
        // SAFETY: a live instance.
        unsafe { fmi2::setup_experiment(&FMU, self.c, 0, 0.0, start_time, defined, stop) }
    }

    fn enter_initialization_mode(&mut self) -> Status {
        // SAFETY: a live instance.
        unsafe { fmi2::enter_initialization_mode(&FMU, self.c) }
    }

    fn exit_initialization_mode(&mut self) -> Status {
        // SAFETY: a live instance.
        unsafe { fmi2::exit_initialization_mode(&FMU, self.c) }
    }

    fn terminate(&mut self) -> Status {
        // SAFETY: a live instance.
        unsafe { fmi2::terminate(&FMU, self.c) }
    }

    fn reset(&mut self) -> Status {
        // SAFETY: a live instance.
        unsafe { fmi2::reset(&FMU, self.c) }
    }

    fn cancel_step(&mut self) -> Status {
        // SAFETY: a live instance.
        unsafe { fmi2::cancel_step(&FMU, self.c) }
    }

    fn do_step(&mut self, t: f64, h: f64) -> Status {
        // SAFETY: a live instance.
        unsafe { fmi2::do_step(&FMU, self.c, t, h, 1) }
    }

    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: a live instance and arrays of the length passed.
        unsafe { fmi2::get_real(&FMU, self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }

    fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Status {
        // SAFETY: a live instance and arrays of the length passed.
        unsafe { fmi2::get_integer(&FMU, self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }

    fn get_boolean(&mut self, vr: &[u32], values: &mut [i32]) -> Status {
        // SAFETY: a live instance and arrays of the length passed.
        unsafe { fmi2::get_boolean(&FMU, self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }

    fn get_string(&mut self, vr: &[u32]) -> Status {
        let mut values = vec![null(); vr.len()];
        // SAFETY: a live instance and arrays of the length passed.
        unsafe { fmi2::get_string(&FMU, self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }

    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Status {
        // SAFETY: a live instance and arrays of the length passed.
        unsafe { fmi2::set_real(&FMU, self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Status {
        // SAFETY: a live instance and arrays of the length passed.
        unsafe { fmi2::set_integer(&FMU, self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    fn set_boolean(&mut self, vr: &[u32], values: &[i32]) -> Status {
        // SAFETY: a live instance and arrays of the length passed.
        unsafe { fmi2::set_boolean(&FMU, self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    fn real_status(&mut self, kind: i32) -> (Status, f64) {
        let mut value = f64::NAN;
        // SAFETY: a live instance and a writable value.
        let status = unsafe { fmi2::get_real_status(&FMU, self.c, kind, &mut value) };
        (status, value)
    }

    fn boolean_status(&mut self, kind: i32) -> (Status, i32) {
        let mut value = -1;
        // SAFETY: a live instance and a writable value.
        let status = unsafe { fmi2::get_boolean_status(&FMU, self.c, kind, &mut value) };
        (status, value)
    }

    fn status(&mut self, kind: i32) -> Status {
        let mut value = Status::Fatal;
        // SAFETY: a live instance and a writable value.
        unsafe { fmi2::get_status(&FMU, self.c, kind, &mut value) }
    }

    fn get_fmu_state(&mut self, existing: FmuStateHandle) -> Result<FmuStateHandle, Status> {
        let mut state = existing;
        // SAFETY: a live instance and a writable handle.
        match unsafe { fmi2::get_fmu_state(&FMU, self.c, &mut state) } {
            Status::Ok => Ok(state),
            refused => Err(refused),
        }
    }

    fn set_fmu_state(&mut self, state: FmuStateHandle) -> Status {
        // SAFETY: a live instance; the handle is only compared.
        unsafe { fmi2::set_fmu_state(&FMU, self.c, state) }
    }

    fn free_fmu_state(&mut self, state: FmuStateHandle) -> Status {
        let mut state = state;
        // SAFETY: a live instance and a writable handle.
        unsafe { fmi2::free_fmu_state(&FMU, self.c, &mut state) }
    }

    fn serialized_fmu_state_size(&mut self, state: FmuStateHandle) -> Result<usize, Status> {
        let mut size = 0;
        // SAFETY: a live instance and a writable size.
        match unsafe { fmi2::serialized_fmu_state_size(&FMU, self.c, state, &mut size) } {
            Status::Ok => Ok(size),
            refused => Err(refused),
        }
    }

    fn serialize_fmu_state(
        &mut self,
        state: FmuStateHandle,
        capacity: usize,
    ) -> Result<Vec<u8>, Status> {
        let mut bytes = vec![0u8; capacity];
        let buffer = bytes.as_mut_ptr().cast();
        // SAFETY: a live instance and `capacity` writable bytes.
        match unsafe { fmi2::serialize_fmu_state(&FMU, self.c, state, buffer, capacity) } {
            Status::Ok => Ok(bytes),
            refused => Err(refused),
        }
    }

    fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuStateHandle, Status> {
        let mut state = null_mut();
        let (pointer, size) = (bytes.as_ptr().cast(), bytes.len());
        // SAFETY: a live instance, `size` bytes and a writable handle.
        match unsafe { fmi2::deserialize_fmu_state(&FMU, self.c, pointer, size, &mut state) } {
            Status::Ok => Ok(state),
            refused => Err(refused),
        }
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let names: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let pointers: Vec<_> = names.iter().map(|c| c.as_ptr()).collect();
        let on = i32::from(on);
        // SAFETY: a live instance and `pointers.len()` strings.
        unsafe { fmi2::set_debug_logging(&FMU, self.c, on, pointers.len(), pointers.as_ptr()) }
    }
}

/// An instance whose log lines go to `lines`.
fn logging_to(lines: Box<common::Lines>) -> (Instance, *const common::Lines) {
    let callbacks = common::callbacks(&lines);
    let guid = CString::new(FMU.identity.token.clone()).unwrap();
    // SAFETY: valid strings; the callbacks' lines live as long as the instance.
    let c = unsafe {
        fmi2::instantiate(
            &FMU,
            c"decay".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    let recorded: *const common::Lines = &*lines;
    (Instance { c, _lines: lines }, recorded)
}

fn instance() -> Instance {
    logging_to(Box::default()).0
}

/// An instance and the lines it logs.
fn logged() -> (Instance, &'static common::Lines) {
    let (instance, lines) = logging_to(Box::default());
    // SAFETY: the lines live in the instance's box, as long as the instance; the tests
    // read them only while it is alive.
    (instance, unsafe { &*lines })
}

fn initialized() -> Instance {
    let mut i = instance();
    assert_eq!(i.setup_experiment(0.0, Some(1.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}

fn real(i: &mut Instance, vr: u32) -> f64 {
    let mut value = [f64::NAN];
    assert_eq!(i.get_real(&[vr], &mut value), Status::Ok);
    value[0]
}

#[test]
fn structured_names_and_value_references_follow_the_declaration_order() {
    let names: Vec<&str> = FMU
        .table
        .variables()
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(names, ["p", "mode", "u", "x[1]", "x[2]", "y", "stopped"]);
    assert_eq!(FMU.table.value_reference("x[2]"), Some(4));
}

#[test]
fn model_description_declares_starts_units_structure_and_escapes_text() {
    let xml = &FMU.description.xml;
    assert!(
        xml.contains(r#"description="First-order decay &amp; &quot;test&quot; &lt;model&gt;""#)
    );
    assert!(xml.contains(r#"name="x[2]" valueReference="4""#));
    assert!(
        xml.contains(r#"<Real unit="m" start="-2"/>"#),
        "exact-start outputs carry their start"
    );
    assert!(xml.contains(r#"<Unit name="1/s">"#) && xml.contains(r#"<BaseUnit s="-1"/>"#));
    // y depends on u (index 3); stopped on no input; x has no dependencies on inputs.
    assert!(xml.contains(r#"<Unknown index="6" dependencies="3" dependenciesKind="dependent"/>"#));
    assert!(xml.contains(r#"<Unknown index="7" dependencies=""/>"#));
    assert!(xml.contains(r#"<Unknown index="4" dependencies=""/>"#));
    let initial_unknowns = xml
        .split("<InitialUnknowns>")
        .nth(1)
        .expect("initial unknowns");
    assert!(
        initial_unknowns.contains(r#"index="6""#) && !initial_unknowns.contains(r#"index="4""#)
    );
    assert!(xml.contains(&format!(r#"guid="{}""#, FMU.identity.token)));
}

#[test]
fn the_guid_is_a_fingerprint_of_the_interface() {
    use fmu_export::core::description::{Release, fingerprint, fingerprinted_text, with_release};
    let description = &FMU.description;
    let fingerprinted = fingerprinted_text(&description.xml, &description.guid);
    assert_eq!(fingerprint(&fingerprinted), description.guid);
    let release = Release {
        version: "9.9.9",
        copyright: "someone",
        license: "MIT",
    };
    let released = with_release(&description.xml, &release);
    assert!(
        released.contains("\n  version=\"9.9.9\"\n  copyright=\"someone\"\n  license=\"MIT\"\n")
    );
    assert_eq!(
        fingerprinted_text(&released, &description.guid),
        fingerprinted,
        "the release attributes are not part of the interface"
    );
    assert_eq!(
        Fmu::<Decay>::new().description.guid,
        description.guid,
        "deterministic"
    );
    let edited = fingerprinted.replacen("decay rate", "decay rate.", 1);
    assert_ne!(
        fingerprint(&edited),
        description.guid,
        "a changed description gives a new GUID"
    );
    assert_eq!(description.guid.len(), 38);
}

#[test]
fn calls_in_the_wrong_state_are_refused_and_change_nothing() {
    let mut i = instance();
    assert_eq!(i.do_step(0.0, 0.1), Status::Error);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert_eq!(i.get_real(&[Y], &mut [0.0]), Status::Error);
    assert_eq!(i.terminate(), Status::Error);
    assert_eq!(i.phase(), Phase::Instantiated);
    let mut i = initialized();
    assert_eq!(i.setup_experiment(0.0, None), Status::Error);
    assert_eq!(i.enter_initialization_mode(), Status::Error);
    assert_eq!(i.cancel_step(), Status::Error);
    assert_eq!(i.phase(), Phase::StepComplete);
}

#[test]
fn values_are_checked_before_anything_is_written() {
    let mut i = instance();
    assert_eq!(
        i.set_real(&[X1, U], &[3.0, 1.0]),
        Status::Ok,
        "exact-start outputs may be set before initialization"
    );
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(
        real(&mut i, Y),
        7.0,
        "direct feedthrough: y reflects u and x when read"
    );
    assert_eq!(
        i.set_real(&[U, 99], &[5.0, 0.0]),
        Status::Error,
        "unknown vr"
    );
    assert_eq!(i.set_real(&[U, P], &[f64::NAN, 1.0]), Status::Error, "NaN");
    assert_eq!(i.set_real(&[U], &[f64::INFINITY]), Status::Error, "Inf");
    assert_eq!(i.set_real(&[Y], &[1.0]), Status::Error, "calculated output");
    assert_eq!(i.set_real(&[MODE], &[1.0]), Status::Error, "wrong type");
    assert_eq!(i.set_integer(&[U], &[1]), Status::Error, "wrong type");
    assert_eq!(
        real(&mut i, U),
        1.0,
        "refused calls leave the values as they were"
    );
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(
        i.set_real(&[P], &[1.0]),
        Status::Error,
        "fixed parameter after initialization"
    );
    assert_eq!(
        i.set_integer(&[MODE], &[2]),
        Status::Error,
        "fixed parameter after initialization"
    );
    assert_eq!(
        i.set_real(&[X1], &[1.0]),
        Status::Error,
        "output after initialization"
    );
    assert_eq!(i.set_real(&[U], &[2.0]), Status::Ok);
    assert_eq!(real(&mut i, Y), 8.0);
    assert_eq!(i.get_integer(&[Y], &mut [0]), Status::Error);
    assert_eq!(i.get_string(&[Y]), Status::Error);
}

#[test]
fn a_refused_initialization_stays_in_initialization_mode_and_can_be_fixed() {
    let mut i = instance();
    assert_eq!(i.set_real(&[P], &[-1.0]), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert_eq!(i.phase(), Phase::InitializationMode);
    assert_eq!(i.set_real(&[P], &[0.0]), Status::Ok);
    assert_eq!(
        i.exit_initialization_mode(),
        Status::Warning,
        "warnings come back as fmi2Warning"
    );
}

#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
#[test]
fn after_a_refused_initialization_only_the_computed_variables_are_refused() {
    let (mut i, lines) = logged();
    assert_eq!(i.set_real(&[P, U], &[-1.0, 0.5]), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert_eq!(i.phase(), Phase::InitializationMode);

    // A parameter, an input and a state read back, in one call and alone.
    let mut values = [f64::NAN; 3];
    assert_eq!(i.get_real(&[P, U, X1], &mut values), Status::Ok);
    assert_eq!(values, [-1.0, 0.5, 1.0]);
    assert_eq!(real(&mut i, P), -1.0);
    let mut mode = [0];
    assert_eq!(i.get_integer(&[MODE], &mut mode), Status::Ok);
    assert_eq!(mode, [1]);

    // The computed output is refused and named; the others in the call are still read.
    let mut mixed = [f64::NAN; 3];
    assert_eq!(i.get_real(&[P, Y, U], &mut mixed), Status::Error);
    assert_eq!([mixed[0], mixed[2]], [-1.0, 0.5]);
    assert!(mixed[1].is_nan(), "y is not written");
    let (status, category, message) = common::last(lines);
    assert_eq!(
        (status, category.as_str()),
        (Status::Error, "logStatusError")
    );
    assert_eq!(
        message,
        "fmi2GetReal: cannot compute the outputs: p = -1 must be >= 0. Not read: y; \
         parameters, states and inputs are read back"
    );
    assert_eq!(i.get_boolean(&[STOPPED], &mut [0]), Status::Error);
    assert!(common::last(lines).2.contains("Not read: stopped;"));

    // Corrected, the outputs are computed again.
    assert_eq!(i.set_real(&[P], &[0.5]), Status::Ok);
    assert_eq!(real(&mut i, Y), 2.5);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(real(&mut i, Y), 2.5);
}

/// The read path refuses in a fixed order whatever the order of the value references: a
/// value reference of the wrong type or unknown first, before any calculation failure.
#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
#[test]
fn a_read_refuses_a_bad_value_reference_before_a_failed_calculation() {
    let (mut i, lines) = logged();
    assert_eq!(i.set_real(&[P], &[-1.0]), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    let mut values = [f64::NAN; 3];
    assert_eq!(i.get_real(&[Y, U, 99], &mut values), Status::Error);
    assert_eq!(
        common::last(lines).2,
        "fmi2GetReal: value reference 99 is unknown: Decay has value references 0 to 6"
    );
    assert_eq!(i.get_real(&[Y, MODE], &mut values[..2]), Status::Error);
    assert_eq!(
        common::last(lines).2,
        "fmi2GetReal: value reference 1 is mode of type Integer, not Real: use fmi2GetInteger/fmi2SetInteger"
    );
    assert_eq!(i.get_real(&[U, Y], &mut values[..2]), Status::Error);
    assert!(common::last(lines).2.contains("Not read: y;"));
    assert_eq!(values[0], 0.0, "the input is read back");
}

/// A computed value that is not a finite number is refused with its name, after a bad
/// value reference anywhere in the call.
#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
#[test]
fn a_read_refuses_a_value_that_is_not_finite_and_names_it() {
    let (mut i, lines) = logged();
    // y = 2 x[1] + u overflows.
    assert_eq!(i.set_real(&[X1, U], &[1e308, 1.0]), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    let mut values = [f64::NAN; 3];
    assert_eq!(i.get_real(&[U, Y, 99], &mut values), Status::Error);
    assert!(
        common::last(lines)
            .2
            .contains("value reference 99 is unknown")
    );
    assert_eq!(i.get_real(&[U, Y], &mut values[..2]), Status::Error);
    assert_eq!(
        common::last(lines).2,
        "fmi2GetReal: y evaluated to inf; check the parameters and inputs that it depends on"
    );
    assert_eq!(i.set_real(&[X1], &[1.0]), Status::Ok);
    assert_eq!(real(&mut i, Y), 3.0, "finite again: read");
}

#[test]
fn steps_end_exactly_at_the_communication_point_plus_h() {
    let mut i = initialized();
    assert_eq!(i.do_step(0.0, 0.0), Status::Error);
    assert_eq!(i.do_step(0.0, -0.1), Status::Error);
    assert_eq!(i.do_step(0.0, f64::NAN), Status::Error);
    assert_eq!(
        i.do_step(0.05, 0.1),
        Status::Error,
        "communication point must match"
    );
    assert_eq!(i.do_step(0.0, 0.3), Status::Ok);
    assert_eq!(i.time(), 0.3);
    assert_eq!(i.do_step(0.3, 0.7 + 1e-9), Status::Error, "past stopTime");
    assert_eq!(i.do_step(0.3, 0.7), Status::Ok);
    assert_eq!(i.time(), 0.3 + 0.7);
    assert_eq!(
        real(&mut i, X1),
        (-0.5f64 * 0.3).exp() * (-0.5f64 * 0.7).exp()
    );
}

#[test]
fn a_terminated_step_reports_the_last_good_time_and_allows_rollback() {
    let mut i = initialized();
    let saved = i.get_fmu_state(null_mut()).expect("saved");
    assert_eq!(i.set_real(&[U], &[101.0]), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.2), Status::Discard);
    assert_eq!(i.phase(), Phase::StepFailed);
    assert_eq!(
        i.real_status(2),
        (Status::Ok, 0.1),
        "fmi2LastSuccessfulTime"
    );
    assert_eq!(i.boolean_status(3), (Status::Ok, 1), "fmi2Terminated");
    assert_eq!(i.status(0), Status::Discard, "fmi2DoStepStatus");
    assert_eq!(i.real_status(99).0, Status::Error);
    let mut flag = [0];
    assert_eq!(i.get_boolean(&[STOPPED], &mut flag), Status::Ok);
    assert_eq!(flag[0], 1, "fmi2True");
    assert_eq!(
        i.set_boolean(&[STOPPED], &[1]),
        Status::Error,
        "a calculated output"
    );
    assert_eq!(
        i.do_step(0.1, 0.1),
        Status::Error,
        "no step after a terminating discard"
    );
    assert_eq!(i.set_fmu_state(saved), Status::Ok);
    assert_eq!(i.phase(), Phase::StepComplete);
    assert_eq!(i.boolean_status(3), (Status::Ok, 0), "not terminated");
    assert_eq!(i.do_step(0.0, 0.2), Status::Ok);
    assert_eq!(i.free_fmu_state(saved), Status::Ok);
    assert_eq!(
        i.set_fmu_state(saved),
        Status::Error,
        "a freed state is refused"
    );
}

#[test]
fn saved_states_restore_bit_identically_and_serialize_round_trip() {
    let mut i = initialized();
    i.set_real(&[U], &[0.25]);
    i.do_step(0.0, 0.1);
    let saved = i.get_fmu_state(null_mut()).expect("saved");
    i.do_step(0.1, 0.2);
    let first = real(&mut i, X1);
    assert_eq!(i.set_fmu_state(saved), Status::Ok);
    i.do_step(0.1, 0.2);
    assert_eq!(real(&mut i, X1).to_bits(), first.to_bits());

    let size = i.serialized_fmu_state_size(saved).expect("size");
    assert_eq!(
        i.serialize_fmu_state(saved, size - 1),
        Err(Status::Error),
        "buffer too small"
    );
    let bytes = i.serialize_fmu_state(saved, size).expect("bytes");
    assert_eq!(bytes.len(), size);
    let mut other = instance();
    let restored = other.deserialize_fmu_state(&bytes).expect("deserialized");
    assert_eq!(other.set_fmu_state(restored), Status::Ok);
    other.do_step(0.1, 0.2);
    assert_eq!(real(&mut other, X1).to_bits(), first.to_bits());
    assert_eq!(
        other.set_fmu_state(saved),
        Status::Error,
        "another instance's handle is refused"
    );
}

/// A saved state at t = 0.5 in StepComplete.
fn snapshot_after_initialization(values_dirty: bool, model: Decay) -> Snapshot<Decay> {
    Snapshot {
        phase: Phase::StepComplete,
        time: 0.5,
        start_time: 0.0,
        stop_time: None,
        terminated: false,
        values_dirty,
        model,
    }
}

#[test]
fn serialized_states_refuse_truncation_bit_flips_and_foreign_identity() {
    let snapshot = snapshot_after_initialization(true, Decay::new());
    let guid = &FMU.identity.token;
    let bytes = state::encode(&snapshot, guid);
    let decode = |bytes: &[u8], guid: &str| state::decode::<Decay>(bytes, guid, &WORDS);
    assert!(decode(&bytes, guid).is_ok());
    for length in 0..bytes.len() {
        assert!(
            decode(&bytes[..length], guid).is_err(),
            "truncated to {length}"
        );
    }
    for position in 0..bytes.len() {
        for bit in 0..8 {
            let mut flipped = bytes.clone();
            flipped[position] ^= 1 << bit;
            assert!(
                decode(&flipped, guid).is_err(),
                "bit {bit} of byte {position}"
            );
        }
    }
    let error = decode(&bytes, "{another}").expect_err("other GUID");
    assert!(error.0.contains("GUID"), "{}", error.0);
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(decode(&longer, guid).is_err(), "trailing bytes");
}

#[test]
fn a_restored_state_recomputes_only_what_was_out_of_date_when_saved() {
    // y = 2 x + u = 2 for these values; the snapshot holds y = 5, as a model does whose
    // inputs changed after y was last computed.
    let mut model = Decay::new();
    model.output = 5.0;
    let guid = &FMU.identity.token;
    for (values_dirty, y) in [(true, 2.0), (false, 5.0)] {
        let snapshot = snapshot_after_initialization(values_dirty, model.clone());
        let mut i = instance();
        let handle = i
            .deserialize_fmu_state(&state::encode(&snapshot, guid))
            .expect("deserialized");
        assert_eq!(i.set_fmu_state(handle), Status::Ok);
        assert_eq!(real(&mut i, Y), y, "values_dirty = {values_dirty}");
    }
}

#[test]
fn reset_restores_the_start_values() {
    let mut i = initialized();
    i.set_real(&[U], &[3.0]);
    i.do_step(0.0, 0.5);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.phase(), Phase::Instantiated);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(real(&mut i, X1), 1.0);
    assert_eq!(real(&mut i, U), 0.0);
}

#[test]
fn debug_logging_categories_are_checked() {
    let mut i = instance();
    assert_eq!(
        i.set_debug_logging(true, &["logAll", "logEvents"]),
        Status::Ok
    );
    assert_eq!(i.set_debug_logging(true, &["logEverything"]), Status::Error);
    assert_eq!(i.set_debug_logging(false, &[]), Status::Ok);
}
