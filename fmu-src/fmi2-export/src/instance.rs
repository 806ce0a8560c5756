//! One FMU instance: the FMI 2.0 Co-Simulation state machine, argument checks, value access
//! and saved states, in safe Rust. `exports` turns C calls into calls of these methods.

use std::ffi::CString;

use crate::ffi::{self, Status};
use crate::logging::{Category, Logger};
use crate::model::{Model, StepOutcome};
use crate::state::{self, Phase, Snapshot};
use crate::variables::{Access, BaseType, Causality, Initial, Variable, VariableTable};

/// Marks memory as an instance of this export layer (ASCII "QTFMU-I2").
pub const INSTANCE_MAGIC: u64 = 0x5154_464D_552D_4932;

/// The part of an instance that is the same for every model, at the start of its memory,
/// so that a component of another FMU of this layer is recognised and refused.
#[repr(C)]
pub struct Header {
    pub magic: u64,
    pub guid_hash: u64,
    pub logger: Logger,
}

/// A bit set of [`Phase`]s in which a function may be called.
#[derive(Clone, Copy)]
pub struct Mask(u8);

impl Mask {
    const fn of(phases: &[Phase]) -> Mask {
        let mut bits = 0u8;
        let mut i = 0;
        while i < phases.len() {
            bits |= 1 << phases[i] as u8;
            i += 1;
        }
        Mask(bits)
    }

    pub fn contains(self, phase: Phase) -> bool {
        self.0 & (1 << phase as u8) != 0
    }

    fn describe(self) -> String {
        let names: Vec<&str> = [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::Terminated,
            Phase::Error,
        ]
        .into_iter()
        .filter(|&p| self.contains(p))
        .map(Phase::name)
        .collect();
        if names.is_empty() {
            "no state of a synchronously stepping FMU".to_owned()
        } else {
            names.join(", ")
        }
    }
}

use Phase::{
    Error as ErrorPhase, InitializationMode, Instantiated, StepComplete, StepFailed, Terminated,
};

/// The states in which each FMI 2.0 CS function may be called (FMI 2.0, 4.2.4), following
/// the Reference FMUs; `Error` is the state after a caught panic.
pub mod masks {
    use super::*;
    pub const SET_DEBUG_LOGGING: Mask = Mask::of(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        ErrorPhase,
    ]);
    pub const FREE_INSTANCE: Mask = SET_DEBUG_LOGGING;
    pub const SETUP_EXPERIMENT: Mask = Mask::of(&[Instantiated]);
    pub const ENTER_INITIALIZATION_MODE: Mask = Mask::of(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: Mask = Mask::of(&[InitializationMode]);
    pub const TERMINATE: Mask = Mask::of(&[StepComplete, StepFailed]);
    pub const RESET: Mask = FREE_INSTANCE;
    pub const GET_VALUES: Mask = Mask::of(&[
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        ErrorPhase,
    ]);
    pub const SET_VALUES: Mask = Mask::of(&[Instantiated, InitializationMode, StepComplete]);
    pub const FMU_STATE: Mask = FREE_INSTANCE;
    pub const DIRECTIONAL_DERIVATIVE: Mask = GET_VALUES;
    pub const SET_INPUT_DERIVATIVES: Mask =
        Mask::of(&[Instantiated, InitializationMode, StepComplete]);
    pub const GET_OUTPUT_DERIVATIVES: Mask =
        Mask::of(&[StepComplete, StepFailed, Terminated, ErrorPhase]);
    pub const DO_STEP: Mask = Mask::of(&[StepComplete]);
    pub const CANCEL_STEP: Mask = Mask::of(&[]);
    pub const GET_STATUS: Mask = Mask::of(&[StepComplete, StepFailed, Terminated]);
}

/// A refused call: the message is logged as an error, prefixed with the function's name.
pub type Refusal = String;

/// An FMU instance.
#[repr(C)]
pub struct Instance<M: Model> {
    header: Header,
    table: &'static VariableTable<M>,
    guid: &'static str,
    phase: Phase,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    terminated: bool,
    values_dirty: bool,
    model: M,
    saved_states: Vec<Box<Snapshot<M>>>,
}

/// A hash of the GUID, stored in the header.
pub fn guid_hash(guid: &str) -> u64 {
    guid.bytes().fold(0xCBF2_9CE4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// Whether `communication_point` is the instance's time up to a few rounding errors of the
/// importer's own time arithmetic.
fn is_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

fn describe_real(value: f64) -> String {
    if value.is_nan() {
        "NaN".to_owned()
    } else {
        format!("{value}")
    }
}

impl<M: Model> Instance<M> {
    pub fn new(table: &'static VariableTable<M>, guid: &'static str, logger: Logger) -> Self {
        Instance {
            header: Header {
                magic: INSTANCE_MAGIC,
                guid_hash: guid_hash(guid),
                logger,
            },
            table,
            guid,
            phase: Phase::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            values_dirty: true,
            model: M::new(),
            saved_states: Vec::new(),
        }
    }

    pub fn header(&self) -> &Header {
        &self.header
    }

    pub fn logger(&self) -> &Logger {
        &self.header.logger
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    /// Marks the header as dead before the memory is released, so that a dangling pointer
    /// handed back is more likely to be refused than used.
    pub fn retire(&mut self) {
        self.header.magic = 0;
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        self.header.logger.log(status, category, message);
    }

    pub fn log_error(&self, function: &str, message: &str) {
        self.log(
            Status::Error,
            Category::StatusError,
            &format!("{function}: {message}"),
        );
    }

    /// Logs a call under `logAll`, building the text only when it is wanted.
    pub fn trace(&self, text: impl FnOnce() -> String) {
        if self.header.logger.is_enabled(Category::All) {
            self.log(Status::Ok, Category::All, &text());
        }
    }

    /// Runs `body` if the instance's state allows `function`; logs a refusal as an error.
    pub fn call(
        &mut self,
        function: &str,
        mask: Mask,
        body: impl FnOnce(&mut Self) -> Result<Status, Refusal>,
    ) -> Status {
        if !mask.contains(self.phase) {
            self.log_error(
                function,
                &format!(
                    "not allowed in state {}; allowed in: {}",
                    self.phase.name(),
                    mask.describe()
                ),
            );
            return Status::Error;
        }
        match body(self) {
            Ok(status) => status,
            Err(message) => {
                self.log_error(function, &message);
                Status::Error
            }
        }
    }

    /// After a caught panic the model may be half-updated: only reading, resetting, freeing
    /// and restoring a saved state remain allowed.
    pub fn enter_error_state(&mut self, function: &str, panic_message: &str) {
        self.phase = Phase::Error;
        self.log(
            Status::Error,
            Category::StatusError,
            &format!(
                "{function}: internal error (a Rust panic, caught at the FMI boundary): {panic_message}. \
                 The instance is now in the Error state: call fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance, \
                 and please report this as a bug"
            ),
        );
    }

    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Status {
        self.call("fmi2SetDebugLogging", masks::SET_DEBUG_LOGGING, |s| {
            if categories.is_empty() {
                s.header.logger.set_all(logging_on);
                return Ok(Status::Ok);
            }
            let mut parsed = Vec::with_capacity(categories.len());
            for name in categories {
                let category = Category::from_name(name).ok_or_else(|| {
                    let known: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
                    format!(
                        "unknown log category {name:?}; the categories are {}",
                        known.join(", ")
                    )
                })?;
                parsed.push(category);
            }
            for category in parsed {
                s.header.logger.set(category, logging_on);
            }
            Ok(Status::Ok)
        })
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        self.trace(|| format!("fmi2SetupExperiment(tolerance={tolerance:?}, startTime={start_time}, stopTime={stop_time:?})"));
        self.call("fmi2SetupExperiment", masks::SETUP_EXPERIMENT, |s| {
            if !start_time.is_finite() {
                return Err(format!(
                    "startTime = {} must be a finite number",
                    describe_real(start_time)
                ));
            }
            if let Some(stop) = stop_time
                && !(stop.is_finite() && stop >= start_time)
            {
                return Err(format!(
                    "stopTime = {} must be a finite number >= startTime = {start_time}",
                    describe_real(stop)
                ));
            }
            s.start_time = start_time;
            s.time = start_time;
            s.stop_time = stop_time;
            Ok(Status::Ok)
        })
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.trace(|| "fmi2EnterInitializationMode()".to_owned());
        self.call(
            "fmi2EnterInitializationMode",
            masks::ENTER_INITIALIZATION_MODE,
            |s| {
                s.phase = Phase::InitializationMode;
                s.values_dirty = true;
                Ok(Status::Ok)
            },
        )
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        self.trace(|| "fmi2ExitInitializationMode()".to_owned());
        self.call("fmi2ExitInitializationMode", masks::EXIT_INITIALIZATION_MODE, |s| {
            let start_time = s.start_time;
            let warnings = s.model.exit_initialization_mode(start_time).map_err(|message| {
                format!("{message}. The instance stays in InitializationMode: change the parameter and call fmi2ExitInitializationMode again, or fmi2Reset")
            })?;
            s.values_dirty = true;
            s.phase = Phase::StepComplete;
            for warning in &warnings {
                s.log(Status::Warning, Category::StatusWarning, &format!("fmi2ExitInitializationMode: {warning}"));
            }
            s.log(Status::Ok, Category::Events, &format!("initialized at t = {start_time}"));
            Ok(if warnings.is_empty() { Status::Ok } else { Status::Warning })
        })
    }

    pub fn terminate(&mut self) -> Status {
        self.trace(|| "fmi2Terminate()".to_owned());
        self.call("fmi2Terminate", masks::TERMINATE, |s| {
            s.phase = Phase::Terminated;
            Ok(Status::Ok)
        })
    }

    pub fn reset(&mut self) -> Status {
        self.trace(|| "fmi2Reset()".to_owned());
        self.call("fmi2Reset", masks::RESET, |s| {
            s.model = M::new();
            s.phase = Phase::Instantiated;
            s.time = 0.0;
            s.start_time = 0.0;
            s.stop_time = None;
            s.terminated = false;
            s.values_dirty = true;
            Ok(Status::Ok)
        })
    }

    /// The variable behind `value_reference`, of type `expected`: an index into the table.
    /// The message of a refusal is built out of line ([`Instance::variable`]), so that this
    /// check stays a bounds and type test in the loops of the value functions.
    #[inline(always)]
    fn lookup(
        &self,
        value_reference: u32,
        expected: BaseType,
    ) -> Result<&'static Variable<M>, Refusal> {
        let table = self.table;
        match table.get(value_reference) {
            Some(variable) if variable.base_type() == expected => Ok(variable),
            _ => Err(self
                .variable(value_reference, expected)
                .err()
                .unwrap_or_default()),
        }
    }

    #[cold]
    #[inline(never)]
    fn variable(
        &self,
        value_reference: u32,
        expected: BaseType,
    ) -> Result<&'static Variable<M>, Refusal> {
        let table = self.table;
        let variable = table.get(value_reference).ok_or_else(|| {
            format!(
                "value reference {value_reference} is unknown: {} has value references 0 to {}",
                M::INFO.model_identifier,
                table.len().saturating_sub(1)
            )
        })?;
        if variable.base_type() != expected {
            return Err(format!(
                "value reference {value_reference} is {} of type {}, not {}: use fmi2Get{}/fmi2Set{}",
                variable.name,
                variable.base_type().name(),
                expected.name(),
                variable.base_type().name(),
                variable.base_type().name()
            ));
        }
        Ok(variable)
    }

    fn update_values(&mut self) -> Result<(), Refusal> {
        if self.values_dirty {
            let time = self.time;
            self.model
                .calculate_values(time)
                .map_err(|message| format!("cannot compute the outputs: {message}"))?;
            self.values_dirty = false;
        }
        Ok(())
    }

    /// Reads values of one base type into `values`; every value reference is checked first.
    fn get_values<T: Copy>(
        &mut self,
        function: &str,
        expected: BaseType,
        value_references: &[u32],
        values: &mut [T],
        read: impl Fn(&M, &Variable<M>) -> Result<T, Refusal>,
    ) -> Status {
        self.trace(|| format!("{function}(vr={value_references:?})"));
        self.call(function, masks::GET_VALUES, |s| {
            if value_references.is_empty() {
                return Ok(Status::Ok);
            }
            for &value_reference in value_references {
                s.lookup(value_reference, expected)?;
            }
            s.update_values()?;
            for (value_reference, value) in value_references.iter().zip(values.iter_mut()) {
                let variable = s.lookup(*value_reference, expected)?;
                *value = read(&s.model, variable)?;
            }
            Ok(Status::Ok)
        })
    }

    pub fn get_real(&mut self, value_references: &[u32], values: &mut [f64]) -> Status {
        self.get_values(
            "fmi2GetReal",
            BaseType::Real,
            value_references,
            values,
            |model, variable| {
                let Access::Real { get, .. } = variable.access else {
                    unreachable!("type checked")
                };
                let value = get(model, variable.element);
                if value.is_finite() {
                    Ok(value)
                } else {
                    Err(format!(
                        "{} evaluated to {}; check the parameters and inputs that it depends on",
                        variable.name,
                        describe_real(value)
                    ))
                }
            },
        )
    }

    pub fn get_integer(&mut self, value_references: &[u32], values: &mut [i32]) -> Status {
        self.get_values(
            "fmi2GetInteger",
            BaseType::Integer,
            value_references,
            values,
            |model, variable| {
                let Access::Integer { get, .. } = variable.access else {
                    unreachable!("type checked")
                };
                Ok(get(model))
            },
        )
    }

    /// Reads Booleans as `fmi2Boolean` (1 or 0).
    pub fn get_boolean(&mut self, value_references: &[u32], values: &mut [ffi::Boolean]) -> Status {
        self.get_values(
            "fmi2GetBoolean",
            BaseType::Boolean,
            value_references,
            values,
            |model, variable| {
                let Access::Boolean { get, .. } = variable.access else {
                    unreachable!("type checked")
                };
                Ok(if get(model) {
                    ffi::FMI2_TRUE
                } else {
                    ffi::FMI2_FALSE
                })
            },
        )
    }

    /// This layer's FMUs have no String variables: every value reference is refused.
    pub fn get_string(&mut self, value_references: &[u32]) -> Status {
        self.call(
            "fmi2GetString",
            masks::GET_VALUES,
            |s| match value_references.first() {
                None => Ok(Status::Ok),
                Some(&vr) => Err(s.no_string_variable(vr)),
            },
        )
    }

    pub fn set_string(&mut self, value_references: &[u32]) -> Status {
        self.call(
            "fmi2SetString",
            masks::SET_VALUES,
            |s| match value_references.first() {
                None => Ok(Status::Ok),
                Some(&vr) => Err(s.no_string_variable(vr)),
            },
        )
    }

    fn no_string_variable(&self, value_reference: u32) -> Refusal {
        match self.table.get(value_reference) {
            Some(variable) => format!(
                "value reference {value_reference} is {} of type {}, not String: {} has no String variables",
                variable.name,
                variable.base_type().name(),
                M::INFO.model_identifier
            ),
            None => format!(
                "value reference {value_reference} is unknown; {} has no String variables",
                M::INFO.model_identifier
            ),
        }
    }

    /// Whether `variable` may be written now (FMI 2.0, 2.2.7 and 4.2.4): the test of
    /// [`Instance::check_settable`] without the messages, for the loop of `set_values`.
    #[inline(always)]
    fn settable_now(&self, variable: &Variable<M>) -> bool {
        let before_initialization =
            matches!(self.phase, Phase::Instantiated | Phase::InitializationMode);
        match variable.causality {
            Causality::Input => true,
            Causality::Parameter => before_initialization,
            _ => variable.initial == Some(Initial::Exact) && before_initialization,
        }
    }

    /// Whether `variable` may be written now (FMI 2.0, 2.2.7 and 4.2.4), with the reason if not.
    #[cold]
    #[inline(never)]
    fn check_settable(&self, value_reference: u32, variable: &Variable<M>) -> Result<(), Refusal> {
        let before_initialization =
            matches!(self.phase, Phase::Instantiated | Phase::InitializationMode);
        let named = || format!("{} (value reference {value_reference})", variable.name);
        match variable.causality {
            Causality::Input => Ok(()),
            Causality::Parameter if before_initialization => Ok(()),
            Causality::Parameter => Err(format!(
                "{} is a fixed parameter: it can be set only before fmi2ExitInitializationMode, and the instance is in {}; \
                 call fmi2Reset to change it",
                named(),
                self.phase.name()
            )),
            _ if variable.initial == Some(Initial::Exact) && before_initialization => Ok(()),
            _ if variable.initial == Some(Initial::Exact) => Err(format!(
                "{} is an output; its start value can be set only before fmi2ExitInitializationMode, and the instance is in {}",
                named(),
                self.phase.name()
            )),
            _ => Err(format!(
                "{} is an {} computed by the FMU and cannot be set",
                named(),
                variable.causality.name()
            )),
        }
    }

    /// Writes values of one base type, all or nothing: every value is checked first.
    fn set_values<T: Copy>(
        &mut self,
        function: &str,
        expected: BaseType,
        value_references: &[u32],
        values: &[T],
        check: impl Fn(&Variable<M>, T) -> Result<(), Refusal>,
        write: impl Fn(&mut M, &Variable<M>, T),
    ) -> Status {
        self.call(function, masks::SET_VALUES, |s| {
            for (i, (&value_reference, &value)) in value_references.iter().zip(values).enumerate() {
                let variable = s.lookup(value_reference, expected)?;
                check(variable, value).map_err(|message| {
                    format!(
                        "value[{i}]: {} (value reference {value_reference}) {message}",
                        variable.name
                    )
                })?;
                if !s.settable_now(variable) {
                    s.check_settable(value_reference, variable)?;
                }
            }
            for (&value_reference, &value) in value_references.iter().zip(values) {
                let variable = s.lookup(value_reference, expected)?;
                write(&mut s.model, variable, value);
            }
            if !value_references.is_empty() {
                s.values_dirty = true;
            }
            Ok(Status::Ok)
        })
    }

    pub fn set_real(&mut self, value_references: &[u32], values: &[f64]) -> Status {
        self.trace(|| format!("fmi2SetReal(vr={value_references:?}, value={values:?})"));
        self.set_values(
            "fmi2SetReal",
            BaseType::Real,
            value_references,
            values,
            |variable, value| {
                if !value.is_finite() {
                    return Err(format!(
                        "= {}: values must be finite numbers",
                        describe_real(value)
                    ));
                }
                if let Some(min) = variable.min.filter(|&min| value < min) {
                    return Err(format!("= {value} is below its minimum {min}"));
                }
                if let Some(max) = variable.max.filter(|&max| value > max) {
                    return Err(format!("= {value} is above its maximum {max}"));
                }
                Ok(())
            },
            |model, variable, value| {
                if let Access::Real { set: Some(set), .. } = variable.access {
                    set(model, variable.element, value);
                }
            },
        )
    }

    pub fn set_integer(&mut self, value_references: &[u32], values: &[i32]) -> Status {
        self.trace(|| format!("fmi2SetInteger(vr={value_references:?}, value={values:?})"));
        self.set_values(
            "fmi2SetInteger",
            BaseType::Integer,
            value_references,
            values,
            |variable, value| {
                let value = f64::from(value);
                if variable.min.is_some_and(|min| value < min)
                    || variable.max.is_some_and(|max| value > max)
                {
                    return Err(format!(
                        "= {value} is outside its range {} to {}",
                        variable.min.unwrap_or(f64::NEG_INFINITY),
                        variable.max.unwrap_or(f64::INFINITY)
                    ));
                }
                Ok(())
            },
            |model, variable, value| {
                if let Access::Integer { set: Some(set), .. } = variable.access {
                    set(model, value);
                }
            },
        )
    }

    /// Writes Booleans given as `fmi2Boolean`: anything but 1 or 0 is refused.
    pub fn set_boolean(&mut self, value_references: &[u32], values: &[ffi::Boolean]) -> Status {
        self.trace(|| format!("fmi2SetBoolean(vr={value_references:?}, value={values:?})"));
        self.set_values(
            "fmi2SetBoolean",
            BaseType::Boolean,
            value_references,
            values,
            |_, value| match value {
                ffi::FMI2_TRUE | ffi::FMI2_FALSE => Ok(()),
                other => Err(format!(
                    "= {other} is neither fmi2True (1) nor fmi2False (0)"
                )),
            },
            |model, variable, value| {
                if let Access::Boolean { set: Some(set), .. } = variable.access {
                    set(model, value == ffi::FMI2_TRUE);
                }
            },
        )
    }

    pub fn do_step(&mut self, communication_point: f64, step_size: f64) -> Status {
        self.trace(|| format!("fmi2DoStep(currentCommunicationPoint={communication_point}, communicationStepSize={step_size})"));
        self.call("fmi2DoStep", masks::DO_STEP, |s| {
            if !(step_size > 0.0 && step_size.is_finite()) {
                return Err(format!(
                    "communicationStepSize = {} must be a finite number > 0",
                    describe_real(step_size)
                ));
            }
            if !communication_point.is_finite() || !is_close(communication_point, s.time) {
                return Err(format!(
                    "currentCommunicationPoint = {} but the instance is at t = {}; \
                     step from the last communication point (or restore a saved state first)",
                    describe_real(communication_point),
                    s.time
                ));
            }
            let end = communication_point + step_size;
            if let Some(stop) = s.stop_time
                && end > stop
                && !is_close(end, stop)
            {
                return Err(format!(
                    "a step to t = {end} goes past stopTime = {stop} set in fmi2SetupExperiment"
                ));
            }
            let start = s.time;
            match s.model.do_step(start, step_size) {
                StepOutcome::Complete => {
                    s.time = end;
                    s.values_dirty = true;
                    Ok(Status::Ok)
                }
                StepOutcome::Refused { reason } => Err(reason),
                StepOutcome::Terminated { elapsed, reason } => {
                    s.time = start + elapsed.clamp(0.0, step_size);
                    s.values_dirty = true;
                    s.terminated = true;
                    s.phase = Phase::StepFailed;
                    s.log(
                        Status::Discard,
                        Category::StatusDiscard,
                        &format!(
                            "fmi2DoStep: the step from t = {start} to t = {end} stopped at t = {}: {reason}. \
                             The last good state is kept; fmi2Terminated is true",
                            s.time
                        ),
                    );
                    Ok(Status::Discard)
                }
            }
        })
    }

    pub fn cancel_step(&mut self) -> Status {
        self.call("fmi2CancelStep", masks::CANCEL_STEP, |_| {
            Err("no asynchronous step to cancel: this FMU steps synchronously (canRunAsynchronuously=\"false\")".to_owned())
        })
    }

    /// `fmi2Get*Status`: `wanted` is the type the function returns.
    pub fn get_status(
        &mut self,
        function: &str,
        kind: i32,
        wanted: StatusType,
    ) -> Result<StatusValue, Status> {
        let mut result = Err(Status::Error);
        let status = self.call(function, masks::GET_STATUS, |s| {
            let value = match (kind, wanted) {
                (ffi::FMI2_LAST_SUCCESSFUL_TIME, StatusType::Real) => StatusValue::LastSuccessfulTime(s.time),
                (ffi::FMI2_TERMINATED, StatusType::Boolean) => StatusValue::Terminated(s.terminated),
                (ffi::FMI2_DO_STEP_STATUS | ffi::FMI2_PENDING_STATUS, _) => {
                    s.log(
                        Status::Discard,
                        Category::StatusDiscard,
                        &format!(
                            "{function}: fmi2DoStepStatus and fmi2PendingStatus exist only after fmi2DoStep returned \
                             fmi2Pending, which this synchronous FMU never does"
                        ),
                    );
                    return Ok(Status::Discard);
                }
                (ffi::FMI2_LAST_SUCCESSFUL_TIME | ffi::FMI2_TERMINATED, _) => {
                    let (name, getter) = if kind == ffi::FMI2_TERMINATED {
                        ("fmi2Terminated", "fmi2GetBooleanStatus")
                    } else {
                        ("fmi2LastSuccessfulTime", "fmi2GetRealStatus")
                    };
                    s.log(
                        Status::Discard,
                        Category::StatusDiscard,
                        &format!("{function}: {name} is not available here; ask {getter}"),
                    );
                    return Ok(Status::Discard);
                }
                (other, _) => {
                    return Err(format!(
                        "status kind {other} is not an fmi2StatusKind (0 fmi2DoStepStatus, 1 fmi2PendingStatus, \
                         2 fmi2LastSuccessfulTime, 3 fmi2Terminated)"
                    ));
                }
            };
            result = Ok(value);
            Ok(Status::Ok)
        });
        match result {
            Ok(value) if status == Status::Ok => Ok(value),
            _ => Err(status),
        }
    }

    /// Refuses a function of an optional capability this FMU does not declare.
    pub fn unsupported(&mut self, function: &str, mask: Mask, capability: &str) -> Status {
        self.call(function, mask, |_| {
            Err(format!(
                "not supported: the modelDescription declares {capability}"
            ))
        })
    }

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            phase: self.phase,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            terminated: self.terminated,
            values_dirty: self.values_dirty,
            model: self.model.clone(),
        }
    }

    fn restore(&mut self, snapshot: &Snapshot<M>) {
        self.phase = snapshot.phase;
        self.time = snapshot.time;
        self.start_time = snapshot.start_time;
        self.stop_time = snapshot.stop_time;
        self.terminated = snapshot.terminated;
        self.values_dirty = true;
        self.model = snapshot.model.clone();
    }

    fn saved_state_index(&self, handle: *const Snapshot<M>) -> Result<usize, Refusal> {
        self.saved_states.iter().position(|saved| std::ptr::eq(&**saved, handle)).ok_or_else(|| {
            format!(
                "the FMU state {handle:p} was not made by this instance ({}) or was already freed",
                self.logger().instance_name()
            )
        })
    }

    /// `fmi2GetFMUstate`: stores the instance's state into `existing` or a new handle.
    pub fn get_fmu_state(
        &mut self,
        existing: *const Snapshot<M>,
    ) -> Result<*const Snapshot<M>, Status> {
        let mut handle = Err(Status::Error);
        let status = self.call("fmi2GetFMUstate", masks::FMU_STATE, |s| {
            let snapshot = s.snapshot();
            if existing.is_null() {
                s.saved_states.push(Box::new(snapshot));
                handle = Ok(&**s.saved_states.last().expect("just pushed") as *const Snapshot<M>);
            } else {
                let index = s.saved_state_index(existing)?;
                *s.saved_states[index] = snapshot;
                handle = Ok(existing);
            }
            s.log(
                Status::Ok,
                Category::Events,
                &format!("saved the state at t = {}", s.time),
            );
            Ok(Status::Ok)
        });
        if status == Status::Ok {
            handle
        } else {
            Err(status)
        }
    }

    pub fn set_fmu_state(&mut self, handle: *const Snapshot<M>) -> Status {
        self.call("fmi2SetFMUstate", masks::FMU_STATE, |s| {
            if handle.is_null() {
                return Err("the FMU state is NULL; pass a state from fmi2GetFMUstate or fmi2DeSerializeFMUstate".into());
            }
            let index = s.saved_state_index(handle)?;
            let snapshot = (*s.saved_states[index]).clone();
            s.restore(&snapshot);
            s.log(Status::Ok, Category::Events, &format!("restored the state of t = {}", s.time));
            Ok(Status::Ok)
        })
    }

    pub fn free_fmu_state(&mut self, handle: *const Snapshot<M>) -> Status {
        self.call("fmi2FreeFMUstate", masks::FMU_STATE, |s| {
            if handle.is_null() {
                return Ok(Status::Ok);
            }
            let index = s.saved_state_index(handle)?;
            s.saved_states.swap_remove(index);
            Ok(Status::Ok)
        })
    }

    fn serialized(&self, handle: *const Snapshot<M>) -> Result<Vec<u8>, Refusal> {
        if handle.is_null() {
            return Err("the FMU state is NULL; pass a state from fmi2GetFMUstate".into());
        }
        let index = self.saved_state_index(handle)?;
        Ok(state::encode(&self.saved_states[index], self.guid))
    }

    pub fn serialized_fmu_state_size(
        &mut self,
        handle: *const Snapshot<M>,
    ) -> Result<usize, Status> {
        let mut size = Err(Status::Error);
        let status = self.call("fmi2SerializedFMUstateSize", masks::FMU_STATE, |s| {
            size = Ok(s.serialized(handle)?.len());
            Ok(Status::Ok)
        });
        if status == Status::Ok {
            size
        } else {
            Err(status)
        }
    }

    /// `fmi2SerializeFMUstate` into a buffer of `capacity` bytes.
    pub fn serialize_fmu_state(
        &mut self,
        handle: *const Snapshot<M>,
        capacity: usize,
    ) -> Result<Vec<u8>, Status> {
        let mut bytes = Err(Status::Error);
        let status = self.call("fmi2SerializeFMUstate", masks::FMU_STATE, |s| {
            let encoded = s.serialized(handle)?;
            if encoded.len() > capacity {
                return Err(format!(
                    "the buffer holds {capacity} bytes but the state needs {}; ask fmi2SerializedFMUstateSize first",
                    encoded.len()
                ));
            }
            bytes = Ok(encoded);
            Ok(Status::Ok)
        });
        if status == Status::Ok {
            bytes
        } else {
            Err(status)
        }
    }

    pub fn deserialize_fmu_state(
        &mut self,
        bytes: &[u8],
        existing: *const Snapshot<M>,
    ) -> Result<*const Snapshot<M>, Status> {
        let mut handle = Err(Status::Error);
        let status = self.call("fmi2DeSerializeFMUstate", masks::FMU_STATE, |s| {
            let snapshot = state::decode::<M>(bytes, s.guid).map_err(|error| error.0)?;
            // The checksum catches accidents, not edits: a state past initialization must hold
            // parameters that initialization accepts (a forged max_internal_step of 1e-109 made
            // the next fmi2DoStep run forever; found by fmi2-host's fuzzer).
            if matches!(snapshot.phase, Phase::StepComplete | Phase::StepFailed | Phase::Terminated) {
                snapshot.model.clone().exit_initialization_mode(snapshot.start_time).map_err(|message| {
                    format!("the serialized state is past initialization, but its parameters are refused: {message}")
                })?;
            }
            if existing.is_null() {
                s.saved_states.push(Box::new(snapshot));
                handle = Ok(&**s.saved_states.last().expect("just pushed") as *const Snapshot<M>);
            } else {
                let index = s.saved_state_index(existing)?;
                *s.saved_states[index] = snapshot;
                handle = Ok(existing);
            }
            Ok(Status::Ok)
        });
        if status == Status::Ok {
            handle
        } else {
            Err(status)
        }
    }
}

/// The C type a status function returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusType {
    Status,
    Real,
    Integer,
    Boolean,
    String,
}

/// The value of a status query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StatusValue {
    LastSuccessfulTime(f64),
    Terminated(bool),
}

/// Builds the logger of a new instance; `None` when the name is unusable.
pub fn instance_name(name: &str) -> Option<CString> {
    if name.is_empty() {
        None
    } else {
        CString::new(name).ok()
    }
}
