//! Declarations shared by several FMUs, so that one signal has one name, unit and
//! description everywhere.

use fmu_export::{Declaration, Shape};
use nalgebra::{Matrix3, Vector3};
use quadtool_core::ParameterError;

/// `Shape` of a 3-vector signal.
pub const VECTOR: Shape = Shape::Vector(3);
/// `Shape` of a 3×3 matrix signal, row-major.
pub const MATRIX: Shape = Shape::Matrix(3, 3);

/// The display unit of every angle (declared in `rad`).
pub const DEGREES: &str = "deg";

/// The identity of one of the six FMUs: all start at 0 with steps of 1 ms, and their
/// documentation is `doc/<model identifier>.html`.
macro_rules! model_info {
    ($model_identifier:literal, $stop_time:expr, $description:expr) => {
        fmu_export::ModelInfo {
            model_identifier: $model_identifier,
            description: $description,
            default_experiment: fmu_export::DefaultExperiment {
                start_time: 0.0,
                stop_time: $stop_time,
                step_size: 1e-3,
            },
            documentation_html: include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/doc/",
                $model_identifier,
                ".html"
            )),
        }
    };
}

/// `model` with its calculated values brought up to date at t = 0 (what `Model::new`
/// returns).
pub fn calculated<M: fmu_export::Model>(mut model: M) -> M {
    model.calculate_values(0.0).expect("the defaults are valid");
    model
}

/// Element `i` of a scalar, vector or matrix variable, matrices row-major as FMI names them.
pub trait Elements {
    fn at(&self, i: usize) -> f64;
    fn set_at(&mut self, i: usize, value: f64);
}

impl Elements for f64 {
    fn at(&self, _: usize) -> f64 {
        *self
    }
    fn set_at(&mut self, _: usize, value: f64) {
        *self = value;
    }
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

/// The message of a refused parameter, as `fmi2ExitInitializationMode` and
/// `fmi3ExitInitializationMode` log it.
pub fn refusal(error: ParameterError) -> String {
    format!("parameter {} refused: {}", error.parameter, error.message)
}

/// The shape of a `parameters!` entry: the one given, or scalar.
pub fn given_or_scalar(given: &[Shape]) -> Shape {
    given.first().copied().unwrap_or(Shape::Scalar)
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

/// An Integer parameter coding one of the choices `1..=count` of an enum of the core
/// (`RotationAxis`, `TrajectoryShape`), converted into it when the parameters are validated.
pub fn choice<M>(
    name: &'static str,
    description: &'static str,
    count: i32,
    get: fn(&M) -> i32,
    set: fn(&mut M, i32),
) -> Declaration<M> {
    Declaration::integer(name, description, get)
        .parameter()
        .min(1.0)
        .max(f64::from(count))
        .set_integer(set)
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

/// Declares each `CONSTANT = "name", shape, "description", unit;` as a [`Signal`].
macro_rules! signals {
    ($($constant:ident = $name:literal, $shape:expr, $description:literal, $unit:expr;)*) => {
        $(
            pub const $constant: Signal = Signal {
                name: $name,
                shape: $shape,
                description: $description,
                unit: $unit,
            };
        )*
    };
}

signals! {
    ROTATION = "R", MATRIX, "Rotation from {B} to {O}, row-major", None;
    ANGULAR_VELOCITY = "w", VECTOR, "Angular velocity of {B} relative to {O}, in {B}", Some("rad/s");
    TOOL_TIP_POSITION = "y", VECTOR, "Tool-tip position y = x + R d, in {O}", Some("m");
    TOOL_TIP_VELOCITY = "y_dot", VECTOR, "Tool-tip velocity, in {O}", Some("m/s");
    CONTACT_FORCE = "f_e", VECTOR, "Worksite force on the tool tip, in {O}", Some("N");
    CONTACT_TORQUE = "tau_e", VECTOR, "Worksite torque on the tool, in {O}", Some("N.m");
    REFERENCE_POSITION = "y_d", VECTOR, "Desired tool-tip position, in {O}", Some("m");
    REFERENCE_VELOCITY = "y_d_dot", VECTOR, "Desired tool-tip velocity, in {O}", Some("m/s");
    REFERENCE_ACCELERATION = "y_d_ddot", VECTOR, "Desired tool-tip acceleration, in {O}", Some("m/s2");
    // The plant's thrust and torque inputs, from the controller or the rotor mixer.
    THRUST = "lambda", Shape::Scalar, "Thrust, along -D of {B}", Some("N");
    TORQUE = "tau", VECTOR, "Control torque, in {B}", Some("N.m");
    // The controller's commands, the rotor mixer's inputs.
    THRUST_COMMAND = "lambda_d", Shape::Scalar, "Commanded thrust, along -D of {B}", Some("N");
    TORQUE_COMMAND = "tau_d", VECTOR, "Commanded torque, in {B}", Some("N.m");
    // What tilted rotors push off -D, the rotor mixer's output and the plant's input.
    BODY_FORCE = "body_force", VECTOR, "Rotor force off -D (the part not along the thrust axis), in {B}; 0 for rotors that all push along -D", Some("N");
}

/// The Real variable `name` (its shape left out for a scalar) read from the field at
/// `$($field).+` of `$model` (`f64`, `Vector3` or `Matrix3`); the caller gives it a causality.
macro_rules! field {
    ($model:ty, $name:ident $([$shape:expr])?, $($field:ident).+, $description:expr) => {
        fmu_export::Declaration::real(
            stringify!($name),
            $crate::common::given_or_scalar(&[$($shape)?]),
            $description,
            |s: &$model, i| $crate::common::Elements::at(&s.$($field).+, i),
        )
    };
}

/// Declares Real parameters held in fields of `$model` (`f64`, `Vector3` or `Matrix3`),
/// one per line: `name[SHAPE] => field.path, "description" [, unit "u"] [, display "du"]
/// [, min x] [, max x];`, the shape left out for a scalar.
macro_rules! parameters {
    ($table:expr, $model:ty; $(
        $name:ident $([$shape:expr])? => $($field:ident).+, $description:expr
        $(, unit $unit:literal)? $(, display $display:expr)? $(, min $min:expr)? $(, max $max:expr)?;
    )*) => {{
        $(
            let declaration = field!($model, $name $([$shape])?, $($field).+, $description)
                .parameter()
                .set_real(|s, i, v| $crate::common::Elements::set_at(&mut s.$($field).+, i, v));
            $(let declaration = declaration.unit($unit);)?
            $(let declaration = declaration.display_unit($display);)?
            $(let declaration = declaration.min($min);)?
            $(let declaration = declaration.max($max);)?
            $table.add(declaration);
        )*
    }};
}

/// Declares Real outputs held in fields of `$model` (`f64` or `Vector3`), one per line:
/// `name[SHAPE] => field.path, "description", dependencies [, unit "u"] [, display "du"];`,
/// the shape left out for a scalar.
macro_rules! outputs {
    ($table:expr, $model:ty; $(
        $name:ident $([$shape:expr])? => $($field:ident).+, $description:expr, $dependencies:expr
        $(, unit $unit:literal)? $(, display $display:expr)?;
    )*) => {{
        $(
            let declaration = field!($model, $name $([$shape])?, $($field).+, $description)
                .output($dependencies);
            $(let declaration = declaration.unit($unit);)?
            $(let declaration = declaration.display_unit($display);)?
            $table.add(declaration);
        )*
    }};
}

/// `signal` as an input of `$model`, held in the vector or matrix at `$($field).+`.
macro_rules! input {
    ($signal:expr, $model:ty, $($field:ident).+) => {
        $signal
            .declaration(|s: &$model, i| $crate::common::Elements::at(&s.$($field).+, i))
            .input()
            .set_real(|s, i, v| $crate::common::Elements::set_at(&mut s.$($field).+, i, v))
    };
}

/// Declares the inputs of `$model` in order, one per line: `SIGNAL => field.path,` (each
/// an [`input!`]).
macro_rules! inputs {
    ($table:expr, $model:ty; $($signal:expr => $($field:ident).+,)+) => {{
        $($table.add(input!($signal, $model, $($field).+));)+
    }};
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

/// Declares the vehicle parameters `m`, `J[i,j]`, `d[i]`, `g` of a model from its
/// [`VehicleModel`](quadtool_core::vehicle::VehicleModel) at `$($field).+`. Each
/// controller carries its own estimates (no FMU reads another's parameters). `m` must be
/// positive and `g` not negative in every model (their checks refuse `m = 0` too).
macro_rules! declare_vehicle {
    ($table:expr, $model:ty, $($field:ident).+, $descriptions:expr) => {{
        let [m, j, d, g] = $descriptions;
        parameters!($table, $model;
            m => $($field).+.mass, m, unit "kg", min 0.0;
            J[$crate::common::MATRIX] => $($field).+.inertia, j, unit "kg.m2";
            d[$crate::common::VECTOR] => $($field).+.tool_offset, d, unit "m";
            g => $($field).+.gravity, g, unit "m/s2", min 0.0;
        );
    }};
}
