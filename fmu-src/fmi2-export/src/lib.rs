//! A generic FMI 2.0 Co-Simulation export layer.
//!
//! A model implements [`Model`] (its variable table and equations, no C in sight) and one
//! line, `fmi2_export::export_fmu!(MyModel);`, in a `cdylib` crate exports the 34 FMI 2.0 CS
//! functions for it. This crate holds all of the FMI glue: the state machine, argument
//! checks, logging, saved and serialized states, panic containment and the
//! modelDescription.xml writer. It is the only place in the project with `unsafe` code.

pub mod exports;
pub mod ffi;
pub mod instance;
pub mod logging;
pub mod model;
pub mod model_description;
pub mod state;
pub mod unload;
pub mod variables;

pub use exports::Fmu;
pub use model::{DefaultExperiment, Model, ModelInfo, StepOutcome};
pub use variables::{Declaration, Dependencies, Shape, VariableTable};

/// Exports the FMI 2.0 Co-Simulation functions for a [`Model`], under their C names.
///
/// Use it once, in the `cdylib` crate whose library name is the model identifier.
#[macro_export]
macro_rules! export_fmu {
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

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Component,
                logging_on: Boolean,
                n_categories: usize,
                categories: *const FmiString,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::set_debug_logging::<M>(&FMU, c, logging_on, n_categories, categories) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                instance_name: FmiString,
                fmu_type: c_int,
                fmu_guid: FmiString,
                fmu_resource_location: FmiString,
                functions: *const CallbackFunctions,
                visible: Boolean,
                logging_on: Boolean,
            ) -> Component {
                // SAFETY: the importer's arguments, checked inside.
                unsafe {
                    x::instantiate::<M>(
                        &FMU,
                        instance_name,
                        fmu_type,
                        fmu_guid,
                        fmu_resource_location,
                        functions,
                        visible,
                        logging_on,
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
                // SAFETY: the importer's component, checked inside.
                unsafe { x::free_instance::<M>(&FMU, c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Component,
                tolerance_defined: Boolean,
                tolerance: Real,
                start_time: Real,
                stop_time_defined: Boolean,
                stop_time: Real,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe {
                    x::setup_experiment::<M>(
                        &FMU,
                        c,
                        tolerance_defined,
                        tolerance,
                        start_time,
                        stop_time_defined,
                        stop_time,
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> Status {
                // SAFETY: the importer's component, checked inside.
                unsafe { x::enter_initialization_mode::<M>(&FMU, c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> Status {
                // SAFETY: the importer's component, checked inside.
                unsafe { x::exit_initialization_mode::<M>(&FMU, c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Component) -> Status {
                // SAFETY: the importer's component, checked inside.
                unsafe { x::terminate::<M>(&FMU, c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Component) -> Status {
                // SAFETY: the importer's component, checked inside.
                unsafe { x::reset::<M>(&FMU, c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *mut Real,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_real::<M>(&FMU, c, vr, nvr, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *mut Integer,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_integer::<M>(&FMU, c, vr, nvr, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *mut Boolean,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_boolean::<M>(&FMU, c, vr, nvr, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *mut FmiString,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_string::<M>(&FMU, c, vr, nvr, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *const Real,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::set_real::<M>(&FMU, c, vr, nvr, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *const Integer,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::set_integer::<M>(&FMU, c, vr, nvr, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *const Boolean,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::set_boolean::<M>(&FMU, c, vr, nvr, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *const FmiString,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::set_string::<M>(&FMU, c, vr, nvr, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Component,
                state: *mut FmuStateHandle,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_fmu_state::<M>(&FMU, c, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: Component,
                state: FmuStateHandle,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::set_fmu_state::<M>(&FMU, c, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Component,
                state: *mut FmuStateHandle,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::free_fmu_state::<M>(&FMU, c, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Component,
                state: FmuStateHandle,
                size: *mut usize,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::serialized_fmu_state_size::<M>(&FMU, c, state, size) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Component,
                state: FmuStateHandle,
                serialized_state: *mut Byte,
                size: usize,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::serialize_fmu_state::<M>(&FMU, c, state, serialized_state, size) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Component,
                serialized_state: *const Byte,
                size: usize,
                state: *mut FmuStateHandle,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::deserialize_fmu_state::<M>(&FMU, c, serialized_state, size, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Component,
                _unknowns: *const ValueReference,
                _n_unknowns: usize,
                _knowns: *const ValueReference,
                _n_knowns: usize,
                _known_seed: *const Real,
                _unknown_sensitivity: *mut Real,
            ) -> Status {
                // SAFETY: the importer's component, checked inside; the rest is not read.
                unsafe { x::get_directional_derivative::<M>(&FMU, c) }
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
                unsafe { x::set_real_input_derivatives::<M>(&FMU, c) }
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
                unsafe { x::get_real_output_derivatives::<M>(&FMU, c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Component,
                current_communication_point: Real,
                communication_step_size: Real,
                no_set_fmu_state_prior_to_current_point: Boolean,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe {
                    x::do_step::<M>(
                        &FMU,
                        c,
                        current_communication_point,
                        communication_step_size,
                        no_set_fmu_state_prior_to_current_point,
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> Status {
                // SAFETY: the importer's component, checked inside.
                unsafe { x::cancel_step::<M>(&FMU, c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Component,
                kind: c_int,
                value: *mut Status,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_status::<M>(&FMU, c, kind, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Component,
                kind: c_int,
                value: *mut Real,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_real_status::<M>(&FMU, c, kind, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Component,
                kind: c_int,
                value: *mut Integer,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_integer_status::<M>(&FMU, c, kind, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Component,
                kind: c_int,
                value: *mut Boolean,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_boolean_status::<M>(&FMU, c, kind, value) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Component,
                kind: c_int,
                value: *mut FmiString,
            ) -> Status {
                // SAFETY: the importer's arguments, checked inside.
                unsafe { x::get_string_status::<M>(&FMU, c, kind, value) }
            }
        }
    };
}
