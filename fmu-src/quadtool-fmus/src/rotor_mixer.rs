//! `RotorMixer` (Interfaces v2 and v3, beyond the paper): what the rotors of a multirotor
//! (quad X, hexa X, tilted hexa or custom, up to 8 rotors) deliver of a controller's thrust
//! and torque, between the controller and the plant.

use fmu_export::{Declaration, Dependencies, Model, ModelInfo, Shape, StepOutcome, VariableTable};
use nalgebra::Vector3;
use quadtool_core::rotor_mixer::{Geometry, MAX_ROTORS, MixerParameters, RotorCommand, Rotors};
use serde::{Deserialize, Serialize};

use crate::common::{
    BODY_FORCE, THRUST_COMMAND, TORQUE_COMMAND, VECTOR, calculated, choice, refusal,
};

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RotorMixer {
    parameters: MixerParameters,
    /// `λ_d`, N.
    thrust_command: f64,
    /// `τ_d`, N m, in {B}.
    torque_command: Vector3<f64>,
    /// Whether initialization is over: from then on the rotor thrusts are a state.
    started: bool,
    /// The rotor thrusts `f`, N (0 past the rotor count).
    rotor_thrust: Rotors,
    /// The allocation of the current command.
    command: RotorCommand,
    /// What the rotors deliver: thrust (N), torque (N m) and body force (N), in {B}.
    thrust: f64,
    torque: Vector3<f64>,
    body_force: Vector3<f64>,
    /// The validated geometry (None until the parameters are checked).
    #[serde(skip)]
    geometry: Option<Geometry>,
}

impl RotorMixer {
    /// The geometry, validated once per parameter set.
    fn geometry(&mut self) -> Result<Geometry, String> {
        if self.geometry.is_none() {
            self.geometry = Some(self.parameters.geometry().map_err(refusal)?);
        }
        Ok(self.geometry.clone().expect("set above"))
    }

    fn allocate(&mut self) -> Result<RotorCommand, String> {
        let geometry = self.geometry()?;
        Ok(self
            .parameters
            .command(&geometry, self.thrust_command, &self.torque_command))
    }

    /// `(λ_d, τ_d)` minus what the allocation kept of it.
    fn unallocated(&self, i: usize) -> f64 {
        match i {
            0 => self.thrust_command - self.command.thrust,
            _ => self.torque_command[i - 1] - self.command.torque[i - 1],
        }
    }
}

/// `modelDescription`'s one-line description.
const DESCRIPTION: &str = "Rotor mixer (beyond the paper): quad X, hexa X, tilted hexa or custom rotors with thrust limits, \
    a give-up order or bounded weighted least-squares allocation and a first-order motor lag, between controller and plant";

/// `layout`'s description.
const LAYOUT: &str = "Rotor layout: 1 = quad X (psi_i = 45 + 90 (i-1) deg, axes -D), 2 = hexa X (psi_i = 30 + 60 (i-1) deg, \
    axes -D, spins alternating), 3 = tilted hexa (hexa X, each axis tilted about its arm by +tilt, -tilt, ...), \
    4 = custom (rotor_count, rotor_position, rotor_axis, rotor_spin)";

/// `allocation`'s description.
const ALLOCATION: &str = "Allocation: 1 = closed-form inverse with the give-up order yaw, roll/pitch, thrust (quad X only); \
    2 = bounded weighted least squares: minimise |W (B f - v_d)|^2 + eps |f - f_0|^2 over f_min <= f <= f_max, \
    v = (lambda, tau1, tau2, tau3, F1, F2), solved exactly by an active-set method";

impl Model for RotorMixer {
    const INFO: ModelInfo = model_info!("RotorMixer", 10.0, DESCRIPTION);

    fn new() -> Self {
        calculated(RotorMixer::default())
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        parameters!(table, Self;
            arm_length => parameters.arm_length,
                "Distance l of each rotor from the centre of mass (layouts 1-3); rotor i at l (cos psi_i, sin psi_i, 0) in {B}",
                unit "m", min 0.0;
            yaw_coefficient => parameters.yaw_coefficient,
                "Drag torque per unit thrust c_tau: rotor i turns the body with -s_i c_tau f_i a_i (quad X: s_i c_tau f_i about D, s = (+1, -1, +1, -1))",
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
        // With a lag the outputs follow the rotor state only; without, they are the
        // allocation of the inputs, and allocation 2 trades every channel for every other:
        // declared on all inputs, as ModelStructure holds for every parameter value.
        outputs!(table, Self;
            lambda => thrust, "Thrust the rotors deliver, along -D (B f)", Dependencies::AllInputs, unit "N";
            tau[VECTOR] => torque, "Torque the rotors deliver (B f), in {B}", Dependencies::AllInputs, unit "N.m";
        );
        table
            .add(
                Declaration::real("f_rotor", Shape::Vector(MAX_ROTORS), "Thrust of each rotor (0 past the layout's rotor count)", |s: &Self, i| s.rotor_thrust[i])
                    .output(Dependencies::AllInputs)
                    .unit("N"),
            )
            .add(
                Declaration::boolean(
                    "saturated",
                    "True when the allocation of the current command had to give part of it up",
                    |s: &Self| s.command.saturated(),
                )
                .output(Dependencies::AllInputs),
            )
            .add(
                Declaration::integer(
                    "give_up",
                    "What the allocation of the current command gave up: allocation 1, the stage of its order: 0 nothing, \
                     1 part of the yaw torque, 2 all yaw and part of roll/pitch, 3 all torque and the thrust clamped; \
                     allocation 2: 0 nothing, 4 part of the command (see unallocated)",
                    |s: &Self| s.command.give_up,
                )
                .output(Dependencies::AllInputs)
                .min(0.0)
                .max(4.0),
            );
        // Interface v3, declared after v2's variables so that their value references stay.
        table
            .add(choice(
                "layout",
                LAYOUT,
                4,
                |s: &Self| s.parameters.layout,
                |s, v| s.parameters.layout = v,
            ))
            .add(choice(
                "allocation",
                ALLOCATION,
                2,
                |s: &Self| s.parameters.allocation,
                |s, v| s.parameters.allocation = v,
            ));
        parameters!(table, Self;
            tilt => parameters.tilt,
                "Tilt of each axis of the tilted hexa (layout 3) about its arm, alternating in sign with the spin",
                unit "rad", display crate::common::DEGREES;
            weight_thrust => parameters.weight_thrust, "Allocation 2: weight of the thrust error in W", min 0.0;
            weight_roll_pitch => parameters.weight_roll_pitch, "Allocation 2: weight of the roll and pitch torque errors in W", min 0.0;
            weight_yaw => parameters.weight_yaw, "Allocation 2: weight of the yaw torque error in W", min 0.0;
            weight_lateral => parameters.weight_lateral, "Allocation 2: weight of the lateral force (F1, F2; commanded 0) in W", min 0.0;
            motor_time_constant_down => parameters.motor_time_constant_down,
                "Spin-down time constant: the lag of a rotor whose command is below its thrust; negative: motor_time_constant",
                unit "s";
        );
        table
            .add(
                Declaration::integer("rotor_count", "Layout 4: number of rotors, 1 to 8", |s: &Self| s.parameters.rotor_count)
                    .parameter()
                    .min(1.0)
                    .max(MAX_ROTORS as f64)
                    .set_integer(|s, v| s.parameters.rotor_count = v),
            )
            .add(
                Declaration::real("rotor_position", Shape::Matrix(MAX_ROTORS, 3), "Layout 4: position p_i of each rotor in {B}, row i", |s: &Self, i| {
                    s.parameters.rotor_position[(i / 3, i % 3)]
                })
                .parameter()
                .unit("m")
                .set_real(|s, i, v| s.parameters.rotor_position[(i / 3, i % 3)] = v),
            )
            .add(
                Declaration::real("rotor_axis", Shape::Matrix(MAX_ROTORS, 3), "Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)", |s: &Self, i| {
                    s.parameters.rotor_axis[(i / 3, i % 3)]
                })
                .parameter()
                .set_real(|s, i, v| s.parameters.rotor_axis[(i / 3, i % 3)] = v),
            )
            .add(
                Declaration::real("rotor_spin", Shape::Vector(MAX_ROTORS), "Layout 4: spin s_i of each rotor, +1 or -1", |s: &Self, i| s.parameters.rotor_spin[i])
                    .parameter()
                    .set_real(|s, i, v| s.parameters.rotor_spin[i] = v),
            )
            .add(
                // Its third element is 0 by definition (F + λ e3 has no D part).
                BODY_FORCE
                    .declaration(|s: &Self, i| s.body_force[i])
                    .output(Dependencies::PerElement(&[
                        Dependencies::AllInputs,
                        Dependencies::AllInputs,
                        Dependencies::None,
                    ])),
            )
            .add(
                Declaration::real(
                    "unallocated",
                    Shape::Vector(4),
                    "What the allocation gave up, before the lag: (lambda_d, tau_d) minus the allocated (lambda, tau)",
                    |s: &Self, i| s.unallocated(i),
                )
                .output(Dependencies::AllInputs)
                .unit("N"),
            );
    }

    fn exit_initialization_mode(&mut self, _start_time: f64) -> Result<Vec<String>, String> {
        self.geometry = None;
        let warnings = self.parameters.validate().map_err(refusal)?;
        // Hover start: the rotors start at the allocation of the current command.
        self.rotor_thrust = self.allocate()?.rotor_thrust;
        self.started = true;
        Ok(warnings.iter().map(ToString::to_string).collect())
    }

    fn calculate_values(&mut self, _time: f64) -> Result<(), String> {
        if !self.started {
            // Parameters may still change: check them afresh.
            self.geometry = None;
            self.parameters.validate().map_err(refusal)?;
        }
        self.command = self.allocate()?;
        if !self.started || self.parameters.instantaneous() {
            // The rotors are at the command: they deliver what the allocation kept (M f up
            // to round-off, which would otherwise leak every input into every output).
            self.rotor_thrust = self.command.rotor_thrust;
            self.thrust = self.command.thrust;
            self.torque = self.command.torque;
            self.body_force = self.command.body_force;
        } else {
            let geometry = self.geometry()?;
            let v = self.parameters.wrench(&geometry, &self.rotor_thrust);
            self.thrust = v[0];
            self.torque = Vector3::new(v[1], v[2], v[3]);
            self.body_force = Vector3::new(v[4], v[5], 0.0);
        }
        Ok(())
    }

    fn do_step(&mut self, _time: f64, h: f64) -> StepOutcome {
        // The command is held over the step (zero-order hold): the lag is exact.
        let commanded = match self.allocate() {
            Ok(command) => command.rotor_thrust,
            Err(reason) => return StepOutcome::Refused { reason },
        };
        self.rotor_thrust = self
            .parameters
            .lag_rotors(&self.rotor_thrust, &commanded, h);
        StepOutcome::Complete
    }
}
