//! One FMU instance and what it does, in safe Rust, for either front end. A front end's
//! function checks the state ([`Instance::allow`]) and its arguments, then calls one method
//! here, which calls the model; a refusal comes back as `Err` with its reason, which
//! [`boundary::enter`](super::boundary::enter) logs. Value access is in `instance/values.rs`,
//! saved and serialized states in `instance/fmu_state.rs`, Model Exchange in
//! `instance/model_exchange.rs`.

use std::ffi::CString;

use super::boundary::Identity;
use super::fmu_state::Snapshot;
use super::logging::{Category, Logger};
use super::machine::{Mask, Phase};
use super::model::{Model, StepOutcome};
use super::status::Status;
use super::variables::VariableTable;
use super::words::Words;

mod fmu_state;
mod model_exchange;
mod values;

pub use model_exchange::{IntegratorStep, OdeVector};

/// Marks memory as an instance of this export layer (ASCII "QTFMU-I2").
pub const INSTANCE_MAGIC: u64 = 0x5154_464D_552D_4932;

/// The part of an instance that is the same for every model, at the start of its memory,
/// so that an instance of another FMU of this layer, or of the other front end, is
/// recognised and refused.
#[repr(C)]
pub struct Header {
    pub magic: u64,
    /// [`Identity::hash`] of the front end that made the instance.
    pub identity_hash: u64,
    pub logger: Logger,
}

/// Why a call is refused: logged as an error, prefixed with the function's name.
pub type Refusal = String;

/// How a front end names a variable of the table (by its index, the FMI 2.0 value
/// reference) in a log line, as its importer knows it.
pub trait VariableNames: Sync {
    fn describe(&self, table_index: u32, name: &str) -> String;
}

/// An FMU instance.
#[repr(C)]
pub struct Instance<M: Model> {
    header: Header,
    table: &'static VariableTable<M>,
    identity: &'static Identity,
    words: &'static Words,
    names: &'static dyn VariableNames,
    phase: Phase,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    terminated: bool,
    values_dirty: bool,
    model: M,
    saved_states: Vec<Box<Snapshot<M>>>,
    /// Instantiated for Model Exchange (else Co-Simulation).
    model_exchange: bool,
}

/// Whether `communication_point` is the instance's time up to a few rounding errors of the
/// importer's own time arithmetic.
fn is_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

pub fn describe_real(value: f64) -> String {
    if value.is_nan() {
        "NaN".to_owned()
    } else {
        format!("{value}")
    }
}

/// An instance name as the logger keeps it; `None` when it is empty or holds a NUL.
pub fn instance_name(name: &str) -> Option<CString> {
    if name.is_empty() {
        None
    } else {
        CString::new(name).ok()
    }
}

/// What a front end gives each instance it makes: the table and identity of its FMU, its
/// words and how it names variables.
#[derive(Clone, Copy)]
pub struct FrontEnd<M: 'static> {
    pub table: &'static VariableTable<M>,
    pub identity: &'static Identity,
    pub words: &'static Words,
    pub names: &'static dyn VariableNames,
}

impl<M: Model> Instance<M> {
    pub fn new(front_end: FrontEnd<M>, logger: Logger, model_exchange: bool) -> Self {
        Instance {
            header: Header {
                magic: INSTANCE_MAGIC,
                identity_hash: front_end.identity.hash,
                logger,
            },
            table: front_end.table,
            identity: front_end.identity,
            words: front_end.words,
            names: front_end.names,
            phase: Phase::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            values_dirty: true,
            model: M::new(),
            saved_states: Vec::new(),
            model_exchange,
        }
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

    /// Whether the simulation ended early (an escape): FMI 2.0's `fmi2Terminated`.
    pub fn terminated(&self) -> bool {
        self.terminated
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    pub fn words(&self) -> &'static Words {
        self.words
    }

    pub fn is_model_exchange(&self) -> bool {
        self.model_exchange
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

    /// The state check of a function that may be called in the phases of `mask`.
    pub fn allow(&self, mask: Mask) -> Result<(), Refusal> {
        if mask.contains(self.phase) {
            Ok(())
        } else {
            Err(self.not_allowed(mask))
        }
    }

    #[cold]
    #[inline(never)]
    fn not_allowed(&self, mask: Mask) -> Refusal {
        format!(
            "not allowed in state {}; allowed in: {}",
            self.words.phase(self.phase),
            mask.describe(self.words)
        )
    }

    /// After a caught panic the model may be half-updated: only reading, resetting, freeing
    /// and restoring a saved state remain allowed.
    pub fn enter_error_state(&mut self, function: &str, panic_message: &str) {
        self.phase = Phase::Error;
        let words = self.words;
        self.log(
            Status::Error,
            Category::StatusError,
            &format!(
                "{function}: internal error (a Rust panic, caught at the FMI boundary): {panic_message}. \
                 The instance is now in the Error state: call {}, {} or {}, \
                 and please report this as a bug",
                words.reset, words.set_fmu_state, words.free_instance
            ),
        );
    }

    /// Turns the categories `categories` on or off; all of them when there are none.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<Status, Refusal> {
        if categories.is_empty() {
            self.header.logger.set_all(logging_on);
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
            self.header.logger.set(category, logging_on);
        }
        Ok(Status::Ok)
    }

    pub fn setup_experiment(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Status, Refusal> {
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
        self.start_time = start_time;
        self.time = start_time;
        self.stop_time = stop_time;
        Ok(Status::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<Status, Refusal> {
        self.phase = Phase::InitializationMode;
        self.values_dirty = true;
        Ok(Status::Ok)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<Status, Refusal> {
        let (start_time, words) = (self.start_time, self.words);
        let warnings = self.model.exit_initialization_mode(start_time).map_err(|message| {
            format!(
                "{message}. The instance stays in {}: change the parameter and call {} again, or {}",
                words.phase(Phase::InitializationMode),
                words.exit_initialization_mode,
                words.reset
            )
        })?;
        self.values_dirty = true;
        self.phase = if self.model_exchange {
            Phase::EventMode
        } else {
            Phase::StepComplete
        };
        for warning in &warnings {
            self.log(
                Status::Warning,
                Category::StatusWarning,
                &format!("{}: {warning}", words.exit_initialization_mode),
            );
        }
        self.log(
            Status::Ok,
            Category::Events,
            &format!("initialized at t = {start_time}"),
        );
        Ok(if warnings.is_empty() {
            Status::Ok
        } else {
            Status::Warning
        })
    }

    pub fn terminate(&mut self) -> Result<Status, Refusal> {
        self.phase = Phase::Terminated;
        Ok(Status::Ok)
    }

    pub fn reset(&mut self) -> Result<Status, Refusal> {
        self.model = M::new();
        self.phase = Phase::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.terminated = false;
        self.values_dirty = true;
        Ok(Status::Ok)
    }

    /// One communication step from `communication_point` over `step_size`. An escape ends
    /// the step early, keeps the last good state and returns Discard (FMI 2.0, 4.2.3).
    pub fn do_step(&mut self, communication_point: f64, step_size: f64) -> Result<Status, Refusal> {
        if !(step_size > 0.0 && step_size.is_finite()) {
            return Err(format!(
                "communicationStepSize = {} must be a finite number > 0",
                describe_real(step_size)
            ));
        }
        if !communication_point.is_finite() || !is_close(communication_point, self.time) {
            return Err(format!(
                "currentCommunicationPoint = {} but the instance is at t = {}; \
                 step from the last communication point (or restore a saved state first)",
                describe_real(communication_point),
                self.time
            ));
        }
        let end = communication_point + step_size;
        if let Some(stop) = self.stop_time
            && end > stop
            && !is_close(end, stop)
        {
            return Err(format!(
                "a step to t = {end} goes past stopTime = {stop} set in {}",
                self.words.setup_experiment
            ));
        }
        let start = self.time;
        match self.model.do_step(start, step_size) {
            StepOutcome::Complete => {
                self.time = end;
                self.values_dirty = true;
                Ok(Status::Ok)
            }
            StepOutcome::Refused { reason } => Err(reason),
            StepOutcome::Terminated { elapsed, reason } => {
                self.time = start + elapsed.clamp(0.0, step_size);
                self.values_dirty = true;
                self.terminated = true;
                self.phase = Phase::StepFailed;
                let words = self.words;
                self.log(
                    Status::Discard,
                    Category::StatusDiscard,
                    &format!(
                        "{}: the step from t = {start} to t = {end} stopped at t = {}: {reason}. \
                         The last good state is kept; {} is true",
                        words.do_step, self.time, words.terminated
                    ),
                );
                Ok(Status::Discard)
            }
        }
    }

    /// Refuses a function of an optional capability this FMU does not declare.
    pub fn unsupported(&self, capability: &str) -> Result<Status, Refusal> {
        Err(format!(
            "not supported: the modelDescription declares {capability}"
        ))
    }
}
