//! `Worksite`: the spring-damper contact between the tool tip and the work site (Sec. 4.2).

use fmi2_export::{
    Declaration, DefaultExperiment, Dependencies, Model, ModelInfo, Shape, StepOutcome,
    VariableTable,
};
use nalgebra::{Matrix3, Vector3};
use quadtool_core::worksite::{self, Contact, WorksiteParameters};
use serde::{Deserialize, Serialize};

use crate::common::{VECTOR, refusal};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Inputs {
    tool_tip_position: Vector3<f64>,
    tool_tip_velocity: Vector3<f64>,
    rotation: Matrix3<f64>,
    angular_velocity: Vector3<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Worksite {
    parameters: WorksiteParameters,
    inputs: Inputs,
    validated: bool,
    contact: Contact,
}

impl Model for Worksite {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Worksite",
        description: "Worksite contact of Lee & Ha, Sec. 4.2: f_e = -B y_dot - K (y - y_s), tau_e = -B_rot R w",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 1e-3,
        },
        documentation_html: include_str!("../doc/Worksite.html"),
    };

    fn new() -> Self {
        let mut model = Worksite {
            parameters: WorksiteParameters::default(),
            inputs: Inputs {
                tool_tip_position: Vector3::zeros(),
                tool_tip_velocity: Vector3::zeros(),
                rotation: Matrix3::identity(),
                angular_velocity: Vector3::zeros(),
            },
            validated: false,
            contact: Contact {
                force: Vector3::zeros(),
                torque: Vector3::zeros(),
            },
        };
        model.calculate_values(0.0).expect("the defaults are valid");
        model
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        table
            .add(
                Declaration::real("K", Shape::Scalar, "Contact stiffness", |s: &Self, _| {
                    s.parameters.stiffness
                })
                .parameter()
                .unit("N/m")
                .set_real(|s, _, v| s.parameters.stiffness = v),
            )
            .add(
                Declaration::real("B", Shape::Scalar, "Contact damping", |s: &Self, _| {
                    s.parameters.damping
                })
                .parameter()
                .unit("N.s/m")
                .set_real(|s, _, v| s.parameters.damping = v),
            )
            .add(
                Declaration::real(
                    "y_s",
                    VECTOR,
                    "Anchor of the contact (the keyed hole's end), in {O}",
                    |s: &Self, i| s.parameters.anchor[i],
                )
                .parameter()
                .unit("m")
                .set_real(|s, i, v| s.parameters.anchor[i] = v),
            )
            .add(
                Declaration::real(
                    "B_rot",
                    Shape::Scalar,
                    "Rotational friction of the tool in the work site",
                    |s: &Self, _| s.parameters.rotational_damping,
                )
                .parameter()
                .unit("N.m.s")
                .set_real(|s, _, v| s.parameters.rotational_damping = v),
            )
            .add(
                Declaration::real("y", VECTOR, "Tool-tip position, in {O}", |s: &Self, i| {
                    s.inputs.tool_tip_position[i]
                })
                .input()
                .unit("m")
                .set_real(|s, i, v| s.inputs.tool_tip_position[i] = v),
            )
            .add(
                Declaration::real(
                    "y_dot",
                    VECTOR,
                    "Tool-tip velocity, in {O}",
                    |s: &Self, i| s.inputs.tool_tip_velocity[i],
                )
                .input()
                .unit("m/s")
                .set_real(|s, i, v| s.inputs.tool_tip_velocity[i] = v),
            )
            .add(rotation_input!(Self))
            .add(angular_velocity_input!(Self))
            .add(
                Declaration::real(
                    "f_e",
                    VECTOR,
                    "Force of the work site on the tool tip, in {O}",
                    |s: &Self, i| s.contact.force[i],
                )
                .output(Dependencies::Inputs(&["y", "y_dot"]))
                .unit("N"),
            )
            .add(
                Declaration::real(
                    "tau_e",
                    VECTOR,
                    "Torque of the work site on the tool, in {O}",
                    |s: &Self, i| s.contact.torque[i],
                )
                .output(Dependencies::Inputs(&["R", "w"]))
                .unit("N.m"),
            );
    }

    fn exit_initialization_mode(&mut self, _start_time: f64) -> Result<Vec<String>, String> {
        self.parameters.validate().map_err(refusal)?;
        self.validated = true;
        Ok(Vec::new())
    }

    fn calculate_values(&mut self, _time: f64) -> Result<(), String> {
        if !self.validated {
            self.parameters.validate().map_err(refusal)?;
        }
        let inputs = &self.inputs;
        self.contact = worksite::contact(
            &self.parameters,
            &inputs.tool_tip_position,
            &inputs.tool_tip_velocity,
            &inputs.rotation,
            &inputs.angular_velocity,
        );
        Ok(())
    }

    fn do_step(&mut self, _time: f64, _h: f64) -> StepOutcome {
        StepOutcome::Complete
    }
}
