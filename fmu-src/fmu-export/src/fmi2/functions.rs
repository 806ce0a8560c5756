//! The FMI 2.0 functions common to both interfaces and those of Co-Simulation (FMI 2.0,
//! 2.1 and 4.2), one plain function each: the handle through
//! [`enter`](crate::core::boundary::enter), then the arguments, the trace and the state
//! check in the order of each function, then one method of the instance.

use std::ffi::{c_char, c_int};

use super::ffi::{
    Boolean, CallbackFunctions, Component, FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_MODEL_EXCHANGE,
    FmiString, Integer, Real, Status, ValueReference,
};
use super::{Fmu, WORDS};
use crate::core::boundary::{
    self, Instantiation, catch_panic, install_panic_hook, slice, slice_mut, string,
};
use crate::core::instance::{Instance, Refusal, instance_name};
use crate::core::logging::{Logger, Sink};
use crate::core::machine;
use crate::core::model::Model;
use crate::core::unload;

/// Runs the body of the FMI 2.0 function `function` on the instance behind `c`.
///
/// # Safety
/// `c` as an importer passes it.
pub(super) unsafe fn enter<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Refusal>,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe { boundary::enter((&WORDS, &fmu.identity), c, function, body) }
}

/// Hands a line to an `fmi2CallbackLogger`.
///
/// # Safety
/// `sink.callback` is a non-NULL `fmi2CallbackLogger`.
unsafe fn write_line(
    sink: &Sink,
    instance_name: &std::ffi::CStr,
    status: Status,
    category: &std::ffi::CStr,
    message: &std::ffi::CStr,
) {
    type Logger = unsafe extern "C" fn(
        super::ffi::ComponentEnvironment,
        FmiString,
        Status,
        FmiString,
        FmiString,
        ...
    );
    // SAFETY: the callback was stored from an `fmi2CallbackLogger` (`logger_of`), non-NULL
    // by contract: a function pointer of this very type.
    let callback = unsafe { std::mem::transmute::<*const std::ffi::c_void, Logger>(sink.callback) };
    // SAFETY: every pointer passed is a live NUL-terminated string for the whole call, and
    // the format "%s" consumes exactly the one string argument given after it.
    unsafe {
        callback(
            sink.environment,
            instance_name.as_ptr(),
            status,
            category.as_ptr(),
            c"%s".as_ptr(),
            message.as_ptr(),
        );
    }
}

/// The logger of an instance named `name`, through the importer's `functions`.
fn logger_of(functions: &CallbackFunctions, name: &str, logging_on: bool) -> Logger {
    let sink = Sink {
        write: write_line,
        callback: functions.logger.map_or(std::ptr::null(), |callback| {
            callback as *const std::ffi::c_void
        }),
        environment: functions.component_environment,
    };
    Logger::new(sink, instance_name(name).unwrap_or_default(), logging_on)
}

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// Arguments as `fmi2Instantiate` receives them from an importer.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    fmu: &'static Fmu<M>,
    name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    _resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL, and an importer passes a valid `fmi2CallbackFunctions`.
    let functions = unsafe { *functions };
    if functions.logger.is_none() {
        return std::ptr::null_mut();
    }
    install_panic_hook();
    // SAFETY: the importer passes NUL-terminated strings or NULL.
    let (name_text, guid_text) = unsafe { (string(name), string(guid)) };
    let outcome = catch_panic(|| {
        let asked_logging_on = logging_on;
        let logging_on = logging_on != FMI2_FALSE;
        let instantiation = Instantiation {
            function: "fmi2Instantiate",
            logger: |text: &str| logger_of(&functions, text, logging_on),
        };
        let Some(name) = instantiation.name(name_text) else {
            return std::ptr::null_mut();
        };
        let model_exchange = fmu_type == FMI2_MODEL_EXCHANGE && M::MODEL_EXCHANGE.is_some();
        if fmu_type != FMI2_CO_SIMULATION && !model_exchange {
            let asked = if fmu_type == FMI2_MODEL_EXCHANGE {
                "Model Exchange (fmi2ModelExchange)".to_owned()
            } else {
                format!("fmuType {fmu_type}")
            };
            return instantiation.refuse(
                name,
                format!(
                    "{} is a Co-Simulation FMU only; {asked} was requested: instantiate it as fmi2CoSimulation",
                    M::INFO.model_identifier
                ),
            );
        }
        let expected = fmu.identity.token.as_str();
        let identity = (("fmuGUID", guid_text), ("GUID", expected));
        if let Some(refused) = instantiation.other_build(name, identity, "") {
            return refused;
        }
        let logger = logger_of(&functions, name, logging_on);
        let instance = Box::new(Instance::new(fmu.front_end(), logger, model_exchange));
        instance.trace(|| {
            format!(
                "fmi2Instantiate(instanceName={name:?}, fmuType={fmu_type}, loggingOn={asked_logging_on})"
            )
        });
        unload::instance_created();
        Box::into_raw(instance) as Component
    });
    outcome.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` as an importer passes it; it must not be used afterwards.
pub unsafe fn free_instance<M: Model>(fmu: &Fmu<M>, c: Component) {
    // SAFETY: forwarded contract.
    unsafe { boundary::free::<M>((&WORDS, &fmu.identity), c, "fmi2FreeInstance") }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn set_debug_logging<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    logging_on: Boolean,
    count: usize,
    categories: *const FmiString,
) -> Status {
    const FUNCTION: &str = "fmi2SetDebugLogging";
    // SAFETY: forwarded contract: `count` strings behind `categories`.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            let names = boundary::category_names(categories, count)?;
            instance.allow(machine::SET_DEBUG_LOGGING)?;
            instance.set_debug_logging(logging_on != FMI2_FALSE, &names)
        })
    }
}
/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn setup_experiment<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    tolerance_defined: Boolean,
    tolerance: Real,
    start_time: Real,
    stop_time_defined: Boolean,
    stop_time: Real,
) -> Status {
    // An optional argument of the C call: `value` if `defined` is true.
    let defined = |defined: Boolean, value: Real| (defined != FMI2_FALSE).then_some(value);
    let (tolerance, stop_time) = (
        defined(tolerance_defined, tolerance),
        defined(stop_time_defined, stop_time),
    );
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2SetupExperiment", |instance| {
            instance.trace(|| format!("fmi2SetupExperiment(tolerance={tolerance:?}, startTime={start_time}, stopTime={stop_time:?})"));
            instance.allow(machine::SETUP_EXPERIMENT)?;
            instance.setup_experiment(start_time, stop_time)
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn enter_initialization_mode<M: Model>(fmu: &Fmu<M>, c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2EnterInitializationMode", |instance| {
            instance.trace(|| "fmi2EnterInitializationMode()".to_owned());
            instance.allow(machine::ENTER_INITIALIZATION_MODE)?;
            instance.enter_initialization_mode()
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn exit_initialization_mode<M: Model>(fmu: &Fmu<M>, c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2ExitInitializationMode", |instance| {
            instance.trace(|| "fmi2ExitInitializationMode()".to_owned());
            instance.allow(machine::EXIT_INITIALIZATION_MODE)?;
            instance.exit_initialization_mode()
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn terminate<M: Model>(fmu: &Fmu<M>, c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2Terminate", |instance| {
            instance.trace(|| "fmi2Terminate()".to_owned());
            instance.allow(machine::TERMINATE)?;
            instance.terminate()
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn reset<M: Model>(fmu: &Fmu<M>, c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2Reset", |instance| {
            instance.trace(|| "fmi2Reset()".to_owned());
            instance.allow(machine::RESET)?;
            instance.reset()
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` entries behind `vr` and `value`.
pub unsafe fn get_real<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Real,
) -> Status {
    const FUNCTION: &str = "fmi2GetReal";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            let vr = slice(vr, nvr, "vr")?;
            let value = slice_mut(value, nvr, "value")?;
            instance.trace(|| format!("{FUNCTION}(vr={vr:?})"));
            instance.allow(machine::GET_VALUES)?;
            instance.get_reals(vr, value)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` entries behind `vr` and `value`.
pub unsafe fn get_integer<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Integer,
) -> Status {
    const FUNCTION: &str = "fmi2GetInteger";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            let vr = slice(vr, nvr, "vr")?;
            let value = slice_mut(value, nvr, "value")?;
            instance.trace(|| format!("{FUNCTION}(vr={vr:?})"));
            instance.allow(machine::GET_VALUES)?;
            instance.get_integers(vr, value)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` entries behind `vr` and `value`.
pub unsafe fn get_boolean<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Boolean,
) -> Status {
    const FUNCTION: &str = "fmi2GetBoolean";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            let vr = slice(vr, nvr, "vr")?;
            let value = slice_mut(value, nvr, "value")?;
            instance.trace(|| format!("{FUNCTION}(vr={vr:?})"));
            instance.allow(machine::GET_VALUES)?;
            instance.get_booleans(vr, value)
        })
    }
}

/// There are no String variables: every value reference is refused.
///
/// # Safety
/// Arguments as an importer passes them: `nvr` entries behind `vr` and `value`.
pub unsafe fn get_string<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut FmiString,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2GetString", |instance| {
            let vr = slice(vr, nvr, "vr")?;
            slice_mut(value, nvr, "value")?;
            instance.allow(machine::GET_VALUES)?;
            instance.no_strings(vr)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` entries behind `vr` and `value`.
pub unsafe fn set_real<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Real,
) -> Status {
    const FUNCTION: &str = "fmi2SetReal";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            let vr = slice(vr, nvr, "vr")?;
            let value = slice(value, nvr, "value")?;
            instance.trace(|| format!("{FUNCTION}(vr={vr:?}, value={value:?})"));
            instance.allow(machine::SET_VALUES)?;
            instance.set_reals(vr, value)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` entries behind `vr` and `value`.
pub unsafe fn set_integer<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Integer,
) -> Status {
    const FUNCTION: &str = "fmi2SetInteger";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            let vr = slice(vr, nvr, "vr")?;
            let value = slice(value, nvr, "value")?;
            instance.trace(|| format!("{FUNCTION}(vr={vr:?}, value={value:?})"));
            instance.allow(machine::SET_VALUES)?;
            instance.set_integers(vr, value)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `nvr` entries behind `vr` and `value`.
pub unsafe fn set_boolean<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Boolean,
) -> Status {
    const FUNCTION: &str = "fmi2SetBoolean";
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, FUNCTION, |instance| {
            let vr = slice(vr, nvr, "vr")?;
            let value = slice(value, nvr, "value")?;
            instance.trace(|| format!("{FUNCTION}(vr={vr:?}, value={value:?})"));
            instance.allow(machine::SET_VALUES)?;
            instance.set_booleans(vr, value)
        })
    }
}

/// There are no String variables: every value reference is refused.
///
/// # Safety
/// Arguments as an importer passes them: `nvr` entries behind `vr` and `value`.
pub unsafe fn set_string<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const FmiString,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2SetString", |instance| {
            let vr = slice(vr, nvr, "vr")?;
            slice(value, nvr, "value")?;
            instance.allow(machine::SET_VALUES)?;
            instance.no_strings(vr)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn do_step<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    communication_point: Real,
    step_size: Real,
    _no_set_prior: Boolean,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2DoStep", |instance| {
            instance.trace(|| format!("fmi2DoStep(currentCommunicationPoint={communication_point}, communicationStepSize={step_size})"));
            instance.allow(machine::DO_STEP)?;
            instance.do_step(communication_point, step_size)
        })
    }
}

/// # Safety
/// `c` as an importer passes it.
pub unsafe fn cancel_step<M: Model>(fmu: &Fmu<M>, c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, "fmi2CancelStep", |instance| {
            instance.allow(machine::CANCEL_STEP)?;
            Err("no asynchronous step to cancel: this FMU steps synchronously (canRunAsynchronuously=\"false\")".to_owned())
        })
    }
}
