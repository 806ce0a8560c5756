//! `ToolTipTracker`: the tool-tip tracking law of Sec. 4.1, (14), (8), (15).

use fmi2_export::{
    Declaration, DefaultExperiment, Dependencies, Model, ModelInfo, Shape, StepOutcome,
    VariableTable,
};
use nalgebra::Vector3;
use quadtool_core::tracker::{self, TrackerInputs, TrackerOutputs, TrackerParameters};
use serde::{Deserialize, Serialize};

use crate::common::{CONTROLLER_VEHICLE, VECTOR, refusal};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ToolTipTracker {
    parameters: TrackerParameters,
    inputs: TrackerInputs,
    /// `∫ ẇ^d dt` of (15), advanced by `ẇ^d h` over each communication step.
    rate_integral: Vector3<f64>,
    /// Whether `parameters` passed validation (they are fixed after initialization).
    validated: bool,
    outputs: TrackerOutputs,
}

impl Model for ToolTipTracker {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "ToolTipTracker",
        description: "Tool-tip trajectory tracking law of Lee & Ha, Sec. 4.1: desired force (14), allocation (8), attitude torque (15)",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 20.0,
            step_size: 1e-3,
        },
        documentation_html: include_str!("../doc/ToolTipTracker.html"),
    };

    fn new() -> Self {
        let mut model = ToolTipTracker {
            parameters: TrackerParameters::default(),
            inputs: TrackerInputs::default(),
            rate_integral: Vector3::zeros(),
            validated: false,
            outputs: TrackerOutputs::default(),
        };
        model.calculate_values(0.0).expect("the defaults are valid");
        model
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        declare_vehicle!(table, ToolTipTracker, parameters, CONTROLLER_VEHICLE);
        let gain = |name,
                    description,
                    unit,
                    get: fn(&Self, usize) -> f64,
                    set: fn(&mut Self, usize, f64)| {
            Declaration::real(name, Shape::Scalar, description, get)
                .parameter()
                .unit(unit)
                .set_real(set)
        };
        table
            .add(gain("k", "Position gain of the desired force (14)", "N/m", |s, _| s.parameters.position_gain, |s, _, v| {
                s.parameters.position_gain = v
            }))
            .add(gain("b", "Velocity gain of the desired force (14)", "N.s/m", |s, _| s.parameters.velocity_gain, |s, _, v| {
                s.parameters.velocity_gain = v
            }))
            .add(gain("alpha", "Angular-rate gain alpha of the attitude torque (15)", "1/s", |s, _| s.parameters.rate_gain, |s, _, v| {
                s.parameters.rate_gain = v
            }))
            .add(gain("beta", "Angular damping beta of the attitude torque (15)", "N.m.s", |s, _| s.parameters.angular_damping, |s, _, v| {
                s.parameters.angular_damping = v
            }))
            .add(
                Declaration::real(
                    "force_sensor_gain",
                    Shape::Scalar,
                    "The force sensor reads force_sensor_gain * f_e (1 = exact); the reading is cancelled in (14)",
                    |s: &Self, _| s.parameters.force_sensor_gain,
                )
                .parameter()
                .set_real(|s, _, v| s.parameters.force_sensor_gain = v),
            )
            .add(gain(
                "yaw_acceleration",
                "Desired yaw angular acceleration w_dot_d[3], kept in row 2 of the allocation (8)",
                "rad/s2",
                |s, _| s.parameters.yaw_acceleration,
                |s, _, v| s.parameters.yaw_acceleration = v,
            ))
            .add(gain(
                "swing_damping",
                "Swing damping c beyond the paper: adds c m (x_dot - y_dot) to the desired force (14), damping the centre of mass's swing about the tool tip; 0 = the paper's law",
                "1/s",
                |s, _| s.parameters.swing_damping,
                |s, _, v| s.parameters.swing_damping = v,
            ))
            .add(
                Declaration::real("y", VECTOR, "Measured tool-tip position, in {O}", |s: &Self, i| s.inputs.tool_tip_position[i])
                    .input()
                    .unit("m")
                    .set_real(|s, i, v| s.inputs.tool_tip_position[i] = v),
            )
            .add(
                Declaration::real("y_dot", VECTOR, "Measured tool-tip velocity, in {O}", |s: &Self, i| s.inputs.tool_tip_velocity[i])
                    .input()
                    .unit("m/s")
                    .set_real(|s, i, v| s.inputs.tool_tip_velocity[i] = v),
            )
            .add(rotation_input!(Self))
            .add(angular_velocity_input!(Self))
            .add(
                Declaration::real("y_d", VECTOR, "Desired tool-tip position, in {O}", |s: &Self, i| s.inputs.reference_position[i])
                    .input()
                    .unit("m")
                    .set_real(|s, i, v| s.inputs.reference_position[i] = v),
            )
            .add(
                Declaration::real("y_d_dot", VECTOR, "Desired tool-tip velocity, in {O}", |s: &Self, i| s.inputs.reference_velocity[i])
                    .input()
                    .unit("m/s")
                    .set_real(|s, i, v| s.inputs.reference_velocity[i] = v),
            )
            .add(
                Declaration::real("y_d_ddot", VECTOR, "Desired tool-tip acceleration, in {O}", |s: &Self, i| {
                    s.inputs.reference_acceleration[i]
                })
                .input()
                .unit("m/s2")
                .set_real(|s, i, v| s.inputs.reference_acceleration[i] = v),
            )
            .add(contact_force_input!(Self))
            .add(
                Declaration::real("lambda", Shape::Scalar, "Thrust command, from (8)", |s: &Self, _| s.outputs.thrust)
                    .output(Dependencies::AllInputs)
                    .unit("N"),
            )
            .add(
                Declaration::real("tau", VECTOR, "Torque command (15), in {B}", |s: &Self, i| s.outputs.torque[i])
                    .output(Dependencies::AllInputs)
                    .unit("N.m"),
            )
            .add(
                Declaration::real("w_dot_d", VECTOR, "Desired angular acceleration, from (8), in {B}", |s: &Self, i| {
                    s.outputs.desired_angular_acceleration[i]
                })
                .output(Dependencies::AllInputs)
                .unit("rad/s2"),
            )
            .add(
                Declaration::real("u", VECTOR, "Desired tool-tip force (14), in {O}", |s: &Self, i| s.outputs.desired_force[i])
                    .output(Dependencies::Inputs(&["y", "y_dot", "y_d", "y_d_dot", "y_d_ddot", "f_e"]))
                    .unit("N"),
            )
            .add(
                Declaration::real("e", VECTOR, "Tracking error e = y - y_d, in {O}", |s: &Self, i| s.outputs.tracking_error[i])
                    .output(Dependencies::Inputs(&["y", "y_d"]))
                    .unit("m"),
            );
    }

    fn exit_initialization_mode(&mut self, _start_time: f64) -> Result<Vec<String>, String> {
        let warnings = self.parameters.validate().map_err(refusal)?;
        self.validated = true;
        Ok(warnings.iter().map(ToString::to_string).collect())
    }

    fn calculate_values(&mut self, _time: f64) -> Result<(), String> {
        if !self.validated {
            self.parameters.validate().map_err(refusal)?;
        }
        self.outputs = tracker::tracking_law(&self.parameters, &self.inputs, &self.rate_integral);
        Ok(())
    }

    fn do_step(&mut self, _time: f64, h: f64) -> StepOutcome {
        // The inputs are held over the step, so ẇ^d is too.
        let law = tracker::tracking_law(&self.parameters, &self.inputs, &self.rate_integral);
        self.rate_integral = tracker::advance_rate_integral(
            &self.rate_integral,
            &law.desired_angular_acceleration,
            h,
        );
        StepOutcome::Complete
    }
}
