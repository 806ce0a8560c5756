//! The Model Exchange functions of an instance (FMI 2.0, 3.2; FMI 3.0, 3.2), and the
//! directional derivatives of both interfaces, over the model's [`ModelExchange`] and
//! [`DirectionalDerivative`](crate::core::model::DirectionalDerivative): one implementation
//! for both front ends, its log lines in the words of the front end that made the instance.

use super::{Instance, Refusal, describe_real};
use crate::core::logging::Category;
use crate::core::machine::{Mask, Phase};
use crate::core::model::{Model, ModelExchange, elements, event_indicator_count, state_count};
use crate::core::status::Status;
use crate::core::variables::{Access, Variable, VariableTable};

/// The event indicators, read through the indicator variable's getter.
fn event_indicators<M: Model>(table: &VariableTable<M>, model: &M, out: &mut [f64]) {
    let name = M::MODEL_EXCHANGE.map_or("", |me| me.event_indicators);
    for (variable, value) in elements(table, name).zip(out) {
        let Access::Real { get, .. } = variable.access else {
            unreachable!("the event indicators are a Real variable (checked with the table)")
        };
        *value = get(model, variable.element);
    }
}

/// The name of element `i` of one of the model's vectors, for a log line.
fn vector_element_name<M: Model>(
    table: &VariableTable<M>,
    ode: &ModelExchange<M>,
    vector: OdeVector,
    i: usize,
) -> String {
    let name = |declared: &mut dyn Iterator<Item = &Variable<M>>| {
        declared
            .nth(i)
            .map_or_else(|| format!("element {i}"), |v| v.name.clone())
    };
    match vector {
        OdeVector::States => name(&mut ode.states.iter().flat_map(|s| elements(table, s.state))),
        OdeVector::Derivatives => name(
            &mut ode
                .states
                .iter()
                .flat_map(|s| elements(table, s.derivative)),
        ),
        OdeVector::Nominals => format!(
            "the nominal of {}",
            name(&mut ode.states.iter().flat_map(|s| elements(table, s.state)))
        ),
        OdeVector::EventIndicators => name(&mut elements(table, ode.event_indicators)),
    }
}

/// The refusal of a vector element that is not a number: never handed out with OK.
#[cold]
fn not_finite(what: &str, value: f64, exit_initialization_mode: &str) -> Refusal {
    format!(
        "{what} evaluated to {}: the model is not defined at these parameters, inputs and states; \
         check them ({exit_initialization_mode} names a parameter that is out of range)",
        describe_real(value)
    )
}

/// What the end of an integrator step reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntegratorStep {
    pub enter_event_mode: bool,
    pub terminate_simulation: bool,
}

impl<M: Model> Instance<M> {
    /// The model's ODE, for a Model Exchange instance.
    fn ode(&self) -> Result<&'static ModelExchange<M>, Refusal> {
        const { &M::MODEL_EXCHANGE }
            .as_ref()
            .filter(|_| self.model_exchange)
            .ok_or_else(|| {
                format!(
                    "a Model Exchange function, but this instance was instantiated as {}",
                    self.words.co_simulation
                )
            })
    }

    /// The check of a Model Exchange function: a Co-Simulation instance is refused first,
    /// whatever its state, then the state as [`Instance::allow`] checks it.
    pub fn allow_model_exchange(&self, mask: Mask) -> Result<(), Refusal> {
        self.ode()?;
        self.allow(mask)
    }

    /// Checks a state-vector length against the model's.
    fn check_length(&self, argument: &str, length: usize, expected: usize) -> Result<(), Refusal> {
        if length == expected {
            Ok(())
        } else {
            Err(format!(
                "{argument} = {length}, but {} has {expected}",
                M::INFO.model_identifier
            ))
        }
    }

    pub fn enter_event_mode(&mut self) -> Result<Status, Refusal> {
        self.phase = Phase::EventMode;
        Ok(Status::Ok)
    }

    /// The model's event handling: whether the simulation must end (`terminateSimulation`).
    pub fn new_discrete_states(&mut self) -> Result<bool, Refusal> {
        let ode = self.ode()?;
        let reason = (ode.event_update)(&mut self.model);
        self.values_dirty = true;
        if let Some(reason) = &reason {
            self.terminated = true;
            self.log(
                Status::Ok,
                Category::Events,
                &format!(
                    "{}: at t = {}: {reason}. terminateSimulation is true; the state is kept",
                    self.words.new_discrete_states, self.time
                ),
            );
        }
        Ok(reason.is_some())
    }

    pub fn enter_continuous_time_mode(&mut self) -> Result<Status, Refusal> {
        if self.terminated {
            return Err(format!(
                "the simulation was terminated (terminateSimulation): call {}",
                self.words.terminate
            ));
        }
        self.phase = Phase::ContinuousTimeMode;
        Ok(Status::Ok)
    }

    /// What the end of an integrator step asks for: no step events (the escape is a state
    /// event, seen by the event indicators).
    pub fn completed_integrator_step(&self) -> Result<IntegratorStep, Refusal> {
        self.ode()?;
        Ok(IntegratorStep {
            enter_event_mode: false,
            terminate_simulation: false,
        })
    }

    pub fn set_time(&mut self, time: f64) -> Result<Status, Refusal> {
        if !time.is_finite() {
            return Err(format!(
                "time = {} must be a finite number",
                describe_real(time)
            ));
        }
        self.time = time;
        self.values_dirty = true;
        Ok(Status::Ok)
    }

    pub fn set_continuous_states(&mut self, states: &[f64]) -> Result<Status, Refusal> {
        let ode = self.ode()?;
        let words = self.words;
        self.check_length(words.state_count, states.len(), state_count(self.table))?;
        if let Some(i) = states.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "{}[{i}] = {} must be a finite number",
                words.states,
                describe_real(states[i])
            ));
        }
        (ode.set_states)(&mut self.model, states)?;
        self.values_dirty = true;
        Ok(Status::Ok)
    }

    /// One of the model's vectors into `out`: the continuous states, their derivatives,
    /// their nominals or the event indicators.
    pub fn get_vector(&mut self, vector: OdeVector, out: &mut [f64]) -> Result<Status, Refusal> {
        let ode = self.ode()?;
        let words = self.words;
        let (argument, expected) = match vector {
            OdeVector::EventIndicators => (
                words.event_indicator_count,
                event_indicator_count(self.table),
            ),
            _ => (words.state_count, state_count(self.table)),
        };
        self.check_length(argument, out.len(), expected)?;
        match vector {
            OdeVector::States => (ode.get_states)(&self.model, out),
            OdeVector::Derivatives => (ode.derivatives)(&self.model, out),
            OdeVector::Nominals => (ode.nominals)(&self.model, out),
            OdeVector::EventIndicators => event_indicators(self.table, &self.model, out),
        }
        match out.iter().position(|x| !x.is_finite()) {
            None => Ok(Status::Ok),
            Some(i) => Err(not_finite(
                &vector_element_name(self.table, ode, vector, i),
                out[i],
                words.exit_initialization_mode,
            )),
        }
    }

    /// The length of one of the model's vectors (the states' for all but the event
    /// indicators).
    pub fn vector_length(&self, vector: OdeVector) -> Result<usize, Refusal> {
        self.ode()?;
        Ok(match vector {
            OdeVector::EventIndicators => event_indicator_count(self.table),
            _ => state_count(self.table),
        })
    }

    /// The sensitivities of `unknowns` along the `seed` of `knowns`, all table indices; a
    /// model without directional derivatives is refused.
    pub fn get_directional_derivative(
        &mut self,
        (unknowns, knowns): (&[u32], &[u32]),
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<Status, Refusal> {
        let words = self.words;
        let Some(directional_derivative) = M::DIRECTIONAL_DERIVATIVE else {
            return Err("not supported: this model provides no directional derivatives".to_owned());
        };
        if let Some(i) = seed.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "{}[{i}] = {} must be a finite number",
                words.seed,
                describe_real(seed[i])
            ));
        }
        self.update_values()?;
        directional_derivative(&self.model, self.table, unknowns, knowns, seed, sensitivity)?;
        match sensitivity.iter().position(|x| !x.is_finite()) {
            None => Ok(Status::Ok),
            Some(i) => Err(not_finite(
                &format!("{}[{i}]", words.sensitivity),
                sensitivity[i],
                words.exit_initialization_mode,
            )),
        }
    }
}

/// The vectors of [`Instance::get_vector`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OdeVector {
    States,
    Derivatives,
    Nominals,
    EventIndicators,
}
