//! The plant: a rigid body on SE(3) carrying the tool, equations (1), (2) and (4).

use std::fmt;
use std::ops::{Add, Mul};

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::validate;
use crate::vehicle::VehicleModel;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParameters {
    /// The true `m`, `J`, `d`, `g`.
    pub vehicle: VehicleModel,
    /// `|w|` above this, rad/s, is reported as an escape.
    pub max_angular_rate: f64,
    /// Longest RK4 sub-step of [`advance`], s.
    pub max_internal_step: f64,
}

impl Default for PlantParameters {
    fn default() -> Self {
        Self {
            vehicle: VehicleModel::default(),
            max_angular_rate: 50.0,
            max_internal_step: 1e-3,
        }
    }
}

/// The shortest `max_internal_step` accepted, s.
pub const MIN_INTERNAL_STEP: f64 = 1e-7;

impl PlantParameters {
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.vehicle.validate()?;
        validate::positive(
            "max_angular_rate",
            self.max_angular_rate,
            "the angular rate |w| in rad/s above which the motion is reported as diverged",
        )?;
        validate::positive(
            "max_internal_step",
            self.max_internal_step,
            "the longest internal RK4 step in s",
        )?;
        // Below this RK4's truncation error is far under round-off, and a communication step
        // would take billions of sub-steps: refuse instead of appearing to hang.
        if self.max_internal_step < MIN_INTERNAL_STEP {
            return Err(validate::refuse(
                "max_internal_step",
                format!(
                    "max_internal_step = {:e} s is below {MIN_INTERNAL_STEP:e} s: RK4 gains nothing \
                     from such steps and a communication step would take too long; use >= {MIN_INTERNAL_STEP:e} s",
                    self.max_internal_step
                ),
            ));
        }
        Ok(())
    }
}

/// Inputs, held constant over a step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantInputs {
    /// `λ`, N, along `-D^B`.
    pub thrust: f64,
    /// `τ`, N m, in {B}.
    pub torque: Vector3<f64>,
    /// `f_e`, the worksite's force on the tool tip, N, in {O}.
    pub contact_force: Vector3<f64>,
    /// `τ_e`, the worksite's torque on the tool, N m, in {O}.
    pub contact_torque: Vector3<f64>,
    /// The rotors' force off `−D^B` (a tilted-rotor vehicle's lateral force), N, in {B}
    /// (beyond the paper; 0 for the paper's vehicle).
    pub body_force: Vector3<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// `x`, centre of mass in {O}, m.
    pub position: Vector3<f64>,
    /// `ẋ`, m/s, in {O}.
    pub velocity: Vector3<f64>,
    /// `R`, body to inertial.
    pub attitude: UnitQuaternion<f64>,
    /// `w`, rad/s, in {B}.
    pub angular_velocity: Vector3<f64>,
}

/// The plant's rotation as its outputs carry it: `R` and `w`, which the laws and the worksite
/// read.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotationalState {
    /// `R`, body to inertial.
    pub rotation: Matrix3<f64>,
    /// `w`, rad/s, in {B}.
    pub angular_velocity: Vector3<f64>,
}

impl Default for RotationalState {
    /// Level (`R = I`), not turning.
    fn default() -> Self {
        Self {
            rotation: Matrix3::identity(),
            angular_velocity: Vector3::zeros(),
        }
    }
}

impl Default for PlantState {
    /// At rest, level, 1 m up.
    fn default() -> Self {
        Self {
            position: Vector3::new(0.0, 0.0, -1.0),
            velocity: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            angular_velocity: Vector3::zeros(),
        }
    }
}

impl PlantState {
    /// `R`, body to inertial.
    pub fn rotation(&self) -> Matrix3<f64> {
        *self.attitude.to_rotation_matrix().matrix()
    }

    /// `R` and `w`, as the laws and the worksite read them.
    pub fn rotational(&self) -> RotationalState {
        RotationalState {
            rotation: self.rotation(),
            angular_velocity: self.angular_velocity,
        }
    }

    /// `y = x + R d` (Sec. 3).
    pub fn tool_tip_position(&self, tool_offset: &Vector3<f64>) -> Vector3<f64> {
        self.position + self.attitude * tool_offset
    }

    /// `ẏ = ẋ + R S(w) d` (Sec. 3).
    pub fn tool_tip_velocity(&self, tool_offset: &Vector3<f64>) -> Vector3<f64> {
        self.velocity + self.attitude * self.angular_velocity.cross(tool_offset)
    }

    pub fn is_finite(&self) -> bool {
        [self.position, self.velocity, self.angular_velocity]
            .iter()
            .flat_map(|v| v.iter())
            .chain(self.attitude.coords.iter())
            .all(|c| c.is_finite())
    }
}

/// Why [`advance`] stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Escape {
    NonFiniteState,
    AngularRateLimit { angular_rate: f64, limit: f64 },
}

impl fmt::Display for Escape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFiniteState => f.write_str(
                "the plant state became NaN or infinite: the motion diverged \
                 (check the inputs for NaN or infinite values)",
            ),
            Self::AngularRateLimit {
                angular_rate,
                limit,
            } => write!(
                f,
                "the angular rate |w| = {angular_rate} rad/s exceeded max_angular_rate = {limit} rad/s: \
                 the motion is taken as diverged (a finite-time escape: Prop. 2 predicts one for \
                 d3 > 0, and the undamped internal mode can be pumped into one)"
            ),
        }
    }
}

/// The outcome of [`advance`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Advance {
    /// The state at `elapsed`: the last one that was finite and within the rate limit.
    pub state: PlantState,
    /// Time covered, s: the whole step, or the good sub-steps before an escape.
    pub elapsed: f64,
    pub escape: Option<Escape>,
}

/// One classical RK4 step of length `h` (any sign) with the inputs held.
pub fn rk4_step(p: &PlantParameters, s: &PlantState, u: &PlantInputs, h: f64) -> PlantState {
    Dynamics::new(p, u)
        .rk4_step(&Point::from(s), h)
        .into_state()
}

/// Covers exactly `h` in `ceil(h / max_internal_step)` equal RK4 sub-steps and stops at the
/// first sub-step that ends non-finite or above `max_angular_rate`. For `h` that is not a
/// finite number > 0 nothing happens (`elapsed = 0`).
pub fn advance(p: &PlantParameters, s: &PlantState, u: &PlantInputs, h: f64) -> Advance {
    let mut state = *s;
    if !(h.is_finite() && h > 0.0) {
        return Advance {
            state,
            elapsed: 0.0,
            escape: None,
        };
    }
    let sub_steps = sub_step_count(h, p.max_internal_step);
    let sub_step = h / sub_steps as f64;
    let dynamics = Dynamics::new(p, u);
    for completed in 0..sub_steps {
        let next = dynamics
            .rk4_step(&Point::from(&state), sub_step)
            .into_state();
        if let Some(escape) = escape(&next, p.max_angular_rate) {
            return Advance {
                state,
                elapsed: completed as f64 * sub_step,
                escape: Some(escape),
            };
        }
        state = next;
    }
    Advance {
        state,
        elapsed: h,
        escape: None,
    }
}

/// `ceil(h / max_step)`, forgiving a few ulps so that 10 ms at 1 ms is 10 sub-steps, not 11:
/// the number of RK4 sub-steps [`advance`] takes for a step `h`.
pub fn sub_step_count(h: f64, max_step: f64) -> u64 {
    let ratio = h / max_step * (1.0 - 4.0 * f64::EPSILON);
    ratio.ceil().max(1.0) as u64
}

/// Why `state` ends a motion: non-finite, or `|w|` above `max_angular_rate`; `None` if it does
/// not. The test [`advance`] applies after every sub-step.
pub fn escape(state: &PlantState, max_angular_rate: f64) -> Option<Escape> {
    if !state.is_finite() {
        return Some(Escape::NonFiniteState);
    }
    let angular_rate = state.angular_velocity.norm();
    (angular_rate > max_angular_rate).then_some(Escape::AngularRateLimit {
        angular_rate,
        limit: max_angular_rate,
    })
}

/// A point of the integration. The quaternion is a plain 4-vector here: RK4's stages leave the
/// unit sphere by O(h²) and [`Point::into_state`] projects back.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    attitude: Quaternion<f64>,
    angular_velocity: Vector3<f64>,
}

/// Time derivative of the plant's state, field by field: `ẋ`, `v̇`, `q̇` (of the attitude
/// quaternion) and `ẇ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rate {
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub attitude: Quaternion<f64>,
    pub angular_velocity: Vector3<f64>,
}

impl From<&PlantState> for Point {
    fn from(s: &PlantState) -> Self {
        Self {
            position: s.position,
            velocity: s.velocity,
            attitude: s.attitude.into_inner(),
            angular_velocity: s.angular_velocity,
        }
    }
}

impl Point {
    /// A point with any attitude quaternion (an ODE solver's, not normalised).
    pub fn new(
        position: Vector3<f64>,
        velocity: Vector3<f64>,
        attitude: Quaternion<f64>,
        angular_velocity: Vector3<f64>,
    ) -> Self {
        Self {
            position,
            velocity,
            attitude,
            angular_velocity,
        }
    }

    /// `self + h · rate`.
    pub fn moved(&self, rate: &Rate, h: f64) -> Self {
        Self {
            position: self.position + rate.position * h,
            velocity: self.velocity + rate.velocity * h,
            attitude: self.attitude + rate.attitude * h,
            angular_velocity: self.angular_velocity + rate.angular_velocity * h,
        }
    }

    /// The state at this point, its attitude normalised.
    pub fn into_state(self) -> PlantState {
        PlantState {
            position: self.position,
            velocity: self.velocity,
            attitude: UnitQuaternion::new_normalize(self.attitude),
            angular_velocity: self.angular_velocity,
        }
    }
}

impl Rate {
    /// RK4's weighted mean `(k1 + 2 k2 + 2 k3 + k4) / 6`.
    pub fn rk4_mean([k1, k2, k3, k4]: [Self; 4]) -> Self {
        fn mean<T: Add<Output = T> + Mul<f64, Output = T>>(a: T, b: T, c: T, d: T) -> T {
            (a + (b + c) * 2.0 + d) * (1.0 / 6.0)
        }
        Self {
            position: mean(k1.position, k2.position, k3.position, k4.position),
            velocity: mean(k1.velocity, k2.velocity, k3.velocity, k4.velocity),
            attitude: mean(k1.attitude, k2.attitude, k3.attitude, k4.attitude),
            angular_velocity: mean(
                k1.angular_velocity,
                k2.angular_velocity,
                k3.angular_velocity,
                k4.angular_velocity,
            ),
        }
    }
}

/// The right-hand side of (1), (2), (4) for one set of held inputs. [`advance`] is the API
/// that integrates it; [`Dynamics::state_rate`] and [`Dynamics::rate`] evaluate it (for checks,
/// benchmarks and integrators of a larger state, such as a closed loop's).
pub struct Dynamics<'a> {
    parameters: &'a PlantParameters,
    inputs: &'a PlantInputs,
    inverse_inertia: Matrix3<f64>,
}

impl<'a> Dynamics<'a> {
    pub fn new(parameters: &'a PlantParameters, inputs: &'a PlantInputs) -> Self {
        // A J that failed validation makes the motion NaN, which advance reports.
        let inverse_inertia = parameters
            .vehicle
            .inertia
            .try_inverse()
            .unwrap_or(Matrix3::from_element(f64::NAN));
        Self {
            parameters,
            inputs,
            inverse_inertia,
        }
    }

    /// The time derivative of the state `s`.
    pub fn state_rate(&self, s: &PlantState) -> Rate {
        self.rate(&Point::from(s))
    }

    /// The time derivative at an integration point (its attitude need not be a unit quaternion).
    pub fn rate(&self, point: &Point) -> Rate {
        let (p, u) = (self.parameters, self.inputs);
        let e3 = Vector3::z();
        // R must be a rotation even at stages off the unit sphere.
        let r = UnitQuaternion::new_normalize(point.attitude).to_rotation_matrix();
        let r_t = r.transpose();
        // (1): m ẍ = −λ R e3 + m g e3 + f_e, and R F_b for a body force F_b (beyond the
        // paper), added only when there is one so that the paper's runs stay bit for bit.
        let mut force = u.contact_force - u.thrust * (r * e3);
        if u.body_force != Vector3::zeros() {
            force += r * u.body_force;
        }
        let acceleration = force / p.vehicle.mass + p.vehicle.gravity * e3;
        // (4): τ_c = d × Rᵀ f_e + Rᵀ τ_e; f_e and τ_e are held in {O}, so τ_c turns with R.
        let tool_torque =
            p.vehicle.tool_offset.cross(&(r_t * u.contact_force)) + r_t * u.contact_torque;
        // (2): J ẇ + w × J w = τ + τ_c
        let w = point.angular_velocity;
        let angular_acceleration =
            self.inverse_inertia * (u.torque + tool_torque - w.cross(&(p.vehicle.inertia * w)));
        // Ṙ = R S(w) of (2), as q̇ = ½ q ⊗ (0, w).
        let attitude_rate = point.attitude * Quaternion::from_imag(w) * 0.5;
        Rate {
            position: point.velocity,
            velocity: acceleration,
            attitude: attitude_rate,
            angular_velocity: angular_acceleration,
        }
    }

    fn rk4_step(&self, start: &Point, h: f64) -> Point {
        let k1 = self.rate(start);
        let k2 = self.rate(&start.moved(&k1, h / 2.0));
        let k3 = self.rate(&start.moved(&k2, h / 2.0));
        let k4 = self.rate(&start.moved(&k3, h));
        start.moved(&Rate::rk4_mean([k1, k2, k3, k4]), h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{Rng, Spoiled, assert_close};

    fn integrate(
        p: &PlantParameters,
        s: &PlantState,
        u: &PlantInputs,
        h: f64,
        steps: usize,
    ) -> PlantState {
        (0..steps).fold(*s, |state, _| rk4_step(p, &state, u, h))
    }

    /// A motion that exercises every term: thrust off gravity, torque, contact force and torque,
    /// tumbling start, asymmetric J with products of inertia.
    fn driven() -> (PlantParameters, PlantState, PlantInputs) {
        let p = crate::test_support::asymmetric_plant();
        let (s, u) = crate::test_support::driven_motion();
        (p, s, u)
    }

    /// One number for the distance between two states; q and −q are the same attitude.
    fn distance(a: &PlantState, b: &PlantState) -> f64 {
        let (qa, qb) = (a.attitude.coords, b.attitude.coords);
        let dq = (qa - qb).norm().min((qa + qb).norm());
        ((a.position - b.position).norm_squared()
            + (a.velocity - b.velocity).norm_squared()
            + dq * dq
            + (a.angular_velocity - b.angular_velocity).norm_squared())
        .sqrt()
    }

    #[test]
    fn body_force_acts_along_its_direction_in_the_body() {
        // A tilted vehicle with a body force F_b and no torque: ẍ = (R (−λ e3 + F_b)) / m + g e3,
        // the free-fall part exact as in free_fall_is_exact_to_round_off.
        let p = PlantParameters::default();
        let s = PlantState {
            attitude: crate::so3::attitude_from_euler_zyx(0.3, -0.2, 0.7),
            ..PlantState::default()
        };
        let u = PlantInputs {
            thrust: 7.0,
            body_force: Vector3::new(1.5, -0.5, 0.25),
            ..PlantInputs::default()
        };
        let r = s.rotation();
        let expected = r * (u.body_force - u.thrust * Vector3::z()) / p.vehicle.mass
            + p.vehicle.gravity * Vector3::z();
        let rate = Dynamics::new(&p, &u).state_rate(&s);
        assert!((rate.velocity - expected).amax() <= 1e-14, "{rate:?}");
        // No body force: the paper's (1) exactly, as it was computed before F_b existed.
        let u0 = PlantInputs {
            body_force: Vector3::zeros(),
            ..u
        };
        let paper = (u0.contact_force - u0.thrust * (r * Vector3::z())) / p.vehicle.mass
            + p.vehicle.gravity * Vector3::z();
        assert_eq!(Dynamics::new(&p, &u0).state_rate(&s).velocity, paper);
    }

    #[test]
    fn hover_stays_put() {
        let p = PlantParameters::default();
        let s0 = PlantState::default();
        let u = PlantInputs {
            thrust: p.vehicle.mass * p.vehicle.gravity,
            ..PlantInputs::default()
        };
        let s = integrate(&p, &s0, &u, 1e-3, 10_000);
        let drift = (s.position - s0.position).norm();
        println!("hover: position drift after 10 s = {drift:e} m");
        assert!(drift <= 1e-12);
        assert!(s.velocity.norm() <= 1e-12 && s.angular_velocity == Vector3::zeros());
        assert_eq!(s.attitude, UnitQuaternion::identity());
    }

    #[test]
    fn free_fall_is_exact_to_round_off() {
        let p = PlantParameters::default();
        let s0 = PlantState::default();
        let h = 1e-3;
        let mut s = s0;
        let mut worst: f64 = 0.0;
        for step in 1..=10_000 {
            s = rk4_step(&p, &s, &PlantInputs::default(), h);
            if step % 1000 == 0 {
                let t = step as f64 * h;
                let exact = s0.position.z + 0.5 * p.vehicle.gravity * t * t;
                // RK4 integrates a quadratic exactly; what is left is round-off of the running
                // sums, at most a few ulps of |x3| per step.
                let tolerance = step as f64 * 4.0 * f64::EPSILON * exact.abs();
                let error = (s.position.z - exact).abs();
                assert!(
                    error <= tolerance,
                    "t = {t}: error {error:e} > {tolerance:e}"
                );
                assert!(
                    (s.velocity.z - p.vehicle.gravity * t).abs()
                        <= step as f64 * 4.0 * f64::EPSILON * p.vehicle.gravity * t
                );
                worst = worst.max(error / exact.abs());
            }
        }
        println!("free fall: worst relative error of x3 at t = 1..10 s = {worst:e}");
        assert_eq!((s.position.x, s.position.y), (0.0, 0.0));
    }

    #[test]
    fn torque_free_tumbling_conserves_energy_and_momentum() {
        let (p, _, _) = driven();
        let s0 = PlantState {
            angular_velocity: Vector3::new(1.0, 2.0, 3.0),
            attitude: crate::so3::attitude_from_euler_zyx(0.3, 0.2, 0.1),
            ..PlantState::default()
        };
        let energy = |s: &PlantState| {
            0.5 * s
                .angular_velocity
                .dot(&(p.vehicle.inertia * s.angular_velocity))
        };
        let body_momentum = |s: &PlantState| (p.vehicle.inertia * s.angular_velocity).norm();
        let inertial_momentum =
            |s: &PlantState| s.attitude * (p.vehicle.inertia * s.angular_velocity);
        for (h, steps) in [(1e-3, 10_000), (1e-4, 100_000)] {
            let s = integrate(&p, &s0, &PlantInputs::default(), h, steps);
            let energy_error = (energy(&s) / energy(&s0) - 1.0).abs();
            let momentum_error = (body_momentum(&s) / body_momentum(&s0) - 1.0).abs();
            let inertial_error =
                (inertial_momentum(&s) - inertial_momentum(&s0)).norm() / body_momentum(&s0);
            let orthonormality =
                (s.rotation().transpose() * s.rotation() - Matrix3::identity()).norm();
            println!(
                "tumbling, h = {h:e} s, {steps} steps (10 s): relative drift of kinetic energy {energy_error:.3e}, \
                 of |J w| {momentum_error:.3e}, of R J w {inertial_error:.3e}; |RᵀR − I| = {orthonormality:.3e}"
            );
            assert!(energy_error <= 1e-10 && momentum_error <= 1e-10 && inertial_error <= 1e-10);
            assert!(orthonormality <= 1e-12);
        }
    }

    #[test]
    fn rk4_converges_with_order_four() {
        let (p, s0, u) = driven();
        let duration = 1.0;
        let solve = |steps: usize| integrate(&p, &s0, &u, duration / steps as f64, steps);
        // The reference's own error is (1/16)⁴ ≈ 1.5e-5 of the finest one compared.
        let reference = solve(6400);
        let errors = [100, 200, 400].map(|n| distance(&solve(n), &reference));
        let orders = [
            (errors[0] / errors[1]).log2(),
            (errors[1] / errors[2]).log2(),
        ];
        println!(
            "RK4 on a driven motion over 1 s: errors at h = 10, 5, 2.5 ms: {:.3e}, {:.3e}, {:.3e}; \
             measured orders {:.3}, {:.3}",
            errors[0], errors[1], errors[2], orders[0], orders[1]
        );
        for order in orders {
            assert!((3.7..=4.3).contains(&order), "order {order}");
        }
    }

    #[test]
    fn tool_tip_velocity_is_the_derivative_of_the_tool_tip_position() {
        let (p, s0, u) = driven();
        let d = p.vehicle.tool_offset;
        let delta = 1e-5;
        let mut s = s0;
        for _ in 0..20 {
            s = integrate(&p, &s, &u, 1e-3, 50);
            // RK4 over ±δ is exact to O(δ⁵); the central difference is off by δ²|y'''|/6 ≈ 1e-10
            // and by round-off ε|y|/δ ≈ 1e-11.
            let ahead = rk4_step(&p, &s, &u, delta).tool_tip_position(&d);
            let behind = rk4_step(&p, &s, &u, -delta).tool_tip_position(&d);
            assert_close(
                &s.tool_tip_velocity(&d),
                &((ahead - behind) / (2.0 * delta)),
                1e-8,
            );
            assert_close(
                &s.tool_tip_position(&d),
                &(s.position + s.rotation() * d),
                1e-15,
            );
        }
        assert_eq!(
            PlantState::default().tool_tip_position(&d),
            Vector3::new(0.3, 0.0, -1.2)
        );
    }

    #[test]
    fn advance_does_not_depend_on_the_communication_step() {
        let (p, s0, u) = driven();
        let fine = integrate(&p, &s0, &u, 1e-4, 10_000);
        let by_1ms = (0..1000).fold(s0, |s, _| advance(&p, &s, &u, 1e-3).state);
        let by_10ms = (0..100).fold(s0, |s, _| advance(&p, &s, &u, 1e-2).state);
        let mut rng = Rng::new(7);
        let (mut mixed, mut time) = (s0, 0.0);
        while time < 1.0 {
            let h = rng.uniform(1e-4, 2.5e-2).min(1.0 - time);
            let step = advance(&p, &mixed, &u, h);
            assert_eq!((step.elapsed, step.escape), (h, None));
            (mixed, time) = (step.state, time + h);
        }
        // Every sub-step is ≤ 1 ms and RK4's global error grows like Σ hᵢ⁵ ≤ (1 ms)⁴ T, so each
        // run is within the 1 ms run's error of the exact motion, of which `fine` (0.1 ms,
        // 10⁴ times more accurate) is a stand-in; two such errors, plus round-off, bound them.
        let rk4_error = distance(&by_1ms, &fine);
        let tolerance = 2.0 * rk4_error + 1e-12;
        println!(
            "advance over 1 s: 1 ms vs 0.1 ms RK4 {rk4_error:.3e}; 10 ms vs 1 ms {:.3e}; mixed vs 1 ms {:.3e}",
            distance(&by_10ms, &by_1ms),
            distance(&mixed, &by_1ms)
        );
        assert!(distance(&by_10ms, &by_1ms) <= 1e-12);
        assert!(distance(&mixed, &by_1ms) <= tolerance);
        assert_eq!(sub_step_count(1e-2, 1e-3), 10);
        assert_eq!(sub_step_count(1e-3, 1e-3), 1);
        assert_eq!(sub_step_count(1.5e-3, 1e-3), 2);
    }

    #[test]
    fn advance_stops_at_the_angular_rate_limit() {
        let p = PlantParameters::default();
        // ẇ1 = 1.4 / 0.02 = 70 rad/s², so |w| passes 50 rad/s after 714.3 ms.
        let u = PlantInputs {
            thrust: p.vehicle.mass * p.vehicle.gravity,
            torque: Vector3::new(1.4, 0.0, 0.0),
            ..PlantInputs::default()
        };
        let result = advance(&p, &PlantState::default(), &u, 1.0);
        let Some(Escape::AngularRateLimit {
            angular_rate,
            limit,
        }) = result.escape
        else {
            panic!("expected an angular rate escape, got {:?}", result.escape);
        };
        assert!(angular_rate > limit && limit == p.max_angular_rate);
        assert!(result.state.is_finite() && result.state.angular_velocity.norm() <= limit);
        assert!(
            (result.elapsed - 0.714).abs() < 1e-12,
            "elapsed {}",
            result.elapsed
        );
        println!("escape: {}", result.escape.unwrap());
    }

    #[test]
    fn advance_stops_at_a_non_finite_state() {
        let p = PlantParameters::default();
        let s0 = PlantState::default();
        for u in [
            PlantInputs {
                thrust: f64::NAN,
                ..PlantInputs::default()
            },
            PlantInputs {
                contact_force: Vector3::new(0.0, f64::INFINITY, 0.0),
                ..PlantInputs::default()
            },
        ] {
            let result = advance(&p, &s0, &u, 0.01);
            assert_eq!(
                result,
                Advance {
                    state: s0,
                    elapsed: 0.0,
                    escape: Some(Escape::NonFiniteState)
                }
            );
        }
    }

    #[test]
    fn validate_names_the_bad_parameter() {
        assert_eq!(PlantParameters::default().validate(), Ok(()));
        let cases: [Spoiled<PlantParameters>; 14] = [
            ("m", |p| p.vehicle.mass = 0.0),
            ("m", |p| p.vehicle.mass = -1.0),
            ("m", |p| p.vehicle.mass = f64::NAN),
            ("J", |p| p.vehicle.inertia[(0, 1)] = 1e-3),
            ("J", |p| p.vehicle.inertia[(1, 1)] = -0.02),
            ("J", |p| p.vehicle.inertia = Matrix3::from_element(0.01)),
            ("J[2,3]", |p| p.vehicle.inertia[(1, 2)] = f64::NAN),
            ("d[3]", |p| p.vehicle.tool_offset.z = f64::INFINITY),
            ("g", |p| p.vehicle.gravity = -9.81),
            ("max_angular_rate", |p| p.max_angular_rate = 0.0),
            ("max_internal_step", |p| p.max_internal_step = 0.0),
            ("max_internal_step", |p| p.max_internal_step = -1e-3),
            ("max_internal_step", |p| p.max_internal_step = f64::NAN),
            ("max_internal_step", |p| p.max_internal_step = 1e-300),
        ];
        for (parameter, spoil) in cases {
            let mut p = PlantParameters::default();
            spoil(&mut p);
            let error = p.validate().expect_err(parameter);
            assert_eq!(error.parameter, parameter, "{error}");
        }
        let mut p = PlantParameters::default();
        p.vehicle.mass = -1.0;
        let error = p.validate().unwrap_err();
        assert_eq!(
            error.to_string(),
            "m = -1 must be a finite number > 0 (the vehicle's mass in kg)"
        );
    }
}
