//! Desired tool-tip paths `y_d(t)` with analytic derivatives.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::validate;

validate::coded_enum! {
    pub enum TrajectoryShape for "shape" {
        /// 1: the saddle of Fig. 5.
        Saddle = 1, "saddle";
        /// 2: stay at `center`.
        Hold = 2, "hold";
        /// 3: minimum-jerk from `center` to `target`, then stay.
        Approach = 3, "approach";
    }
}

const CENTER_NAMES: [&str; 3] = ["center[1]", "center[2]", "center[3]"];
const TARGET_NAMES: [&str; 3] = ["target[1]", "target[2]", "target[3]"];

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryParameters {
    pub shape: TrajectoryShape,
    /// m, in {O}: the saddle's centre, the point held, the approach's start.
    pub center: Vector3<f64>,
    /// Saddle radius `r`, m.
    pub radius: f64,
    /// Saddle angular frequency `ω`, rad/s.
    pub omega: f64,
    /// Saddle height `a`, m.
    pub amplitude: f64,
    /// Approach end point, m, in {O}.
    pub target: Vector3<f64>,
    /// Approach time, s.
    pub duration: f64,
}

impl Default for TrajectoryParameters {
    /// The saddle of Fig. 5.
    fn default() -> Self {
        Self {
            shape: TrajectoryShape::Saddle,
            center: Vector3::new(0.0, 0.0, -1.0),
            radius: 0.5,
            omega: 1.0,
            amplitude: 0.2,
            target: Vector3::new(0.5, 0.0, -1.5),
            duration: 5.0,
        }
    }
}

impl TrajectoryParameters {
    pub fn validate(&self) -> Result<(), ParameterError> {
        validate::finite_vector(
            &CENTER_NAMES,
            &self.center,
            "the path's centre or start point, in m",
        )?;
        validate::non_negative("radius", self.radius, "the saddle's radius in m")?;
        validate::finite(
            "omega",
            self.omega,
            "the saddle's angular frequency in rad/s",
        )?;
        validate::finite("amplitude", self.amplitude, "the saddle's height in m")?;
        validate::finite_vector(
            &TARGET_NAMES,
            &self.target,
            "the approach's end point, in m",
        )?;
        if self.shape == TrajectoryShape::Approach {
            validate::positive("duration", self.duration, "the approach's duration in s")
        } else {
            validate::finite("duration", self.duration, "the approach's duration in s")
        }
    }
}

/// `y_d`, `ẏ_d`, `ÿ_d`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
}

impl Reference {
    fn at_rest(position: Vector3<f64>) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        }
    }
}

pub fn reference(p: &TrajectoryParameters, time: f64) -> Reference {
    match p.shape {
        TrajectoryShape::Saddle => saddle(p, time),
        TrajectoryShape::Hold => Reference::at_rest(p.center),
        TrajectoryShape::Approach => approach(p, time),
    }
}

/// Fig. 5: `y_d = center + (r cos ωt, r sin ωt, −a cos 2ωt)`.
fn saddle(p: &TrajectoryParameters, time: f64) -> Reference {
    let (r, a, w) = (p.radius, p.amplitude, p.omega);
    let (sin, cos) = (w * time).sin_cos();
    let (sin2, cos2) = (2.0 * w * time).sin_cos();
    Reference {
        position: p.center + Vector3::new(r * cos, r * sin, -a * cos2),
        velocity: Vector3::new(-r * w * sin, r * w * cos, 2.0 * a * w * sin2),
        acceleration: w * w * Vector3::new(-r * cos, -r * sin, 4.0 * a * cos2),
    }
}

/// Minimum jerk: `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`, `τ = t / duration`; velocity and acceleration
/// vanish at both ends, so holding before and after keeps all three continuous.
fn approach(p: &TrajectoryParameters, time: f64) -> Reference {
    if time <= 0.0 {
        return Reference::at_rest(p.center);
    }
    if time >= p.duration {
        return Reference::at_rest(p.target);
    }
    let t = time / p.duration;
    let s = t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
    let s_rate = 30.0 * t * t * (1.0 - t) * (1.0 - t) / p.duration;
    let s_acceleration = 60.0 * t * (1.0 + t * (-3.0 + 2.0 * t)) / (p.duration * p.duration);
    let travel = p.target - p.center;
    Reference {
        position: p.center + s * travel,
        velocity: s_rate * travel,
        acceleration: s_acceleration * travel,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_close;

    fn shapes() -> [TrajectoryParameters; 4] {
        let saddle = TrajectoryParameters::default();
        [
            saddle,
            TrajectoryParameters {
                omega: 2.5,
                radius: 0.3,
                amplitude: -0.4,
                ..saddle
            },
            TrajectoryParameters {
                shape: TrajectoryShape::Hold,
                ..saddle
            },
            TrajectoryParameters {
                shape: TrajectoryShape::Approach,
                ..saddle
            },
        ]
    }

    #[test]
    fn derivatives_agree_with_finite_differences() {
        let delta = 1e-6;
        let times = [
            -1.0,
            -delta,
            0.0,
            delta,
            0.3,
            1.7,
            2.5,
            4.0,
            5.0 - delta,
            5.0,
            5.0 + delta,
            7.3,
        ];
        for p in shapes() {
            for t in times {
                let ahead = reference(&p, t + delta);
                let behind = reference(&p, t - delta);
                let here = reference(&p, t);
                // Central differences are off by δ²|third derivative|/6 where the path is smooth
                // and by δ|jerk jump|/4 ≈ 1e-7 across the approach's ends (the jerk there jumps
                // by 60 |target − center| / duration³ ≈ 0.34 m/s³); round-off adds ε|y|/δ ≈ 1e-10.
                let tolerance = 1e-6;
                assert_close(
                    &here.velocity,
                    &((ahead.position - behind.position) / (2.0 * delta)),
                    tolerance,
                );
                assert_close(
                    &here.acceleration,
                    &((ahead.velocity - behind.velocity) / (2.0 * delta)),
                    tolerance,
                );
            }
        }
    }

    #[test]
    fn saddle_values() {
        let p = TrajectoryParameters::default();
        let start = reference(&p, 0.0);
        assert_eq!(start.position, p.center + Vector3::new(0.5, 0.0, -0.2));
        assert_eq!(start.velocity, Vector3::new(0.0, 0.5, 0.0));
        assert_eq!(start.acceleration, Vector3::new(-0.5, 0.0, 0.8));
        let quarter = reference(&p, std::f64::consts::FRAC_PI_2);
        assert_close(
            &quarter.position,
            &(p.center + Vector3::new(0.0, 0.5, 0.2)),
            1e-15,
        );
    }

    #[test]
    fn hold_stays_at_the_center() {
        let p = TrajectoryParameters {
            shape: TrajectoryShape::Hold,
            ..TrajectoryParameters::default()
        };
        for t in [-1.0, 0.0, 3.0, 100.0] {
            assert_eq!(reference(&p, t), Reference::at_rest(p.center));
        }
    }

    #[test]
    fn approach_goes_from_rest_at_center_to_rest_at_target() {
        let p = TrajectoryParameters {
            shape: TrajectoryShape::Approach,
            ..TrajectoryParameters::default()
        };
        assert_eq!(reference(&p, -1.0), Reference::at_rest(p.center));
        assert_eq!(reference(&p, 0.0), Reference::at_rest(p.center));
        assert_eq!(reference(&p, p.duration), Reference::at_rest(p.target));
        assert_eq!(reference(&p, 60.0), Reference::at_rest(p.target));
        let middle = reference(&p, 0.5 * p.duration);
        assert_close(&middle.position, &(0.5 * (p.center + p.target)), 1e-15);
        assert_close(&middle.acceleration, &Vector3::zeros(), 1e-15);
        // Continuous at both ends.
        for (edge, at_rest) in [(0.0, p.center), (p.duration, p.target)] {
            for t in [edge - 1e-9, edge + 1e-9] {
                let r = reference(&p, t);
                assert_close(&r.position, &at_rest, 1e-12);
                assert_close(&r.velocity, &Vector3::zeros(), 1e-12);
                assert_close(&r.acceleration, &Vector3::zeros(), 1e-8);
            }
        }
    }

    #[test]
    fn validate_and_shape_codes() {
        assert_eq!(TrajectoryParameters::default().validate(), Ok(()));
        let approach = TrajectoryParameters {
            shape: TrajectoryShape::Approach,
            ..TrajectoryParameters::default()
        };
        let cases = [
            (
                "radius",
                TrajectoryParameters {
                    radius: -0.1,
                    ..approach
                },
            ),
            (
                "omega",
                TrajectoryParameters {
                    omega: f64::NAN,
                    ..approach
                },
            ),
            (
                "amplitude",
                TrajectoryParameters {
                    amplitude: f64::INFINITY,
                    ..approach
                },
            ),
            (
                "center[2]",
                TrajectoryParameters {
                    center: Vector3::new(0.0, f64::NAN, 0.0),
                    ..approach
                },
            ),
            (
                "target[3]",
                TrajectoryParameters {
                    target: Vector3::new(0.0, 0.0, f64::NAN),
                    ..approach
                },
            ),
            (
                "duration",
                TrajectoryParameters {
                    duration: 0.0,
                    ..approach
                },
            ),
        ];
        for (parameter, p) in cases {
            assert_eq!(p.validate().expect_err(parameter).parameter, parameter);
        }
        // The duration only matters to the approach.
        assert_eq!(
            TrajectoryParameters {
                duration: 0.0,
                ..TrajectoryParameters::default()
            }
            .validate(),
            Ok(())
        );
        for code in 1..=3 {
            assert_eq!(i32::from(TrajectoryShape::try_from(code).unwrap()), code);
        }
        assert_eq!(TrajectoryShape::try_from(4).unwrap_err().parameter, "shape");
    }
}
