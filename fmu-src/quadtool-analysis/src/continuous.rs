//! The *continuous* tracking loop: the law re-evaluated at every RK4 stage, as if there were no
//! sampling, driving the core's plant dynamics (`plant::Dynamics`). Its flow, its linearisation
//! (Jacobian, monodromy) and its periodic orbits.

use nalgebra::{Complex, DMatrix, UnitQuaternion, Vector3};
use quadtool_core::closed_loop::{Escaped, TrackingLoop, TrackingState};
use quadtool_core::plant::{self, Dynamics, PlantInputs};
use quadtool_core::trajectory;

use crate::chart::{ATTITUDE, Chart, DIM, Deviation, LoopMatrix, deviation};
use crate::spectrum::eigenvalues;

/// The RK4 step of the continuous loop, s: the pendulum (7 rad/s), the tip loop and the rate loop
/// (`α` = 10 1/s) are all resolved to far below the finite-difference steps.
pub const CONTINUOUS_STEP: f64 = 1e-3;

/// The continuous loop of a [`TrackingLoop`] and what is computed from it.
pub trait ContinuousLoop {
    /// `√(g/|d3|)`, rad/s: the frequency of the undamped internal mode at hover (11) for
    /// `d3 < 0`, its growth rate for `d3 > 0`.
    fn pendulum_frequency(&self) -> f64;

    /// The period of the saddle, `2π/ω`, s.
    fn period(&self) -> f64;

    /// The continuous loop from `state` at `time` over `duration`, in equal steps of at most
    /// [`CONTINUOUS_STEP`]; stops like the plant (`plant::escape`) at a non-finite state or
    /// `|w|` above `max_angular_rate`.
    fn flow(
        &self,
        time: f64,
        state: &TrackingState,
        duration: f64,
    ) -> Result<TrackingState, Escaped>;

    /// `A(t) = ∂δ̇/∂δ` of the continuous loop at `(time, state)`: its linearisation there, by
    /// central differences. At an equilibrium its eigenvalues decide local stability; along a
    /// moving solution it is the frozen-time linearisation (a heuristic: see
    /// [`Self::monodromy`]).
    fn jacobian(&self, time: f64, state: &TrackingState) -> LoopMatrix;

    /// The hover equilibrium of [`TrackingLoop::holding`]: level, at rest, the tool tip at
    /// `center + (0, 0, (m − m̂) g / k)`. The steady offset is the price of the mass estimate:
    /// (8) asks for `λ = m̂ g − u3`, the plant needs `m g`, so `u3 = −k e3 = (m̂ − m) g`.
    /// Valid for a loop whose path holds (the state is an equilibrium only then).
    fn hover(&self) -> TrackingState;

    /// The monodromy matrix `∂φ_T(s)/∂s` of the continuous loop over `period` from `state` at
    /// `time` (central differences of the flow, in the chart). If `state` starts a periodic
    /// orbit its eigenvalues are the Floquet multipliers: the orbit is asymptotically stable when
    /// all (but the neutral ones) lie inside the unit circle.
    fn monodromy(
        &self,
        time: f64,
        state: &TrackingState,
        period: f64,
    ) -> Result<LoopMatrix, Escaped>;

    /// The periodic orbit of the continuous loop (period [`Self::period`]), by Newton's method on
    /// `φ_T(s) ⊖ s = 0` from `guess` at t = 0, with a least-squares step (SVD) because the
    /// monodromy has neutral directions (`ż3 = ẇ3^d = 0`: the yaw integral is a constant of the
    /// motion). Returns the orbit's start and its monodromy matrix.
    fn periodic_orbit(&self, guess: &TrackingState) -> Result<PeriodicOrbit, OrbitError>;

    /// A first guess at the saddle's periodic orbit: the tool tip on the path at t = 0, level,
    /// not turning. [`Self::periodic_orbit`] converges from it in a few Newton steps whenever
    /// the orbit is not violently unstable (the orbit tilts the vehicle by a few degrees).
    fn orbit_guess(&self) -> TrackingState;

    /// The saddle's periodic orbit of the continuous loop: Newton from [`Self::orbit_guess`],
    /// and if that fails, from the orbit of the same loop with more swing damping, continued
    /// back in steps of `c`.
    fn saddle_orbit(&self) -> Result<PeriodicOrbit, OrbitError>;
}

/// A periodic orbit of the continuous loop and its monodromy matrix.
#[derive(Clone, Copy, Debug)]
pub struct PeriodicOrbit {
    /// The state at t = 0 (and at every multiple of the period).
    pub start: TrackingState,
    pub period: f64,
    pub monodromy: LoopMatrix,
    /// `|φ_T(s) ⊖ s|` at the returned start.
    pub residual: f64,
    pub iterations: usize,
}

impl PeriodicOrbit {
    /// The Floquet multipliers `μ`, the eigenvalues of the monodromy matrix.
    pub fn multipliers(&self) -> Vec<Complex<f64>> {
        eigenvalues(&self.monodromy)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OrbitError {
    /// The loop escaped during a shooting run.
    Escaped(Escaped),
    NoConvergence {
        residual: f64,
    },
}

/// A point of the continuous loop's RK4: the plant's integration point (its quaternion a plain
/// 4-vector, renormalised after a step) and `∫ẇ^d dt`.
#[derive(Clone, Copy, Debug)]
struct LoopPoint {
    plant: plant::Point,
    rate_integral: Vector3<f64>,
}

/// The time derivative of a [`LoopPoint`].
#[derive(Clone, Copy, Debug)]
struct LoopRate {
    plant: plant::Rate,
    rate_integral: Vector3<f64>,
}

impl LoopPoint {
    fn from_state(s: &TrackingState) -> Self {
        Self {
            plant: plant::Point::from(&s.plant),
            rate_integral: s.rate_integral,
        }
    }

    fn moved(&self, rate: &LoopRate, h: f64) -> Self {
        Self {
            plant: self.plant.moved(&rate.plant, h),
            rate_integral: self.rate_integral + rate.rate_integral * h,
        }
    }

    fn state(&self) -> TrackingState {
        TrackingState {
            plant: self.plant.into_state(),
            rate_integral: self.rate_integral,
        }
    }
}

impl LoopRate {
    /// RK4's weighted mean `(k1 + 2 k2 + 2 k3 + k4) / 6`, as the plant's.
    fn rk4_mean(k: [Self; 4]) -> Self {
        let z = k.map(|k| k.rate_integral);
        Self {
            plant: plant::Rate::rk4_mean(k.map(|k| k.plant)),
            rate_integral: (z[0] + (z[1] + z[2]) * 2.0 + z[3]) * (1.0 / 6.0),
        }
    }
}

/// One classical RK4 step of length `h` from `start` at `time`, the rate at each stage given by
/// `rate(t, point)`.
fn rk4(
    time: f64,
    start: &LoopPoint,
    h: f64,
    rate: impl Fn(f64, &LoopPoint) -> LoopRate,
) -> LoopPoint {
    let k1 = rate(time, start);
    let k2 = rate(time + h / 2.0, &start.moved(&k1, h / 2.0));
    let k3 = rate(time + h / 2.0, &start.moved(&k2, h / 2.0));
    let k4 = rate(time + h, &start.moved(&k3, h));
    start.moved(&LoopRate::rk4_mean([k1, k2, k3, k4]), h)
}

/// The continuous loop's right-hand side: the law's outputs at the point drive the plant's
/// dynamics (1), (2), (4) and `ż = ẇ^d`.
fn loop_rate(closed_loop: &TrackingLoop, time: f64, point: &LoopPoint) -> LoopRate {
    let out = closed_loop.law_outputs(time, &point.state());
    let inputs = PlantInputs {
        thrust: out.thrust,
        torque: out.torque,
        ..PlantInputs::default()
    };
    LoopRate {
        plant: Dynamics::new(&closed_loop.plant, &inputs).rate(&point.plant),
        rate_integral: out.desired_angular_acceleration,
    }
}

/// The time derivative of a deviation `δ` from a solution passing through `base` at `time`,
/// exact (not linearised): `δ̇φ = w − exp(−S(δφ)) w₀` up to a factor `I + O(δφ)` whose first
/// order cancels in the central differences of [`ContinuousLoop::jacobian`].
fn deviation_rate(
    closed_loop: &TrackingLoop,
    time: f64,
    base: &TrackingState,
    delta: &Deviation,
) -> Deviation {
    let moved = base.displaced(delta);
    let r0 = loop_rate(closed_loop, time, &LoopPoint::from_state(base));
    let r = loop_rate(closed_loop, time, &LoopPoint::from_state(&moved));
    let e = UnitQuaternion::from_scaled_axis(delta.fixed_rows::<3>(ATTITUDE).into_owned());
    let w0 = base.plant.angular_velocity;
    deviation([
        r.plant.position - r0.plant.position,
        r.plant.velocity - r0.plant.velocity,
        moved.plant.angular_velocity - e.inverse_transform_vector(&w0),
        r.plant.angular_velocity - r0.plant.angular_velocity,
        r.rate_integral - r0.rate_integral,
    ])
}

impl ContinuousLoop for TrackingLoop {
    fn pendulum_frequency(&self) -> f64 {
        self.plant.vehicle.natural_frequency()
    }

    fn period(&self) -> f64 {
        std::f64::consts::TAU / self.path.omega.abs()
    }

    fn flow(
        &self,
        time: f64,
        state: &TrackingState,
        duration: f64,
    ) -> Result<TrackingState, Escaped> {
        let steps = (duration / CONTINUOUS_STEP).ceil().max(1.0) as usize;
        let h = duration / steps as f64;
        let mut point = LoopPoint::from_state(state);
        let mut last = *state;
        for n in 0..steps {
            let t = time + n as f64 * h;
            point = rk4(t, &point, h, |stage_time, p| loop_rate(self, stage_time, p));
            let next = point.state();
            if let Some(escape) = plant::escape(&next.plant, self.plant.max_angular_rate) {
                return Err(Escaped { time: t, escape });
            }
            point = LoopPoint::from_state(&next);
            last = next;
        }
        Ok(last)
    }

    fn jacobian(&self, time: f64, state: &TrackingState) -> LoopMatrix {
        let mut a = LoopMatrix::zeros();
        for j in 0..DIM {
            let step = 1e-6;
            let mut delta = Deviation::zeros();
            delta[j] = step;
            let ahead = deviation_rate(self, time, state, &delta);
            let behind = deviation_rate(self, time, state, &(-delta));
            a.set_column(j, &((ahead - behind) / (2.0 * step)));
        }
        a
    }

    fn hover(&self) -> TrackingState {
        let offset = (self.plant.vehicle.mass - self.law.vehicle.mass) * self.plant.vehicle.gravity
            / self.law.position_gain;
        TrackingState::at_rest(
            self.path.center + Vector3::new(0.0, 0.0, offset),
            &self.plant.vehicle.tool_offset,
        )
    }

    fn monodromy(
        &self,
        time: f64,
        state: &TrackingState,
        period: f64,
    ) -> Result<LoopMatrix, Escaped> {
        let end = self.flow(time, state, period)?;
        let mut m = LoopMatrix::zeros();
        for j in 0..DIM {
            let step = 1e-6;
            let mut delta = Deviation::zeros();
            delta[j] = step;
            let ahead = self.flow(time, &state.displaced(&delta), period)?;
            let behind = self.flow(time, &state.displaced(&(-delta)), period)?;
            let column = (ahead.deviation_from(&end) - behind.deviation_from(&end)) / (2.0 * step);
            m.set_column(j, &column);
        }
        Ok(m)
    }

    fn periodic_orbit(&self, guess: &TrackingState) -> Result<PeriodicOrbit, OrbitError> {
        let period = self.period();
        let mut state = *guess;
        let mut last_residual = f64::INFINITY;
        for iteration in 0..12 {
            let end = self
                .flow(0.0, &state, period)
                .map_err(OrbitError::Escaped)?;
            let residual = end.deviation_from(&state);
            let monodromy = self
                .monodromy(0.0, &state, period)
                .map_err(OrbitError::Escaped)?;
            let norm = residual.norm();
            if norm < 1e-9 {
                return Ok(PeriodicOrbit {
                    start: state,
                    period,
                    monodromy,
                    residual: norm,
                    iterations: iteration,
                });
            }
            if norm.is_nan() || norm >= 10.0 * last_residual {
                return Err(OrbitError::NoConvergence { residual: norm });
            }
            last_residual = norm;
            // (Φ − I) δ = −r, in the least-squares sense (neutral directions stay put).
            let jacobian = DMatrix::from_fn(DIM, DIM, |i, j| {
                monodromy[(i, j)] - if i == j { 1.0 } else { 0.0 }
            });
            let rhs = DMatrix::from_fn(DIM, 1, |i, _| -residual[i]);
            let svd = jacobian.svd(true, true);
            let solution = svd
                .solve(&rhs, 1e-8 * svd.singular_values.max())
                .map_err(|_| OrbitError::NoConvergence { residual: norm })?;
            let step = Deviation::from_fn(|i, _| solution[(i, 0)]);
            state = state.displaced(&step);
        }
        Err(OrbitError::NoConvergence {
            residual: last_residual,
        })
    }

    fn orbit_guess(&self) -> TrackingState {
        let reference = trajectory::reference(&self.path, 0.0);
        let mut guess = TrackingState::at_rest(reference.position, &self.plant.vehicle.tool_offset);
        guess.plant.velocity = reference.velocity;
        guess
    }

    fn saddle_orbit(&self) -> Result<PeriodicOrbit, OrbitError> {
        let direct = self.periodic_orbit(&self.orbit_guess());
        if direct.is_ok() {
            return direct;
        }
        let c = self.law.swing_damping;
        let helper = self.with_swing_damping(c.max(0.0) + 4.0);
        let mut orbit = helper.periodic_orbit(&helper.orbit_guess())?;
        let steps = 16;
        for n in 1..=steps {
            let c_n =
                helper.law.swing_damping + (c - helper.law.swing_damping) * n as f64 / steps as f64;
            orbit = self.with_swing_damping(c_n).periodic_orbit(&orbit.start)?;
        }
        Ok(orbit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadtool_core::plant::PlantParameters;
    use quadtool_core::test_support::{Rng, assert_close};

    #[test]
    fn with_held_inputs_the_loops_rk4_is_the_plants() {
        // One RK4 step of the loop's integrator with the plant's inputs held equals
        // plant::rk4_step: the continuous loop integrates the plant as the plant does.
        let mut rng = Rng::new(7);
        let p = PlantParameters::default();
        for _ in 0..50 {
            let s = rng.plant_state(3.0);
            let u = PlantInputs {
                thrust: rng.uniform(5.0, 15.0),
                torque: rng.vector(0.1),
                contact_force: rng.vector(2.0),
                contact_torque: rng.vector(0.05),
                body_force: Vector3::zeros(),
            };
            let h = 1e-3;
            let start = LoopPoint::from_state(&TrackingState {
                plant: s,
                rate_integral: Vector3::zeros(),
            });
            let held = |_: f64, point: &LoopPoint| LoopRate {
                plant: Dynamics::new(&p, &u).rate(&point.plant),
                rate_integral: Vector3::zeros(),
            };
            let mine = rk4(0.0, &start, h, held).state().plant;
            let theirs = plant::rk4_step(&p, &s, &u, h);
            assert_close(&mine.position, &theirs.position, 1e-14);
            assert_close(&mine.velocity, &theirs.velocity, 1e-14);
            assert_close(&mine.angular_velocity, &theirs.angular_velocity, 1e-13);
            assert!((mine.attitude.coords - theirs.attitude.coords).norm() < 1e-14);
        }
    }

    #[test]
    fn hover_is_an_equilibrium_of_the_continuous_loop() {
        for c in [0.0, 2.0] {
            let l = TrackingLoop::tracking_scenario(4.0, 4.0, c, -0.2).holding();
            let start = l.hover();
            let end = l.flow(0.0, &start, 5.0).unwrap();
            assert!(end.deviation_from(&start).norm() < 1e-12);
        }
    }

    #[test]
    fn jacobian_matches_the_flow() {
        // exp(A t) δ ≈ φ_t(s ⊕ δ) ⊖ φ_t(s) for a small δ and a short t at hover.
        let l = TrackingLoop::tracking_scenario(4.0, 4.0, 1.0, -0.2).holding();
        let s = l.hover();
        let a = l.jacobian(0.0, &s);
        let delta = Deviation::from_fn(|i, _| 1e-6 * ((i % 5) as f64 - 2.0));
        let t = 0.05;
        let predicted = (a * t).exp() * delta;
        let simulated = l
            .flow(0.0, &s.displaced(&delta), t)
            .unwrap()
            .deviation_from(&l.flow(0.0, &s, t).unwrap());
        assert!(
            (predicted - simulated).norm() < 1e-3 * delta.norm(),
            "{} vs {}",
            predicted,
            simulated
        );
    }
}
