//! The vehicle model that the plant and every control law carry: mass, inertia, tool offset
//! and gravity. The plant holds the true values (`m`, `J`, `d`), each controller its own
//! estimates (`m̂`, `Ĵ`, `d̂`); the FMI names are `m`, `J`, `d`, `g` in every FMU.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::validate;

/// Smallest `|d3|`, m, that the laws divide by (the allocation (8), `w_n` of (18)).
pub const MIN_ABS_D3: f64 = 1e-3;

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

    /// Refuses `|d3| < MIN_ABS_D3`, a tool level with the centre of mass, saying `why` the
    /// law cannot run so.
    pub fn refuse_level_tool(&self, why: &str) -> Result<(), ParameterError> {
        let d3 = self.tool_offset.z;
        if d3.abs() < MIN_ABS_D3 {
            return Err(validate::refuse(
                "d[3]",
                format!(
                    "d[3] = {d3} m is too close to 0 (|d3| must be >= {MIN_ABS_D3} m): {why}; mount \
                     the tool with a vertical offset from the centre of mass (d3 < 0, above it, as \
                     Prop. 2 recommends)"
                ),
            ));
        }
        Ok(())
    }

    /// `w_n = √(g/|d3|)` of (18): the frequency of the centre of mass swinging as a pendulum
    /// about the held tool tip (the second row of (17)).
    pub fn natural_frequency(&self) -> f64 {
        (self.gravity / self.tool_offset.z.abs()).sqrt()
    }
}
