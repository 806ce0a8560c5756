//! Section "dostep": `fmi2DoStep` alone, each FMU against its no-work fixture.

use std::hint::black_box;

use fmu_host::Instance;
use quadtool_bench::stats::Summary;

use crate::fmus::{Fmus, Raw, instance_for, plant_with_step};
use crate::measure::{Rows, calibrate, ratio, time_steps, time_steps_from};
use crate::{Effort, H};

const SECTION: &str = "dostep";

/// Times `real` and `fixture` with as many calls per run as fill `effort.batch_seconds` on
/// the real FMU; returns the two figures.
fn do_step(
    label: &str,
    real: &Instance,
    fixture: &Instance,
    effort: Effort,
    rows: &mut Rows,
) -> (Summary, Summary) {
    let (r, f) = (Raw::of(real), Raw::of(fixture));
    let mut t_probe = 0.0;
    // Calibrate on the real FMU (the slower); the probe steps advance its time.
    let iterations = calibrate(effort.batch_seconds, || {
        black_box(r.step(t_probe, H));
        t_probe += H;
    });
    let real_s = time_steps_from(r, effort, iterations, t_probe, label);
    let fixture_s = time_steps(f, effort, iterations);
    rows.summary(SECTION, &format!("{label}: fmi2DoStep"), "ns", real_s);
    rows.summary(
        SECTION,
        &format!("{label}: no-work fixture fmi2DoStep"),
        "ns",
        fixture_s,
    );
    rows.summary(
        SECTION,
        &format!("{label}: ratio to the fixture"),
        "x",
        ratio(real_s, fixture_s),
    );
    (real_s, fixture_s)
}

/// The section; returns the plant's `fmi2DoStep` with one RK4 sub-step (for "floor").
pub fn section(fmus: &Fmus, effort: Effort, rows: &mut Rows) -> Summary {
    let mut plant_step = None;
    for (max_internal_step, label) in [
        (
            1e-3,
            "QuadrotorTool, max_internal_step = 1 ms (1 RK4 sub-step)",
        ),
        (
            1e-4,
            "QuadrotorTool, max_internal_step = 0.1 ms (10 RK4 sub-steps)",
        ),
    ] {
        let real = plant_with_step(fmus.plant(), max_internal_step, false);
        let fixture = plant_with_step(fmus.plant(), max_internal_step, true);
        let (s, _) = do_step(label, &real, &fixture, effort, rows);
        plant_step.get_or_insert(s);
    }
    // Every other FMU of the registry.
    for pair in fmus.pairs().iter().filter(|p| p.real.id != "QuadrotorTool") {
        let id = pair.real.id.clone();
        let real = instance_for(&pair.real, &id);
        let fixture = instance_for(&pair.fixture, &id);
        do_step(&id, &real, &fixture, effort, rows);
    }
    plant_step.expect("measured")
}
