//! The C side of the FMI 3.0 front end: every fmi3 function as a generic Rust function over a
//! [`Model`], instantiated under its C name by [`export_fmi3!`](crate::export_fmi3). Array
//! value references become the table's scalar entries here (`nValues` checked), and then
//! the shared instance does the rest, with the same checks as for FMI 2.0.

use std::ffi::{c_char, c_int};

use super::ffi::{
    Boolean, FMI3_FALSE, FMI3_TRUE, Float64, FmiString, FmuState, Instance as C,
    InstanceEnvironment, Int32, IntermediateUpdateCallback, LogMessageCallback, Status as CStatus,
    ValueReference,
};
pub use super::model_exchange::{
    completed_integrator_step, enter_continuous_time_mode, enter_event_mode, get_continuous_states,
    get_derivatives, get_directional_derivative, get_event_indicators,
    get_nominals_of_continuous_states, get_number_of_continuous_states,
    get_number_of_event_indicators, set_continuous_states, set_time, update_discrete_states,
};
use super::{Interface, Resolved};
use crate::exports::{
    self as x, FrontEnd, Instantiation, StaticFmu, catch_panic, install_panic_hook, null_argument,
    refuse, slice, slice_mut, string, with_instance_of,
};
use crate::ffi::Status;
use crate::instance::{Instance, Mask, instance_name, masks};
use crate::logging::{Callback, Category, Logger};
use crate::model::Model;
use crate::state::Phase;
use crate::variables::BaseType;

fn status(status: Status) -> CStatus {
    status as CStatus
}

fn logger(
    callback: LogMessageCallback,
    environment: InstanceEnvironment,
    name: &str,
    logging_on: bool,
) -> Logger {
    Logger::with_callback(
        Callback::Fmi3(callback),
        environment,
        instance_name(name).unwrap_or_default(),
        logging_on,
    )
}

/// # Safety
/// Runs a function body on the FMI 3.0 instance behind `c`; `c` as an importer passes it.
pub(super) unsafe fn with_instance<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> CStatus {
    // SAFETY: forwarded contract.
    status(unsafe { with_instance_of(fmu, FrontEnd::Fmi3, c, function, body) })
}

pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// Arguments as `fmi3InstantiateCoSimulation` receives them from an importer.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    fmu: &'static StaticFmu<M>,
    name: FmiString,
    token: FmiString,
    _resource_path: FmiString,
    _visible: Boolean,
    logging_on: Boolean,
    event_mode_used: Boolean,
    _early_return_allowed: Boolean,
    _required_intermediate_variables: *const ValueReference,
    n_required_intermediate_variables: usize,
    environment: InstanceEnvironment,
    log_message: LogMessageCallback,
    _intermediate_update: IntermediateUpdateCallback,
) -> C {
    let refusal = if event_mode_used != FMI3_FALSE {
        Some("eventModeUsed = true, but this FMU has no Event Mode (hasEventMode=\"false\"): instantiate it with eventModeUsed = false".to_owned())
    } else if n_required_intermediate_variables != 0 {
        Some(format!(
            "{n_required_intermediate_variables} requiredIntermediateVariables, but this FMU provides no intermediate updates \
             (providesIntermediateUpdate=\"false\"): pass none"
        ))
    } else {
        None
    };
    const FUNCTION: &str = "fmi3InstantiateCoSimulation";
    let (strings, logging) = ((name, token), (logging_on, (environment, log_message)));
    // SAFETY: forwarded contract.
    unsafe { instantiate(fmu, FUNCTION, strings, logging, refusal, false) }
}

/// The interface types instantiated by a function of their own besides Co-Simulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OtherInterface {
    ModelExchange,
    ScheduledExecution,
}

/// `fmi3InstantiateModelExchange` (refused for a model without Model Exchange) and
/// `fmi3InstantiateScheduledExecution` (always refused).
///
/// # Safety
/// Arguments as the function receives them from an importer.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_interface<M: Model>(
    fmu: &'static StaticFmu<M>,
    interface: OtherInterface,
    name: FmiString,
    token: FmiString,
    _resource_path: FmiString,
    _visible: Boolean,
    logging_on: Boolean,
    environment: InstanceEnvironment,
    log_message: LogMessageCallback,
) -> C {
    let (function, interface_name) = match interface {
        OtherInterface::ModelExchange => ("fmi3InstantiateModelExchange", "Model Exchange"),
        OtherInterface::ScheduledExecution => {
            ("fmi3InstantiateScheduledExecution", "Scheduled Execution")
        }
    };
    if interface == OtherInterface::ScheduledExecution || M::MODEL_EXCHANGE.is_none() {
        // SAFETY: forwarded contract.
        return unsafe {
            instantiate_other::<M>(
                function,
                interface_name,
                name,
                logging_on,
                environment,
                log_message,
            )
        };
    }
    let (strings, logging) = ((name, token), (logging_on, (environment, log_message)));
    // SAFETY: forwarded contract.
    unsafe { instantiate(fmu, function, strings, logging, None, true) }
}

/// A new instance, or NULL with a log line: for an unusable name, the interface type's
/// `refusal`, or an instantiation token of another build.
///
/// # Safety
/// `name` and `token` NULL or NUL-terminated.
unsafe fn instantiate<M: Model>(
    fmu: &'static StaticFmu<M>,
    function: &'static str,
    (name, token): (FmiString, FmiString),
    (logging_on, (environment, log_message)): (Boolean, (InstanceEnvironment, LogMessageCallback)),
    refusal: Option<String>,
    model_exchange: bool,
) -> C {
    install_panic_hook();
    // SAFETY: the importer passes NUL-terminated strings or NULL.
    let (name_text, token_text) = unsafe { (string(name), string(token)) };
    let logging_on = logging_on != FMI3_FALSE;
    let outcome = catch_panic(|| {
        let instantiation = Instantiation {
            function,
            logger: |text: &str| logger(log_message, environment, text, logging_on),
        };
        let Some(name) = instantiation.name(name_text) else {
            return std::ptr::null_mut();
        };
        if let Some(message) = refusal {
            return instantiation.refuse(name, message);
        }
        let fmu: &'static crate::exports::Fmu<M> = fmu;
        let expected = fmu.fmi3.token.as_str();
        let identity = (("instantiationToken", token_text), ("token", expected));
        let fmi2_token = ", or the token of the FMI 2.0 modelDescription was passed";
        if let Some(refused) = instantiation.other_build(name, identity, fmi2_token) {
            return refused;
        }
        let mut instance = Box::new(Instance::new(
            &fmu.table,
            expected,
            logger(log_message, environment, name, logging_on),
        ));
        instance.set_fmi3(&fmu.fmi3);
        if model_exchange {
            instance.set_model_exchange();
        }
        instance.trace(|| format!("{function}(instanceName={name:?}, loggingOn={logging_on})"));
        crate::unload::instance_created();
        Box::into_raw(instance) as C
    });
    outcome.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateScheduledExecution`, and `fmi3InstantiateModelExchange` of a model
/// without Model Exchange: refused with a log line through the importer's callback.
///
/// # Safety
/// `name` NULL or NUL-terminated.
pub unsafe fn instantiate_other<M: Model>(
    function: &str,
    interface: &str,
    name: FmiString,
    logging_on: Boolean,
    environment: InstanceEnvironment,
    log_message: LogMessageCallback,
) -> C {
    // SAFETY: the importer passes a NUL-terminated string or NULL.
    let name = unsafe { string(name) }.unwrap_or("");
    let (offered, how) = if M::MODEL_EXCHANGE.is_some() {
        (
            "Co-Simulation and Model Exchange",
            "fmi3InstantiateCoSimulation or fmi3InstantiateModelExchange",
        )
    } else {
        ("Co-Simulation", "fmi3InstantiateCoSimulation")
    };
    let _ = catch_panic(|| {
        logger(log_message, environment, name, logging_on != FMI3_FALSE).log(
            Status::Error,
            Category::StatusError,
            &format!(
                "{function}: {} is an FMI 3.0 {offered} FMU only, not {interface}: instantiate it with {how}",
                M::INFO.model_identifier
            ),
        );
    });
    std::ptr::null_mut()
}

/// # Safety
/// `c` as an importer passes it; it must not be used afterwards.
pub unsafe fn free_instance<M: Model>(fmu: &StaticFmu<M>, c: C) {
    // SAFETY: forwarded contract.
    unsafe { x::free_instance_of(fmu, FrontEnd::Fmi3, c) }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn set_debug_logging<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    logging_on: Boolean,
    n_categories: usize,
    categories: *const FmiString,
) -> CStatus {
    let on = c_int::from(logging_on != FMI3_FALSE);
    // SAFETY: forwarded contract.
    status(unsafe { x::set_debug_logging_of(fmu, FrontEnd::Fmi3, c, on, n_categories, categories) })
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn enter_initialization_mode<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    tolerance_defined: Boolean,
    tolerance: Float64,
    start_time: Float64,
    stop_time_defined: Boolean,
    stop_time: Float64,
) -> CStatus {
    let tolerance = (tolerance_defined != FMI3_FALSE).then_some(tolerance);
    let stop_time = (stop_time_defined != FMI3_FALSE).then_some(stop_time);
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(
            fmu,
            c,
            "fmi3EnterInitializationMode",
            |instance| match instance.setup_experiment(tolerance, start_time, stop_time) {
                Status::Ok => instance.enter_initialization_mode(),
                refused => refused,
            },
        )
    }
}

macro_rules! simple_calls {
    ($($name:ident => $c_name:literal, $method:ident;)*) => {$(
        /// # Safety
        /// `c` as an importer passes it.
        pub unsafe fn $name<M: Model>(fmu: &StaticFmu<M>, c: C) -> CStatus {
            // SAFETY: forwarded contract.
            unsafe { with_instance(fmu, c, $c_name, |i| i.$method()) }
        }
    )*};
}

simple_calls! {
    exit_initialization_mode => "fmi3ExitInitializationMode", exit_initialization_mode;
    terminate => "fmi3Terminate", terminate;
    reset => "fmi3Reset", reset;
}

/// A function of a capability this FMU declares it does not have: refused in every state
/// with a log line naming the declaration.
///
/// # Safety
/// `c` as an importer passes it; no other argument is read.
pub unsafe fn unsupported<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    function: &'static str,
    capability: &'static str,
) -> CStatus {
    // Every state: an unsupported function is not a state error.
    const ANY_STATE: Mask = masks::FMU_STATE;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, function, |instance| {
            instance.unsupported(function, ANY_STATE, capability)
        })
    }
}

/// The table entries behind FMI 3.0 value references of type `expected`, `None` for `time`.
/// `Err` when a reference is unknown or of another type, when `time` is written, or when
/// `n_values` is not the references' total element count.
pub(super) fn expand<M: Model>(
    interface: &Interface,
    function: &str,
    value_references: &[ValueReference],
    expected: BaseType,
    (length_name, n_values): (&str, usize),
    writing: bool,
) -> Result<Vec<Option<u32>>, String> {
    let mut elements = Vec::with_capacity(n_values);
    for &vr in value_references {
        match interface.resolve(vr) {
            None => {
                return Err(format!(
                    "value reference {vr} is unknown: {} has value references 0 to {}",
                    M::INFO.model_identifier,
                    interface.arrays.len()
                ));
            }
            Some(Resolved::Time) if expected != BaseType::Real => {
                return Err(format!(
                    "value reference {vr} is time, of type Float64: use fmi3GetFloat64"
                ));
            }
            Some(Resolved::Time) if writing => {
                return Err(format!(
                    "value reference {vr} is time, the independent variable: it starts at fmi3EnterInitializationMode's \
                     startTime and advances with fmi3DoStep; {function} cannot set it"
                ));
            }
            Some(Resolved::Time) => elements.push(None),
            Some(Resolved::Array(array)) if array.base_type != expected => {
                let actual = super::model_description::type_name(array.base_type);
                return Err(format!(
                    "value reference {vr} is {} of type {actual}, not {}: use fmi3Get{actual}/fmi3Set{actual}",
                    array.name,
                    super::model_description::type_name(expected)
                ));
            }
            Some(Resolved::Array(array)) => {
                elements.extend((array.first..array.first + array.count).map(|i| Some(i as u32)))
            }
        }
    }
    if elements.len() != n_values {
        return Err(format!(
            "{length_name} = {n_values}, but the {} value references name {} values (an array counts all of its elements)",
            value_references.len(),
            elements.len()
        ));
    }
    Ok(elements)
}

/// The state check of a value function, before its arguments are looked at (as in FMI 2.0).
pub(super) fn state_allows<M: Model>(
    instance: &mut Instance<M>,
    function: &str,
    mask: Mask,
) -> Status {
    instance.call(function, mask, |_| Ok(Status::Ok))
}

/// The arguments of one fmi3Get* or fmi3Set* call after the instance: `function`, of type
/// `expected`, `nvr` value references behind `vr` and `n_values` values behind `values`
/// (`*mut` for a getter, `*const` for a setter).
struct ValuesCall<P> {
    function: &'static str,
    expected: BaseType,
    vr: *const ValueReference,
    nvr: usize,
    values: P,
    n_values: usize,
}

/// Runs `body` on the instance after what every fmi3Get* and fmi3Set* (writing or not)
/// checks first, in this order: the state, the value references, the values (`slice` makes
/// them a slice) and the table entries the references name. `body` gets those entries
/// (`None` for `time`), the table value references among them and the values.
///
/// # Safety
/// `c` as an importer passes it, `call.nvr` value references behind `call.vr`.
unsafe fn with_elements<M: Model, P: Copy, V>(
    fmu: &StaticFmu<M>,
    c: C,
    (call, writing): (&ValuesCall<P>, bool),
    slice_values: impl FnOnce(P, usize) -> Result<V, ()>,
    body: impl FnOnce(&mut Instance<M>, &[Option<u32>], &[u32], V) -> Status,
) -> CStatus {
    let (function, n_values) = (call.function, call.n_values);
    let mask = if writing {
        masks::SET_VALUES
    } else {
        masks::GET_VALUES
    };
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, function, |instance| {
            if state_allows(instance, function, mask) != Status::Ok {
                return Status::Error;
            }
            let Ok(vr) = slice(call.vr, call.nvr) else {
                return null_argument(instance, function, "valueReferences", call.nvr);
            };
            let Ok(values) = slice_values(call.values, n_values) else {
                return null_argument(instance, function, "values", n_values);
            };
            let length = ("nValues", n_values);
            match expand::<M>(&fmu.fmi3, function, vr, call.expected, length, writing) {
                Ok(elements) => {
                    let table_vrs: Vec<u32> = elements.iter().flatten().copied().collect();
                    body(instance, &elements, &table_vrs, values)
                }
                Err(message) => refuse(instance, function, &message),
            }
        })
    }
}

/// Reads values of one type: the shared instance reads the table entries, `time` is added.
///
/// # Safety
/// Arguments as an importer passes them.
unsafe fn get_values<M: Model, T: Copy + Default, U>(
    fmu: &StaticFmu<M>,
    c: C,
    call: ValuesCall<*mut U>,
    time: impl Fn(f64) -> U,
    read: impl Fn(&mut Instance<M>, &[u32], &mut [T]) -> Status,
    convert: impl Fn(T) -> U,
) -> CStatus {
    let read_into = |instance: &mut Instance<M>,
                     elements: &[Option<u32>],
                     table_vrs: &[u32],
                     values: &mut [U]| {
        let mut read_values = vec![T::default(); table_vrs.len()];
        let result = read(instance, table_vrs, &mut read_values);
        if result > Status::Warning {
            return result;
        }
        let mut read_values = read_values.into_iter();
        for (element, value) in elements.iter().zip(values.iter_mut()) {
            *value = match element {
                None => time(instance.time()),
                Some(_) => convert(read_values.next().expect("one value per table entry")),
            };
        }
        result
    };
    // SAFETY: forwarded contract (`n_values` writable values behind `values`).
    let slots = |values, n_values| unsafe { slice_mut(values, n_values) };
    // SAFETY: forwarded contract.
    unsafe { with_elements(fmu, c, (&call, false), slots, read_into) }
}

/// Writes values of one type; `convert` refuses a C value before anything is written.
///
/// # Safety
/// Arguments as an importer passes them.
unsafe fn set_values<M: Model, T: Copy, U: Copy>(
    fmu: &StaticFmu<M>,
    c: C,
    call: ValuesCall<*const U>,
    convert: impl Fn(usize, U) -> Result<T, String>,
    write: impl Fn(&mut Instance<M>, &[u32], &[T]) -> Status,
) -> CStatus {
    let function = call.function;
    let write_from =
        |instance: &mut Instance<M>, _: &[Option<u32>], table_vrs: &[u32], values: &[U]| {
            let mut converted = Vec::with_capacity(values.len());
            for (i, &value) in values.iter().enumerate() {
                match convert(i, value) {
                    Ok(value) => converted.push(value),
                    Err(message) => return refuse(instance, function, &message),
                }
            }
            write(instance, table_vrs, &converted)
        };
    // SAFETY: forwarded contract (`n_values` readable values behind `values`).
    let slots = |values, n_values| unsafe { slice(values, n_values) };
    // SAFETY: forwarded contract.
    unsafe { with_elements(fmu, c, (&call, true), slots, write_from) }
}

/// The typed fmi3Get* and fmi3Set*: each [`get_values`] or [`set_values`] for one type,
/// with how `time` is read (getters) and how a value is converted.
macro_rules! typed_values {
    ($($function:ident: $via:ident($c_name:literal, $base_type:expr, $pointer:ty, $($how:expr),+ $(,)?);)*) => {$(
        /// # Safety
        /// Arguments as an importer passes them.
        pub unsafe fn $function<M: Model>(
            fmu: &StaticFmu<M>,
            c: C,
            vr: *const ValueReference,
            nvr: usize,
            values: $pointer,
            n_values: usize,
        ) -> CStatus {
            let call = ValuesCall { function: $c_name, expected: $base_type, vr, nvr, values, n_values };
            // SAFETY: forwarded contract.
            unsafe { $via(fmu, c, call, $($how),+) }
        }
    )*};
}

typed_values! {
    get_float64: get_values("fmi3GetFloat64", BaseType::Real, *mut Float64,
        |time| time,
        |i, vr, v| i.get_real(vr, v),
        |v: f64| v,
    );
    get_int32: get_values("fmi3GetInt32", BaseType::Integer, *mut Int32,
        |_| unreachable!("time is refused for Int32"),
        |i, vr, v| i.get_integer(vr, v),
        |v: i32| v,
    );
    get_boolean: get_values("fmi3GetBoolean", BaseType::Boolean, *mut Boolean,
        |_| unreachable!("time is refused for Boolean"),
        |i, vr, v| i.get_boolean(vr, v),
        |v: crate::ffi::Boolean| {
            if v == crate::ffi::FMI2_FALSE {
                FMI3_FALSE
            } else {
                FMI3_TRUE
            }
        },
    );
    set_float64: set_values("fmi3SetFloat64", BaseType::Real, *const Float64,
        |_, v: f64| Ok(v),
        |i, vr, v| i.set_real(vr, v),
    );
    set_int32: set_values("fmi3SetInt32", BaseType::Integer, *const Int32,
        |_, v: i32| Ok(v),
        |i, vr, v| i.set_integer(vr, v),
    );
    set_boolean: set_values("fmi3SetBoolean", BaseType::Boolean, *const Boolean,
        |i, v: Boolean| match v {
            FMI3_TRUE => Ok(crate::ffi::FMI2_TRUE),
            FMI3_FALSE => Ok(crate::ffi::FMI2_FALSE),
            other => Err(format!(
                "values[{i}] = {other} is neither fmi3True (1) nor fmi3False (0)"
            )),
        },
        |i, vr, v| i.set_boolean(vr, v),
    );
}

/// # Safety
/// Arguments as an importer passes them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    communication_point: Float64,
    step_size: Float64,
    _no_set_prior: Boolean,
    event_handling_needed: *mut Boolean,
    terminate_simulation: *mut Boolean,
    early_return: *mut Boolean,
    last_successful_time: *mut Float64,
) -> CStatus {
    // SAFETY: forwarded contract: the four outputs, checked for NULL, are writable.
    unsafe {
        with_instance(fmu, c, "fmi3DoStep", |instance| {
            let outputs = [
                ("eventHandlingNeeded", event_handling_needed.is_null()),
                ("terminateSimulation", terminate_simulation.is_null()),
                ("earlyReturn", early_return.is_null()),
                ("lastSuccessfulTime", last_successful_time.is_null()),
            ];
            if let Some((name, _)) = outputs.iter().find(|(_, null)| *null) {
                return refuse(
                    instance,
                    "fmi3DoStep",
                    &format!("{name} is NULL; pass a pointer the FMU can write to"),
                );
            }
            let result = instance.do_step(communication_point, step_size);
            *event_handling_needed = FMI3_FALSE;
            *early_return = FMI3_FALSE;
            // The escape: fmi3Discard, terminateSimulation = true and the time it happened.
            *terminate_simulation = if instance.phase() == Phase::StepFailed {
                FMI3_TRUE
            } else {
                FMI3_FALSE
            };
            *last_successful_time = instance.time();
            result
        })
    }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn get_fmu_state<M: Model>(fmu: &StaticFmu<M>, c: C, state: *mut FmuState) -> CStatus {
    // SAFETY: forwarded contract.
    status(unsafe { x::get_fmu_state_of(fmu, FrontEnd::Fmi3, c, state) })
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn set_fmu_state<M: Model>(fmu: &StaticFmu<M>, c: C, state: FmuState) -> CStatus {
    // SAFETY: forwarded contract.
    status(unsafe { x::set_fmu_state_of(fmu, FrontEnd::Fmi3, c, state) })
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn free_fmu_state<M: Model>(fmu: &StaticFmu<M>, c: C, state: *mut FmuState) -> CStatus {
    // SAFETY: forwarded contract.
    status(unsafe { x::free_fmu_state_of(fmu, FrontEnd::Fmi3, c, state) })
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    state: FmuState,
    size: *mut usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    status(unsafe { x::serialized_fmu_state_size_of(fmu, FrontEnd::Fmi3, c, state, size) })
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn serialize_fmu_state<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    state: FmuState,
    bytes: *mut u8,
    size: usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    status(unsafe { x::serialize_fmu_state_of(fmu, FrontEnd::Fmi3, c, state, bytes.cast(), size) })
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn deserialize_fmu_state<M: Model>(
    fmu: &StaticFmu<M>,
    c: C,
    bytes: *const u8,
    size: usize,
    state: *mut FmuState,
) -> CStatus {
    // SAFETY: forwarded contract.
    status(unsafe {
        x::deserialize_fmu_state_of(fmu, FrontEnd::Fmi3, c, bytes.cast(), size, state)
    })
}
