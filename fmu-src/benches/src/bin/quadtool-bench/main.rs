//! The native benchmark driver. It loads the built shared objects with `dlopen` (through the
//! project's importer, `fmu-host`), times them through the C ABI against the no-work
//! fixture FMUs and the compute floor in the same run, and writes its figures as JSON.
//!
//! ```text
//! quadtool-bench pack <shared-object-dir> <out-dir>   package the fixture FMUs (bench-only dir)
//! quadtool-bench native <out.json> [--quick]          every native figure
//! quadtool-bench fast-path <out.json> [--quick]       sections "floor" and "sweep" only (no fixtures)
//! quadtool-bench alloc-check <steps>                  the tracking scenario, untimed (for valgrind)
//! quadtool-bench profile <loop> <seconds>             a loop to profile (perf record)
//! ```
//!
//! Every figure is the median of repeated runs with their range. Hot loops call the raw C
//! function pointers with preallocated arrays: nothing is allocated or searched on the
//! driver's side. One module per section of the table: [`memory`], [`dostep`], [`values`]
//! (with "cycle" and "overhead"), [`compute_floor`], [`scenario`], [`threads`], [`horizon`],
//! [`sweep_engine`];
//! "sizes" is here.

mod compute_floor;
mod dostep;
mod fmus;
mod horizon;
mod measure;
mod memory;
mod scenario;
mod sweep_engine;
mod threads;
mod values;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use fmus::{Fmus, Raw, input_values, instance_for, signals, vrs};
use measure::Rows;
use scenario::{LONG_RUN_SWING_DAMPING, tracking};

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

fn native(out: &Path, effort: Effort) -> Result<(), String> {
    let fmus = Fmus::load()?;
    let mut rows = Rows(Vec::new());
    memory::section(out, &mut rows)?;
    eprintln!("memory: done");
    let plant_step = dostep::section(&fmus, effort, &mut rows);
    eprintln!("fmi2DoStep: done");
    values::section(&fmus, effort, &mut rows);
    eprintln!("values: done");
    compute_floor::section(&fmus.plant().real, effort, plant_step, &mut rows);
    eprintln!("floor: done");
    scenario::section(&fmus, effort, &mut rows);
    eprintln!("scenario: done");
    threads::section(&fmus, effort, &mut rows);
    eprintln!("threads: done");
    horizon::section(&fmus, effort, &mut rows);
    eprintln!("horizon: done");
    sweep_engine::section(&tracking_ssp(out), effort, &mut rows)?;
    eprintln!("sweep: done");
    // .so sizes (the .fmu sizes are measured by bench.sh's report).
    for pair in fmus.pairs() {
        for fmu in [&pair.real, &pair.fixture] {
            let size = std::fs::metadata(&fmu.library.path)
                .map(|m| m.len())
                .unwrap_or(0);
            rows.value("sizes", &format!("{}.so", fmu.id), "B", size as f64);
        }
    }
    rows.write(out)
}

/// The tracking SSP that build-scripts/bench.sh writes beside the output.
fn tracking_ssp(out: &Path) -> PathBuf {
    out.with_file_name("ssp").join("tracking.ssp")
}

/// The sections of the fast path only (issue 13), which need no fixture: the plant's
/// `fmi2DoStep` and `fmi2DoStep` + `fmi2GetReal` against the compute floor, and the sweeps'
/// engine against it.
fn fast_path(out: &Path, effort: Effort) -> Result<(), String> {
    let plant = fmu_host::Fmu::load("QuadrotorTool")?;
    let mut rows = Rows(Vec::new());
    let hovering = fmus::instantiate(
        &plant,
        "plant",
        &[("max_internal_step", 1e-3), ("lambda", 9.81)],
    );
    let raw = Raw::of(&hovering);
    let mut t_probe = 0.0;
    let iterations = measure::calibrate(effort.batch_seconds, || {
        std::hint::black_box(raw.step(t_probe, H));
        t_probe += H;
    });
    let plant_step = measure::time_steps_from(raw, effort, iterations, t_probe, "QuadrotorTool");
    compute_floor::section(&plant, effort, plant_step, &mut rows);
    eprintln!("floor: done");
    sweep_engine::section(&tracking_ssp(out), effort, &mut rows)?;
    eprintln!("sweep: done");
    rows.write(out)
}

/// The tracking scenario, untimed: `build-scripts/bench.sh` runs it under valgrind with two
/// step counts and compares the heap summaries (equal allocation counts: no allocation per
/// step).
fn alloc_check(steps: usize) -> Result<(), String> {
    let fmus = Fmus::load()?;
    let mut scenario = tracking(&fmus.tracking_set(false), "alloc", LONG_RUN_SWING_DAMPING);
    scenario.advance(1);
    scenario.advance(steps);
    println!("alloc-check: {} steps done", steps + 1);
    Ok(())
}

/// A loop to run under a sampling profiler (`perf record -e cpu-clock`) for `seconds`.
fn profile(kind: &str, seconds: f64) -> Result<(), String> {
    let until = Instant::now() + std::time::Duration::from_secs_f64(seconds);
    let mut rounds = 0u64;
    // The plant's own communication step (section "floor"), which needs no fixture.
    if let Some(signal_list) = match kind {
        "step-read-y" => Some(&["y"][..]),
        "step-read18" => Some(signals("QuadrotorTool").outputs),
        _ => None,
    } {
        let plant = fmu_host::Fmu::load("QuadrotorTool")?;
        let hovering = fmus::instantiate(
            &plant,
            "plant",
            &[("max_internal_step", 1e-3), ("lambda", 9.81)],
        );
        let raw = Raw::of(&hovering);
        let outputs = vrs(&plant, signal_list);
        let mut values = vec![0.0; outputs.len()];
        let (mut t, mut bad) = (0.0, 0);
        while Instant::now() < until {
            for _ in 0..10_000 {
                bad |= raw.step(t, H);
                t += H;
                bad |= raw.get(&outputs, &mut values);
            }
            rounds += 10_000;
        }
        assert_eq!(bad, 0);
        println!("profile {kind}: {rounds} rounds");
        return Ok(());
    }
    let fmus = Fmus::load()?;
    match kind {
        "scenario" | "scenario-fixtures" => {
            let set = fmus.tracking_set(kind == "scenario-fixtures");
            let mut scenario = tracking(&set, "profile", LONG_RUN_SWING_DAMPING);
            while Instant::now() < until {
                scenario.advance(1000);
                rounds += 1000;
            }
        }
        "overhead" | "get18" | "set27" => {
            let (pair, id) = if kind == "set27" {
                (fmus.pair("ToolTipTracker"), "ToolTipTracker")
            } else {
                (fmus.plant(), "QuadrotorTool")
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
                "unknown profile loop {other}: scenario, scenario-fixtures, overhead, get18, set27, step-read-y, step-read18"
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
        ["memory", out] => memory::memory(Path::new(out)),
        ["native", out, "--quick"] => native(&PathBuf::from(out), QUICK),
        ["fast-path", out] => fast_path(Path::new(out), FULL),
        ["fast-path", out, "--quick"] => fast_path(Path::new(out), QUICK),
        ["profile", kind, seconds] => seconds
            .parse()
            .map_err(|e| format!("seconds: {e}"))
            .and_then(|s| profile(kind, s)),
        ["alloc-check", steps] => steps
            .parse()
            .map_err(|e| format!("steps: {e}"))
            .and_then(alloc_check),
        _ => Err("usage: quadtool-bench pack <so-dir> <out-dir> | native <out.json> [--quick] | fast-path <out.json> [--quick] | alloc-check <steps> | profile <loop> <seconds>".to_owned()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("quadtool-bench: {message}");
            ExitCode::FAILURE
        }
    }
}
