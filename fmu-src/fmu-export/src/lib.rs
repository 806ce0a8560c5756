//! A generic FMI 2.0 export layer: Co-Simulation, and Model Exchange for the models that
//! offer it.
//!
//! A model implements [`Model`] (its variable table and equations, no C in sight) and one
//! line, `fmu_export::export_fmi2!(MyModel);`, in a `cdylib` crate exports the 44 FMI 2.0
//! functions (the 34 of CS and the 10 ME-only ones) for it. This crate holds all of the FMI glue: the state machine, argument
//! checks, logging, saved and serialized states, panic containment and the
//! modelDescription.xml writer. It is the only place in the project with `unsafe` code.

pub mod exports;
pub mod ffi;
pub mod fmi3;
pub mod instance;
pub mod logging;
pub mod model;
pub mod model_description;
pub mod state;
pub mod unload;
pub mod variables;

pub use exports::Fmu;
pub use model::{
    ContinuousState, DefaultExperiment, DirectionalDerivative, Model, ModelExchange, ModelInfo,
    StepOutcome,
};
pub use variables::{Declaration, Dependencies, Shape, VariableTable};

/// Exports the FMI 2.0 functions for a [`Model`], under their C names.
///
/// Use it once, in the `cdylib` crate whose library name is the model identifier.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        static FMU: $crate::exports::StaticFmu<$model> = $crate::exports::StaticFmu::new();

        // SAFETY: the loader runs this at unload or exit, after the last FMI call.
        $crate::on_unload!(unsafe { $crate::unload::release::<$model>(&FMU) });

        mod fmi2_functions {
            #![allow(non_snake_case)]
            use super::FMU;
            use ::std::ffi::{c_char, c_int};
            use $crate::exports as x;
            use $crate::ffi::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                x::get_types_platform()
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                x::get_version()
            }

            $crate::forward_instantiations! {
                fmi2Instantiate => instantiate(instance_name: FmiString, fmu_type: c_int, fmu_guid: FmiString, fmu_resource_location: FmiString, functions: *const CallbackFunctions, visible: Boolean, logging_on: Boolean) -> Component;
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
                // SAFETY: the importer's component, checked inside.
                unsafe { x::free_instance::<M>(&FMU, c) }
            }

            $crate::forward_fmi2_functions! {
                fmi2SetupExperiment => setup_experiment(tolerance_defined: Boolean, tolerance: Real, start_time: Real, stop_time_defined: Boolean, stop_time: Real);
                fmi2SetDebugLogging => set_debug_logging_of[Fmi2](logging_on: Boolean, n_categories: usize, categories: *const FmiString);
                fmi2EnterInitializationMode => enter_initialization_mode();
                fmi2ExitInitializationMode => exit_initialization_mode();
                fmi2Terminate => terminate();
                fmi2Reset => reset();
                fmi2GetReal => get_real(vr: *const ValueReference, nvr: usize, value: *mut Real);
                fmi2GetInteger => get_integer(vr: *const ValueReference, nvr: usize, value: *mut Integer);
                fmi2GetBoolean => get_boolean(vr: *const ValueReference, nvr: usize, value: *mut Boolean);
                fmi2GetString => get_string(vr: *const ValueReference, nvr: usize, value: *mut FmiString);
                fmi2SetReal => set_real(vr: *const ValueReference, nvr: usize, value: *const Real);
                fmi2SetInteger => set_integer(vr: *const ValueReference, nvr: usize, value: *const Integer);
                fmi2SetBoolean => set_boolean(vr: *const ValueReference, nvr: usize, value: *const Boolean);
                fmi2SetString => set_string(vr: *const ValueReference, nvr: usize, value: *const FmiString);
                fmi2GetFMUstate => get_fmu_state_of[Fmi2](state: *mut FmuStateHandle);
                fmi2SetFMUstate => set_fmu_state_of[Fmi2](state: FmuStateHandle);
                fmi2FreeFMUstate => free_fmu_state_of[Fmi2](state: *mut FmuStateHandle);
                fmi2SerializedFMUstateSize => serialized_fmu_state_size_of[Fmi2](state: FmuStateHandle, size: *mut usize);
                fmi2SerializeFMUstate => serialize_fmu_state_of[Fmi2](state: FmuStateHandle, serialized_state: *mut Byte, size: usize);
                fmi2DeSerializeFMUstate => deserialize_fmu_state_of[Fmi2](serialized_state: *const Byte, size: usize, state: *mut FmuStateHandle);
                fmi2DoStep => do_step(current_communication_point: Real, communication_step_size: Real, no_set_fmu_state_prior_to_current_point: Boolean);
                fmi2CancelStep => cancel_step();
                fmi2GetStatus => get_status(kind: c_int, value: *mut Status);
                fmi2GetRealStatus => get_real_status(kind: c_int, value: *mut Real);
                fmi2GetIntegerStatus => get_integer_status(kind: c_int, value: *mut Integer);
                fmi2GetBooleanStatus => get_boolean_status(kind: c_int, value: *mut Boolean);
                fmi2GetStringStatus => get_string_status(kind: c_int, value: *mut FmiString);
                fmi2GetDirectionalDerivative => get_directional_derivative(unknowns: *const ValueReference, n_unknowns: usize, knowns: *const ValueReference, n_knowns: usize, known_seed: *const Real, unknown_sensitivity: *mut Real);
            }

            // Model Exchange (FMI 2.0, 3.2): refused unless the model offers it.
            $crate::forward_fmi2_functions! {
                fmi2EnterEventMode => enter_event_mode();
                fmi2NewDiscreteStates => new_discrete_states(event_info: *mut EventInfo);
                fmi2EnterContinuousTimeMode => enter_continuous_time_mode();
                fmi2CompletedIntegratorStep => completed_integrator_step(no_set_fmu_state_prior_to_current_point: Boolean, enter_event_mode: *mut Boolean, terminate_simulation: *mut Boolean);
                fmi2SetTime => set_time(time: Real);
                fmi2SetContinuousStates => set_continuous_states(x: *const Real, nx: usize);
                fmi2GetDerivatives => get_derivatives(derivatives: *mut Real, nx: usize);
                fmi2GetEventIndicators => get_event_indicators(event_indicators: *mut Real, ni: usize);
                fmi2GetContinuousStates => get_continuous_states(x: *mut Real, nx: usize);
                fmi2GetNominalsOfContinuousStates => get_nominals_of_continuous_states(x_nominal: *mut Real, nx: usize);
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _nvr: usize,
                _order: *const Integer,
                _value: *const Real,
            ) -> Status {
                // SAFETY: the importer's component, checked inside; the rest is not read.
                unsafe { x::unsupported::<M>(&FMU, c, &x::Unsupported::REAL_INPUT_DERIVATIVES) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _nvr: usize,
                _order: *const Integer,
                _value: *mut Real,
            ) -> Status {
                // SAFETY: the importer's component, checked inside; the rest is not read.
                unsafe { x::unsupported::<M>(&FMU, c, &x::Unsupported::REAL_OUTPUT_DERIVATIVES) }
            }
        }
    };
}

/// For [`export_fmi2!`] and [`export_fmi3!`]: the instantiation functions, which pass all of
/// their arguments on, after the `FMU`, one a line, `fmiName => exports_function(arguments) -> Return;`.
#[doc(hidden)]
#[macro_export]
macro_rules! forward_instantiations {
    ($($c_name:ident => $function:ident($($argument:ident: $type:ty),*) -> $return:ty;)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $c_name($($argument: $type),*) -> $return {
            // SAFETY: the importer's arguments, checked inside.
            unsafe { x::$function::<M>(&FMU, $($argument),*) }
        }
    )*};
}

/// For [`export_fmi2!`]: the FMI functions that take a component and pass all of their
/// arguments on, one a line, `fmi2Name => exports_function(arguments after the component);`,
/// or `fmi2Name => exports_function_of[Fmi2](...)` for a function that serves both front
/// ends and is told which one calls.
#[doc(hidden)]
#[macro_export]
macro_rules! forward_fmi2_functions {
    ($($c_name:ident => $function:ident $([$front_end:ident])? ($($argument:ident: $type:ty),*);)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $c_name(c: Component, $($argument: $type),*) -> Status {
            // SAFETY: the importer's arguments, checked inside.
            unsafe { x::$function::<M>(&FMU, $(x::FrontEnd::$front_end,)? c, $($argument),*) }
        }
    )*};
}
