//! Growth rates of the tracking loop's modes and which of them are the internal (pendulum) mode:
//! at hover (continuous and sampled), frozen along a solution, and Floquet exponents of a
//! periodic orbit.

use nalgebra::Complex;
use quadtool_core::closed_loop::{SampledLoop, TrackingLoop, TrackingState};

use crate::chart::{Chart, DIM, Deviation, LoopMatrix};
use crate::continuous::{ContinuousLoop, PeriodicOrbit};

/// The eigenvalues of a loop matrix (Schur decomposition), sorted by decreasing real part, then
/// by increasing imaginary part.
pub fn eigenvalues(a: &LoopMatrix) -> Vec<Complex<f64>> {
    let mut values: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
    values.sort_by(|x, y| y.re.total_cmp(&x.re).then(x.im.total_cmp(&y.im)));
    values
}

/// The Floquet exponent `ln(μ)/T` of a multiplier `μ`: its real part is the growth rate, 1/s;
/// its imaginary part is known only up to multiples of `2π/T`.
pub fn floquet_exponent(multiplier: Complex<f64>, period: f64) -> Complex<f64> {
    multiplier.ln() / period
}
/// Reorders `next` to follow `previous` (eigenvalues of a matrix that changed a little): the
/// globally closest pairs under `distance` are matched first, each element used once.
pub fn follow_by(
    previous: &[Complex<f64>],
    next: &[Complex<f64>],
    distance: impl Fn(&Complex<f64>, &Complex<f64>) -> f64,
) -> Vec<Complex<f64>> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(previous.len() * next.len());
    for (i, p) in previous.iter().enumerate() {
        for (j, q) in next.iter().enumerate() {
            pairs.push((distance(p, q), i, j));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut taken_previous = vec![false; previous.len()];
    let mut taken_next = vec![false; next.len()];
    let mut out = vec![Complex::new(f64::NAN, f64::NAN); previous.len()];
    for (_, i, j) in pairs {
        if !taken_previous[i] && !taken_next[j] {
            taken_previous[i] = true;
            taken_next[j] = true;
            out[i] = next[j];
        }
    }
    out
}

/// [`follow_by`] with the plain distance `|p − q|`.
pub fn follow(previous: &[Complex<f64>], next: &[Complex<f64>]) -> Vec<Complex<f64>> {
    follow_by(previous, next, |p, q| (p - q).norm())
}

/// Growth rates (eigenvalues of a Jacobian, or Floquet exponents) of the 15 modes of the loop,
/// and which four of them are the internal (pendulum) mode: the roll and pitch swing, two complex
/// pairs near `±i √(g/|d3|)` for `c = 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// The swing damping `c` of the loop, 1/s.
    pub swing_damping: f64,
    /// 1/s. For Floquet exponents the imaginary part is taken on the branch nearest the hover
    /// eigenvalue each one continues.
    pub values: Vec<Complex<f64>>,
    /// Indices into `values` of the internal mode.
    pub internal: [usize; 4],
}

impl Spectrum {
    pub fn internal_values(&self) -> [Complex<f64>; 4] {
        self.internal.map(|i| self.values[i])
    }

    /// The other eleven: tip loop (6), rate loop (3), yaw angle and yaw integral (0, 0).
    pub fn others(&self) -> Vec<Complex<f64>> {
        (0..self.values.len())
            .filter(|i| !self.internal.contains(i))
            .map(|i| self.values[i])
            .collect()
    }

    /// The largest real part of the internal mode, 1/s: `< 0` damped, `> 0` growing.
    pub fn internal_abscissa(&self) -> f64 {
        self.internal_values()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The internal mode's eigenvalue with the largest real part and `Im ≥ 0`.
    pub fn internal_leading(&self) -> Complex<f64> {
        let mut values = self.internal_values();
        values.sort_by(|x, y| y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im)));
        values[0]
    }

    /// The largest real part of all but the two neutral modes (the yaw angle and the yaw
    /// integral, exactly 0 at hover and along the saddle: `ẇ3^d = 0` feeds neither back), 1/s.
    /// The loop is locally asymptotically stable up to yaw when this is `< 0`.
    pub fn abscissa(&self) -> f64 {
        let mut real: Vec<f64> = self.values.iter().map(|z| z.re).collect();
        real.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
        real[2..].iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// `self`'s modes continued into `next` (the same loop changed a little): the internal mode
    /// keeps its indices.
    fn followed_by(&self, swing_damping: f64, next: &[Complex<f64>]) -> Self {
        Self {
            swing_damping,
            values: follow(&self.values, next),
            internal: self.internal,
        }
    }
}

/// The eigenvalues of the hover Jacobian of `closed_loop` (made to hold its path's centre) with
/// swing damping `c`. The internal mode is the branch that starts at the four eigenvalues nearest
/// `±i √(g/|d3|)` at `c = 0`, followed in steps of `c` of at most 0.05 1/s.
pub fn hover_spectrum(closed_loop: &TrackingLoop, c: f64) -> Spectrum {
    let base = closed_loop.holding();
    let spectrum_at = |c: f64| {
        let l = base.with_swing_damping(c);
        eigenvalues(&l.jacobian(0.0, &l.hover()))
    };
    let mut spectrum = internal_nearest(
        0.0,
        spectrum_at(0.0),
        base.pendulum_frequency(),
        base.plant.vehicle.tool_offset.z > 0.0,
    );
    let steps = (c.abs() / 0.05).ceil() as usize;
    for n in 1..=steps {
        let c_n = c * n as f64 / steps as f64;
        spectrum = spectrum.followed_by(c_n, &spectrum_at(c_n));
    }
    spectrum
}

/// Labels the four values nearest `±i omega` (a hanging pendulum, `d3 < 0`) or `±omega` (an
/// inverted one, `d3 > 0`: Prop. 2) as the internal mode.
fn internal_nearest(
    swing_damping: f64,
    values: Vec<Complex<f64>>,
    omega: f64,
    inverted: bool,
) -> Spectrum {
    let mut order: Vec<usize> = (0..values.len()).collect();
    let targets = if inverted {
        [Complex::new(omega, 0.0), Complex::new(-omega, 0.0)]
    } else {
        [Complex::new(0.0, omega), Complex::new(0.0, -omega)]
    };
    let distance = |z: &Complex<f64>| (z - targets[0]).norm().min((z - targets[1]).norm());
    order.sort_by(|&i, &j| distance(&values[i]).total_cmp(&distance(&values[j])));
    Spectrum {
        swing_damping,
        values,
        internal: [order[0], order[1], order[2], order[3]],
    }
}

/// The hover spectrum of the *sampled* loop: the exponents `ln(μ)/h` of the one-step map of
/// [`SampledLoop::step`] (the law held over each step `h`, as in the co-simulation),
/// labelled by continuation from the continuous loop's [`hover_spectrum`].
pub fn sampled_hover_spectrum(closed_loop: &TrackingLoop, c: f64, h: f64) -> Spectrum {
    let l = closed_loop.holding().with_swing_damping(c);
    let s = l.hover();
    let step = |state: &TrackingState| {
        l.step(0.0, state, h)
            .0
            .expect("a small step from hover does not escape")
    };
    let base = step(&s);
    let mut map = LoopMatrix::zeros();
    for j in 0..DIM {
        let epsilon = 1e-6;
        let mut delta = Deviation::zeros();
        delta[j] = epsilon;
        let ahead = step(&s.displaced(&delta)).deviation_from(&base);
        let behind = step(&s.displaced(&(-delta))).deviation_from(&base);
        map.set_column(j, &((ahead - behind) / (2.0 * epsilon)));
    }
    let exponents: Vec<Complex<f64>> = eigenvalues(&map).iter().map(|mu| mu.ln() / h).collect();
    hover_spectrum(closed_loop, c).followed_by(c, &exponents)
}

/// The frozen-time spectrum along a moving solution: the eigenvalues of [`ContinuousLoop::jacobian`]
/// at `(time, state)`, labelled by continuation from `hover` (the same loop's hover spectrum).
/// Frozen-time eigenvalues do not decide the stability of a time-varying loop; see
/// [`floquet_spectrum`].
pub fn frozen_spectrum(
    closed_loop: &TrackingLoop,
    time: f64,
    state: &TrackingState,
    hover: &Spectrum,
) -> Spectrum {
    let values = eigenvalues(&closed_loop.jacobian(time, state));
    hover.followed_by(closed_loop.law.swing_damping, &values)
}

/// The Floquet exponents of a periodic orbit, labelled by continuation from `hover` (the same
/// loop's hover spectrum): each multiplier `μ` is matched in growth rate and, modulo `2π/T`, in
/// frequency, and its exponent `ln(μ)/T` is put on the branch nearest the hover eigenvalue.
pub fn floquet_spectrum(orbit: &PeriodicOrbit, hover: &Spectrum) -> Spectrum {
    let period = orbit.period;
    let branch = std::f64::consts::TAU / period;
    let on_branch_near = |target: &Complex<f64>, mu: &Complex<f64>| {
        let z = floquet_exponent(*mu, period);
        let turns = ((target.im - z.im) / branch).round();
        Complex::new(z.re, z.im + turns * branch)
    };
    let multipliers = orbit.multipliers();
    let candidates: Vec<Complex<f64>> = multipliers.clone();
    let matched = follow_by(&hover.values, &candidates, |target, mu| {
        (on_branch_near(target, mu) - target).norm()
    });
    let values = hover
        .values
        .iter()
        .zip(&matched)
        .map(|(target, mu)| on_branch_near(target, mu))
        .collect();
    Spectrum {
        swing_damping: hover.swing_damping,
        values,
        internal: hover.internal,
    }
}
