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
//!
//! The parts: `model` (the state machine and the predictions), `oracle` (the checks after
//! each call), `arguments` (choosing them), the calls by concern (`life_cycle`, `values`,
//! `fmu_state`, `statuses`), `report` (settings, statistics, failures); this module runs the
//! loop and dispatches each call.

mod arguments;
mod fmu_state;
mod interfaces;
mod life_cycle;
pub mod machine;
mod model;
mod oracle;
mod report;
mod statuses;
mod values;

use std::collections::VecDeque;
use std::ffi::CString;
use std::ptr;
use std::sync::Arc;
use std::sync::atomic::Ordering;

use crate::ffi::*;
use crate::fmu::Fmu;
use crate::log::LogSink;
use crate::model_description::{BaseType, Causality, ScalarVariable};
use crate::prng::Rng;

pub use interfaces::{InterfaceStats, run_interface};
use model::{Blob, BlobKind, Live, Snap};
pub use model::{Function, Phase, allowed, is_close};
pub use report::{FuzzConfig, FuzzFailure, FuzzStats, Progress, per_function_table};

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
}
