//! `Worksite`: the spring-damper contact between the tool tip and the work site (Sec. 4.2).

use fmu_export::variables::Input;
use fmu_export::{Dependencies, Model, ModelInfo, VariableTable};
use nalgebra::Vector3;
use quadtool_core::plant::RotationalState;
use quadtool_core::worksite::{self, Contact, WorksiteParameters};
use serde::{Deserialize, Serialize};

use crate::common::{
    ANGULAR_VELOCITY, CONTACT_FORCE, CONTACT_TORQUE, ROTATION, TOOL_TIP_POSITION,
    TOOL_TIP_VELOCITY, VECTOR, calculated, refusal,
};

/// `f_e[i] = -B y_dot[i] - K (y[i] - y_s[i])`: element `i` of `y` and `y_dot`.
const FORCE_INPUTS: &[Input] = &[Input::SameElement("y"), Input::SameElement("y_dot")];

/// `tau_e[i] = -B_rot (R w)[i]`: row `i` of `R` and all of `w`.
const TORQUE_INPUTS: &[Input] = &[Input::SameRow("R"), Input::All("w")];

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Inputs {
    tool_tip_position: Vector3<f64>,
    tool_tip_velocity: Vector3<f64>,
    rotational: RotationalState,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Worksite {
    parameters: WorksiteParameters,
    inputs: Inputs,
    validated: bool,
    contact: Contact,
}

/// `modelDescription`'s one-line description.
const DESCRIPTION: &str =
    "Worksite contact of Lee & Ha, Sec. 4.2: f_e = -B y_dot - K (y - y_s), tau_e = -B_rot R w";

impl Model for Worksite {
    const INFO: ModelInfo = model_info!("Worksite", 10.0, DESCRIPTION);

    fn new() -> Self {
        calculated(Worksite::default())
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        parameters!(table, Self;
            K => parameters.stiffness, "Contact stiffness", unit "N/m", min 0.0;
            B => parameters.damping, "Contact damping", unit "N.s/m", min 0.0;
            y_s[VECTOR] => parameters.anchor, "Anchor of the contact (the keyed hole's end), in {O}", unit "m";
            B_rot => parameters.rotational_damping, "Rotational friction of the tool in the work site",
                unit "N.m.s", min 0.0;
        );
        inputs!(table, Self;
            TOOL_TIP_POSITION => inputs.tool_tip_position,
            TOOL_TIP_VELOCITY => inputs.tool_tip_velocity,
            ROTATION => inputs.rotational.rotation,
            ANGULAR_VELOCITY => inputs.rotational.angular_velocity,
        );
        table
            .add(
                CONTACT_FORCE
                    .declaration(|s: &Self, i| s.contact.force[i])
                    .output(Dependencies::Inputs(FORCE_INPUTS)),
            )
            .add(
                CONTACT_TORQUE
                    .declaration(|s: &Self, i| s.contact.torque[i])
                    .output(Dependencies::Inputs(TORQUE_INPUTS)),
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
            &inputs.rotational.rotation,
            &inputs.rotational.angular_velocity,
        );
        Ok(())
    }
}
