//! Random call-sequence fuzzing of the interfaces beyond FMI 2.0 Co-Simulation: FMI 3.0
//! Co-Simulation (every FMU) and FMI 2.0 and FMI 3.0 Model Exchange (the plant, where that
//! version's modelDescription declares `<ModelExchange>`; every other FMU must refuse it),
//! through the real C ABI, against the table of [`machine`](super::machine).
//!
//! Each call is predicted (exactly where the state, a NULL, a wrong length or value
//! reference or the interface decides, as a set where the numbers do) and checked:
//! no crash or hang, no panic caught at the boundary, the status the predicted one, every
//! fmi*Error with an error line that starts with the function's C name (and, for a refusal
//! by state, names the state), every Warning/Discard with a line of its category unless
//! that category is off, no line worse than the status, no line on an instance the call
//! was not given, and no NaN (or Boolean other than 0/1) handed back with fmi*OK.
//!
//! The FMI 3.0 CS calls are in `fmi3.rs` (with the FMU-state calls of every interface), the
//! Model Exchange calls of both versions in `model_exchange.rs`.

mod fmi3;
mod fmu_state;
mod model_exchange;

use std::collections::{BTreeMap, VecDeque};
use std::ffi::c_int;
use std::fmt;
use std::sync::atomic::Ordering;

use super::arguments::handles_where;
use super::machine::{Call, Interface, State, allowed};
use super::model::initial_categories;
use super::oracle::{check_instantiation_lines, line_checks, no_lines_elsewhere, status_lines};
use super::{FuzzConfig, FuzzFailure, Progress};
use crate::ffi::*;
use crate::fmi3::Fmu3;
use crate::log::{LogLine, LogSink};
use crate::prng::Rng;

/// What a run of one interface did.
#[derive(Clone, Debug, Default)]
pub struct InterfaceStats {
    pub interface: Option<Interface>,
    pub calls: u64,
    /// Calls per C function.
    pub per_function: BTreeMap<&'static str, u64>,
    /// Returned statuses, OK to Fatal.
    pub statuses: [u64; 5],
    /// Calls on a live instance per state (in [`State::ALL`] order).
    pub per_state: [u64; 7],
    pub refused_by_state: u64,
    pub instances: u64,
    pub refused_instantiations: u64,
    pub log_lines: u64,
    pub discards: u64,
    pub states_restored: u64,
    pub deserialized: u64,
}

impl fmt::Display for InterfaceStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [ok, warning, discard, error, fatal] = self.statuses;
        write!(
            f,
            "{}: {} calls (OK {ok}, Warning {warning}, Discard {discard}, Error {error}, Fatal {fatal}), \
             {} refused by state, {} instances ({} instantiations refused), {} log lines, \
             {} states restored, {} deserialized; per state:",
            self.interface.map_or("?", Interface::name),
            self.calls,
            self.refused_by_state,
            self.instances,
            self.refused_instantiations,
            self.log_lines,
            self.states_restored,
            self.deserialized,
        )?;
        for (state, n) in State::ALL.iter().zip(self.per_state) {
            if n > 0 {
                write!(f, " {} {n}", state.name())?;
            }
        }
        Ok(())
    }
}

/// The statuses a call may return, and for an error the texts one of which its error line
/// must contain (empty: any error line).
struct Prediction {
    expect: Vec<Status>,
    reasons: Vec<String>,
}

fn ok() -> Prediction {
    one_of(&[Status::Ok])
}

fn one_of(set: &[Status]) -> Prediction {
    Prediction {
        expect: set.to_vec(),
        reasons: Vec::new(),
    }
}

fn error(reason: impl Into<String>) -> Prediction {
    error_any(vec![reason.into()])
}

fn error_any(reasons: Vec<String>) -> Prediction {
    Prediction {
        expect: vec![Status::Error],
        reasons,
    }
}

/// What the model knows of an instance (and of a saved state of it).
#[derive(Clone, Debug, PartialEq)]
struct Snap {
    state: State,
    time: f64,
    stop_time: Option<f64>,
    /// Model Exchange: fmi2NewDiscreteStates reported terminateSimulation.
    terminated: bool,
    /// A parameter was set to a value other than its start: initialization may be refused.
    dirty: bool,
    /// Values outside the sane range were set: outputs may be refused.
    wild: bool,
}

impl Snap {
    fn fresh() -> Snap {
        Snap {
            state: State::Instantiated,
            time: 0.0,
            stop_time: None,
            terminated: false,
            dirty: false,
            wild: false,
        }
    }
}

struct Live {
    instance: *mut std::ffi::c_void,
    name: String,
    /// `None` when the log callback or environment was NULL: its lines are lost.
    sink: Option<Box<LogSink>>,
    snap: Snap,
    categories: [bool; 6],
    /// Own state handles with the model's snapshot of each.
    handles: Vec<(usize, Snap)>,
    /// Model Exchange: the last state vector read from it.
    x: Option<Vec<f64>>,
}

impl Live {
    /// The model's snapshot saved under one of this instance's own state handles.
    fn snap_of(&self, handle: usize) -> Snap {
        self.handles
            .iter()
            .find(|h| h.0 == handle)
            .expect("own")
            .1
            .clone()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Target {
    Live(usize),
    Null,
    /// A block of memory that is no instance.
    Fake(usize),
    /// An instance of another FMU (of the same FMI version).
    Foreign,
    /// An instance of this FMU through the other FMI version (FMI 3.0 run) or as
    /// Co-Simulation (Model Exchange run).
    OtherKind,
}

/// An instance outside the fuzzed set, with its own sink.
struct Outsider {
    instance: *mut std::ffi::c_void,
    sink: Box<LogSink>,
    name: String,
    /// Its FMU's fmi2FreeInstance or fmi3FreeInstance, valid while the caller's FMU is.
    free: unsafe extern "C" fn(*mut std::ffi::c_void),
}

impl Drop for Outsider {
    fn drop(&mut self) {
        // SAFETY: the outsider's live instance, freed once, before its sink.
        unsafe { (self.free)(self.instance) }
    }
}

/// Serialized bytes and what deserializing them must do.
struct Blob {
    bytes: Vec<u8>,
    /// `Some`: this FMU's, of this snapshot; `None`: to be refused.
    snap: Option<Snap>,
}

struct Fuzzer<'a> {
    interface: Interface,
    fmu: &'a Fmu3,
    config: &'a FuzzConfig,
    rng: Rng,
    lives: Vec<Live>,
    foreign: Outsider,
    other_kind: Outsider,
    fakes: Vec<Vec<u64>>,
    stale: Vec<usize>,
    blobs: Vec<Blob>,
    trace: VecDeque<String>,
    stats: InterfaceStats,
    call: u64,
    next_name: u64,
    progress: Option<&'a Progress>,
    current: String,
    /// Whether the call under way has well-formed arguments (half of them).
    tame: bool,
    /// Whether the call under way may be handed the other kind's instance: not for a call
    /// that the FMI 2.0 CS instance of a Model Exchange run accepts.
    allow_other_kind: bool,
}

/// Runs `config.calls` calls of `interface` on `target`; `foreign` supplies an instance
/// and serialized bytes of another FMU.
pub fn run_interface(
    interface: Interface,
    target: &Fmu3,
    foreign: &Fmu3,
    config: &FuzzConfig,
    progress: Option<&Progress>,
) -> Result<InterfaceStats, FuzzFailure> {
    let fail = |message: String| FuzzFailure {
        fmu: target.id().to_owned(),
        seed: config.seed,
        call: 0,
        message,
        trace: Vec::new(),
    };
    let mut rng = Rng::new(config.seed ^ ((interface as u64 + 1) * 0x9e37_79b9_7f4a_7c15));
    let fakes = vec![
        vec![0u64; 32],
        (0..32).map(|_| rng.next_u64() | 1).collect(),
    ];
    let fmi3 = interface.is_fmi3();
    let (foreign, foreign_bytes) = Fuzzer::outsider(foreign, fmi3, "foreign").map_err(fail)?;
    // This FMU's FMI 2.0 Co-Simulation instance: the other FMI version's for an FMI 3.0
    // run, the other interface type's for a Model Exchange one.
    let (other_kind, other_bytes) = Fuzzer::outsider(target, false, "other-kind").map_err(fail)?;
    let mut fuzzer = Fuzzer {
        interface,
        fmu: target,
        config,
        rng,
        lives: Vec::new(),
        foreign,
        other_kind,
        fakes,
        stale: Vec::new(),
        blobs: [foreign_bytes, other_bytes]
            .into_iter()
            .map(|bytes| Blob { bytes, snap: None })
            .collect(),
        trace: VecDeque::new(),
        stats: InterfaceStats {
            interface: Some(interface),
            ..InterfaceStats::default()
        },
        call: 0,
        next_name: 0,
        progress,
        current: String::new(),
        tame: false,
        allow_other_kind: true,
    };
    let result = fuzzer.run();
    fuzzer.tear_down();
    result.map(|()| fuzzer.stats.clone())
}

impl Fuzzer<'_> {
    /// An initialized, stepped Co-Simulation instance of `fmu` (FMI 3.0 or 2.0) and the
    /// serialized bytes of its state.
    fn outsider(fmu: &Fmu3, fmi3: bool, tag: &str) -> Result<(Outsider, Vec<u8>), String> {
        let sink = LogSink::new();
        let name = format!("{tag}-{}", fmu.id());
        let name_c = std::ffi::CString::new(name.as_str()).expect("no NUL");
        let mut bytes = Vec::new();
        let instance = if fmi3 {
            let token = std::ffi::CString::new(fmu.description.instantiation_token.as_str())
                .expect("no NUL");
            let b = &fmu.binding;
            // SAFETY: live strings and sink for the call; the sink outlives the instance
            // (the `Outsider` frees the instance first).
            unsafe {
                let i = b.fmi3InstantiateCoSimulation(
                    name_c.as_ptr(),
                    token.as_ptr(),
                    std::ptr::null(),
                    false,
                    false,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    sink.environment(),
                    Some(crate::fmi3::log_message),
                    None,
                );
                if !i.is_null() {
                    b.fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0);
                    b.fmi3ExitInitializationMode(i);
                    let (mut e, mut t, mut r, mut l) = (0u8, 0u8, 0u8, 0.0);
                    b.fmi3DoStep(
                        i,
                        0.0,
                        1e-3,
                        false,
                        (&raw mut e).cast(),
                        (&raw mut t).cast(),
                        (&raw mut r).cast(),
                        &mut l,
                    );
                    let mut state = std::ptr::null_mut();
                    b.fmi3GetFMUState(i, &mut state);
                    let mut size = 0usize;
                    b.fmi3SerializedFMUStateSize(i, state, &mut size);
                    bytes = vec![0u8; size];
                    b.fmi3SerializeFMUState(i, state, bytes.as_mut_ptr(), size);
                    b.fmi3FreeFMUState(i, &mut state);
                }
                i
            }
        } else {
            let instance = crate::instance::Instantiation::new(&fmu.fmi2, &name, false);
            let c = instance.call(&fmu.fmi2);
            // The sink moves into the outsider; the instance logs into the same box.
            let moved = instance.sink;
            let f = &fmu.fmi2.library.f;
            if !c.is_null() {
                // SAFETY: a live instance, plain arguments and pointers to locals.
                unsafe {
                    (f.setup_experiment)(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0);
                    (f.enter_initialization_mode)(c);
                    (f.exit_initialization_mode)(c);
                    (f.do_step)(c, 0.0, 1e-3, FMI2_TRUE);
                    let mut state: FmuState = std::ptr::null_mut();
                    (f.get_fmu_state)(c, &mut state);
                    let mut size = 0usize;
                    (f.serialized_fmu_state_size)(c, state, &mut size);
                    bytes = vec![0u8; size];
                    (f.serialize_fmu_state)(c, state, bytes.as_mut_ptr().cast(), size);
                    (f.free_fmu_state)(c, &mut state);
                }
            }
            let lines = moved.take();
            if c.is_null() || lines.iter().any(|l| l.status != 0) {
                return Err(format!("setting up {name} failed: {lines:?}"));
            }
            return Ok((
                Outsider {
                    instance: c,
                    sink: moved,
                    name,
                    free: f.free_instance,
                },
                bytes,
            ));
        };
        let lines = sink.take();
        if instance.is_null() || bytes.is_empty() || lines.iter().any(|l| l.status != 0) {
            return Err(format!("setting up {name} failed: {lines:?}"));
        }
        Ok((
            Outsider {
                instance,
                sink,
                name,
                free: *fmu
                    .binding
                    .fmi3FreeInstance
                    .as_ref()
                    .map_err(|e| e.to_string())?,
            },
            bytes,
        ))
    }

    fn tear_down(&mut self) {
        for live in std::mem::take(&mut self.lives) {
            self.free_raw(live.instance);
        }
    }

    fn free_raw(&self, instance: *mut std::ffi::c_void) {
        // SAFETY: `instance` is whatever the caller hands to fmiFreeInstance (live, NULL or
        // no instance, which the FMU must refuse), freed at most once.
        unsafe {
            if self.interface.is_fmi3() {
                self.fmu.binding.fmi3FreeInstance(instance)
            } else {
                (self.fmu.fmi2.library.f.free_instance)(instance)
            }
        }
    }

    fn failure(&self, message: String) -> FuzzFailure {
        let mut trace: Vec<String> = self.trace.iter().cloned().collect();
        trace.push(format!("#{} {}   <-- here", self.call, self.current));
        FuzzFailure {
            fmu: self.fmu.id().to_owned(),
            seed: self.config.seed,
            call: self.call,
            message: format!("[{}] {message}", self.interface.name()),
            trace,
        }
    }

    fn run(&mut self) -> Result<(), FuzzFailure> {
        while self.call < self.config.calls {
            self.tame = self.rng.chance(0.5);
            self.current.clear();
            if let Some(p) = self.progress {
                p.calls.store(self.call, Ordering::Relaxed);
            }
            let function = match self.interface {
                Interface::Fmi3CoSimulation => self.step_fmi3(),
                _ => self.step_model_exchange(),
            }
            .map_err(|m| self.failure(m))?;
            *self.stats.per_function.entry(function).or_default() += 1;
            self.stats.calls += 1;
            if self.trace.len() >= self.config.trace_len {
                self.trace.pop_front();
            }
            let text = std::mem::take(&mut self.current);
            self.trace.push_back(format!("#{} {text}", self.call));
            self.call += 1;
        }
        Ok(())
    }

    /// The C name of a function in the fuzzed FMI version.
    pub(super) fn named(&self, fmi2: &'static str, fmi3: &'static str) -> &'static str {
        if self.interface.is_fmi3() { fmi3 } else { fmi2 }
    }

    fn describe(&mut self, text: String) {
        if let Some(p) = self.progress {
            *p.current.lock().unwrap_or_else(|e| e.into_inner()) = text.clone();
        }
        self.current = text;
    }

    // ----- arguments -----

    /// An adversarial choice only on an untame call: `weights[0]` is the well-formed one.
    fn choose(&mut self, weights: &[u32]) -> usize {
        if self.tame {
            0
        } else {
            self.rng.weighted(weights)
        }
    }

    fn odd(&mut self, p: f64) -> bool {
        !self.tame && self.rng.chance(p)
    }

    /// A live instance mostly; NULL, fake memory, another FMU's or another kind's instance.
    fn pick_target(&mut self) -> Target {
        if !self.lives.is_empty() && (self.tame || self.rng.chance(0.85)) {
            return Target::Live(self.rng.below(self.lives.len()));
        }
        match self.rng.below(4) {
            0 => Target::Null,
            1 => Target::Fake(self.rng.below(self.fakes.len())),
            2 => Target::Foreign,
            _ if !self.allow_other_kind => Target::Null,
            _ => Target::OtherKind,
        }
    }

    fn instance(&self, target: Target) -> *mut std::ffi::c_void {
        match target {
            Target::Live(i) => self.lives[i].instance,
            Target::Null => std::ptr::null_mut(),
            Target::Fake(i) => self.fakes[i].as_ptr() as *mut std::ffi::c_void,
            Target::Foreign => self.foreign.instance,
            Target::OtherKind => self.other_kind.instance,
        }
    }

    fn live(&mut self, target: Target) -> Option<&mut Live> {
        match target {
            Target::Live(i) => self.lives.get_mut(i),
            _ => None,
        }
    }

    fn snap(&self, target: Target) -> Option<&Snap> {
        match target {
            Target::Live(i) => Some(&self.lives[i].snap),
            _ => None,
        }
    }

    /// A handle: own (valid), NULL, stale (freed), another instance's, or made up.
    fn pick_handle(&mut self, target: Target) -> (usize, &'static str) {
        // Collected exactly as long (not through `handles_where`): the FMU's heap, and so
        // which freed handle addresses come back, depends on the host's allocations too.
        let own: Vec<usize> = match target {
            Target::Live(i) => self.lives[i].handles.iter().map(|h| h.0).collect(),
            _ => Vec::new(),
        };
        if !own.is_empty() && (self.tame || self.rng.chance(0.6)) {
            return (*self.rng.pick(&own), "own");
        }
        let (value, kind) = self.pick_other_handle(target);
        // A freed handle's address may have been handed out again, to this instance.
        if own.contains(&value) {
            (value, "own")
        } else {
            (value, kind)
        }
    }

    fn pick_other_handle(&mut self, target: Target) -> (usize, &'static str) {
        let others = handles_where(self.lives.iter().map(|l| &l.handles[..]), |j| {
            Target::Live(j) != target
        });
        match self.rng.below(4) {
            0 => (0, "NULL"),
            1 if !self.stale.is_empty() => (*self.rng.pick(&self.stale.clone()), "stale"),
            2 if !others.is_empty() => (*self.rng.pick(&others), "another instance's"),
            _ => (
                *self.rng.pick(&[8usize, 0xdead_beef, usize::MAX - 7]),
                "made up",
            ),
        }
    }

    // ----- the prediction before the arguments -----

    /// The prediction when `target` is no live instance, or its state refuses `call`.
    fn by_target_or_state(&mut self, call: Call, target: Target) -> Option<Prediction> {
        let interface = self.interface;
        let Some(snap) = self.snap(target) else {
            return Some(match target {
                Target::Foreign => error("instantiated from another FMU"),
                Target::OtherKind if interface.is_fmi3() => error("instantiated from another FMU"),
                Target::OtherKind => error("instantiated as fmi2CoSimulation"),
                _ => error_any(Vec::new()),
            });
        };
        let state = snap.state;
        if allowed(interface, call, state) {
            return None;
        }
        if call.is_model_exchange_only() && !interface.is_model_exchange() {
            // A Co-Simulation instance: refused whatever its state, the reason is the FMU's.
            return Some(error_any(Vec::new()));
        }
        self.stats.refused_by_state += 1;
        Some(error(format!("not allowed in state {}", state.name())))
    }

    // ----- the oracle -----

    /// Checks the status and the log lines of a call against the prediction.
    fn check(
        &mut self,
        function: &str,
        target: Target,
        raw: c_int,
        p: &Prediction,
    ) -> Result<Status, String> {
        if let Some(snap) = self.snap(target) {
            self.stats.per_state[snap.state as usize] += 1;
        }
        let status = Status::from_raw(raw)
            .filter(|s| !(self.interface.is_fmi3() && *s == Status::Pending))
            .ok_or_else(|| format!("{function} returned {raw}, which is no status"))?;
        self.stats.statuses[(status as usize).min(4)] += 1;
        if status >= Status::Fatal {
            return Err(format!(
                "{function} returned {}: nothing here is fatal",
                status.name()
            ));
        }
        let (lines, name, categories) = match target {
            Target::Live(i) => {
                let live = &self.lives[i];
                (
                    live.sink.as_ref().map(|s| s.take()),
                    Some(live.name.clone()),
                    live.categories,
                )
            }
            Target::Foreign => (
                Some(self.foreign.sink.take()),
                Some(self.foreign.name.clone()),
                initial_categories(false),
            ),
            Target::OtherKind => (
                Some(self.other_kind.sink.take()),
                Some(self.other_kind.name.clone()),
                initial_categories(false),
            ),
            _ => (None, None, [false; 6]),
        };
        self.check_lines_elsewhere(target)?;
        if !p.expect.contains(&status) {
            return Err(format!(
                "{function} returned {} but the model expects {:?} {:?}; log: {lines:?}",
                status.name(),
                p.expect,
                p.reasons
            ));
        }
        let Some(lines) = lines else {
            return Ok(status);
        };
        // The other kind's instance is an FMI 2.0 one and logs in FMI 2.0's format.
        let fmi3_lines = self.interface.is_fmi3() && target != Target::OtherKind;
        self.check_lines(function, &lines, name.as_deref(), &categories, fmi3_lines)?;
        status_lines(function, status, &lines, &p.reasons, &categories)?;
        Ok(status)
    }

    fn check_lines(
        &mut self,
        function: &str,
        lines: &[LogLine],
        name: Option<&str>,
        categories: &[bool; 6],
        fmi3_lines: bool,
    ) -> Result<(), String> {
        self.stats.log_lines += lines.len() as u64;
        for line in lines {
            line_checks(line, categories)?;
            if !fmi3_lines {
                if line.format.as_deref() != Some("%s") {
                    return Err(format!("a log line was not formatted with \"%s\": {line}"));
                }
                if line.instance_name.as_deref() != name {
                    return Err(format!("a log line carries another instance name: {line}"));
                }
            }
            // The shared FMU-state and free functions name themselves in FMI 2.0's words on
            // an FMI 2.0 instance's logger, which does not translate.
            let other_words =
                !fmi3_lines && self.interface.is_fmi3() && line.text().starts_with("fmi2");
            if line.status != 0 && !line.text().starts_with(function) && !other_words {
                return Err(format!(
                    "a line of a non-OK status does not start with {function}: {line}"
                ));
            }
        }
        Ok(())
    }

    /// No instance other than `target` may have logged during the call.
    fn check_lines_elsewhere(&self, target: Target) -> Result<(), String> {
        let lives = self.lives.iter().enumerate().filter_map(|(i, live)| {
            Some((live.name.as_str(), live.sink.as_deref()?)).filter(|_| Target::Live(i) != target)
        });
        let outsiders = [
            (&self.foreign, Target::Foreign),
            (&self.other_kind, Target::OtherKind),
        ]
        .into_iter()
        .filter(|(_, t)| *t != target)
        .map(|(outsider, _)| (outsider.name.as_str(), &*outsider.sink));
        no_lines_elsewhere(target, lives.chain(outsiders))
    }

    /// After fmiFreeInstance of a live instance: its lines and its handles.
    fn retire(&mut self, i: usize, function: &str) -> Result<(), String> {
        let live = self.lives.swap_remove(i);
        if let Some(sink) = &live.sink {
            let lines = sink.take();
            let categories = live.categories;
            self.check_lines(
                function,
                &lines,
                Some(&live.name),
                &categories,
                self.interface.is_fmi3(),
            )?;
            if lines.iter().any(|l| l.status != 0) {
                return Err(format!("{function} logged {lines:?}"));
            }
        }
        self.stale.extend(live.handles.iter().map(|h| h.0));
        if self.stale.len() > 64 {
            self.stale.drain(..32);
        }
        Ok(())
    }

    /// The freed foreign or other-kind instance refuses and still works afterwards.
    fn check_outsider_refused_free(&self, target: Target) -> Result<(), String> {
        let outsider = match target {
            Target::Foreign => &self.foreign,
            Target::OtherKind => &self.other_kind,
            _ => return Ok(()),
        };
        let lines = outsider.sink.take();
        if !lines
            .iter()
            .any(|l| l.status == 3 && l.text().contains("instantiated from another FMU"))
        {
            return Err(format!(
                "freeing {} through this FMU logged no refusal: {lines:?}",
                outsider.name
            ));
        }
        Ok(())
    }

    /// A Float64 handed back with OK must be a number.
    fn check_finite(&self, function: &str, values: &[f64]) -> Result<(), String> {
        match values.iter().position(|v| !v.is_finite()) {
            Some(i) => Err(format!(
                "{function} returned OK with value {i} = {}",
                values[i]
            )),
            None => Ok(()),
        }
    }
}

/// `pointer`, or NULL where the call is to get a NULL argument.
fn nulled<T>(null: bool, pointer: *mut T) -> *mut T {
    if null { std::ptr::null_mut() } else { pointer }
}

/// [`nulled`] for a read-only argument.
fn nulled_const<T>(null: bool, pointer: *const T) -> *const T {
    if null { std::ptr::null() } else { pointer }
}

/// `note` where `on` (an argument made NULL or odd), for a call's description; else nothing.
fn noted(on: bool, note: &str) -> &str {
    if on { note } else { "" }
}
