//! Section "sweep": the sweeps' engine (`ssp-master`, fmu-src/ssp-master) running the tracking
//! scenario's SSP file, per communication step, beside the compute floor of the plant
//! measured in the same run (each repetition times one run of each, back to back). Both in
//! the thread's CPU time as well as in wall time: on a shared machine a 100 ms run is
//! preempted where a 3 ms floor loop mostly is not, and CPU time leaves the preemption out.

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use quadtool_bench::floor;
use quadtool_bench::stats::Summary;

use crate::measure::{Rows, ratio, thread_cpu_seconds};
use crate::{Effort, H};

const SECTION: &str = "sweep";
/// Simulated time of one run, s.
const HORIZON: f64 = 20.0;

/// `ssp`: the tracking scenario's SSP file, written by build-scripts/bench.sh with the
/// scenario runner; without it the section says so and measures nothing.
pub fn section(ssp: &Path, effort: Effort, rows: &mut Rows) -> Result<(), String> {
    if !ssp.is_file() {
        eprintln!(
            "sweep: {} missing (build-scripts/bench.sh writes it): section skipped",
            ssp.display()
        );
        return Ok(());
    }
    let system = ssp_master::ssp::read(ssp).map_err(|e| e.to_string())?;
    let steps = (HORIZON / H).round() as usize;
    let f = floor::Plant::new(9.81, [0.0; 3], [0.0; 3], [0.0; 3]);
    let mut state = floor::initial_state();
    let (mut engine, mut engine_cpu, mut compute_floor) = (Vec::new(), Vec::new(), Vec::new());
    let per_step = |seconds: f64| seconds * 1e9 / steps as f64;
    for _ in 0..effort.scenario_runs {
        let cpu = thread_cpu_seconds();
        for _ in 0..steps {
            state = f.rk4_step(black_box(&state), H);
        }
        compute_floor.push(per_step(thread_cpu_seconds() - cpu));
        let (start, cpu) = (Instant::now(), thread_cpu_seconds());
        let outcome = ssp_master::run_system(&system, Some(HORIZON)).map_err(|e| e.to_string())?;
        engine_cpu.push(per_step(thread_cpu_seconds() - cpu));
        engine.push(per_step(start.elapsed().as_secs_f64()));
        if outcome.status != ssp_master::Status::Complete || outcome.rows != steps + 1 {
            return Err(format!(
                "ssp-master: the tracking run ended {} after {} rows: {}",
                outcome.status.as_str(),
                outcome.rows,
                outcome.message
            ));
        }
        black_box(outcome.values);
    }
    black_box(state);
    let (engine, engine_cpu, compute_floor) = (
        Summary::of(&engine),
        Summary::of(&engine_cpu),
        Summary::of(&compute_floor),
    );
    let outputs: usize = system.components.iter().map(|c| c.outputs.len()).sum();
    let run = format!(
        "ssp-master, tracking SSP, 20 s (import, instantiate, initialize, {steps} Jacobi steps of {} FMUs, \
         all {outputs} outputs recorded)",
        system.components.len()
    );
    rows.summary(
        SECTION,
        "compute floor: plain RK4 step of the plant ([f64; 13], no FMI), thread CPU time, same run",
        "ns",
        compute_floor,
    );
    rows.summary(
        SECTION,
        &format!("{run}: thread CPU time per communication step"),
        "ns",
        engine_cpu,
    );
    rows.summary(
        SECTION,
        &format!("{run}: wall time per communication step"),
        "ns",
        engine,
    );
    rows.target(
        SECTION,
        "ssp-master per communication step / compute floor (thread CPU time)",
        "x",
        ratio(engine_cpu, compute_floor),
        "<= 10",
        engine_cpu.median / compute_floor.median <= 10.0,
    );
    Ok(())
}
