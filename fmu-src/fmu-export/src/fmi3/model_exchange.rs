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

/// [`with_interface`] for a Model Exchange function.
///
/// # Safety
/// `c` as an importer passes it.
unsafe fn with_model_exchange<M, B>(
    fmu: &StaticFmu<M>,
    c: C,
    name: &'static str,
    body: B,
) -> CStatus
where
    M: Model,
    B: FnOnce(&mut Instance<M>) -> Status,
{
    // SAFETY: forwarded contract.
    unsafe { with_interface(fmu, c, name, Needs::ModelExchange, body) }
}

/// What a function needs besides an instance of this FMU.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Needs {
    /// A model with Model Exchange; a Co-Simulation instance is refused by the instance.
    ModelExchange,
    /// For the Event Mode functions Co-Simulation has too: a model without Model Exchange,
    /// or a Co-Simulation instance, is told that it has no Event Mode.
    EventMode,
}

/// Runs `body` on the instance if it has what the function `needs`, else refuses the call
/// with the declaration that rules it out.
///
/// # Safety
/// `c` as an importer passes it.
unsafe fn with_interface<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    function: &'static str,
    needs: Needs,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> CStatus {
    let missing = match needs {
        Needs::ModelExchange => NO_MODEL_EXCHANGE,
        Needs::EventMode => NO_EVENT_MODE,
    };
    // SAFETY: forwarded contract.
    unsafe {
        if M::MODEL_EXCHANGE.is_none() {
            return unsupported(fmu, c, function, missing);
        }
        with_instance(fmu, c, function, |instance| {
            if needs == Needs::EventMode && !instance.is_model_exchange() {
                instance.unsupported(function, masks::FMU_STATE, missing)
            } else {
                body(instance)
            }
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_event_mode<M: Model>(fmu: &StaticFmu<M>, c: C) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_interface(fmu, c, "fmi3EnterEventMode", Needs::EventMode, |i| {
            i.enter_event_mode()
        })
    }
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
        with_interface(fmu, c, FUNCTION, Needs::EventMode, |instance| {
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
        with_interface(
            fmu,
            c,
            "fmi3EnterContinuousTimeMode",
            Needs::ModelExchange,
            |i| i.enter_continuous_time_mode(),
        )
    }
}

crate::exports::shared_model_exchange_functions! {
    with_model_exchange, C, CStatus, Boolean;
    "fmi3SetTime", "fmi3SetContinuousStates"("continuousStates"), "fmi3CompletedIntegratorStep";
    ["fmi3GetContinuousStates"("continuousStates"), "fmi3GetContinuousStateDerivatives"("derivatives"),
     "fmi3GetNominalsOfContinuousStates"("nominals"), "fmi3GetEventIndicators"("eventIndicators")]
}

/// `fmi3GetNumberOfContinuousStates` and `fmi3GetNumberOfEventIndicators`: the length of
/// one vector into `*n`.
macro_rules! number_functions {
    ($($name:ident($c_name:literal, $argument:literal) => $vector:ident;)*) => {$(
        /// # Safety
        /// `n` NULL or writable; `c` as an importer passes it.
        pub unsafe fn $name<M: Model>(fmu: &StaticFmu<M>, c: C, n: *mut usize) -> CStatus {
            // SAFETY: forwarded contract.
            unsafe {
                with_model_exchange(fmu, c, $c_name, |instance| {
                    if n.is_null() {
                        return refuse(instance, $c_name, concat!($argument, " is NULL"));
                    }
                    let length = instance.vector_length($c_name, OdeVector::$vector);
                    // SAFETY: non-NULL, and writable by contract.
                    answered(length, |length| *n = length)
                })
            }
        }
    )*};
}

number_functions! {
    get_number_of_continuous_states("fmi3GetNumberOfContinuousStates", "nContinuousStates") => States;
    get_number_of_event_indicators("fmi3GetNumberOfEventIndicators", "nEventIndicators") => EventIndicators;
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
