//! Section "scenario": the tracking scenario (Fig. 5; docs/design.md, section 5) from a
//! native loop, our FMUs against the no-work fixtures. The master is the host's closed loop,
//! `fmu_host::sim::Loop`: at each communication point it reads the plant's and the
//! trajectory's outputs into one buffer, hands it to the tracker in one `fmi2SetReal`, reads
//! the tracker's command, gives it to the plant and steps all three.

use std::time::Instant;

use fmu_host::sim::{FmuSet, Loop, Scenario};
use quadtool_bench::stats::Summary;

use crate::fmus::{Fmus, vrs};
use crate::measure::{Rows, ratio};
use crate::{Effort, H};

const SECTION: &str = "scenario";

/// The paper's law leaves the pendulum-like internal mode undamped: with the scenario's 3 %
/// model error it is pumped up until the plant reports an escape at about 50 s
/// (docs/design.md, section 2.4).
/// Runs longer than the paper's 20 s switch on the tracker's swing damping `c` (beyond the
/// paper; the same work per step: one more 3-vector term), which keeps the motion bounded.
pub const LONG_RUN_SWING_DAMPING: f64 = 1.0;

/// The tracking scenario over `fmus` (by role), initialized; `swing_damping` 0 is the
/// paper's law.
pub fn tracking(fmus: &FmuSet, tag: &str, swing_damping: f64) -> Loop {
    Loop::with_parameters(
        Scenario::Tracking,
        fmus,
        tag,
        &[("ToolTipTracker", "swing_damping", swing_damping)],
    )
}

/// Wall time of a whole run of the tracking scenario over `horizon` s: instantiate,
/// initialize, step, free. Also returns `|e|` at the end.
pub fn tracking_run(fmus: &FmuSet, horizon: f64, swing_damping: f64) -> (f64, f64) {
    let steps = (horizon / H).round() as usize;
    let start = Instant::now();
    let mut scenario = tracking(fmus, "bench", swing_damping);
    scenario.advance(steps);
    let tracker = scenario.instance("ToolTipTracker");
    let e = tracker.reals(&vrs(tracker.fmu(), &["e"]));
    let error = e.iter().map(|x| x * x).sum::<f64>().sqrt();
    drop(scenario);
    (start.elapsed().as_secs_f64(), error)
}

pub fn section(fmus: &Fmus, effort: Effort, rows: &mut Rows) {
    let (real, fixture) = (fmus.tracking_set(false), fmus.tracking_set(true));
    let (mut real_walls, mut fixture_walls, mut errors) = (Vec::new(), Vec::new(), Vec::new());
    tracking_run(&real, 20.0, 0.0);
    for _ in 0..effort.scenario_runs {
        let (wall, error) = tracking_run(&real, 20.0, 0.0);
        real_walls.push(wall);
        errors.push(error);
        fixture_walls.push(tracking_run(&fixture, 20.0, 0.0).0);
    }
    let real_wall = Summary::of(&real_walls);
    let fixture_wall = Summary::of(&fixture_walls);
    rows.summary(
        SECTION,
        "tracking, 20 s (20,000 steps), our FMUs: wall time",
        "ms",
        real_wall.scaled(1e3),
    );
    rows.summary(
        SECTION,
        "tracking, 20 s, no-work fixtures: wall time",
        "ms",
        fixture_wall.scaled(1e3),
    );
    rows.summary(
        SECTION,
        "tracking: wall time per communication step, our FMUs",
        "ns",
        real_wall.scaled(1e9 / 20_000.0),
    );
    rows.summary(
        SECTION,
        "tracking: ratio of our FMUs to the fixtures",
        "x",
        ratio(real_wall, fixture_wall),
    );
    let rtf = Summary::of(&real_walls.iter().map(|w| 20.0 / w).collect::<Vec<_>>());
    rows.target(
        SECTION,
        "tracking: real-time factor, our FMUs",
        "x real time",
        rtf,
        ">= 20,000x",
        rtf.median >= 20_000.0,
    );
    let rtf_fixture = Summary::of(&fixture_walls.iter().map(|w| 20.0 / w).collect::<Vec<_>>());
    rows.summary(
        SECTION,
        "tracking: real-time factor, no-work fixtures",
        "x real time",
        rtf_fixture,
    );
    rows.value(
        SECTION,
        "tracking: |e| at 20 s (the run tracks: the paper's Fig. 5)",
        "m",
        Summary::of(&errors).median,
    );
}
