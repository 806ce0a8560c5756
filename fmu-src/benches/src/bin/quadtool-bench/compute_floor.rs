//! Section "floor": the compute floor of the plant (a plain RK4 step, and the model core's
//! `plant::advance`) beside its `fmi2DoStep`, and beside one communication step of the plant
//! as a master sees it (`fmi2DoStep` + `fmi2GetReal` of its exchanged outputs), in one run.

use std::hint::black_box;

use quadtool_bench::floor;
use quadtool_bench::stats::{Summary, time_per_call};
use quadtool_core::plant::{self, PlantInputs, PlantParameters, PlantState};

use std::sync::Arc;

use fmi2_host::Fmu;

use crate::fmus::{Raw, instantiate, signals, vrs};
use crate::measure::{Rows, calibrate, ratio};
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
    rows.target(
        SECTION,
        "QuadrotorTool fmi2DoStep / compute floor",
        "x",
        ratio(plant_step, floor_s),
        "<= 1.5",
        plant_step.median / floor_s.median <= 1.5,
    );
    // The plant's communication step as a master makes it, measured right after the floor:
    // fmi2DoStep, then fmi2GetReal of what the scenarios read (y, y_dot, R, w).
    let hovering = instantiate(
        plant,
        "plant",
        &[("max_internal_step", 1e-3), ("lambda", 9.81)],
    );
    let raw = Raw::of(&hovering);
    let outputs = vrs(plant, signals("QuadrotorTool").outputs);
    let mut values = vec![0.0; outputs.len()];
    let (mut t, mut bad) = (0.0, 0);
    let step_and_read = time_per_call(effort.runs, n, || {
        bad |= raw.step(t, H);
        t += H;
        bad |= raw.get(&outputs, &mut values);
    });
    assert_eq!(
        bad, 0,
        "QuadrotorTool fmi2DoStep + fmi2GetReal did not return fmi2OK"
    );
    let label = format!(
        "QuadrotorTool fmi2DoStep + fmi2GetReal of {} outputs ({})",
        outputs.len(),
        signals("QuadrotorTool").outputs.join(", ")
    );
    rows.summary(SECTION, &label, "ns", step_and_read);
    rows.target(
        SECTION,
        &format!("{label} / compute floor"),
        "x",
        ratio(step_and_read, floor_s),
        "<= 1.5",
        step_and_read.median / floor_s.median <= 1.5,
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
