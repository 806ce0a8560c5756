//! What a model supplies to the export layer: its identity, its variable table and its
//! equations. Nothing here knows about C.

use serde::{Serialize, de::DeserializeOwned};

use crate::core::variables::{Variable, VariableTable};

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// The identity and documentation of an FMU.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    /// `modelName` and `modelIdentifier` (the shared object's file name).
    pub model_identifier: &'static str,
    /// One-line `description`.
    pub description: &'static str,
    pub default_experiment: DefaultExperiment,
    /// The body of `documentation/index.html` (an HTML fragment).
    pub documentation_html: &'static str,
}

/// How a communication step ended.
#[derive(Clone, Debug, PartialEq)]
pub enum StepOutcome {
    /// The step reached `currentCommunicationPoint + h`.
    Complete,
    /// The model could not go on: it stopped `elapsed` seconds into the step and keeps its
    /// last good state. The importer is told that the simulation ended there (FMI 2.0:
    /// `fmi2Discard` with `fmi2Terminated = true`).
    Terminated { elapsed: f64, reason: String },
    /// The model refuses this step before doing anything (e.g. it would take too long):
    /// the importer is told Error with the reason, and the instance is unchanged.
    Refused { reason: String },
}

/// A model behind an FMU. The whole struct is the FMU state: getting an FMU state clones it,
/// serializing one serializes it.
pub trait Model: Clone + Serialize + DeserializeOwned + Send + 'static {
    const INFO: ModelInfo;

    /// The model with every variable at its start value.
    fn new() -> Self;

    /// Declares every variable, in value-reference order.
    fn declare_variables(table: &mut VariableTable<Self>);

    /// Checks the parameters and sets up what depends on them, at
    /// the exit from initialization mode. `Ok` carries warnings for the log (the call then
    /// returns Warning); `Err` refuses initialization with a message that says what
    /// is wrong and what to change. By default there is nothing to check.
    fn exit_initialization_mode(&mut self, _start_time: f64) -> Result<Vec<String>, String> {
        Ok(Vec::new())
    }

    /// Brings every calculated variable up to date with the inputs at `time`. Called
    /// before any value is read after inputs or the state changed (direct feedthrough).
    /// By default there is none.
    fn calculate_values(&mut self, _time: f64) -> Result<(), String> {
        Ok(())
    }

    /// Advances the model from `time` over `h > 0` with the inputs held. By default the
    /// model is memoryless: it depends on time and the inputs only, and the step is complete.
    fn do_step(&mut self, _time: f64, _h: f64) -> StepOutcome {
        StepOutcome::Complete
    }

    /// Model Exchange, for the models that offer it (`<ModelExchange>` in both XMLs,
    /// `fmi2ModelExchange` accepted by `fmi2Instantiate`, `fmi3InstantiateModelExchange`
    /// instantiating); Co-Simulation only by default.
    const MODEL_EXCHANGE: Option<ModelExchange<Self>> = None;

    /// Exact directional derivatives (`providesDirectionalDerivative`); none by default.
    const DIRECTIONAL_DERIVATIVE: Option<DirectionalDerivative<Self>> = None;
}

/// One continuous state of a Model Exchange model: the declared names of the state
/// variable and of its derivative (element `i` of one is the derivative of element `i` of
/// the other).
#[derive(Clone, Copy, Debug)]
pub struct ContinuousState {
    pub state: &'static str,
    pub derivative: &'static str,
}

/// How a model that offers Model Exchange exposes its ODE: the FMI 2.0 and FMI 3.0 ME
/// functions of the export layer call these. The state vector is the declared states'
/// elements in the order of `states`.
pub struct ModelExchange<M> {
    pub states: &'static [ContinuousState],
    /// The declared name of the Real variable whose elements are the event indicators (FMI
    /// 3.0 lists it in `<ModelStructure>` as `<EventIndicator>`).
    pub event_indicators: &'static str,
    pub get_states: fn(&M, &mut [f64]),
    /// Takes the states, or refuses them (`Err` with the reason) leaving the model as it was.
    pub set_states: fn(&mut M, &[f64]) -> Result<(), String>,
    pub derivatives: fn(&M, &mut [f64]),
    pub nominals: fn(&M, &mut [f64]),
    /// At `fmi2NewDiscreteStates` (`fmi3UpdateDiscreteStates`): `Some(reason)` ends the
    /// simulation (`terminateSimulation`), the model keeping its state.
    pub event_update: fn(&mut M) -> Option<String>,
}

/// `fmi2GetDirectionalDerivative` (and `fmi3GetDirectionalDerivative`, its arrays expanded
/// to their elements) of a model that provides it: the sensitivities of the
/// `unknowns` (derivatives and outputs) along the `seed` of the `knowns` (states and
/// inputs), by table index (the FMI 2.0 value reference). `Err` refuses the call with the
/// reason.
pub type DirectionalDerivative<M> = fn(
    &M,
    &VariableTable<M>,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    sensitivity: &mut [f64],
) -> Result<(), String>;

/// The declared variable `declared_name` of the table, element by element.
pub fn elements<'a, M>(
    table: &'a VariableTable<M>,
    declared_name: &'a str,
) -> impl Iterator<Item = &'a Variable<M>> {
    table
        .variables()
        .iter()
        .filter(move |v| v.declared_name == declared_name)
}

/// The number of state-vector elements of `M`, from its table.
pub fn state_count<M: Model>(table: &VariableTable<M>) -> usize {
    M::MODEL_EXCHANGE.map_or(0, |me| {
        me.states
            .iter()
            .map(|s| elements(table, s.state).count())
            .sum()
    })
}

/// The number of event indicators of `M`: the elements of its indicator variable.
pub fn event_indicator_count<M: Model>(table: &VariableTable<M>) -> usize {
    M::MODEL_EXCHANGE.map_or(0, |me| elements(table, me.event_indicators).count())
}
