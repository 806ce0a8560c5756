//! Declarations shared by several FMUs, so that one signal has one name, unit and
//! description everywhere.

use fmi2_export::Shape;
use nalgebra::Matrix3;
use quadtool_core::ParameterError;

/// `Shape` of a 3-vector signal.
pub const VECTOR: Shape = Shape::Vector(3);
/// `Shape` of a 3×3 matrix signal, row-major.
pub const MATRIX: Shape = Shape::Matrix(3, 3);

/// Row-major element `i` of a 3×3 matrix.
pub fn element(matrix: &Matrix3<f64>, i: usize) -> f64 {
    matrix[(i / 3, i % 3)]
}

pub fn set_element(matrix: &mut Matrix3<f64>, i: usize, value: f64) {
    matrix[(i / 3, i % 3)] = value;
}

/// The message of a refused parameter, as `fmi2ExitInitializationMode` logs it.
pub fn refusal(error: ParameterError) -> String {
    format!("parameter {} refused: {}", error.parameter, error.message)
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
/// controller carries its own estimates (no FMU reads another's parameters).
macro_rules! declare_vehicle {
    ($table:expr, $model:ty, $($field:ident).+, $descriptions:expr) => {{
        use fmi2_export::{Declaration, Shape};
        use $crate::common::{MATRIX, VECTOR, element, set_element};
        let [m, j, d, g] = $descriptions;
        $table
            .add(
                Declaration::real("m", Shape::Scalar, m, |s: &$model, _| s.$($field).+.mass)
                    .parameter()
                    .unit("kg")
                    .set_real(|s, _, v| s.$($field).+.mass = v),
            )
            .add(
                Declaration::real("J", MATRIX, j, |s: &$model, i| element(&s.$($field).+.inertia, i))
                    .parameter()
                    .unit("kg.m2")
                    .set_real(|s, i, v| set_element(&mut s.$($field).+.inertia, i, v)),
            )
            .add(
                Declaration::real("d", VECTOR, d, |s: &$model, i| s.$($field).+.tool_offset[i])
                    .parameter()
                    .unit("m")
                    .set_real(|s, i, v| s.$($field).+.tool_offset[i] = v),
            )
            .add(
                Declaration::real("g", Shape::Scalar, g, |s: &$model, _| s.$($field).+.gravity)
                    .parameter()
                    .unit("m/s2")
                    .set_real(|s, _, v| s.$($field).+.gravity = v),
            );
    }};
}

/// The measured rotation `R` (input), for a model with `inputs.rotation`: one declaration,
/// so every FMU that reads `R` describes it alike.
macro_rules! rotation_input {
    ($model:ty) => {
        fmi2_export::Declaration::real(
            "R",
            $crate::common::MATRIX,
            "Rotation from {B} to {O}, row-major (as measured)",
            |s: &$model, i| $crate::common::element(&s.inputs.rotation, i),
        )
        .input()
        .set_real(|s, i, v| $crate::common::set_element(&mut s.inputs.rotation, i, v))
    };
}

/// The measured angular velocity `w` (input), for a model with `inputs.angular_velocity`.
macro_rules! angular_velocity_input {
    ($model:ty) => {
        fmi2_export::Declaration::real(
            "w",
            $crate::common::VECTOR,
            "Angular velocity of {B} relative to {O}, in {B} (as measured)",
            |s: &$model, i| s.inputs.angular_velocity[i],
        )
        .input()
        .unit("rad/s")
        .set_real(|s, i, v| s.inputs.angular_velocity[i] = v)
    };
}

/// The worksite's force on the tool tip `f_e` (input of a controller that reads it through
/// its force sensor), for a model with `inputs.contact_force`.
macro_rules! contact_force_input {
    ($model:ty) => {
        fmi2_export::Declaration::real(
            "f_e",
            $crate::common::VECTOR,
            "Worksite force on the tool tip, in {O}, before the force sensor's gain",
            |s: &$model, i| s.inputs.contact_force[i],
        )
        .input()
        .unit("N")
        .set_real(|s, i, v| s.inputs.contact_force[i] = v)
    };
}
