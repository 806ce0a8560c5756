//! The Model Exchange functions of an instance (FMI 2.0, 3.2; FMI 3.0, 3.2), and
//! `fmi2GetDirectionalDerivative` for both interfaces, over the model's
//! [`ModelExchange`] and [`DirectionalDerivative`]: one implementation for both front ends,
//! its log lines in FMI 2.0 words (the FMI 3.0 logger translates them).

use super::{Instance, Refusal, describe_real, masks};
use crate::ffi::Status;
use crate::logging::Category;
use crate::model::{Model, ModelExchange};
use crate::state::Phase;
use crate::variables::{Access, Variable, VariableTable};

/// What `fmi2NewDiscreteStates` reports: whether the simulation must end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DiscreteStates {
    pub terminate_simulation: bool,
}

/// What `fmi2CompletedIntegratorStep` reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntegratorStep {
    pub enter_event_mode: bool,
    pub terminate_simulation: bool,
}

fn elements<'a, M>(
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
fn not_finite(what: &str, value: f64) -> Refusal {
    format!(
        "{what} evaluated to {}: the model is not defined at these parameters, inputs and states; \
         check them (fmi2ExitInitializationMode names a parameter that is out of range)",
        describe_real(value)
    )
}

impl<M: Model> Instance<M> {
    /// Makes a new instance a Model Exchange one (`fmi2Instantiate` with `fmi2ModelExchange`).
    pub fn set_model_exchange(&mut self) {
        self.model_exchange = true;
    }

    pub fn is_model_exchange(&self) -> bool {
        self.model_exchange
    }

    /// The model's ODE, for a Model Exchange instance.
    fn ode(&self) -> Result<&'static ModelExchange<M>, Refusal> {
        const { &M::MODEL_EXCHANGE }
            .as_ref()
            .filter(|_| self.model_exchange)
            .ok_or_else(|| {
                "a Model Exchange function, but this instance was instantiated as fmi2CoSimulation"
                    .to_owned()
            })
    }

    /// [`Instance::call`] for a Model Exchange function: a Co-Simulation instance is refused
    /// first, whatever its state.
    fn call_ode(
        &mut self,
        function: &str,
        mask: masks::Mask,
        body: impl FnOnce(&mut Self) -> Result<Status, Refusal>,
    ) -> Status {
        self.call_ode_for(function, mask, body)
            .unwrap_or_else(|status| status)
    }

    fn call_ode_for<T>(
        &mut self,
        function: &str,
        mask: masks::Mask,
        body: impl FnOnce(&mut Self) -> Result<T, Refusal>,
    ) -> Result<T, Status> {
        if let Err(message) = self.ode() {
            self.log_error(function, &message);
            return Err(Status::Error);
        }
        self.call_for(function, mask, body)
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

    pub fn enter_event_mode(&mut self) -> Status {
        self.trace(|| "fmi2EnterEventMode()".to_owned());
        self.call_ode("fmi2EnterEventMode", masks::ENTER_EVENT_MODE, |s| {
            s.ode()?;
            s.phase = Phase::EventMode;
            Ok(Status::Ok)
        })
    }

    pub fn new_discrete_states(&mut self) -> Result<DiscreteStates, Status> {
        self.trace(|| "fmi2NewDiscreteStates()".to_owned());
        self.call_ode_for("fmi2NewDiscreteStates", masks::NEW_DISCRETE_STATES, |s| {
            let ode = s.ode()?;
            let reason = (ode.event_update)(&mut s.model);
            s.values_dirty = true;
            if let Some(reason) = &reason {
                s.terminated = true;
                s.log(
                    Status::Ok,
                    Category::Events,
                    &format!(
                        "fmi2NewDiscreteStates: at t = {}: {reason}. terminateSimulation is true; \
                         the state is kept",
                        s.time
                    ),
                );
            }
            Ok(DiscreteStates {
                terminate_simulation: reason.is_some(),
            })
        })
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.trace(|| "fmi2EnterContinuousTimeMode()".to_owned());
        self.call_ode(
            "fmi2EnterContinuousTimeMode",
            masks::ENTER_CONTINUOUS_TIME_MODE,
            |s| {
                s.ode()?;
                if s.terminated {
                    return Err("the simulation was terminated (terminateSimulation): \
                                call fmi2Terminate"
                        .to_owned());
                }
                s.phase = Phase::ContinuousTimeMode;
                Ok(Status::Ok)
            },
        )
    }

    pub fn completed_integrator_step(&mut self) -> Result<IntegratorStep, Status> {
        self.call_ode_for(
            "fmi2CompletedIntegratorStep",
            masks::COMPLETED_INTEGRATOR_STEP,
            |s| {
                s.ode()?;
                // No step events: the escape is a state event, seen by the indicators.
                Ok(IntegratorStep {
                    enter_event_mode: false,
                    terminate_simulation: false,
                })
            },
        )
    }

    pub fn set_time(&mut self, time: f64) -> Status {
        self.call_ode("fmi2SetTime", masks::SET_TIME, |s| {
            s.ode()?;
            if !time.is_finite() {
                return Err(format!(
                    "time = {} must be a finite number",
                    describe_real(time)
                ));
            }
            s.time = time;
            s.values_dirty = true;
            Ok(Status::Ok)
        })
    }

    pub fn set_continuous_states(&mut self, states: &[f64]) -> Status {
        self.call_ode(
            "fmi2SetContinuousStates",
            masks::SET_CONTINUOUS_STATES,
            |s| {
                let ode = s.ode()?;
                s.check_length("nx", states.len(), state_count(s.table))?;
                if let Some(i) = states.iter().position(|x| !x.is_finite()) {
                    return Err(format!(
                        "x[{i}] = {} must be a finite number",
                        describe_real(states[i])
                    ));
                }
                (ode.set_states)(&mut s.model, states)?;
                s.values_dirty = true;
                Ok(Status::Ok)
            },
        )
    }

    /// `fmi2GetContinuousStates`, `fmi2GetDerivatives`, `fmi2GetNominalsOfContinuousStates`
    /// and `fmi2GetEventIndicators`: one of the model's vectors into `out`.
    pub fn get_vector(&mut self, vector: OdeVector, out: &mut [f64]) -> Status {
        let (function, mask) = match vector {
            OdeVector::States => ("fmi2GetContinuousStates", masks::GET_CONTINUOUS_STATES),
            OdeVector::Derivatives => ("fmi2GetDerivatives", masks::GET_DERIVATIVES),
            OdeVector::Nominals => ("fmi2GetNominalsOfContinuousStates", masks::GET_NOMINALS),
            OdeVector::EventIndicators => ("fmi2GetEventIndicators", masks::GET_EVENT_INDICATORS),
        };
        self.call_ode(function, mask, |s| {
            let ode = s.ode()?;
            let (argument, expected) = match vector {
                OdeVector::EventIndicators => ("ni", event_indicator_count(s.table)),
                _ => ("nx", state_count(s.table)),
            };
            s.check_length(argument, out.len(), expected)?;
            match vector {
                OdeVector::States => (ode.get_states)(&s.model, out),
                OdeVector::Derivatives => (ode.derivatives)(&s.model, out),
                OdeVector::Nominals => (ode.nominals)(&s.model, out),
                OdeVector::EventIndicators => event_indicators(s.table, &s.model, out),
            }
            match out.iter().position(|x| !x.is_finite()) {
                None => Ok(Status::Ok),
                Some(i) => Err(not_finite(
                    &vector_element_name(s.table, ode, vector, i),
                    out[i],
                )),
            }
        })
    }

    /// `fmi3GetNumberOfContinuousStates` (`vector` the states) and
    /// `fmi3GetNumberOfEventIndicators`: the length of one of the model's vectors, in every
    /// state of a Model Exchange instance.
    pub fn vector_length(&mut self, function: &str, vector: OdeVector) -> Result<usize, Status> {
        self.call_ode_for(function, masks::VECTOR_LENGTH, |s| {
            s.ode()?;
            Ok(match vector {
                OdeVector::EventIndicators => event_indicator_count(s.table),
                _ => state_count(s.table),
            })
        })
    }

    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Status {
        const FUNCTION: &str = "fmi2GetDirectionalDerivative";
        let Some(directional_derivative) = M::DIRECTIONAL_DERIVATIVE else {
            return self.unsupported(
                FUNCTION,
                masks::DIRECTIONAL_DERIVATIVE,
                "providesDirectionalDerivative=\"false\"",
            );
        };
        self.call(FUNCTION, masks::DIRECTIONAL_DERIVATIVE, |s| {
            if let Some(i) = seed.iter().position(|x| !x.is_finite()) {
                return Err(format!(
                    "dvKnown[{i}] = {} must be a finite number",
                    describe_real(seed[i])
                ));
            }
            s.update_values()?;
            directional_derivative(&s.model, s.table, unknowns, knowns, seed, sensitivity)?;
            match sensitivity.iter().position(|x| !x.is_finite()) {
                None => Ok(Status::Ok),
                Some(i) => Err(not_finite(&format!("dvUnknown[{i}]"), sensitivity[i])),
            }
        })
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
