//! Declarations shared by several FMUs, so that one signal has one name, unit and
//! description everywhere.

use fmi2_export::{Declaration, DefaultExperiment, ModelInfo, Shape};
use nalgebra::{Matrix3, Vector3};
use quadtool_core::ParameterError;

/// `Shape` of a 3-vector signal.
pub const VECTOR: Shape = Shape::Vector(3);
/// `Shape` of a 3×3 matrix signal, row-major.
pub const MATRIX: Shape = Shape::Matrix(3, 3);

/// The display unit of every angle (declared in `rad`).
pub const DEGREES: &str = "deg";

/// The identity of one of the five FMUs: all start at 0 with steps of 1 ms.
pub const fn model_info(
    model_identifier: &'static str,
    description: &'static str,
    stop_time: f64,
    documentation_html: &'static str,
) -> ModelInfo {
    ModelInfo {
        model_identifier,
        description,
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time,
            step_size: 1e-3,
        },
        documentation_html,
    }
}

/// Element `i` of a vector or matrix variable, matrices row-major as FMI names them.
pub trait Elements {
    fn at(&self, i: usize) -> f64;
    fn set_at(&mut self, i: usize, value: f64);
}

impl Elements for Vector3<f64> {
    fn at(&self, i: usize) -> f64 {
        self[i]
    }
    fn set_at(&mut self, i: usize, value: f64) {
        self[i] = value;
    }
}

impl Elements for Matrix3<f64> {
    fn at(&self, i: usize) -> f64 {
        self[(i / 3, i % 3)]
    }
    fn set_at(&mut self, i: usize, value: f64) {
        self[(i / 3, i % 3)] = value;
    }
}

/// The message of a refused parameter, as `fmi2ExitInitializationMode` logs it.
pub fn refusal(error: ParameterError) -> String {
    format!("parameter {} refused: {}", error.parameter, error.message)
}

/// A scalar Real parameter; the caller adds its unit and range.
pub fn parameter<M>(
    name: &'static str,
    description: &'static str,
    get: fn(&M, usize) -> f64,
    set: fn(&mut M, usize, f64),
) -> Declaration<M> {
    Declaration::real(name, Shape::Scalar, description, get)
        .parameter()
        .set_real(set)
}

/// A signal that one FMU writes and others read: declared from here by each of them.
pub struct Signal {
    pub name: &'static str,
    pub shape: Shape,
    pub description: &'static str,
    pub unit: Option<&'static str>,
}

impl Signal {
    /// The signal's declaration, read by `get`; the caller makes it an input or output.
    pub fn declaration<M>(&self, get: fn(&M, usize) -> f64) -> Declaration<M> {
        let declaration = Declaration::real(self.name, self.shape, self.description, get);
        match self.unit {
            Some(unit) => declaration.unit(unit),
            None => declaration,
        }
    }
}

pub const ROTATION: Signal = Signal {
    name: "R",
    shape: MATRIX,
    description: "Rotation from {B} to {O}, row-major",
    unit: None,
};
pub const ANGULAR_VELOCITY: Signal = Signal {
    name: "w",
    shape: VECTOR,
    description: "Angular velocity of {B} relative to {O}, in {B}",
    unit: Some("rad/s"),
};
pub const TOOL_TIP_POSITION: Signal = Signal {
    name: "y",
    shape: VECTOR,
    description: "Tool-tip position y = x + R d, in {O}",
    unit: Some("m"),
};
pub const TOOL_TIP_VELOCITY: Signal = Signal {
    name: "y_dot",
    shape: VECTOR,
    description: "Tool-tip velocity, in {O}",
    unit: Some("m/s"),
};
pub const CONTACT_FORCE: Signal = Signal {
    name: "f_e",
    shape: VECTOR,
    description: "Worksite force on the tool tip, in {O}",
    unit: Some("N"),
};
pub const CONTACT_TORQUE: Signal = Signal {
    name: "tau_e",
    shape: VECTOR,
    description: "Worksite torque on the tool, in {O}",
    unit: Some("N.m"),
};
pub const REFERENCE_POSITION: Signal = Signal {
    name: "y_d",
    shape: VECTOR,
    description: "Desired tool-tip position, in {O}",
    unit: Some("m"),
};
pub const REFERENCE_VELOCITY: Signal = Signal {
    name: "y_d_dot",
    shape: VECTOR,
    description: "Desired tool-tip velocity, in {O}",
    unit: Some("m/s"),
};
pub const REFERENCE_ACCELERATION: Signal = Signal {
    name: "y_d_ddot",
    shape: VECTOR,
    description: "Desired tool-tip acceleration, in {O}",
    unit: Some("m/s2"),
};

/// `signal` as an input of `$model`, held in the vector or matrix at `$($field).+`.
macro_rules! input {
    ($signal:expr, $model:ty, $($field:ident).+) => {
        $signal
            .declaration(|s: &$model, i| $crate::common::Elements::at(&s.$($field).+, i))
            .input()
            .set_real(|s, i, v| $crate::common::Elements::set_at(&mut s.$($field).+, i, v))
    };
}

pub const PLANT_VEHICLE: [&str; 4] = [
    "Mass of the vehicle with its tool",
    "Rotational inertia J about the centre of mass, in {B}; symmetric positive definite",
    "Tool-tip offset d from the centre of mass, in {B} (d3 < 0: tool tip above the centre of mass)",
    "Gravitational acceleration, along +D",
];

pub const CONTROLLER_VEHICLE: [&str; 4] = [
    "The controller's estimate of the vehicle's mass",
    "The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite",
    "The controller's estimate of the tool-tip offset d, in {B}",
    "The controller's value of the gravitational acceleration",
];

/// Declares the vehicle parameters `m`, `J[i,j]`, `d[i]`, `g` of a model whose parameter
/// struct (at `$($field).+`) has `mass`, `inertia`, `tool_offset` and `gravity`. Each
/// controller carries its own estimates (no FMU reads another's parameters). `m` must be
/// positive and `g` not negative in every model (their checks refuse `m = 0` too).
macro_rules! declare_vehicle {
    ($table:expr, $model:ty, $($field:ident).+, $descriptions:expr) => {{
        use fmi2_export::Declaration;
        use $crate::common::{Elements, MATRIX, VECTOR, parameter};
        let [m, j, d, g] = $descriptions;
        $table
            .add(
                parameter("m", m, |s: &$model, _| s.$($field).+.mass, |s, _, v| s.$($field).+.mass = v)
                    .unit("kg")
                    .min(0.0),
            )
            .add(
                Declaration::real("J", MATRIX, j, |s: &$model, i| s.$($field).+.inertia.at(i))
                    .parameter()
                    .unit("kg.m2")
                    .set_real(|s, i, v| s.$($field).+.inertia.set_at(i, v)),
            )
            .add(
                Declaration::real("d", VECTOR, d, |s: &$model, i| s.$($field).+.tool_offset[i])
                    .parameter()
                    .unit("m")
                    .set_real(|s, i, v| s.$($field).+.tool_offset[i] = v),
            )
            .add(
                parameter("g", g, |s: &$model, _| s.$($field).+.gravity, |s, _, v| s.$($field).+.gravity = v)
                    .unit("m/s2")
                    .min(0.0),
            );
    }};
}
