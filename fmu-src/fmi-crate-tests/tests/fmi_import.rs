//! The six `dist/*.fmu`, imported and run by the `fmi` crate (rust-fmi), an importer this
//! project did not write: its unzipping, its modelDescription parser, its C logger
//! (`logger.c`, `vsnprintf`) and its reading of every status.

use std::collections::BTreeMap;
use std::process::Command;
use std::sync::{Mutex, Once};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::{FmiImport, FmiStatus};
use fmu_host::fmu::{BUILD_HINT, FMU_IDS, workspace_root};
use fmu_host::library::{FUNCTION_NAMES, MODEL_EXCHANGE_FUNCTION_NAMES};

/// Every function of `fmi3Functions.h`: the same binary also exports the FMI 3.0 front end
/// (`export_fmi3!`), which FMI 3.0 importers resolve in full.
const FMI3_FUNCTION_NAMES: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

const PLANT: &str = "QuadrotorTool";
const TRACKER: &str = "ToolTipTracker";
const TRAJECTORY: &str = "ToolTipTrajectory";

/// The scenarios' communication step, s (docs/design.md, section 5).
const H: f64 = 1e-3;

// ---------------------------------------------------------------------------------------
// The FMUs' log lines, as the fmi crate delivers them to the `log` facade

struct LogLine {
    instance: String,
    level: log::Level,
    message: String,
}

static LOG_LINES: Mutex<Vec<LogLine>> = Mutex::new(Vec::new());

struct FmuLogCapture;

impl log::Log for FmuLogCapture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        // fmi-sys forwards the FMU logger's calls with module path "logger", the instance
        // name as target and the level mapped from the status (Discard: Trace).
        if record.module_path() == Some("logger") {
            LOG_LINES.lock().unwrap().push(LogLine {
                instance: record.target().to_owned(),
                level: record.level(),
                message: record.args().to_string(),
            });
        }
    }
    fn flush(&self) {}
}

fn capture_fmu_logs() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        log::set_logger(&FmuLogCapture).expect("no other logger in this test binary");
        log::set_max_level(log::LevelFilter::Trace);
    });
}

/// The first line logged by `instance` at `level` that contains every phrase.
fn logged(instance: &str, level: log::Level, phrases: &[&str]) -> String {
    let lines = LOG_LINES.lock().unwrap();
    lines
        .iter()
        .find(|l| {
            l.instance == instance
                && l.level == level
                && phrases.iter().all(|p| l.message.contains(p))
        })
        .map(|l| l.message.clone())
        .unwrap_or_else(|| {
            let of_instance: Vec<_> = lines
                .iter()
                .filter(|l| l.instance == instance)
                .map(|l| format!("{:?}: {}", l.level, l.message))
                .collect();
            panic!(
                "{instance} logged no {level:?} line with {phrases:?}; its lines: {of_instance:#?}"
            )
        })
}

// ---------------------------------------------------------------------------------------
// Importing and running

/// `dist/<id>.fmu` through `fmi::import::from_path`. A missing build fails the test with the
/// command to run, instead of skipping it.
fn import(id: &str) -> Fmi2Import {
    let path = workspace_root().join("dist").join(format!("{id}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: {BUILD_HINT}",
        path.display()
    );
    fmi::import::from_path(&path)
        .unwrap_or_else(|e| panic!("the fmi crate cannot import {}: {e}", path.display()))
}

fn vr(fmu: &Fmi2Import, name: &str) -> u32 {
    fmu.model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| {
            panic!(
                "{} has no variable {name}",
                fmu.model_description().model_name
            )
        })
        .value_reference
}

fn vrs(fmu: &Fmi2Import, names: &[String]) -> Vec<u32> {
    names.iter().map(|n| vr(fmu, n)).collect()
}

/// `name[1]`, `name[2]`, `name[3]`.
fn vector(name: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{name}[{i}]")).collect()
}

/// `name[1,1]` … `name[3,3]`, row-major.
fn matrix(name: &str) -> Vec<String> {
    (1..=3)
        .flat_map(|i| (1..=3).map(move |j| format!("{name}[{i},{j}]")))
        .collect()
}

/// An instance with the FMU's messages of events, warnings, discards and errors logged.
fn instantiate(fmu: &Fmi2Import, name: &str) -> InstanceCS {
    capture_fmu_logs();
    let mut instance = fmu
        .instantiate_cs(name, false, true)
        .unwrap_or_else(|e| panic!("fmi2Instantiate of {name}: {e}"));
    let categories = [
        "logEvents",
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
    ];
    assert!(matches!(
        instance.set_debug_logging(true, &categories),
        Ok(Fmi2Res::OK)
    ));
    instance
}

fn set_reals(instance: &mut InstanceCS, fmu: &Fmi2Import, values: &[(&str, f64)]) {
    let refs: Vec<u32> = values.iter().map(|(n, _)| vr(fmu, n)).collect();
    let reals: Vec<f64> = values.iter().map(|(_, v)| *v).collect();
    assert!(
        matches!(instance.set_real(&refs, &reals), Ok(Fmi2Res::OK)),
        "fmi2SetReal {values:?}"
    );
}

fn get_reals(instance: &mut InstanceCS, refs: &[u32]) -> Vec<f64> {
    let mut values = vec![f64::NAN; refs.len()];
    assert!(
        matches!(instance.get_real(refs, &mut values), Ok(Fmi2Res::OK)),
        "fmi2GetReal"
    );
    values
}

fn get_real(instance: &mut InstanceCS, fmu: &Fmi2Import, name: &str) -> f64 {
    get_reals(instance, &[vr(fmu, name)])[0]
}

fn get_boolean(instance: &mut InstanceCS, fmu: &Fmi2Import, name: &str) -> bool {
    let mut value = [-1];
    assert!(matches!(
        instance.get_boolean(&[vr(fmu, name)], &mut value),
        Ok(Fmi2Res::OK)
    ));
    value[0] != 0
}

/// fmi2SetupExperiment at t = 0, fmi2EnterInitializationMode, fmi2ExitInitializationMode.
fn initialize(instance: &mut InstanceCS) -> Result<Fmi2Res, Fmi2Error> {
    assert!(matches!(
        instance.setup_experiment(None, 0.0, None),
        Ok(Fmi2Res::OK)
    ));
    assert!(matches!(
        Common::enter_initialization_mode(instance),
        Ok(Fmi2Res::OK)
    ));
    Common::exit_initialization_mode(instance)
}

/// Every Real variable of the FMU, by value reference.
fn real_refs(fmu: &Fmi2Import) -> Vec<u32> {
    fmu.model_description()
        .get_model_variables()
        .filter(|v| matches!(v.elem, fmi::fmi2::schema::ScalarVariableElement::Real(_)))
        .map(|v| v.value_reference)
        .collect()
}

#[test]
fn every_fmu_imports_initializes_steps_and_restores_a_saved_state() {
    for id in FMU_IDS {
        let fmu = import(id);
        let description = fmu.model_description();
        assert_eq!(description.fmi_version, "2.0");
        let co_simulation = description
            .co_simulation
            .as_ref()
            .expect("a Co-Simulation FMU");
        assert_eq!(co_simulation.model_identifier, id);
        assert_eq!(co_simulation.can_get_and_set_fmu_state, Some(true), "{id}");
        assert_eq!(co_simulation.can_serialize_fmu_state, Some(true), "{id}");

        let mut instance = instantiate(&fmu, &format!("{id}-run"));
        assert_eq!(instance.get_version(), "2.0");
        assert_eq!(instance.get_types_platform(), "default");
        assert!(
            matches!(initialize(&mut instance), Ok(Fmi2Res::OK)),
            "{id}: initialization"
        );

        let reals = real_refs(&fmu);
        let mut t = 0.0;
        for _ in 0..10 {
            assert!(
                matches!(instance.do_step(t, H, true), Ok(Fmi2Res::OK)),
                "{id}: fmi2DoStep at {t}"
            );
            t += H;
        }
        let at_saved = get_reals(&mut instance, &reals);
        assert!(at_saved.iter().all(|v| v.is_finite()), "{id}: {at_saved:?}");

        // fmi2GetFMUstate, ten steps on, fmi2SetFMUstate: every Real is back, bit for bit;
        // the serialized state deserializes to the same values.
        let saved = instance.get_fmu_state().expect("fmi2GetFMUstate");
        let bytes = instance
            .serialize_fmu_state(&saved)
            .expect("fmi2SerializeFMUstate");
        let saved_time = t;
        for _ in 0..10 {
            assert!(matches!(instance.do_step(t, H, false), Ok(Fmi2Res::OK)));
            t += H;
        }
        assert!(
            matches!(instance.set_fmu_state(&saved).ok(), Ok(Fmi2Res::OK)),
            "fmi2SetFMUstate"
        );
        assert_eq!(
            bit_patterns(&get_reals(&mut instance, &reals)),
            bit_patterns(&at_saved),
            "{id}"
        );
        t = saved_time;
        let restored = instance
            .deserialize_fmu_state(&bytes)
            .expect("fmi2DeSerializeFMUstate");
        for _ in 0..3 {
            assert!(
                matches!(instance.do_step(t, H, false), Ok(Fmi2Res::OK)),
                "{id}: step from {t}"
            );
            t += H;
        }
        assert!(matches!(
            instance.set_fmu_state(&restored).ok(),
            Ok(Fmi2Res::OK)
        ));
        assert_eq!(
            bit_patterns(&get_reals(&mut instance, &reals)),
            bit_patterns(&at_saved),
            "{id}"
        );
        t = saved_time;
        assert!(
            matches!(instance.do_step(t, H, true), Ok(Fmi2Res::OK)),
            "{id}: a step from the restored state"
        );

        assert!(
            matches!(instance.terminate(), Ok(Fmi2Res::OK)),
            "{id}: fmi2Terminate"
        );
    }
}

fn bit_patterns(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// τ1 = 10 N m about a level body, J11 = 0.02 kg m²: ẇ1 = 500 rad/s² exactly (w × J w = 0).
const ESCAPE_TORQUE: f64 = 10.0;

#[test]
fn the_plant_escape_is_discard_with_the_last_successful_time() {
    let fmu = import(PLANT);
    let name = "plant-escape";
    let mut plant = instantiate(&fmu, name);
    set_reals(&mut plant, &fmu, &[("tau[1]", ESCAPE_TORQUE)]);
    assert!(matches!(initialize(&mut plant), Ok(Fmi2Res::OK)));
    let rate = ESCAPE_TORQUE / get_real(&mut plant, &fmu, "J[1,1]");
    let limit = get_real(&mut plant, &fmu, "max_angular_rate");
    let internal_step = get_real(&mut plant, &fmu, "max_internal_step");

    // Three steps of 30 ms reach |w| = 45 rad/s, below the limit; the fourth crosses it.
    let h = 0.03;
    let mut t = 0.0;
    for _ in 0..3 {
        assert!(matches!(plant.do_step(t, h, false), Ok(Fmi2Res::OK)));
        t += h;
    }
    assert!(
        rate * t < limit && rate * (t + h) > limit,
        "the fourth step must cross the limit"
    );
    let before = plant.get_fmu_state().expect("fmi2GetFMUstate");

    assert!(
        matches!(plant.do_step(t, h, false), Err(Fmi2Error::Discard)),
        "fmi2DoStep must return fmi2Discard"
    );
    let last = plant
        .last_successful_time()
        .expect("fmi2GetRealStatus(fmi2LastSuccessfulTime)");
    assert!(
        plant
            .terminated()
            .expect("fmi2GetBooleanStatus(fmi2Terminated)")
    );
    assert!(
        t < last && last < t + h,
        "the step stopped inside the communication step: {last}"
    );
    let internal_steps = (last - t) / internal_step;
    assert!(
        (internal_steps - internal_steps.round()).abs() < 1e-9,
        "on the internal grid: {last}"
    );
    // Constant ẇ1: RK4 is exact, so w1 = 500 t to round-off, within the limit at the last
    // good time and beyond it one internal step later.
    let w1 = get_real(&mut plant, &fmu, "w[1]");
    assert!((w1 - rate * last).abs() < 1e-9, "w1 = {w1} at t = {last}");
    assert!(w1 <= limit && rate * (last + internal_step) > limit);
    assert!(get_boolean(&mut plant, &fmu, "diverged"));
    let message = logged(name, log::Level::Trace, &["fmi2DoStep", "max_angular_rate"]);
    eprintln!("escape seen at t = {last} s (w1 = {w1} rad/s): {message}");

    // The state saved before the step rolls the escape back.
    assert!(matches!(plant.set_fmu_state(&before).ok(), Ok(Fmi2Res::OK)));
    assert!(!get_boolean(&mut plant, &fmu, "diverged"));
    assert!(matches!(plant.do_step(t, H, true), Ok(Fmi2Res::OK)));
}

/// The plant, tool-tip tracker and trajectory of the tracking scenarios (docs/design.md,
/// section 5), wired name to name and stepped by a fixed-step master: tracker outputs are read
/// after its inputs are set (it has direct feedthrough), then all three step from t to t + h.
struct TrackingSystem {
    plant_fmu: Fmi2Import,
    tracker_fmu: Fmi2Import,
    trajectory_fmu: Fmi2Import,
    plant: InstanceCS,
    tracker: InstanceCS,
    trajectory: InstanceCS,
}

/// What the master saw.
enum Run {
    /// Every step to the stop time returned fmi2OK.
    Completed,
    /// The plant returned fmi2Discard in the step starting at `step_start`, with
    /// fmi2LastSuccessfulTime `last`.
    Escaped { step_start: f64, last: f64 },
}

impl TrackingSystem {
    /// The scenario's values (definition.py): m = 1, J = diag(0.02, 0.02, 0.04), d = (0.3, 0, d3),
    /// y(0) = (0, 0, -1) at rest; the tracker's estimates 3 % high, force sensor 5 % high,
    /// k = b = 4, α = 10, β = 0.02; the saddle of radius 0.5, ω = 1, amplitude 0.2.
    fn new(label: &str, d3: f64) -> Self {
        let plant_fmu = import(PLANT);
        let tracker_fmu = import(TRACKER);
        let trajectory_fmu = import(TRAJECTORY);
        let mut plant = instantiate(&plant_fmu, &format!("{label}-plant"));
        let mut tracker = instantiate(&tracker_fmu, &format!("{label}-tracker"));
        let mut trajectory = instantiate(&trajectory_fmu, &format!("{label}-trajectory"));

        let vehicle = |mass_and_inertia: f64| -> Vec<(String, f64)> {
            let mut values = vec![("m".to_owned(), mass_and_inertia), ("g".to_owned(), 9.81)];
            for (i, j_ii) in [0.02, 0.02, 0.04].iter().enumerate() {
                for j in 0..3 {
                    let value = if i == j { mass_and_inertia * j_ii } else { 0.0 };
                    values.push((format!("J[{},{}]", i + 1, j + 1), value));
                }
            }
            values.extend([0.3, 0.0, d3].iter().zip(vector("d")).map(|(v, n)| (n, *v)));
            values
        };
        let mut plant_values = vehicle(1.0);
        plant_values.extend(
            [-0.3, 0.0, -1.0 - d3]
                .iter()
                .zip(vector("x"))
                .map(|(v, n)| (n, *v)),
        );
        let mut tracker_values = vehicle(1.03);
        for (name, value) in [
            ("k", 4.0),
            ("b", 4.0),
            ("alpha", 10.0),
            ("beta", 0.02),
            ("force_sensor_gain", 1.05),
            ("yaw_acceleration", 0.0),
        ] {
            tracker_values.push((name.to_owned(), value));
        }
        let mut trajectory_values: Vec<(String, f64)> =
            [("radius", 0.5), ("omega", 1.0), ("amplitude", 0.2)]
                .iter()
                .map(|(n, v)| ((*n).to_owned(), *v))
                .collect();
        trajectory_values.extend(
            [0.0, 0.0, -1.0]
                .iter()
                .zip(vector("center"))
                .map(|(v, n)| (n, *v)),
        );

        for (instance, fmu, values) in [
            (&mut plant, &plant_fmu, plant_values),
            (&mut tracker, &tracker_fmu, tracker_values),
            (&mut trajectory, &trajectory_fmu, trajectory_values),
        ] {
            let values: Vec<(&str, f64)> = values.iter().map(|(n, v)| (n.as_str(), *v)).collect();
            set_reals(instance, fmu, &values);
        }
        let shape = [1];
        assert!(matches!(
            trajectory.set_integer(&[vr(&trajectory_fmu, "shape")], &shape),
            Ok(Fmi2Res::OK)
        ));

        assert!(matches!(initialize(&mut plant), Ok(Fmi2Res::OK)));
        // d3 > 0: the tracker initializes, with fmi2Warning (Prop. 2: the internal dynamics
        // may escape in finite time).
        let tracker_status = initialize(&mut tracker);
        if d3 > 0.0 {
            assert!(
                matches!(tracker_status, Ok(Fmi2Res::Warning)),
                "d3 = {d3}: {tracker_status:?}"
            );
            logged(&format!("{label}-tracker"), log::Level::Warn, &["Prop. 2"]);
        } else {
            assert!(
                matches!(tracker_status, Ok(Fmi2Res::OK)),
                "d3 = {d3}: {tracker_status:?}"
            );
        }
        assert!(matches!(initialize(&mut trajectory), Ok(Fmi2Res::OK)));
        TrackingSystem {
            plant_fmu,
            tracker_fmu,
            trajectory_fmu,
            plant,
            tracker,
            trajectory,
        }
    }

    fn run(&mut self, stop_time: f64) -> Run {
        let plant_to_tracker: Vec<String> =
            [vector("y"), vector("y_dot"), matrix("R"), vector("w")].concat();
        let trajectory_to_tracker: Vec<String> =
            [vector("y_d"), vector("y_d_dot"), vector("y_d_ddot")].concat();
        let tracker_to_plant: Vec<String> = [vec!["lambda".to_owned()], vector("tau")].concat();
        let links = [
            (
                vrs(&self.plant_fmu, &plant_to_tracker),
                vrs(&self.tracker_fmu, &plant_to_tracker),
            ),
            (
                vrs(&self.trajectory_fmu, &trajectory_to_tracker),
                vrs(&self.tracker_fmu, &trajectory_to_tracker),
            ),
            (
                vrs(&self.tracker_fmu, &tracker_to_plant),
                vrs(&self.plant_fmu, &tracker_to_plant),
            ),
        ];
        let steps = (stop_time / H).round() as usize;
        for n in 0..steps {
            let t = n as f64 * H;
            let [
                (plant_out, tracker_in_1),
                (trajectory_out, tracker_in_2),
                (tracker_out, plant_in),
            ] = &links;
            let values = get_reals(&mut self.plant, plant_out);
            assert!(matches!(
                self.tracker.set_real(tracker_in_1, &values),
                Ok(Fmi2Res::OK)
            ));
            let values = get_reals(&mut self.trajectory, trajectory_out);
            assert!(matches!(
                self.tracker.set_real(tracker_in_2, &values),
                Ok(Fmi2Res::OK)
            ));
            let values = get_reals(&mut self.tracker, tracker_out);
            assert!(matches!(
                self.plant.set_real(plant_in, &values),
                Ok(Fmi2Res::OK)
            ));

            assert!(
                matches!(self.tracker.do_step(t, H, true), Ok(Fmi2Res::OK)),
                "tracker at {t}"
            );
            assert!(
                matches!(self.trajectory.do_step(t, H, true), Ok(Fmi2Res::OK)),
                "trajectory at {t}"
            );
            match self.plant.do_step(t, H, true) {
                Ok(Fmi2Res::OK) => {}
                Err(Fmi2Error::Discard) => {
                    let last = self
                        .plant
                        .last_successful_time()
                        .expect("fmi2LastSuccessfulTime");
                    return Run::Escaped {
                        step_start: t,
                        last,
                    };
                }
                other => panic!("plant fmi2DoStep at {t}: {other:?}"),
            }
        }
        Run::Completed
    }
}

/// Long enough for the d3 = +0.2 escape (0.446 s in libcosim, docs/scenarios.md), short for a test.
const ESCAPE_HORIZON: f64 = 2.0;

#[test]
fn the_escape_scenario_ends_with_the_plant_discard_and_tracking_does_not() {
    let mut escape = TrackingSystem::new("escape", 0.2);
    let Run::Escaped { step_start, last } = escape.run(ESCAPE_HORIZON) else {
        panic!("d3 = +0.2 must escape within {ESCAPE_HORIZON} s (Prop. 2)");
    };
    assert!(
        step_start <= last && last < step_start + H,
        "last good time {last} in the step from {step_start}"
    );
    let internal_step = get_real(&mut escape.plant, &escape.plant_fmu, "max_internal_step");
    let internal_steps = (last - step_start) / internal_step;
    assert!(
        (internal_steps - internal_steps.round()).abs() < 1e-9,
        "on the internal grid: {last}"
    );
    assert!(escape.plant.terminated().expect("fmi2Terminated"));
    assert!(get_boolean(
        &mut escape.plant,
        &escape.plant_fmu,
        "diverged"
    ));
    let w = get_reals(&mut escape.plant, &vrs(&escape.plant_fmu, &vector("w")));
    let limit = get_real(&mut escape.plant, &escape.plant_fmu, "max_angular_rate");
    let norm = w.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!(
        norm.is_finite() && norm <= limit,
        "|w| = {norm} at the last good state"
    );
    logged("escape-plant", log::Level::Trace, &["fmi2DoStep"]);
    eprintln!(
        "escape scenario: fmi2Discard in the step from t = {step_start} s, fmi2LastSuccessfulTime = {last} s, |w| = {norm} rad/s"
    );

    // The same system with the tool tip above the centre of mass (d3 = -0.2) tracks.
    let mut tracking = TrackingSystem::new("tracking", -0.2);
    assert!(
        matches!(tracking.run(ESCAPE_HORIZON), Run::Completed),
        "d3 = -0.2 must not escape"
    );
    assert!(!get_boolean(
        &mut tracking.plant,
        &tracking.plant_fmu,
        "diverged"
    ));
}

#[test]
fn the_tracker_refuses_d3_zero_then_accepts_a_fixed_d3() {
    let fmu = import(TRACKER);
    let name = "tracker-singular";
    let mut tracker = instantiate(&fmu, name);
    set_reals(&mut tracker, &fmu, &[("d[3]", 0.0)]);
    assert!(
        matches!(initialize(&mut tracker), Err(Fmi2Error::Error)),
        "Prop. 1: fmi2ExitInitializationMode must return fmi2Error"
    );
    let message = logged(
        name,
        log::Level::Error,
        &["fmi2ExitInitializationMode", "Prop. 1", "d[3]"],
    );
    eprintln!("refusal: {message}");

    // fmi2Reset brings the instance back to its start values; a fixed d3 initializes.
    assert!(
        matches!(Common::reset(&mut tracker), Ok(Fmi2Res::OK)),
        "fmi2Reset after the refusal"
    );
    set_reals(&mut tracker, &fmu, &[("d[3]", -0.2)]);
    assert!(matches!(initialize(&mut tracker), Ok(Fmi2Res::OK)));
    assert!(matches!(tracker.do_step(0.0, H, true), Ok(Fmi2Res::OK)));

    // So does a new instance.
    let mut fresh = instantiate(&fmu, "tracker-fixed");
    set_reals(&mut fresh, &fmu, &[("d[3]", -0.2)]);
    assert!(matches!(initialize(&mut fresh), Ok(Fmi2Res::OK)));
    assert!(matches!(fresh.do_step(0.0, H, true), Ok(Fmi2Res::OK)));
}

#[test]
fn every_shipped_binary_exports_the_44_fmi2_and_75_fmi3_functions_and_nothing_of_fmi_sys() {
    for id in FMU_IDS {
        let fmu = import(id);
        let library = fmu
            .archive_path()
            .join(fmu.shared_lib_path(id).expect("linux64"));
        let output = Command::new("nm")
            .args(["-D", "--defined-only"])
            .arg(&library)
            .output()
            .expect("nm (binutils) lists the exported symbols: ./build-scripts/apt-packages.sh");
        assert!(
            output.status.success(),
            "nm {}: {}",
            library.display(),
            String::from_utf8_lossy(&output.stderr)
        );
        let symbols: BTreeMap<String, String> = String::from_utf8(output.stdout)
            .unwrap()
            .lines()
            .filter_map(|line| {
                let mut fields = line.split_whitespace().rev();
                let name = fields.next()?;
                let kind = fields.next()?;
                Some((name.to_owned(), kind.to_owned()))
            })
            .collect();
        let names: Vec<&str> = symbols.keys().map(String::as_str).collect();
        let mut expected: Vec<&str> = FUNCTION_NAMES
            .into_iter()
            .chain(MODEL_EXCHANGE_FUNCTION_NAMES)
            .chain(FMI3_FUNCTION_NAMES)
            .collect();
        expected.sort_unstable();
        assert_eq!(
            names, expected,
            "{id}: the dynamic symbols: the fmi2 and fmi3 functions only (callback_log would be fmi-sys's)"
        );
        assert!(
            symbols.values().all(|kind| kind == "T"),
            "{id}: every export is a function: {symbols:?}"
        );
    }
}
