//! Random call-sequence fuzzing of an FMU through its real C ABI, against a model of the
//! FMI 2.0 Co-Simulation state machine.
//!
//! Every step picks one of the 34 functions and random, often adversarial, arguments: wrong
//! states, NULL components and arrays, a component of another FMU, a block of memory that is
//! no instance, unknown and wrong-type value references, NaN/±Inf/huge values, `h <= 0`,
//! mismatched communication points, freed, foreign and made-up FMU state handles, serialized
//! bytes that are truncated, bit-flipped, of another FMU or format version, or forged with a
//! valid checksum. The model predicts each status (exactly where the FMI standard and the
//! export layer's documented checks fix it, as a set where the numbers decide) and the oracle
//! checks after every call:
//!
//! * no crash and no hang (a hang stops the run; the `fuzz` binary has a watchdog);
//! * the status is one of the five statuses a synchronous FMU may return, and the predicted one;
//! * every fmi2Error comes with an error log line on the instance's logger, naming the function
//!   (and, for a refusal by state, the state); every fmi2Discard/fmi2Warning with a line
//!   unless its category was switched off; no line of a category that is off, every line
//!   formatted with `"%s"` and carrying the instance's name;
//! * no panic was caught at the FMI boundary (a caught panic is a bug too);
//! * values read with fmi2OK are finite (Booleans 0 or 1), parameters and inputs read back as
//!   last set (or restored, or reset), serialized bytes carry the FMU's identity and the
//!   saved state's header, and `fmi2LastSuccessfulTime`/`fmi2Terminated` agree with the model.

use std::collections::VecDeque;
use std::ffi::{CString, c_int};
use std::fmt::Write as _;
use std::ptr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use crate::ffi::*;
use crate::fmu::Fmu;
use crate::library::FUNCTION_NAMES;
use crate::log::{CATEGORIES, LogLine, LogSink};
use crate::model_description::{BaseType, Causality, ScalarVariable};
use crate::prng::Rng;
use crate::state_bytes;

/// The FMI states of a synchronous Co-Simulation slave (FMI 2.0, 4.2.4); `Error` is the
/// state after a caught panic (or a restored state saved in it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

impl Phase {
    pub const ALL: [Phase; 6] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::Terminated,
        Phase::Error,
    ];

    pub fn name(self) -> &'static str {
        state_bytes::PHASES[self as usize]
    }

    fn from_index(i: u8) -> Phase {
        Phase::ALL[usize::from(i)]
    }
}

/// The 34 functions of FMI 2.0 CS, in the order of [`FUNCTION_NAMES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    pub const ALL: [Function; 34] = {
        use Function::*;
        [
            GetTypesPlatform,
            GetVersion,
            SetDebugLogging,
            Instantiate,
            FreeInstance,
            SetupExperiment,
            EnterInitializationMode,
            ExitInitializationMode,
            Terminate,
            Reset,
            GetReal,
            GetInteger,
            GetBoolean,
            GetString,
            SetReal,
            SetInteger,
            SetBoolean,
            SetString,
            GetFmuState,
            SetFmuState,
            FreeFmuState,
            SerializedFmuStateSize,
            SerializeFmuState,
            DeSerializeFmuState,
            GetDirectionalDerivative,
            SetRealInputDerivatives,
            GetRealOutputDerivatives,
            DoStep,
            CancelStep,
            GetStatus,
            GetRealStatus,
            GetIntegerStatus,
            GetBooleanStatus,
            GetStringStatus,
        ]
    };

    pub fn name(self) -> &'static str {
        FUNCTION_NAMES[self as usize]
    }

    /// Whether the function takes an instance (all but the two platform queries and
    /// fmi2Instantiate).
    pub fn takes_component(self) -> bool {
        !matches!(
            self,
            Function::GetTypesPlatform | Function::GetVersion | Function::Instantiate
        )
    }
}

/// Whether FMI 2.0 CS allows `function` in `phase` (FMI 2.0.x, section 4.2.4, the state
/// machine of a Co-Simulation slave and its table of permitted calls), for an FMU that
/// steps synchronously (no StepInProgress or StepCanceled). The export layer's masks in
/// `fmi2-export/src/instance.rs` implement the same table; this is the independent copy that
/// the fuzzer and the misuse tests hold it to.
pub fn allowed(function: Function, phase: Phase) -> bool {
    use Function::*;
    use Phase::*;
    match function {
        GetTypesPlatform | GetVersion | Instantiate => true,
        SetDebugLogging | FreeInstance | Reset => true,
        SetupExperiment | EnterInitializationMode => phase == Instantiated,
        ExitInitializationMode => phase == InitializationMode,
        Terminate => matches!(phase, StepComplete | StepFailed),
        GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => {
            phase != Instantiated
        }
        SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => {
            matches!(phase, Instantiated | InitializationMode | StepComplete)
        }
        GetFmuState
        | SetFmuState
        | FreeFmuState
        | SerializedFmuStateSize
        | SerializeFmuState
        | DeSerializeFmuState => true,
        GetRealOutputDerivatives => matches!(phase, StepComplete | StepFailed | Terminated | Error),
        DoStep => phase == StepComplete,
        // Only while an asynchronous step is in progress, which never happens here.
        CancelStep => false,
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
            matches!(phase, StepComplete | StepFailed | Terminated)
        }
    }
}

/// The export layer's tolerance for a communication point (`instance.rs`, `is_close`).
pub fn is_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

/// What an instance's model knows about it.
#[derive(Clone, Debug, PartialEq)]
struct Snap {
    phase: Phase,
    /// `None` after an fmi2Discard until fmi2GetRealStatus tells it.
    time: Option<f64>,
    start_time: f64,
    stop_time: Option<f64>,
    terminated: bool,
    /// A parameter was set since instantiation or reset: initialization may be refused.
    dirty: bool,
    /// Values outside the sane range were set, or the state was forged: outputs may be
    /// non-finite (and are then refused with fmi2Error).
    wild: bool,
    /// The value (bit pattern) of each parameter and input, by value reference.
    known: Vec<Option<u64>>,
}

/// Categories as the export layer's logger keeps them: with loggingOn all, without it only
/// the warning and discard categories (errors are always logged).
fn initial_categories(on: bool) -> [bool; 6] {
    if on {
        [true; 6]
    } else {
        [false, true, true, false, false, false]
    }
}

fn category_enabled(categories: &[bool; 6], name: &str) -> bool {
    match name {
        "logStatusError" | "logStatusFatal" => true,
        other => CATEGORIES
            .iter()
            .position(|c| *c == other)
            .is_some_and(|i| categories[i]),
    }
}

struct Live {
    component: Component,
    name: String,
    /// `None` when the instance was given a NULL componentEnvironment: its lines are lost.
    sink: Option<Box<LogSink>>,
    snap: Snap,
    categories: [bool; 6],
    /// Valid state handles of this instance, with the model's snapshot of each.
    handles: Vec<(usize, Snap)>,
}

#[derive(Clone)]
enum BlobKind {
    /// Serialized by this FMU: deserializes to the snapshot.
    Own(Snap),
    /// Serialized by another FMU.
    Foreign,
}

struct Blob {
    bytes: Vec<u8>,
    kind: BlobKind,
}

/// What deserializing some bytes must do.
enum Decode {
    /// Decode to this snapshot.
    Accept(Snap),
    /// Decode (to this snapshot, or to whatever the header says) or be refused: the
    /// parameters inside decide.
    AcceptOrRefuse(Option<Snap>),
    Refuse,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Target {
    Live(usize),
    Null,
    Foreign,
    Fake(usize),
}

#[derive(Clone, Debug)]
enum Expect {
    Is(Status),
    OneOf(Vec<Status>),
}

impl Expect {
    fn admits(&self, s: Status) -> bool {
        match self {
            Expect::Is(e) => *e == s,
            Expect::OneOf(set) => set.contains(&s),
        }
    }
}

/// A prediction: the status(es) and, for fmi2Error, the reasons that apply: an error line
/// must contain one of them (when several checks fail, the order in which the export layer
/// makes them decides which one it names).
struct Prediction {
    expect: Expect,
    reasons: Vec<String>,
}

fn ok() -> Prediction {
    Prediction {
        expect: Expect::Is(Status::Ok),
        reasons: Vec::new(),
    }
}

fn error(reason: impl Into<String>) -> Prediction {
    error_any(vec![reason.into()])
}

fn error_any(reasons: Vec<String>) -> Prediction {
    Prediction {
        expect: Expect::Is(Status::Error),
        reasons,
    }
}

fn one_of(set: &[Status]) -> Prediction {
    Prediction {
        expect: Expect::OneOf(set.to_vec()),
        reasons: Vec::new(),
    }
}

fn refused_by_state(phase: Phase) -> Prediction {
    error(format!("not allowed in state {}", phase.name()))
}

/// Settings of a fuzz run.
#[derive(Clone, Debug)]
pub struct FuzzConfig {
    pub seed: u64,
    pub calls: u64,
    /// Live instances of the fuzzed FMU at most.
    pub max_instances: usize,
    /// How many of the last calls a failure report shows.
    pub trace_len: usize,
}

impl Default for FuzzConfig {
    fn default() -> Self {
        FuzzConfig {
            seed: 1,
            calls: 10_000,
            max_instances: 4,
            trace_len: 40,
        }
    }
}

/// Progress for a watchdog in another thread.
#[derive(Default)]
pub struct Progress {
    pub calls: AtomicU64,
    pub current: Mutex<String>,
}

/// What a run did.
#[derive(Clone, Debug, Default)]
pub struct FuzzStats {
    pub calls: u64,
    pub per_function: Vec<u64>,
    /// Count of each returned status, fmi2OK to fmi2Pending.
    pub statuses: [u64; 6],
    pub instances: u64,
    pub refused_instantiations: u64,
    pub log_lines: u64,
    pub mask_refusals: u64,
    pub discards: u64,
    pub states_saved: u64,
    pub states_restored: u64,
    pub deserialized: u64,
    pub deserialize_refused: u64,
    /// Calls per FMI state of the target (for coverage).
    pub per_phase: [u64; 6],
    /// Calls per function and FMI state of the target.
    pub per_function_phase: Vec<[u64; 6]>,
    /// The last calls of the run (as many as `FuzzConfig::trace_len`).
    pub last_calls: Vec<String>,
}

impl std::fmt::Display for FuzzStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} calls ({} fmi2OK, {} fmi2Warning, {} fmi2Discard, {} fmi2Error); {} instances (+{} refused), \
             {} refusals by state, {} escapes/discards, {} states saved, {} restored, {} deserialized, \
             {} corrupt/foreign bytes refused, {} log lines; calls per state {:?}; functions never called: {}",
            self.calls,
            self.statuses[0],
            self.statuses[1],
            self.statuses[2],
            self.statuses[3],
            self.instances,
            self.refused_instantiations,
            self.mask_refusals,
            self.discards,
            self.states_saved,
            self.states_restored,
            self.deserialized,
            self.deserialize_refused,
            self.log_lines,
            self.per_phase,
            {
                let missing: Vec<&str> = Function::ALL
                    .iter()
                    .filter(|f| self.per_function.get(**f as usize).copied().unwrap_or(0) == 0)
                    .map(|f| f.name())
                    .collect();
                if missing.is_empty() {
                    "none".to_owned()
                } else {
                    missing.join(", ")
                }
            }
        )
    }
}

/// A failed oracle: where, and the calls that led there.
#[derive(Debug)]
pub struct FuzzFailure {
    pub fmu: String,
    pub seed: u64,
    pub call: u64,
    pub message: String,
    pub trace: Vec<String>,
}

impl std::fmt::Display for FuzzFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "fuzzing {} (seed {}) failed at call #{}: {}",
            self.fmu, self.seed, self.call, self.message
        )?;
        writeln!(
            f,
            "replay: cargo run --release -p fmi2-host --bin fuzz -- --fmu {} --seed {} --calls {}",
            self.fmu,
            self.seed,
            self.call + 1
        )?;
        writeln!(f, "last calls:")?;
        for line in &self.trace {
            writeln!(f, "  {line}")?;
        }
        Ok(())
    }
}

const PANIC_TEXT: &str = "a Rust panic, caught at the FMI boundary";

/// The fuzzer over one FMU, with one instance of another FMU for foreign components and
/// foreign serialized states.
struct Fuzzer<'a> {
    target: &'a Fmu,
    foreign: &'a Fmu,
    config: &'a FuzzConfig,
    rng: Rng,
    lives: Vec<Live>,
    foreign_component: Component,
    foreign_sink: Box<LogSink>,
    foreign_name: String,
    /// Blocks of memory that are no instance (zeroes, random bytes).
    fakes: Vec<Vec<u64>>,
    /// Handle values that were freed (or belonged to freed instances).
    stale: Vec<usize>,
    blobs: Vec<Blob>,
    trace: VecDeque<String>,
    stats: FuzzStats,
    call: u64,
    /// Sane values of the model per vr, and the variables by vr.
    variables: Vec<Option<ScalarVariable>>,
    defaults: Vec<Option<u64>>,
    guid: CString,
    is_plant: bool,
    next_name: u64,
    progress: Option<&'a Progress>,
    /// Description of the call under way, for the trace.
    current: String,
    /// Whether the call under way has well-formed arguments (half of them do, so that
    /// sequences get deep into the state machine; the other half are adversarial).
    tame: bool,
}

fn encode_bits(v: &ScalarVariable, text: &str) -> Option<u64> {
    match v.base_type {
        BaseType::Real => text.parse::<f64>().ok().map(f64::to_bits),
        BaseType::Integer => text.parse::<i32>().ok().map(|i| i as u32 as u64),
        BaseType::Boolean => match text {
            "true" | "1" => Some(1),
            "false" | "0" => Some(0),
            _ => None,
        },
        _ => None,
    }
}

/// Runs `config.calls` random calls on `target`; `foreign` supplies the component and the
/// serialized bytes of another FMU.
pub fn run(
    target: &Arc<Fmu>,
    foreign: &Arc<Fmu>,
    config: &FuzzConfig,
    progress: Option<&Progress>,
) -> Result<FuzzStats, FuzzFailure> {
    let mut fuzzer = Fuzzer::new(target, foreign, config, progress)?;
    let result = fuzzer.run();
    fuzzer.tear_down();
    fuzzer.stats.last_calls = fuzzer.trace.iter().cloned().collect();
    result.map(|()| fuzzer.stats.clone())
}

impl<'a> Fuzzer<'a> {
    fn new(
        target: &'a Fmu,
        foreign: &'a Fmu,
        config: &'a FuzzConfig,
        progress: Option<&'a Progress>,
    ) -> Result<Fuzzer<'a>, FuzzFailure> {
        let fail = |message: String| FuzzFailure {
            fmu: target.id.clone(),
            seed: config.seed,
            call: 0,
            message,
            trace: Vec::new(),
        };
        let n = target.description.vr_end() as usize;
        let mut variables = vec![None; n];
        let mut defaults = vec![None; n];
        for v in &target.description.variables {
            let i = v.value_reference as usize;
            if matches!(v.causality, Causality::Parameter | Causality::Input) {
                defaults[i] = v.start.as_deref().and_then(|s| encode_bits(v, s));
            }
            variables[i] = Some(v.clone());
        }
        let mut rng = Rng::new(config.seed);
        let fakes = vec![
            vec![0u64; 32],
            (0..32).map(|_| rng.next_u64() | 1).collect(),
        ];
        // One instance of the other FMU, initialized and stepped once, kept for the whole run.
        let foreign_sink = LogSink::new();
        let foreign_name = format!("foreign-{}", foreign.id);
        let callbacks = foreign_sink.callbacks(false);
        let name = CString::new(foreign_name.as_str()).expect("no NUL");
        let guid = CString::new(foreign.description.guid.as_str()).expect("no NUL");
        let f = &foreign.library.f;
        // SAFETY: valid strings and callback table for the call; the sink outlives the
        // instance (both are torn down together in `tear_down`).
        let foreign_component = unsafe {
            (f.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                ptr::null(),
                &callbacks,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        if foreign_component.is_null() {
            return Err(fail(format!(
                "{} refused to instantiate: {:?}",
                foreign.id,
                foreign_sink.take()
            )));
        }
        let mut blobs = Vec::new();
        // SAFETY: a live instance of `foreign`, plain arguments and pointers to locals.
        unsafe {
            (f.setup_experiment)(foreign_component, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0);
            (f.enter_initialization_mode)(foreign_component);
            (f.exit_initialization_mode)(foreign_component);
            (f.do_step)(foreign_component, 0.0, 1e-3, FMI2_TRUE);
            let mut state: FmuState = ptr::null_mut();
            (f.get_fmu_state)(foreign_component, &mut state);
            let mut size = 0usize;
            (f.serialized_fmu_state_size)(foreign_component, state, &mut size);
            let mut bytes = vec![0u8; size];
            if (f.serialize_fmu_state)(foreign_component, state, bytes.as_mut_ptr().cast(), size)
                == 0
            {
                blobs.push(Blob {
                    bytes,
                    kind: BlobKind::Foreign,
                });
            }
            (f.free_fmu_state)(foreign_component, &mut state);
        }
        let lines = foreign_sink.take();
        if lines.iter().any(|l| l.status != 0) {
            return Err(fail(format!("setting up {} logged {lines:?}", foreign.id)));
        }
        Ok(Fuzzer {
            target,
            foreign,
            config,
            rng,
            lives: Vec::new(),
            foreign_component,
            foreign_sink,
            foreign_name,
            fakes,
            stale: Vec::new(),
            blobs,
            trace: VecDeque::new(),
            stats: FuzzStats {
                per_function: vec![0; 34],
                per_function_phase: vec![[0; 6]; 34],
                ..FuzzStats::default()
            },
            call: 0,
            variables,
            defaults,
            guid: CString::new(target.description.guid.as_str()).expect("no NUL"),
            is_plant: target.id == "QuadrotorTool",
            next_name: 0,
            progress,
            current: String::new(),
            tame: false,
        })
    }

    fn fresh_snap(&self) -> Snap {
        Snap {
            phase: Phase::Instantiated,
            time: Some(0.0),
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            dirty: false,
            wild: false,
            known: self.defaults.clone(),
        }
    }

    fn tear_down(&mut self) {
        for live in self.lives.drain(..) {
            // SAFETY: a live instance of the target, freed once; its sink is dropped after.
            unsafe { (self.target.library.f.free_instance)(live.component) };
        }
        // SAFETY: the foreign instance, freed once, before its sink.
        unsafe { (self.foreign.library.f.free_instance)(self.foreign_component) };
        self.foreign_component = ptr::null_mut();
    }

    fn failure(&self, message: String) -> FuzzFailure {
        let mut trace: Vec<String> = self.trace.iter().cloned().collect();
        trace.push(format!("#{} {}   <-- here", self.call, self.current));
        FuzzFailure {
            fmu: self.target.id.clone(),
            seed: self.config.seed,
            call: self.call,
            message,
            trace,
        }
    }

    fn run(&mut self) -> Result<(), FuzzFailure> {
        // Relative weights of the 34 functions (in `Function::ALL` order).
        const WEIGHTS: [u32; 34] = [
            1, 1, 4, 3, 2, 8, 10, 12, 3, 3, // platform .. reset
            20, 4, 4, 2, 20, 4, 4, 2, // get/set values
            8, 8, 6, 2, 6, 8, // FMU state
            2, 2, 2, // derivatives
            44, 2, // do step, cancel
            2, 4, 2, 4, 2, // status
        ];
        while self.call < self.config.calls {
            let function = Function::ALL[self.rng.weighted(&WEIGHTS)];
            self.tame = self.rng.chance(0.5);
            self.current.clear();
            if let Some(p) = self.progress {
                p.calls.store(self.call, Ordering::Relaxed);
            }
            self.step(function).map_err(|m| self.failure(m))?;
            self.stats.per_function[function as usize] += 1;
            self.stats.calls += 1;
            if self.trace.len() >= self.config.trace_len {
                self.trace.pop_front();
            }
            self.trace.push_back(format!(
                "#{} {}",
                self.call,
                std::mem::take(&mut self.current)
            ));
            self.call += 1;
        }
        Ok(())
    }

    /// Records the call's description (and hands it to a watchdog).
    fn describe(&mut self, text: String) {
        if let Some(p) = self.progress {
            *p.current.lock().unwrap_or_else(|e| e.into_inner()) = text.clone();
        }
        self.current = text;
    }

    // ----- choosing arguments -----

    /// True with probability `p` in an adversarial call, never in a well-formed one.
    fn odd(&mut self, p: f64) -> bool {
        !self.tame && self.rng.chance(p)
    }

    /// An option by weight in an adversarial call; the first (well-formed) one otherwise.
    fn choose(&mut self, weights: &[u32]) -> usize {
        if self.tame {
            0
        } else {
            self.rng.weighted(weights)
        }
    }

    fn pick_target(&mut self) -> Target {
        if self.lives.is_empty() || self.odd(0.06) {
            return match self.rng.below(4) {
                0 | 1 => Target::Null,
                2 => Target::Foreign,
                _ => Target::Fake(self.rng.below(self.fakes.len())),
            };
        }
        // The states that are hard to reach get their share of calls.
        let rare: Vec<usize> = (0..self.lives.len())
            .filter(|&i| matches!(self.lives[i].snap.phase, Phase::StepFailed | Phase::Error))
            .collect();
        if !rare.is_empty() && self.rng.chance(0.7) {
            return Target::Live(*self.rng.pick(&rare));
        }
        Target::Live(self.rng.below(self.lives.len()))
    }

    fn component(&mut self, target: Target) -> Component {
        match target {
            Target::Live(i) => self.lives[i].component,
            Target::Null => ptr::null_mut(),
            Target::Foreign => self.foreign_component,
            Target::Fake(i) => self.fakes[i].as_mut_ptr().cast(),
        }
    }

    fn phase_of(&self, target: Target) -> Option<Phase> {
        match target {
            Target::Live(i) => Some(self.lives[i].snap.phase),
            _ => None,
        }
    }

    /// A prediction for a call on a target that is no instance of this FMU.
    fn not_mine(target: Target, function: Function) -> Prediction {
        match target {
            Target::Foreign => error(format!(
                "{}: this component was instantiated from another FMU",
                function.name()
            )),
            _ => Prediction {
                expect: Expect::Is(Status::Error),
                reasons: Vec::new(),
            },
        }
    }

    /// Value references for a call of type `t`: mostly of that type, sometimes of another,
    /// unknown, or duplicated. Returns them and whether all are of type `t`.
    fn vrs(&mut self, t: BaseType) -> (Vec<u32>, bool) {
        let of_type: Vec<u32> = self
            .target
            .description
            .of_type(t)
            .map(|v| v.value_reference)
            .collect();
        let end = self.target.description.vr_end();
        let n = match self.rng.weighted(&[5, 40, 45, 10]) {
            0 => 0,
            1 => 1,
            2 => 2 + self.rng.below(7),
            _ => of_type.len().max(1),
        };
        let mut out = Vec::with_capacity(n);
        let mut all_typed = true;
        for k in 0..n {
            let choice = self.choose(&[84, 6, 6, 4]);
            let vr = match choice {
                0 if !of_type.is_empty() => {
                    if n == of_type.len() && k < of_type.len() {
                        of_type[k]
                    } else {
                        *self.rng.pick(&of_type)
                    }
                }
                3 if !out.is_empty() => *self.rng.pick(&out),
                1 | 3 => self.rng.below(end as usize) as u32,
                _ => match self.rng.below(4) {
                    0 => end,
                    1 => u32::MAX,
                    2 => end + self.rng.below(1000) as u32,
                    _ => self.rng.next_u64() as u32 | 0x8000_0000,
                },
            };
            let typed = self
                .variables
                .get(vr as usize)
                .and_then(Option::as_ref)
                .is_some_and(|v| v.base_type == t);
            all_typed &= typed;
            out.push(vr);
        }
        (out, all_typed)
    }

    /// A Real for `vr`: returns it and whether it is sane (outputs stay finite with it).
    fn real_value(&mut self, vr: u32) -> (f64, bool) {
        let v = self.variables.get(vr as usize).and_then(Option::as_ref);
        let start = v.and_then(ScalarVariable::start_real).unwrap_or(0.0);
        let name = v.map(|v| v.name.clone()).unwrap_or_default();
        let (value, sane) = match self.choose(&[55, 12, 10, 6, 17]) {
            0 => (
                start + self.rng.uniform(-0.5, 0.5) * start.abs().max(1.0),
                true,
            ),
            1 => (start, true),
            2 => (
                self.rng.uniform(1e3, 1e8) * if self.rng.chance(0.5) { 1.0 } else { -1.0 },
                false,
            ),
            3 => (
                *self.rng.pick(&[
                    1e300,
                    -1e300,
                    f64::MAX,
                    f64::MIN,
                    f64::MIN_POSITIVE,
                    5e-324,
                    -5e-324,
                ]),
                false,
            ),
            _ => (
                *self
                    .rng
                    .pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, -f64::NAN]),
                false,
            ),
        };
        // The plant's work per step is h / max_internal_step RK4 sub-steps, with no upper
        // bound (see docs/misuse-matrix.md): keep the sub-step at least 0.1 ms so that no
        // call runs for long. Negative and non-finite values still get through (refused).
        if self.is_plant && name == "max_internal_step" && (0.0..1e-4).contains(&value) {
            return (1e-4, false);
        }
        // Rotation-matrix inputs other than R = I make no rotation: outputs may be refused.
        let sane = sane && !name.starts_with("R[") || (name.starts_with("R[") && value == start);
        (value, sane)
    }

    fn integer_value(&mut self) -> i32 {
        match self.choose(&[60, 40]) {
            0 => 1 + self.rng.below(3) as i32,
            _ => {
                let random = self.rng.next_u64() as i32;
                *self.rng.pick(&[0, -1, 4, 7, i32::MIN, i32::MAX, random])
            }
        }
    }

    fn boolean_value(&mut self) -> Boolean {
        match self.choose(&[85, 15]) {
            0 => self.rng.below(2) as Boolean,
            _ => *self.rng.pick(&[2, -1, 255, i32::MIN]),
        }
    }

    /// A state handle for `target`: mostly one of its own, else NULL, freed, another
    /// instance's, or made up.
    fn handle_for(&mut self, target: Target) -> FmuState {
        let own: Vec<usize> = match target {
            Target::Live(i) => self.lives[i].handles.iter().map(|h| h.0).collect(),
            _ => Vec::new(),
        };
        match self.choose(&[70, 6, 10, 8, 6]) {
            0 if !own.is_empty() => *self.rng.pick(&own) as FmuState,
            2 if !self.stale.is_empty() => *self.rng.pick(&self.stale) as FmuState,
            3 => {
                let others: Vec<usize> = self
                    .lives
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| Target::Live(*j) != target)
                    .flat_map(|(_, l)| l.handles.iter().map(|h| h.0))
                    .collect();
                if others.is_empty() {
                    ptr::null_mut()
                } else {
                    *self.rng.pick(&others) as FmuState
                }
            }
            4 => (*self.rng.pick(&[1usize, 8, 0xdead_beef, usize::MAX - 7])) as FmuState,
            _ => ptr::null_mut(),
        }
    }

    fn handle_index(&self, target: Target, handle: FmuState) -> Option<usize> {
        match target {
            Target::Live(i) => self.lives[i]
                .handles
                .iter()
                .position(|h| h.0 == handle as usize),
            _ => None,
        }
    }

    // ----- the oracle -----

    /// Checks a returned status and the log lines of the call against the prediction.
    fn check(
        &mut self,
        function: Function,
        target: Target,
        raw: RawStatus,
        p: &Prediction,
    ) -> Result<Status, String> {
        self.count_phase(function, target);
        let status = Status::from_raw(raw)
            .ok_or_else(|| format!("{} returned {raw}, which is no fmi2Status", function.name()))?;
        self.stats.statuses[status as usize] += 1;
        if matches!(status, Status::Pending | Status::Fatal) {
            return Err(format!(
                "{} returned {}: a synchronous FMU must not (and nothing here is fatal)",
                function.name(),
                status.name()
            ));
        }
        // Lines go to the logger of the instance handed in, or nowhere.
        let (lines, name, categories) = match target {
            Target::Live(i) => {
                let live = &self.lives[i];
                (
                    live.sink.as_ref().map(|s| s.take()),
                    live.name.clone(),
                    live.categories,
                )
            }
            Target::Foreign => (
                Some(self.foreign_sink.take()),
                self.foreign_name.clone(),
                initial_categories(false),
            ),
            _ => (None, String::new(), [false; 6]),
        };
        self.check_lines_elsewhere(target)?;
        if !p.expect.admits(status) {
            return Err(format!(
                "{} returned {} but the model expects {:?}{}; log: {:?}",
                function.name(),
                status.name(),
                p.expect,
                if p.reasons.is_empty() {
                    String::new()
                } else {
                    format!(" ({:?})", p.reasons)
                },
                lines
            ));
        }
        let Some(lines) = lines else {
            return Ok(status);
        };
        self.stats.log_lines += lines.len() as u64;
        self.check_lines(function, &lines, &name, &categories)?;
        let count = |s: Status| lines.iter().filter(|l| l.status == s as c_int).count();
        match status {
            Status::Error => {
                if count(Status::Error) == 0 {
                    return Err(format!(
                        "{} returned fmi2Error without an error log line (lines: {lines:?})",
                        function.name()
                    ));
                }
                if !p.reasons.is_empty()
                    && !lines.iter().any(|l| {
                        l.status == Status::Error as c_int
                            && p.reasons.iter().any(|r| l.text().contains(r.as_str()))
                    })
                {
                    return Err(format!(
                        "{} returned fmi2Error, but no error line gives a reason of {:?}: {lines:?}",
                        function.name(),
                        p.reasons
                    ));
                }
            }
            Status::Discard | Status::Warning => {
                let category = if status == Status::Discard {
                    "logStatusDiscard"
                } else {
                    "logStatusWarning"
                };
                if category_enabled(&categories, category) && count(status) == 0 {
                    return Err(format!(
                        "{} returned {} without a {category} line: {lines:?}",
                        function.name(),
                        status.name()
                    ));
                }
            }
            _ => {}
        }
        if lines.iter().any(|l| l.status > status as c_int) {
            return Err(format!(
                "{} returned {} but logged a worse status: {lines:?}",
                function.name(),
                status.name()
            ));
        }
        Ok(status)
    }

    fn check_lines(
        &self,
        function: Function,
        lines: &[LogLine],
        name: &str,
        categories: &[bool; 6],
    ) -> Result<(), String> {
        for line in lines {
            if line.text().contains(PANIC_TEXT) {
                return Err(format!("a panic was caught inside the FMU: {line}"));
            }
            if line.format.as_deref() != Some("%s") {
                return Err(format!(
                    "a log line was not formatted with \"%s\" (format {:?}): {line}",
                    line.format
                ));
            }
            if line.instance_name.as_deref() != Some(name) {
                return Err(format!(
                    "a log line carries instance name {:?}, not {name:?}: {line}",
                    line.instance_name
                ));
            }
            if !category_enabled(categories, line.category()) {
                return Err(format!(
                    "a line of category {} was logged, which is off ({categories:?}): {line}",
                    line.category()
                ));
            }
            let expected_category = match line.status() {
                Some(Status::Error) => "logStatusError",
                Some(Status::Discard) => "logStatusDiscard",
                Some(Status::Warning) => "logStatusWarning",
                Some(Status::Ok) => "",
                _ => return Err(format!("a log line has status {}: {line}", line.status)),
            };
            if !expected_category.is_empty() && line.category() != expected_category {
                return Err(format!(
                    "a line's category does not match its status: {line}"
                ));
            }
            if line.status != 0 && !line.text().starts_with(function.name()) {
                return Err(format!(
                    "a {} line does not start with the function's name {}: {line}",
                    line.status().map_or("?", Status::name),
                    function.name()
                ));
            }
        }
        Ok(())
    }

    /// No instance other than `target` may have logged anything during the call.
    fn check_lines_elsewhere(&self, target: Target) -> Result<(), String> {
        for (i, live) in self.lives.iter().enumerate() {
            if Target::Live(i) != target
                && let Some(sink) = &live.sink
                && !sink.is_empty()
            {
                return Err(format!(
                    "instance {} logged during a call on another target: {:?}",
                    live.name,
                    sink.take()
                ));
            }
        }
        if target != Target::Foreign && !self.foreign_sink.is_empty() {
            return Err(format!(
                "the foreign instance logged during a call on another target: {:?}",
                self.foreign_sink.take()
            ));
        }
        Ok(())
    }

    fn live(&mut self, target: Target) -> Option<&mut Live> {
        match target {
            Target::Live(i) => Some(&mut self.lives[i]),
            _ => None,
        }
    }

    fn count_phase(&mut self, function: Function, target: Target) {
        if let Some(phase) = self.phase_of(target) {
            self.stats.per_phase[phase as usize] += 1;
            self.stats.per_function_phase[function as usize][phase as usize] += 1;
        }
    }

    /// For a live target: the prediction when a NULL argument (`null`) or the state refuses
    /// the call, either reason being acceptable.
    fn null_or_state(
        &mut self,
        function: Function,
        target: Target,
        null: bool,
    ) -> Option<Prediction> {
        let by_state = self.by_state(function, target);
        match (null, by_state) {
            (false, p) => p,
            (true, None) => Some(error("is NULL")),
            (true, Some(p)) => {
                let mut reasons = p.reasons;
                reasons.push("is NULL".to_owned());
                Some(error_any(reasons))
            }
        }
    }

    /// The state-machine prediction for `function` on `target`, if the state refuses it.
    fn by_state(&mut self, function: Function, target: Target) -> Option<Prediction> {
        match self.phase_of(target) {
            None => Some(Self::not_mine(target, function)),
            Some(phase) if !allowed(function, phase) => {
                self.stats.mask_refusals += 1;
                Some(refused_by_state(phase))
            }
            Some(_) => None,
        }
    }

    // ----- the 34 calls -----

    fn step(&mut self, function: Function) -> Result<(), String> {
        use Function::*;
        match function {
            GetTypesPlatform | GetVersion => self.platform(function),
            SetDebugLogging => self.set_debug_logging(),
            Instantiate => self.instantiate(),
            FreeInstance => self.free_instance(),
            SetupExperiment => self.setup_experiment(),
            EnterInitializationMode | ExitInitializationMode | Terminate | Reset | CancelStep => {
                self.simple(function)
            }
            GetReal | GetInteger | GetBoolean => self.get_values(function),
            GetString => self.get_string(),
            SetReal | SetInteger | SetBoolean => self.set_values(function),
            SetString => self.set_string(),
            GetFmuState => self.get_fmu_state(),
            SetFmuState => self.set_fmu_state(),
            FreeFmuState => self.free_fmu_state(),
            SerializedFmuStateSize | SerializeFmuState => self.serialize(function),
            DeSerializeFmuState => self.deserialize(),
            GetDirectionalDerivative | SetRealInputDerivatives | GetRealOutputDerivatives => {
                self.derivatives(function)
            }
            DoStep => self.do_step(),
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                self.status(function)
            }
        }
    }

    fn platform(&mut self, function: Function) -> Result<(), String> {
        self.describe(format!("{}()", function.name()));
        let (got, want) = if function == Function::GetTypesPlatform {
            (self.target.library.types_platform(), "default")
        } else {
            (self.target.library.version(), "2.0")
        };
        if got != want {
            return Err(format!(
                "{} returned {got:?}, not {want:?}",
                function.name()
            ));
        }
        self.check_lines_elsewhere(Target::Null)
    }

    fn set_debug_logging(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let on: Boolean = *self.rng.pick(&[0, 1, 1, 0, 2]);
        let n = match self.rng.weighted(&[30, 55, 15]) {
            0 => 0,
            1 => 1 + self.rng.below(6),
            _ => 1 + self.rng.below(3),
        };
        let bogus = ["logBogus", "", "%s%n%s", "LOGALL", "logStatusError "];
        let mut names: Vec<Option<CString>> = Vec::with_capacity(n);
        let mut unknown = false;
        let mut null_element = false;
        for _ in 0..n {
            match self.choose(&[88, 8, 4]) {
                0 => names.push(Some(
                    CString::new(*self.rng.pick(&CATEGORIES)).expect("no NUL"),
                )),
                1 => {
                    unknown = true;
                    names.push(Some(CString::new(*self.rng.pick(&bogus)).expect("no NUL")));
                }
                _ => {
                    null_element = true;
                    names.push(None);
                }
            }
        }
        let pointers: Vec<FmiString> = names
            .iter()
            .map(|n| n.as_ref().map_or(ptr::null(), |c| c.as_ptr()))
            .collect();
        let null_array = n > 0 && self.odd(0.04);
        let array = if null_array {
            ptr::null()
        } else {
            pointers.as_ptr()
        };
        self.describe(format!(
            "fmi2SetDebugLogging({target:?}, loggingOn={on}, n={n}, categories={:?}{})",
            names,
            if null_array { " as NULL" } else { "" }
        ));
        let p = if let Some(p) = self.by_state(Function::SetDebugLogging, target) {
            p
        } else if null_array {
            error("is NULL")
        } else if null_element || unknown {
            let mut reasons = Vec::new();
            if null_element {
                reasons.push("is NULL".to_owned());
            }
            if unknown {
                reasons.push("unknown log category".to_owned());
            }
            error_any(reasons)
        } else {
            ok()
        };
        // SAFETY: `c` is a live instance, NULL, the foreign instance or a readable fake block;
        // `array` is NULL or `n` pointers that are NULL or live strings.
        let raw = unsafe { (self.target.library.f.set_debug_logging)(c, on, n, array) };
        let status = self.check(Function::SetDebugLogging, target, raw, &p)?;
        if status == Status::Ok
            && let Some(live) = self.live(target)
        {
            let value = on != FMI2_FALSE;
            if n == 0 {
                live.categories = [value; 6];
            } else {
                for name in names.iter().flatten() {
                    let name = name.to_str().expect("ASCII");
                    let i = CATEGORIES.iter().position(|c| *c == name).expect("known");
                    live.categories[i] = value;
                }
            }
        }
        Ok(())
    }

    fn instantiate(&mut self) -> Result<(), String> {
        if self.lives.len() >= self.config.max_instances {
            return self.free_instance();
        }
        self.next_name += 1;
        let k = self.next_name;
        let name: Option<Vec<u8>> = match self.choose(&[84, 6, 3, 3, 2, 2]) {
            0 => Some(format!("fuzz-{k}").into_bytes()),
            1 => Some(format!("fuzz-%s%n%x%%-{k}").into_bytes()),
            2 => Some(Vec::new()),
            3 => None,
            4 => Some(vec![0xff, 0xfe, b'x']),
            _ => Some(format!("{}-{k}", "long".repeat(300)).into_bytes()),
        };
        let name_ok = name
            .as_ref()
            .is_some_and(|n| !n.is_empty() && std::str::from_utf8(n).is_ok());
        let name_c = name.map(|n| CString::new(n).expect("no NUL"));
        // The fuzzer models Co-Simulation instances: fmi2ModelExchange (0) is a wrong
        // fmuType only for an FMU without <ModelExchange> (the ME state machine is checked by
        // tests/misuse_matrix.rs and tests/test_model_exchange.py).
        let wrong_types: &[c_int] = if self.target.description.model_exchange {
            &[2, -1, i32::MIN]
        } else {
            &[0, 2, -1, i32::MIN]
        };
        let fmu_type = if !self.odd(0.1) {
            FMI2_CO_SIMULATION
        } else {
            *self.rng.pick(wrong_types)
        };
        let wrong_guid = {
            let mut g = self.guid.as_bytes().to_vec();
            g[1] = if g[1] == b'0' { b'1' } else { b'0' };
            CString::new(g).expect("no NUL")
        };
        let (guid, guid_ok) = match self.choose(&[91, 3, 3, 3]) {
            0 => (self.guid.as_ptr(), true),
            1 => (ptr::null(), false),
            2 => (c"".as_ptr(), false),
            _ => (wrong_guid.as_ptr(), false),
        };
        let sink = LogSink::new();
        let mut callbacks = sink.callbacks(self.rng.chance(0.5));
        let callbacks_kind = self.choose(&[92, 3, 3, 2]);
        match callbacks_kind {
            1 => callbacks.logger = None,
            3 => callbacks.component_environment = ptr::null_mut(),
            _ => {}
        }
        let functions: *const CallbackFunctions = if callbacks_kind == 2 {
            ptr::null()
        } else {
            &callbacks
        };
        let resources: FmiString = *self.rng.pick(&[
            ptr::null(),
            c"file:///tmp/resources/".as_ptr(),
            c"%s%s%s".as_ptr(),
        ]);
        let logging_on: Boolean = *self.rng.pick(&[0, 0, 1, 2]);
        self.describe(format!(
            "fmi2Instantiate(name={:?}, fmuType={fmu_type}, guid_ok={guid_ok}, callbacks={}, loggingOn={logging_on})",
            name_c.as_ref().map(|n| n.to_string_lossy()),
            ["valid", "NULL logger", "NULL table", "NULL environment"][callbacks_kind]
        ));
        let name_ptr = name_c.as_ref().map_or(ptr::null(), |n| n.as_ptr());
        // SAFETY: NULL or live strings, NULL or a live callback table whose environment is
        // NULL or `sink`, which outlives the instance (kept in `Live`).
        let c = unsafe {
            (self.target.library.f.instantiate)(
                name_ptr, fmu_type, guid, resources, functions, FMI2_TRUE, logging_on,
            )
        };
        let expected_ok = callbacks_kind != 1
            && callbacks_kind != 2
            && name_ok
            && fmu_type == FMI2_CO_SIMULATION
            && guid_ok;
        let lines = sink.take();
        self.check_lines_elsewhere(Target::Null)?;
        let status = if c.is_null() { "NULL" } else { "an instance" };
        if c.is_null() == expected_ok {
            return Err(format!(
                "fmi2Instantiate returned {status}, but the model expects {}; log: {lines:?}",
                if expected_ok { "an instance" } else { "NULL" }
            ));
        }
        let captured = callbacks_kind == 0;
        let categories = initial_categories(logging_on != FMI2_FALSE);
        let shown_name = if name_ok {
            String::from_utf8(name_c.as_ref().expect("ok").as_bytes().to_vec()).expect("UTF-8")
        } else {
            String::new()
        };
        if captured {
            self.stats.log_lines += lines.len() as u64;
            self.check_lines(Function::Instantiate, &lines, &shown_name, &categories)?;
            let errors = lines
                .iter()
                .filter(|l| l.status == Status::Error as c_int)
                .count();
            if c.is_null() && errors == 0 {
                return Err(format!(
                    "fmi2Instantiate returned NULL without an error line: {lines:?}"
                ));
            }
            if !c.is_null() && errors > 0 {
                return Err(format!("fmi2Instantiate succeeded but logged {lines:?}"));
            }
        } else if !lines.is_empty() {
            return Err(format!(
                "lines arrived through a logger that was not passed: {lines:?}"
            ));
        }
        if c.is_null() {
            self.stats.refused_instantiations += 1;
            return Ok(());
        }
        self.stats.instances += 1;
        let snap = self.fresh_snap();
        self.lives.push(Live {
            component: c,
            name: shown_name,
            sink: captured.then_some(sink),
            snap,
            categories,
            handles: Vec::new(),
        });
        Ok(())
    }

    fn free_instance(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        self.describe(format!("fmi2FreeInstance({target:?})"));
        self.count_phase(Function::FreeInstance, target);
        // SAFETY: a live instance (given up here), NULL, the foreign instance (which the FMU
        // must refuse) or a fake block (refused by its header).
        unsafe { (self.target.library.f.free_instance)(c) };
        match target {
            Target::Live(i) => {
                let live = self.lives.swap_remove(i);
                if let Some(sink) = &live.sink {
                    let lines = sink.take();
                    self.stats.log_lines += lines.len() as u64;
                    self.check_lines(Function::FreeInstance, &lines, &live.name, &live.categories)?;
                    if lines.iter().any(|l| l.status != 0) {
                        return Err(format!("fmi2FreeInstance logged {lines:?}"));
                    }
                }
                self.stale.extend(live.handles.iter().map(|h| h.0));
                self.trim_stale();
            }
            Target::Foreign => {
                let lines = self.foreign_sink.take();
                if !lines
                    .iter()
                    .any(|l| l.status == 3 && l.text().contains("instantiated from another FMU"))
                {
                    return Err(format!(
                        "fmi2FreeInstance of another FMU's instance logged no refusal: {lines:?}"
                    ));
                }
                // The foreign instance must be alive and well.
                // SAFETY: the foreign instance with its own library; plain arguments.
                let s = unsafe {
                    (self.foreign.library.f.set_debug_logging)(
                        self.foreign_component,
                        FMI2_FALSE,
                        0,
                        ptr::null(),
                    )
                };
                // Back to the defaults of loggingOn = false.
                // SAFETY: as above, with one live category string.
                let s2 = unsafe {
                    let names = [c"logStatusWarning".as_ptr(), c"logStatusDiscard".as_ptr()];
                    (self.foreign.library.f.set_debug_logging)(
                        self.foreign_component,
                        FMI2_TRUE,
                        2,
                        names.as_ptr(),
                    )
                };
                if s != 0 || s2 != 0 {
                    return Err("the foreign instance stopped working after being handed to this FMU's fmi2FreeInstance".into());
                }
            }
            _ => {}
        }
        self.check_lines_elsewhere(Target::Null)
    }

    fn trim_stale(&mut self) {
        if self.stale.len() > 64 {
            self.stale.drain(..32);
        }
    }

    fn setup_experiment(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let tolerance_defined = *self.rng.pick(&[0, 1, 3]);
        let tolerance = *self.rng.pick(&[1e-6, 0.0, -1.0, f64::NAN]);
        let start = match self.choose(&[70, 10, 4, 6, 4, 6]) {
            0 => 0.0,
            1 => self.rng.uniform(-5.0, 5.0),
            2 => 1e9,
            3 => *self.rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
            4 => -0.0,
            _ => 1e300,
        };
        let stop_defined = *self.rng.pick(&[0, 0, 1, 1, 7]);
        let stop = match self.rng.weighted(&[40, 30, 10, 10, 10]) {
            0 => start + self.rng.uniform(1e-3, 0.2),
            1 => start + 10.0,
            2 => start - 1.0,
            3 => *self.rng.pick(&[f64::NAN, f64::INFINITY]),
            _ => start,
        };
        self.describe(format!(
            "fmi2SetupExperiment({target:?}, tolDef={tolerance_defined}, tol={tolerance}, start={start}, stopDef={stop_defined}, stop={stop})"
        ));
        let stop_opt = (stop_defined != 0).then_some(stop);
        let p = if let Some(p) = self.by_state(Function::SetupExperiment, target) {
            p
        } else if !start.is_finite() {
            error("startTime")
        } else if let Some(s) = stop_opt
            && !(s.is_finite() && s >= start)
        {
            error("stopTime")
        } else {
            ok()
        };
        // SAFETY: `c` as for every call (live, NULL, foreign or fake); plain values.
        let raw = unsafe {
            (self.target.library.f.setup_experiment)(
                c,
                tolerance_defined,
                tolerance,
                start,
                stop_defined,
                stop,
            )
        };
        if self.check(Function::SetupExperiment, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            live.snap.time = Some(start);
            live.snap.start_time = start;
            live.snap.stop_time = stop_opt;
            live.snap.wild |= start.abs() > 1e3;
        }
        Ok(())
    }

    fn simple(&mut self, function: Function) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        self.describe(format!("{}({target:?})", function.name()));
        let p = if let Some(p) = self.by_state(function, target) {
            p
        } else {
            match function {
                Function::ExitInitializationMode => {
                    let live = self.live(target).expect("checked");
                    if live.snap.dirty {
                        one_of(&[Status::Ok, Status::Warning, Status::Error])
                    } else {
                        ok()
                    }
                }
                Function::CancelStep => error("no asynchronous step"),
                _ => ok(),
            }
        };
        let f = &self.target.library.f;
        let call = match function {
            Function::EnterInitializationMode => f.enter_initialization_mode,
            Function::ExitInitializationMode => f.exit_initialization_mode,
            Function::Terminate => f.terminate,
            Function::Reset => f.reset,
            _ => f.cancel_step,
        };
        // SAFETY: `c` as for every call (live, NULL, foreign or fake).
        let raw = unsafe { call(c) };
        let status = self.check(function, target, raw, &p)?;
        let fresh = self.fresh_snap();
        if status <= Status::Warning
            && let Some(live) = self.live(target)
        {
            match function {
                Function::EnterInitializationMode => live.snap.phase = Phase::InitializationMode,
                Function::ExitInitializationMode => live.snap.phase = Phase::StepComplete,
                Function::Terminate => live.snap.phase = Phase::Terminated,
                Function::Reset => live.snap = fresh,
                _ => {}
            }
        }
        Ok(())
    }

    fn get_values(&mut self, function: Function) -> Result<(), String> {
        let t = match function {
            Function::GetReal => BaseType::Real,
            Function::GetInteger => BaseType::Integer,
            _ => BaseType::Boolean,
        };
        let target = self.pick_target();
        let c = self.component(target);
        let (vrs, typed) = self.vrs(t);
        let n = vrs.len();
        let null_vr = n > 0 && self.odd(0.03);
        let null_value = n > 0 && self.odd(0.03);
        self.describe(format!(
            "{}({target:?}, vr={vrs:?}{}{})",
            function.name(),
            if null_vr { ", vr=NULL" } else { "" },
            if null_value { ", value=NULL" } else { "" }
        ));
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, function)
        } else if let Some(p) = self.null_or_state(function, target, null_vr || null_value) {
            p
        } else if n == 0 {
            ok()
        } else if !typed {
            error_any(
                vrs.iter()
                    .filter(|&&vr| {
                        !self
                            .variables
                            .get(vr as usize)
                            .and_then(Option::as_ref)
                            .is_some_and(|v| v.base_type == t)
                    })
                    .map(|vr| format!("value reference {vr} is"))
                    .collect(),
            )
        } else if self.live(target).expect("live").snap.wild {
            one_of(&[Status::Ok, Status::Error])
        } else {
            ok()
        };
        let vr_ptr = if null_vr { ptr::null() } else { vrs.as_ptr() };
        let f = &self.target.library.f;
        let mut reals = vec![f64::from_bits(0x7FF8_DEAD_0000_0001); n];
        let mut ints: Vec<c_int> = vec![0x5A5A_5A5A; n];
        // SAFETY: `c` as for every call; `vr_ptr` is NULL or `n` value references; the value
        // array is NULL or `n` writable elements of the function's type.
        let raw = unsafe {
            match function {
                Function::GetReal => (f.get_real)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        reals.as_mut_ptr()
                    },
                ),
                Function::GetInteger => (f.get_integer)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
                _ => (f.get_boolean)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
            }
        };
        let status = self.check(function, target, raw, &p)?;
        if status != Status::Ok || n == 0 {
            return Ok(());
        }
        let Target::Live(i) = target else {
            return Ok(());
        };
        for (k, &vr) in vrs.iter().enumerate() {
            let bits = match t {
                BaseType::Real => {
                    if !reals[k].is_finite() {
                        return Err(format!(
                            "fmi2GetReal returned fmi2OK with vr {vr} = {}",
                            reals[k]
                        ));
                    }
                    reals[k].to_bits()
                }
                BaseType::Boolean => {
                    if ints[k] != 0 && ints[k] != 1 {
                        return Err(format!(
                            "fmi2GetBoolean returned fmi2OK with vr {vr} = {}",
                            ints[k]
                        ));
                    }
                    ints[k] as u64
                }
                _ => ints[k] as u32 as u64,
            };
            if let Some(Some(known)) = self.lives[i].snap.known.get(vr as usize)
                && *known != bits
            {
                let name = self.variables[vr as usize]
                    .as_ref()
                    .map_or("?", |v| v.name.as_str());
                return Err(format!(
                    "{} read {name} (vr {vr}) as bits {bits:#x}, but it was last set/restored to {known:#x} ({} vs {})",
                    function.name(),
                    f64::from_bits(bits),
                    f64::from_bits(*known)
                ));
            }
        }
        Ok(())
    }

    fn get_string(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let (vrs, _) = self.vrs(BaseType::String);
        let n = vrs.len();
        let null_value = n > 0 && self.odd(0.05);
        self.describe(format!(
            "fmi2GetString({target:?}, vr={vrs:?}, null_value={null_value})"
        ));
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, Function::GetString)
        } else if let Some(p) = self.null_or_state(Function::GetString, target, null_value) {
            p
        } else if n == 0 {
            ok()
        } else {
            error("no String variables")
        };
        let mut out: Vec<FmiString> = vec![ptr::null(); n];
        let value = if null_value {
            ptr::null_mut()
        } else {
            out.as_mut_ptr()
        };
        // SAFETY: `c` as for every call; `n` value references and NULL or `n` writable slots.
        let raw = unsafe { (self.target.library.f.get_string)(c, vrs.as_ptr(), n, value) };
        self.check(Function::GetString, target, raw, &p)?;
        Ok(())
    }

    fn set_values(&mut self, function: Function) -> Result<(), String> {
        let t = match function {
            Function::SetReal => BaseType::Real,
            Function::SetInteger => BaseType::Integer,
            _ => BaseType::Boolean,
        };
        let target = self.pick_target();
        let c = self.component(target);
        let (vrs, _) = self.vrs(t);
        let n = vrs.len();
        let mut reals = Vec::with_capacity(n);
        let mut ints: Vec<c_int> = Vec::with_capacity(n);
        let mut sane = true;
        for &vr in &vrs {
            match t {
                BaseType::Real => {
                    let (v, s) = self.real_value(vr);
                    reals.push(v);
                    sane &= s;
                }
                BaseType::Integer => ints.push(self.integer_value()),
                _ => ints.push(self.boolean_value()),
            }
        }
        let null_vr = n > 0 && self.odd(0.03);
        let null_value = n > 0 && self.odd(0.03);
        self.describe(format!(
            "{}({target:?}, vr={vrs:?}, value={}{}{})",
            function.name(),
            if t == BaseType::Real {
                format!("{reals:?}")
            } else {
                format!("{ints:?}")
            },
            if null_vr { ", vr=NULL" } else { "" },
            if null_value { ", value=NULL" } else { "" }
        ));
        // Refused for a NULL array or the state; else for each (vr, value) that is unknown or
        // of another type, whose value is not finite / outside min..max / not 0 or 1, or that
        // may not be set in this state; any of these reasons may be the one named.
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, function)
        } else if let Some(p) = self.null_or_state(function, target, null_vr || null_value) {
            p
        } else {
            let phase = self.phase_of(target).expect("live");
            let before_init = matches!(phase, Phase::Instantiated | Phase::InitializationMode);
            let mut reasons = Vec::new();
            for (k, &vr) in vrs.iter().enumerate() {
                let v = self.variables.get(vr as usize).and_then(Option::as_ref);
                let Some(v) = v.filter(|v| v.base_type == t) else {
                    reasons.push(format!("value reference {vr} is"));
                    continue;
                };
                let value_ok = match t {
                    BaseType::Real => {
                        let x = reals[k];
                        x.is_finite()
                            && !v.min.is_some_and(|m| x < m)
                            && !v.max.is_some_and(|m| x > m)
                    }
                    BaseType::Integer => {
                        let x = f64::from(ints[k]);
                        !v.min.is_some_and(|m| x < m) && !v.max.is_some_and(|m| x > m)
                    }
                    _ => ints[k] == FMI2_TRUE || ints[k] == FMI2_FALSE,
                };
                if !value_ok || !v.settable(before_init) {
                    reasons.push(format!("{} (value reference {vr})", v.name));
                }
            }
            if reasons.is_empty() {
                ok()
            } else {
                error_any(reasons)
            }
        };
        let vr_ptr = if null_vr { ptr::null() } else { vrs.as_ptr() };
        let f = &self.target.library.f;
        // SAFETY: `c` as for every call; `vr_ptr` and the value array are NULL or `n` readable
        // elements.
        let raw = unsafe {
            match function {
                Function::SetReal => (f.set_real)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        ptr::null()
                    } else {
                        reals.as_ptr()
                    },
                ),
                Function::SetInteger => (f.set_integer)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        ptr::null()
                    } else {
                        ints.as_ptr()
                    },
                ),
                _ => (f.set_boolean)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        ptr::null()
                    } else {
                        ints.as_ptr()
                    },
                ),
            }
        };
        let status = self.check(function, target, raw, &p)?;
        if status == Status::Ok
            && n > 0
            && let Target::Live(i) = target
        {
            let before_init = matches!(
                self.lives[i].snap.phase,
                Phase::Instantiated | Phase::InitializationMode
            );
            for (k, &vr) in vrs.iter().enumerate() {
                let v = self.variables[vr as usize].as_ref().expect("checked");
                let bits = match t {
                    BaseType::Real => reals[k].to_bits(),
                    BaseType::Integer => ints[k] as u32 as u64,
                    _ => ints[k] as u64,
                };
                let snap = &mut self.lives[i].snap;
                if let Some(slot) = snap.known.get_mut(vr as usize)
                    && matches!(v.causality, Causality::Parameter | Causality::Input)
                {
                    *slot = Some(bits);
                }
                if v.causality == Causality::Parameter {
                    snap.dirty |= before_init;
                    snap.wild = true;
                }
                if t != BaseType::Real || !sane {
                    snap.wild = true;
                }
            }
        }
        Ok(())
    }

    fn set_string(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let (vrs, _) = self.vrs(BaseType::String);
        let n = vrs.len();
        let null_value = n > 0 && self.odd(0.05);
        let strings: Vec<FmiString> = (0..n)
            .map(|k| {
                if k % 2 == 0 {
                    c"%s%n".as_ptr()
                } else {
                    ptr::null()
                }
            })
            .collect();
        self.describe(format!(
            "fmi2SetString({target:?}, vr={vrs:?}, null_value={null_value})"
        ));
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, Function::SetString)
        } else if let Some(p) = self.null_or_state(Function::SetString, target, null_value) {
            p
        } else if n == 0 {
            ok()
        } else {
            error("no String variables")
        };
        let value = if null_value {
            ptr::null()
        } else {
            strings.as_ptr()
        };
        // SAFETY: `c` as for every call; `n` value references and NULL or `n` string pointers
        // (each NULL or a static string).
        let raw = unsafe { (self.target.library.f.set_string)(c, vrs.as_ptr(), n, value) };
        self.check(Function::SetString, target, raw, &p)?;
        Ok(())
    }

    fn get_fmu_state(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let null_pointer = self.odd(0.03);
        let crowded = matches!(target, Target::Live(i) if self.lives[i].handles.len() >= 12);
        let existing = if crowded || self.rng.chance(0.3) {
            self.handle_for(target)
        } else {
            ptr::null_mut()
        };
        self.describe(format!(
            "fmi2GetFMUstate({target:?}, {})",
            if null_pointer {
                "NULL".to_owned()
            } else {
                format!("&{existing:p}")
            }
        ));
        let index = self.handle_index(target, existing);
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, Function::GetFmuState)
        } else if let Some(p) = self.null_or_state(Function::GetFmuState, target, null_pointer) {
            p
        } else if existing.is_null() || index.is_some() {
            ok()
        } else {
            error("was not made by this instance")
        };
        let mut state = existing;
        let pointer: *mut FmuState = if null_pointer {
            ptr::null_mut()
        } else {
            &mut state
        };
        // SAFETY: `c` as for every call; `pointer` is NULL or a local handle.
        let raw = unsafe { (self.target.library.f.get_fmu_state)(c, pointer) };
        let status = self.check(Function::GetFmuState, target, raw, &p)?;
        if status != Status::Ok {
            if state != existing {
                return Err("a refused fmi2GetFMUstate changed the handle".into());
            }
            return Ok(());
        }
        let Target::Live(i) = target else {
            return Ok(());
        };
        self.stats.states_saved += 1;
        let snap = self.lives[i].snap.clone();
        match index {
            Some(k) => {
                if state != existing {
                    return Err("fmi2GetFMUstate into an existing handle returned another".into());
                }
                self.lives[i].handles[k].1 = snap;
            }
            None => {
                if state.is_null() {
                    return Err("fmi2GetFMUstate returned fmi2OK and a NULL state".into());
                }
                if self.lives[i].handles.iter().any(|h| h.0 == state as usize) {
                    return Err("fmi2GetFMUstate returned a handle that is already in use".into());
                }
                self.stale.retain(|&s| s != state as usize);
                self.lives[i].handles.push((state as usize, snap));
            }
        }
        Ok(())
    }

    fn set_fmu_state(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let rare: Vec<usize> = match target {
            Target::Live(i) => self.lives[i]
                .handles
                .iter()
                .filter(|h| matches!(h.1.phase, Phase::StepFailed | Phase::Error))
                .map(|h| h.0)
                .collect(),
            _ => Vec::new(),
        };
        let handle = if !rare.is_empty() && self.rng.chance(0.5) {
            *self.rng.pick(&rare) as FmuState
        } else {
            self.handle_for(target)
        };
        self.describe(format!("fmi2SetFMUstate({target:?}, {handle:p})"));
        let index = self.handle_index(target, handle);
        let p = if let Some(p) = self.by_state(Function::SetFmuState, target) {
            p
        } else if handle.is_null() {
            error("the FMU state is NULL")
        } else if index.is_none() {
            error("was not made by this instance")
        } else {
            ok()
        };
        // SAFETY: `c` as for every call; the handle is any pointer value (only compared).
        let raw = unsafe { (self.target.library.f.set_fmu_state)(c, handle) };
        if self.check(Function::SetFmuState, target, raw, &p)? == Status::Ok
            && let (Target::Live(i), Some(k)) = (target, index)
        {
            self.stats.states_restored += 1;
            let live = &mut self.lives[i];
            live.snap = live.handles[k].1.clone();
        }
        Ok(())
    }

    fn free_fmu_state(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let null_pointer = self.odd(0.03);
        let handle = self.handle_for(target);
        self.describe(format!(
            "fmi2FreeFMUstate({target:?}, {})",
            if null_pointer {
                "NULL".to_owned()
            } else {
                format!("&{handle:p}")
            }
        ));
        let index = self.handle_index(target, handle);
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, Function::FreeFmuState)
        } else if null_pointer {
            ok()
        } else if let Some(p) = self.by_state(Function::FreeFmuState, target) {
            p
        } else if handle.is_null() || index.is_some() {
            ok()
        } else {
            error("was not made by this instance")
        };
        let mut state = handle;
        let pointer: *mut FmuState = if null_pointer {
            ptr::null_mut()
        } else {
            &mut state
        };
        // SAFETY: `c` as for every call; `pointer` is NULL or a local handle (only compared).
        let raw = unsafe { (self.target.library.f.free_fmu_state)(c, pointer) };
        let status = self.check(Function::FreeFmuState, target, raw, &p)?;
        if null_pointer {
            return Ok(());
        }
        match (status, index, target) {
            (Status::Ok, Some(k), Target::Live(i)) => {
                if !state.is_null() {
                    return Err("fmi2FreeFMUstate did not set the handle to NULL".into());
                }
                self.lives[i].handles.swap_remove(k);
                self.stale.push(handle as usize);
                self.trim_stale();
            }
            _ if state != handle => {
                return Err(format!(
                    "fmi2FreeFMUstate changed a handle it did not free ({handle:p} -> {state:p})"
                ));
            }
            _ => {}
        }
        Ok(())
    }

    fn serialize(&mut self, function: Function) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let handle = self.handle_for(target);
        let index = self.handle_index(target, handle);
        let f = self.target.library.f;
        // The size, asked as an importer does (one call of its own).
        let null_size = function == Function::SerializedFmuStateSize && self.odd(0.05);
        self.describe(format!(
            "fmi2SerializedFMUstateSize({target:?}, {handle:p}{})",
            if null_size { ", size=NULL" } else { "" }
        ));
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, Function::SerializedFmuStateSize)
        } else if let Some(p) =
            self.null_or_state(Function::SerializedFmuStateSize, target, null_size)
        {
            p
        } else if handle.is_null() {
            error("the FMU state is NULL")
        } else if index.is_none() {
            error("was not made by this instance")
        } else {
            ok()
        };
        let mut size = usize::MAX;
        let size_pointer: *mut usize = if null_size {
            ptr::null_mut()
        } else {
            &mut size
        };
        // SAFETY: `c` as for every call; the handle is only compared; NULL or a local size.
        let raw = unsafe { (f.serialized_fmu_state_size)(c, handle, size_pointer) };
        let status = self.check(Function::SerializedFmuStateSize, target, raw, &p)?;
        if function == Function::SerializedFmuStateSize {
            if status == Status::Ok && (size == 0 || size == usize::MAX || size > 1 << 20) {
                return Err(format!(
                    "fmi2SerializedFMUstateSize returned fmi2OK and size {size}"
                ));
            }
            return Ok(());
        }
        // Then the bytes, into a buffer of the right size or not.
        self.trace.push_back(format!(
            "#{} {} -> {}",
            self.call,
            self.current,
            status.name()
        ));
        let known = if status == Status::Ok { size } else { 64 };
        let capacity = match self.choose(&[80, 10, 5, 5]) {
            0 => known,
            1 => known.saturating_sub(1),
            2 => known + 10,
            _ => 0,
        };
        let null_buffer = capacity > 0 && self.odd(0.03);
        self.describe(format!(
            "fmi2SerializeFMUstate({target:?}, {handle:p}, capacity={capacity}{})",
            if null_buffer { ", buffer=NULL" } else { "" }
        ));
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, Function::SerializeFmuState)
        } else if let Some(p) = self.null_or_state(Function::SerializeFmuState, target, null_buffer)
        {
            p
        } else if handle.is_null() {
            error("the FMU state is NULL")
        } else if index.is_none() {
            error("was not made by this instance")
        } else if capacity < known {
            error("the buffer holds")
        } else {
            ok()
        };
        let mut buffer = vec![0xA5u8; capacity];
        let pointer: *mut Byte = if null_buffer {
            ptr::null_mut()
        } else {
            buffer.as_mut_ptr().cast()
        };
        // SAFETY: `c` as for every call; the handle is only compared; NULL or `capacity`
        // writable bytes.
        let raw = unsafe { (f.serialize_fmu_state)(c, handle, pointer, capacity) };
        let status = self.check(Function::SerializeFmuState, target, raw, &p)?;
        if status != Status::Ok {
            return Ok(());
        }
        let (Target::Live(i), Some(k)) = (target, index) else {
            return Ok(());
        };
        buffer.truncate(known);
        let snap = self.lives[i].handles[k].1.clone();
        let layout = state_bytes::layout(&buffer)
            .ok_or_else(|| format!("serialized bytes do not parse: {buffer:?}"))?;
        if layout.version != 1
            || layout.model_identifier != self.target.id
            || layout.guid != self.target.description.guid
            || !state_bytes::checksum_ok(&buffer)
        {
            return Err(format!(
                "serialized bytes carry a wrong identity or checksum: {layout:?}"
            ));
        }
        let header = state_bytes::snapshot_header(&buffer)
            .ok_or("the serialized snapshot header does not parse")?;
        let time_ok = snap
            .time
            .is_none_or(|t| t.to_bits() == header.time.to_bits());
        if header.phase != snap.phase as u8
            || !time_ok
            || header.start_time.to_bits() != snap.start_time.to_bits()
            || header.stop_time.map(f64::to_bits) != snap.stop_time.map(f64::to_bits)
            || header.terminated != snap.terminated
        {
            return Err(format!(
                "the serialized state says {header:?}, the model {snap:?}"
            ));
        }
        let blob = Blob {
            bytes: buffer,
            kind: BlobKind::Own(Snap {
                time: Some(header.time),
                ..snap
            }),
        };
        if self.blobs.len() < 16 {
            self.blobs.push(blob);
        } else {
            let k = self.rng.below(self.blobs.len());
            self.blobs[k] = blob;
        }
        Ok(())
    }

    /// Bytes to deserialize, and the prediction of the decode alone.
    fn bytes_to_deserialize(&mut self) -> (Vec<u8>, Decode, String) {
        let own: Vec<usize> = self
            .blobs
            .iter()
            .enumerate()
            .filter(|(_, b)| matches!(b.kind, BlobKind::Own(_)))
            .map(|(i, _)| i)
            .collect();
        let foreign: Vec<usize> = self
            .blobs
            .iter()
            .enumerate()
            .filter(|(_, b)| matches!(b.kind, BlobKind::Foreign))
            .map(|(i, _)| i)
            .collect();
        let choice = self.choose(&[40, 8, 8, 10, 5, 3, 3, 14, 6, 4]);
        if own.is_empty() || (choice == 1 && foreign.is_empty()) {
            let garbage: Vec<u8> = (0..self.rng.below(80))
                .map(|_| self.rng.next_u64() as u8)
                .collect();
            return (garbage, Decode::Refuse, "random bytes".into());
        }
        let k = *self.rng.pick(&own);
        let bytes = self.blobs[k].bytes.clone();
        let BlobKind::Own(snap) = self.blobs[k].kind.clone() else {
            unreachable!("own")
        };
        match choice {
            0 => (bytes, Decode::Accept(snap), "own".into()),
            1 => {
                let k = *self.rng.pick(&foreign);
                (
                    self.blobs[k].bytes.clone(),
                    Decode::Refuse,
                    "another FMU's".into(),
                )
            }
            2 => {
                let cut = self.rng.below(bytes.len());
                (
                    bytes[..cut].to_vec(),
                    Decode::Refuse,
                    format!("truncated to {cut}"),
                )
            }
            3 => {
                let mut b = bytes;
                let flips = 1 + self.rng.below(3);
                let mut bits = Vec::new();
                while bits.len() < flips {
                    let bit = self.rng.below(b.len() * 8);
                    if !bits.contains(&bit) {
                        bits.push(bit);
                    }
                }
                for &bit in &bits {
                    b = state_bytes::with_bit_flipped(&b, bit);
                }
                (b, Decode::Refuse, format!("bits {bits:?} flipped"))
            }
            4 => {
                let version = *self.rng.pick(&[0u16, 2, 3, u16::MAX]);
                (
                    state_bytes::with_version(&bytes, version),
                    Decode::Refuse,
                    format!("version {version}"),
                )
            }
            5 => {
                let mut b = bytes;
                b.extend_from_slice(&[0, 1, 2]);
                (b, Decode::Refuse, "3 bytes appended".into())
            }
            6 => (Vec::new(), Decode::Refuse, "empty".into()),
            7 => {
                // Forged: another FMI state, with a valid checksum.
                // Mostly the states that are hard to reach otherwise.
                let phase = *self.rng.pick(&[3u8, 3, 5, 5, 0, 1, 2, 4]);
                let forged = state_bytes::with_phase(&bytes, phase);
                // A state past initialization has its parameters checked again: those of a
                // state that was not initialized may be refused.
                let checked = matches!(
                    Phase::from_index(phase),
                    Phase::StepComplete | Phase::StepFailed | Phase::Terminated
                );
                let unchecked = matches!(
                    snap.phase,
                    Phase::Instantiated | Phase::InitializationMode | Phase::Error
                );
                let may_be_refused = checked && unchecked && snap.dirty;
                let snap = Snap {
                    phase: Phase::from_index(phase),
                    wild: true,
                    ..snap
                };
                let decode = if may_be_refused {
                    Decode::AcceptOrRefuse(Some(snap))
                } else {
                    Decode::Accept(snap)
                };
                (forged, decode, format!("forged phase {phase}"))
            }
            8 => {
                // Forged: random payload bytes changed, with a valid checksum.
                let layout = state_bytes::layout(&bytes).expect("own bytes parse");
                let mut b = bytes;
                for _ in 0..1 + self.rng.below(3) {
                    let at = layout.payload + self.rng.below(layout.payload_len);
                    // Keep the phase a one-byte varint, so that the header decides.
                    let mask = if at == layout.payload { 0x7F } else { 0xFF };
                    b[at] = self.rng.next_u64() as u8 & mask;
                }
                state_bytes::fix_checksum(&mut b);
                let header = state_bytes::snapshot_header(&b);
                let prediction = match header {
                    None => Decode::Refuse,
                    Some(_) => Decode::AcceptOrRefuse(None),
                };
                (b, prediction, "forged payload".into())
            }
            _ => {
                // Forged: the terminated flag flipped, with a valid checksum.
                let forged = state_bytes::with_terminated(&bytes, !snap.terminated);
                let snap = Snap {
                    terminated: !snap.terminated,
                    ..snap
                };
                (
                    forged,
                    Decode::Accept(snap),
                    "forged terminated flag".into(),
                )
            }
        }
    }

    fn deserialize(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let (bytes, decode, what) = self.bytes_to_deserialize();
        let null_bytes = !bytes.is_empty() && self.odd(0.03);
        let null_pointer = self.odd(0.03);
        let existing = if self.rng.chance(0.2) {
            self.handle_for(target)
        } else {
            ptr::null_mut()
        };
        let index = self.handle_index(target, existing);
        self.describe(format!(
            "fmi2DeSerializeFMUstate({target:?}, {what} ({} bytes){}, {})",
            bytes.len(),
            if null_bytes { " as NULL" } else { "" },
            if null_pointer {
                "NULL".to_owned()
            } else {
                format!("&{existing:p}")
            }
        ));
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, Function::DeSerializeFmuState)
        } else if let Some(p) = self.null_or_state(
            Function::DeSerializeFmuState,
            target,
            null_bytes || null_pointer,
        ) {
            p
        } else {
            let existing_ok = existing.is_null() || index.is_some();
            match &decode {
                Decode::Refuse => error("serialized"),
                Decode::Accept(_) if existing_ok => ok(),
                Decode::Accept(_) => error("was not made by this instance"),
                Decode::AcceptOrRefuse(_) if existing_ok => one_of(&[Status::Ok, Status::Error]),
                Decode::AcceptOrRefuse(_) => error_any(vec![
                    "was not made by this instance".into(),
                    "serialized".into(),
                ]),
            }
        };
        let mut state = existing;
        let pointer: *mut FmuState = if null_pointer {
            ptr::null_mut()
        } else {
            &mut state
        };
        let data: *const Byte = if null_bytes {
            ptr::null()
        } else {
            bytes.as_ptr().cast()
        };
        // SAFETY: `c` as for every call; NULL or `bytes.len()` readable bytes; NULL or a local
        // handle (only compared).
        let raw = unsafe {
            (self.target.library.f.de_serialize_fmu_state)(c, data, bytes.len(), pointer)
        };
        let status = self.check(Function::DeSerializeFmuState, target, raw, &p)?;
        let Target::Live(i) = target else {
            return Ok(());
        };
        if status != Status::Ok {
            if !null_bytes && !null_pointer && !matches!(decode, Decode::Accept(_)) {
                self.stats.deserialize_refused += 1;
            }
            if state != existing {
                return Err("a refused fmi2DeSerializeFMUstate changed the handle".into());
            }
            return Ok(());
        }
        self.stats.deserialized += 1;
        let snap = match decode {
            Decode::Accept(snap) | Decode::AcceptOrRefuse(Some(snap)) => snap,
            _ => {
                // A forged payload that decoded: take its header, forget the values.
                let h = state_bytes::snapshot_header(&bytes).expect("checked");
                Snap {
                    phase: Phase::from_index(h.phase),
                    time: Some(h.time),
                    start_time: h.start_time,
                    stop_time: h.stop_time,
                    terminated: h.terminated,
                    dirty: true,
                    wild: true,
                    known: vec![None; self.defaults.len()],
                }
            }
        };
        match index {
            Some(k) => {
                if state != existing {
                    return Err(
                        "fmi2DeSerializeFMUstate into an existing handle returned another".into(),
                    );
                }
                self.lives[i].handles[k].1 = snap;
            }
            None => {
                if state.is_null() || self.lives[i].handles.iter().any(|h| h.0 == state as usize) {
                    return Err(format!("fmi2DeSerializeFMUstate returned handle {state:p}"));
                }
                self.stale.retain(|&s| s != state as usize);
                self.lives[i].handles.push((state as usize, snap));
            }
        }
        Ok(())
    }

    fn derivatives(&mut self, function: Function) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let (vrs, _) = self.vrs(BaseType::Real);
        let n = vrs.len();
        self.describe(format!("{}({target:?}, vr={vrs:?})", function.name()));
        let description = &self.target.description;
        let p = if let Some(p) = self.by_state(function, target) {
            p
        } else if function == Function::GetDirectionalDerivative
            && description.provides_directional_derivative
        {
            // The same list is both knowns and unknowns: only continuous states are both.
            if vrs.iter().all(|vr| description.states.contains(vr)) {
                ok()
            } else {
                error_any(
                    ["is unknown", "the knowns are", "the unknowns are"]
                        .map(String::from)
                        .to_vec(),
                )
            }
        } else {
            error("not supported")
        };
        let orders: Vec<c_int> = vec![1; n];
        let mut values = vec![0.0f64; n];
        let f = &self.target.library.f;
        // SAFETY: `c` as for every call; every array has `n` valid elements.
        let raw = unsafe {
            match function {
                Function::GetDirectionalDerivative => (f.get_directional_derivative)(
                    c,
                    vrs.as_ptr(),
                    n,
                    vrs.as_ptr(),
                    n,
                    values.as_ptr(),
                    values.as_mut_ptr(),
                ),
                Function::SetRealInputDerivatives => (f.set_real_input_derivatives)(
                    c,
                    vrs.as_ptr(),
                    n,
                    orders.as_ptr(),
                    values.as_ptr(),
                ),
                _ => (f.get_real_output_derivatives)(
                    c,
                    vrs.as_ptr(),
                    n,
                    orders.as_ptr(),
                    values.as_mut_ptr(),
                ),
            }
        };
        self.check(function, target, raw, &p)?;
        Ok(())
    }

    fn do_step(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let time = match target {
            Target::Live(i) => self.lives[i].snap.time,
            _ => Some(0.0),
        };
        let now = time.unwrap_or(0.0);
        let h = match self.choose(&[60, 15, 3, 3, 3, 2, 2, 4, 8]) {
            0 => 1e-3,
            1 => self.rng.uniform(1e-5, 0.05),
            2 => 0.0,
            3 => -self.rng.uniform(1e-6, 1.0),
            4 => f64::NAN,
            5 => *self.rng.pick(&[f64::INFINITY, f64::NEG_INFINITY]),
            6 => 5e-324,
            // The plant integrates h / max_internal_step sub-steps: huge steps only elsewhere.
            7 if !self.is_plant => *self.rng.pick(&[1e3, 1e9, 1e300, f64::MAX]),
            _ => *self.rng.pick(&[0.01, 0.02, 1e-4]),
        };
        let cp = match self.choose(&[76, 6, 8, 3, 3, 4]) {
            0 => now,
            1 => now + now.abs() * 2e-16 + 1e-13,
            2 => now + (1e-9 + 1e-6 * now.abs()) * if self.rng.chance(0.5) { 1.0 } else { -1.0 },
            3 => now - 1e-3,
            4 => *self.rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
            _ => self.rng.uniform(-10.0, 10.0),
        };
        let no_prior: Boolean = *self.rng.pick(&[0, 1, 2]);
        self.describe(format!(
            "fmi2DoStep({target:?}, t={cp:e} (instance at {time:?}), h={h:e}, noSetFMUStatePriorToCurrentPoint={no_prior})"
        ));
        let stop_time = self.live(target).and_then(|l| l.snap.stop_time);
        let p = if let Some(p) = self.by_state(Function::DoStep, target) {
            p
        } else {
            let end = cp + h;
            if !(h > 0.0 && h.is_finite()) {
                error("communicationStepSize")
            } else if !cp.is_finite() || time.is_none_or(|t| !is_close(cp, t)) {
                error("currentCommunicationPoint")
            } else if stop_time.is_some_and(|stop| end > stop && !is_close(end, stop)) {
                error("goes past stopTime")
            } else if self.is_plant {
                one_of(&[Status::Ok, Status::Discard])
            } else {
                ok()
            }
        };
        // SAFETY: `c` as for every call; plain values.
        let raw = unsafe { (self.target.library.f.do_step)(c, cp, h, no_prior) };
        let status = self.check(Function::DoStep, target, raw, &p)?;
        let Some(live) = self.live(target) else {
            return Ok(());
        };
        match status {
            Status::Ok => {
                let end = cp + h;
                live.snap.time = Some(end);
                live.snap.wild |= h > 1.0 || end.abs() > 1e6;
            }
            Status::Discard => {
                live.snap.phase = Phase::StepFailed;
                live.snap.terminated = true;
                live.snap.time = None;
                self.stats.discards += 1;
                // Where it stopped must be within the step: ask, as an importer would.
                let mut t = f64::NAN;
                // SAFETY: a live instance and a pointer to a local.
                let raw = unsafe {
                    (self.target.library.f.get_real_status)(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t)
                };
                self.trace
                    .push_back(format!("#{} {} -> fmi2Discard", self.call, self.current));
                self.describe(format!(
                    "fmi2GetRealStatus({target:?}, fmi2LastSuccessfulTime)"
                ));
                self.check(Function::GetRealStatus, target, raw, &ok())?;
                if !(t >= now.min(cp) && t <= now.max(cp) + h) {
                    return Err(format!(
                        "after a discarded step from {cp} by {h}, fmi2LastSuccessfulTime = {t}"
                    ));
                }
                if let Some(live) = self.live(target) {
                    live.snap.time = Some(t);
                }
            }
            _ => {}
        }
        Ok(())
    }

    fn status(&mut self, function: Function) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let kind: c_int = match self.choose(&[85, 15]) {
            0 => self.rng.below(4) as c_int,
            _ => *self.rng.pick(&[-1, 4, 99, i32::MIN, i32::MAX]),
        };
        let null_value = self.odd(0.03);
        self.describe(format!(
            "{}({target:?}, kind={kind}{})",
            function.name(),
            if null_value { ", value=NULL" } else { "" }
        ));
        use Function::*;
        let discard = Prediction {
            expect: Expect::Is(Status::Discard),
            reasons: Vec::new(),
        };
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, function)
        } else if let Some(p) = self.null_or_state(function, target, null_value) {
            p
        } else {
            match (function, kind) {
                (_, k) if !(0..=3).contains(&k) => error("is not an fmi2StatusKind"),
                (GetRealStatus, FMI2_LAST_SUCCESSFUL_TIME)
                | (GetBooleanStatus, FMI2_TERMINATED) => ok(),
                _ => discard,
            }
        };
        let f = &self.target.library.f;
        let mut real = f64::NAN;
        let mut int: c_int = 0x5A5A;
        let mut text: FmiString = 1usize as FmiString;
        // SAFETY: `c` as for every call; the value pointer is NULL or a local of the type.
        let raw = unsafe {
            match function {
                GetStatus => (f.get_status)(
                    c,
                    kind,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        &mut int
                    },
                ),
                GetRealStatus => (f.get_real_status)(
                    c,
                    kind,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        &mut real
                    },
                ),
                GetIntegerStatus => (f.get_integer_status)(
                    c,
                    kind,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        &mut int
                    },
                ),
                GetBooleanStatus => (f.get_boolean_status)(
                    c,
                    kind,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        &mut int
                    },
                ),
                _ => (f.get_string_status)(
                    c,
                    kind,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        &mut text as *mut FmiString
                    },
                ),
            }
        };
        let status = self.check(function, target, raw, &p)?;
        if status != Status::Ok {
            return Ok(());
        }
        let Some(live) = self.live(target) else {
            return Ok(());
        };
        match function {
            GetRealStatus => match live.snap.time {
                Some(t) if t.to_bits() != real.to_bits() => {
                    return Err(format!(
                        "fmi2LastSuccessfulTime = {real}, but the instance is at {t}"
                    ));
                }
                _ => live.snap.time = Some(real),
            },
            GetBooleanStatus if int != c_int::from(live.snap.terminated) => {
                return Err(format!(
                    "fmi2Terminated = {int}, but the model says {}",
                    live.snap.terminated
                ));
            }
            _ => {}
        }
        let _ = text;
        Ok(())
    }
}

/// One short line of statistics per function, for reports.
pub fn per_function_table(stats: &FuzzStats) -> String {
    let mut out = String::new();
    for f in Function::ALL {
        let _ = writeln!(out, "{:32} {}", f.name(), stats.per_function[f as usize]);
    }
    out
}
