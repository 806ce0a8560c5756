//! `ToolTipTracker`: the tool-tip tracking law of Sec. 4.1, (14), (8), (15).

use fmu_export::variables::Input;
use fmu_export::{Dependencies, Model, ModelInfo, StepOutcome, VariableTable};
use nalgebra::Vector3;
use quadtool_core::tracker::{self, TrackerInputs, TrackerOutputs, TrackerParameters};
use serde::{Deserialize, Serialize};

use crate::common::{
    ANGULAR_VELOCITY, CONTACT_FORCE, CONTROLLER_VEHICLE, REFERENCE_ACCELERATION,
    REFERENCE_POSITION, REFERENCE_VELOCITY, ROTATION, TOOL_TIP_POSITION, TOOL_TIP_VELOCITY, VECTOR,
    calculated, refusal,
};

/// What element `i` of `u` of (14) depends on.
const DESIRED_FORCE_INPUTS: &[Input] = &[
    Input::SameElement("y"),
    Input::SameElement("y_dot"),
    Input::SameElement("y_d"),
    Input::SameElement("y_d_dot"),
    Input::SameElement("y_d_ddot"),
    Input::SameElement("f_e"),
    // The swing term c m R (w x d), present when swing_damping != 0.
    Input::SameRow("R"),
    Input::All("w"),
];

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ToolTipTracker {
    parameters: TrackerParameters,
    inputs: TrackerInputs,
    /// `∫ ẇ^d dt` of (15), advanced by `ẇ^d h` over each communication step.
    rate_integral: Vector3<f64>,
    /// Whether `parameters` passed validation (they are fixed after initialization).
    validated: bool,
    outputs: TrackerOutputs,
}

/// `modelDescription`'s one-line description.
const DESCRIPTION: &str = "Tool-tip trajectory tracking law of Lee & Ha, Sec. 4.1: desired force (14), allocation (8), attitude torque (15)";

impl Model for ToolTipTracker {
    const INFO: ModelInfo = model_info!("ToolTipTracker", 20.0, DESCRIPTION);

    fn new() -> Self {
        calculated(ToolTipTracker::default())
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        declare_vehicle!(
            table,
            ToolTipTracker,
            parameters.vehicle,
            CONTROLLER_VEHICLE
        );
        parameters!(table, Self;
            k => parameters.position_gain, "Position gain of the desired force (14)", unit "N/m", min 0.0;
            b => parameters.velocity_gain, "Velocity gain of the desired force (14)", unit "N.s/m", min 0.0;
            alpha => parameters.rate_gain, "Angular-rate gain alpha of the attitude torque (15)",
                unit "1/s", min 0.0;
            beta => parameters.angular_damping, "Angular damping beta of the attitude torque (15)",
                unit "N.m.s", min 0.0;
            force_sensor_gain => parameters.force_sensor_gain,
                "The force sensor reads force_sensor_gain * f_e (1 = exact); the reading is cancelled in (14)";
            yaw_acceleration => parameters.yaw_acceleration,
                "Desired yaw angular acceleration w_dot_d[3], kept in row 2 of the allocation (8)", unit "rad/s2";
            swing_damping => parameters.swing_damping,
                "Swing damping c beyond the paper: adds c m (x_dot - y_dot) to the desired force (14), damping the \
                 centre of mass's swing about the tool tip; 0 = the paper's law",
                unit "1/s";
        );
        inputs!(table, Self;
            TOOL_TIP_POSITION => inputs.tool_tip_position,
            TOOL_TIP_VELOCITY => inputs.tool_tip_velocity,
            ROTATION => inputs.rotational.rotation,
            ANGULAR_VELOCITY => inputs.rotational.angular_velocity,
            REFERENCE_POSITION => inputs.reference.position,
            REFERENCE_VELOCITY => inputs.reference.velocity,
            REFERENCE_ACCELERATION => inputs.reference.acceleration,
            CONTACT_FORCE => inputs.contact_force,
        );
        outputs!(table, Self;
            lambda => outputs.thrust, "Thrust command, from (8)", Dependencies::AllInputs, unit "N";
            tau[VECTOR] => outputs.torque, "Torque command (15), in {B}", Dependencies::AllInputs, unit "N.m";
            w_dot_d[VECTOR] => outputs.desired_angular_acceleration,
                "Desired angular acceleration, from (8), in {B}; w_dot_d[3] = yaw_acceleration",
                Dependencies::PerElement(&[Dependencies::AllInputs, Dependencies::AllInputs, Dependencies::None]),
                unit "rad/s2";
            u[VECTOR] => outputs.desired_force,
                "Tool-tip force the allocation (8) commands, in {O}: m y_d_ddot - b (y_dot - y_d_dot) - k e of (14), \
                 minus the sensed force force_sensor_gain * f_e, plus the swing term c m (x_dot - y_dot)",
                Dependencies::Inputs(DESIRED_FORCE_INPUTS), unit "N";
            e[VECTOR] => outputs.tracking_error, "Tracking error e = y - y_d, in {O}",
                Dependencies::Inputs(&[Input::SameElement("y"), Input::SameElement("y_d")]), unit "m";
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
