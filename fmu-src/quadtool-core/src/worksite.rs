//! The worksite: a spring-damper holding the tool tip (Sec. 4.2), with optional rotational
//! friction.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::validate;

const ANCHOR_NAMES: [&str; 3] = ["y_s[1]", "y_s[2]", "y_s[3]"];

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorksiteParameters {
    /// `K`, N/m.
    pub stiffness: f64,
    /// `B`, N s/m.
    pub damping: f64,
    /// `y_s`, the spring's rest point, m, in {O}.
    pub anchor: Vector3<f64>,
    /// `B_rot`, N m s.
    pub rotational_damping: f64,
}

impl Default for WorksiteParameters {
    fn default() -> Self {
        Self {
            stiffness: 500.0,
            damping: 20.0,
            anchor: Vector3::zeros(),
            rotational_damping: 0.0,
        }
    }
}

impl WorksiteParameters {
    pub fn validate(&self) -> Result<(), ParameterError> {
        validate::non_negative("K", self.stiffness, "the contact stiffness in N/m")?;
        validate::non_negative("B", self.damping, "the contact damping in N s/m")?;
        validate::finite_vector(&ANCHOR_NAMES, &self.anchor, "the contact's rest point in m")?;
        validate::non_negative(
            "B_rot",
            self.rotational_damping,
            "the rotational friction in N m s",
        )
    }
}

/// The worksite's force and torque on the tool tip, in {O}.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// `f_e`, N.
    pub force: Vector3<f64>,
    /// `τ_e`, N m.
    pub torque: Vector3<f64>,
}

/// `f_e = −B ẏ − K (y − y_s)` (Sec. 4.2) and `τ_e = −B_rot R w`, friction against the
/// vehicle's angular velocity in {O}.
pub fn contact(
    p: &WorksiteParameters,
    tool_tip_position: &Vector3<f64>,
    tool_tip_velocity: &Vector3<f64>,
    rotation: &Matrix3<f64>,
    angular_velocity: &Vector3<f64>,
) -> Contact {
    Contact {
        force: -p.damping * tool_tip_velocity - p.stiffness * (tool_tip_position - p.anchor),
        torque: -p.rotational_damping * (rotation * angular_velocity),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{assert_close, random_cases};

    #[test]
    fn spring_damper_and_rotational_friction() {
        random_cases(31, 100, |_, rng| {
            let p = WorksiteParameters {
                stiffness: rng.uniform(0.0, 1000.0),
                damping: rng.uniform(0.0, 50.0),
                anchor: rng.vector(1.0),
                rotational_damping: rng.uniform(0.0, 1.0),
            };
            let (y, y_dot, w) = (rng.vector(1.0), rng.vector(1.0), rng.vector(3.0));
            let r = rng.attitude().to_rotation_matrix().into_inner();
            let c = contact(&p, &y, &y_dot, &r, &w);
            for i in 0..3 {
                let force = -p.damping * y_dot[i] - p.stiffness * (y[i] - p.anchor[i]);
                assert!((c.force[i] - force).abs() <= 1e-15 * force.abs().max(1.0));
            }
            assert_close(&c.torque, &(-p.rotational_damping * (r * w)), 1e-15);
        });
        let at_rest = contact(
            &WorksiteParameters::default(),
            &Vector3::zeros(),
            &Vector3::zeros(),
            &Matrix3::identity(),
            &Vector3::zeros(),
        );
        assert_eq!(at_rest, Contact::default());
    }

    #[test]
    fn validate_refuses_negative_or_non_finite_values() {
        assert_eq!(WorksiteParameters::default().validate(), Ok(()));
        let base = WorksiteParameters::default();
        let cases = [
            (
                "K",
                WorksiteParameters {
                    stiffness: -1.0,
                    ..base
                },
            ),
            (
                "B",
                WorksiteParameters {
                    damping: -0.1,
                    ..base
                },
            ),
            (
                "B_rot",
                WorksiteParameters {
                    rotational_damping: -1e-3,
                    ..base
                },
            ),
            (
                "K",
                WorksiteParameters {
                    stiffness: f64::NAN,
                    ..base
                },
            ),
            (
                "y_s[1]",
                WorksiteParameters {
                    anchor: Vector3::new(f64::INFINITY, 0.0, 0.0),
                    ..base
                },
            ),
        ];
        for (parameter, p) in cases {
            assert_eq!(p.validate().expect_err(parameter).parameter, parameter);
        }
    }
}
