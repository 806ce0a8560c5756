//! The C side: every FMI 2.0 CS function as a generic Rust function over a [`Model`]. The
//! [`export_fmi2!`](crate::export_fmi2) macro instantiates them under their C names. This is
//! where raw pointers become slices and strings, where the component is checked, and where
//! panics stop. The FMU-state functions are in `exports/fmu_state.rs`, the status queries and the
//! unsupported optional functions in `exports/status.rs`.

use std::any::Any;
use std::cell::Cell;
use std::ffi::{CStr, c_char, c_int};
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

use crate::ffi::{
    Boolean, CallbackFunctions, Component, FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_MODEL_EXCHANGE,
    FmiString, Integer, Real, Status, ValueReference,
};
use crate::instance::{Header, INSTANCE_MAGIC, Instance, guid_hash, instance_name, masks};
use crate::logging::{Category, Logger};
use crate::model::Model;
use crate::model_description::{ModelDescription, check_table, model_description};
use crate::variables::VariableTable;

/// The functions that serve both front ends, each told which one calls: `body` runs on the
/// instance behind `c`, made by `front_end`, through [`with_instance_of`] under `c_name`.
macro_rules! front_end_functions {
    ($($(#[$doc:meta])* $name:ident($c_name:literal, $($argument:ident: $type:ty),*) => |$instance:ident| $body:block;)*) => {$(
        /// # Safety
        /// Arguments as an importer passes them.
        $(#[doc = ""] #[$doc])*
        pub unsafe fn $name<M: Model>(
            fmu: &StaticFmu<M>,
            front_end: FrontEnd,
            c: Component,
            $($argument: $type),*
        ) -> Status {
            // SAFETY: forwarded contract: the importer's pointers are valid or NULL (checked).
            unsafe { with_instance_of(fmu, front_end, c, $c_name, |$instance| $body) }
        }
    )*};
}

mod fmu_state;
mod model_exchange;
mod status;

pub use fmu_state::{
    deserialize_fmu_state_of, free_fmu_state_of, get_fmu_state_of, serialize_fmu_state_of,
    serialized_fmu_state_size_of, set_fmu_state_of,
};
pub use model_exchange::{
    completed_integrator_step, enter_continuous_time_mode, enter_event_mode, get_continuous_states,
    get_derivatives, get_directional_derivative, get_event_indicators,
    get_nominals_of_continuous_states, new_discrete_states, set_continuous_states, set_time,
};
pub(crate) use model_exchange::{set_states_from, shared_model_exchange_functions, vector_into};
pub use status::{
    Unsupported, get_boolean_status, get_integer_status, get_real_status, get_status,
    get_string_status, unsupported,
};

/// The static part of an FMU: its variable table and modelDescription, built once per
/// loaded binary.
pub struct Fmu<M: Model> {
    pub table: VariableTable<M>,
    pub description: ModelDescription,
    /// `guid_hash` of the GUID, which every call compares with the instance header's:
    /// computed once here, not on every call.
    pub guid_hash: u64,
    /// The FMI 3.0 front end's view of the same table.
    pub fmi3: crate::fmi3::Interface,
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
        let description = model_description::<M>(&table);
        let guid_hash = guid_hash(&description.guid);
        let fmi3 = crate::fmi3::Interface::new(&table);
        Fmu {
            table,
            description,
            guid_hash,
            fmi3,
        }
    }
}

impl<M: Model> Default for Fmu<M> {
    fn default() -> Self {
        Self::new()
    }
}

pub use crate::unload::StaticFmu;

thread_local! {
    /// Set while this binary runs an FMI call on this thread: its panics are reported
    /// through the FMI logger instead of the host's stderr.
    static INSIDE_FMI_CALL: Cell<bool> = const { Cell::new(false) };
    /// The message of the panic being caught, from `Box::into_raw`: a raw pointer, because
    /// a thread-local with a destructor would make this thread run code of the binary at
    /// its exit, after the importer may have unloaded it.
    static PANIC_MESSAGE: Cell<*mut String> = const { Cell::new(std::ptr::null_mut()) };
}

/// Chains a panic hook in front of the host's: panics inside this binary's FMI calls are
/// recorded for the logger; all others go to the previous hook. The hook lives in this
/// binary's own std; `unload::release` frees it when the binary is unloaded.
pub(crate) fn install_panic_hook() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if INSIDE_FMI_CALL.with(Cell::get) {
                let location = info
                    .location()
                    .map(|l| format!(" at {}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                let text = payload_text(info.payload());
                let message = Box::into_raw(Box::new(format!("{text}{location}")));
                let earlier = PANIC_MESSAGE.replace(message);
                if !earlier.is_null() {
                    // SAFETY: from `Box::into_raw` above, replaced and so no longer shared.
                    drop(unsafe { Box::from_raw(earlier) });
                }
            } else {
                previous(info);
            }
        }));
    });
}

fn payload_text(payload: &(dyn Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        (*text).to_owned()
    } else if let Some(text) = payload.downcast_ref::<String>() {
        text.clone()
    } else {
        "a panic without a message".to_owned()
    }
}

/// Runs `body`, turning a panic into `Err(message)`.
pub(crate) fn catch_panic<T>(body: impl FnOnce() -> T) -> Result<T, String> {
    let outer = INSIDE_FMI_CALL.with(|flag| flag.replace(true));
    let result = panic::catch_unwind(AssertUnwindSafe(body));
    INSIDE_FMI_CALL.with(|flag| flag.set(outer));
    result.map_err(|payload| {
        let message = PANIC_MESSAGE.replace(std::ptr::null_mut());
        if message.is_null() {
            payload_text(&*payload)
        } else {
            // SAFETY: from `Box::into_raw` in the hook, taken out of the cell just now.
            *unsafe { Box::from_raw(message) }
        }
    })
}

/// The front end an instance was made by: its header carries that front end's GUID hash,
/// so an FMI 2.0 instance passed to an FMI 3.0 function (or the reverse) is refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrontEnd {
    Fmi2,
    Fmi3,
}

impl<M: Model> Fmu<M> {
    /// The hash an instance of `front_end` carries, and the identity it is told on a mismatch.
    fn identity(&self, front_end: FrontEnd) -> (u64, &str) {
        match front_end {
            FrontEnd::Fmi2 => (self.guid_hash, self.description.guid.as_str()),
            FrontEnd::Fmi3 => (self.fmi3.token_hash, self.fmi3.token.as_str()),
        }
    }
}

/// The instance behind `c`, or `None` (logged where a logger is reachable).
///
/// # Safety
/// `c` must be NULL or a pointer returned by an `fmi2Instantiate` (or
/// `fmi3InstantiateCoSimulation`) of an FMU built with this layer that has not been freed.
unsafe fn instance<'a, M: Model>(
    fmu: &Fmu<M>,
    front_end: FrontEnd,
    c: Component,
    function: &str,
) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: by the contract above, `c` points to an `Instance` of this layer, whose first
    // field is the `#[repr(C)]` `Header`, identical in every FMU built with it.
    let header = unsafe { &*(c as *const Header) };
    if header.magic != INSTANCE_MAGIC {
        return None;
    }
    let (expected_hash, identity) = fmu.identity(front_end);
    if header.guid_hash != expected_hash {
        header.logger.log(
            Status::Error,
            Category::StatusError,
            &format!(
                "{function}: this component was instantiated from another FMU, not from {} (GUID {identity}), \
                 or through the other FMI version's functions; pass each FMU its own instances",
                M::INFO.model_identifier,
            ),
        );
        return None;
    }
    // SAFETY: magic and GUID match, so `c` is an `Instance<M>` of this binary's model.
    Some(unsafe { &mut *(c as *mut Instance<M>) })
}

/// Runs an FMI 2.0 function body on the instance behind `c`, catching panics.
///
/// # Safety
/// As for [`instance`].
unsafe fn with_instance<M: Model>(
    fmu: &StaticFmu<M>,
    c: Component,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe { with_instance_of(fmu, FrontEnd::Fmi2, c, function, body) }
}

/// Runs a function body of `front_end` on the instance behind `c`, catching panics.
///
/// # Safety
/// As for [`instance`].
pub(crate) unsafe fn with_instance_of<M: Model>(
    fmu: &StaticFmu<M>,
    front_end: FrontEnd,
    c: Component,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: forwarded contract of `instance`.
    let Some(instance) = (unsafe { instance(fmu, front_end, c, function) }) else {
        return Status::Error;
    };
    let pointer: *mut Instance<M> = instance;
    // SAFETY: `pointer` is the live instance; the closure holds the only borrow.
    match catch_panic(|| body(unsafe { &mut *pointer })) {
        Ok(status) => status,
        Err(message) => {
            // SAFETY: the closure's borrow ended when the panic unwound out of it.
            unsafe { &mut *pointer }.enter_error_state(function, &message);
            Status::Error
        }
    }
}

/// A C array as a slice; `Err` for a NULL pointer with a non-zero length.
///
/// # Safety
/// A non-NULL `pointer` must point to `length` initialized values.
pub(crate) unsafe fn slice<'a, T>(pointer: *const T, length: usize) -> Result<&'a [T], ()> {
    if length == 0 {
        Ok(&[])
    } else if pointer.is_null() {
        Err(())
    } else {
        // SAFETY: non-NULL and, by contract, `length` readable values.
        Ok(unsafe { std::slice::from_raw_parts(pointer, length) })
    }
}

/// # Safety
/// A non-NULL `pointer` must point to `length` writable values.
pub(crate) unsafe fn slice_mut<'a, T>(pointer: *mut T, length: usize) -> Result<&'a mut [T], ()> {
    if length == 0 {
        Ok(&mut [])
    } else if pointer.is_null() {
        Err(())
    } else {
        // SAFETY: non-NULL and, by contract, `length` writable values.
        Ok(unsafe { std::slice::from_raw_parts_mut(pointer, length) })
    }
}

/// # Safety
/// A non-NULL `text` must be a NUL-terminated string.
pub(crate) unsafe fn string<'a>(text: FmiString) -> Option<&'a str> {
    if text.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated by contract.
    unsafe { CStr::from_ptr(text) }.to_str().ok()
}

/// The status of a call that hands back a result, after `write` stored it.
pub(crate) fn answered<T>(result: Result<T, Status>, write: impl FnOnce(T)) -> Status {
    match result {
        Ok(value) => {
            write(value);
            Status::Ok
        }
        Err(status) => status,
    }
}

/// Logs why `function` refuses its arguments; returns fmi2Error.
pub(crate) fn refuse(instance: &Instance<impl Model>, function: &str, message: &str) -> Status {
    instance.log_error(function, message);
    Status::Error
}

pub(crate) fn null_argument(
    instance: &Instance<impl Model>,
    function: &str,
    argument: &str,
    length: usize,
) -> Status {
    let message = format!("{argument} is NULL but its length is {length}");
    refuse(instance, function, &message)
}

/// What both front ends' instantiation functions log a refusal with: the function's name
/// and the logger made of the importer's callback for an instance name.
pub(crate) struct Instantiation<L: Fn(&str) -> Logger> {
    pub function: &'static str,
    pub logger: L,
}

impl<L: Fn(&str) -> Logger> Instantiation<L> {
    /// Logs why the instance `name` is not made; the NULL instance.
    pub fn refuse(&self, name: &str, message: String) -> Component {
        let line = format!("{}: {message}", self.function);
        (self.logger)(name).log(Status::Error, Category::StatusError, &line);
        std::ptr::null_mut()
    }

    /// The NULL instance, after the refusal's log line, unless the importer passed this
    /// binary's identity (`expected`, called `identity`) as the argument `argument` (`given`);
    /// `other_causes` adds to the causes the line names.
    pub fn other_build(
        &self,
        name: &str,
        ((argument, given), (identity, expected)): ((&str, Option<&str>), (&str, &str)),
        other_causes: &str,
    ) -> Option<Component> {
        (given != Some(expected)).then(|| {
            self.refuse(
                name,
                format!(
                    "{argument} {given:?} does not match this binary's {identity} {expected:?}: the modelDescription.xml \
                     and the binary come from different builds{other_causes}; use the .fmu as built"
                ),
            )
        })
    }

    /// The instance name, `None` (after the refusal's log line) unless it is a non-empty
    /// UTF-8 string.
    pub fn name<'a>(&self, name: Option<&'a str>) -> Option<&'a str> {
        let name = name.filter(|n| instance_name(n).is_some());
        if name.is_none() {
            let message = "instanceName must be a non-empty UTF-8 string".to_owned();
            self.refuse("", message);
        }
        name
    }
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
    fmu: &'static StaticFmu<M>,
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
        let logger_named = |text: &str| {
            Logger::new(
                functions.logger,
                functions.component_environment,
                instance_name(text).unwrap_or_default(),
                logging_on != FMI2_FALSE,
            )
        };
        let instantiation = Instantiation {
            function: "fmi2Instantiate",
            logger: logger_named,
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
        let fmu: &'static Fmu<M> = fmu;
        let expected = fmu.description.guid.as_str();
        let identity = (("fmuGUID", guid_text), ("GUID", expected));
        if let Some(refused) = instantiation.other_build(name, identity, "") {
            return refused;
        }
        let mut instance = Box::new(Instance::new(&fmu.table, expected, logger_named(name)));
        if model_exchange {
            instance.set_model_exchange();
        }
        instance.trace(|| {
            format!(
                "fmi2Instantiate(instanceName={name:?}, fmuType={fmu_type}, loggingOn={logging_on})"
            )
        });
        crate::unload::instance_created();
        Box::into_raw(instance) as Component
    });
    outcome.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` as for `instance`; it must not be used afterwards.
pub unsafe fn free_instance<M: Model>(fmu: &StaticFmu<M>, c: Component) {
    // SAFETY: forwarded contract.
    unsafe { free_instance_of(fmu, FrontEnd::Fmi2, c) }
}

/// # Safety
/// As for [`free_instance`].
pub(crate) unsafe fn free_instance_of<M: Model>(
    fmu: &StaticFmu<M>,
    front_end: FrontEnd,
    c: Component,
) {
    // SAFETY: forwarded contract.
    let Some(instance) = (unsafe { instance(fmu, front_end, c, "fmi2FreeInstance") }) else {
        return;
    };
    let pointer: *mut Instance<M> = instance;
    let _ = catch_panic(|| {
        // SAFETY: live instance, only borrow.
        let instance = unsafe { &mut *pointer };
        if !masks::FREE_INSTANCE.contains(instance.phase()) {
            instance.log_error(
                "fmi2FreeInstance",
                &format!("not allowed in state {}", instance.phase().name()),
            );
            return;
        }
        instance.trace(|| "fmi2FreeInstance()".to_owned());
        instance.retire();
        // SAFETY: made by `Box::into_raw` in `instantiate`; the importer gives it up here.
        drop(unsafe { Box::from_raw(pointer) });
        crate::unload::instance_freed();
    });
}

macro_rules! simple_call {
    ($(#[$doc:meta])* $name:ident, $c_name:literal, $method:ident) => {
        $(#[$doc])*
        /// # Safety
        /// `c` as an importer passes it.
        pub unsafe fn $name<M: Model>(fmu: &StaticFmu<M>, c: Component) -> Status {
            // SAFETY: forwarded contract.
            unsafe { with_instance(fmu, c, $c_name, |i| i.$method()) }
        }
    };
}

simple_call!(
    enter_initialization_mode,
    "fmi2EnterInitializationMode",
    enter_initialization_mode
);
simple_call!(
    exit_initialization_mode,
    "fmi2ExitInitializationMode",
    exit_initialization_mode
);
simple_call!(terminate, "fmi2Terminate", terminate);
simple_call!(reset, "fmi2Reset", reset);
simple_call!(cancel_step, "fmi2CancelStep", cancel_step);

front_end_functions! {
    set_debug_logging_of("fmi2SetDebugLogging", logging_on: Boolean, count: usize, categories: *const FmiString) => |instance| {
        let Ok(pointers) = slice(categories, count) else {
            return null_argument(instance, "fmi2SetDebugLogging", "categories", count);
        };
        let mut names = Vec::with_capacity(count);
        for (i, &pointer) in pointers.iter().enumerate() {
            match string(pointer) {
                Some(name) => names.push(name),
                None => {
                    let message = format!("categories[{i}] is NULL or not UTF-8");
                    return refuse(instance, "fmi2SetDebugLogging", &message);
                }
            }
        }
        instance.set_debug_logging(logging_on != FMI2_FALSE, &names)
    };
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn setup_experiment<M: Model>(
    fmu: &StaticFmu<M>,
    c: Component,
    tolerance_defined: Boolean,
    tolerance: Real,
    start_time: Real,
    stop_time_defined: Boolean,
    stop_time: Real,
) -> Status {
    // An optional argument of the C call: `value` if `defined` is true.
    let defined = |defined: Boolean, value: Real| (defined != FMI2_FALSE).then_some(value);
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, "fmi2SetupExperiment", |instance| {
            instance.setup_experiment(
                defined(tolerance_defined, tolerance),
                start_time,
                defined(stop_time_defined, stop_time),
            )
        })
    }
}

/// The fmi2Get/fmi2Set functions: `nvr` value references and values become slices, handed
/// to the instance's method.
macro_rules! value_functions {
    ($($name:ident($c_name:literal, $value:ty, $as_slice:ident) => |$i:ident, $vr:ident, $v:pat_param| $call:expr;)*) => {$(
        /// # Safety
        /// Arguments as an importer passes them: `nvr` entries behind `vr` and `value`.
        pub unsafe fn $name<M: Model>(
            fmu: &StaticFmu<M>,
            c: Component,
            vr: *const ValueReference,
            nvr: usize,
            value: $value,
        ) -> Status {
            // SAFETY: forwarded contract.
            unsafe {
                with_instance(fmu, c, $c_name, |$i| {
                    let Ok($vr) = slice(vr, nvr) else {
                        return null_argument($i, $c_name, "vr", nvr);
                    };
                    let Ok($v) = $as_slice(value, nvr) else {
                        return null_argument($i, $c_name, "value", nvr);
                    };
                    $call
                })
            }
        }
    )*};
}

// There are no String variables: strings are neither read nor written.
value_functions! {
    get_real("fmi2GetReal", *mut Real, slice_mut) => |i, vr, value| i.get_real(vr, value);
    get_integer("fmi2GetInteger", *mut Integer, slice_mut) => |i, vr, value| i.get_integer(vr, value);
    get_boolean("fmi2GetBoolean", *mut Boolean, slice_mut) => |i, vr, value| i.get_boolean(vr, value);
    get_string("fmi2GetString", *mut FmiString, slice_mut) => |i, vr, _| i.get_string(vr);
    set_real("fmi2SetReal", *const Real, slice) => |i, vr, value| i.set_real(vr, value);
    set_integer("fmi2SetInteger", *const Integer, slice) => |i, vr, value| i.set_integer(vr, value);
    set_boolean("fmi2SetBoolean", *const Boolean, slice) => |i, vr, value| i.set_boolean(vr, value);
    set_string("fmi2SetString", *const FmiString, slice) => |i, vr, _| i.set_string(vr);
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn do_step<M: Model>(
    fmu: &StaticFmu<M>,
    c: Component,
    communication_point: Real,
    step_size: Real,
    _no_set_prior: Boolean,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, "fmi2DoStep", |instance| {
            instance.do_step(communication_point, step_size)
        })
    }
}
