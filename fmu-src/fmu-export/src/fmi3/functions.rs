//! The FMI 3.0 functions common to all interfaces and those of Co-Simulation (FMI 3.0, 2.3
//! and 4.2), one plain function each: the handle through
//! [`enter`](crate::core::boundary::enter), then the state check, the arguments (array value
//! references become the table's entries, `nValues` checked) and the trace in the order of
//! each function, then one method of the instance.

use std::ffi::{CStr, c_char, c_void};

use super::ffi::{
    Boolean, FMI3_FALSE, FMI3_TRUE, Float64, FmiString, InstanceEnvironment, InstanceHandle as C,
    Int32, IntermediateUpdateCallback, LogMessageCallback, Status as CStatus, ValueReference,
};
use super::{Fmu, WORDS};
use crate::core::boundary::{
    self, Instantiation, catch_panic, install_panic_hook, slice, slice_mut, string,
};
use crate::core::instance::{Instance, Refusal, instance_name};
use crate::core::logging::{Category, Logger, Sink};
use crate::core::machine;
use crate::core::model::Model;
use crate::core::status::Status;
use crate::core::unload;
use crate::core::variables::BaseType;

/// Runs the body of the FMI 3.0 function `function` on the instance behind `c`.
///
/// # Safety
/// `c` as an importer passes it.
pub(super) unsafe fn enter<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Refusal>,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { boundary::enter((&WORDS, &fmu.identity), c, function, body) as CStatus }
}

/// Hands a line to an `fmi3LogMessageCallback`.
///
/// # Safety
/// `sink.callback` is a non-NULL `fmi3LogMessageCallback`.
unsafe fn write_line(
    sink: &Sink,
    _instance_name: &CStr,
    status: Status,
    category: &CStr,
    message: &CStr,
) {
    type Callback = unsafe extern "C" fn(InstanceEnvironment, CStatus, FmiString, FmiString);
    // SAFETY: the callback was stored from an `fmi3LogMessageCallback` (`logger`), non-NULL
    // by contract: a function pointer of this very type.
    let callback = unsafe { std::mem::transmute::<*const c_void, Callback>(sink.callback) };
    // SAFETY: the strings are live and NUL-terminated for the whole call.
    unsafe {
        callback(
            sink.environment,
            status as CStatus,
            category.as_ptr(),
            message.as_ptr(),
        )
    };
}

fn logger(
    callback: LogMessageCallback,
    environment: InstanceEnvironment,
    name: &str,
    logging_on: bool,
) -> Logger {
    let sink = Sink {
        write: write_line,
        callback: callback.map_or(std::ptr::null(), |callback| callback as *const c_void),
        environment,
    };
    Logger::new(sink, instance_name(name).unwrap_or_default(), logging_on)
}

pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// Arguments as `fmi3InstantiateCoSimulation` receives them from an importer.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    fmu: &'static Fmu<M>,
    name: FmiString,
    token: FmiString,
    _resource_path: FmiString,
    _visible: Boolean,
    logging_on: Boolean,
    event_mode_used: Boolean,
    _early_return_allowed: Boolean,
    (_required_intermediate_variables, n_required_intermediate_variables): (
        *const ValueReference,
        usize,
    ),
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
    fmu: &'static Fmu<M>,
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
                (function, interface_name),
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
    fmu: &'static Fmu<M>,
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
        let expected = fmu.identity.token.as_str();
        let identity = (("instantiationToken", token_text), ("token", expected));
        let fmi2_token = ", or the token of the FMI 2.0 modelDescription was passed";
        if let Some(refused) = instantiation.other_build(name, identity, fmi2_token) {
            return refused;
        }
        let logger = logger(log_message, environment, name, logging_on);
        let instance = Box::new(Instance::new(fmu.front_end(), logger, model_exchange));
        instance.trace(|| format!("{function}(instanceName={name:?}, loggingOn={logging_on})"));
        unload::instance_created();
        Box::into_raw(instance) as C
    });
    outcome.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateScheduledExecution`, and `fmi3InstantiateModelExchange` of a model
/// without Model Exchange: refused with a log line through the importer's callback.
///
/// # Safety
/// `name` NULL or NUL-terminated.
unsafe fn instantiate_other<M: Model>(
    (function, interface): (&str, &str),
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
pub unsafe fn free_instance<M: Model>(fmu: &Fmu<M>, c: C) {
    // SAFETY: forwarded contract.
    unsafe { boundary::free::<M>((&WORDS, &fmu.identity), c, "fmi3FreeInstance") }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn set_debug_logging<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    logging_on: Boolean,
    n_categories: usize,
    categories: *const FmiString,
) -> CStatus {
    // SAFETY: forwarded contract: `n_categories` strings behind `categories`.
    unsafe {
        enter(fmu, c, "fmi3SetDebugLogging", |instance| {
            let names = boundary::category_names(categories, n_categories)?;
            instance.allow(machine::SET_DEBUG_LOGGING)?;
            instance.set_debug_logging(logging_on != FMI3_FALSE, &names)
        })
    }
}

/// Sets the start and stop time and enters Initialization Mode (FMI 2.0's
/// fmi2SetupExperiment and fmi2EnterInitializationMode in one).
///
/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn enter_initialization_mode<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    tolerance_defined: Boolean,
    tolerance: Float64,
    start_time: Float64,
    stop_time_defined: Boolean,
    stop_time: Float64,
) -> CStatus {
    const FUNCTION: &str = "fmi3EnterInitializationMode";
    let tolerance = (tolerance_defined != FMI3_FALSE).then_some(tolerance);
    let stop_time = (stop_time_defined != FMI3_FALSE).then_some(stop_time);
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            instance.trace(|| format!("{FUNCTION}(tolerance={tolerance:?}, startTime={start_time}, stopTime={stop_time:?})"));
            instance.allow(machine::SETUP_EXPERIMENT)?;
            instance.setup_experiment(start_time, stop_time)?;
            instance.trace(|| format!("{FUNCTION}()"));
            instance.allow(machine::ENTER_INITIALIZATION_MODE)?;
            instance.enter_initialization_mode()
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn exit_initialization_mode<M: Model>(fmu: &Fmu<M>, c: C) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi3ExitInitializationMode", |instance| {
            instance.trace(|| "fmi3ExitInitializationMode()".to_owned());
            instance.allow(machine::EXIT_INITIALIZATION_MODE)?;
            instance.exit_initialization_mode()
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn terminate<M: Model>(fmu: &Fmu<M>, c: C) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi3Terminate", |instance| {
            instance.trace(|| "fmi3Terminate()".to_owned());
            instance.allow(machine::TERMINATE)?;
            instance.terminate()
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn reset<M: Model>(fmu: &Fmu<M>, c: C) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi3Reset", |instance| {
            instance.trace(|| "fmi3Reset()".to_owned());
            instance.allow(machine::RESET)?;
            instance.reset()
        })
    }
}

/// A function of a capability this FMU declares it does not have: refused in every state
/// with a log line naming the declaration.
///
/// # Safety
/// `c` as an importer passes it; no other argument is read.
pub unsafe fn unsupported<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    function: &'static str,
    capability: &'static str,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, function, |instance| {
            // Every state: an unsupported function is not a state error.
            instance.allow(machine::FMU_STATE)?;
            instance.unsupported(capability)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` value references behind `vr`, `n_values`
/// writable values behind `values`.
pub unsafe fn get_float64<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut Float64,
    n_values: usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3GetFloat64";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            instance.allow(machine::GET_VALUES)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            let values = slice_mut(values, n_values, "values")?;
            let length = ("nValues", n_values);
            let elements = fmu
                .interface
                .elements::<M>(vr, BaseType::Real, length, None)?;
            instance.trace(|| format!("{FUNCTION}(valueReferences={vr:?}, nValues={n_values})"));
            read_elements(
                instance,
                &elements,
                values,
                Instance::get_reals,
                (|t| t, |v| v),
            )
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` value references behind `vr`, `n_values`
/// writable values behind `values`.
pub unsafe fn get_int32<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut Int32,
    n_values: usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3GetInt32";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            instance.allow(machine::GET_VALUES)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            let values = slice_mut(values, n_values, "values")?;
            let length = ("nValues", n_values);
            let elements = fmu
                .interface
                .elements::<M>(vr, BaseType::Integer, length, None)?;
            instance.trace(|| format!("{FUNCTION}(valueReferences={vr:?}, nValues={n_values})"));
            read_elements(
                instance,
                &elements,
                values,
                Instance::get_integers,
                (|_| 0, |v| v),
            )
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` value references behind `vr`, `n_values`
/// writable values behind `values`.
pub unsafe fn get_boolean<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut Boolean,
    n_values: usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3GetBoolean";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            instance.allow(machine::GET_VALUES)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            let values = slice_mut(values, n_values, "values")?;
            let length = ("nValues", n_values);
            let elements = fmu
                .interface
                .elements::<M>(vr, BaseType::Boolean, length, None)?;
            instance.trace(|| format!("{FUNCTION}(valueReferences={vr:?}, nValues={n_values})"));
            let boolean = |v: i32| if v == 0 { FMI3_FALSE } else { FMI3_TRUE };
            read_elements(
                instance,
                &elements,
                values,
                Instance::get_booleans,
                (|_| FMI3_FALSE, boolean),
            )
        })
    }
}

/// A read of the core's instance, by table index.
type Read<M, T> = fn(&mut Instance<M>, &[u32], &mut [T]) -> Result<Status, Refusal>;
/// How the time and a value read become the C type.
type Conversions<T, U> = (fn(f64) -> U, fn(T) -> U);

/// Reads the table entries of `elements` with `read` and puts them, `convert`ed, into
/// `values`, with the instance's time where an element is `time` (`None`: only Float64
/// reads have it, `elements` refuses it for the others). Nothing is written when the read
/// is refused.
fn read_elements<M: Model, T: Copy + Default, U>(
    instance: &mut Instance<M>,
    elements: &[Option<u32>],
    values: &mut [U],
    read: Read<M, T>,
    (time, convert): Conversions<T, U>,
) -> Result<Status, Refusal> {
    let table: Vec<u32> = elements.iter().flatten().copied().collect();
    let mut read_values = vec![T::default(); table.len()];
    let status = read(instance, &table, &mut read_values)?;
    let mut read_values = read_values.into_iter();
    for (element, value) in elements.iter().zip(values.iter_mut()) {
        *value = match element {
            None => time(instance.time()),
            Some(_) => convert(read_values.next().unwrap_or_default()),
        };
    }
    Ok(status)
}

/// # Safety
/// Arguments as an importer passes them: `nvr` value references behind `vr`, `n_values`
/// values behind `values`.
pub unsafe fn set_float64<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    vr: *const ValueReference,
    nvr: usize,
    values: *const Float64,
    n_values: usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3SetFloat64";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            instance.allow(machine::SET_VALUES)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            let values = slice(values, n_values, "values")?;
            let length = ("nValues", n_values);
            let elements =
                fmu.interface
                    .elements::<M>(vr, BaseType::Real, length, Some(FUNCTION))?;
            let table: Vec<u32> = elements.iter().flatten().copied().collect();
            instance.trace(|| format!("{FUNCTION}(valueReferences={vr:?}, values={values:?})"));
            instance.set_reals(&table, values)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` value references behind `vr`, `n_values`
/// values behind `values`.
pub unsafe fn set_int32<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    vr: *const ValueReference,
    nvr: usize,
    values: *const Int32,
    n_values: usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3SetInt32";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            instance.allow(machine::SET_VALUES)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            let values = slice(values, n_values, "values")?;
            let length = ("nValues", n_values);
            let elements =
                fmu.interface
                    .elements::<M>(vr, BaseType::Integer, length, Some(FUNCTION))?;
            let table: Vec<u32> = elements.iter().flatten().copied().collect();
            instance.trace(|| format!("{FUNCTION}(valueReferences={vr:?}, values={values:?})"));
            instance.set_integers(&table, values)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` value references behind `vr`, `n_values`
/// values behind `values`.
pub unsafe fn set_boolean<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    vr: *const ValueReference,
    nvr: usize,
    values: *const Boolean,
    n_values: usize,
) -> CStatus {
    const FUNCTION: &str = "fmi3SetBoolean";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            instance.allow(machine::SET_VALUES)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            let values = slice(values, n_values, "values")?;
            let length = ("nValues", n_values);
            let elements =
                fmu.interface
                    .elements::<M>(vr, BaseType::Boolean, length, Some(FUNCTION))?;
            let table: Vec<u32> = elements.iter().flatten().copied().collect();
            let mut booleans = Vec::with_capacity(values.len());
            for (i, &value) in values.iter().enumerate() {
                match value {
                    FMI3_TRUE | FMI3_FALSE => booleans.push(i32::from(value)),
                    other => {
                        return Err(format!(
                            "values[{i}] = {other} is neither fmi3True (1) nor fmi3False (0)"
                        ));
                    }
                }
            }
            instance.trace(|| format!("{FUNCTION}(valueReferences={vr:?}, values={values:?})"));
            instance.set_booleans(&table, &booleans)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: the four outputs NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    communication_point: Float64,
    step_size: Float64,
    _no_set_prior: Boolean,
    event_handling_needed: *mut Boolean,
    terminate_simulation: *mut Boolean,
    early_return: *mut Boolean,
    last_successful_time: *mut Float64,
) -> CStatus {
    const FUNCTION: &str = "fmi3DoStep";
    // SAFETY: forwarded contract: the four outputs, checked for NULL, are writable.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            let outputs = [
                ("eventHandlingNeeded", event_handling_needed.is_null()),
                ("terminateSimulation", terminate_simulation.is_null()),
                ("earlyReturn", early_return.is_null()),
                ("lastSuccessfulTime", last_successful_time.is_null()),
            ];
            if let Some((name, _)) = outputs.iter().find(|(_, null)| *null) {
                return Err(format!(
                    "{name} is NULL; pass a pointer the FMU can write to"
                ));
            }
            instance.trace(|| format!("{FUNCTION}(currentCommunicationPoint={communication_point}, communicationStepSize={step_size})"));
            let result = instance
                .allow(machine::DO_STEP)
                .and_then(|()| instance.do_step(communication_point, step_size));
            *event_handling_needed = FMI3_FALSE;
            *early_return = FMI3_FALSE;
            // The escape: terminateSimulation = true and the time it happened.
            *terminate_simulation = if instance.phase() == machine::Phase::StepFailed {
                FMI3_TRUE
            } else {
                FMI3_FALSE
            };
            *last_successful_time = instance.time();
            result
        })
    }
}
