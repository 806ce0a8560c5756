//! The figures of merit of a sampled tracking run (issue 7): escape, tracking error, residual
//! swing, thrust.

use nalgebra::{DMatrix, Vector3};
use quadtool_core::closed_loop::{SampledLoop, TrackingLoop, TrackingState};
use quadtool_core::plant::PlantState;
use quadtool_core::so3::hat;
use quadtool_core::tracker::TrackerOutputs;

/// The figures of merit of a sampled tracking run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingRun {
    /// The run's length, s.
    pub duration: f64,
    /// `Some(t)`: the plant escaped at `t` (its last good time).
    pub escape_time: Option<f64>,
    /// RMS of `|e| = |y − y_d|` over the late window, m.
    pub late_rms_error: f64,
    /// Largest `|e|` over the late window, m.
    pub late_max_error: f64,
    /// Residual swing amplitude over the late window, m/s: the largest `|ẋ − ẏ − p(t)|`, where
    /// `p` is the least-squares fit of `ẋ − ẏ` by the saddle's harmonics 0…5 (`kω`): what is left
    /// is the free swing, not the motion the path forces.
    pub late_swing: f64,
    /// Largest `|ẋ − ẏ|` over the late window, forced part included, m/s.
    pub late_max_relative_speed: f64,
    /// Smallest thrust `λ` commanded over the run, N.
    pub least_thrust: f64,
    /// Smallest thrust over the late window, N.
    pub late_least_thrust: f64,
    /// The run ended upside down (`R33 < 0`) or still commanded `λ < 0` in the late window: it
    /// is bounded only because the vehicle turned over (the tool is then above the centre of
    /// mass), which a real quadrotor cannot do.
    pub flipped: bool,
    /// Start of the late window, s.
    pub late_start: f64,
}

/// Harmonics of the saddle's frequency fitted out of `ẋ − ẏ` before its residual is measured.
pub const FORCED_HARMONICS: usize = 5;

/// Runs the sampled loop (the co-simulation, step `h`) from rest with the tool tip at the path's
/// centre, for `duration`, and measures the late window `[duration − late_window, duration]`.
pub fn run_tracking(
    closed_loop: &TrackingLoop,
    duration: f64,
    late_window: f64,
    h: f64,
) -> TrackingRun {
    let late_start = duration - late_window;
    let d = closed_loop.plant.vehicle.tool_offset;
    let mut late: Vec<(f64, Vector3<f64>)> = Vec::new();
    let (mut sum_sq, mut count, mut max_error) = (0.0, 0usize, 0.0f64);
    let mut least_thrust = f64::INFINITY;
    let mut late_least_thrust = f64::INFINITY;
    let mut sample = |time: f64, state: &TrackingState, out: &TrackerOutputs| {
        least_thrust = least_thrust.min(out.thrust);
        if time >= late_start - 1e-9 {
            let error = out.tracking_error.norm();
            sum_sq += error * error;
            count += 1;
            max_error = max_error.max(error);
            late_least_thrust = late_least_thrust.min(out.thrust);
            let relative = state.plant.velocity - state.plant.tool_tip_velocity(&d);
            late.push((time, relative));
        }
    };
    let end = closed_loop.run(&closed_loop.start(), duration, h, &mut sample);
    // The last communication point ends the window.
    if let Ok(state) = &end {
        let time = (duration / h).round() * h;
        sample(time, state, &closed_loop.law_outputs(time, state));
    }
    let escape_time = end.as_ref().err().map(|escaped| escaped.time);
    let (late_swing, late_max_relative_speed) = if escape_time.is_none() {
        swing_amplitude(&late, closed_loop.path.omega)
    } else {
        (f64::NAN, f64::NAN)
    };
    TrackingRun {
        duration,
        escape_time,
        late_rms_error: if escape_time.is_none() {
            (sum_sq / count.max(1) as f64).sqrt()
        } else {
            f64::NAN
        },
        late_max_error: if escape_time.is_none() {
            max_error
        } else {
            f64::NAN
        },
        late_swing,
        late_max_relative_speed,
        least_thrust,
        late_least_thrust,
        flipped: end
            .is_ok_and(|state| state.plant.rotation()[(2, 2)] < 0.0 || late_least_thrust < 0.0),
        late_start,
    }
}

/// `(residual, max)` of a sampled vector signal: the largest norm of what is left after a
/// least-squares fit by harmonics `0…FORCED_HARMONICS` of `omega` (component by component), and
/// the largest norm of the signal itself.
pub fn swing_amplitude(samples: &[(f64, Vector3<f64>)], omega: f64) -> (f64, f64) {
    let basis = |t: f64| {
        let mut row = Vec::with_capacity(2 * FORCED_HARMONICS + 1);
        row.push(1.0);
        for j in 1..=FORCED_HARMONICS {
            let (s, c) = (j as f64 * omega * t).sin_cos();
            row.push(c);
            row.push(s);
        }
        row
    };
    let n = 2 * FORCED_HARMONICS + 1;
    let design = DMatrix::from_fn(samples.len(), n, |i, j| basis(samples[i].0)[j]);
    let values = DMatrix::from_fn(samples.len(), 3, |i, j| samples[i].1[j]);
    let normal = design.transpose() * &design;
    let fitted = match normal.cholesky() {
        Some(ch) => &design * ch.solve(&(design.transpose() * &values)),
        None => DMatrix::zeros(samples.len(), 3),
    };
    let residual = values.clone() - fitted;
    let norm_of_rows = |m: &DMatrix<f64>| {
        (0..m.nrows())
            .map(|i| m.row(i).norm())
            .fold(0.0f64, f64::max)
    };
    (norm_of_rows(&residual), norm_of_rows(&values))
}

/// The relative velocity of the centre of mass to the tool tip, `ẋ − ẏ = −R S(w) d` (Sec. 3), at
/// a state: what swing damping feeds back.
pub fn swing_velocity(state: &PlantState, tool_offset: &Vector3<f64>) -> Vector3<f64> {
    -(state.rotation() * hat(&state.angular_velocity) * tool_offset)
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadtool_core::test_support::{Rng, assert_close};

    #[test]
    fn swing_velocity_is_x_dot_minus_y_dot() {
        let mut rng = Rng::new(5);
        let d = Vector3::new(0.3, 0.0, -0.2);
        let s = rng.plant_state(2.0);
        assert_close(
            &swing_velocity(&s, &d),
            &(s.velocity - s.tool_tip_velocity(&d)),
            1e-15,
        );
    }

    #[test]
    fn swing_amplitude_ignores_the_forced_harmonics() {
        let forced = |t: f64| {
            Vector3::new(
                0.3 * t.cos() + 0.1,
                0.2 * (2.0 * t).sin(),
                0.05 * (3.0 * t).cos(),
            )
        };
        let samples: Vec<(f64, Vector3<f64>)> = (0..20_000)
            .map(|n| {
                let t = 40.0 + n as f64 * 1e-3;
                (
                    t,
                    forced(t) + Vector3::new(0.0, 0.02 * (7.0 * t).sin(), 0.0),
                )
            })
            .collect();
        let (residual, max) = swing_amplitude(&samples, 1.0);
        assert!((residual - 0.02).abs() < 2e-3, "{residual}");
        assert!(max > 0.3);
    }
}
