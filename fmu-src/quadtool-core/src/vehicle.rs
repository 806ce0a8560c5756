//! The vehicle model that the plant and every control law carry: mass, inertia, tool offset
//! and gravity. The plant holds the true values (`m`, `J`, `d`), each controller its own
//! estimates (`m̂`, `Ĵ`, `d̂`); the FMI names are `m`, `J`, `d`, `g` in every FMU.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::validate;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleModel {
    /// `m`, kg.
    pub mass: f64,
    /// `J`, body frame, kg m².
    pub inertia: Matrix3<f64>,
    /// `d`, tool tip from the centre of mass in {B}, m.
    pub tool_offset: Vector3<f64>,
    /// `g`, m/s², along `+e3` (down).
    pub gravity: f64,
}

impl Default for VehicleModel {
    fn default() -> Self {
        Self {
            mass: 1.0,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.02, 0.02, 0.04)),
            tool_offset: Vector3::new(0.3, 0.0, -0.2),
            gravity: 9.81,
        }
    }
}

impl VehicleModel {
    /// Refuses what no model runs with: `m ≤ 0`, a `J` that is not symmetric positive
    /// definite, a non-finite `d`, `g < 0`.
    pub fn validate(&self) -> Result<(), ParameterError> {
        validate::vehicle(self.mass, &self.inertia, &self.tool_offset)?;
        validate::non_negative(
            "g",
            self.gravity,
            "gravitational acceleration along +D, in m/s^2",
        )
    }

    /// `w_n = √(g/|d3|)` of (18): the frequency of the centre of mass swinging as a pendulum
    /// about the held tool tip (the second row of (17)).
    pub fn natural_frequency(&self) -> f64 {
        (self.gravity / self.tool_offset.z.abs()).sqrt()
    }
}
