//! The FMI 3.0 Model Exchange functions (FMI 3.0, 3.2) and `fmi3GetDirectionalDerivative`:
//! the core's instance does the work, as for FMI 2.0; only the C shapes differ
//! (fmi3Boolean outputs, `fmi3UpdateDiscreteStates`' six outputs, array value references in
//! the directional derivatives). A model without Model Exchange refuses every ME function
//! with the missing declaration.

use super::ffi::{
    Boolean, FMI3_FALSE, FMI3_TRUE, Float64, InstanceHandle as C, Status as CStatus, ValueReference,
};
use super::functions::{enter, unsupported};
use super::{Fmu, WORDS};
use crate::core::boundary::{answered, slice, slice_mut};
use crate::core::calls;
use crate::core::instance::{OdeVector, Refusal};
use crate::core::machine;
use crate::core::model::Model;
use crate::core::variables::BaseType;

const NO_MODEL_EXCHANGE: &str = "no <ModelExchange> element: a Co-Simulation FMU only";
/// Of a Co-Simulation instance; Event Mode is Model Exchange's.
const NO_EVENT_MODE: &str = "hasEventMode=\"false\"";

fn boolean(value: bool) -> Boolean {
    if value { FMI3_TRUE } else { FMI3_FALSE }
}

/// The refusal of a Model Exchange function by a model without Model Exchange, if `M` is one.
///
/// # Safety
/// `c` as an importer passes it.
unsafe fn without_model_exchange<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    function: &'static str,
    missing: &'static str,
) -> Option<CStatus> {
    // SAFETY: forwarded contract.
    M::MODEL_EXCHANGE
        .is_none()
        .then(|| unsafe { unsupported(fmu, c, function, missing) })
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_event_mode<M: Model>(fmu: &Fmu<M>, c: C) -> CStatus {
    const FUNCTION: &str = "fmi3EnterEventMode";
    // SAFETY: forwarded contract.
    unsafe {
        if let Some(refused) = without_model_exchange(fmu, c, FUNCTION, NO_EVENT_MODE) {
            return refused;
        }
        enter(fmu, c, FUNCTION, |instance| {
            if !instance.is_model_exchange() {
                instance.allow(machine::FMU_STATE)?;
                return instance.unsupported(NO_EVENT_MODE);
            }
            instance.trace(|| format!("{FUNCTION}()"));
            instance.allow_model_exchange(machine::ENTER_EVENT_MODE)?;
            instance.enter_event_mode()
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: the six outputs writable (checked for NULL).
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: Model>(
    fmu: &Fmu<M>,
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
        if let Some(refused) = without_model_exchange(fmu, c, FUNCTION, NO_EVENT_MODE) {
            return refused;
        }
        enter(fmu, c, FUNCTION, |instance| {
            if !instance.is_model_exchange() {
                instance.allow(machine::FMU_STATE)?;
                return instance.unsupported(NO_EVENT_MODE);
            }
            let null = flags
                .iter()
                .find(|(_, p)| p.is_null())
                .map(|(name, _)| *name);
            if let Some(name) = null.or(next_event_time.is_null().then_some("nextEventTime")) {
                return Err(format!(
                    "{name} is NULL; pass a pointer the FMU can write to"
                ));
            }
            instance.trace(|| format!("{FUNCTION}()"));
            instance.allow_model_exchange(machine::NEW_DISCRETE_STATES)?;
            answered(instance.new_discrete_states(), |terminate| {
                for (name, flag) in flags {
                    *flag = boolean(name == "terminateSimulation" && terminate);
                }
                // No time events: the escape is a state event.
                *next_event_time = 0.0;
            })
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_continuous_time_mode<M: Model>(fmu: &Fmu<M>, c: C) -> CStatus {
    const FUNCTION: &str = "fmi3EnterContinuousTimeMode";
    // SAFETY: forwarded contract.
    unsafe {
        if let Some(refused) = without_model_exchange(fmu, c, FUNCTION, NO_MODEL_EXCHANGE) {
            return refused;
        }
        enter(fmu, c, FUNCTION, |instance| {
            instance.trace(|| format!("{FUNCTION}()"));
            instance.allow_model_exchange(machine::ENTER_CONTINUOUS_TIME_MODE)?;
            instance.enter_continuous_time_mode()
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: the two flags NULL or writable.
pub unsafe fn completed_integrator_step<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    _no_set_fmu_state_prior_to_current_point: Boolean,
    enter_event_mode: *mut Boolean,
    terminate_simulation: *mut Boolean,
) -> CStatus {
    const FUNCTION: &str = "fmi3CompletedIntegratorStep";
    // SAFETY: forwarded contract: both flags, checked for NULL, are writable.
    unsafe {
        if let Some(refused) = without_model_exchange(fmu, c, FUNCTION, NO_MODEL_EXCHANGE) {
            return refused;
        }
        enter(fmu, c, FUNCTION, |instance| {
            if enter_event_mode.is_null() || terminate_simulation.is_null() {
                return Err("enterEventMode or terminateSimulation is NULL".to_owned());
            }
            instance.allow_model_exchange(machine::COMPLETED_INTEGRATOR_STEP)?;
            answered(instance.completed_integrator_step(), |step| {
                *enter_event_mode = boolean(step.enter_event_mode);
                *terminate_simulation = boolean(step.terminate_simulation);
            })
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn set_time<M: Model>(fmu: &Fmu<M>, c: C, time: Float64) -> CStatus {
    const FUNCTION: &str = "fmi3SetTime";
    // SAFETY: forwarded contract.
    unsafe {
        if let Some(refused) = without_model_exchange(fmu, c, FUNCTION, NO_MODEL_EXCHANGE) {
            return refused;
        }
        calls::set_time::<M>((&WORDS, &fmu.identity), c, FUNCTION, time) as CStatus
    }
}

/// # Safety
/// Arguments as an importer passes them: `n` values behind `states`.
pub unsafe fn set_continuous_states<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    states: *const Float64,
    n: usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3SetContinuousStates";
    let front_end = (&WORDS, &fmu.identity);
    // SAFETY: forwarded contract.
    unsafe {
        if let Some(refused) = without_model_exchange(fmu, c, FUNCTION, NO_MODEL_EXCHANGE) {
            return refused;
        }
        let function = (FUNCTION, "continuousStates");
        calls::set_continuous_states::<M>(front_end, c, function, states, n) as CStatus
    }
}

/// # Safety
/// Arguments as an importer passes them: `n` writable values behind `derivatives`.
pub unsafe fn get_derivatives<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    derivatives: *mut Float64,
    n: usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3GetContinuousStateDerivatives";
    // SAFETY: forwarded contract.
    unsafe {
        if let Some(refused) = without_model_exchange(fmu, c, FUNCTION, NO_MODEL_EXCHANGE) {
            return refused;
        }
        enter(fmu, c, FUNCTION, |instance| {
            let out = slice_mut(derivatives, n, "derivatives")?;
            instance.allow_model_exchange(machine::GET_DERIVATIVES)?;
            instance.get_vector(OdeVector::Derivatives, out)
        })
    }
}

/// One of the model's other vectors into the `n` values behind `values`.
///
/// # Safety
/// `c` as an importer passes it, `n` writable values behind `values` (or NULL).
unsafe fn get_vector<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    function: (&'static str, &'static str),
    vector: OdeVector,
    out: (*mut Float64, usize),
) -> CStatus {
    let front_end = (&WORDS, &fmu.identity);
    // SAFETY: forwarded contract.
    unsafe {
        if let Some(refused) = without_model_exchange(fmu, c, function.0, NO_MODEL_EXCHANGE) {
            return refused;
        }
        calls::get_vector::<M>(front_end, c, function, vector, out) as CStatus
    }
}

/// # Safety
/// Arguments as an importer passes them: `n` writable values behind `indicators`.
pub unsafe fn get_event_indicators<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    indicators: *mut Float64,
    n: usize,
) -> CStatus {
    let function = ("fmi3GetEventIndicators", "eventIndicators");
    // SAFETY: forwarded contract.
    unsafe {
        get_vector(
            fmu,
            c,
            function,
            OdeVector::EventIndicators,
            (indicators, n),
        )
    }
}

/// # Safety
/// Arguments as an importer passes them: `n` writable values behind `states`.
pub unsafe fn get_continuous_states<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    states: *mut Float64,
    n: usize,
) -> CStatus {
    let function = ("fmi3GetContinuousStates", "continuousStates");
    // SAFETY: forwarded contract.
    unsafe { get_vector(fmu, c, function, OdeVector::States, (states, n)) }
}

/// # Safety
/// Arguments as an importer passes them: `n` writable values behind `nominals`.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    nominals: *mut Float64,
    n: usize,
) -> CStatus {
    let function = ("fmi3GetNominalsOfContinuousStates", "nominals");
    // SAFETY: forwarded contract.
    unsafe { get_vector(fmu, c, function, OdeVector::Nominals, (nominals, n)) }
}

/// The length of one vector into `*n`, for a Model Exchange instance in any state.
///
/// # Safety
/// `n` NULL or writable; `c` as an importer passes it.
unsafe fn vector_length<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    (function, argument): (&'static str, &'static str),
    vector: OdeVector,
    n: *mut usize,
) -> CStatus {
    // SAFETY: forwarded contract: `n`, checked for NULL, is writable.
    unsafe {
        if let Some(refused) = without_model_exchange(fmu, c, function, NO_MODEL_EXCHANGE) {
            return refused;
        }
        enter(fmu, c, function, |instance| {
            if n.is_null() {
                return Err(format!("{argument} is NULL"));
            }
            instance.allow_model_exchange(machine::VECTOR_LENGTH)?;
            answered(instance.vector_length(vector), |length| *n = length)
        })
    }
}

/// # Safety
/// `n` NULL or writable; `c` as an importer passes it.
pub unsafe fn get_number_of_continuous_states<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    n: *mut usize,
) -> CStatus {
    let function = ("fmi3GetNumberOfContinuousStates", "nContinuousStates");
    // SAFETY: forwarded contract.
    unsafe { vector_length(fmu, c, function, OdeVector::States, n) }
}

/// # Safety
/// `n` NULL or writable; `c` as an importer passes it.
pub unsafe fn get_number_of_event_indicators<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    n: *mut usize,
) -> CStatus {
    let function = ("fmi3GetNumberOfEventIndicators", "nEventIndicators");
    // SAFETY: forwarded contract.
    unsafe { vector_length(fmu, c, function, OdeVector::EventIndicators, n) }
}

/// The table entries of the Float64 arrays `value_references` name; `time` is refused.
fn table_elements<M: Model>(
    fmu: &Fmu<M>,
    value_references: &[ValueReference],
    length: (&str, usize),
) -> Result<Vec<u32>, Refusal> {
    let elements = fmu
        .interface
        .elements::<M>(value_references, BaseType::Real, length, None)?;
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
/// arrays become their elements, then the instance does what FMI 2.0's function does.
///
/// # Safety
/// Arguments as an importer passes them: `n_unknowns` value references behind `unknowns`,
/// `n_knowns` behind `knowns`, `n_seed` values behind `seed` and `n_sensitivity` writable
/// ones behind `sensitivity`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    fmu: &Fmu<M>,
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
        enter(fmu, c, FUNCTION, |instance| {
            instance.allow(machine::DIRECTIONAL_DERIVATIVE)?;
            let unknowns = slice(unknowns, n_unknowns, "unknowns")?;
            let unknowns = table_elements(fmu, unknowns, ("nSensitivity", n_sensitivity))?;
            let knowns = slice(knowns, n_knowns, "knowns")?;
            let knowns = table_elements(fmu, knowns, ("nSeed", n_seed))?;
            let seed = slice(seed, n_seed, "seed")?;
            let sensitivity = slice_mut(sensitivity, n_sensitivity, "sensitivity")?;
            instance.get_directional_derivative((&unknowns, &knowns), seed, sensitivity)
        })
    }
}
