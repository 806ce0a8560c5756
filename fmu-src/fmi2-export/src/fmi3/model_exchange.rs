//! The C side of the FMI 3.0 Model Exchange functions (FMI 3.0, 3.2) and of
//! `fmi3GetDirectionalDerivative`: the shared instance does the work, as for FMI 2.0; only
//! the C shapes differ (fmi3Boolean outputs, `fmi3UpdateDiscreteStates`' six outputs, array
//! value references in the directional derivatives). A model without Model Exchange
//! refuses every ME function with the missing declaration.

use super::exports::{expand, state_allows, unsupported, with_instance};
use super::ffi::ValueReference;
use super::ffi::{Boolean, FMI3_FALSE, FMI3_TRUE, Float64, Instance as C, Status as CStatus};
use crate::exports::{StaticFmu, answered, null_argument, refuse, slice, slice_mut};
use crate::ffi::Status;
use crate::instance::{Instance, OdeVector, masks};
use crate::model::Model;
use crate::variables::BaseType;

const NO_MODEL_EXCHANGE: &str = "no <ModelExchange> element: a Co-Simulation FMU only";
/// Of a Co-Simulation instance; Event Mode is Model Exchange's.
const NO_EVENT_MODE: &str = "hasEventMode=\"false\"";

fn boolean(value: bool) -> Boolean {
    if value { FMI3_TRUE } else { FMI3_FALSE }
}

/// Runs `body` on the instance if the model offers Model Exchange; a Co-Simulation
/// instance is refused by the instance itself.
///
/// # Safety
/// `c` as an importer passes it.
unsafe fn with_model_exchange<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { with_interface(fmu, c, function, NO_MODEL_EXCHANGE, body) }
}

/// [`with_model_exchange`] for the Event Mode functions Co-Simulation has too: a model
/// without Model Exchange, or a Co-Simulation instance, is told that it has no Event Mode.
///
/// # Safety
/// `c` as an importer passes it.
unsafe fn with_event_mode<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_interface(fmu, c, function, NO_EVENT_MODE, |instance| {
            if instance.is_model_exchange() {
                body(instance)
            } else {
                instance.unsupported(function, masks::FMU_STATE, NO_EVENT_MODE)
            }
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
unsafe fn with_interface<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    function: &'static str,
    missing: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        if M::MODEL_EXCHANGE.is_none() {
            return unsupported(fmu, c, function, missing);
        }
        with_instance(fmu, c, function, body)
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_event_mode<M: Model>(fmu: &StaticFmu<M>, c: C) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { with_event_mode(fmu, c, "fmi3EnterEventMode", |i| i.enter_event_mode()) }
}

/// # Safety
/// Arguments as an importer passes them: the six outputs writable (checked for NULL).
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    discrete_states_need_update: *mut Boolean,
    terminate_simulation: *mut Boolean,
    nominals_of_continuous_states_changed: *mut Boolean,
    values_of_continuous_states_changed: *mut Boolean,
    next_event_time_defined: *mut Boolean,
    next_event_time: *mut Float64,
) -> CStatus {
    const FUNCTION: &str = "fmi3UpdateDiscreteStates";
    let flags = [
        ("discreteStatesNeedUpdate", discrete_states_need_update),
        ("terminateSimulation", terminate_simulation),
        (
            "nominalsOfContinuousStatesChanged",
            nominals_of_continuous_states_changed,
        ),
        (
            "valuesOfContinuousStatesChanged",
            values_of_continuous_states_changed,
        ),
        ("nextEventTimeDefined", next_event_time_defined),
    ];
    // SAFETY: forwarded contract: every output, checked for NULL, is writable.
    unsafe {
        with_event_mode(fmu, c, FUNCTION, |instance| {
            let null = flags
                .iter()
                .find(|(_, p)| p.is_null())
                .map(|(name, _)| *name);
            if let Some(name) = null.or(next_event_time.is_null().then_some("nextEventTime")) {
                return refuse(
                    instance,
                    FUNCTION,
                    &format!("{name} is NULL; pass a pointer the FMU can write to"),
                );
            }
            answered(instance.new_discrete_states(), |states| {
                for (name, flag) in flags {
                    *flag = boolean(name == "terminateSimulation" && states.terminate_simulation);
                }
                // No time events: the escape is a state event.
                *next_event_time = 0.0;
            })
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_continuous_time_mode<M: Model>(fmu: &StaticFmu<M>, c: C) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model_exchange(fmu, c, "fmi3EnterContinuousTimeMode", |i| {
            i.enter_continuous_time_mode()
        })
    }
}

crate::exports::shared_model_exchange_functions! {
    with_model_exchange, C, CStatus, Boolean;
    "fmi3SetTime", "fmi3SetContinuousStates"("continuousStates"), "fmi3CompletedIntegratorStep";
    get_continuous_states("fmi3GetContinuousStates", "continuousStates") => States;
    get_continuous_state_derivatives("fmi3GetContinuousStateDerivatives", "derivatives") => Derivatives;
    get_nominals_of_continuous_states("fmi3GetNominalsOfContinuousStates", "nominals") => Nominals;
    get_event_indicators("fmi3GetEventIndicators", "eventIndicators") => EventIndicators;
}

/// `fmi3GetNumberOfContinuousStates` and `fmi3GetNumberOfEventIndicators`.
///
/// # Safety
/// `n` NULL or writable; `c` as an importer passes it.
unsafe fn number_of<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    function: &'static str,
    argument: &str,
    vector: OdeVector,
    n: *mut usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model_exchange(fmu, c, function, |instance| {
            if n.is_null() {
                return refuse(instance, function, &format!("{argument} is NULL"));
            }
            // SAFETY: non-NULL, and writable by contract.
            answered(instance.vector_length(function, vector), |length| {
                *n = length
            })
        })
    }
}

/// # Safety
/// `n` NULL or writable; `c` as an importer passes it.
pub unsafe fn get_number_of_continuous_states<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    n: *mut usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3GetNumberOfContinuousStates";
    // SAFETY: forwarded contract.
    unsafe { number_of(fmu, c, FUNCTION, "nContinuousStates", OdeVector::States, n) }
}

/// # Safety
/// `n` NULL or writable; `c` as an importer passes it.
pub unsafe fn get_number_of_event_indicators<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    n: *mut usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3GetNumberOfEventIndicators";
    let vector = OdeVector::EventIndicators;
    // SAFETY: forwarded contract.
    unsafe { number_of(fmu, c, FUNCTION, "nEventIndicators", vector, n) }
}

/// The table entries of the Float64 arrays `value_references` name; `time` is refused.
fn table_elements<M: Model>(
    fmu: &StaticFmu<M>,
    function: &str,
    value_references: &[ValueReference],
    length: (&str, usize),
) -> Result<Vec<u32>, String> {
    let elements = expand::<M>(
        &fmu.fmi3,
        function,
        value_references,
        BaseType::Real,
        length,
        false,
    )?;
    elements
        .into_iter()
        .collect::<Option<Vec<u32>>>()
        .ok_or_else(|| {
            "value reference 0 is time, the independent variable: neither a known nor an unknown \
         of the directional derivatives"
                .to_owned()
        })
}

/// `fmi3GetDirectionalDerivative` for Model Exchange and Co-Simulation instances: the
/// arrays become their elements, then the instance does what `fmi2GetDirectionalDerivative`
/// does.
///
/// # Safety
/// Arguments as an importer passes them: `n_unknowns` value references behind `unknowns`,
/// `n_knowns` behind `knowns`, `n_seed` values behind `seed` and `n_sensitivity` writable
/// ones behind `sensitivity`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    unknowns: *const ValueReference,
    n_unknowns: usize,
    knowns: *const ValueReference,
    n_knowns: usize,
    seed: *const Float64,
    n_seed: usize,
    sensitivity: *mut Float64,
    n_sensitivity: usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3GetDirectionalDerivative";
    // SAFETY: forwarded contract.
    unsafe {
        if M::DIRECTIONAL_DERIVATIVE.is_none() {
            return unsupported(fmu, c, FUNCTION, "providesDirectionalDerivatives=\"false\"");
        }
        with_instance(fmu, c, FUNCTION, |instance| {
            if state_allows(instance, FUNCTION, masks::DIRECTIONAL_DERIVATIVE) != Status::Ok {
                return Status::Error;
            }
            let arrays = [
                ("unknowns", n_unknowns, slice(unknowns, n_unknowns)),
                ("knowns", n_knowns, slice(knowns, n_knowns)),
            ];
            let mut elements = Vec::with_capacity(2);
            for ((name, n, value_references), length) in arrays
                .into_iter()
                .zip([("nSensitivity", n_sensitivity), ("nSeed", n_seed)])
            {
                let Ok(value_references) = value_references else {
                    return null_argument(instance, FUNCTION, name, n);
                };
                match table_elements(fmu, FUNCTION, value_references, length) {
                    Ok(table) => elements.push(table),
                    Err(message) => return refuse(instance, FUNCTION, &message),
                }
            }
            let Ok(seed) = slice(seed, n_seed) else {
                return null_argument(instance, FUNCTION, "seed", n_seed);
            };
            let Ok(sensitivity) = slice_mut(sensitivity, n_sensitivity) else {
                return null_argument(instance, FUNCTION, "sensitivity", n_sensitivity);
            };
            instance.get_directional_derivative(&elements[0], &elements[1], seed, sensitivity)
        })
    }
}
