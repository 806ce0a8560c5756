//! Tool rotation with the tool tip held, Sec. 4.2: the screwdriver about the N-axis,
//! (17)-(19), and the vertical jack about the E-axis, (20).

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::plant::RotationalState;
use crate::so3;
use crate::validate;
use crate::vehicle::VehicleModel;
use crate::worksite::Contact;

validate::coded_enum! {
    /// The axis the tool turns about; body and inertial axis coincide in the paper's motions.
    pub enum RotationAxis for "axis" {
        /// 1: screwdriver, `R` of (10).
        North = 1, "N-axis, screwdriver";
        /// 2: vertical jack, `R` of (12).
        East = 2, "E-axis, vertical jack";
    }
}

impl RotationAxis {
    pub fn unit_vector(self) -> Vector3<f64> {
        match self {
            Self::North => Vector3::x(),
            Self::East => Vector3::y(),
        }
    }

    /// The rotation by `angle` about this axis: (10) or (12).
    pub fn rotation(self, angle: f64) -> Matrix3<f64> {
        let (s, c) = angle.sin_cos();
        match self {
            Self::North => Matrix3::new(
                1.0, 0.0, 0.0, //
                0.0, c, -s, //
                0.0, s, c,
            ),
            Self::East => Matrix3::new(
                c, 0.0, s, //
                0.0, 1.0, 0.0, //
                -s, 0.0, c,
            ),
        }
    }

    /// The angle `θ` that `rotation` has about this axis, read as if it were (10) or (12).
    pub fn angle(self, rotation: &Matrix3<f64>) -> f64 {
        match self {
            Self::North => rotation[(2, 1)].atan2(rotation[(2, 2)]),
            Self::East => rotation[(0, 2)].atan2(rotation[(0, 0)]),
        }
    }
}

/// The law's model of the vehicle (its estimates), the motion it commands and its gains.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotatorParameters {
    pub axis: RotationAxis,
    /// `θmax` of (18), rad.
    pub theta_max: f64,
    /// `ω / w_n`: the commanded frequency relative to the natural one.
    pub omega_ratio: f64,
    /// The estimates `m̂`, `Ĵ`, `d̂` and `g`.
    pub vehicle: VehicleModel,
    /// Rate gain `α` of (19), 1/s.
    pub alpha: f64,
    /// Attitude gain `β` of (19), 1/s².
    pub beta: f64,
    /// The measured contact force and torque are `force_sensor_gain · (f_e, τ_e)`.
    pub force_sensor_gain: f64,
}

impl Default for RotatorParameters {
    fn default() -> Self {
        Self {
            axis: RotationAxis::North,
            theta_max: std::f64::consts::FRAC_PI_6,
            omega_ratio: 1.0,
            vehicle: VehicleModel::default(),
            alpha: 20.0,
            beta: 100.0,
            force_sensor_gain: 1.0,
        }
    }
}

impl RotatorParameters {
    pub fn validate(&self) -> Result<(), ParameterError> {
        if !(self.theta_max > 0.0 && self.theta_max < FRAC_PI_2) {
            return Err(validate::refuse(
                "theta_max",
                format!(
                    "theta_max = {} must be in (0, pi/2) rad (the amplitude of the commanded tool \
                     rotation theta_d = theta_max sin(omega t) of (18))",
                    self.theta_max
                ),
            ));
        }
        validate::positive(
            "omega_ratio",
            self.omega_ratio,
            "the commanded frequency over w_n = sqrt(g/|d3|)",
        )?;
        self.vehicle.validate()?;
        // w_n = sqrt(g/|d3|) of (18) must be positive: g = 0 would command no motion.
        validate::positive(
            "g",
            self.vehicle.gravity,
            "gravitational acceleration along +D, in m/s^2",
        )?;
        self.vehicle
            .refuse_level_tool("the natural frequency w_n = sqrt(g/|d3|) of (18) is undefined")?;
        validate::positive("alpha", self.alpha, "the angular rate gain of (19) in 1/s")?;
        validate::positive("beta", self.beta, "the attitude gain of (19) in 1/s^2")?;
        validate::finite(
            "force_sensor_gain",
            self.force_sensor_gain,
            "the measured contact force and torque are force_sensor_gain * (f_e, tau_e)",
        )
    }

    /// `ω = omega_ratio · w_n`, the frequency of `θ^d`.
    pub fn angular_frequency(&self) -> f64 {
        self.omega_ratio * self.vehicle.natural_frequency()
    }
}

/// By default level (`R = I`), everything else zero.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RotatorInputs {
    /// `R` and `w`.
    pub rotational: RotationalState,
    /// `f_e` and `τ_e`, in {O}, before the sensor's gain.
    pub contact: Contact,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RotatorOutputs {
    /// `λ`, N.
    pub thrust: f64,
    /// `τ`, N m, in {B}.
    pub torque: Vector3<f64>,
    /// `θ`, the measured angle about the axis, rad.
    pub theta: f64,
    /// `θ^d` of (18), rad.
    pub theta_d: f64,
    /// `w_n = √(g/|d3|)`, rad/s.
    pub omega_n: f64,
}

/// The rotation law at `time`. Assumes parameters that passed `validate`.
pub fn rotation_law(p: &RotatorParameters, time: f64, input: &RotatorInputs) -> RotatorOutputs {
    let (m, d, g) = (p.vehicle.mass, p.vehicle.tool_offset, p.vehicle.gravity);
    let (r, w) = (
        &input.rotational.rotation,
        &input.rotational.angular_velocity,
    );
    let axis = p.axis.unit_vector();

    // (18) and its derivatives.
    let omega = p.angular_frequency();
    let (sin, cos) = (omega * time).sin_cos();
    let theta_d = p.theta_max * sin;
    let theta_d_rate = p.theta_max * omega * cos;
    let theta_d_acceleration = -omega * omega * theta_d;

    // (19) in 3-D: e_R is the rotation vector of R_dᵀR, which is (θ − θ^d) a for the paper's
    // pure rotations, so the scalar law is recovered exactly.
    let attitude_error = so3::attitude_error(&p.axis.rotation(theta_d), r);
    let desired_rate = theta_d_rate * axis;
    let desired_acceleration = theta_d_acceleration * axis;
    // τ_c of (4) from the measured force and torque.
    let measured_tool_torque = p.force_sensor_gain
        * (d.cross(&(r.transpose() * input.contact.force)) + r.transpose() * input.contact.torque);
    let torque = w.cross(&(p.vehicle.inertia * w))
        + p.vehicle.inertia
            * (desired_acceleration - p.alpha * (w - desired_rate) - p.beta * attitude_error)
        - measured_tool_torque;

    // Third rows of (17) and (20) with f_e = 0; (20)'s ẇ2 is the commanded θ̈2^d.
    let theta = p.axis.angle(r);
    let axis_rate = w.dot(&axis);
    let thrust = match p.axis {
        RotationAxis::North => m * g * theta.cos() - m * d.z * axis_rate * axis_rate,
        RotationAxis::East => {
            -m * d.x * theta_d_acceleration - m * d.z * axis_rate * axis_rate + m * g * theta.cos()
        }
    };

    RotatorOutputs {
        thrust,
        torque,
        theta,
        theta_d,
        omega_n: p.vehicle.natural_frequency(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{Rng, Spoiled, assert_close};

    /// The paper's scalar law (19) for a pure rotation `θ`, `w = θ̇ a` with diagonal J.
    fn scalar_torque(p: &RotatorParameters, time: f64, theta: f64, rate: f64) -> f64 {
        let omega = p.angular_frequency();
        let theta_d = p.theta_max * (omega * time).sin();
        let theta_d_rate = p.theta_max * omega * (omega * time).cos();
        let theta_d_acceleration = -omega * omega * theta_d;
        let j = p.vehicle.inertia.diagonal().dot(&p.axis.unit_vector());
        j * (theta_d_acceleration - p.alpha * (rate - theta_d_rate) - p.beta * (theta - theta_d))
    }

    #[test]
    fn pure_rotations_follow_the_scalar_law() {
        let mut rng = Rng::new(21);
        for axis in [RotationAxis::North, RotationAxis::East] {
            let p = RotatorParameters {
                axis,
                omega_ratio: 0.5,
                ..RotatorParameters::default()
            };
            let a = axis.unit_vector();
            for _ in 0..200 {
                let (time, theta, rate) = (
                    rng.uniform(0.0, 10.0),
                    rng.uniform(-1.2, 1.2),
                    rng.uniform(-3.0, 3.0),
                );
                let input = RotatorInputs {
                    rotational: RotationalState {
                        rotation: axis.rotation(theta),
                        angular_velocity: rate * a,
                    },
                    ..RotatorInputs::default()
                };
                let out = rotation_law(&p, time, &input);
                // Round-off only: the one inexact step is atan2 of the relative rotation.
                assert_close(
                    &out.torque,
                    &(scalar_torque(&p, time, theta, rate) * a),
                    1e-12,
                );
                assert!((out.theta - theta).abs() <= 1e-15);
                assert_eq!(
                    out.theta_d,
                    p.theta_max * (p.angular_frequency() * time).sin()
                );
                let (m, d, g) = (p.vehicle.mass, p.vehicle.tool_offset, p.vehicle.gravity);
                let thrust = match axis {
                    RotationAxis::North => m * g * theta.cos() - m * d.z * rate * rate,
                    RotationAxis::East => {
                        let theta_d_acceleration = -p.angular_frequency().powi(2) * out.theta_d;
                        -m * d.x * theta_d_acceleration - m * d.z * rate * rate
                            + m * g * theta.cos()
                    }
                };
                assert!((out.thrust - thrust).abs() <= 1e-14 * m * g);
            }
        }
    }

    #[test]
    fn starts_level_with_thrust_m_g() {
        for axis in [RotationAxis::North, RotationAxis::East] {
            let p = RotatorParameters {
                axis,
                ..RotatorParameters::default()
            };
            let out = rotation_law(&p, 0.0, &RotatorInputs::default());
            assert_eq!(out.thrust, p.vehicle.mass * p.vehicle.gravity);
            assert_eq!((out.theta, out.theta_d), (0.0, 0.0));
            assert_eq!(out.omega_n, (9.81f64 / 0.2).sqrt());
            // At t = 0 only the feed-forward rate term J α θ̇^d a acts.
            let expected = p.vehicle.inertia
                * (p.alpha * p.theta_max * p.angular_frequency() * axis.unit_vector());
            assert_close(&out.torque, &expected, 1e-15);
        }
    }

    #[test]
    fn measured_contact_reaction_is_cancelled() {
        let mut rng = Rng::new(22);
        let p = RotatorParameters {
            force_sensor_gain: 1.05,
            ..RotatorParameters::default()
        };
        for _ in 0..100 {
            let free = RotatorInputs {
                rotational: RotationalState {
                    rotation: rng.attitude().to_rotation_matrix().into_inner(),
                    angular_velocity: rng.vector(2.0),
                },
                ..RotatorInputs::default()
            };
            let loaded = RotatorInputs {
                contact: Contact {
                    force: rng.vector(10.0),
                    torque: rng.vector(1.0),
                },
                ..free
            };
            let time = rng.uniform(0.0, 5.0);
            let rt = free.rotational.rotation.transpose();
            let tool_torque = 1.05
                * (p.vehicle.tool_offset.cross(&(rt * loaded.contact.force))
                    + rt * loaded.contact.torque);
            let difference =
                rotation_law(&p, time, &free).torque - rotation_law(&p, time, &loaded).torque;
            assert_close(&difference, &tool_torque, 1e-14);
        }
    }

    #[test]
    fn axis_codes() {
        assert_eq!(RotationAxis::try_from(1), Ok(RotationAxis::North));
        assert_eq!(RotationAxis::try_from(2), Ok(RotationAxis::East));
        for code in [0, 3, -1] {
            let error = RotationAxis::try_from(code).unwrap_err();
            assert_eq!(error.parameter, "axis");
            assert!(
                error
                    .message
                    .starts_with(&format!("axis = {code} must be 1"))
            );
        }
        assert_eq!(i32::from(RotationAxis::East), 2);
    }

    #[test]
    fn validate_names_the_bad_parameter() {
        assert_eq!(RotatorParameters::default().validate(), Ok(()));
        let cases: [Spoiled<RotatorParameters>; 12] = [
            ("theta_max", |p| p.theta_max = 0.0),
            ("theta_max", |p| p.theta_max = FRAC_PI_2),
            ("theta_max", |p| p.theta_max = f64::NAN),
            ("omega_ratio", |p| p.omega_ratio = 0.0),
            ("m", |p| p.vehicle.mass = -1.0),
            ("J", |p| p.vehicle.inertia[(0, 2)] = 0.01),
            ("g", |p| p.vehicle.gravity = 0.0),
            ("d[3]", |p| p.vehicle.tool_offset.z = 0.0),
            ("alpha", |p| p.alpha = 0.0),
            ("alpha", |p| p.alpha = -20.0),
            ("beta", |p| p.beta = 0.0),
            ("force_sensor_gain", |p| p.force_sensor_gain = f64::INFINITY),
        ];
        for (parameter, spoil) in cases {
            let mut p = RotatorParameters::default();
            spoil(&mut p);
            assert_eq!(p.validate().expect_err(parameter).parameter, parameter);
        }
    }
}
