//! The paper's closed loops (docs/design.md, section 5) over the model core, stepped as a
//! co-simulation master steps the FMUs. At each communication point `t` the models' outputs are
//! passed along the loop in order (plant → worksite and trajectory → law → plant), so a law's
//! direct feedthrough sees the plant's state at `t`, as in fmu-host's Gauss-Seidel exchange;
//! then the plant and the laws step over `[t, t + h]` with their inputs held.
//!
//! Two loops: [`TrackingLoop`] (plant, `ToolTipTracker`, `ToolTipTrajectory`; Fig. 5) and
//! [`RotationLoop`] (plant, `ToolRotator`, `Worksite`; Figs. 6, 7). [`SampledLoop::run`] steps
//! either.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::plant::{self, Escape, PlantInputs, PlantParameters, PlantState, RotationalState};
use crate::rotator::{self, RotatorInputs, RotatorOutputs, RotatorParameters};
use crate::tracker::{self, TrackerInputs, TrackerOutputs, TrackerParameters};
use crate::trajectory::{self, TrajectoryParameters, TrajectoryShape};
use crate::vehicle::VehicleModel;
use crate::worksite::{self, Contact, WorksiteParameters};

/// The communication step of the paper's scenarios, s.
pub const COMMUNICATION_STEP: f64 = 1e-3;

/// Where and why a run stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Escaped {
    /// The last good time, s.
    pub time: f64,
    pub escape: Escape,
}

/// What [`SampledLoop::step`] returns: the new state (or the escape), and what was exchanged at
/// the step's start.
pub type Step<L> = (
    Result<<L as SampledLoop>::State, Escaped>,
    <L as SampledLoop>::Exchange,
);

/// A closed loop stepped one communication step at a time.
pub trait SampledLoop {
    /// The state of the plant and of the laws.
    type State: Copy;
    /// What the models pass each other at a communication point.
    type Exchange;

    /// One communication step of length `h` from `state` at `time`: the new state, and what
    /// was exchanged at `time`.
    fn step(&self, time: f64, state: &Self::State, h: f64) -> Step<Self>;

    /// `round(duration / h)` steps from `start` at `t = 0`, calling `observe(t, state, exchange)`
    /// at each communication point before its step; stops at the first escape. Returns the state
    /// at the end.
    fn run(
        &self,
        start: &Self::State,
        duration: f64,
        h: f64,
        mut observe: impl FnMut(f64, &Self::State, &Self::Exchange),
    ) -> Result<Self::State, Escaped> {
        let mut state = *start;
        for n in 0..(duration / h).round() as usize {
            let time = n as f64 * h;
            let (next, exchange) = self.step(time, &state, h);
            observe(time, &state, &exchange);
            state = next?;
        }
        Ok(state)
    }
}

/// `plant::advance` over a step from `time`, an escape as an `Err` at the plant's last good time.
fn advance_plant(
    p: &PlantParameters,
    state: &PlantState,
    inputs: &PlantInputs,
    time: f64,
    h: f64,
) -> Result<PlantState, Escaped> {
    let advance = plant::advance(p, state, inputs, h);
    match advance.escape {
        Some(escape) => Err(Escaped {
            time: time + advance.elapsed,
            escape,
        }),
        None => Ok(advance.state),
    }
}

/// The plant, the tracking law (with its own estimates) and the reference, closed as in the
/// tracking scenario: the law reads `y`, `ẏ`, `R`, `w` of the plant and `y_d` of the path; no
/// contact (`f_e = 0`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingLoop {
    pub plant: PlantParameters,
    pub law: TrackerParameters,
    pub path: TrajectoryParameters,
}

/// The state of a [`TrackingLoop`]: the plant's and the law's `∫ ẇ^d dt` of (15).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingState {
    pub plant: PlantState,
    /// `∫ ẇ^d dt` of (15), rad/s.
    pub rate_integral: Vector3<f64>,
}

impl TrackingState {
    /// At rest, level, with the tool tip at `tool_tip` (the tracking scenario's start).
    pub fn at_rest(tool_tip: Vector3<f64>, tool_offset: &Vector3<f64>) -> Self {
        Self {
            plant: PlantState {
                position: tool_tip - tool_offset,
                ..PlantState::default()
            },
            rate_integral: Vector3::zeros(),
        }
    }

    pub fn is_finite(&self) -> bool {
        self.plant.is_finite() && self.rate_integral.iter().all(|c| c.is_finite())
    }
}

impl TrackingLoop {
    /// The tracking scenario (Fig. 5; docs/design.md, section 5): the paper's vehicle, the
    /// saddle, and a law whose estimates are the paper's (m̂ = 1.03 m, Ĵ = 1.03 J, force sensor
    /// 1.05, d̂ = d) with gains `k`, `b`, swing damping `c` and the tool offset `d3` in plant
    /// and law alike.
    pub fn tracking_scenario(k: f64, b: f64, c: f64, d3: f64) -> Self {
        let plant = PlantParameters {
            vehicle: VehicleModel {
                tool_offset: Vector3::new(0.3, 0.0, d3),
                ..VehicleModel::default()
            },
            ..PlantParameters::default()
        };
        let law = TrackerParameters {
            vehicle: VehicleModel {
                mass: 1.03 * plant.vehicle.mass,
                inertia: 1.03 * plant.vehicle.inertia,
                ..plant.vehicle
            },
            force_sensor_gain: 1.05,
            position_gain: k,
            velocity_gain: b,
            swing_damping: c,
            ..TrackerParameters::default()
        };
        Self {
            plant,
            law,
            path: TrajectoryParameters::default(),
        }
    }

    /// As [`Self::tracking_scenario`] with a law that knows the plant exactly (no 3 % / 5 %
    /// errors).
    pub fn exact_estimates(self) -> Self {
        Self {
            law: TrackerParameters {
                vehicle: self.plant.vehicle,
                force_sensor_gain: 1.0,
                ..self.law
            },
            ..self
        }
    }

    /// The same loop holding the tool tip at the path's centre (`y_d` constant: hover).
    pub fn holding(self) -> Self {
        Self {
            path: TrajectoryParameters {
                shape: TrajectoryShape::Hold,
                ..self.path
            },
            ..self
        }
    }

    pub fn with_swing_damping(self, c: f64) -> Self {
        Self {
            law: TrackerParameters {
                swing_damping: c,
                ..self.law
            },
            ..self
        }
    }

    /// The scenario's start: at rest, level, the tool tip at the path's centre.
    pub fn start(&self) -> TrackingState {
        TrackingState::at_rest(self.path.center, &self.plant.vehicle.tool_offset)
    }

    /// The law's inputs at `state`: what the plant and the path output at `time`.
    pub fn law_inputs(&self, time: f64, state: &TrackingState) -> TrackerInputs {
        let d = self.plant.vehicle.tool_offset;
        TrackerInputs {
            tool_tip_position: state.plant.tool_tip_position(&d),
            tool_tip_velocity: state.plant.tool_tip_velocity(&d),
            rotational: state.plant.rotational(),
            reference: trajectory::reference(&self.path, time),
            contact_force: Vector3::zeros(),
        }
    }

    /// The law's outputs at `state`, (14), (8), (15).
    pub fn law_outputs(&self, time: f64, state: &TrackingState) -> TrackerOutputs {
        tracker::tracking_law(
            &self.law,
            &self.law_inputs(time, state),
            &state.rate_integral,
        )
    }

    /// [`SampledLoop::step`] with the law fed `inputs` instead of [`Self::law_inputs`] (for an
    /// experiment that shapes them): the law's outputs at `time` held over `h` by
    /// `plant::advance`, `∫ẇ^d dt` advanced by `ẇ^d h`.
    pub fn step_with_inputs(
        &self,
        time: f64,
        state: &TrackingState,
        inputs: &TrackerInputs,
        h: f64,
    ) -> Step<Self> {
        let out = tracker::tracking_law(&self.law, inputs, &state.rate_integral);
        let commands = PlantInputs {
            thrust: out.thrust,
            torque: out.torque,
            ..PlantInputs::default()
        };
        let next = advance_plant(&self.plant, &state.plant, &commands, time, h).map(|plant| {
            TrackingState {
                plant,
                rate_integral: tracker::advance_rate_integral(
                    &state.rate_integral,
                    &out.desired_angular_acceleration,
                    h,
                ),
            }
        });
        (next, out)
    }
}

impl SampledLoop for TrackingLoop {
    type State = TrackingState;
    /// The law's outputs (the plant's and the path's are functions of the state and the time).
    type Exchange = TrackerOutputs;

    fn step(&self, time: f64, state: &TrackingState, h: f64) -> Step<Self> {
        self.step_with_inputs(time, state, &self.law_inputs(time, state), h)
    }
}

/// The plant, the rotation law and the worksite holding the tool tip, closed as in the
/// screwdriver and jack scenarios: the worksite reads `y`, `ẏ`, `R`, `w`; the law reads `R`, `w`
/// and the contact; the plant gets the law's `λ`, `τ` and the worksite's `f_e`, `τ_e`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotationLoop {
    pub plant: PlantParameters,
    pub law: RotatorParameters,
    pub worksite: WorksiteParameters,
}

/// What a [`RotationLoop`]'s worksite and law output at a communication point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotationExchange {
    pub contact: Contact,
    pub law: RotatorOutputs,
}

impl RotationLoop {
    /// The worksite's and the law's outputs at `state` and `time`.
    pub fn exchange(&self, time: f64, state: &PlantState) -> RotationExchange {
        let d = self.plant.vehicle.tool_offset;
        let rotation = state.rotation();
        let contact = worksite::contact(
            &self.worksite,
            &state.tool_tip_position(&d),
            &state.tool_tip_velocity(&d),
            &rotation,
            &state.angular_velocity,
        );
        let law = rotator::rotation_law(
            &self.law,
            time,
            &RotatorInputs {
                rotational: RotationalState {
                    rotation,
                    angular_velocity: state.angular_velocity,
                },
                contact,
            },
        );
        RotationExchange { contact, law }
    }
}

impl SampledLoop for RotationLoop {
    type State = PlantState;
    type Exchange = RotationExchange;

    fn step(&self, time: f64, state: &PlantState, h: f64) -> Step<Self> {
        let exchange = self.exchange(time, state);
        let inputs = PlantInputs {
            thrust: exchange.law.thrust,
            torque: exchange.law.torque,
            contact_force: exchange.contact.force,
            contact_torque: exchange.contact.torque,
            body_force: Vector3::zeros(),
        };
        (
            advance_plant(&self.plant, state, &inputs, time, h),
            exchange,
        )
    }
}
