//! Support for the integration tests (`tests/*.rs`) and for other crates' tests over the
//! built FMUs: the six FMUs loaded once, instances brought into each FMI state, and
//! assertions on statuses and log lines.

use std::ffi::c_int;
use std::ptr;
use std::sync::{Arc, OnceLock};

use crate::ffi::*;
use crate::fuzz::Phase;
use crate::model_description::ScalarVariable;
use crate::state_bytes;
use crate::{FMU_IDS, Fmu, Instance, LogLine, Status};

/// The communication step of the tests.
pub const H: f64 = 1e-3;

/// The six FMUs, loaded once per test binary (they fail with the build hint if missing).
pub fn fmus() -> &'static [Arc<Fmu>] {
    static FMUS: OnceLock<Vec<Arc<Fmu>>> = OnceLock::new();
    FMUS.get_or_init(Fmu::all)
}

pub fn fmu(id: &str) -> Arc<Fmu> {
    fmus()
        .iter()
        .find(|f| f.id == id)
        .unwrap_or_else(|| panic!("no FMU {id}; the FMUs are {FMU_IDS:?}"))
        .clone()
}

pub fn plant() -> Arc<Fmu> {
    fmu("QuadrotorTool")
}

/// An FMU that is not `fmu`.
pub fn other(fmu: &Fmu) -> Arc<Fmu> {
    let k = FMU_IDS
        .iter()
        .position(|id| *id == fmu.id)
        .expect("one of ours");
    self::fmu(FMU_IDS[(k + 1) % FMU_IDS.len()])
}

/// Whether the call's lines include an fmi2Error line that contains every fragment (an FMI
/// 2.0 line formatted with `"%s"`, or an FMI 3.0 line, which has no format or name).
pub fn has_error(lines: &[LogLine], fragments: &[&str]) -> bool {
    lines.iter().any(|l| {
        l.status == Status::Error as c_int
            && l.category() == "logStatusError"
            && (l.format.as_deref() == Some("%s")
                || (l.format.is_none() && l.instance_name.is_none()))
            && fragments.iter().all(|f| l.text().contains(f))
    })
}

/// Asserts that a call returned fmi2Error and said why, in a line with every fragment.
#[track_caller]
pub fn assert_refused(what: &str, status: Status, lines: &[LogLine], fragments: &[&str]) {
    assert_eq!(status, Status::Error, "{what}: status; log {lines:#?}");
    assert!(
        has_error(lines, fragments),
        "{what}: no error line with {fragments:?}; log {lines:#?}"
    );
}

/// A new instance set up at t = 0 and initialized with its defaults (StepComplete).
pub fn ready(fmu: &Arc<Fmu>, name: &str) -> Instance {
    let mut i = Instance::expect(fmu, name);
    let s = i.initialize(0.0, |_| Status::Ok);
    assert_eq!(s, Status::Ok, "{}: initialization: {:?}", fmu.id, i.log());
    i
}

/// Rewrites the instance's own state to say it is in `phase` (a forged serialized state
/// with a valid checksum) and restores it: the only way into StepFailed for an FMU that
/// cannot fail a step, and into Error without a panic.
pub fn force_phase(instance: &mut Instance, phase: Phase) {
    let (s, state) = instance.get_state(ptr::null_mut());
    assert_eq!(s, Status::Ok);
    let bytes = instance.serialize(state).expect("serialize");
    let forged = state_bytes::with_phase(&bytes, phase as u8);
    let (s, mut forged_state) = instance.deserialize(&forged, ptr::null_mut());
    assert_eq!(s, Status::Ok, "deserialize forged: {:?}", instance.log());
    assert_eq!(instance.set_state(forged_state), Status::Ok);
    let mut state = state;
    assert_eq!(instance.free_state(&mut state), Status::Ok);
    assert_eq!(instance.free_state(&mut forged_state), Status::Ok);
    instance.log();
}

/// A new instance of `fmu` in `phase`, and its time. StepFailed is a real escape for the
/// plant and a forged state for the others; Error is a forged state.
pub fn in_phase(fmu: &Arc<Fmu>, phase: Phase, name: &str) -> (Instance, f64) {
    let mut i = Instance::expect(fmu, name);
    let mut t = 0.0;
    if phase == Phase::Instantiated {
        return (i, t);
    }
    assert_eq!(i.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    if phase == Phase::InitializationMode {
        i.log();
        return (i, t);
    }
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(t, H), Status::Ok);
    t += H;
    match phase {
        Phase::StepComplete => {}
        Phase::Terminated => assert_eq!(i.terminate(), Status::Ok),
        Phase::StepFailed if fmu.id == "QuadrotorTool" => {
            // A large torque: |w| passes max_angular_rate and the step is discarded.
            let tau = fmu.vr("tau[1]");
            assert_eq!(i.set_real(&[tau], &[100.0]), Status::Ok);
            assert_eq!(i.do_step(t, 1.0), Status::Discard, "{:?}", i.log());
            t = i.real_status(FMI2_LAST_SUCCESSFUL_TIME).1;
        }
        Phase::StepFailed | Phase::Error => force_phase(&mut i, phase),
        Phase::Instantiated | Phase::InitializationMode => unreachable!(),
    }
    i.log();
    (i, t)
}

/// A block of host memory that is no instance (all zero: like a retired instance header).
pub fn fake_component(block: &mut [u64; 32]) -> Component {
    block.as_mut_ptr().cast()
}

/// Every FMU's first variable of a kind, by predicate.
pub fn first_var(
    fmu: &Fmu,
    predicate: impl Fn(&ScalarVariable) -> bool,
) -> Option<&ScalarVariable> {
    fmu.description.variables.iter().find(|v| predicate(v))
}

/// Whether the tests run under valgrind (`build-scripts/valgrind.sh` sets
/// `FMI2_HOST_UNDER_VALGRIND=1`), where everything is ~30-50 times slower.
pub fn under_valgrind() -> bool {
    std::env::var_os("FMI2_HOST_UNDER_VALGRIND").is_some_and(|v| v != "0")
}

/// `native` normally, `valgrind` under valgrind.
pub fn scaled(native: usize, valgrind: usize) -> usize {
    if under_valgrind() { valgrind } else { native }
}

/// Runs one of this crate's helper binaries (`env!("CARGO_BIN_EXE_<name>")`) with `args`,
/// asserts that it succeeded and returns its standard output.
pub fn run_helper<S: AsRef<std::ffi::OsStr> + std::fmt::Debug>(binary: &str, args: &[S]) -> String {
    let output = std::process::Command::new(binary)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {binary}: {e}"));
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "{binary} {args:?} failed ({}): {stdout} {}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    stdout
}

/// The value of the word `name=<value>` in a helper binary's output.
pub fn output_field<'a>(stdout: &'a str, name: &str) -> &'a str {
    stdout
        .split_whitespace()
        .find_map(|w| w.strip_prefix(name)?.strip_prefix('='))
        .unwrap_or_else(|| panic!("no {name} in {stdout:?}"))
}
