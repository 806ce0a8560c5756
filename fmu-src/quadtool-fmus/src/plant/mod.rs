//! `QuadrotorTool`: the plant, a rigid body on SE(3) carrying the tool, (1), (2), (4), as
//! Co-Simulation; its Model Exchange face is the child module `model_exchange`.

mod model_exchange;

use std::cell::OnceCell;

use fmu_export::{
    Declaration, Dependencies, DirectionalDerivative, Model, ModelExchange, ModelInfo, Shape,
    StepOutcome, VariableTable,
    variables::Input::{All, SameElement},
};
use nalgebra::{Matrix3, Quaternion, Vector3};
use quadtool_core::plant::{self, PlantInputs, PlantParameters, PlantState};
use quadtool_core::plant_ode::{self, OdeState};
use quadtool_core::so3;
use serde::{Deserialize, Serialize};

use crate::common::{
    ANGULAR_VELOCITY, BODY_FORCE, CONTACT_FORCE, CONTACT_TORQUE, DEGREES, Elements, PLANT_VEHICLE,
    ROTATION, THRUST, TOOL_TIP_POSITION, TOOL_TIP_VELOCITY, TORQUE, VECTOR, calculated, parameter,
    refusal,
};

/// The most RK4 sub-steps one communication step (`fmi2DoStep`, `fmi3DoStep`) may take (about
/// 4 s of computing).
const MAX_SUB_STEPS: u64 = 10_000_000;

/// What the plant reports besides its state, each group computed from the state at its
/// first read after `calculate_values` emptied them (the export layer calls it before the
/// first read after any change): a master reading `y` alone computes neither `R` nor
/// `y_dot`. The Euler angles are computed from `rotation` when they are read. Not part of
/// a serialized FMU state: they are recomputed from it.
#[derive(Clone, Debug, Default)]
struct Outputs {
    rotation: OnceCell<Matrix3<f64>>,
    tool_tip_position: OnceCell<Vector3<f64>>,
    tool_tip_velocity: OnceCell<Vector3<f64>>,
}

/// The initial position, velocity and angular rate as the parameters `x_start`, `v_start`,
/// `w_start` give them, and which elements the importer wrote as start values of the
/// outputs `x`, `v`, `w` themselves. A written output element wins over its parameter,
/// whatever the order of the writes: an SSP binds the parameters (every SSP engine applies
/// bindings to parameters), and a script that sets `x[1]` before initialization keeps
/// its value.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct StartState {
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    angular_velocity: Vector3<f64>,
    /// `[x, v, w][element]` written directly.
    written: [[bool; 3]; 3],
}

/// Indices of `StartState::written`.
const STATE_X: usize = 0;
const STATE_V: usize = 1;
const STATE_W: usize = 2;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct QuadrotorTool {
    parameters: PlantParameters,
    /// ZYX Euler angles of the initial attitude; they set `state.attitude` when written.
    attitude_start: [f64; 3],
    start: StartState,
    state: PlantState,
    /// The attitude quaternion `q` of Model Exchange as the importer's solver left it (any
    /// norm); `state.attitude` is its normalised value.
    attitude_coordinates: Quaternion<f64>,
    inputs: PlantInputs,
    diverged: bool,
    #[serde(skip)]
    outputs: Outputs,
}

impl QuadrotorTool {
    fn set_attitude_start(&mut self, axis: usize, angle: f64) {
        self.attitude_start[axis] = angle;
        let [roll, pitch, yaw] = self.attitude_start;
        self.state.attitude = so3::attitude_from_euler_zyx(roll, pitch, yaw);
        self.attitude_coordinates = self.state.attitude.into_inner();
    }

    /// `x_start[i]`, `v_start[i]` or `w_start[i]` (`which`: STATE_X, STATE_V, STATE_W)
    /// written: it sets the state unless the importer wrote that
    /// element of `x`, `v` or `w` itself.
    fn set_start(&mut self, which: usize, i: usize, value: f64) {
        let (start, state) = match which {
            STATE_X => (&mut self.start.position, &mut self.state.position),
            STATE_V => (&mut self.start.velocity, &mut self.state.velocity),
            _ => (
                &mut self.start.angular_velocity,
                &mut self.state.angular_velocity,
            ),
        };
        start[i] = value;
        if !self.start.written[which][i] {
            state[i] = value;
        }
    }

    /// The continuous states of Model Exchange.
    fn ode_state(&self) -> OdeState {
        plant_ode::to_vector(&self.state, &self.attitude_coordinates)
    }

    fn set_ode_state(&mut self, x: &OdeState) {
        (self.state, self.attitude_coordinates) = plant_ode::from_vector(x);
    }

    /// `R`, body to inertial (Sec. 2), computed at its first read after a change.
    fn rotation(&self) -> &Matrix3<f64> {
        self.outputs.rotation.get_or_init(|| self.state.rotation())
    }

    fn tool_tip_position(&self) -> &Vector3<f64> {
        self.outputs.tool_tip_position.get_or_init(|| {
            self.state
                .tool_tip_position(&self.parameters.vehicle.tool_offset)
        })
    }

    fn tool_tip_velocity(&self) -> &Vector3<f64> {
        self.outputs.tool_tip_velocity.get_or_init(|| {
            self.state
                .tool_tip_velocity(&self.parameters.vehicle.tool_offset)
        })
    }

    /// The time derivatives of the continuous states.
    fn derivatives(&self) -> OdeState {
        plant_ode::derivatives(&self.parameters, &self.inputs, &self.ode_state())
    }
}

/// `modelDescription`'s one-line description.
const DESCRIPTION: &str = "Quadrotor with a rigidly attached tool (Lee & Ha, eqs. (1), (2), (4)): rigid body on SE(3), RK4";

impl Model for QuadrotorTool {
    const INFO: ModelInfo = model_info!("QuadrotorTool", 10.0, DESCRIPTION);

    fn new() -> Self {
        let state = PlantState::default();
        calculated(QuadrotorTool {
            parameters: PlantParameters::default(),
            attitude_start: [0.0; 3],
            start: StartState {
                position: state.position,
                velocity: state.velocity,
                angular_velocity: state.angular_velocity,
                written: [[false; 3]; 3],
            },
            state,
            attitude_coordinates: Quaternion::identity(),
            inputs: PlantInputs::default(),
            diverged: false,
            outputs: Outputs::default(),
        })
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        // No output depends on an input; under Model Exchange they depend on the states.
        const ON_ATTITUDE: Dependencies = Dependencies::Inputs(&[All("q")]);
        declare_vehicle!(table, QuadrotorTool, parameters.vehicle, PLANT_VEHICLE);
        // The Euler angles of the initial attitude: each write sets state.attitude.
        macro_rules! attitude_start {
            ($name:literal, $axis:literal, $description:literal) => {
                parameter(
                    $name,
                    $description,
                    |s: &Self, _| s.attitude_start[$axis],
                    |s, _, v| s.set_attitude_start($axis, v),
                )
                .unit("rad")
                .display_unit(DEGREES)
            };
        }
        table
            .add(attitude_start!(
                "roll_start",
                0,
                "Initial roll angle (ZYX Euler)"
            ))
            .add(attitude_start!(
                "pitch_start",
                1,
                "Initial pitch angle (ZYX Euler)"
            ))
            .add(attitude_start!(
                "yaw_start",
                2,
                "Initial yaw angle (ZYX Euler)"
            ));
        parameters!(table, Self;
            max_angular_rate => parameters.max_angular_rate,
                "Escape threshold: |w| above it ends the simulation at the escape, with diverged = true and the last good state kept",
                unit "rad/s", min 0.0;
            max_internal_step => parameters.max_internal_step,
                "Longest internal RK4 step; each communication step is split into equal sub-steps no longer than this",
                unit "s", min plant::MIN_INTERNAL_STEP;
        );
        inputs!(table, Self;
            THRUST => inputs.thrust,
            TORQUE => inputs.torque,
            CONTACT_FORCE => inputs.contact_force,
            CONTACT_TORQUE => inputs.contact_torque,
        );
        // A state as an output, written at initialization (it then wins over its `_start`
        // parameter): under Model Exchange element i depends on element i of the state itself.
        macro_rules! state {
            ($declaration:expr, $name:literal, $field:ident, $which:ident) => {
                $declaration
                    .state_output()
                    .dependencies(Dependencies::Inputs(&[SameElement($name)]))
                    .set_real(|s, i, v| {
                        s.state.$field[i] = v;
                        s.start.written[$which][i] = true;
                    })
            };
        }
        let position = Declaration::real(
            "x",
            VECTOR,
            "Centre-of-mass position, in {O} (NED)",
            |s: &Self, i| s.state.position[i],
        );
        let velocity = Declaration::real(
            "v",
            VECTOR,
            "Centre-of-mass velocity, in {O}",
            |s: &Self, i| s.state.velocity[i],
        );
        table
            .add(state!(position.unit("m"), "x", position, STATE_X))
            .add(state!(velocity.unit("m/s"), "v", velocity, STATE_V))
            .add(state!(
                ANGULAR_VELOCITY.declaration(|s: &Self, i| s.state.angular_velocity[i]),
                "w",
                angular_velocity,
                STATE_W
            ))
            .add(
                ROTATION
                    .declaration(|s: &Self, i| s.rotation().at(i))
                    .output(ON_ATTITUDE),
            )
            .add(
                TOOL_TIP_POSITION
                    .declaration(|s: &Self, i| s.tool_tip_position()[i])
                    .output(Dependencies::Inputs(&[SameElement("x"), All("q")])),
            )
            .add(
                TOOL_TIP_VELOCITY
                    .declaration(|s: &Self, i| s.tool_tip_velocity()[i])
                    .output(Dependencies::Inputs(&[SameElement("v"), All("q"), All("w")])),
            )
            .add(
                Declaration::real("roll", Shape::Scalar, "Roll angle (ZYX Euler) of R", |s: &Self, _| so3::roll_zyx(s.rotation()))
                    .output(ON_ATTITUDE)
                    .unit("rad")
                    .display_unit(DEGREES),
            )
            .add(
                Declaration::real("pitch", Shape::Scalar, "Pitch angle (ZYX Euler) of R", |s: &Self, _| so3::pitch_zyx(s.rotation()))
                    .output(ON_ATTITUDE)
                    .unit("rad")
                    .display_unit(DEGREES),
            )
            .add(
                Declaration::real("yaw", Shape::Scalar, "Yaw angle (ZYX Euler) of R", |s: &Self, _| so3::yaw_zyx(s.rotation()))
                    .output(ON_ATTITUDE)
                    .unit("rad")
                    .display_unit(DEGREES),
            )
            .add(
                Declaration::boolean(
                    "diverged",
                    "True once the motion escaped (non-finite state or |w| > max_angular_rate); the state is the last good one",
                    |s: &Self| s.diverged,
                )
                .output(Dependencies::None),
            );
        model_exchange::declare_ode_variables(table);
        // The initial state as parameters, which SSP bindings reach in every engine (see
        // `StartState` for how they combine with start values written to x, v, w). Declared
        // last, so that the value references of the earlier variables stay as they were.
        macro_rules! state_start {
            ($declaration:expr, $which:ident) => {
                $declaration
                    .parameter()
                    .set_real(|s: &mut Self, i, v| s.set_start($which, i, v))
            };
        }
        table
            .add(state_start!(
                Declaration::real(
                    "x_start",
                    VECTOR,
                    "Initial centre-of-mass position, in {O} (NED); a start value written to x[i] wins over x_start[i]",
                    |s: &Self, i| s.start.position[i],
                )
                .unit("m"),
                STATE_X
            ))
            .add(state_start!(
                Declaration::real(
                    "v_start",
                    VECTOR,
                    "Initial centre-of-mass velocity, in {O}; a start value written to v[i] wins over v_start[i]",
                    |s: &Self, i| s.start.velocity[i],
                )
                .unit("m/s"),
                STATE_V
            ))
            .add(state_start!(
                Declaration::real(
                    "w_start",
                    VECTOR,
                    "Initial angular velocity of {B}, in {B}; a start value written to w[i] wins over w_start[i]",
                    |s: &Self, i| s.start.angular_velocity[i],
                )
                .unit("rad/s"),
                STATE_W
            ));
        // Interface v3, declared last so that the value references of v1 and v2 stay.
        inputs!(table, Self;
            BODY_FORCE => inputs.body_force,
        );
    }

    const MODEL_EXCHANGE: Option<ModelExchange<Self>> = Some(model_exchange::MODEL_EXCHANGE);
    const DIRECTIONAL_DERIVATIVE: Option<DirectionalDerivative<Self>> =
        Some(model_exchange::directional_derivative);

    fn exit_initialization_mode(&mut self, _start_time: f64) -> Result<Vec<String>, String> {
        self.parameters.validate().map_err(refusal)?;
        Ok(Vec::new())
    }

    fn calculate_values(&mut self, _time: f64) -> Result<(), String> {
        self.outputs = Outputs::default();
        Ok(())
    }

    fn do_step(&mut self, _time: f64, h: f64) -> StepOutcome {
        let sub_steps = plant::sub_step_count(h, self.parameters.max_internal_step);
        if sub_steps > MAX_SUB_STEPS {
            return StepOutcome::Refused {
                reason: format!(
                    "a step of h = {h} s takes {sub_steps} RK4 sub-steps of at most max_internal_step = {} s, \
                     more than {MAX_SUB_STEPS} (seconds of computing in one call): use shorter communication \
                     steps or a larger max_internal_step",
                    self.parameters.max_internal_step
                ),
            };
        }
        let advance = plant::advance(&self.parameters, &self.state, &self.inputs, h);
        self.state = advance.state;
        self.attitude_coordinates = self.state.attitude.into_inner();
        match advance.escape {
            None => StepOutcome::Complete,
            Some(escape) => {
                self.diverged = true;
                StepOutcome::Terminated {
                    elapsed: advance.elapsed,
                    reason: escape.to_string(),
                }
            }
        }
    }
}
