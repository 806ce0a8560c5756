//! Model core of the tool-operating quadrotor of Lee & Ha, "Mechanics and control of
//! quadrotors for tool operation": the plant (1), (2), (4), also as an ODE for Model Exchange
//! (`plant_ode`), the tool-tip tracking law of Sec. 4.1, the tool-rotation laws of Sec. 4.2,
//! reference trajectories, a spring-damper worksite, a rotor mixer (beyond the paper), and the
//! closed loops of the paper's scenarios over them. Equations and the paper's slips:
//! docs/design.md.
//!
//! Frames follow the paper: the inertial frame {O} is North-East-Down (`e3` points down,
//! gravity is `+g e3`), the body frame {B} is forward-right-down, `R` maps {B} to {O}, `w` is
//! the body angular rate and `d` the tool-tip offset from the centre of mass, in {B}.
//!
//! Pure Rust: no I/O, no FFI, no allocation in the step and control-law functions. Every
//! model function assumes parameters that passed their `validate`.

use std::fmt;

use serde::Serialize;

pub mod bounded_least_squares;
pub mod closed_loop;
pub mod plant;
pub mod plant_ode;
pub mod rotator;
pub mod rotor_mixer;
pub mod so3;
pub mod tracker;
pub mod trajectory;
pub mod vehicle;
pub mod worksite;

mod validate;

/// Shared with the tests of crates built on the core (feature `test-support`).
#[cfg(any(test, feature = "test-support"))]
pub mod test_support;

/// A parameter value that a model refuses.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ParameterError {
    /// FMI name of the offending variable (`"m"`, `"d[3]"`), or of its array (`"J"`) when the
    /// fault is a property of the whole array, such as symmetry.
    pub parameter: &'static str,
    /// What was wrong: the value received and what is expected, as a sentence for the log.
    pub message: String,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ParameterError {}
