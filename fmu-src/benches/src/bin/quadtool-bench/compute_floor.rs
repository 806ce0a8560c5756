//! Section "floor": the compute floor of the plant (a plain RK4 step, and the model core's
//! `plant::advance`) beside its `fmi2DoStep`.

use std::hint::black_box;

use quadtool_bench::floor;
use quadtool_bench::stats::{Summary, time_per_call};
use quadtool_core::plant::{self, PlantInputs, PlantParameters, PlantState};

use crate::measure::{Rows, calibrate, ratio};
use crate::{Effort, H};

const SECTION: &str = "floor";

/// `plant_step`: the plant's `fmi2DoStep` with one sub-step, from section "dostep".
pub fn section(effort: Effort, plant_step: Summary, rows: &mut Rows) {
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
    rows.target(
        SECTION,
        "QuadrotorTool fmi2DoStep / compute floor",
        "x",
        ratio(plant_step, floor_s),
        "<= 1.5",
        plant_step.median / floor_s.median <= 1.5,
    );
    rows.target(
        SECTION,
        "QuadrotorTool fmi2DoStep, 1 sub-step",
        "ns",
        plant_step,
        "< 1000 ns",
        plant_step.median < 1000.0,
    );
}
