//! `RotorMixer` (Interface v2, beyond the paper): what four rotors in an X layout deliver of
//! a controller's thrust and torque, between the controller and the plant.

use fmu_export::variables::Input;
use fmu_export::{Declaration, Dependencies, Model, ModelInfo, Shape, StepOutcome, VariableTable};
use nalgebra::{Vector3, Vector4};
use quadtool_core::rotor_mixer::{Allocation, MixerParameters};
use serde::{Deserialize, Serialize};

use crate::common::{THRUST_COMMAND, TORQUE_COMMAND, VECTOR, calculated, refusal};

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RotorMixer {
    parameters: MixerParameters,
    /// `λ_d`, N.
    thrust_command: f64,
    /// `τ_d`, N m, in {B}.
    torque_command: Vector3<f64>,
    /// Whether initialization is over: from then on the rotor thrusts are a state.
    started: bool,
    /// The rotor thrusts `f`, N.
    rotor_thrust: Vector4<f64>,
    /// The allocation of the current command.
    allocation: Allocation,
    /// `M f`: the thrust (N) and torque (N m) the rotors deliver.
    thrust: f64,
    torque: Vector3<f64>,
}

impl RotorMixer {
    fn allocate(&self) -> Allocation {
        self.parameters
            .allocate(self.thrust_command, &self.torque_command)
    }
}

/// What the roll and pitch torque the rotors deliver depends on with `T_m = 0`: the
/// fraction kept of them (the give-up order's second stage) depends on the thrust too.
const ROLL_PITCH_INPUTS: &[Input] = &[
    Input::All("lambda_d"),
    Input::Element("tau_d[1]"),
    Input::Element("tau_d[2]"),
];

/// `modelDescription`'s one-line description.
const DESCRIPTION: &str = "Rotor mixer (beyond the paper): four rotors in an X layout with thrust limits and a first-order motor lag, between controller and plant";

impl Model for RotorMixer {
    const INFO: ModelInfo = model_info!("RotorMixer", 10.0, DESCRIPTION);

    fn new() -> Self {
        calculated(RotorMixer::default())
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        parameters!(table, Self;
            arm_length => parameters.arm_length,
                "Distance l of each rotor from the centre of mass; rotor i at l (cos psi_i, sin psi_i, 0) in {B}, \
                 psi_i = 45, 135, 225, 315 deg", unit "m", min 0.0;
            yaw_coefficient => parameters.yaw_coefficient,
                "Drag torque per unit thrust c_tau: rotor i turns the body about D with s_i c_tau f_i, s = (+1, -1, +1, -1)",
                unit "m", min 0.0;
            f_min => parameters.f_min,
                "Least thrust of one rotor (below 0: rotors that pull too, accepted with a warning)", unit "N";
            f_max => parameters.f_max, "Greatest thrust of one rotor, above f_min", unit "N";
            motor_time_constant => parameters.motor_time_constant,
                "Motor time constant T_m of the first-order lag f(t+h) = f_c + (f(t) - f_c) exp(-h/T_m); 0: the rotors follow at once",
                unit "s", min 0.0;
        );
        inputs!(table, Self;
            THRUST_COMMAND => thrust_command,
            TORQUE_COMMAND => torque_command,
        );
        // With T_m > 0 the outputs follow the rotor state only; with T_m = 0 they are the
        // allocation of the inputs: declared so, as ModelStructure holds for every parameter
        // value. The give-up order never trades thrust for torque, nor roll and pitch for yaw.
        outputs!(table, Self;
            lambda => thrust, "Thrust the rotors deliver, sum of f_rotor",
                Dependencies::Inputs(&[Input::All("lambda_d")]), unit "N";
            tau[VECTOR] => torque, "Torque the rotors deliver (M f), in {B}",
                Dependencies::PerElement(&[
                    Dependencies::Inputs(ROLL_PITCH_INPUTS),
                    Dependencies::Inputs(ROLL_PITCH_INPUTS),
                    Dependencies::AllInputs,
                ]),
                unit "N.m";
        );
        table
            .add(
                Declaration::real("f_rotor", Shape::Vector(4), "Thrust of each rotor", |s: &Self, i| s.rotor_thrust[i])
                    .output(Dependencies::AllInputs)
                    .unit("N"),
            )
            .add(
                Declaration::boolean(
                    "saturated",
                    "True when the allocation of the current command had to give part of it up (yaw, roll/pitch, thrust)",
                    |s: &Self| s.allocation.saturated(),
                )
                .output(Dependencies::AllInputs),
            )
            .add(
                Declaration::integer(
                    "give_up",
                    "Stage of the give-up order the allocation of the current command reached: 0 nothing, \
                     1 part of the yaw torque, 2 all yaw and part of roll/pitch, 3 all torque and the thrust clamped",
                    |s: &Self| s.allocation.give_up.stage(),
                )
                .output(Dependencies::AllInputs)
                .min(0.0)
                .max(3.0),
            );
    }

    fn exit_initialization_mode(&mut self, _start_time: f64) -> Result<Vec<String>, String> {
        let warnings = self.parameters.validate().map_err(refusal)?;
        // Hover start: the rotors start at the allocation of the current command.
        self.rotor_thrust = self.allocate().rotor_thrust;
        self.started = true;
        Ok(warnings.iter().map(ToString::to_string).collect())
    }

    fn calculate_values(&mut self, _time: f64) -> Result<(), String> {
        if !self.started {
            self.parameters.validate().map_err(refusal)?;
        }
        self.allocation = self.allocate();
        if !self.started || self.parameters.motor_time_constant == 0.0 {
            // The rotors are at the command: they deliver what the allocation kept (M f up
            // to round-off, which would otherwise leak every input into every output).
            self.rotor_thrust = self.allocation.rotor_thrust;
            self.thrust = self.allocation.thrust_kept;
            self.torque = self.allocation.torque_kept;
        } else {
            (self.thrust, self.torque) = self.parameters.delivered(&self.rotor_thrust);
        }
        Ok(())
    }

    fn do_step(&mut self, _time: f64, h: f64) -> StepOutcome {
        // The command is held over the step (zero-order hold): the lag is exact.
        let commanded = self.allocate().rotor_thrust;
        self.rotor_thrust = self.parameters.lag(&self.rotor_thrust, &commanded, h);
        StepOutcome::Complete
    }
}
