//! One FMU instance: the FMI 2.0 Co-Simulation state machine and its argument checks, in
//! safe Rust. `exports` turns C calls into calls of these methods. Value access is in
//! `instance/values.rs`, saved and serialized states in `instance/fmu_state.rs`.

use std::ffi::CString;
use std::hash::Hasher;

use fnv::FnvHasher;

use crate::ffi::{self, Status};
use crate::logging::{Category, Logger};
use crate::model::{Model, StepOutcome};
use crate::state::{Phase, Snapshot};
use crate::variables::VariableTable;

mod fmu_state;
pub mod masks;
mod model_exchange;
mod values;

pub use masks::Mask;
pub use model_exchange::{
    DiscreteStates, IntegratorStep, OdeVector, event_indicator_count, state_count,
};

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
    /// Instantiated as `fmi2ModelExchange` (else Co-Simulation).
    model_exchange: bool,
    /// The FMI 3.0 view of the table for an instance of the FMI 3.0 front end, whose log
    /// lines name FMI 3.0 value references ([`Instance::describe_variable`]); `None` for FMI 2.0.
    fmi3: Option<&'static crate::fmi3::Interface>,
}

/// A hash of the GUID (64-bit FNV-1a), stored in the header.
pub fn guid_hash(guid: &str) -> u64 {
    let mut hasher = FnvHasher::default();
    hasher.write(guid.as_bytes());
    hasher.finish()
}

/// Whether `communication_point` is the instance's time up to a few rounding errors of the
/// importer's own time arithmetic.
fn is_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

pub(crate) fn describe_real(value: f64) -> String {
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
            model_exchange: false,
            fmi3: None,
        }
    }

    /// Makes a new instance one of the FMI 3.0 front end, whose view of the table is `interface`.
    pub fn set_fmi3(&mut self, interface: &'static crate::fmi3::Interface) {
        self.fmi3 = Some(interface);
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
        self.call_for(function, mask, body)
            .unwrap_or_else(|status| status)
    }

    /// [`Instance::call`] for a function that hands back a result: `Err` carries the status
    /// of a refusal, which is logged as an error.
    pub fn call_for<T>(
        &mut self,
        function: &str,
        mask: Mask,
        body: impl FnOnce(&mut Self) -> Result<T, Refusal>,
    ) -> Result<T, Status> {
        if !mask.contains(self.phase) {
            self.log_error(
                function,
                &format!(
                    "not allowed in state {}; allowed in: {}",
                    self.phase.name(),
                    mask.describe()
                ),
            );
            return Err(Status::Error);
        }
        body(self).map_err(|message| {
            self.log_error(function, &message);
            Status::Error
        })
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
            s.phase = if s.model_exchange {
                Phase::EventMode
            } else {
                Phase::StepComplete
            };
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
        // The inner `Err` is a status query answered with fmi2Discard and a log line.
        self.call_for(function, masks::GET_STATUS, |s| {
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
                    return Ok(Err(Status::Discard));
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
                    return Ok(Err(Status::Discard));
                }
                (other, _) => {
                    return Err(format!(
                        "status kind {other} is not an fmi2StatusKind (0 fmi2DoStepStatus, 1 fmi2PendingStatus, \
                         2 fmi2LastSuccessfulTime, 3 fmi2Terminated)"
                    ));
                }
            };
            Ok(Ok(value))
        })
        .and_then(|answer| answer)
    }

    /// Refuses a function of an optional capability this FMU does not declare.
    pub fn unsupported(&mut self, function: &str, mask: Mask, capability: &str) -> Status {
        self.call(function, mask, |_| {
            Err(format!(
                "not supported: the modelDescription declares {capability}"
            ))
        })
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

#[cfg(test)]
mod tests {
    use super::guid_hash;

    #[test]
    fn guid_hash_is_64_bit_fnv_1a() {
        // Test vectors of the FNV reference (isthe.com/chongo/tech/comp/fnv).
        assert_eq!(guid_hash(""), 0xCBF2_9CE4_8422_2325);
        assert_eq!(guid_hash("a"), 0xAF63_DC4C_8601_EC8C);
        assert_eq!(guid_hash("foobar"), 0x8594_4171_F739_67E8);
    }
}
