//! A fixed-step co-simulation master of an SSP file with libcosim's coupling semantics, on
//! the rust-fmi project's `fmi` crate as the importer: the sweeps' fast engine.
//!
//! The semantics are libcosim's as `tests/test_engines.py` pins them (docs/scenarios.md):
//! - every bound value of the SSP's SSVs is set after fmi2Instantiate and before
//!   fmi2SetupExperiment (start 0, no stop time), parameters and initial outputs alike
//!   (libcosim's SSP loader sets only parameters and inputs; our SSPs bind nothing else);
//! - initial outputs are propagated: in initialization mode, N rounds (N components) of "set
//!   every component's inputs, then read every output"; then each component gets its inputs
//!   and leaves initialization mode, and the outputs are read again: sample 0;
//! - each step is a Jacobi exchange: every component sets its inputs and steps, then every
//!   output is read (the sample of that communication point) and becomes the next inputs;
//! - the clock is integer nanoseconds: t_n = n h_ns / 1e9, the step t_{n+1} - t_n in double
//!   ([`Clock::Nanoseconds`]); [`Clock::Accumulated`] is FMPy's and Ecos's instead, t += h with
//!   h the step size, which tells how much of a difference between engines the clock explains;
//! - a component's fmi2Discard ends the run at the last good point ("escape"), an fmi2Error
//!   of fmi2DoStep ends it as "failed", one in instantiation or initialization as "refused".

pub mod ssp;

#[cfg(feature = "python")]
mod python;

use std::cell::RefCell;
use std::io::Cursor;
use std::path::Path;
use std::sync::Once;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::{Fmi2Error, schema::ScalarVariableElement};
use fmi::traits::FmiImport;

use ssp::{Type, Value};

#[derive(Debug)]
pub enum Error {
    /// The SSP file is unreadable or not what the master supports.
    Ssp(String),
    /// The fmi crate could not import an FMU.
    Import(String),
    Io(std::io::Error),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Ssp(m) => write!(f, "SSP: {m}"),
            Error::Import(m) => write!(f, "FMU import: {m}"),
            Error::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Io(e)
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Complete,
    /// A component returned fmi2Discard from fmi2DoStep (the plant's finite-time escape).
    Escape,
    /// A component refused instantiation, a start value or initialization.
    Refused,
    /// fmi2Error or fmi2Fatal from fmi2DoStep or a read.
    Failed,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Complete => "complete",
            Status::Escape => "escape",
            Status::Refused => "refused",
            Status::Failed => "failed",
        }
    }
}

/// The result of a run: every output connector of the SSD at communication points 0..rows.
pub struct Outcome {
    pub system: String,
    pub status: Status,
    /// Why the run ended early: the FMU's message, else "".
    pub message: String,
    /// `<component>.<connector>` of each column.
    pub names: Vec<String>,
    /// Row-major, `rows × names.len()`; Integer and Boolean outputs as f64 (true = 1).
    pub values: Vec<f64>,
    pub rows: usize,
    pub step_size_ns: i64,
    /// The last good communication point, ns.
    pub last_time_ns: i64,
    /// The FMUs' non-OK messages, `STATUS: component: text`.
    pub log: Vec<String>,
}

// -- the FMUs' messages ------------------------------------------------------------------

struct FmuMessage {
    component: String,
    status: &'static str,
    text: String,
}

thread_local! {
    /// The FMUs call the logger on the thread that called them: one run's messages.
    static MESSAGES: RefCell<Vec<FmuMessage>> = const { RefCell::new(Vec::new()) };
}

struct FmuLog;

impl log::Log for FmuLog {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        // fmi-sys forwards the FMU logger with module path "logger", the instance name as
        // target and the status as level (fmi2Discard: Trace; fmi2Error and fmi2Fatal: Error).
        if record.module_path() != Some("logger") {
            return;
        }
        let status = match record.level() {
            log::Level::Trace => "DISCARD",
            log::Level::Warn => "WARNING",
            log::Level::Error => "ERROR",
            _ => return,
        };
        MESSAGES.with_borrow_mut(|m| {
            m.push(FmuMessage {
                component: record.target().to_owned(),
                status,
                text: record.args().to_string(),
            })
        });
    }
    fn flush(&self) {}
}

fn capture_fmu_messages() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        // Another logger in the process wins: the messages are then only missing from the log.
        if log::set_logger(&FmuLog).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
    MESSAGES.with_borrow_mut(Vec::clear);
}

/// The last message of `status` in this run, else `fallback`.
fn last_message(status: &str, fallback: String) -> String {
    MESSAGES.with_borrow(|m| {
        m.iter()
            .rev()
            .find(|m| m.status == status)
            .map(|m| m.text.clone())
            .unwrap_or(fallback)
    })
}

// -- the components ----------------------------------------------------------------------

/// One component: its FMU, its instance and where its values go in the output row.
struct Slave {
    /// Keeps the extracted FMU (and its loaded library) for the instance's lifetime.
    _import: Fmi2Import,
    instance: InstanceCS,
    name: String,
    reals: (Vec<u32>, Vec<usize>),
    integers: (Vec<u32>, Vec<usize>),
    booleans: (Vec<u32>, Vec<usize>),
    real_buffer: Vec<f64>,
    integer_buffer: Vec<i32>,
    boolean_buffer: Vec<i32>,
    /// Value references of the connected inputs, and the output-row column each reads.
    inputs: Vec<u32>,
    input_sources: Vec<usize>,
    input_buffer: Vec<f64>,
}

impl Slave {
    fn set_inputs(&mut self, row: &[f64]) -> Result<(), Fmi2Error> {
        for (value, &column) in self.input_buffer.iter_mut().zip(&self.input_sources) {
            *value = row[column];
        }
        if !self.inputs.is_empty() {
            self.instance.set_real(&self.inputs, &self.input_buffer)?;
        }
        Ok(())
    }

    fn get_outputs(&mut self, row: &mut [f64]) -> Result<(), Fmi2Error> {
        if !self.reals.0.is_empty() {
            self.instance
                .get_real(&self.reals.0, &mut self.real_buffer)?;
            for (v, &c) in self.real_buffer.iter().zip(&self.reals.1) {
                row[c] = *v;
            }
        }
        if !self.integers.0.is_empty() {
            self.instance
                .get_integer(&self.integers.0, &mut self.integer_buffer)?;
            for (v, &c) in self.integer_buffer.iter().zip(&self.integers.1) {
                row[c] = f64::from(*v);
            }
        }
        if !self.booleans.0.is_empty() {
            self.instance
                .get_boolean(&self.booleans.0, &mut self.boolean_buffer)?;
            for (v, &c) in self.boolean_buffer.iter().zip(&self.booleans.1) {
                row[c] = if *v != 0 { 1.0 } else { 0.0 };
            }
        }
        Ok(())
    }
}

fn value_reference(import: &Fmi2Import, component: &str, name: &str) -> Result<(u32, Type), Error> {
    let variable = import
        .model_description()
        .model_variable_by_name(name)
        .map_err(|_| Error::Ssp(format!("{component} has no variable {name:?}")))?;
    let typed = match variable.elem {
        ScalarVariableElement::Real(_) => Type::Real,
        ScalarVariableElement::Integer(_) => Type::Integer,
        ScalarVariableElement::Boolean(_) => Type::Boolean,
        _ => {
            return Err(Error::Ssp(format!(
                "{component}.{name}: a type the master does not exchange"
            )));
        }
    };
    Ok((variable.value_reference, typed))
}

/// Every call's failure in instantiation and initialization is a refusal.
fn refused(component: &str, call: &str, e: impl std::fmt::Display) -> (Status, String) {
    (
        Status::Refused,
        last_message("ERROR", format!("{component}: {call}: {e}")),
    )
}

fn set_binding(slave: &mut Slave, import_vr: (u32, Type), value: Value) -> Result<(), Fmi2Error> {
    let vr = [import_vr.0];
    match (import_vr.1, value) {
        (Type::Real, Value::Real(v)) => slave.instance.set_real(&vr, &[v]).map(drop),
        (Type::Integer, Value::Integer(v)) => slave.instance.set_integer(&vr, &[v]).map(drop),
        (Type::Boolean, Value::Boolean(v)) => {
            slave.instance.set_boolean(&vr, &[i32::from(v)]).map(drop)
        }
        (Type::Real, Value::Integer(v)) => slave.instance.set_real(&vr, &[f64::from(v)]).map(drop),
        _ => Err(Fmi2Error::Error),
    }
}

/// How the master counts time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clock {
    /// libcosim's: t_n = n h_ns / 1e9 from integer nanoseconds, the step t_{n+1} - t_n.
    Nanoseconds,
    /// FMPy's and Ecos's: t_{n+1} = t_n + h in double, the step h.
    Accumulated,
}

/// Runs the SSP file at `path` up to `stop_time` (the SSD's DefaultExperiment if `None`).
pub fn run(path: &Path, stop_time: Option<f64>) -> Result<Outcome, Error> {
    run_with_clock(path, stop_time, Clock::Nanoseconds)
}

/// [`run`] on the given clock.
pub fn run_with_clock(path: &Path, stop_time: Option<f64>, clock: Clock) -> Result<Outcome, Error> {
    let system = ssp::read(path)?;
    run_system_with_clock(&system, stop_time, clock)
}

/// Runs a read SSP.
pub fn run_system(system: &ssp::System, stop_time: Option<f64>) -> Result<Outcome, Error> {
    run_system_with_clock(system, stop_time, Clock::Nanoseconds)
}

/// [`run_system`] on the given clock.
pub fn run_system_with_clock(
    system: &ssp::System,
    stop_time: Option<f64>,
    clock: Clock,
) -> Result<Outcome, Error> {
    capture_fmu_messages();
    let stop_time = stop_time.unwrap_or(system.stop_time);
    // libcosim's duration: the step size rounded to whole nanoseconds.
    let step_size_ns = (system.step_size * 1e9).round() as i64;
    let n_steps = (stop_time / system.step_size).round() as i64;

    // The output row: every output connector, in SSD order.
    let mut names = Vec::new();
    let mut columns = Vec::new(); // (component index, connector)
    for (i, c) in system.components.iter().enumerate() {
        for (name, _) in &c.outputs {
            names.push(format!("{}.{name}", c.name));
            columns.push((i, name.as_str()));
        }
    }
    let column_of = |component: usize, connector: &str| {
        columns
            .iter()
            .position(|&(i, n)| i == component && n == connector)
            .ok_or_else(|| {
                Error::Ssp(format!(
                    "a connection starts at {}.{connector}, which is no output connector",
                    system.components[component].name
                ))
            })
    };

    let mut outcome = Outcome {
        system: system.name.clone(),
        status: Status::Complete,
        message: String::new(),
        names: names.clone(),
        values: Vec::new(),
        rows: 0,
        step_size_ns,
        last_time_ns: 0,
        log: Vec::new(),
    };
    let finish = |mut outcome: Outcome| {
        outcome.log = MESSAGES.with_borrow(|m| {
            m.iter()
                .map(|m| format!("{}: {}: {}", m.status, m.component, m.text))
                .collect()
        });
        Ok(outcome)
    };

    // Instantiate every component, then bind, set up and enter initialization (SSD order).
    let mut slaves = Vec::with_capacity(system.components.len());
    for (i, c) in system.components.iter().enumerate() {
        let import: Fmi2Import = fmi::import::new(Cursor::new(c.fmu.as_slice()))
            .map_err(|e| Error::Import(format!("{}: {e}", c.name)))?;
        let mut typed: [(Vec<u32>, Vec<usize>); 3] = Default::default();
        for (name, _) in &c.outputs {
            let (vr, t) = value_reference(&import, &c.name, name)?;
            let slot = &mut typed[t as usize];
            slot.0.push(vr);
            slot.1.push(column_of(i, name)?);
        }
        let mut inputs = Vec::new();
        let mut input_sources = Vec::new();
        for connection in system.connections.iter().filter(|k| k.to.0 == i) {
            let (vr, t) = value_reference(&import, &c.name, &connection.to.1)?;
            let from = &system.components[connection.from.0];
            let source_type = from
                .outputs
                .iter()
                .find(|(n, _)| *n == connection.from.1)
                .map(|o| o.1);
            if t != Type::Real || source_type != Some(Type::Real) {
                return Err(Error::Ssp(format!(
                    "{}.{} -> {}.{}: the master exchanges Real connections only",
                    from.name, connection.from.1, c.name, connection.to.1
                )));
            }
            inputs.push(vr);
            input_sources.push(column_of(connection.from.0, &connection.from.1)?);
        }
        // loggingOn = false: the FMUs then log what explains a non-OK status (warnings,
        // discards, errors) and nothing per call (loggingOn = true turns on logAll).
        let instance = match import.instantiate_cs(&c.name, false, false) {
            Ok(instance) => instance,
            Err(e) => {
                (outcome.status, outcome.message) = refused(&c.name, "fmi2Instantiate", e);
                return finish(outcome);
            }
        };
        let [reals, integers, booleans] = typed;
        slaves.push(Slave {
            _import: import,
            instance,
            name: c.name.clone(),
            real_buffer: vec![0.0; reals.0.len()],
            integer_buffer: vec![0; integers.0.len()],
            boolean_buffer: vec![0; booleans.0.len()],
            reals,
            integers,
            booleans,
            input_buffer: vec![0.0; inputs.len()],
            inputs,
            input_sources,
        });
    }
    for (slave, c) in slaves.iter_mut().zip(&system.components) {
        let name = slave.name.clone();
        for binding in &c.bindings {
            let vr = value_reference(&slave._import, &name, &binding.name)?;
            if let Err(e) = set_binding(slave, vr, binding.value) {
                (outcome.status, outcome.message) =
                    refused(&name, &format!("start value of {}", binding.name), e);
                return finish(outcome);
            }
        }
        if let Err(e) = slave.instance.setup_experiment(None, 0.0, None) {
            (outcome.status, outcome.message) = refused(&name, "fmi2SetupExperiment", e);
            return finish(outcome);
        }
        if let Err(e) = Common::enter_initialization_mode(&mut slave.instance) {
            (outcome.status, outcome.message) = refused(&name, "fmi2EnterInitializationMode", e);
            return finish(outcome);
        }
    }

    // Propagate the initial outputs: N rounds of set inputs / read outputs, then exit.
    let mut row = vec![0.0; names.len()];
    for _ in 0..slaves.len() {
        for slave in &mut slaves {
            if let Err(e) = slave.set_inputs(&row) {
                (outcome.status, outcome.message) = refused(&slave.name, "fmi2SetReal", e);
                return finish(outcome);
            }
        }
        for slave in &mut slaves {
            if let Err(e) = slave.get_outputs(&mut row) {
                (outcome.status, outcome.message) = refused(&slave.name, "fmi2GetReal", e);
                return finish(outcome);
            }
        }
    }
    for slave in &mut slaves {
        let exited = slave
            .set_inputs(&row)
            .and_then(|_| Common::exit_initialization_mode(&mut slave.instance).map(drop));
        if let Err(e) = exited {
            (outcome.status, outcome.message) =
                refused(&slave.name, "fmi2ExitInitializationMode", e);
            return finish(outcome);
        }
    }
    for slave in &mut slaves {
        if let Err(e) = slave.get_outputs(&mut row) {
            (outcome.status, outcome.message) = refused(&slave.name, "fmi2GetReal", e);
            return finish(outcome);
        }
    }
    let mut values = Vec::with_capacity((n_steps as usize + 1) * names.len());
    values.extend_from_slice(&row);
    let mut rows = 1;

    // The Jacobi steps.
    let mut accumulated = 0.0;
    'steps: for n in 0..n_steps {
        let (t, h) = match clock {
            Clock::Nanoseconds => {
                let t = (n * step_size_ns) as f64 / 1e9;
                (t, ((n + 1) * step_size_ns) as f64 / 1e9 - t)
            }
            Clock::Accumulated => (accumulated, system.step_size),
        };
        accumulated += system.step_size;
        for slave in &mut slaves {
            let stepped = slave
                .set_inputs(&row)
                .and_then(|_| slave.instance.do_step(t, h, true).map(drop));
            if let Err(e) = stepped {
                (outcome.status, outcome.message) = match e {
                    Fmi2Error::Discard => (
                        Status::Escape,
                        last_message("DISCARD", format!("{}: fmi2Discard", slave.name)),
                    ),
                    e => (
                        Status::Failed,
                        last_message("ERROR", format!("{}: fmi2DoStep: {e}", slave.name)),
                    ),
                };
                break 'steps;
            }
        }
        for slave in &mut slaves {
            if let Err(e) = slave.get_outputs(&mut row) {
                outcome.status = Status::Failed;
                outcome.message =
                    last_message("ERROR", format!("{}: fmi2GetReal: {e}", slave.name));
                break 'steps;
            }
        }
        values.extend_from_slice(&row);
        rows += 1;
    }
    for slave in &mut slaves {
        // The run's result is in; a refusal to terminate changes nothing of it.
        let _ = Common::terminate(&mut slave.instance);
    }
    outcome.last_time_ns = (rows as i64 - 1) * step_size_ns;
    outcome.values = values;
    outcome.rows = rows;
    finish(outcome)
}
