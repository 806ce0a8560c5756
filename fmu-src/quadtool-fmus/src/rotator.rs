//! `ToolRotator`: the tool-rotation laws of Sec. 4.2, (17)-(20).

use fmi2_export::{
    Declaration, DefaultExperiment, Dependencies, Model, ModelInfo, Shape, StepOutcome,
    VariableTable,
};
use quadtool_core::rotator::{
    self, RotationAxis, RotatorInputs, RotatorOutputs, RotatorParameters,
};
use serde::{Deserialize, Serialize};

use crate::common::{CONTROLLER_VEHICLE, VECTOR, refusal};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ToolRotator {
    /// `axis` as the importer set it; checked into `parameters.axis` before use.
    axis: i32,
    parameters: RotatorParameters,
    inputs: RotatorInputs,
    validated: bool,
    outputs: RotatorOutputs,
}

impl ToolRotator {
    fn validate(&mut self) -> Result<(), String> {
        self.parameters.axis = RotationAxis::try_from(self.axis).map_err(refusal)?;
        self.parameters.validate().map_err(refusal)
    }
}

impl Model for ToolRotator {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "ToolRotator",
        description: "Tool-rotation laws of Lee & Ha, Sec. 4.2: screwdriver about N (17)-(19), vertical jack about E (20)",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 1e-3,
        },
        documentation_html: include_str!("../doc/ToolRotator.html"),
    };

    fn new() -> Self {
        let parameters = RotatorParameters::default();
        let mut model = ToolRotator {
            axis: parameters.axis.into(),
            parameters,
            inputs: RotatorInputs::default(),
            validated: false,
            outputs: RotatorOutputs::default(),
        };
        model.calculate_values(0.0).expect("the defaults are valid");
        model
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        table.add(
            Declaration::integer("axis", "Rotation axis: 1 = N-axis (screwdriver, (17)-(19)), 2 = E-axis (vertical jack, (20))", |s: &Self| {
                s.axis
            })
            .parameter()
            .set_integer(|s, v| s.axis = v),
        );
        let parameter = |name,
                         description,
                         unit: Option<&'static str>,
                         get: fn(&Self, usize) -> f64,
                         set: fn(&mut Self, usize, f64)| {
            let declaration = Declaration::real(name, Shape::Scalar, description, get)
                .parameter()
                .set_real(set);
            match unit {
                Some(unit) => declaration.unit(unit),
                None => declaration,
            }
        };
        table
            .add(parameter(
                "theta_max",
                "Amplitude of the desired angle theta_d = theta_max sin(omega t) (18), in (0, pi/2)",
                Some("rad"),
                |s, _| s.parameters.theta_max,
                |s, _, v| s.parameters.theta_max = v,
            ))
            .add(parameter(
                "omega_ratio",
                "Frequency of theta_d as a multiple of omega_n = sqrt(g/|d3|) (1: the paper's (18))",
                None,
                |s, _| s.parameters.omega_ratio,
                |s, _, v| s.parameters.omega_ratio = v,
            ));
        declare_vehicle!(table, ToolRotator, parameters, CONTROLLER_VEHICLE);
        table
            .add(parameter(
                "alpha",
                "Angular-rate gain of the attitude torque (19)",
                Some("1/s"),
                |s, _| s.parameters.alpha,
                |s, _, v| s.parameters.alpha = v,
            ))
            .add(parameter(
                "beta",
                "Angle gain of the attitude torque (19)",
                Some("1/s2"),
                |s, _| s.parameters.beta,
                |s, _, v| s.parameters.beta = v,
            ))
            .add(parameter(
                "force_sensor_gain",
                "The sensors read force_sensor_gain * f_e and * tau_e (1 = exact); the reaction tau_c (4) is compensated from the readings",
                None,
                |s, _| s.parameters.force_sensor_gain,
                |s, _, v| s.parameters.force_sensor_gain = v,
            ))
            .add(rotation_input!(Self))
            .add(angular_velocity_input!(Self))
            .add(contact_force_input!(Self))
            .add(
                Declaration::real("tau_e", VECTOR, "Worksite torque on the tool, in {O}, before the sensor gain", |s: &Self, i| {
                    s.inputs.contact_torque[i]
                })
                .input()
                .unit("N.m")
                .set_real(|s, i, v| s.inputs.contact_torque[i] = v),
            )
            .add(
                Declaration::real("lambda", Shape::Scalar, "Thrust command: row 3 of (17) or of (20)", |s: &Self, _| s.outputs.thrust)
                    .output(Dependencies::Inputs(&["R", "w"]))
                    .unit("N"),
            )
            .add(
                Declaration::real("tau", VECTOR, "Torque command (19), in {B}", |s: &Self, i| s.outputs.torque[i])
                    .output(Dependencies::AllInputs)
                    .unit("N.m"),
            )
            .add(
                Declaration::real("theta", Shape::Scalar, "Measured tool angle about the chosen axis, from R", |s: &Self, _| s.outputs.theta)
                    .output(Dependencies::Inputs(&["R"]))
                    .unit("rad"),
            )
            .add(
                Declaration::real("theta_d", Shape::Scalar, "Desired tool angle theta_max sin(omega t) (18)", |s: &Self, _| s.outputs.theta_d)
                    .output(Dependencies::None)
                    .unit("rad"),
            )
            .add(
                Declaration::real("omega_n", Shape::Scalar, "Natural frequency sqrt(g/|d3|) of the internal pendulum mode", |s: &Self, _| {
                    s.outputs.omega_n
                })
                .output(Dependencies::None)
                .unit("rad/s"),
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

    fn do_step(&mut self, _time: f64, _h: f64) -> StepOutcome {
        // Memoryless: the law depends on time and the inputs only.
        StepOutcome::Complete
    }
}
