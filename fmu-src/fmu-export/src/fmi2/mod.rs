//! The FMI 2.0 front end: Co-Simulation, and Model Exchange for the models that offer it.
//!
//! [`export_fmi2!`](crate::export_fmi2) exports the 44 functions of `fmi2Functions.h` (the
//! 34 of Co-Simulation and the 10 of Model Exchange only) under their C names. Each is one
//! line that calls the plain function of the same name here (`functions.rs`,
//! `model_exchange.rs`, `fmu_state.rs`, `status.rs`), which checks the state and its
//! arguments and calls one method of the core's [`Instance`](crate::core::instance::Instance).
//! A variable's value reference is its index in the table.

pub mod ffi;
mod fmu_state;
mod functions;
pub mod model_description;
mod model_exchange;
mod status;

pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state,
    serialized_fmu_state_size, set_fmu_state,
};
pub use functions::{
    cancel_step, do_step, enter_initialization_mode, exit_initialization_mode, free_instance,
    get_boolean, get_integer, get_real, get_string, get_types_platform, get_version, instantiate,
    reset, set_boolean, set_debug_logging, set_integer, set_real, set_string, setup_experiment,
    terminate,
};
pub use model_exchange::{
    completed_integrator_step, enter_continuous_time_mode, enter_event_mode, get_continuous_states,
    get_derivatives, get_directional_derivative, get_event_indicators,
    get_nominals_of_continuous_states, new_discrete_states, set_continuous_states, set_time,
};
pub use status::{
    get_boolean_status, get_integer_status, get_real_output_derivatives, get_real_status,
    get_status, get_string_status, set_real_input_derivatives,
};

use crate::core::boundary::Identity;
use crate::core::description::check_table;
use crate::core::instance::{FrontEnd, VariableNames};
use crate::core::model::Model;
use crate::core::variables::VariableTable;
use crate::core::words::Words;
use model_description::ModelDescription;

/// FMI 2.0's names of what the core's log lines mention.
pub static WORDS: Words = Words {
    prefix: "fmi2",
    phases: [
        "Instantiated",
        "InitializationMode",
        "StepComplete",
        "StepFailed",
        "Terminated",
        "Error",
        "EventMode",
        "ContinuousTimeMode",
    ],
    statuses: [
        "fmi2OK",
        "fmi2Warning",
        "fmi2Discard",
        "fmi2Error",
        "fmi2Fatal",
        "fmi2Pending",
    ],
    base_types: ["Real", "Integer", "Boolean"],
    boolean_values: "fmi2True (1) nor fmi2False (0)",
    identity: "GUID",
    co_simulation: "fmi2CoSimulation",
    setup_experiment: "fmi2SetupExperiment",
    exit_initialization_mode: "fmi2ExitInitializationMode",
    do_step: "fmi2DoStep",
    terminate: "fmi2Terminate",
    reset: "fmi2Reset",
    free_instance: "fmi2FreeInstance",
    get_fmu_state: "fmi2GetFMUstate",
    set_fmu_state: "fmi2SetFMUstate",
    serialized_fmu_state_size: "fmi2SerializedFMUstateSize",
    serialize_fmu_state: "fmi2SerializeFMUstate",
    deserialize_fmu_state: "fmi2DeSerializeFMUstate",
    fmu_state: "fmi2FMUstate",
    new_discrete_states: "fmi2NewDiscreteStates",
    terminated: "fmi2Terminated",
    state_count: "nx",
    event_indicator_count: "ni",
    states: "x",
    seed: "dvKnown",
    sensitivity: "dvUnknown",
};

/// An FMI 2.0 value reference is the table index: a variable is named with it.
struct TableIndices;

impl VariableNames for TableIndices {
    fn describe(&self, table_index: u32, name: &str) -> String {
        format!("{name} (value reference {table_index})")
    }
}

/// The FMI 2.0 face of a model in a binary: its variable table, its modelDescription and
/// the GUID its instances carry. Built once, on first use.
pub struct Fmu<M: Model> {
    pub table: VariableTable<M>,
    pub description: ModelDescription,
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
        let description = model_description::model_description::<M>(&table);
        let identity = Identity::new(description.guid.clone());
        Fmu {
            table,
            description,
            identity,
        }
    }

    /// What an instance of this front end is given.
    fn front_end(&'static self) -> FrontEnd<M> {
        FrontEnd {
            table: &self.table,
            identity: &self.identity,
            words: &WORDS,
            names: &TableIndices,
        }
    }
}

impl<M: Model> Default for Fmu<M> {
    fn default() -> Self {
        Self::new()
    }
}

/// Exports the FMI 2.0 functions for a [`Model`], under their C names.
///
/// Use it once, in the `cdylib` crate whose library name is the model identifier; beside
/// [`export_fmi3!`](crate::export_fmi3) for the same model if the binary serves both
/// standards. Each function is one call of the plain function of the same name in
/// [`fmi2`](crate::fmi2).
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_functions {
            #![allow(non_snake_case)]
            use ::std::ffi::{c_char, c_int};
            use $crate::core::unload::{StaticFmu, release};
            use $crate::fmi2::{self as f, ffi::*};
            type M = $model;

            static FMU: StaticFmu<f::Fmu<M>> = StaticFmu::new(f::Fmu::new);

            // SAFETY: the loader runs this at unload or exit, after the last FMI call.
            $crate::on_unload!(unsafe { release(&FMU) });

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                f::get_types_platform()
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                f::get_version()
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
                    f::instantiate::<M>(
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
                unsafe { f::free_instance::<M>(&FMU, c) }
            }

            $crate::fmi2_entry_points! {
                fmi2SetupExperiment => setup_experiment(tolerance_defined: Boolean, tolerance: Real, start_time: Real, stop_time_defined: Boolean, stop_time: Real);
                fmi2SetDebugLogging => set_debug_logging(logging_on: Boolean, n_categories: usize, categories: *const FmiString);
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
                fmi2GetFMUstate => get_fmu_state(state: *mut FmuStateHandle);
                fmi2SetFMUstate => set_fmu_state(state: FmuStateHandle);
                fmi2FreeFMUstate => free_fmu_state(state: *mut FmuStateHandle);
                fmi2SerializedFMUstateSize => serialized_fmu_state_size(state: FmuStateHandle, size: *mut usize);
                fmi2SerializeFMUstate => serialize_fmu_state(state: FmuStateHandle, serialized_state: *mut Byte, size: usize);
                fmi2DeSerializeFMUstate => deserialize_fmu_state(serialized_state: *const Byte, size: usize, state: *mut FmuStateHandle);
                fmi2DoStep => do_step(current_communication_point: Real, communication_step_size: Real, no_set_fmu_state_prior_to_current_point: Boolean);
                fmi2CancelStep => cancel_step();
                fmi2GetStatus => get_status(kind: c_int, value: *mut Status);
                fmi2GetRealStatus => get_real_status(kind: c_int, value: *mut Real);
                fmi2GetIntegerStatus => get_integer_status(kind: c_int, value: *mut Integer);
                fmi2GetBooleanStatus => get_boolean_status(kind: c_int, value: *mut Boolean);
                fmi2GetStringStatus => get_string_status(kind: c_int, value: *mut FmiString);
                fmi2GetDirectionalDerivative => get_directional_derivative(unknowns: *const ValueReference, n_unknowns: usize, knowns: *const ValueReference, n_knowns: usize, known_seed: *const Real, unknown_sensitivity: *mut Real);
                fmi2SetRealInputDerivatives => set_real_input_derivatives(vr: *const ValueReference, nvr: usize, order: *const Integer, value: *const Real);
                fmi2GetRealOutputDerivatives => get_real_output_derivatives(vr: *const ValueReference, nvr: usize, order: *const Integer, value: *mut Real);
                // Model Exchange (FMI 2.0, 3.2): refused unless the model offers it.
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
        }
    };
}

/// For [`export_fmi2!`]: the C entry points that take a component, one a line,
/// `fmi2Name => plain_function(arguments after the component);`, each passing its
/// arguments on to `fmi2::plain_function`.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_entry_points {
    ($($(#[$attribute:meta])* $c_name:ident => $function:ident($($argument:ident: $type:ty),*);)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $c_name(c: Component, $($argument: $type),*) -> Status {
            // SAFETY: the importer's arguments, checked inside.
            unsafe { f::$function::<M>(&FMU, c, $($argument),*) }
        }
    )*};
}
