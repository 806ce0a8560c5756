//! The FMI 3.0 front end: Co-Simulation, and Model Exchange for the models that offer it,
//! over the same core as FMI 2.0.
//!
//! [`export_fmi3!`](crate::export_fmi3) exports every function of `fmi3Functions.h` under its
//! C name. Each is one line that calls the plain function of the same name here
//! (`functions.rs`, `model_exchange.rs`, `fmu_state.rs`), which checks the state and its
//! arguments and calls one method of the core's [`Instance`](crate::core::instance::Instance).
//! What differs from FMI 2.0 is at this surface: a declaration is one FMI 3.0 variable
//! (`interface.rs`), value reference 0 is `time`, the instantiation token is the fingerprint
//! of the FMI 3.0 modelDescription, and the log callback and the words of the log lines are
//! FMI 3.0's.

pub mod ffi;
mod fmu_state;
mod functions;
pub mod interface;
pub mod model_description;
mod model_exchange;

pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state,
    serialized_fmu_state_size, set_fmu_state,
};
pub use functions::{
    OtherInterface, do_step, enter_initialization_mode, exit_initialization_mode, free_instance,
    get_boolean, get_float64, get_int32, get_version, instantiate_co_simulation,
    instantiate_interface, reset, set_boolean, set_debug_logging, set_float64, set_int32,
    terminate, unsupported,
};
pub use interface::{ArrayVariable, Interface, Resolved, TIME_VALUE_REFERENCE};
pub use model_exchange::{
    completed_integrator_step, enter_continuous_time_mode, enter_event_mode, get_continuous_states,
    get_derivatives, get_directional_derivative, get_event_indicators,
    get_nominals_of_continuous_states, get_number_of_continuous_states,
    get_number_of_event_indicators, set_continuous_states, set_time, update_discrete_states,
};

use crate::core::boundary::Identity;
use crate::core::description::check_table;
use crate::core::instance::FrontEnd;
use crate::core::model::Model;
use crate::core::variables::VariableTable;
use crate::core::words::Words;

/// FMI 3.0's names of what the core's log lines mention.
pub static WORDS: Words = Words {
    prefix: "fmi3",
    phases: [
        "Instantiated",
        "InitializationMode",
        "StepMode",
        "StepDiscarded",
        "Terminated",
        "Error",
        "EventMode",
        "ContinuousTimeMode",
    ],
    statuses: [
        "fmi3OK",
        "fmi3Warning",
        "fmi3Discard",
        "fmi3Error",
        "fmi3Fatal",
        "fmi3Pending",
    ],
    base_types: ["Float64", "Int32", "Boolean"],
    boolean_values: "fmi3True (1) nor fmi3False (0)",
    identity: "instantiationToken",
    co_simulation: "fmi3InstantiateCoSimulation",
    setup_experiment: "fmi3EnterInitializationMode",
    exit_initialization_mode: "fmi3ExitInitializationMode",
    do_step: "fmi3DoStep",
    terminate: "fmi3Terminate",
    reset: "fmi3Reset",
    free_instance: "fmi3FreeInstance",
    get_fmu_state: "fmi3GetFMUState",
    set_fmu_state: "fmi3SetFMUState",
    serialized_fmu_state_size: "fmi3SerializedFMUStateSize",
    serialize_fmu_state: "fmi3SerializeFMUState",
    deserialize_fmu_state: "fmi3DeserializeFMUState",
    fmu_state: "fmi3FMUState",
    new_discrete_states: "fmi3UpdateDiscreteStates",
    terminated: "terminateSimulation",
    state_count: "nContinuousStates",
    event_indicator_count: "nEventIndicators",
    states: "continuousStates",
    seed: "seed",
    sensitivity: "sensitivity",
};

/// The FMI 3.0 face of a model in a binary: its variable table, the FMI 3.0 variables over
/// it, its modelDescription and the instantiation token its instances carry. Built once, on
/// first use.
pub struct Fmu<M: Model> {
    pub table: VariableTable<M>,
    pub interface: Interface,
    pub xml: String,
    pub identity: Identity,
}

impl<M: Model> Fmu<M> {
    pub fn new() -> Self {
        let mut table = VariableTable::default();
        M::declare_variables(&mut table);
        if let Err(problem) = check_table(&table) {
            panic!(
                "the variable table of {} is invalid: {problem}",
                M::INFO.model_identifier
            );
        }
        let interface = Interface::new(&table);
        let (xml, token) = model_description::model_description::<M>(&interface, &table);
        Fmu {
            table,
            interface,
            xml,
            identity: Identity::new(token),
        }
    }

    /// What an instance of this front end is given.
    fn front_end(&'static self) -> FrontEnd<M> {
        FrontEnd {
            table: &self.table,
            identity: &self.identity,
            words: &WORDS,
            names: &self.interface,
        }
    }
}

impl<M: Model> Default for Fmu<M> {
    fn default() -> Self {
        Self::new()
    }
}

/// Exports the FMI 3.0 functions for a [`Model`], under their C names; beside
/// [`export_fmi2!`](crate::export_fmi2) for the same model if the binary serves both
/// standards. Every function of `fmi3Functions.h` is exported, as importers resolve them all
/// (FMPy does); those of capabilities the modelDescription does not declare return
/// fmi3Error with a log line that says which declaration. Each function is one call of the
/// plain function of the same name in [`fmi3`](crate::fmi3).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod fmi3_functions {
            #![allow(non_snake_case)]
            use ::std::ffi::c_char;
            use $crate::core::unload::{StaticFmu, release};
            use $crate::fmi3::{self as x, ffi::*};
            type M = $model;

            static FMU: StaticFmu<x::Fmu<M>> = StaticFmu::new(x::Fmu::new);

            // SAFETY: the loader runs this at unload or exit, after the last FMI call.
            $crate::on_unload!(unsafe { release(&FMU) });

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                x::get_version()
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instance_name: FmiString,
                instantiation_token: FmiString,
                resource_path: FmiString,
                visible: Boolean,
                logging_on: Boolean,
                event_mode_used: Boolean,
                early_return_allowed: Boolean,
                required_intermediate_variables: *const ValueReference,
                n_required_intermediate_variables: usize,
                instance_environment: InstanceEnvironment,
                log_message: LogMessageCallback,
                intermediate_update: IntermediateUpdateCallback,
            ) -> InstanceHandle {
                // SAFETY: the importer's arguments, checked inside.
                unsafe {
                    x::instantiate_co_simulation::<M>(
                        &FMU,
                        instance_name,
                        instantiation_token,
                        resource_path,
                        visible,
                        logging_on,
                        event_mode_used,
                        early_return_allowed,
                        (required_intermediate_variables, n_required_intermediate_variables),
                        instance_environment,
                        log_message,
                        intermediate_update,
                    )
                }
            }

            $crate::fmi3_instantiations! {
                fmi3InstantiateModelExchange => ModelExchange();
                fmi3InstantiateScheduledExecution => ScheduledExecution(clock_update: ClockUpdateCallback, lock_preemption: PreemptionCallback, unlock_preemption: PreemptionCallback);
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: InstanceHandle) {
                // SAFETY: the importer's instance, checked inside.
                unsafe { x::free_instance::<M>(&FMU, instance) }
            }

            $crate::fmi3_entry_points! {
                fmi3SetDebugLogging => set_debug_logging(logging_on: Boolean, n_categories: usize, categories: *const FmiString);
                fmi3EnterInitializationMode => enter_initialization_mode(tolerance_defined: Boolean, tolerance: Float64, start_time: Float64, stop_time_defined: Boolean, stop_time: Float64);
                fmi3ExitInitializationMode => exit_initialization_mode();
                fmi3Terminate => terminate();
                fmi3Reset => reset();
                fmi3GetFloat64 => get_float64(vr: *const ValueReference, nvr: usize, values: *mut Float64, n_values: usize);
                fmi3GetInt32 => get_int32(vr: *const ValueReference, nvr: usize, values: *mut Int32, n_values: usize);
                fmi3GetBoolean => get_boolean(vr: *const ValueReference, nvr: usize, values: *mut Boolean, n_values: usize);
                fmi3SetFloat64 => set_float64(vr: *const ValueReference, nvr: usize, values: *const Float64, n_values: usize);
                fmi3SetInt32 => set_int32(vr: *const ValueReference, nvr: usize, values: *const Int32, n_values: usize);
                fmi3SetBoolean => set_boolean(vr: *const ValueReference, nvr: usize, values: *const Boolean, n_values: usize);
                fmi3GetFMUState => get_fmu_state(state: *mut FmuState);
                fmi3SetFMUState => set_fmu_state(state: FmuState);
                fmi3FreeFMUState => free_fmu_state(state: *mut FmuState);
                fmi3SerializedFMUStateSize => serialized_fmu_state_size(state: FmuState, size: *mut usize);
                fmi3SerializeFMUState => serialize_fmu_state(state: FmuState, serialized_state: *mut Byte, size: usize);
                fmi3DeserializeFMUState => deserialize_fmu_state(serialized_state: *const Byte, size: usize, state: *mut FmuState);
                fmi3GetDirectionalDerivative => get_directional_derivative(unknowns: *const ValueReference, n_unknowns: usize, knowns: *const ValueReference, n_knowns: usize, seed: *const Float64, n_seed: usize, sensitivity: *mut Float64, n_sensitivity: usize);
                fmi3EnterEventMode => enter_event_mode();
                fmi3UpdateDiscreteStates => update_discrete_states(discrete_states_need_update: *mut Boolean, terminate_simulation: *mut Boolean, nominals_of_continuous_states_changed: *mut Boolean, values_of_continuous_states_changed: *mut Boolean, next_event_time_defined: *mut Boolean, next_event_time: *mut Float64);
                fmi3EnterContinuousTimeMode => enter_continuous_time_mode();
                fmi3CompletedIntegratorStep => completed_integrator_step(no_set_fmu_state_prior_to_current_point: Boolean, enter_event_mode: *mut Boolean, terminate_simulation: *mut Boolean);
                fmi3SetTime => set_time(time: Float64);
                fmi3SetContinuousStates => set_continuous_states(continuous_states: *const Float64, n_continuous_states: usize);
                fmi3GetContinuousStateDerivatives => get_derivatives(derivatives: *mut Float64, n_continuous_states: usize);
                fmi3GetEventIndicators => get_event_indicators(event_indicators: *mut Float64, n_event_indicators: usize);
                fmi3GetContinuousStates => get_continuous_states(continuous_states: *mut Float64, n_continuous_states: usize);
                fmi3GetNominalsOfContinuousStates => get_nominals_of_continuous_states(nominals: *mut Float64, n_continuous_states: usize);
                fmi3GetNumberOfEventIndicators => get_number_of_event_indicators(n_event_indicators: *mut usize);
                fmi3GetNumberOfContinuousStates => get_number_of_continuous_states(n_continuous_states: *mut usize);
                fmi3DoStep => do_step(current_communication_point: Float64, communication_step_size: Float64, no_set_fmu_state_prior_to_current_point: Boolean, event_handling_needed: *mut Boolean, terminate_simulation: *mut Boolean, early_return: *mut Boolean, last_successful_time: *mut Float64);
            }

            $crate::unsupported_fmi3_functions! {
                "hasEventMode=\"false\"" => {
                    fmi3EnterStepMode();
                }
                "providesEvaluateDiscreteStates=\"false\"" => {
                    fmi3EvaluateDiscreteStates();
                }
                "no variables of this type" => {
                    fmi3GetFloat32(vr: *const ValueReference, nvr: usize, values: *mut f32, n: usize);
                    fmi3GetInt8(vr: *const ValueReference, nvr: usize, values: *mut i8, n: usize);
                    fmi3GetUInt8(vr: *const ValueReference, nvr: usize, values: *mut u8, n: usize);
                    fmi3GetInt16(vr: *const ValueReference, nvr: usize, values: *mut i16, n: usize);
                    fmi3GetUInt16(vr: *const ValueReference, nvr: usize, values: *mut u16, n: usize);
                    fmi3GetUInt32(vr: *const ValueReference, nvr: usize, values: *mut u32, n: usize);
                    fmi3GetInt64(vr: *const ValueReference, nvr: usize, values: *mut i64, n: usize);
                    fmi3GetUInt64(vr: *const ValueReference, nvr: usize, values: *mut u64, n: usize);
                    fmi3GetString(vr: *const ValueReference, nvr: usize, values: *mut FmiString, n: usize);
                    fmi3GetBinary(vr: *const ValueReference, nvr: usize, sizes: *mut usize, values: *mut *const Byte, n: usize);
                    fmi3GetClock(vr: *const ValueReference, nvr: usize, values: *mut Boolean);
                    fmi3SetFloat32(vr: *const ValueReference, nvr: usize, values: *const f32, n: usize);
                    fmi3SetInt8(vr: *const ValueReference, nvr: usize, values: *const i8, n: usize);
                    fmi3SetUInt8(vr: *const ValueReference, nvr: usize, values: *const u8, n: usize);
                    fmi3SetInt16(vr: *const ValueReference, nvr: usize, values: *const i16, n: usize);
                    fmi3SetUInt16(vr: *const ValueReference, nvr: usize, values: *const u16, n: usize);
                    fmi3SetUInt32(vr: *const ValueReference, nvr: usize, values: *const u32, n: usize);
                    fmi3SetInt64(vr: *const ValueReference, nvr: usize, values: *const i64, n: usize);
                    fmi3SetUInt64(vr: *const ValueReference, nvr: usize, values: *const u64, n: usize);
                    fmi3SetString(vr: *const ValueReference, nvr: usize, values: *const FmiString, n: usize);
                    fmi3SetBinary(vr: *const ValueReference, nvr: usize, sizes: *const usize, values: *const *const Byte, n: usize);
                    fmi3SetClock(vr: *const ValueReference, nvr: usize, values: *const Boolean);
                }
                "providesPerElementDependencies=\"false\"" => {
                    fmi3GetNumberOfVariableDependencies(vr: ValueReference, n: *mut usize);
                    fmi3GetVariableDependencies(vr: ValueReference, a: *mut usize, b: *mut ValueReference, c: *mut usize, d: *mut i32, n: usize);
                }
                "providesAdjointDerivatives=\"false\"" => {
                    fmi3GetAdjointDerivative(u: *const ValueReference, nu: usize, k: *const ValueReference, nk: usize, s: *const Float64, ns: usize, r: *mut Float64, nr: usize);
                }
                "no structural parameters" => {
                    fmi3EnterConfigurationMode();
                    fmi3ExitConfigurationMode();
                }
                "no clocks" => {
                    fmi3GetIntervalDecimal(vr: *const ValueReference, nvr: usize, i: *mut Float64, q: *mut i32);
                    fmi3GetIntervalFraction(vr: *const ValueReference, nvr: usize, c: *mut u64, r: *mut u64, q: *mut i32);
                    fmi3GetShiftDecimal(vr: *const ValueReference, nvr: usize, s: *mut Float64);
                    fmi3GetShiftFraction(vr: *const ValueReference, nvr: usize, c: *mut u64, r: *mut u64);
                    fmi3SetIntervalDecimal(vr: *const ValueReference, nvr: usize, i: *const Float64);
                    fmi3SetIntervalFraction(vr: *const ValueReference, nvr: usize, c: *const u64, r: *const u64);
                    fmi3SetShiftDecimal(vr: *const ValueReference, nvr: usize, s: *const Float64);
                    fmi3SetShiftFraction(vr: *const ValueReference, nvr: usize, c: *const u64, r: *const u64);
                    fmi3ActivateModelPartition(clock: ValueReference, time: Float64);
                }
                "maxOutputDerivativeOrder=\"0\"" => {
                    fmi3GetOutputDerivatives(vr: *const ValueReference, nvr: usize, o: *const i32, v: *mut Float64, n: usize);
                }
            }
        }
    };
}

/// For [`export_fmi3!`]: the C entry points that take an instance, one a line,
/// `fmi3Name => plain_function(arguments after the instance);`, each passing its arguments
/// on to `fmi3::plain_function`.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_entry_points {
    ($($c_name:ident => $function:ident($($argument:ident: $type:ty),*);)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $c_name(instance: InstanceHandle, $($argument: $type),*) -> Status {
            // SAFETY: the importer's arguments, checked inside.
            unsafe { x::$function::<M>(&FMU, instance, $($argument),*) }
        }
    )*};
}

/// For [`export_fmi3!`]: the instantiation functions of Model Exchange and Scheduled
/// Execution; after the arguments all three share come those of the interface type, not
/// read (this FMU has no clocks).
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_instantiations {
    ($($c_name:ident => $interface:ident($($argument:ident: $type:ty),*);)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $c_name(
            instance_name: FmiString,
            instantiation_token: FmiString,
            resource_path: FmiString,
            visible: Boolean,
            logging_on: Boolean,
            instance_environment: InstanceEnvironment,
            log_message: LogMessageCallback,
            $(_: $type),*
        ) -> InstanceHandle {
            // SAFETY: the importer's arguments, checked inside.
            unsafe {
                x::instantiate_interface::<M>(
                    &FMU,
                    x::OtherInterface::$interface,
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    instance_environment,
                    log_message,
                )
            }
        }
    )*};
}

/// For [`export_fmi3!`]: functions refused with the declaration that rules them out.
#[doc(hidden)]
#[macro_export]
macro_rules! unsupported_fmi3_functions {
    ($($capability:literal => { $($c_name:ident($($argument:ident: $type:ty),*);)* })*) => {$($(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $c_name(instance: InstanceHandle, $(_: $type),*) -> Status {
            // SAFETY: the importer's instance, checked inside; the rest is not read.
            unsafe { x::unsupported::<M>(&FMU, instance, stringify!($c_name), $capability) }
        }
    )*)*};
}
