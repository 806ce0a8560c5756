//! The FMI 2.0 Model Exchange functions (FMI 2.0, 3.2) and `fmi2GetDirectionalDerivative`.
//! Every FMU exports them (one C API per binary); those of a model without Model Exchange
//! refuse every call, as a Co-Simulation instance does.

use super::ffi::{
    Boolean, Component, EventInfo, FMI2_FALSE, FMI2_TRUE, Real, Status, ValueReference,
};
use super::functions::enter;
use super::{Fmu, WORDS};
use crate::core::boundary::{answered, slice, slice_mut};
use crate::core::calls;
use crate::core::instance::OdeVector;
use crate::core::machine;
use crate::core::model::Model;

fn boolean(value: bool) -> Boolean {
    if value { FMI2_TRUE } else { FMI2_FALSE }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_event_mode<M: Model>(fmu: &Fmu<M>, c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2EnterEventMode", |instance| {
            instance.trace(|| "fmi2EnterEventMode()".to_owned());
            instance.allow_model_exchange(machine::ENTER_EVENT_MODE)?;
            instance.enter_event_mode()
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `event_info` NULL or writable.
pub unsafe fn new_discrete_states<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    event_info: *mut EventInfo,
) -> Status {
    // SAFETY: forwarded contract: `event_info`, checked for NULL, is writable.
    unsafe {
        enter(fmu, c, "fmi2NewDiscreteStates", |instance| {
            if event_info.is_null() {
                return Err("eventInfo is NULL".to_owned());
            }
            instance.trace(|| "fmi2NewDiscreteStates()".to_owned());
            instance.allow_model_exchange(machine::NEW_DISCRETE_STATES)?;
            answered(instance.new_discrete_states(), |terminate| {
                *event_info = EventInfo {
                    terminate_simulation: boolean(terminate),
                    ..EventInfo::default()
                }
            })
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_continuous_time_mode<M: Model>(fmu: &Fmu<M>, c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2EnterContinuousTimeMode", |instance| {
            instance.trace(|| "fmi2EnterContinuousTimeMode()".to_owned());
            instance.allow_model_exchange(machine::ENTER_CONTINUOUS_TIME_MODE)?;
            instance.enter_continuous_time_mode()
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: the two flags NULL or writable.
pub unsafe fn completed_integrator_step<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    _no_set_fmu_state_prior_to_current_point: Boolean,
    enter_event_mode: *mut Boolean,
    terminate_simulation: *mut Boolean,
) -> Status {
    // SAFETY: forwarded contract: both flags, checked for NULL, are writable.
    unsafe {
        enter(fmu, c, "fmi2CompletedIntegratorStep", |instance| {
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
pub unsafe fn set_time<M: Model>(fmu: &Fmu<M>, c: Component, time: Real) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    // SAFETY: forwarded contract.
    unsafe { calls::set_time::<M>(front_end, c, "fmi2SetTime", time) }
}

/// # Safety
/// Arguments as an importer passes them: `nx` values behind `x`.
pub unsafe fn set_continuous_states<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    x: *const Real,
    nx: usize,
) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    let function = ("fmi2SetContinuousStates", "x");
    // SAFETY: forwarded contract.
    unsafe { calls::set_continuous_states::<M>(front_end, c, function, x, nx) }
}

/// # Safety
/// Arguments as an importer passes them: `nx` writable values behind `derivatives`.
pub unsafe fn get_derivatives<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    derivatives: *mut Real,
    nx: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2GetDerivatives", |instance| {
            let out = slice_mut(derivatives, nx, "derivatives")?;
            instance.allow_model_exchange(machine::GET_DERIVATIVES)?;
            instance.get_vector(OdeVector::Derivatives, out)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `ni` writable values behind `event_indicators`.
pub unsafe fn get_event_indicators<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    event_indicators: *mut Real,
    ni: usize,
) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    let function = ("fmi2GetEventIndicators", "eventIndicators");
    let vector = OdeVector::EventIndicators;
    // SAFETY: forwarded contract.
    unsafe { calls::get_vector::<M>(front_end, c, function, vector, (event_indicators, ni)) }
}

/// # Safety
/// Arguments as an importer passes them: `nx` writable values behind `x`.
pub unsafe fn get_continuous_states<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    x: *mut Real,
    nx: usize,
) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    let function = ("fmi2GetContinuousStates", "x");
    // SAFETY: forwarded contract.
    unsafe { calls::get_vector::<M>(front_end, c, function, OdeVector::States, (x, nx)) }
}

/// # Safety
/// Arguments as an importer passes them: `nx` writable values behind `x_nominal`.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    x_nominal: *mut Real,
    nx: usize,
) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    let function = ("fmi2GetNominalsOfContinuousStates", "x_nominal");
    let vector = OdeVector::Nominals;
    // SAFETY: forwarded contract.
    unsafe { calls::get_vector::<M>(front_end, c, function, vector, (x_nominal, nx)) }
}

/// # Safety
/// Arguments as an importer passes them: `n_unknowns` entries behind `unknowns` and
/// `sensitivity`, `n_knowns` behind `knowns` and `seed`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    unknowns: *const ValueReference,
    n_unknowns: usize,
    knowns: *const ValueReference,
    n_knowns: usize,
    seed: *const Real,
    sensitivity: *mut Real,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2GetDirectionalDerivative", |instance| {
            if M::DIRECTIONAL_DERIVATIVE.is_none() {
                instance.allow(machine::DIRECTIONAL_DERIVATIVE)?;
                return instance.unsupported("providesDirectionalDerivative=\"false\"");
            }
            let unknowns = slice(unknowns, n_unknowns, "vUnknown_ref")?;
            let knowns = slice(knowns, n_knowns, "vKnown_ref")?;
            let seed = slice(seed, n_knowns, "dvKnown")?;
            let sensitivity = slice_mut(sensitivity, n_unknowns, "dvUnknown")?;
            instance.allow(machine::DIRECTIONAL_DERIVATIVE)?;
            instance.get_directional_derivative((unknowns, knowns), seed, sensitivity)
        })
    }
}
