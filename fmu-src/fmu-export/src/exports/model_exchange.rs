//! The C side of the FMI 2.0 Model Exchange functions and of `fmi2GetDirectionalDerivative`;
//! the argument checks of those that FMI 3.0 calls alike are shared with its front end.
//! Every FMU exports them (one C API per binary); those of a model without Model Exchange
//! refuse every call, as a Co-Simulation instance does.

use super::{
    StaticFmu, answered, null_argument, refuse, slice, slice_mut, unsupported, with_instance,
};
use crate::ffi::{
    Boolean, Component, EventInfo, FMI2_FALSE, FMI2_TRUE, Real, Status, ValueReference,
};
use crate::instance::{Instance, OdeVector};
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

/// The Model Exchange functions both front ends write alike: each a body over the instance,
/// for the front end's `$with` (runs a body on its instance), component, status and
/// Boolean types and C names. FMI 2.0 uses it here, FMI 3.0 in `fmi3::model_exchange`.
macro_rules! shared_model_exchange_functions {
    (
        $with:ident, $component:ty, $status:ty, $boolean:ty;
        $set_time:literal, $set_states:literal($x:literal), $completed:literal;
        [$states:literal($sa:literal), $derivatives:literal($da:literal),
         $nominals:literal($na:literal), $indicators:literal($ia:literal)]
    ) => {
        /// # Safety
        /// `c` as an importer passes it.
        pub unsafe fn set_time<M: Model>(fmu: &StaticFmu<M>, c: $component, time: f64) -> $status {
            // SAFETY: forwarded contract.
            unsafe { $with(fmu, c, $set_time, |i| i.set_time(time)) }
        }

        /// # Safety
        /// Arguments as an importer passes them: `n` values behind `x`.
        pub unsafe fn set_continuous_states<M: Model>(
            fmu: &StaticFmu<M>,
            c: $component,
            x: *const f64,
            n: usize,
        ) -> $status {
            // SAFETY: forwarded contract.
            unsafe {
                $with(fmu, c, $set_states, |i| {
                    $crate::exports::set_states_from(i, $set_states, $x, x, n)
                })
            }
        }

        /// # Safety
        /// Arguments as an importer passes them: the two flags NULL or writable.
        pub unsafe fn completed_integrator_step<M: Model>(
            fmu: &StaticFmu<M>,
            c: $component,
            _no_set_fmu_state_prior_to_current_point: $boolean,
            enter_event_mode: *mut $boolean,
            terminate_simulation: *mut $boolean,
        ) -> $status {
            // SAFETY: forwarded contract.
            unsafe {
                $with(fmu, c, $completed, |instance| {
                    if enter_event_mode.is_null() || terminate_simulation.is_null() {
                        return $crate::exports::refuse(
                            instance,
                            $completed,
                            "enterEventMode or terminateSimulation is NULL",
                        );
                    }
                    $crate::exports::answered(instance.completed_integrator_step(), |step| {
                        // SAFETY: both non-NULL, and writable by contract.
                        *enter_event_mode = boolean(step.enter_event_mode);
                        *terminate_simulation = boolean(step.terminate_simulation);
                    })
                })
            }
        }

        $crate::exports::shared_model_exchange_functions! {
            @vectors $with, $component, $status;
            get_continuous_states($states, $sa) => States;
            get_derivatives($derivatives, $da) => Derivatives;
            get_nominals_of_continuous_states($nominals, $na) => Nominals;
            get_event_indicators($indicators, $ia) => EventIndicators;
        }
    };
    (
        @vectors $with:ident, $component:ty, $status:ty;
        $($name:ident($c_name:literal, $argument:literal) => $vector:ident;)*
    ) => {
        $(
            /// # Safety
            /// Arguments as an importer passes them: `n` writable values behind `values`.
            pub unsafe fn $name<M: Model>(
                fmu: &StaticFmu<M>,
                c: $component,
                values: *mut f64,
                n: usize,
            ) -> $status {
                use $crate::instance::OdeVector;
                // SAFETY: forwarded contract.
                unsafe {
                    $with(fmu, c, $c_name, |i| {
                        $crate::exports::vector_into(i, $c_name, $argument, OdeVector::$vector, values, n)
                    })
                }
            }
        )*
    };
}
pub(crate) use shared_model_exchange_functions;

shared_model_exchange_functions! {
    with_instance, Component, Status, Boolean;
    "fmi2SetTime", "fmi2SetContinuousStates"("x"), "fmi2CompletedIntegratorStep";
    ["fmi2GetContinuousStates"("x"), "fmi2GetDerivatives"("derivatives"),
     "fmi2GetNominalsOfContinuousStates"("x_nominal"), "fmi2GetEventIndicators"("eventIndicators")]
}

/// `fmi2SetContinuousStates` and `fmi3SetContinuousStates` on their instance; `argument`
/// names `x` in the function's signature.
///
/// # Safety
/// `nx` values behind `x`, or `x` NULL.
pub(crate) unsafe fn set_states_from<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    argument: &str,
    x: *const Real,
    nx: usize,
) -> Status {
    // SAFETY: forwarded contract.
    let Ok(states) = (unsafe { slice(x, nx) }) else {
        return null_argument(instance, function, argument, nx);
    };
    instance.set_continuous_states(states)
}

/// One of the four vectors of the ODE into `n` values behind `values`, for both front ends.
///
/// # Safety
/// `n` writable values behind `values`, or `values` NULL.
pub(crate) unsafe fn vector_into<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    argument: &str,
    vector: OdeVector,
    values: *mut Real,
    n: usize,
) -> Status {
    // SAFETY: forwarded contract.
    let Ok(out) = (unsafe { slice_mut(values, n) }) else {
        return null_argument(instance, function, argument, n);
    };
    instance.get_vector(vector, out)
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
