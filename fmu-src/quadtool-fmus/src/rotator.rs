//! `ToolRotator`: the tool-rotation laws of Sec. 4.2, (17)-(20).

use std::f64::consts::FRAC_PI_2;

use fmu_export::variables::Input;
use fmu_export::{Declaration, Dependencies, Model, ModelInfo, Shape, VariableTable};
use quadtool_core::rotator::{
    self, ReferenceMode, RotationAxis, RotatorInputs, RotatorOutputs, RotatorParameters,
};
use serde::{Deserialize, Serialize};

use crate::common::{
    ANGULAR_VELOCITY, CONTACT_FORCE, CONTACT_TORQUE, CONTROLLER_VEHICLE, DEGREES, ROTATION, VECTOR,
    calculated, choice, refusal,
};

/// The elements of `R` that the measured angle reads, `R[3,2]`, `R[3,3]` about N and
/// `R[1,3]`, `R[1,1]` about E (`RotationAxis::angle`), followed by `$more`.
macro_rules! angle_inputs {
    ($($more:literal),*) => {
        &[
            Input::Element("R[1,1]"),
            Input::Element("R[1,3]"),
            Input::Element("R[3,2]"),
            Input::Element("R[3,3]"),
            $(Input::Element($more),)*
        ]
    };
}

const ANGLE_INPUTS: &[Input] = angle_inputs!();

/// The thrust of (17) and (20): the measured angle and the rate about the axis, `w[1]`
/// about N, `w[2]` about E.
const THRUST_INPUTS: &[Input] = angle_inputs!("w[1]", "w[2]");

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ToolRotator {
    /// `axis` as the importer set it; checked into `parameters.axis` before use.
    axis: i32,
    /// `reference` as the importer set it; checked into `parameters.reference` before use.
    reference: i32,
    /// `governor` as the importer set it (0 or 1).
    governor: i32,
    parameters: RotatorParameters,
    inputs: RotatorInputs,
    validated: bool,
    outputs: RotatorOutputs,
}

impl ToolRotator {
    fn validate(&mut self) -> Result<(), String> {
        self.parameters.axis = RotationAxis::try_from(self.axis).map_err(refusal)?;
        self.parameters.reference = ReferenceMode::try_from(self.reference).map_err(refusal)?;
        self.parameters.governor = match self.governor {
            0 => false,
            1 => true,
            other => {
                return Err(format!(
                    "parameter governor refused: governor = {other} must be 0 (off) or 1 (keep lambda >= lambda_min)"
                ));
            }
        };
        self.parameters = self.parameters.clone().prepared().map_err(refusal)?;
        Ok(())
    }
}

/// `modelDescription`'s one-line description.
const DESCRIPTION: &str = "Tool-rotation laws of Lee & Ha, Sec. 4.2: screwdriver about N (17)-(19), vertical jack about E (20)";

impl Model for ToolRotator {
    const INFO: ModelInfo = model_info!("ToolRotator", 10.0, DESCRIPTION);

    fn new() -> Self {
        let parameters = RotatorParameters::default();
        calculated(ToolRotator {
            axis: parameters.axis.into(),
            reference: parameters.reference.into(),
            governor: i32::from(parameters.governor),
            parameters,
            inputs: RotatorInputs::default(),
            validated: false,
            outputs: RotatorOutputs::default(),
        })
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        table.add(choice(
            "axis",
            "Rotation axis: 1 = N-axis (screwdriver, (17)-(19)), 2 = E-axis (vertical jack, (20))",
            2,
            |s: &Self| s.axis,
            |s, v| s.axis = v,
        ));
        parameters!(table, Self;
            theta_max => parameters.theta_max,
                "Amplitude of the desired angle theta_d = theta_max sin(omega t) (18), in (0, pi/2)",
                unit "rad", display DEGREES, min 0.0, max FRAC_PI_2;
            omega_ratio => parameters.omega_ratio,
                "Frequency of theta_d as a multiple of omega_n = sqrt(g/|d3|) (1: the paper's (18))", min 0.0;
        );
        declare_vehicle!(table, ToolRotator, parameters.vehicle, CONTROLLER_VEHICLE);
        parameters!(table, Self;
            alpha => parameters.alpha, "Angular-rate gain of the attitude torque (19)", unit "1/s", min 0.0;
            beta => parameters.beta, "Angle gain of the attitude torque (19)", unit "1/s2", min 0.0;
            force_sensor_gain => parameters.force_sensor_gain,
                "The sensors read force_sensor_gain * f_e and * tau_e (1 = exact); the reaction tau_c (4) is \
                 compensated from the readings";
        );
        inputs!(table, Self;
            ROTATION => inputs.rotational.rotation,
            ANGULAR_VELOCITY => inputs.rotational.angular_velocity,
            CONTACT_FORCE => inputs.contact.force,
            CONTACT_TORQUE => inputs.contact.torque,
        );
        outputs!(table, Self;
            lambda => outputs.thrust, "Thrust command: row 3 of (17) or of (20)",
                Dependencies::Inputs(THRUST_INPUTS), unit "N";
            tau[VECTOR] => outputs.torque, "Torque command (19), in {B}", Dependencies::AllInputs, unit "N.m";
            theta => outputs.theta, "Measured tool angle about the chosen axis, from R",
                Dependencies::Inputs(ANGLE_INPUTS), unit "rad", display DEGREES;
            theta_d => outputs.theta_d, "Desired tool angle: theta_max sin(omega t) (18) for reference 1", Dependencies::None,
                unit "rad", display DEGREES;
        );
        table.add(
            Declaration::real(
                "omega_n",
                Shape::Scalar,
                "Natural frequency sqrt(g/|d3|) of the internal pendulum mode",
                |s: &Self, _| s.parameters.vehicle.natural_frequency(),
            )
            .calculated_parameter()
            .unit("rad/s"),
        );
        // Issue 21's motion commands, after the v1 variables so that their value references stay.
        table.add(choice(
            "reference",
            "Motion command theta_d: 1 = the paper's (18) theta_max sin(omega t); 2 = (18) under a smooth start \
             envelope over ramp_time; 3 = the swing of least lateral contact force with the same \
             theta_max and period (bang-bang in the phase plane of (17)/(20)), under the same envelope (docs/motion.md)",
            3,
            |s: &Self| s.reference,
            |s, v| s.reference = v,
        ));
        table.add(
            Declaration::integer(
                "governor",
                "1: keep the thrust command lambda >= lambda_min at every evaluation (the jack's commanded \
                 acceleration is capped first, then lambda); 0: off (the paper's law)",
                |s: &Self| s.governor,
            )
            .parameter()
            .min(0.0)
            .max(1.0)
            .set_integer(|s, v| s.governor = v),
        );
        parameters!(table, Self;
            ramp_time => parameters.ramp_time,
                "Rise time of the start envelope of references 2 and 3 (theta_d, its rate and acceleration start at 0)",
                unit "s", min 0.0;
            lambda_min => parameters.lambda_min,
                "Least thrust the governor keeps lambda at or above (governor = 1); must be below m g",
                unit "N";
        );
    }

    fn exit_initialization_mode(&mut self, _start_time: f64) -> Result<Vec<String>, String> {
        self.validate()?;
        self.validated = true;
        Ok(Vec::new())
    }

    fn calculate_values(&mut self, time: f64) -> Result<(), String> {
        if !self.validated {
            self.validate()?;
        }
        self.outputs = rotator::rotation_law(&self.parameters, time, &self.inputs);
        Ok(())
    }
}
