//! Measuring (calibrated batches of calls) and the rows of figures the driver writes.

use std::path::Path;
use std::time::Instant;

use quadtool_bench::stats::{Summary, time_per_call};
use serde_json::{Value, json};

use crate::fmus::Raw;
use crate::{Effort, H};

pub struct Rows(pub Vec<Value>);

impl Rows {
    pub fn summary(&mut self, section: &str, what: &str, unit: &str, s: Summary) {
        self.0.push(json!({
            "section": section, "what": what, "unit": unit,
            "median": s.median, "min": s.min, "max": s.max, "n": s.n,
        }));
    }

    pub fn value(&mut self, section: &str, what: &str, unit: &str, value: f64) {
        self.0
            .push(json!({"section": section, "what": what, "unit": unit, "median": value}));
    }

    /// A figure against a target: `met` says whether it is met.
    pub fn target(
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

    pub fn write(self, out: &Path) -> Result<(), String> {
        let text =
            serde_json::to_string_pretty(&Value::Array(self.0)).map_err(|e| e.to_string())?;
        std::fs::write(out, text).map_err(|e| format!("{}: {e}", out.display()))
    }
}

/// The ratio of two measured figures: the median of the ratio over runs is not defined
/// (independent runs), so it is the ratio of the medians, with the spread from the extremes.
pub fn ratio(a: Summary, b: Summary) -> Summary {
    Summary {
        median: a.median / b.median,
        min: a.min / b.max,
        max: a.max / b.min,
        n: a.n.min(b.n),
    }
}

/// `fmi2DoStep` of `raw`, `iterations` calls per run, from t = 0.
pub fn time_steps(raw: Raw, effort: Effort, iterations: usize) -> Summary {
    time_steps_from(raw, effort, iterations, 0.0, "fmi2DoStep")
}

/// `fmi2DoStep` of `raw` from `t`, `iterations` calls per run; `label` names a failure.
pub fn time_steps_from(
    raw: Raw,
    effort: Effort,
    iterations: usize,
    mut t: f64,
    label: &str,
) -> Summary {
    let mut bad = 0;
    let s = time_per_call(effort.runs, iterations, || {
        bad |= raw.step(t, H);
        t += H;
    });
    assert_eq!(bad, 0, "{label}: fmi2DoStep did not return fmi2OK");
    s
}

/// How many calls of `body` fill a run of `seconds`.
pub fn calibrate(seconds: f64, mut body: impl FnMut()) -> usize {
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
