//! The native benchmark driver. It loads the built shared objects with `dlopen` (through the
//! project's importer, `fmi2-host`), times them through the C ABI against the no-work
//! fixture FMUs and the compute floor in the same run, and writes its figures as JSON.
//!
//! ```text
//! quadtool-bench pack <shared-object-dir> <out-dir>   package the fixture FMUs (bench-only dir)
//! quadtool-bench native <out.json> [--quick]          every native figure
//! quadtool-bench alloc-check <steps>                  the tracking scenario, untimed (for valgrind)
//! quadtool-bench profile <loop> <seconds>             a loop to profile (perf record)
//! ```
//!
//! Every figure is the median of repeated runs with their range. Hot loops call the raw C
//! function pointers with preallocated arrays: nothing is allocated or searched on the
//! driver's side.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::{Arc, Barrier};
use std::time::Instant;

use fmi2_export::Model;
use fmi2_host::ffi::{Component, FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_TRUE};
use fmi2_host::library::{Functions, Library, LoadMode};
use fmi2_host::model_description::ModelDescription;
use fmi2_host::{Fmu, Instance, LogSink, Status};
use quadtool_bench::floor;
use quadtool_bench::stats::{Summary, fit_line, time_per_call};
use quadtool_core::plant::{self, PlantInputs, PlantParameters, PlantState};
use serde_json::{Value, json};

const H: f64 = 1e-3;

/// Measurement effort: runs per figure and the length of one run.
#[derive(Clone, Copy)]
struct Effort {
    /// Runs of each micro-benchmark.
    runs: usize,
    /// Target length of one micro-benchmark run, s.
    batch_seconds: f64,
    /// Runs of each scenario figure.
    scenario_runs: usize,
    /// Runs of the 1000 s scenario.
    long_runs: usize,
    /// The longest simulated time of the scaling figure, s.
    long_horizon: f64,
}

const FULL: Effort = Effort {
    runs: 15,
    batch_seconds: 0.02,
    scenario_runs: 7,
    long_runs: 3,
    long_horizon: 1000.0,
};
const QUICK: Effort = Effort {
    runs: 5,
    batch_seconds: 0.005,
    scenario_runs: 3,
    long_runs: 1,
    long_horizon: 100.0,
};

// -- loading --------------------------------------------------------------------------------

/// A real FMU and its no-work fixture.
struct Pair {
    real: Arc<Fmu>,
    fixture: Arc<Fmu>,
}

fn load_fixture(id: &str, xml: &str) -> Result<Arc<Fmu>, String> {
    let path = fmi2_host::fmu::library_path(id);
    if !path.exists() {
        return Err(format!(
            "{} is missing: build the fixtures (build-scripts/bench.sh does)",
            path.display()
        ));
    }
    Ok(Arc::new(Fmu {
        id: id.to_owned(),
        library: Library::load(&path, LoadMode::Local)?,
        description: ModelDescription::parse(xml)?,
    }))
}

struct Fmus {
    plant: Pair,
    tracker: Pair,
    rotator: Pair,
    trajectory: Pair,
    worksite: Pair,
}

impl Fmus {
    fn load() -> Result<Fmus, String> {
        let xml: Vec<(&str, String)> = bench_fixtures::model_descriptions();
        let pair = |real: &str| -> Result<Pair, String> {
            let fixture_id = format!("NoWork{real}");
            let (_, text) = xml
                .iter()
                .find(|(id, _)| *id == fixture_id)
                .ok_or_else(|| format!("no fixture for {real}"))?;
            Ok(Pair {
                real: Fmu::load(real)?,
                fixture: load_fixture(&fixture_id, text)?,
            })
        };
        Ok(Fmus {
            plant: pair("QuadrotorTool")?,
            tracker: pair("ToolTipTracker")?,
            rotator: pair("ToolRotator")?,
            trajectory: pair("ToolTipTrajectory")?,
            worksite: pair("Worksite")?,
        })
    }

    fn pairs(&self) -> [&Pair; 5] {
        [
            &self.plant,
            &self.tracker,
            &self.rotator,
            &self.trajectory,
            &self.worksite,
        ]
    }
}

/// Parameter and start values of an instance, by name.
#[derive(Clone, Default)]
struct Values {
    reals: Vec<(String, f64)>,
    integers: Vec<(String, i32)>,
}

impl Values {
    fn real(mut self, name: &str, value: f64) -> Self {
        self.reals.push((name.to_owned(), value));
        self
    }
    fn vector(mut self, name: &str, value: [f64; 3]) -> Self {
        for (i, v) in value.iter().enumerate() {
            self.reals.push((format!("{name}[{}]", i + 1), *v));
        }
        self
    }
    fn diagonal(mut self, name: &str, value: [f64; 3]) -> Self {
        for (i, diagonal) in value.iter().enumerate() {
            for j in 0..3 {
                let v = if i == j { *diagonal } else { 0.0 };
                self.reals.push((format!("{name}[{},{}]", i + 1, j + 1), v));
            }
        }
        self
    }
    fn integer(mut self, name: &str, value: i32) -> Self {
        self.integers.push((name.to_owned(), value));
        self
    }
}

/// An initialized instance and raw access to it.
fn instantiate(fmu: &Arc<Fmu>, name: &str, values: &Values) -> Instance {
    let mut instance = Instance::expect(fmu, name);
    let status = instance.initialize(0.0, |i| {
        for (n, v) in &values.integers {
            let s = i.set_integer(&[fmu.vr(n)], &[*v]);
            if s != Status::Ok {
                return s;
            }
        }
        for (n, v) in &values.reals {
            let s = i.set_real(&[fmu.vr(n)], &[*v]);
            if s != Status::Ok {
                return s;
            }
        }
        Status::Ok
    });
    assert!(
        status <= Status::Warning,
        "{} refused initialization: {:?}",
        fmu.id,
        instance.log()
    );
    instance
}

/// The raw C functions of an instance, for hot loops.
#[derive(Clone, Copy)]
struct Raw {
    f: Functions,
    c: Component,
}

impl Raw {
    fn of(instance: &Instance) -> Raw {
        Raw {
            f: instance.fmu().library.f,
            c: instance.raw(),
        }
    }

    #[inline(always)]
    fn step(self, t: f64, h: f64) -> i32 {
        // SAFETY: a live, initialized component of this library.
        unsafe { (self.f.do_step)(self.c, t, h, FMI2_TRUE) }
    }

    #[inline(always)]
    fn get(self, vr: &[u32], values: &mut [f64]) -> i32 {
        debug_assert_eq!(vr.len(), values.len());
        // SAFETY: a live component; `vr.len()` entries behind both arrays.
        unsafe { (self.f.get_real)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }

    #[inline(always)]
    fn set(self, vr: &[u32], values: &[f64]) -> i32 {
        debug_assert_eq!(vr.len(), values.len());
        // SAFETY: a live component; `vr.len()` entries behind both arrays.
        unsafe { (self.f.set_real)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }
}

fn expand(signals: &[&str]) -> Vec<String> {
    let matrices = ["R", "J"];
    signals
        .iter()
        .flat_map(|s| {
            if matrices.contains(s) {
                (1..=3)
                    .flat_map(|i| (1..=3).map(move |j| format!("{s}[{i},{j}]")))
                    .collect::<Vec<_>>()
            } else if ["lambda", "theta", "theta_d", "omega_n"].contains(s) {
                vec![(*s).to_owned()]
            } else {
                (1..=3).map(|i| format!("{s}[{i}]")).collect()
            }
        })
        .collect()
}

fn vrs(fmu: &Fmu, signals: &[&str]) -> Vec<u32> {
    expand(signals).iter().map(|n| fmu.vr(n)).collect()
}

// -- the tracking scenario (DESIGN.md: tracking, Fig. 5) ------------------------------------

/// The paper's law leaves the pendulum-like internal mode undamped: with the scenario's 3 %
/// model error it is pumped up until the plant reports an escape at about 50 s (DESIGN.md).
/// Runs longer than the paper's 20 s switch on the tracker's swing damping `c` (beyond the
/// paper; the same work per step: one more 3-vector term), which keeps the motion bounded.
const LONG_RUN_SWING_DAMPING: f64 = 1.0;

const D: [f64; 3] = [0.3, 0.0, -0.2];
const J: [f64; 3] = [0.02, 0.02, 0.04];

fn plant_values() -> Values {
    Values::default()
        .real("m", 1.0)
        .diagonal("J", J)
        .vector("d", D)
        .real("g", 9.81)
        .vector("x", [-D[0], -D[1], -1.0 - D[2]])
        .vector("v", [0.0; 3])
        .vector("w", [0.0; 3])
}

/// The tracker's values; `swing_damping` 0 is the paper's law.
fn tracker_values(swing_damping: f64) -> Values {
    Values::default()
        .real("swing_damping", swing_damping)
        .real("m", 1.03)
        .diagonal("J", J.map(|j| 1.03 * j))
        .vector("d", D)
        .real("g", 9.81)
        .real("force_sensor_gain", 1.05)
        .real("k", 4.0)
        .real("b", 4.0)
        .real("alpha", 10.0)
        .real("beta", 0.02)
        .real("yaw_acceleration", 0.0)
}

fn trajectory_values() -> Values {
    Values::default()
        .integer("shape", 1)
        .vector("center", [0.0, 0.0, -1.0])
        .real("radius", 0.5)
        .real("omega", 1.0)
        .real("amplitude", 0.2)
}

/// Plant, tracker and trajectory connected as in the tracking scenario. At each
/// communication point: read the plant's and the trajectory's outputs into one buffer, hand
/// it to the tracker in one `fmi2SetReal`, read the tracker's command, give it to the plant,
/// step all three. No algebraic loop: the plant has no direct feedthrough.
struct Tracking {
    // Declared first: freed before the library handles go.
    plant: Instance,
    tracker: Instance,
    trajectory: Instance,
    plant_out: Vec<u32>,
    trajectory_out: Vec<u32>,
    tracker_in: Vec<u32>,
    tracker_out: Vec<u32>,
    plant_in: Vec<u32>,
    error_vr: Vec<u32>,
    buffer: [f64; 27],
    command: [f64; 4],
    time: f64,
}

impl Tracking {
    fn new(
        plant: &Arc<Fmu>,
        tracker: &Arc<Fmu>,
        trajectory: &Arc<Fmu>,
        tag: &str,
        swing_damping: f64,
    ) -> Tracking {
        let plant_out = vrs(plant, &["y", "y_dot", "R", "w"]);
        let trajectory_out = vrs(trajectory, &["y_d", "y_d_dot", "y_d_ddot"]);
        let tracker_in = vrs(
            tracker,
            &["y", "y_dot", "R", "w", "y_d", "y_d_dot", "y_d_ddot"],
        );
        Tracking {
            plant: instantiate(plant, &format!("plant{tag}"), &plant_values()),
            tracker: instantiate(
                tracker,
                &format!("tracker{tag}"),
                &tracker_values(swing_damping),
            ),
            trajectory: instantiate(
                trajectory,
                &format!("trajectory{tag}"),
                &trajectory_values(),
            ),
            plant_out,
            trajectory_out,
            tracker_in,
            tracker_out: vrs(tracker, &["lambda", "tau"]),
            plant_in: vrs(plant, &["lambda", "tau"]),
            error_vr: vrs(tracker, &["e"]),
            buffer: [0.0; 27],
            command: [0.0; 4],
            time: 0.0,
        }
    }

    /// `steps` communication steps; `Err` names the first call that did not return fmi2OK.
    fn run(&mut self, steps: usize) -> Result<(), String> {
        let (plant, tracker, trajectory) = (
            Raw::of(&self.plant),
            Raw::of(&self.tracker),
            Raw::of(&self.trajectory),
        );
        let mut t = self.time;
        for n in 0..steps {
            let (from_plant, from_trajectory) = self.buffer.split_at_mut(18);
            let statuses = [
                plant.get(&self.plant_out, from_plant),
                trajectory.get(&self.trajectory_out, from_trajectory),
                tracker.set(&self.tracker_in, &self.buffer),
                tracker.get(&self.tracker_out, &mut self.command),
                plant.set(&self.plant_in, &self.command),
                plant.step(t, H),
                tracker.step(t, H),
                trajectory.step(t, H),
            ];
            if statuses.iter().any(|&s| s != 0) {
                self.time = t;
                return Err(format!(
                    "step {n} at t = {t}: statuses {statuses:?}; plant log {:?}",
                    self.plant.log()
                ));
            }
            t += H;
        }
        self.time = t;
        Ok(())
    }

    /// `|e|` of the tracker now.
    fn tracking_error(&mut self) -> f64 {
        let e = self.tracker.reals(&self.error_vr.clone());
        e.iter().map(|x| x * x).sum::<f64>().sqrt()
    }
}

/// Wall time of a whole run of the tracking scenario over `horizon` s: instantiate,
/// initialize, step, free. Also returns `|e|` at the end.
fn tracking_run(fmus: [&Arc<Fmu>; 3], horizon: f64, swing_damping: f64) -> (f64, f64) {
    let steps = (horizon / H).round() as usize;
    let start = Instant::now();
    let mut scenario = Tracking::new(fmus[0], fmus[1], fmus[2], "", swing_damping);
    scenario
        .run(steps)
        .unwrap_or_else(|e| panic!("tracking scenario ({}): {e}", fmus[0].id));
    let error = scenario.tracking_error();
    drop(scenario);
    (start.elapsed().as_secs_f64(), error)
}

/// Steps per second of `threads` tracking scenarios of `steps` steps, one per thread, started
/// together after their instances are made.
fn threads_throughput(real: [&Arc<Fmu>; 3], threads: usize, steps: usize) -> f64 {
    let barrier = Arc::new(Barrier::new(threads + 1));
    let handles: Vec<_> = (0..threads)
        .map(|k| {
            let barrier = barrier.clone();
            let (p, c, t) = (real[0].clone(), real[1].clone(), real[2].clone());
            std::thread::spawn(move || {
                let mut scenario =
                    Tracking::new(&p, &c, &t, &format!("{k}"), LONG_RUN_SWING_DAMPING);
                barrier.wait();
                scenario.run(steps).expect("tracking on a thread");
                Instant::now()
            })
        })
        .collect();
    barrier.wait();
    let start = Instant::now();
    let end = handles
        .into_iter()
        .map(|h| h.join().expect("thread"))
        .max()
        .expect("threads");
    (threads * steps) as f64 / (end - start).as_secs_f64()
}

/// RK4 steps per second of the compute floor on `threads` threads, `steps` each.
fn floor_threads_throughput(threads: usize, steps: usize) -> f64 {
    let barrier = Arc::new(Barrier::new(threads + 1));
    let handles: Vec<_> = (0..threads)
        .map(|_| {
            let barrier = barrier.clone();
            std::thread::spawn(move || {
                let f = floor::Plant::new(9.81, [0.0; 3], [0.0; 3], [0.0; 3]);
                let mut state = floor::initial_state();
                barrier.wait();
                for _ in 0..steps {
                    state = f.rk4_step(black_box(&state), H);
                }
                black_box(state);
                Instant::now()
            })
        })
        .collect();
    barrier.wait();
    let start = Instant::now();
    let end = handles
        .into_iter()
        .map(|h| h.join().expect("thread"))
        .max()
        .expect("threads");
    (threads * steps) as f64 / (end - start).as_secs_f64()
}

// -- memory ---------------------------------------------------------------------------------

/// Heap bytes in use (glibc `mallinfo2`: arena chunks in use plus mmapped chunks, chunk
/// headers included). The shared objects allocate with the same malloc (Rust's `System`
/// allocator), so their allocations are counted too.
fn heap_in_use() -> usize {
    // SAFETY: mallinfo2 takes no argument and returns a plain struct.
    let info = unsafe { libc::mallinfo2() };
    info.uordblks + info.hblkhd
}

struct Memory {
    first_instance: usize,
    instance: usize,
    initialization: usize,
    stepping: usize,
}

/// Instances made per FMU for the memory figure: their mean is the figure.
const MEMORY_INSTANCES: usize = 16;

/// `fmi2Instantiate` through the raw function, with every argument prepared beforehand so
/// that the heap delta is the FMU's own. Run in a process with glibc's tcache off
/// (`GLIBC_TUNABLES=glibc.malloc.tcache_count=0`): mallinfo2 counts chunks parked in the
/// tcache as in use, so a reused chunk would look free of charge.
fn memory_of(fmu: &Arc<Fmu>) -> Memory {
    let f = fmu.library.f;
    let sink = LogSink::new();
    let callbacks = sink.callbacks(false);
    let name = c"memory";
    let guid = std::ffi::CString::new(fmu.description.guid.as_str()).expect("GUID");
    let resources = c"file:///nonexistent/resources/";
    let make = || {
        // SAFETY: live NUL-terminated strings and a callback table alive for the call.
        let c = unsafe {
            (f.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                resources.as_ptr(),
                &callbacks,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(
            !c.is_null(),
            "{}: fmi2Instantiate failed: {:?}",
            fmu.id,
            sink.take()
        );
        c
    };
    let mut instances = Vec::with_capacity(MEMORY_INSTANCES);
    let outputs: Vec<u32> = fmu
        .description
        .variables
        .iter()
        .filter(|v| {
            v.causality == fmi2_host::model_description::Causality::Output
                && v.base_type == fmi2_host::model_description::BaseType::Real
        })
        .map(|v| v.value_reference)
        .collect();
    let mut values = vec![0.0; outputs.len()];
    let h0 = heap_in_use();
    let first = make();
    let h1 = heap_in_use();
    for _ in 0..MEMORY_INSTANCES {
        instances.push(make());
    }
    let h2 = heap_in_use();
    let c = instances[0];
    // SAFETY: a live component (the defaults are valid parameters).
    unsafe {
        assert_eq!(
            (f.setup_experiment)(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
            0
        );
        assert_eq!((f.enter_initialization_mode)(c), 0);
        assert!((f.exit_initialization_mode)(c) <= 1);
    }
    let h3 = heap_in_use();
    let raw = Raw { f, c };
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_eq!(raw.step(t, H), 0);
        assert_eq!(raw.get(&outputs, &mut values), 0);
        t += H;
    }
    let h4 = heap_in_use();
    // SAFETY: live components, each freed once.
    unsafe {
        for c in instances {
            (f.free_instance)(c);
        }
        (f.free_instance)(first);
    }
    let instance = (h2 - h1) / MEMORY_INSTANCES;
    Memory {
        first_instance: h1 - h0,
        instance,
        initialization: h3.saturating_sub(h2),
        stepping: h4.saturating_sub(h3),
    }
}

/// The memory figures, in this process (see [`memory_of`] for the tcache).
fn memory(out: &Path) -> Result<(), String> {
    let fmus = Fmus::load()?;
    let sizes = [
        size_of_instance::<quadtool_fmus::plant::QuadrotorTool>(),
        size_of_instance::<quadtool_fmus::tracker::ToolTipTracker>(),
        size_of_instance::<quadtool_fmus::rotator::ToolRotator>(),
        size_of_instance::<quadtool_fmus::trajectory::ToolTipTrajectory>(),
        size_of_instance::<quadtool_fmus::worksite::Worksite>(),
    ];
    let mut rows = Rows(Vec::new());
    let section = "memory";
    for (pair, size) in fmus.pairs().into_iter().zip(sizes) {
        let m = memory_of(&pair.real);
        let id = &pair.real.id;
        rows.value(
            section,
            &format!("{id}: heap per instance (fmi2Instantiate, mean of {MEMORY_INSTANCES})"),
            "B",
            m.instance as f64,
        );
        rows.value(
            section,
            &format!("{id}: of which the boxed Instance<{id}> (size_of)"),
            "B",
            size as f64,
        );
        rows.value(
            section,
            &format!("{id}: once per loaded binary (variable table, modelDescription; at the first fmi2Instantiate)"),
            "B",
            m.first_instance.saturating_sub(m.instance) as f64,
        );
        rows.value(
            section,
            &format!("{id}: heap added by initialization"),
            "B",
            m.initialization as f64,
        );
        rows.value(
            section,
            &format!("{id}: heap added by 1000 fmi2DoStep + fmi2GetReal"),
            "B",
            m.stepping as f64,
        );
    }
    write_rows(out, rows)
}

fn write_rows(out: &Path, rows: Rows) -> Result<(), String> {
    let text = serde_json::to_string_pretty(&Value::Array(rows.0)).map_err(|e| e.to_string())?;
    std::fs::write(out, text).map_err(|e| format!("{}: {e}", out.display()))
}

fn size_of_instance<M: Model>() -> usize {
    size_of::<fmi2_export::instance::Instance<M>>()
}

// -- output ---------------------------------------------------------------------------------

struct Rows(Vec<Value>);

impl Rows {
    fn summary(&mut self, section: &str, what: &str, unit: &str, s: Summary) {
        self.0.push(json!({
            "section": section, "what": what, "unit": unit,
            "median": s.median, "min": s.min, "max": s.max, "n": s.n,
        }));
    }

    fn value(&mut self, section: &str, what: &str, unit: &str, value: f64) {
        self.0
            .push(json!({"section": section, "what": what, "unit": unit, "median": value}));
    }

    /// A figure against a target: `met` says whether it is met.
    fn target(
        &mut self,
        section: &str,
        what: &str,
        unit: &str,
        s: Summary,
        target: &str,
        met: bool,
    ) {
        self.0.push(json!({
            "section": section, "what": what, "unit": unit,
            "median": s.median, "min": s.min, "max": s.max, "n": s.n,
            "target": target, "met": met,
        }));
    }
}

/// The ratio of two measured figures: the median of the ratio over runs is not defined
/// (independent runs), so it is the ratio of the medians, with the spread from the extremes.
fn ratio(a: Summary, b: Summary) -> Summary {
    Summary {
        median: a.median / b.median,
        min: a.min / b.max,
        max: a.max / b.min,
        n: a.n.min(b.n),
    }
}

// -- the measurements -----------------------------------------------------------------------

fn time_steps(raw: Raw, effort: Effort, iterations: usize) -> Summary {
    let mut t = 0.0;
    let mut bad = 0;
    let s = time_per_call(effort.runs, iterations, || {
        bad |= raw.step(t, H);
        t += H;
    });
    assert_eq!(bad, 0, "fmi2DoStep did not return fmi2OK");
    s
}

/// How many calls of `body` fill a run of `seconds`.
fn calibrate(seconds: f64, mut body: impl FnMut()) -> usize {
    let mut n = 64usize;
    loop {
        let start = Instant::now();
        for _ in 0..n {
            body();
        }
        let elapsed = start.elapsed().as_secs_f64();
        if elapsed > 2e-3 || n > 1 << 26 {
            return ((n as f64 * seconds / elapsed).ceil() as usize).max(16);
        }
        n *= 4;
    }
}

struct Signals {
    inputs: &'static [&'static str],
    outputs: &'static [&'static str],
}

/// The signals each FMU exchanges in the paper's scenarios (DESIGN.md, Interface v1).
fn signals(id: &str) -> Signals {
    match id {
        "QuadrotorTool" => Signals {
            inputs: &["lambda", "tau", "f_e", "tau_e"],
            outputs: &["y", "y_dot", "R", "w"],
        },
        "ToolTipTracker" => Signals {
            inputs: &["y", "y_dot", "R", "w", "y_d", "y_d_dot", "y_d_ddot"],
            outputs: &["lambda", "tau"],
        },
        "ToolRotator" => Signals {
            inputs: &["R", "w", "f_e", "tau_e"],
            outputs: &["lambda", "tau"],
        },
        "ToolTipTrajectory" => Signals {
            inputs: &[],
            outputs: &["y_d", "y_d_dot", "y_d_ddot"],
        },
        "Worksite" => Signals {
            inputs: &["y", "y_dot", "R", "w"],
            outputs: &["f_e", "tau_e"],
        },
        other => panic!("unknown FMU {other}"),
    }
}

/// Inputs that keep each model in a sensible state while it is stepped alone: the plant
/// hovers, the controllers see a level vehicle (R = I), the worksite a tool tip near its anchor.
fn input_values(id: &str, n: usize) -> Vec<f64> {
    let mut values = vec![0.0; n];
    match id {
        "QuadrotorTool" => values[0] = 9.81,
        "ToolTipTracker" | "Worksite" => {
            // y (0..3), y_dot (3..6), R (6..15) = I, w, ...
            values[2] = -1.2;
            for k in [6, 10, 14] {
                values[k] = 1.0;
            }
        }
        "ToolRotator" => {
            for k in [0, 4, 8] {
                values[k] = 1.0;
            }
        }
        _ => {}
    }
    values
}

fn plant_with_step(pair: &Pair, max_internal_step: f64, fixture: bool) -> Instance {
    let fmu = if fixture { &pair.fixture } else { &pair.real };
    instantiate(
        fmu,
        "plant",
        &Values::default()
            .real("max_internal_step", max_internal_step)
            .real("lambda", 9.81),
    )
}

fn instance_for(fmu: &Arc<Fmu>, id: &str) -> Instance {
    let mut instance = instantiate(fmu, "bench", &Values::default());
    let s = signals(id);
    let inputs = vrs(fmu, s.inputs);
    if !inputs.is_empty() {
        let values = input_values(id, inputs.len());
        assert_eq!(instance.set_real(&inputs, &values), Status::Ok);
    }
    instance
}

fn native(out: &Path, effort: Effort) -> Result<(), String> {
    let fmus = Fmus::load()?;
    let mut rows = Rows(Vec::new());

    // Memory, in a child process of its own with glibc's tcache off (see `memory_of`).
    let memory_json = out.with_extension("memory.json");
    let status = std::process::Command::new(std::env::current_exe().map_err(|e| e.to_string())?)
        .arg("memory")
        .arg(&memory_json)
        .env("GLIBC_TUNABLES", "glibc.malloc.tcache_count=0")
        .status()
        .map_err(|e| format!("memory child: {e}"))?;
    if !status.success() {
        return Err(format!("the memory child failed: {status}"));
    }
    let text = std::fs::read_to_string(&memory_json).map_err(|e| e.to_string())?;
    let Value::Array(memory_rows) = serde_json::from_str(&text).map_err(|e| e.to_string())? else {
        return Err("memory rows".to_owned());
    };
    rows.0.extend(memory_rows);
    eprintln!("memory: done");

    // fmi2DoStep alone, each FMU against its fixture.
    let section = "dostep";
    let do_step =
        |label: &str, real: &Instance, fixture: &Instance, rows: &mut Rows| -> (Summary, Summary) {
            let (r, f) = (Raw::of(real), Raw::of(fixture));
            let mut t_probe = 0.0;
            // Calibrate on the real FMU (the slower); the probe steps advance its time.
            let iterations = calibrate(effort.batch_seconds, || {
                black_box(r.step(t_probe, H));
                t_probe += H;
            });
            let real_s = {
                let mut t = t_probe;
                let mut bad = 0;
                let s = time_per_call(effort.runs, iterations, || {
                    bad |= r.step(t, H);
                    t += H;
                });
                assert_eq!(bad, 0, "{label}: fmi2DoStep failed");
                s
            };
            let fixture_s = time_steps(f, effort, iterations);
            rows.summary(section, &format!("{label}: fmi2DoStep"), "ns", real_s);
            rows.summary(
                section,
                &format!("{label}: no-work fixture fmi2DoStep"),
                "ns",
                fixture_s,
            );
            rows.summary(
                section,
                &format!("{label}: ratio to the fixture"),
                "x",
                ratio(real_s, fixture_s),
            );
            (real_s, fixture_s)
        };
    let plant_1ms = plant_with_step(&fmus.plant, 1e-3, false);
    let plant_1ms_fixture = plant_with_step(&fmus.plant, 1e-3, true);
    let (plant_step, _) = do_step(
        "QuadrotorTool, max_internal_step = 1 ms (1 RK4 sub-step)",
        &plant_1ms,
        &plant_1ms_fixture,
        &mut rows,
    );
    let plant_01ms = plant_with_step(&fmus.plant, 1e-4, false);
    let plant_01ms_fixture = plant_with_step(&fmus.plant, 1e-4, true);
    do_step(
        "QuadrotorTool, max_internal_step = 0.1 ms (10 RK4 sub-steps)",
        &plant_01ms,
        &plant_01ms_fixture,
        &mut rows,
    );
    drop((plant_1ms, plant_1ms_fixture, plant_01ms, plant_01ms_fixture));
    for pair in [
        &fmus.tracker,
        &fmus.rotator,
        &fmus.trajectory,
        &fmus.worksite,
    ] {
        let id = pair.real.id.clone();
        let real = instance_for(&pair.real, &id);
        let fixture = instance_for(&pair.fixture, &id);
        do_step(&id, &real, &fixture, &mut rows);
    }
    eprintln!("fmi2DoStep: done");

    // fmi2GetReal / fmi2SetReal of the exchanged signals, and one whole communication step.
    let section = "values";
    let cycle_section = "cycle";
    let overhead_section = "overhead";
    for pair in fmus.pairs() {
        let id = pair.real.id.clone();
        let s = signals(&id);
        let (inputs, outputs) = (vrs(&pair.real, s.inputs), vrs(&pair.real, s.outputs));
        let input_values = input_values(&id, inputs.len());
        let mut out = vec![0.0; outputs.len()];
        let mut cycles = Vec::new();
        for (kind, fmu) in [("", &pair.real), ("no-work fixture ", &pair.fixture)] {
            let instance = instance_for(fmu, &id);
            let raw = Raw::of(&instance);
            let mut bad = 0;
            // A first read brings the outputs up to date; after it, reads are plain copies.
            bad |= raw.get(&outputs, &mut out);
            let n = calibrate(effort.batch_seconds, || bad |= raw.get(&outputs, &mut out));
            let get = time_per_call(effort.runs, n, || bad |= raw.get(&outputs, &mut out));
            let one = [outputs[0]];
            let mut one_value = [0.0];
            let get_one = time_per_call(effort.runs, n, || bad |= raw.get(&one, &mut one_value));
            rows.summary(
                section,
                &format!(
                    "{id}: {kind}fmi2GetReal of {} outputs ({})",
                    outputs.len(),
                    s.outputs.join(", ")
                ),
                "ns",
                get,
            );
            rows.summary(
                section,
                &format!("{id}: {kind}fmi2GetReal of 1 output"),
                "ns",
                get_one,
            );
            if !inputs.is_empty() {
                let set = time_per_call(effort.runs, n, || bad |= raw.set(&inputs, &input_values));
                rows.summary(
                    section,
                    &format!(
                        "{id}: {kind}fmi2SetReal of {} inputs ({})",
                        inputs.len(),
                        s.inputs.join(", ")
                    ),
                    "ns",
                    set,
                );
            }
            // One communication step as a master makes it: set inputs, step, get outputs
            // (the read after the step recomputes what depends on state and inputs).
            let mut t = 0.0;
            let cycle_n = calibrate(effort.batch_seconds, || {
                if !inputs.is_empty() {
                    bad |= raw.set(&inputs, &input_values);
                }
                bad |= raw.step(t, H);
                t += H;
                bad |= raw.get(&outputs, &mut out);
            });
            let cycle = time_per_call(effort.runs, cycle_n, || {
                if !inputs.is_empty() {
                    bad |= raw.set(&inputs, &input_values);
                }
                bad |= raw.step(t, H);
                t += H;
                bad |= raw.get(&outputs, &mut out);
            });
            rows.summary(
                cycle_section,
                &format!("{id}: {kind}fmi2SetReal + fmi2DoStep + fmi2GetReal"),
                "ns",
                cycle,
            );
            cycles.push(cycle);
            if !kind.is_empty() {
                // The export layer's own overhead: the fixture's fmi2DoStep + fmi2GetReal of three.
                let three = &outputs[..3];
                let mut three_values = [0.0; 3];
                let n = calibrate(effort.batch_seconds, || {
                    bad |= raw.step(t, H);
                    t += H;
                    bad |= raw.get(three, &mut three_values);
                });
                let overhead = time_per_call(effort.runs, n, || {
                    bad |= raw.step(t, H);
                    t += H;
                    bad |= raw.get(three, &mut three_values);
                });
                rows.target(
                    overhead_section,
                    &format!("{}: fmi2DoStep + fmi2GetReal of 3 values", pair.fixture.id),
                    "ns",
                    overhead,
                    "<= 50 ns",
                    overhead.median <= 50.0,
                );
            }
            assert_eq!(bad, 0, "{id}: a call did not return fmi2OK");
        }
        rows.summary(
            cycle_section,
            &format!("{id}: ratio to the fixture"),
            "x",
            ratio(cycles[0], cycles[1]),
        );
    }
    eprintln!("values: done");

    // The compute floor of the plant, beside its fmi2DoStep.
    let section = "floor";
    let f = floor::Plant::new(9.81, [0.0; 3], [0.0; 3], [0.0; 3]);
    let mut state = floor::initial_state();
    let n = calibrate(effort.batch_seconds, || {
        state = f.rk4_step(black_box(&state), H)
    });
    let floor_s = time_per_call(effort.runs, n, || state = f.rk4_step(black_box(&state), H));
    black_box(state);
    let p = PlantParameters::default();
    let u = PlantInputs {
        thrust: 9.81,
        ..PlantInputs::default()
    };
    let mut core_state = PlantState::default();
    let core_s = time_per_call(effort.runs, n, || {
        core_state = plant::advance(black_box(&p), &core_state, black_box(&u), H).state;
    });
    black_box(core_state);
    rows.summary(
        section,
        "compute floor: plain RK4 step ([f64; 13], same equations, no FMI)",
        "ns",
        floor_s,
    );
    rows.summary(
        section,
        "model core: plant::advance over 1 ms (1 sub-step + escape check, no FMI)",
        "ns",
        core_s,
    );
    rows.summary(
        section,
        "QuadrotorTool fmi2DoStep, 1 sub-step (from above)",
        "ns",
        plant_step,
    );
    rows.target(
        section,
        "QuadrotorTool fmi2DoStep / compute floor",
        "x",
        ratio(plant_step, floor_s),
        "<= 1.5",
        plant_step.median / floor_s.median <= 1.5,
    );
    rows.target(
        section,
        "QuadrotorTool fmi2DoStep, 1 sub-step",
        "ns",
        plant_step,
        "< 1000 ns",
        plant_step.median < 1000.0,
    );
    eprintln!("floor: done");

    // The tracking scenario from a native loop.
    let section = "scenario";
    let real = [&fmus.plant.real, &fmus.tracker.real, &fmus.trajectory.real];
    let fixture = [
        &fmus.plant.fixture,
        &fmus.tracker.fixture,
        &fmus.trajectory.fixture,
    ];
    let (mut real_walls, mut fixture_walls, mut errors) = (Vec::new(), Vec::new(), Vec::new());
    tracking_run(real, 20.0, 0.0);
    for _ in 0..effort.scenario_runs {
        let (wall, error) = tracking_run(real, 20.0, 0.0);
        real_walls.push(wall);
        errors.push(error);
        fixture_walls.push(tracking_run(fixture, 20.0, 0.0).0);
    }
    let real_wall = Summary::of(&real_walls);
    let fixture_wall = Summary::of(&fixture_walls);
    rows.summary(
        section,
        "tracking, 20 s (20,000 steps), our FMUs: wall time",
        "ms",
        real_wall.scaled(1e3),
    );
    rows.summary(
        section,
        "tracking, 20 s, no-work fixtures: wall time",
        "ms",
        fixture_wall.scaled(1e3),
    );
    rows.summary(
        section,
        "tracking: wall time per communication step, our FMUs",
        "ns",
        real_wall.scaled(1e9 / 20_000.0),
    );
    rows.summary(
        section,
        "tracking: ratio of our FMUs to the fixtures",
        "x",
        ratio(real_wall, fixture_wall),
    );
    let rtf = Summary::of(&real_walls.iter().map(|w| 20.0 / w).collect::<Vec<_>>());
    rows.target(
        section,
        "tracking: real-time factor, our FMUs",
        "x real time",
        rtf,
        ">= 20,000x",
        rtf.median >= 20_000.0,
    );
    let rtf_fixture = Summary::of(&fixture_walls.iter().map(|w| 20.0 / w).collect::<Vec<_>>());
    rows.summary(
        section,
        "tracking: real-time factor, no-work fixtures",
        "x real time",
        rtf_fixture,
    );
    rows.value(
        section,
        "tracking: |e| at 20 s (the run tracks: the paper's Fig. 5)",
        "m",
        Summary::of(&errors).median,
    );
    eprintln!("scenario: done");

    // Threads: N independent tracking scenarios on N threads, 100 s each (swing damping on,
    // as for the long runs below) so that a run is long against the scheduler's time slices.
    let section = "threads";
    let thread_steps = 100_000usize;
    // The thread counts take turns within each repetition, so that a change of the machine's
    // load hits all of them alike; the speed-up is the median of the per-repetition ratios.
    // The machine's own scaling is measured alongside: the compute floor's RK4 loop (no FMI,
    // no memory traffic) on the same thread counts, in the same repetitions.
    let counts = [1usize, 2, 4, 8];
    let mut throughputs = vec![Vec::new(); counts.len()];
    let mut machine = vec![Vec::new(); counts.len()];
    for _ in 0..effort.scenario_runs.min(5) {
        for (k, &threads) in counts.iter().enumerate() {
            throughputs[k].push(threads_throughput(real, threads, thread_steps));
            machine[k].push(floor_threads_throughput(threads, 4 * thread_steps));
        }
    }
    for (k, &threads) in counts.iter().enumerate() {
        rows.summary(
            section,
            &format!("{threads} thread(s), one 100 s tracking scenario each: throughput"),
            "steps/s",
            Summary::of(&throughputs[k]),
        );
        if threads == 1 {
            continue;
        }
        let paired: Vec<f64> = throughputs[k]
            .iter()
            .zip(&throughputs[0])
            .map(|(n, one)| n / one)
            .collect();
        let speedup = Summary::of(&paired);
        let what = format!("{threads} threads: throughput / 1 thread (paired by repetition)");
        if threads == 2 {
            rows.target(
                section,
                &what,
                "x",
                speedup,
                ">= 1.8x",
                speedup.median >= 1.8,
            );
        } else {
            rows.summary(section, &what, "x", speedup);
        }
        let machine_paired: Vec<f64> = machine[k]
            .iter()
            .zip(&machine[0])
            .map(|(n, one)| n / one)
            .collect();
        rows.summary(
            section,
            &format!(
                "{threads} threads, the machine itself: compute-floor RK4 loop, throughput / 1 thread"
            ),
            "x",
            Summary::of(&machine_paired),
        );
    }
    eprintln!("threads: done");

    // Cost against simulated time.
    let section = "horizon";
    let mut points = Vec::new();
    let mut per_step = Vec::new();
    let mut horizons = vec![10.0, 100.0];
    if effort.long_horizon > 100.0 {
        horizons.push(effort.long_horizon);
    }
    // Horizons take turns within each repetition (the longest only in the first
    // `long_runs`), so that a change of the machine's load hits all of them alike.
    let mut walls = vec![Vec::new(); horizons.len()];
    for repetition in 0..effort.scenario_runs.min(5) {
        for (k, &horizon) in horizons.iter().enumerate() {
            if horizon > 100.0 && repetition >= effort.long_runs {
                continue;
            }
            walls[k].push(tracking_run(real, horizon, LONG_RUN_SWING_DAMPING).0);
        }
    }
    for (horizon, walls) in horizons.into_iter().zip(walls) {
        let wall = Summary::of(&walls);
        rows.summary(
            section,
            &format!("tracking, {horizon} s: wall time"),
            "ms",
            wall.scaled(1e3),
        );
        let ns = wall.scaled(1e9 * H / horizon);
        rows.summary(
            section,
            &format!("tracking, {horizon} s: wall time per communication step"),
            "ns",
            ns,
        );
        points.push((horizon, wall.median));
        per_step.push(ns.median);
    }
    let (intercept, slope) = fit_line(&points);
    let spread = per_step.iter().cloned().fold(f64::MIN, f64::max)
        / per_step.iter().cloned().fold(f64::MAX, f64::min);
    rows.value(
        section,
        "least-squares fit: wall = a + b T: a (fixed cost)",
        "ms",
        intercept * 1e3,
    );
    rows.value(
        section,
        "least-squares fit: b (cost per simulated second)",
        "ms/s",
        slope * 1e3,
    );
    rows.target(
        section,
        "largest / smallest wall time per step over the horizons",
        "x",
        Summary {
            median: spread,
            min: spread,
            max: spread,
            n: 1,
        },
        "linear: <= 1.15x",
        spread <= 1.15,
    );
    eprintln!("horizon: done");

    // .so sizes (the .fmu sizes are measured by bench.sh's report).
    for pair in fmus.pairs() {
        for fmu in [&pair.real, &pair.fixture] {
            let size = std::fs::metadata(&fmu.library.path)
                .map(|m| m.len())
                .unwrap_or(0);
            rows.value("sizes", &format!("{}.so", fmu.id), "B", size as f64);
        }
    }
    write_rows(out, rows)
}

/// The tracking scenario, untimed: `build-scripts/bench.sh` runs it under valgrind with two
/// step counts and compares the heap summaries (equal allocation counts: no allocation per
/// step).
fn alloc_check(steps: usize) -> Result<(), String> {
    let fmus = Fmus::load()?;
    let mut scenario = Tracking::new(
        &fmus.plant.real,
        &fmus.tracker.real,
        &fmus.trajectory.real,
        "",
        LONG_RUN_SWING_DAMPING,
    );
    scenario.run(1)?;
    scenario.run(steps)?;
    println!("alloc-check: {} steps done", steps + 1);
    Ok(())
}

/// A loop to run under a sampling profiler (`perf record -e cpu-clock`) for `seconds`.
fn profile(kind: &str, seconds: f64) -> Result<(), String> {
    let fmus = Fmus::load()?;
    let until = Instant::now() + std::time::Duration::from_secs_f64(seconds);
    let mut rounds = 0u64;
    match kind {
        "scenario" | "scenario-fixtures" => {
            let set = if kind == "scenario" {
                [&fmus.plant.real, &fmus.tracker.real, &fmus.trajectory.real]
            } else {
                [
                    &fmus.plant.fixture,
                    &fmus.tracker.fixture,
                    &fmus.trajectory.fixture,
                ]
            };
            let mut scenario = Tracking::new(set[0], set[1], set[2], "", LONG_RUN_SWING_DAMPING);
            while Instant::now() < until {
                scenario.run(1000)?;
                rounds += 1000;
            }
        }
        "overhead" | "get18" | "set27" => {
            let (pair, id) = if kind == "set27" {
                (&fmus.tracker, "ToolTipTracker")
            } else {
                (&fmus.plant, "QuadrotorTool")
            };
            let instance = instance_for(&pair.fixture, id);
            let raw = Raw::of(&instance);
            let s = signals(id);
            let (inputs, outputs) = (vrs(&pair.fixture, s.inputs), vrs(&pair.fixture, s.outputs));
            let input_values = input_values(id, inputs.len());
            let mut out = vec![0.0; outputs.len()];
            let mut t = 0.0;
            let mut bad = 0;
            while Instant::now() < until {
                for _ in 0..10_000 {
                    match kind {
                        "overhead" => {
                            bad |= raw.step(t, H);
                            t += H;
                            bad |= raw.get(&outputs[..3], &mut out[..3]);
                        }
                        "get18" => bad |= raw.get(&outputs, &mut out),
                        _ => bad |= raw.set(&inputs, &input_values),
                    }
                }
                rounds += 10_000;
            }
            assert_eq!(bad, 0);
        }
        other => {
            return Err(format!(
                "unknown profile loop {other}: scenario, scenario-fixtures, overhead, get18, set27"
            ));
        }
    }
    println!("profile {kind}: {rounds} rounds");
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match args.as_slice() {
        ["pack", shared_objects, out] => {
            quadtool_bench::pack::package_fixtures(Path::new(shared_objects), Path::new(out)).map(|paths| {
                for p in paths {
                    println!("packaged {}", p.display());
                }
            })
        }
        ["native", out] => native(&PathBuf::from(out), FULL),
        ["memory", out] => memory(Path::new(out)),
        ["native", out, "--quick"] => native(&PathBuf::from(out), QUICK),
        ["profile", kind, seconds] => seconds
            .parse()
            .map_err(|e| format!("seconds: {e}"))
            .and_then(|s| profile(kind, s)),
        ["alloc-check", steps] => steps
            .parse()
            .map_err(|e| format!("steps: {e}"))
            .and_then(alloc_check),
        _ => Err("usage: quadtool-bench pack <so-dir> <out-dir> | native <out.json> [--quick] | alloc-check <steps> | profile <loop> <seconds>".to_owned()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("quadtool-bench: {message}");
            ExitCode::FAILURE
        }
    }
}
