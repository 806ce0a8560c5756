//! Section "horizon": the cost of the tracking scenario against simulated time.

use quadtool_bench::stats::{Summary, fit_line};

use crate::fmus::Fmus;
use crate::measure::Rows;
use crate::scenario::{LONG_RUN_SWING_DAMPING, tracking_run};
use crate::{Effort, H};

const SECTION: &str = "horizon";

pub fn section(fmus: &Fmus, effort: Effort, rows: &mut Rows) {
    let real = fmus.tracking_set(false);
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
            walls[k].push(tracking_run(&real, horizon, LONG_RUN_SWING_DAMPING).0);
        }
    }
    for (horizon, walls) in horizons.into_iter().zip(walls) {
        let wall = Summary::of(&walls);
        rows.summary(
            SECTION,
            &format!("tracking, {horizon} s: wall time"),
            "ms",
            wall.scaled(1e3),
        );
        let ns = wall.scaled(1e9 * H / horizon);
        rows.summary(
            SECTION,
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
        SECTION,
        "least-squares fit: wall = a + b T: a (fixed cost)",
        "ms",
        intercept * 1e3,
    );
    rows.value(
        SECTION,
        "least-squares fit: b (cost per simulated second)",
        "ms/s",
        slope * 1e3,
    );
    rows.target(
        SECTION,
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
}
