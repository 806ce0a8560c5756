//! Tool-tip trajectory tracking, Sec. 4.1: the desired force (14), its allocation to thrust
//! and angular acceleration through (8), and the attitude torque (15).

use std::fmt;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::plant::RotationalState;
use crate::trajectory::Reference;
use crate::validate;
use crate::vehicle::VehicleModel;

/// The controller's model of the vehicle (its estimates) and its gains.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackerParameters {
    /// The estimates `m̂`, `Ĵ`, `d̂` and `g`.
    pub vehicle: VehicleModel,
    /// `k` of (14), N/m.
    pub position_gain: f64,
    /// `b` of (14), N s/m.
    pub velocity_gain: f64,
    /// `α` of (15), 1/s.
    pub rate_gain: f64,
    /// `β` of (15), N m s.
    pub angular_damping: f64,
    /// The measured contact force is `force_sensor_gain · f_e`.
    pub force_sensor_gain: f64,
    /// `ẇ3^d`, rad/s²: the yaw channel that (8) leaves free.
    pub yaw_acceleration: f64,
    /// `c`, 1/s: swing damping added to (14), beyond the paper; 0 is exactly the paper's law.
    pub swing_damping: f64,
}

impl Default for TrackerParameters {
    fn default() -> Self {
        Self {
            vehicle: VehicleModel::default(),
            position_gain: 4.0,
            velocity_gain: 4.0,
            rate_gain: 10.0,
            angular_damping: 0.02,
            force_sensor_gain: 1.0,
            yaw_acceleration: 0.0,
            swing_damping: 0.0,
        }
    }
}

/// A parameter set the law accepts but that will likely misbehave.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TrackerWarning {
    ToolBelowCentreOfMass { d3: f64 },
    NegativeSwingDamping { swing_damping: f64 },
}

impl fmt::Display for TrackerWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::ToolBelowCentreOfMass { d3 } => write!(
                f,
                "d[3] = {d3} > 0 puts the tool tip below the centre of mass: by Prop. 2 the internal \
                 dynamics of the tracking law are then unstable and the vehicle may escape in finite \
                 time; mount the tool above the centre of mass (d3 < 0)"
            ),
            Self::NegativeSwingDamping { swing_damping } => write!(
                f,
                "swing_damping = {swing_damping} < 0 feeds energy into the centre of mass's swing \
                 about the tool tip: the internal mode is destabilized; use c >= 0"
            ),
        }
    }
}

impl TrackerParameters {
    /// Refuses what the law cannot run with; warns of what it runs badly with.
    pub fn validate(&self) -> Result<Vec<TrackerWarning>, ParameterError> {
        self.vehicle.validate()?;
        validate::positive("k", self.position_gain, "the position gain of (14) in N/m")?;
        validate::positive(
            "b",
            self.velocity_gain,
            "the velocity gain of (14) in N s/m",
        )?;
        validate::positive(
            "alpha",
            self.rate_gain,
            "the angular rate gain of (15) in 1/s",
        )?;
        validate::non_negative(
            "beta",
            self.angular_damping,
            "the angular damping of (15) in N m s",
        )?;
        validate::finite(
            "force_sensor_gain",
            self.force_sensor_gain,
            "the measured contact force is force_sensor_gain * f_e",
        )?;
        validate::finite(
            "yaw_acceleration",
            self.yaw_acceleration,
            "the desired yaw acceleration in rad/s^2",
        )?;

        validate::finite(
            "swing_damping",
            self.swing_damping,
            "the swing damping c of the desired force, in 1/s",
        )?;

        self.vehicle.refuse_level_tool(
            "by Prop. 1, with d3 = 0 the thrust and the angular accelerations cannot produce an \
             arbitrary tool-tip force u",
        )?;
        let d3 = self.vehicle.tool_offset.z;
        let mut warnings = Vec::new();
        if d3 > 0.0 {
            warnings.push(TrackerWarning::ToolBelowCentreOfMass { d3 });
        }
        if self.swing_damping < 0.0 {
            warnings.push(TrackerWarning::NegativeSwingDamping {
                swing_damping: self.swing_damping,
            });
        }
        Ok(warnings)
    }
}

/// By default level (`R = I`), everything else zero.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrackerInputs {
    /// `y`, m, in {O}.
    pub tool_tip_position: Vector3<f64>,
    /// `ẏ`, m/s, in {O}.
    pub tool_tip_velocity: Vector3<f64>,
    /// `R` and `w`.
    pub rotational: RotationalState,
    /// `y_d`, `ẏ_d`, `ÿ_d`.
    pub reference: Reference,
    /// `f_e`, N, in {O}, as the force sensor sees it before its gain.
    pub contact_force: Vector3<f64>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrackerOutputs {
    /// `λ`, N.
    pub thrust: f64,
    /// `τ`, N m, in {B}.
    pub torque: Vector3<f64>,
    /// `ẇ^d`, rad/s², in {B}.
    pub desired_angular_acceleration: Vector3<f64>,
    /// `u`, N, in {O}: (14) minus the measured force `f̂_e`, plus the swing term if `c ≠ 0`.
    pub desired_force: Vector3<f64>,
    /// `e = y − y_d`, m.
    pub tracking_error: Vector3<f64>,
}

/// The tracking law. `desired_rate_integral` is `∫ ẇ^d dt` of (15), state that the caller owns
/// and moves on with [`advance_rate_integral`]. Assumes parameters that passed `validate`.
pub fn tracking_law(
    p: &TrackerParameters,
    input: &TrackerInputs,
    desired_rate_integral: &Vector3<f64>,
) -> TrackerOutputs {
    let (m, d) = (p.vehicle.mass, p.vehicle.tool_offset);
    let (r, w) = (
        &input.rotational.rotation,
        &input.rotational.angular_velocity,
    );
    let e3 = Vector3::z();

    // The force sensor's reading f̂_e, cancelled in u so that m ÿ = u when the estimate is exact.
    let measured_force = p.force_sensor_gain * input.contact_force;

    // (14)
    let tracking_error = input.tool_tip_position - input.reference.position;
    let mut desired_force = m * input.reference.acceleration
        - p.velocity_gain * (input.tool_tip_velocity - input.reference.velocity)
        - p.position_gain * tracking_error
        - measured_force;
    // Beyond the paper: move the tool tip (the pivot) with the swing of the centre of mass
    // (the load), as a crane trolley damps its load: + c m (ẋ − ẏ), ẋ − ẏ = −R S(w) d. Skipped
    // at c = 0 so that the paper's law stays bit-identical.
    if p.swing_damping != 0.0 {
        desired_force -= p.swing_damping * m * (r * w.cross(&d));
    }

    // (8), in {B}: m S(d) ẇ + λ e3 = Rᵀ(−u + m g e3) + m S²(w) d =: v'
    // (Sec. 4.1's rewriting of (8) has a stray R before S²(w); see docs/design.md, section 3).
    let v =
        r.transpose() * (m * p.vehicle.gravity * e3 - desired_force) + m * w.cross(&w.cross(&d));
    // Rows of m S(d) ẇ: m(d2 ẇ3 − d3 ẇ2), m(d3 ẇ1 − d1 ẇ3), m(d1 ẇ2 − d2 ẇ1); ẇ3 is given.
    let yaw_acceleration = p.yaw_acceleration;
    let pitch_acceleration = (d.y * yaw_acceleration - v.x / m) / d.z;
    let roll_acceleration = (v.y / m + d.x * yaw_acceleration) / d.z;
    let thrust = v.z - m * (d.x * pitch_acceleration - d.y * roll_acceleration);
    let desired_angular_acceleration =
        Vector3::new(roll_acceleration, pitch_acceleration, yaw_acceleration);

    // (15), plus the measured tool reaction d × Rᵀ f̂_e of (4): (15) neglects τ_c because
    // f_e ≈ 0 in free flight, and subtracting the measurement keeps that true in contact.
    // The tracker sees no contact torque τ_e, so none is compensated.
    let measured_tool_torque = d.cross(&(r.transpose() * measured_force));
    let rate_error = w - desired_rate_integral;
    let torque = w.cross(&(p.vehicle.inertia * w))
        + p.vehicle.inertia * (desired_angular_acceleration - p.rate_gain * rate_error)
        - p.angular_damping * w
        - measured_tool_torque;

    TrackerOutputs {
        thrust,
        torque,
        desired_angular_acceleration,
        desired_force,
        tracking_error,
    }
}

/// `∫ ẇ^d dt` over one communication step of length `h`, with `ẇ^d` held over it.
pub fn advance_rate_integral(
    integral: &Vector3<f64>,
    desired_angular_acceleration: &Vector3<f64>,
    h: f64,
) -> Vector3<f64> {
    integral + desired_angular_acceleration * h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::so3::hat;
    use crate::test_support::{Rng, Spoiled, assert_close, random_cases};

    fn random_inputs(rng: &mut Rng) -> TrackerInputs {
        TrackerInputs {
            tool_tip_position: rng.vector(2.0),
            tool_tip_velocity: rng.vector(1.0),
            rotational: RotationalState {
                rotation: rng.attitude().to_rotation_matrix().into_inner(),
                angular_velocity: rng.vector(3.0),
            },
            reference: Reference {
                position: rng.vector(2.0),
                velocity: rng.vector(1.0),
                acceleration: rng.vector(2.0),
            },
            contact_force: rng.vector(5.0),
        }
    }

    #[test]
    fn allocation_produces_the_desired_force() {
        random_cases(11, 1000, |case, rng| {
            let p = TrackerParameters {
                vehicle: VehicleModel {
                    mass: rng.uniform(0.5, 2.0),
                    tool_offset: Vector3::new(
                        rng.uniform(-0.5, 0.5),
                        if case % 2 == 0 {
                            0.0
                        } else {
                            rng.uniform(-0.3, 0.3)
                        },
                        rng.uniform(-0.5, -0.05),
                    ),
                    ..VehicleModel::default()
                },
                force_sensor_gain: rng.uniform(0.9, 1.1),
                yaw_acceleration: if case % 3 == 0 {
                    0.0
                } else {
                    rng.uniform(-5.0, 5.0)
                },
                ..TrackerParameters::default()
            };
            let input = random_inputs(rng);
            let out = tracking_law(&p, &input, &rng.vector(1.0));
            let (r, w, d) = (
                input.rotational.rotation,
                input.rotational.angular_velocity,
                p.vehicle.tool_offset,
            );
            let w_dot = out.desired_angular_acceleration;
            // (7): m R [S(ẇ^d) + S²(w)] d − λ R e3 + m g e3 = u
            let produced = p.vehicle.mass * r * (hat(&w_dot) + hat(&w) * hat(&w)) * d
                - out.thrust * r * Vector3::z()
                + p.vehicle.mass * p.vehicle.gravity * Vector3::z();
            // Round-off of a few dozen products of terms of size m g; division by |d3| ≥ 0.05
            // amplifies it by at most 20.
            let scale = out
                .desired_force
                .norm()
                .max(p.vehicle.mass * p.vehicle.gravity);
            assert!(
                (produced - out.desired_force).norm() <= 1e-12 * scale,
                "case {case}"
            );
            assert_eq!(w_dot.z, p.yaw_acceleration);
        });
    }

    #[test]
    fn desired_force_and_torque_follow_14_and_15() {
        let mut rng = Rng::new(12);
        let p = TrackerParameters {
            force_sensor_gain: 1.05,
            angular_damping: 0.1,
            ..TrackerParameters::default()
        };
        for _ in 0..100 {
            let input = random_inputs(&mut rng);
            let integral = rng.vector(1.0);
            let out = tracking_law(&p, &input, &integral);
            let e = input.tool_tip_position - input.reference.position;
            let u = p.vehicle.mass * input.reference.acceleration
                - p.velocity_gain * (input.tool_tip_velocity - input.reference.velocity)
                - p.position_gain * e
                - p.force_sensor_gain * input.contact_force;
            assert_eq!(out.tracking_error, e);
            assert_close(&out.desired_force, &u, 1e-15);
            let (w, j) = (input.rotational.angular_velocity, p.vehicle.inertia);
            let tool_torque = p
                .vehicle
                .tool_offset
                .cross(&(input.rotational.rotation.transpose() * (1.05 * input.contact_force)));
            let torque = w.cross(&(j * w))
                + j * (out.desired_angular_acceleration - p.rate_gain * (w - integral))
                - p.angular_damping * w
                - tool_torque;
            assert_close(&out.torque, &torque, 1e-14);
        }
    }

    #[test]
    fn hover_needs_m_g_and_no_torque() {
        let p = TrackerParameters::default();
        let out = tracking_law(&p, &TrackerInputs::default(), &Vector3::zeros());
        assert_eq!(out.thrust, p.vehicle.mass * p.vehicle.gravity);
        assert_eq!(out.torque, Vector3::zeros());
        assert_eq!(out.desired_angular_acceleration, Vector3::zeros());
    }

    #[test]
    fn rate_integral_moves_by_the_held_acceleration() {
        let next = advance_rate_integral(
            &Vector3::new(1.0, 2.0, 3.0),
            &Vector3::new(10.0, -20.0, 0.0),
            1e-3,
        );
        assert_close(&next, &Vector3::new(1.01, 1.98, 3.0), 1e-15);
    }

    #[test]
    fn proposition_1_refuses_a_tool_level_with_the_centre_of_mass() {
        for d3 in [0.0, 1e-4, -1e-4] {
            let mut p = TrackerParameters::default();
            p.vehicle.tool_offset = Vector3::new(0.3, 0.0, d3);
            let error = p.validate().unwrap_err();
            assert_eq!(error.parameter, "d[3]");
            assert!(
                error.message.contains("Prop. 1") && error.message.contains("d3 < 0"),
                "{error}"
            );
        }
    }

    #[test]
    fn proposition_2_warns_of_a_tool_below_the_centre_of_mass() {
        assert_eq!(TrackerParameters::default().validate(), Ok(vec![]));
        let mut p = TrackerParameters::default();
        p.vehicle.tool_offset = Vector3::new(0.3, 0.0, 0.2);
        let warnings = p.validate().unwrap();
        assert_eq!(
            warnings,
            vec![TrackerWarning::ToolBelowCentreOfMass { d3: 0.2 }]
        );
        let text = warnings[0].to_string();
        assert!(
            text.contains("Prop. 2") && text.contains("finite time") && text.contains("d3 < 0"),
            "{text}"
        );
    }

    #[test]
    fn validate_names_the_bad_parameter() {
        let cases: [Spoiled<TrackerParameters>; 10] = [
            ("m", |p| p.vehicle.mass = 0.0),
            ("J", |p| p.vehicle.inertia[(2, 2)] = -1.0),
            ("d[1]", |p| p.vehicle.tool_offset.x = f64::NAN),
            ("g", |p| p.vehicle.gravity = f64::INFINITY),
            ("k", |p| p.position_gain = 0.0),
            ("b", |p| p.velocity_gain = -1.0),
            ("alpha", |p| p.rate_gain = 0.0),
            ("beta", |p| p.angular_damping = -0.01),
            ("force_sensor_gain", |p| p.force_sensor_gain = f64::NAN),
            ("yaw_acceleration", |p| p.yaw_acceleration = f64::INFINITY),
        ];
        for (parameter, spoil) in cases {
            let mut p = TrackerParameters::default();
            spoil(&mut p);
            assert_eq!(p.validate().expect_err(parameter).parameter, parameter);
        }
    }
}
