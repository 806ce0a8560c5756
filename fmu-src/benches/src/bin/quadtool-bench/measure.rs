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

/// This thread's CPU time, s: on a shared machine it leaves out the time the thread waits
/// preempted, which wall time counts.
pub fn thread_cpu_seconds() -> f64 {
    let mut now = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `now` is a valid, writable timespec for the call's duration, and
    // CLOCK_THREAD_CPUTIME_ID is a clock every Linux supports.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    assert_eq!(status, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    now.tv_sec as f64 + now.tv_nsec as f64 * 1e-9
}

/// Loops timed side by side: each run times `iterations` calls of every body in turn (in
/// the thread's CPU time), so that a change of the machine's load falls on all of them alike.
/// After one warm-up run, `runs` runs; returns the nanoseconds per call of each body in each
/// run, `[body][run]`.
pub fn time_interleaved<const K: usize>(
    runs: usize,
    iterations: usize,
    mut bodies: [&mut dyn FnMut(); K],
) -> [Vec<f64>; K] {
    let mut samples: [Vec<f64>; K] = std::array::from_fn(|_| Vec::with_capacity(runs));
    for run in 0..=runs {
        for (body, samples) in bodies.iter_mut().zip(samples.iter_mut()) {
            let start = thread_cpu_seconds();
            for _ in 0..iterations {
                body();
            }
            let per_call = (thread_cpu_seconds() - start) * 1e9 / iterations as f64;
            if run > 0 {
                samples.push(per_call);
            }
        }
    }
    samples
}

/// The ratio `a / b` of runs measured side by side ([`time_interleaved`]): its median over
/// the runs and their range.
pub fn paired_ratio(a: &[f64], b: &[f64]) -> Summary {
    let ratios: Vec<f64> = a.iter().zip(b).map(|(a, b)| a / b).collect();
    Summary::of(&ratios)
}
