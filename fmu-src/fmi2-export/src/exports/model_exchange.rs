//! The C side of the FMI 2.0 Model Exchange functions and of `fmi2GetDirectionalDerivative`.
//! Every FMU exports them (one C API per binary); those of a model without Model Exchange
//! refuse every call, as a Co-Simulation instance does.

use super::{
    StaticFmu, answered, null_argument, refuse, slice, slice_mut, unsupported, with_instance,
};
use crate::ffi::{
    Boolean, Component, EventInfo, FMI2_FALSE, FMI2_TRUE, Real, Status, ValueReference,
};
use crate::instance::OdeVector;
use crate::model::Model;

use super::Unsupported;

fn boolean(value: bool) -> Boolean {
    if value { FMI2_TRUE } else { FMI2_FALSE }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_event_mode<M: Model>(fmu: &StaticFmu<M>, c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe { with_instance(fmu, c, "fmi2EnterEventMode", |i| i.enter_event_mode()) }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_continuous_time_mode<M: Model>(fmu: &StaticFmu<M>, c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, "fmi2EnterContinuousTimeMode", |i| {
            i.enter_continuous_time_mode()
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `event_info` NULL or writable.
pub unsafe fn new_discrete_states<M: Model>(
    fmu: &StaticFmu<M>,
    c: Component,
    event_info: *mut EventInfo,
) -> Status {
    const FUNCTION: &str = "fmi2NewDiscreteStates";
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, FUNCTION, |instance| {
            if event_info.is_null() {
                return refuse(instance, FUNCTION, "eventInfo is NULL");
            }
            answered(instance.new_discrete_states(), |states| {
                // SAFETY: non-NULL, and writable by contract.
                *event_info = EventInfo {
                    terminate_simulation: boolean(states.terminate_simulation),
                    ..EventInfo::default()
                }
            })
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: the two flags NULL or writable.
pub unsafe fn completed_integrator_step<M: Model>(
    fmu: &StaticFmu<M>,
    c: Component,
    _no_set_fmu_state_prior_to_current_point: Boolean,
    enter_event_mode: *mut Boolean,
    terminate_simulation: *mut Boolean,
) -> Status {
    const FUNCTION: &str = "fmi2CompletedIntegratorStep";
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, FUNCTION, |instance| {
            if enter_event_mode.is_null() || terminate_simulation.is_null() {
                return refuse(
                    instance,
                    FUNCTION,
                    "enterEventMode or terminateSimulation is NULL",
                );
            }
            answered(instance.completed_integrator_step(), |step| {
                // SAFETY: both non-NULL, and writable by contract.
                *enter_event_mode = boolean(step.enter_event_mode);
                *terminate_simulation = boolean(step.terminate_simulation);
            })
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn set_time<M: Model>(fmu: &StaticFmu<M>, c: Component, time: Real) -> Status {
    // SAFETY: forwarded contract.
    unsafe { with_instance(fmu, c, "fmi2SetTime", |i| i.set_time(time)) }
}

/// # Safety
/// Arguments as an importer passes them: `nx` values behind `x`.
pub unsafe fn set_continuous_states<M: Model>(
    fmu: &StaticFmu<M>,
    c: Component,
    x: *const Real,
    nx: usize,
) -> Status {
    const FUNCTION: &str = "fmi2SetContinuousStates";
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, FUNCTION, |instance| {
            let Ok(states) = slice(x, nx) else {
                return null_argument(instance, FUNCTION, "x", nx);
            };
            instance.set_continuous_states(states)
        })
    }
}

/// The four functions that fill one vector of the ODE.
macro_rules! vector_functions {
    ($($name:ident($c_name:literal, $argument:literal) => $vector:ident;)*) => {$(
        /// # Safety
        /// Arguments as an importer passes them: `n` writable values behind `values`.
        pub unsafe fn $name<M: Model>(
            fmu: &StaticFmu<M>,
            c: Component,
            values: *mut Real,
            n: usize,
        ) -> Status {
            // SAFETY: forwarded contract.
            unsafe {
                with_instance(fmu, c, $c_name, |instance| {
                    let Ok(out) = slice_mut(values, n) else {
                        return null_argument(instance, $c_name, $argument, n);
                    };
                    instance.get_vector(OdeVector::$vector, out)
                })
            }
        }
    )*};
}

vector_functions! {
    get_continuous_states("fmi2GetContinuousStates", "x") => States;
    get_derivatives("fmi2GetDerivatives", "derivatives") => Derivatives;
    get_nominals_of_continuous_states("fmi2GetNominalsOfContinuousStates", "x_nominal") => Nominals;
    get_event_indicators("fmi2GetEventIndicators", "eventIndicators") => EventIndicators;
}

/// # Safety
/// Arguments as an importer passes them: `n_unknowns` entries behind `unknowns` and
/// `sensitivity`, `n_knowns` behind `knowns` and `seed`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    fmu: &StaticFmu<M>,
    c: Component,
    unknowns: *const ValueReference,
    n_unknowns: usize,
    knowns: *const ValueReference,
    n_knowns: usize,
    seed: *const Real,
    sensitivity: *mut Real,
) -> Status {
    const FUNCTION: &str = "fmi2GetDirectionalDerivative";
    if M::DIRECTIONAL_DERIVATIVE.is_none() {
        // SAFETY: forwarded contract; the other arguments are not read.
        return unsafe { unsupported(fmu, c, &Unsupported::DIRECTIONAL_DERIVATIVE) };
    }
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, FUNCTION, |instance| {
            let Ok(unknowns) = slice(unknowns, n_unknowns) else {
                return null_argument(instance, FUNCTION, "vUnknown_ref", n_unknowns);
            };
            let Ok(knowns) = slice(knowns, n_knowns) else {
                return null_argument(instance, FUNCTION, "vKnown_ref", n_knowns);
            };
            let Ok(seed) = slice(seed, n_knowns) else {
                return null_argument(instance, FUNCTION, "dvKnown", n_knowns);
            };
            let Ok(sensitivity) = slice_mut(sensitivity, n_unknowns) else {
                return null_argument(instance, FUNCTION, "dvUnknown", n_unknowns);
            };
            instance.get_directional_derivative(unknowns, knowns, seed, sensitivity)
        })
    }
}
