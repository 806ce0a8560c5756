//! Medians and spreads of repeated measurements.

use std::hint::black_box;
use std::time::Instant;

/// A figure measured `n` times: its median and the range of the runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    pub median: f64,
    pub min: f64,
    pub max: f64,
    pub n: usize,
}

impl Summary {
    pub fn of(values: &[f64]) -> Summary {
        assert!(!values.is_empty(), "no measurement");
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        Summary {
            median,
            min: sorted[0],
            max: sorted[n - 1],
            n,
        }
    }

    /// Every run scaled by `factor`.
    pub fn scaled(self, factor: f64) -> Summary {
        let (a, b) = (self.min * factor, self.max * factor);
        Summary {
            median: self.median * factor,
            min: a.min(b),
            max: a.max(b),
            n: self.n,
        }
    }
}

/// Runs `batch` once to warm up, then `runs` times, each time `iterations` calls of `body`;
/// returns the nanoseconds per call of each run.
pub fn time_per_call(runs: usize, iterations: usize, mut body: impl FnMut()) -> Summary {
    let mut batch = || {
        let start = Instant::now();
        for _ in 0..iterations {
            body();
        }
        start.elapsed().as_secs_f64() * 1e9 / iterations as f64
    };
    black_box(batch());
    let samples: Vec<f64> = (0..runs).map(|_| batch()).collect();
    Summary::of(&samples)
}

/// Least-squares line `y = a + b x`; returns `(a, b)`.
pub fn fit_line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(sx, sy), (x, y)| (sx + x, sy + y));
    let (mx, my) = (sx / n, sy / n);
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(sxy, sxx), (x, y)| {
        (sxy + (x - mx) * (y - my), sxx + (x - mx) * (x - mx))
    });
    let b = sxy / sxx;
    (my - b * mx, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_and_range() {
        let s = Summary::of(&[3.0, 1.0, 2.0]);
        assert_eq!((s.median, s.min, s.max, s.n), (2.0, 1.0, 3.0, 3));
        assert_eq!(Summary::of(&[4.0, 1.0, 2.0, 3.0]).median, 2.5);
        let scaled = s.scaled(-1.0);
        assert_eq!((scaled.min, scaled.max), (-3.0, -1.0));
    }

    #[test]
    fn a_line_is_fitted_exactly() {
        let (a, b) = fit_line(&[(1.0, 3.0), (2.0, 5.0), (4.0, 9.0)]);
        assert!((a - 1.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12);
    }
}
