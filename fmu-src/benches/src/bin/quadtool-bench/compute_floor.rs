//! Section "floor": the compute floor of the plant (a plain RK4 step, and the model core's
//! `plant::advance`) beside its `fmi2DoStep`, and beside one communication step of the plant
//! as a master makes it (`fmi2DoStep` + `fmi2GetReal` of what it reads), in one run.

use std::cell::Cell;
use std::hint::black_box;

use quadtool_bench::floor;
use quadtool_bench::stats::{Summary, time_per_call};
use quadtool_core::plant::{self, PlantInputs, PlantParameters, PlantState};

use std::sync::Arc;

use fmu_host::Fmu;

use crate::fmus::{Raw, instantiate, signals, vrs};
use crate::measure::{Rows, calibrate, paired_ratio, time_interleaved};
use crate::{Effort, H};

const SECTION: &str = "floor";

/// `plant_step`: the plant's `fmi2DoStep` with one sub-step, from section "dostep"; `plant`:
/// the plant FMU (not its fixture).
pub fn section(plant: &Arc<Fmu>, effort: Effort, plant_step: Summary, rows: &mut Rows) {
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
        SECTION,
        "compute floor: plain RK4 step ([f64; 13], same equations, no FMI)",
        "ns",
        floor_s,
    );
    rows.summary(
        SECTION,
        "model core: plant::advance over 1 ms (1 sub-step + escape check, no FMI)",
        "ns",
        core_s,
    );
    rows.summary(
        SECTION,
        "QuadrotorTool fmi2DoStep, 1 sub-step (from above)",
        "ns",
        plant_step,
    );
    side_by_side(plant, effort, rows);
    rows.target(
        SECTION,
        "QuadrotorTool fmi2DoStep, 1 sub-step",
        "ns",
        plant_step,
        "< 1000 ns",
        plant_step.median < 1000.0,
    );
}

/// The plant's communication step as a master makes it, against the floor: `fmi2DoStep`
/// alone, then with `fmi2GetReal` of `y` (what issue 13 asks of it), then of everything the
/// scenarios read (`y`, `y_dot`, `R`, `w`), each run timing one batch of each of the four
/// loops in turn, in the thread's CPU time (on a shared machine the batches of one run see
/// the same load; the ratios are taken run by run).
fn side_by_side(plant: &Arc<Fmu>, effort: Effort, rows: &mut Rows) {
    let hovering = || {
        instantiate(
            plant,
            "plant",
            &[("max_internal_step", 1e-3), ("lambda", 9.81)],
        )
    };
    let (step_only, read_y, read_all) = (hovering(), hovering(), hovering());
    let y = vrs(plant, &["y"]);
    let exchanged = signals("QuadrotorTool").outputs;
    let all = vrs(plant, exchanged);
    let (mut y_values, mut all_values) = (vec![0.0; y.len()], vec![0.0; all.len()]);
    let f = floor::Plant::new(9.81, [0.0; 3], [0.0; 3], [0.0; 3]);
    let mut state = floor::initial_state();
    let mut compute_floor = || state = f.rk4_step(black_box(&state), H);
    // Any status but fmi2OK, from any of the three loops.
    let bad = Cell::new(0);
    let (mut t_step, mut t_y, mut t_all) = (0.0, 0.0, 0.0);
    let (raw_step, raw_y, raw_all) = (Raw::of(&step_only), Raw::of(&read_y), Raw::of(&read_all));
    let mut step = || {
        bad.set(bad.get() | raw_step.step(t_step, H));
        t_step += H;
    };
    let mut step_and_read_y = || {
        bad.set(bad.get() | raw_y.step(t_y, H));
        t_y += H;
        bad.set(bad.get() | raw_y.get(&y, &mut y_values));
    };
    let mut step_and_read_all = || {
        bad.set(bad.get() | raw_all.step(t_all, H));
        t_all += H;
        bad.set(bad.get() | raw_all.get(&all, &mut all_values));
    };
    // Calibrated on the slowest loop, which also warms the three instances' caches alike.
    let n = calibrate(effort.batch_seconds, &mut step_and_read_all);
    let [floor_ns, step_ns, y_ns, all_ns] = time_interleaved(
        effort.runs,
        n,
        [
            &mut compute_floor,
            &mut step,
            &mut step_and_read_y,
            &mut step_and_read_all,
        ],
    );
    assert_eq!(
        bad.get(),
        0,
        "QuadrotorTool fmi2DoStep + fmi2GetReal did not return fmi2OK"
    );
    black_box((state, y_values, all_values));
    let cpu = "thread CPU time";
    rows.summary(
        SECTION,
        &format!(
            "compute floor: plain RK4 step ([f64; 13], same equations, no FMI), {cpu}, side by side with the three below"
        ),
        "ns",
        Summary::of(&floor_ns),
    );
    let step_label = "QuadrotorTool fmi2DoStep, 1 sub-step";
    let y_label = format!(
        "QuadrotorTool fmi2DoStep + fmi2GetReal of {} outputs (y)",
        y.len()
    );
    let all_label = format!(
        "QuadrotorTool fmi2DoStep + fmi2GetReal of {} outputs ({})",
        all.len(),
        exchanged.join(", ")
    );
    for (label, ns) in [
        (step_label, &step_ns),
        (y_label.as_str(), &y_ns),
        (all_label.as_str(), &all_ns),
    ] {
        rows.summary(SECTION, &format!("{label}, {cpu}"), "ns", Summary::of(ns));
    }
    for (label, ns) in [
        (step_label, &step_ns),
        (y_label.as_str(), &y_ns),
        (all_label.as_str(), &all_ns),
    ] {
        let r = paired_ratio(ns, &floor_ns);
        rows.target(
            SECTION,
            &format!("{label} / compute floor ({cpu}, paired by run)"),
            "x",
            r,
            "<= 1.5",
            r.median <= 1.5,
        );
    }
}
