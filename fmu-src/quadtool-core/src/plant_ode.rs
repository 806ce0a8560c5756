//! The plant as an ODE for an importer's solver (Model Exchange): 13 continuous states
//! `x, v, q, w`, their derivatives from [`Dynamics::rate`], and the exact directional
//! derivatives (hand-derived forward mode) of the derivatives and of the outputs.
//!
//! `q` is the attitude quaternion as the solver leaves it, scalar first, not normalised:
//! `R` is always the rotation of `q / |q|`, so it stays on SO(3) whatever the solver does
//! to `|q|` (which `q̇ = ½ q ⊗ (0, w)` keeps constant in exact arithmetic).

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::plant::{Dynamics, PlantInputs, PlantParameters, PlantState, Point};
use crate::so3;

/// `x` (3), `v` (3), `q` (4, scalar first), `w` (3).
pub const STATE_COUNT: usize = 13;

/// The continuous state vector.
pub type OdeState = [f64; STATE_COUNT];

/// Where each field starts in an [`OdeState`].
pub const POSITION: usize = 0;
pub const VELOCITY: usize = 3;
pub const ATTITUDE: usize = 6;
pub const ANGULAR_VELOCITY: usize = 10;

fn vector(x: &OdeState, start: usize) -> Vector3<f64> {
    Vector3::new(x[start], x[start + 1], x[start + 2])
}

/// `q` of the state vector (scalar first) as a nalgebra quaternion.
fn quaternion(x: &OdeState) -> Quaternion<f64> {
    Quaternion::new(
        x[ATTITUDE],
        x[ATTITUDE + 1],
        x[ATTITUDE + 2],
        x[ATTITUDE + 3],
    )
}

fn write_vector(out: &mut OdeState, start: usize, value: &Vector3<f64>) {
    out[start..start + 3].copy_from_slice(value.as_slice());
}

fn write_quaternion(out: &mut OdeState, value: &Quaternion<f64>) {
    out[ATTITUDE..ATTITUDE + 4].copy_from_slice(&[value.w, value.i, value.j, value.k]);
}

/// The state vector of a plant state whose attitude coordinates are `attitude` (a quaternion
/// of the same rotation as `state.attitude`, of any norm).
pub fn to_vector(state: &PlantState, attitude: &Quaternion<f64>) -> OdeState {
    let mut out = [0.0; STATE_COUNT];
    write_vector(&mut out, POSITION, &state.position);
    write_vector(&mut out, VELOCITY, &state.velocity);
    write_quaternion(&mut out, attitude);
    write_vector(&mut out, ANGULAR_VELOCITY, &state.angular_velocity);
    out
}

/// The plant state of a state vector (attitude normalised) and its raw quaternion.
pub fn from_vector(x: &OdeState) -> (PlantState, Quaternion<f64>) {
    let q = quaternion(x);
    let state = PlantState {
        position: vector(x, POSITION),
        velocity: vector(x, VELOCITY),
        attitude: UnitQuaternion::new_normalize(q),
        angular_velocity: vector(x, ANGULAR_VELOCITY),
    };
    (state, q)
}

/// Refuses a state vector whose quaternion cannot be normalised into an attitude (`R` is
/// computed from `q/|q|`): one whose norm is zero (or underflows to zero, |q| < ~1e-154).
pub fn check_attitude_coordinates(x: &OdeState) -> Result<(), String> {
    let q = quaternion(x);
    if q.norm() > 0.0 {
        Ok(())
    } else {
        Err(format!(
            "q = ({:?}, {:?}, {:?}, {:?}) has norm 0: the attitude is q/|q|, so q must not be zero; \
             set the states fmi2GetContinuousStates reads, or the solver's values of them",
            q.w, q.i, q.j, q.k
        ))
    }
}

/// The time derivative of the state vector by (1), (2), (4): [`Dynamics::rate`] at it.
pub fn derivatives(p: &PlantParameters, u: &PlantInputs, x: &OdeState) -> OdeState {
    let point = Point::new(
        vector(x, POSITION),
        vector(x, VELOCITY),
        quaternion(x),
        vector(x, ANGULAR_VELOCITY),
    );
    let rate = Dynamics::new(p, u).rate(&point);
    let mut out = [0.0; STATE_COUNT];
    write_vector(&mut out, POSITION, &rate.position);
    write_vector(&mut out, VELOCITY, &rate.velocity);
    write_quaternion(&mut out, &rate.attitude);
    write_vector(&mut out, ANGULAR_VELOCITY, &rate.angular_velocity);
    out
}

/// Typical magnitudes of the states, for a solver's error weights: 1 m, 1 m/s, a unit
/// quaternion, and for `w` a tenth of the escape limit (at least 0.1 rad/s): the rates a
/// run reaches long before it escapes.
pub fn nominals(p: &PlantParameters) -> OdeState {
    let mut out = [1.0; STATE_COUNT];
    out[ANGULAR_VELOCITY..].fill(p.max_angular_rate.max(1.0) / 10.0);
    out
}

/// The escape indicator `max_angular_rate − |w|`: it crosses zero when the motion escapes.
pub fn escape_indicator(p: &PlantParameters, x: &OdeState) -> f64 {
    p.max_angular_rate - vector(x, ANGULAR_VELOCITY).norm()
}

/// `R(q / |q|)` and its derivative along `dq`. `R(q) / |q|²` with the quadratic
/// `R(q) = (s² − r·r) I + 2 r rᵀ + 2 s S(r)` is the rotation of `q / |q|`.
fn rotation_and_tangent(q: &Quaternion<f64>, dq: &Quaternion<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
    let (s, r, ds, dr) = (q.w, q.imag(), dq.w, dq.imag());
    let norm_squared = q.norm_squared();
    let quadratic = Matrix3::identity() * (s * s - r.dot(&r))
        + 2.0 * r * r.transpose()
        + 2.0 * s * so3::hat(&r);
    let quadratic_tangent = Matrix3::identity() * (2.0 * s * ds - 2.0 * r.dot(&dr))
        + 2.0 * (dr * r.transpose() + r * dr.transpose())
        + 2.0 * ds * so3::hat(&r)
        + 2.0 * s * so3::hat(&dr);
    let rotation = quadratic / norm_squared;
    let tangent = (quadratic_tangent - rotation * (2.0 * q.dot(dq))) / norm_squared;
    (rotation, tangent)
}

/// The directional derivative of [`derivatives`] at `(x, u)` along `(dx, du)`, exact.
pub fn derivatives_tangent(
    p: &PlantParameters,
    u: &PlantInputs,
    x: &OdeState,
    dx: &OdeState,
    du: &PlantInputs,
) -> OdeState {
    let e3 = Vector3::z();
    let (q, dq) = (quaternion(x), quaternion(dx));
    let (w, dw) = (vector(x, ANGULAR_VELOCITY), vector(dx, ANGULAR_VELOCITY));
    let (r, dr) = rotation_and_tangent(&q, &dq);
    let (r_t, dr_t) = (r.transpose(), dr.transpose());
    // (1): m v̇ = −λ R e3 + m g e3 + f_e
    let mut force = du.contact_force - du.thrust * (r * e3) - u.thrust * (dr * e3);
    if u.body_force != Vector3::zeros() || du.body_force != Vector3::zeros() {
        force += dr * u.body_force + r * du.body_force;
    }
    let acceleration = force / p.vehicle.mass;
    // (4): τ_c = d × Rᵀ f_e + Rᵀ τ_e
    let tool_torque = p
        .vehicle
        .tool_offset
        .cross(&(dr_t * u.contact_force + r_t * du.contact_force))
        + dr_t * u.contact_torque
        + r_t * du.contact_torque;
    // (2): J ẇ = τ + τ_c − w × J w
    let gyroscopic = dw.cross(&(p.vehicle.inertia * w)) + w.cross(&(p.vehicle.inertia * dw));
    let inverse_inertia = p
        .vehicle
        .inertia
        .try_inverse()
        .unwrap_or(Matrix3::from_element(f64::NAN));
    let angular_acceleration = inverse_inertia * (du.torque + tool_torque - gyroscopic);
    // q̇ = ½ q ⊗ (0, w)
    let attitude_rate = (dq * Quaternion::from_imag(w) + q * Quaternion::from_imag(dw)) * 0.5;
    let mut out = [0.0; STATE_COUNT];
    write_vector(&mut out, POSITION, &vector(dx, VELOCITY));
    write_vector(&mut out, VELOCITY, &acceleration);
    write_quaternion(&mut out, &attitude_rate);
    write_vector(&mut out, ANGULAR_VELOCITY, &angular_acceleration);
    out
}

/// The outputs that are not states themselves, as functions of the state vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs {
    pub rotation: Matrix3<f64>,
    pub tool_tip_position: Vector3<f64>,
    pub tool_tip_velocity: Vector3<f64>,
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
}

/// [`Outputs`] at `x`, as the plant reports them: `R`, `y = x + R d`, `ẏ = ẋ + R S(w) d`
/// (Sec. 3) and the ZYX Euler angles of `R`.
pub fn outputs(p: &PlantParameters, x: &OdeState) -> Outputs {
    let (state, _) = from_vector(x);
    let rotation = state.rotation();
    let (roll, pitch, yaw) = so3::euler_zyx(&rotation);
    Outputs {
        rotation,
        tool_tip_position: state.tool_tip_position(&p.vehicle.tool_offset),
        tool_tip_velocity: state.tool_tip_velocity(&p.vehicle.tool_offset),
        roll,
        pitch,
        yaw,
    }
}

/// The directional derivative of [`outputs`] at `x` along `dx`, exact (the outputs do not
/// depend on the inputs).
pub fn outputs_tangent(p: &PlantParameters, x: &OdeState, dx: &OdeState) -> Outputs {
    let d = p.vehicle.tool_offset;
    let (r, dr) = rotation_and_tangent(&quaternion(x), &quaternion(dx));
    let (w, dw) = (vector(x, ANGULAR_VELOCITY), vector(dx, ANGULAR_VELOCITY));
    // d atan2(a, b) = (b da − a db) / (a² + b²)
    let atan2_tangent = |a: f64, b: f64, da: f64, db: f64| (b * da - a * db) / (a * a + b * b);
    let horizontal = r[(0, 0)].hypot(r[(1, 0)]);
    let horizontal_tangent = (r[(0, 0)] * dr[(0, 0)] + r[(1, 0)] * dr[(1, 0)]) / horizontal;
    Outputs {
        rotation: dr,
        tool_tip_position: vector(dx, POSITION) + dr * d,
        tool_tip_velocity: vector(dx, VELOCITY) + dr * w.cross(&d) + r * dw.cross(&d),
        roll: atan2_tangent(r[(2, 1)], r[(2, 2)], dr[(2, 1)], dr[(2, 2)]),
        pitch: atan2_tangent(-r[(2, 0)], horizontal, -dr[(2, 0)], horizontal_tangent),
        yaw: atan2_tangent(r[(1, 0)], r[(0, 0)], dr[(1, 0)], dr[(0, 0)]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::PlantState;
    use crate::test_support::Rng;

    #[test]
    fn only_a_quaternion_that_normalises_is_taken() {
        let mut x = to_vector(&PlantState::default(), &Quaternion::identity());
        assert_eq!(check_attitude_coordinates(&x), Ok(()));
        x[ATTITUDE] = 1e-150; // tiny, but q/|q| is still the identity
        assert_eq!(check_attitude_coordinates(&x), Ok(()));
        assert_eq!(from_vector(&x).0.attitude, UnitQuaternion::identity());
        x[ATTITUDE] = 1e-300; // |q|² underflows: |q| = 0 and q/|q| is not a number
        assert!(!from_vector(&x).0.attitude.w.is_finite());
        assert!(check_attitude_coordinates(&x).is_err());
        x[ATTITUDE] = 0.0;
        let refusal = check_attitude_coordinates(&x).unwrap_err();
        assert!(
            refusal.contains("q = (0.0, 0.0, 0.0, 0.0) has norm 0"),
            "{refusal}"
        );
    }

    fn random_point(rng: &mut Rng) -> (PlantParameters, PlantInputs, OdeState) {
        let p = crate::test_support::asymmetric_plant();
        let u = random_inputs(rng);
        let state = rng.plant_state(3.0);
        // A quaternion off the unit sphere, as a solver may leave it.
        let scale = rng.uniform(0.8, 1.25);
        (
            p,
            u,
            to_vector(&state, &(state.attitude.into_inner() * scale)),
        )
    }

    fn random_inputs(rng: &mut Rng) -> PlantInputs {
        PlantInputs {
            thrust: rng.uniform(5.0, 15.0),
            torque: rng.vector(0.1),
            contact_force: rng.vector(3.0),
            contact_torque: rng.vector(0.1),
            body_force: rng.vector(2.0),
        }
    }

    fn random_direction(rng: &mut Rng) -> OdeState {
        std::array::from_fn(|_| rng.uniform(-1.0, 1.0))
    }

    fn moved(x: &OdeState, dx: &OdeState, h: f64) -> OdeState {
        std::array::from_fn(|i| x[i] + h * dx[i])
    }

    fn moved_inputs(u: &PlantInputs, du: &PlantInputs, h: f64) -> PlantInputs {
        PlantInputs {
            thrust: u.thrust + h * du.thrust,
            torque: u.torque + h * du.torque,
            contact_force: u.contact_force + h * du.contact_force,
            contact_torque: u.contact_torque + h * du.contact_torque,
            body_force: u.body_force + h * du.body_force,
        }
    }

    fn flatten(o: &Outputs) -> Vec<f64> {
        let mut out: Vec<f64> = o.rotation.transpose().as_slice().to_vec();
        out.extend(o.tool_tip_position.iter());
        out.extend(o.tool_tip_velocity.iter());
        out.extend([o.roll, o.pitch, o.yaw]);
        out
    }

    /// `|a − b| ≤ tolerance · max(|b|, 1e-3 of the largest |b|)`, element by element.
    fn assert_relative(actual: &[f64], expected: &[f64], tolerance: f64) -> f64 {
        let scale = expected.iter().fold(0.0f64, |m, e| m.max(e.abs()));
        let mut worst = 0.0f64;
        for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
            let relative = (a - e).abs() / e.abs().max(1e-3 * scale);
            assert!(
                relative <= tolerance,
                "element {i}: {a} vs {e}: relative {relative:e}"
            );
            worst = worst.max(relative);
        }
        worst
    }

    #[test]
    fn derivatives_are_the_core_rate_of_the_state() {
        let mut rng = Rng::new(11);
        let (p, u, x) = random_point(&mut rng);
        let (state, q) = from_vector(&x);
        let rate = Dynamics::new(&p, &u).rate(&Point::new(
            state.position,
            state.velocity,
            q,
            state.angular_velocity,
        ));
        let f = derivatives(&p, &u, &x);
        assert_eq!(f[0..3], *rate.position.as_slice());
        assert_eq!(f[3..6], *rate.velocity.as_slice());
        assert_eq!(
            f[6..10],
            [
                rate.attitude.w,
                rate.attitude.i,
                rate.attitude.j,
                rate.attitude.k
            ]
        );
        assert_eq!(f[10..13], *rate.angular_velocity.as_slice());
        // q̇ ⊥ q: |q| is a first integral.
        let dq_dot_q: f64 = (6..10).map(|i| f[i] * x[i]).sum();
        assert!(dq_dot_q.abs() <= 1e-15 * x[6..10].iter().map(|c| c * c).sum::<f64>());
        assert_eq!(
            to_vector(&PlantState::default(), &Quaternion::identity())[6..10],
            [1.0, 0.0, 0.0, 0.0]
        );
    }

    #[test]
    fn tangents_match_central_differences() {
        let mut rng = Rng::new(12);
        let h = 1e-5;
        let (mut worst_derivatives, mut worst_outputs) = (0.0f64, 0.0f64);
        for _ in 0..200 {
            let (p, u, x) = random_point(&mut rng);
            let dx = random_direction(&mut rng);
            let du = random_inputs(&mut rng);
            let exact = derivatives_tangent(&p, &u, &x, &dx, &du);
            let ahead = derivatives(&p, &moved_inputs(&u, &du, h), &moved(&x, &dx, h));
            let behind = derivatives(&p, &moved_inputs(&u, &du, -h), &moved(&x, &dx, -h));
            let central: Vec<f64> = (0..STATE_COUNT)
                .map(|i| (ahead[i] - behind[i]) / (2.0 * h))
                .collect();
            worst_derivatives = worst_derivatives.max(assert_relative(&exact, &central, 1e-6));

            let exact = flatten(&outputs_tangent(&p, &x, &dx));
            let ahead = flatten(&outputs(&p, &moved(&x, &dx, h)));
            let behind = flatten(&outputs(&p, &moved(&x, &dx, -h)));
            let central: Vec<f64> = ahead
                .iter()
                .zip(&behind)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect();
            worst_outputs = worst_outputs.max(assert_relative(&exact, &central, 1e-6));
        }
        println!(
            "tangents vs central differences (h = 1e-5) at 200 random states: worst relative error \
             {worst_derivatives:.2e} (derivatives), {worst_outputs:.2e} (outputs)"
        );
    }

    #[test]
    fn outputs_are_the_plant_state_outputs() {
        let mut rng = Rng::new(13);
        let (p, _, x) = random_point(&mut rng);
        let (state, _) = from_vector(&x);
        let o = outputs(&p, &x);
        assert_eq!(o.rotation, state.rotation());
        assert_eq!(
            o.tool_tip_position,
            state.tool_tip_position(&p.vehicle.tool_offset)
        );
        let orthonormality = (o.rotation.transpose() * o.rotation - Matrix3::identity()).norm();
        assert!(orthonormality <= 1e-15, "{orthonormality:e}");
    }

    #[test]
    fn escape_indicator_crosses_zero_at_the_limit() {
        let p = PlantParameters::default();
        let mut x = to_vector(&PlantState::default(), &Quaternion::identity());
        assert_eq!(escape_indicator(&p, &x), p.max_angular_rate);
        x[10..13].copy_from_slice(&[30.0, 40.0, 0.0]);
        assert_eq!(escape_indicator(&p, &x), 0.0);
        assert_eq!(nominals(&p)[10], 5.0);
    }
}
