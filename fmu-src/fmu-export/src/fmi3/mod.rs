//! The FMI 3.0 Co-Simulation front end over the same [`Model`], variable table, instance
//! and state machine as the FMI 2.0 one.
//!
//! What differs is only at the surface: a declaration is one FMI 3.0 variable (`x`, a
//! Float64 array of 3, instead of `x[1]`..`x[3]`), value reference 0 is the independent
//! variable `time`, the instantiation token is the fingerprint of the FMI 3.0
//! modelDescription, the log callback is FMI 3.0's and the log lines use FMI 3.0's names.
//! The phases and their masks are the FMI 2.0 ones under FMI 3.0's names (StepComplete is
//! Step Mode; StepFailed, after `terminateSimulation`, is the Reference FMUs'
//! StepDiscarded). One binary exports both front ends (`export_fmi2!` and
//! [`export_fmi3!`](crate::export_fmi3)); each refuses the other's instances.

pub mod exports;
pub mod ffi;
pub mod model_description;
pub mod model_exchange;
pub mod vocabulary;

use crate::instance::guid_hash;
use crate::model::Model;
use crate::variables::{BaseType, Shape, VariableTable};

/// The value reference of `time`, the independent variable FMI 3.0 requires.
pub const TIME_VALUE_REFERENCE: u32 = 0;

/// One FMI 3.0 variable: a declaration of the table, `count` consecutive table entries.
#[derive(Clone, Debug)]
pub struct ArrayVariable {
    pub name: &'static str,
    /// The table index (FMI 2.0 value reference) of the first element.
    pub first: usize,
    pub count: usize,
    pub shape: Shape,
    pub base_type: BaseType,
}

/// The FMI 3.0 view of a model's variable table.
pub struct Interface {
    /// In FMI 3.0 value-reference order from 1 on (0 is `time`).
    pub arrays: Vec<ArrayVariable>,
    pub xml: String,
    /// The instantiation token: the fingerprint of the FMI 3.0 modelDescription.
    pub token: String,
    pub token_hash: u64,
}

/// What an FMI 3.0 value reference names.
#[derive(Clone, Copy, Debug)]
pub enum Resolved<'a> {
    Time,
    Array(&'a ArrayVariable),
}

impl Interface {
    pub fn new<M: Model>(table: &VariableTable<M>) -> Self {
        let mut arrays: Vec<ArrayVariable> = Vec::new();
        for (index, variable) in table.variables().iter().enumerate() {
            match arrays.last_mut() {
                Some(last) if last.name == variable.declared_name => last.count += 1,
                _ => arrays.push(ArrayVariable {
                    name: variable.declared_name,
                    first: index,
                    count: 1,
                    shape: variable.shape,
                    base_type: variable.base_type(),
                }),
            }
        }
        let mut interface = Interface {
            arrays,
            xml: String::new(),
            token: String::new(),
            token_hash: 0,
        };
        let (xml, token) = model_description::model_description::<M>(&interface, table);
        interface.token_hash = guid_hash(&token);
        interface.xml = xml;
        interface.token = token;
        interface
    }

    /// The FMI 3.0 value reference of `arrays[index]`.
    pub fn value_reference(index: usize) -> u32 {
        u32::try_from(index + 1).expect("fewer than 2^32 variables")
    }

    pub fn resolve(&self, value_reference: u32) -> Option<Resolved<'_>> {
        if value_reference == TIME_VALUE_REFERENCE {
            return Some(Resolved::Time);
        }
        self.arrays
            .get(value_reference as usize - 1)
            .map(Resolved::Array)
    }

    /// The FMI 3.0 variable that holds the table entry `table_index` (its FMI 2.0 value
    /// reference): its value reference, the variable and the element's index in it.
    pub fn locate(&self, table_index: u32) -> Option<(u32, &ArrayVariable, usize)> {
        let index = table_index as usize;
        let position = self.arrays.partition_point(|a| a.first + a.count <= index);
        let array = self.arrays.get(position)?;
        Some((Self::value_reference(position), array, index - array.first))
    }

    /// The FMI 3.0 value reference of the variable `name`.
    pub fn value_reference_of(&self, name: &str) -> Option<u32> {
        if name == "time" {
            return Some(TIME_VALUE_REFERENCE);
        }
        self.arrays
            .iter()
            .position(|a| a.name == name)
            .map(Self::value_reference)
    }
}

/// Exports the FMI 3.0 functions for a [`Model`], under their C names, beside the FMI 2.0
/// ones of [`export_fmi2!`](crate::export_fmi2), which must come first in the same module
/// (both front ends share its `FMU`). Every function of `fmi3Functions.h` is exported, as
/// importers resolve them all (FMPy does); those of capabilities the modelDescription does
/// not declare return fmi3Error with a log line that says which declaration.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod fmi3_functions {
            #![allow(non_snake_case)]
            use super::FMU;
            use ::std::ffi::c_char;
            use $crate::fmi3::exports as x;
            use $crate::fmi3::ffi::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                x::get_version()
            }

            $crate::forward_instantiations! {
                fmi3InstantiateCoSimulation => instantiate_co_simulation(instance_name: FmiString, instantiation_token: FmiString, resource_path: FmiString, visible: Boolean, logging_on: Boolean, event_mode_used: Boolean, early_return_allowed: Boolean, required_intermediate_variables: *const ValueReference, n_required_intermediate_variables: usize, instance_environment: InstanceEnvironment, log_message: LogMessageCallback, intermediate_update: IntermediateUpdateCallback) -> Instance;
            }

            $crate::fmi3_instantiations! {
                fmi3InstantiateModelExchange => ModelExchange();
                fmi3InstantiateScheduledExecution => ScheduledExecution(clock_update: ClockUpdateCallback, lock_preemption: PreemptionCallback, unlock_preemption: PreemptionCallback);
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: Instance) {
                // SAFETY: the importer's instance, checked inside.
                unsafe { x::free_instance::<M>(&FMU, instance) }
            }

            $crate::forward_fmi3_functions! {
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

/// For [`export_fmi3!`]: functions that take an instance and pass all of their arguments on.
#[doc(hidden)]
#[macro_export]
macro_rules! forward_fmi3_functions {
    ($($c_name:ident => $function:ident($($argument:ident: $type:ty),*);)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $c_name(instance: Instance, $($argument: $type),*) -> Status {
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
        ) -> Instance {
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
        pub unsafe extern "C" fn $c_name(instance: Instance, $(_: $type),*) -> Status {
            // SAFETY: the importer's instance, checked inside; the rest is not read.
            unsafe { x::unsupported::<M>(&FMU, instance, stringify!($c_name), $capability) }
        }
    )*)*};
}
