//! The FMI 2.0 Model Exchange calls of the fuzzer (the plant; every other FMU refuses
//! fmi2ModelExchange, and all FMUs refuse the ME functions on Co-Simulation instances).

use std::ffi::{CString, c_int};
use std::ptr;

use super::*;
use crate::model_description::{BaseType, Causality};

/// Relative weights of the calls of [`Fuzzer::step_model_exchange`], in its order.
const WEIGHTS: [u32; 27] = [
    3, 2, 4, 6, 8, 2, 2, // life cycle
    6, 6, 8, 10, 12, 14, // modes, time and states
    14, 8, 6, 3, 6, // vectors, directional derivative
    2, 5, 5, 4, 4, 4, // fmi2DoStep, FMU state
    6, 4, 3, // values, vector lengths
];

/// The ODE vectors of [`Fuzzer::vector`].
#[derive(Clone, Copy)]
enum Vector {
    Derivatives,
    EventIndicators,
    States,
    Nominals,
}

/// The vectors in the order of their calls in [`WEIGHTS`].
const VECTORS: [Vector; 4] = [
    Vector::Derivatives,
    Vector::EventIndicators,
    Vector::States,
    Vector::Nominals,
];

/// The arguments of a directional-derivative call.
/// Borrowed, so that the caller's arrays are freed in the order they always were (which
/// addresses the FMU's heap hands out next decides what stale handles meet).
struct DirectionalDerivative<'a> {
    unknowns: &'a [u32],
    knowns: &'a [u32],
    seed: &'a [f64],
    n_seed: usize,
    n_sensitivity: usize,
    /// 0, or the array argument that is NULL: 1 unknowns, 2 knowns, 3 seed, 4 sensitivity.
    null: usize,
}

impl Fuzzer<'_> {
    pub(super) fn step_model_exchange(&mut self) -> Result<&'static str, String> {
        let k = self.rng.weighted(&WEIGHTS);
        let fmi3 = self.interface.is_fmi3();
        // The FMI 2.0 CS instance of this FMU accepts every FMI 2.0 call but those of ME (it
        // has directional derivatives too); every FMI 3.0 call refuses it.
        self.allow_other_kind = fmi3 || matches!(k, 7..=16);
        let life_cycle = [
            Call::EnterInitializationMode,
            Call::ExitInitializationMode,
            Call::Terminate,
            Call::Reset,
        ];
        Ok(match k {
            0 => return self.instantiate_model_exchange(),
            1 => self.free_instance()?,
            2 | 3 if fmi3 => self.enter_initialization_mode_fmi3()?,
            4..=6 if fmi3 => self.simple_fmi3(life_cycle[k - 3])?,
            17 if fmi3 => self.directional_derivative_fmi3()?,
            18 if fmi3 => self.do_step_fmi3()?,
            24 if fmi3 => self.values_fmi3(false, "Float64")?,
            25 if fmi3 => self.values_fmi3(true, "Float64")?,
            26 if fmi3 => self.vector_length()?,
            26 => self.get_real_me()?,
            2 => self.setup_experiment_me()?,
            3..=6 => self.simple_me(life_cycle[k - 3])?,
            7 => self.simple_me(Call::EnterEventMode)?,
            8 => self.new_discrete_states()?,
            9 => self.simple_me(Call::EnterContinuousTimeMode)?,
            10 => self.completed_integrator_step()?,
            11 => self.set_time()?,
            12 => self.set_continuous_states()?,
            13..=16 => self.vector(VECTORS[k - 13])?,
            17 => self.directional_derivative()?,
            18 => self.do_step_me()?,
            // The FMU-state calls; fmi2SerializedFMUstateSize only inside `serialize`.
            19..=21 => self.fmu_state_call(k - 19)?,
            22 | 23 => self.fmu_state_call(k - 18)?,
            24 => self.get_real_me()?,
            _ => self.set_real_me()?,
        })
    }

    /// The prediction of a call that checks a NULL output before the state: `reason` for a
    /// NULL on a live instance, else the target's or the state's refusal, else OK.
    fn null_first(&mut self, target: Target, null: bool, reason: &str, call: Call) -> Prediction {
        if self.snap(target).is_some() && null {
            error(reason)
        } else {
            self.by_target_or_state(call, target).unwrap_or_else(ok)
        }
    }

    /// Whether the FMU declares Model Exchange in the fuzzed FMI version.
    fn is_plant(&self) -> bool {
        if self.interface.is_fmi3() {
            self.fmu.description.model_exchange
        } else {
            self.fmu.fmi2.description.model_exchange
        }
    }

    fn instantiate_model_exchange(&mut self) -> Result<&'static str, String> {
        if self.interface.is_fmi3() {
            return self.instantiate_me_fmi3();
        }
        const F: &str = "fmi2Instantiate";
        if self.lives.len() >= self.config.max_instances {
            return self.free_instance();
        }
        self.next_name += 1;
        let k = self.next_name;
        let name: Option<Vec<u8>> = match self.choose(&[88, 4, 4, 4]) {
            0 => Some(format!("fuzz-me-{k}").into_bytes()),
            1 => Some(Vec::new()),
            2 => None,
            _ => Some(vec![0xff, b'x']),
        };
        let name_ok = name
            .as_ref()
            .is_some_and(|n| !n.is_empty() && std::str::from_utf8(n).is_ok());
        let name_c = name.map(|n| CString::new(n).expect("no NUL"));
        let guid_ok = self.choose(&[90, 10]) == 0;
        let guid = CString::new(if guid_ok {
            self.fmu.fmi2.description.guid.clone()
        } else {
            self.fmu.description.instantiation_token.clone()
        })
        .expect("no NUL");
        let sink = LogSink::new();
        let mut callbacks = sink.callbacks(false);
        let callback_kind = self.choose(&[92, 4, 4]);
        match callback_kind {
            1 => callbacks.logger = None,
            2 => callbacks.component_environment = ptr::null_mut(),
            _ => {}
        }
        let logging_on = self.rng.chance(0.3);
        self.describe(format!(
            "{F}(name={:?}, fmi2ModelExchange, guid_ok={guid_ok}, callbacks#{callback_kind}, loggingOn={logging_on})",
            name_c.as_ref().map(|n| n.to_string_lossy())
        ));
        let expected_ok = self.is_plant() && name_ok && guid_ok && callback_kind != 1;
        // SAFETY: NULL or live strings and the callback table; the sink outlives the
        // instance (kept in its `Live`).
        let c = unsafe {
            (self.fmu.fmi2.library.f.instantiate)(
                name_c.as_ref().map_or(ptr::null(), |n| n.as_ptr()),
                FMI2_MODEL_EXCHANGE,
                guid.as_ptr(),
                ptr::null(),
                &callbacks,
                FMI2_FALSE,
                c_int::from(logging_on),
            )
        };
        if c.is_null() && name_ok && guid_ok && callback_kind == 0 && !self.is_plant() {
            let lines: Vec<LogLine> = sink.take();
            if !lines
                .iter()
                .any(|l| l.status == 3 && l.text().contains("Co-Simulation FMU only"))
            {
                return Err(format!(
                    "{F}(fmi2ModelExchange) of a CS-only FMU: no line saying so: {lines:?}"
                ));
            }
            for line in lines {
                sink.push(line);
            }
        }
        let captured = callback_kind == 0;
        self.instantiated(F, c, expected_ok, sink, captured, name_c, logging_on)?;
        Ok(F)
    }

    /// `fmi3InstantiateModelExchange`: an instance exactly when the FMI 3.0
    /// modelDescription declares `<ModelExchange>`.
    fn instantiate_me_fmi3(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi3InstantiateModelExchange";
        if self.lives.len() >= self.config.max_instances {
            return self.free_instance();
        }
        self.next_name += 1;
        let name = CString::new(format!("fuzz3-me-{}", self.next_name)).expect("no NUL");
        let token_ok = self.choose(&[90, 10]) == 0;
        let token = CString::new(if token_ok {
            self.fmu.description.instantiation_token.clone()
        } else {
            self.fmu.fmi2.description.guid.clone()
        })
        .expect("no NUL");
        let logging_on = self.rng.chance(0.3);
        let sink = LogSink::new();
        self.describe(format!(
            "{F}(token_ok={token_ok}, loggingOn={logging_on}, declared={})",
            self.is_plant()
        ));
        // SAFETY: live strings and sink; the sink outlives the instance (kept in its `Live`).
        let instance = unsafe {
            self.fmu.binding.fmi3InstantiateModelExchange(
                name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                logging_on,
                sink.environment(),
                Some(crate::fmi3::log_message),
            )
        };
        let expected_ok = self.is_plant() && token_ok;
        self.instantiated(F, instance, expected_ok, sink, true, Some(name), logging_on)?;
        Ok(F)
    }

    /// fmi3GetNumberOfContinuousStates or fmi3GetNumberOfEventIndicators.
    fn vector_length(&mut self) -> Result<&'static str, String> {
        let states = self.rng.chance(0.5);
        let (function, expected) = if states {
            (
                "fmi3GetNumberOfContinuousStates",
                self.fmu.fmi2.description.states.len(),
            )
        } else {
            (
                "fmi3GetNumberOfEventIndicators",
                self.fmu.fmi2.description.event_indicators,
            )
        };
        let target = self.pick_target();
        let null = self.odd(0.05) && target != Target::OtherKind;
        self.describe(format!("{function}({target:?}{})", noted(null, ", NULL")));
        let p = self
            .by_target_or_state(Call::VectorLength, target)
            .unwrap_or_else(|| if null { error("is NULL") } else { ok() });
        let mut n = usize::MAX;
        let pointer = nulled(null, &raw mut n);
        let (b, c) = (&self.fmu.binding, self.instance(target));
        // SAFETY: the instance as picked; a pointer to a local or NULL.
        let raw = unsafe {
            if states {
                b.fmi3GetNumberOfContinuousStates(c, pointer)
            } else {
                b.fmi3GetNumberOfEventIndicators(c, pointer)
            }
        } as c_int;
        if self.check(function, target, raw, &p)? == Status::Ok
            && self.snap(target).is_some()
            && n != expected
        {
            return Err(format!("{function} returned OK with {n}, not {expected}"));
        }
        Ok(function)
    }

    fn setup_experiment_me(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2SetupExperiment";
        let target = self.pick_target();
        let start = match self.choose(&[85, 10, 5]) {
            0 => 0.0,
            1 => self.rng.uniform(-5.0, 5.0),
            _ => f64::NAN,
        };
        let stop_defined = self.rng.chance(0.5);
        let stop = if self.choose(&[85, 15]) == 0 {
            start + 10.0
        } else {
            start - 1.0
        };
        // FMI 2.0 refuses only a stop before the start.
        let experiment = (start, stop_defined, stop);
        let p =
            self.predict_experiment(F, Call::SetupExperiment, target, experiment, |s, start| {
                s >= start || s.is_nan()
            });
        // SAFETY: the instance as picked; plain values.
        let raw = unsafe {
            (self.fmu.fmi2.library.f.setup_experiment)(
                self.instance(target),
                FMI2_FALSE,
                0.0,
                start,
                c_int::from(stop_defined),
                stop,
            )
        };
        if self.check(F, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            live.snap.time = start;
            live.snap.stop_time = stop_defined.then_some(stop);
        }
        Ok(F)
    }

    /// The calls that take only the instance.
    fn simple_me(&mut self, call: Call) -> Result<&'static str, String> {
        let f = &self.fmu.fmi2.library.f;
        let me = self
            .fmu
            .fmi2
            .library
            .me
            .expect("the export layer's binaries have ME functions");
        let fmi3_name = match call {
            Call::EnterEventMode => "fmi3EnterEventMode",
            _ => "fmi3EnterContinuousTimeMode",
        };
        let (function, c_function) = match call {
            Call::EnterInitializationMode => {
                ("fmi2EnterInitializationMode", f.enter_initialization_mode)
            }
            Call::ExitInitializationMode => {
                ("fmi2ExitInitializationMode", f.exit_initialization_mode)
            }
            Call::Terminate => ("fmi2Terminate", f.terminate),
            Call::Reset => ("fmi2Reset", f.reset),
            Call::EnterEventMode => ("fmi2EnterEventMode", me.enter_event_mode),
            _ => ("fmi2EnterContinuousTimeMode", me.enter_continuous_time_mode),
        };
        let fmi3 = self.interface.is_fmi3();
        let function = if fmi3 { fmi3_name } else { function };
        let target = self.pick_target();
        self.describe(format!("{function}({target:?})"));
        let snap = self.snap(target).cloned();
        let p = self.by_target_or_state(call, target).unwrap_or_else(|| {
            let snap = snap.as_ref().expect("a live target");
            match call {
                Call::ExitInitializationMode if snap.dirty || snap.wild => {
                    one_of(&[Status::Ok, Status::Warning, Status::Error])
                }
                Call::EnterContinuousTimeMode if snap.terminated => error("terminated"),
                _ => ok(),
            }
        });
        let c = self.instance(target);
        let b = &self.fmu.binding;
        // SAFETY: the instance as picked.
        let raw = unsafe {
            match (fmi3, call) {
                (false, _) => c_function(c),
                (true, Call::EnterEventMode) => b.fmi3EnterEventMode(c) as c_int,
                (true, _) => b.fmi3EnterContinuousTimeMode(c) as c_int,
            }
        };
        let interface = self.interface;
        if self.check(function, target, raw, &p)? <= Status::Warning
            && let Some(live) = self.live(target)
        {
            live.snap.state = super::super::machine::after(interface, call, live.snap.state);
            if call == Call::Reset {
                live.snap = Snap::fresh();
                live.x = None;
            }
        }
        Ok(function)
    }

    /// fmi2NewDiscreteStates, fmi3UpdateDiscreteStates.
    fn new_discrete_states(&mut self) -> Result<&'static str, String> {
        let fmi3 = self.interface.is_fmi3();
        let function = self.named("fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates");
        let target = self.pick_target();
        let null = self.odd(0.05) && target != Target::OtherKind;
        // FMI 3.0 has six outputs: which one is NULL.
        let which = if fmi3 { self.rng.below(6) } else { 0 };
        self.describe(format!(
            "{function}({target:?}{})",
            if null {
                format!(", output {which} NULL")
            } else {
                String::new()
            }
        ));
        let reason = if fmi3 { "is NULL" } else { "eventInfo is NULL" };
        let p = self.null_first(target, null, reason, Call::UpdateDiscreteStates);
        let mut info = EventInfo {
            new_discrete_states_needed: 7,
            terminate_simulation: 7,
            ..EventInfo::default()
        };
        let c = self.instance(target);
        let raw = if fmi3 {
            let mut flags = [7u8; 5];
            let mut next = f64::NAN;
            let flag: Vec<*mut bool> = flags
                .iter_mut()
                .enumerate()
                .map(|(k, f)| {
                    if null && which == k {
                        ptr::null_mut()
                    } else {
                        (f as *mut u8).cast()
                    }
                })
                .collect();
            let next_pointer = if null && which == 5 {
                ptr::null_mut()
            } else {
                &raw mut next
            };
            // SAFETY: the instance as picked; local bytes (never read as Rust bools) or NULL.
            let raw = unsafe {
                self.fmu.binding.fmi3UpdateDiscreteStates(
                    c,
                    flag[0],
                    flag[1],
                    flag[2],
                    flag[3],
                    flag[4],
                    next_pointer,
                )
            } as c_int;
            let [a, b, n, v, d] = flags.map(c_int::from);
            info = EventInfo {
                new_discrete_states_needed: a,
                terminate_simulation: b,
                nominals_of_continuous_states_changed: n,
                values_of_continuous_states_changed: v,
                next_event_time_defined: d,
                next_event_time: next,
            };
            raw
        } else {
            let me = self.fmu.fmi2.library.me.expect("ME functions");
            // SAFETY: the instance as picked; a local EventInfo or NULL.
            unsafe { (me.new_discrete_states)(c, nulled(null, &mut info)) }
        };
        if self.check(function, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            if info.terminate_simulation > 1
                || info.new_discrete_states_needed != 0
                || info.nominals_of_continuous_states_changed != 0
                || info.values_of_continuous_states_changed != 0
                || info.next_event_time_defined != 0
            {
                return Err(format!("{function} returned OK with {info:?}"));
            }
            live.snap.terminated |= info.terminate_simulation == FMI2_TRUE;
        }
        Ok(function)
    }

    fn completed_integrator_step(&mut self) -> Result<&'static str, String> {
        let f = self.named("fmi2CompletedIntegratorStep", "fmi3CompletedIntegratorStep");
        let target = self.pick_target();
        let null = self.odd(0.05) && target != Target::OtherKind;
        self.describe(format!("{f}({target:?}{})", noted(null, ", a flag NULL")));
        let p = self.null_first(target, null, "is NULL", Call::CompletedIntegratorStep);
        let (mut enter, mut terminate) = (7, 7);
        let c = self.instance(target);
        let raw = if self.interface.is_fmi3() {
            let (mut e, mut t) = (7u8, 7u8);
            let e_pointer: *mut u8 = nulled(null, &raw mut e);
            // SAFETY: the instance as picked; local bytes (never read as Rust bools) or NULL.
            let raw = unsafe {
                self.fmu.binding.fmi3CompletedIntegratorStep(
                    c,
                    true,
                    e_pointer.cast(),
                    (&raw mut t).cast(),
                )
            } as c_int;
            (enter, terminate) = (c_int::from(e), c_int::from(t));
            raw
        } else {
            let me = self.fmu.fmi2.library.me.expect("ME functions");
            // SAFETY: the instance as picked; local flags or NULL.
            unsafe {
                (me.completed_integrator_step)(
                    c,
                    FMI2_TRUE,
                    nulled(null, &mut enter),
                    &mut terminate,
                )
            }
        };
        if self.check(f, target, raw, &p)? == Status::Ok && (enter != 0 || terminate != 0) {
            return Err(format!(
                "{f} returned OK with enterEventMode = {enter}, terminateSimulation = {terminate}: this plant has no step events"
            ));
        }
        Ok(f)
    }

    fn set_time(&mut self) -> Result<&'static str, String> {
        let f = self.named("fmi2SetTime", "fmi3SetTime");
        let target = self.pick_target();
        let now = self.snap(target).map_or(0.0, |s| s.time);
        let time = match self.choose(&[90, 10]) {
            0 => now + self.rng.uniform(0.0, 1e-2),
            _ => *self.rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
        };
        self.describe(format!("{f}({target:?}, {time})"));
        let p = self
            .by_target_or_state(Call::SetTime, target)
            .unwrap_or_else(|| {
                if time.is_finite() {
                    ok()
                } else {
                    error("must be a finite number")
                }
            });
        let me = self.fmu.fmi2.library.me.expect("ME functions");
        let c = self.instance(target);
        // SAFETY: the instance as picked; a plain value.
        let raw = unsafe {
            if self.interface.is_fmi3() {
                self.fmu.binding.fmi3SetTime(c, time) as c_int
            } else {
                (me.set_time)(c, time)
            }
        };
        if self.check(f, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            live.snap.time = time;
        }
        Ok(f)
    }

    fn set_continuous_states(&mut self) -> Result<&'static str, String> {
        let f = self.named("fmi2SetContinuousStates", "fmi3SetContinuousStates");
        let target = self.pick_target();
        let nx_model = self.fmu.fmi2.description.states.len();
        let known = self.live(target).and_then(|l| l.x.clone());
        if known.is_none()
            && self
                .snap(target)
                .is_some_and(|s| s.state == State::ContinuousTimeMode)
        {
            // Not read yet: read it (the start values lack the quaternion's, and a zero
            // quaternion is no attitude).
            return self.vector(Vector::States);
        }
        let mut x = known.clone().unwrap_or_else(|| vec![1.0; nx_model]);
        let mut wild = false;
        let mut non_finite = false;
        match self.choose(&[70, 10, 8, 6, 6]) {
            0 => {
                for v in &mut x {
                    *v += self.rng.uniform(-1e-4, 1e-4);
                }
            }
            1 => {
                let i = self
                    .rng
                    .below(x.len().max(1))
                    .min(x.len().saturating_sub(1));
                if let Some(v) = x.get_mut(i) {
                    *v = *self.rng.pick(&[f64::NAN, f64::INFINITY]);
                    non_finite = true;
                }
            }
            2 => {
                for v in &mut x {
                    *v *= 1e3;
                }
                wild = true;
            }
            3 => {
                x.push(0.0);
            }
            _ => {
                x.pop();
            }
        }
        let null = self.odd(0.04) && target != Target::OtherKind;
        self.describe(format!(
            "{f}({target:?}, nx={} of {nx_model}{}{})",
            x.len(),
            noted(null, ", x NULL"),
            if known.is_none() {
                ", ones: refused by state"
            } else {
                ""
            }
        ));
        let p = if self.snap(target).is_some() && null && !x.is_empty() {
            error("is NULL")
        } else if let Some(p) = self.by_target_or_state(Call::SetContinuousStates, target) {
            p
        } else if x.len() != nx_model {
            length_error("nx = ")
        } else if non_finite {
            error("must be a finite number")
        } else {
            ok()
        };
        let me = self.fmu.fmi2.library.me.expect("ME functions");
        let (c, pointer) = (self.instance(target), nulled_const(null, x.as_ptr()));
        // SAFETY: the instance as picked; `x.len()` values or NULL.
        let raw = unsafe {
            if self.interface.is_fmi3() {
                self.fmu
                    .binding
                    .fmi3SetContinuousStates(c, pointer, x.len()) as c_int
            } else {
                (me.set_continuous_states)(c, pointer, x.len())
            }
        };
        if self.check(f, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            live.snap.wild |= wild;
            live.x = None;
        }
        Ok(f)
    }

    fn vector(&mut self, vector: Vector) -> Result<&'static str, String> {
        let description = &self.fmu.fmi2.description;
        let fmi3 = self.interface.is_fmi3();
        let function = match (vector, fmi3) {
            (Vector::Derivatives, false) => "fmi2GetDerivatives",
            (Vector::Derivatives, true) => "fmi3GetContinuousStateDerivatives",
            (Vector::EventIndicators, false) => "fmi2GetEventIndicators",
            (Vector::EventIndicators, true) => "fmi3GetEventIndicators",
            (Vector::States, false) => "fmi2GetContinuousStates",
            (Vector::States, true) => "fmi3GetContinuousStates",
            (Vector::Nominals, false) => "fmi2GetNominalsOfContinuousStates",
            (Vector::Nominals, true) => "fmi3GetNominalsOfContinuousStates",
        };
        let (argument, expected) = match vector {
            Vector::EventIndicators => ("ni = ", description.event_indicators),
            _ => ("nx = ", description.states.len()),
        };
        let call = match vector {
            Vector::Nominals => Call::GetNominals,
            _ => Call::GetOdeVector,
        };
        let target = self.pick_target();
        let n = match self.choose(&[88, 6, 6]) {
            0 => expected,
            1 => expected + 1,
            _ => expected.saturating_sub(1),
        };
        let null = self.odd(0.04) && target != Target::OtherKind;
        self.describe(format!(
            "{function}({target:?}, n={n} of {expected}{})",
            noted(null, ", NULL")
        ));
        let wild = self.snap(target).is_some_and(|s| s.wild);
        let p = if self.snap(target).is_some() && null && n > 0 {
            error("is NULL")
        } else if let Some(p) = self.by_target_or_state(call, target) {
            p
        } else if n != expected {
            length_error(argument)
        } else if wild && !matches!(vector, Vector::Nominals | Vector::States) {
            one_of(&[Status::Ok, Status::Error])
        } else {
            ok()
        };
        let mut values = vec![f64::NAN; n];
        let me = self.fmu.fmi2.library.me.expect("ME functions");
        let get = match vector {
            Vector::Derivatives => me.get_derivatives,
            Vector::EventIndicators => me.get_event_indicators,
            Vector::States => me.get_continuous_states,
            Vector::Nominals => me.get_nominals_of_continuous_states,
        };
        let c = self.instance(target);
        let pointer = nulled(null, values.as_mut_ptr());
        let b = &self.fmu.binding;
        // SAFETY: the instance as picked; `n` writable values or NULL.
        let raw = unsafe {
            match (fmi3, vector) {
                (false, _) => get(c, pointer, n),
                (true, Vector::Derivatives) => {
                    b.fmi3GetContinuousStateDerivatives(c, pointer, n) as c_int
                }
                (true, Vector::EventIndicators) => b.fmi3GetEventIndicators(c, pointer, n) as c_int,
                (true, Vector::States) => b.fmi3GetContinuousStates(c, pointer, n) as c_int,
                (true, Vector::Nominals) => {
                    b.fmi3GetNominalsOfContinuousStates(c, pointer, n) as c_int
                }
            }
        };
        if self.check(function, target, raw, &p)? == Status::Ok && self.snap(target).is_some() {
            self.check_finite(function, &values)?;
            if let (Vector::States, Some(live)) = (vector, self.live(target)) {
                live.x = Some(values);
            }
        }
        Ok(function)
    }

    fn directional_derivative(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2GetDirectionalDerivative";
        let target = self.pick_target();
        let d = &self.fmu.fmi2.description;
        let (derivatives, states) = (d.derivatives.clone(), d.states.clone());
        let unknown_vr = d.vr_end() + 3;
        let pick = |rng: &mut Rng, from: &[u32]| -> Vec<u32> {
            (0..1 + rng.below(3))
                .map(|_| {
                    if from.is_empty() {
                        unknown_vr
                    } else {
                        *rng.pick(from)
                    }
                })
                .collect()
        };
        let mut unknowns = pick(&mut self.rng, &derivatives);
        let knowns = pick(&mut self.rng, &states);
        let mut seed: Vec<f64> = knowns.iter().map(|_| self.rng.uniform(-1.0, 1.0)).collect();
        let mut reason = None;
        match self.choose(&[80, 10, 10]) {
            1 => {
                unknowns.push(unknown_vr);
                reason = Some("");
            }
            2 => {
                seed[0] = f64::NAN;
                reason = Some("must be a finite number");
            }
            _ => {}
        }
        if derivatives.is_empty() {
            reason = Some("");
        }
        let null = self.null_argument_of_four(target);
        self.describe(format!(
            "{F}({target:?}, unknowns {unknowns:?}, knowns {knowns:?}, seed {seed:?}, NULL #{null})"
        ));
        let wild = self.snap(target).is_some_and(|s| s.wild);
        let p = if self.snap(target).is_some() && null > 0 {
            error("is NULL")
        } else if let Some(p) = self.by_target_or_state(Call::DirectionalDerivative, target) {
            p
        } else {
            match reason {
                Some("") => error_any(Vec::new()),
                Some(r) => error(r),
                None if wild => one_of(&[Status::Ok, Status::Error]),
                None => ok(),
            }
        };
        let arguments = DirectionalDerivative {
            n_seed: knowns.len(),
            n_sensitivity: unknowns.len(),
            unknowns: &unknowns,
            knowns: &knowns,
            seed: &seed,
            null,
        };
        self.directional_derivative_call(F, target, &p, &arguments)
    }

    /// fmi3GetDirectionalDerivative: derivatives with respect to states, as FMI 3.0 arrays.
    fn directional_derivative_fmi3(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi3GetDirectionalDerivative";
        let target = self.pick_target();
        let d = &self.fmu.description;
        let count = |vr: u32| {
            d.variables
                .iter()
                .find(|v| v.value_reference == vr)
                .map_or(1, |v| v.count)
        };
        // Without declared derivatives (no FMI 3.0 Model Exchange): unknown references.
        let unknown = self.fmu.fmi2.description.vr_end() + 3;
        let or_unknown = |v: &Vec<u32>| {
            if v.is_empty() {
                vec![unknown]
            } else {
                v.clone()
            }
        };
        let (derivatives, states) = (or_unknown(&d.derivatives), or_unknown(&d.states));
        let mut unknowns: Vec<u32> = (0..1 + self.rng.below(2))
            .map(|_| *self.rng.pick(&derivatives))
            .collect();
        let knowns: Vec<u32> = (0..1 + self.rng.below(2))
            .map(|_| *self.rng.pick(&states))
            .collect();
        let mut n_sensitivity: usize = unknowns.iter().map(|&vr| count(vr)).sum();
        let mut n_seed: usize = knowns.iter().map(|&vr| count(vr)).sum();
        let mut seed: Vec<f64> = (0..n_seed + 1)
            .map(|_| self.rng.uniform(-1.0, 1.0))
            .collect();
        let mut reason = None;
        match self.choose(&[76, 8, 8, 8]) {
            1 => {
                // Time counted in nSensitivity, so that its reference is what is refused.
                unknowns.push(0);
                n_sensitivity += 1;
                reason = Some("is time");
            }
            2 => {
                n_seed += 1;
                reason = Some("nSeed");
            }
            3 => {
                seed[0] = f64::NAN;
                reason = Some("must be a finite number");
            }
            _ => {}
        }
        let null = self.null_argument_of_four(target);
        self.describe(format!("{F}({target:?}, unknowns {unknowns:?}, knowns {knowns:?}, nSeed {n_seed}, NULL #{null})"));
        let wild = self.snap(target).is_some_and(|s| s.wild);
        // The export layer's order: the state; the unknowns (NULL, references), the knowns
        // (NULL, references, nSeed), the seed and sensitivity NULLs; then the seed's values.
        let p = self
            .by_target_or_state(Call::DirectionalDerivative, target)
            .unwrap_or_else(|| match (null, reason) {
                (1, _) => error("is NULL"),
                (_, Some("")) => error_any(Vec::new()),
                (_, Some("is time")) => error("is time"),
                (2, _) => error("is NULL"),
                (_, Some("nSeed")) => error("nSeed"),
                (3 | 4, _) => error("is NULL"),
                (_, Some(r)) => error(r),
                _ if wild => one_of(&[Status::Ok, Status::Error]),
                _ => ok(),
            });
        let arguments = DirectionalDerivative {
            unknowns: &unknowns,
            knowns: &knowns,
            seed: &seed,
            n_seed,
            n_sensitivity,
            null,
        };
        self.directional_derivative_call(F, target, &p, &arguments)
    }

    /// 0 (no NULL argument) mostly, else which of four array arguments is NULL.
    fn null_argument_of_four(&mut self, target: Target) -> usize {
        if self.odd(0.04) && target != Target::OtherKind {
            1 + self.rng.below(4)
        } else {
            0
        }
    }

    /// fmi2GetDirectionalDerivative or fmi3GetDirectionalDerivative (FMI 3.0 counts the seed
    /// and sensitivity values) with `arguments`, and its check.
    fn directional_derivative_call(
        &mut self,
        function: &'static str,
        target: Target,
        p: &Prediction,
        arguments: &DirectionalDerivative,
    ) -> Result<&'static str, String> {
        let a = arguments;
        let mut sensitivity = vec![f64::NAN; a.n_sensitivity];
        let c = self.instance(target);
        // The C argument names: vUnknown, nUnknown, vKnown, nKnown, seed, sensitivity.
        let (v_unknown, n_unknown) = (
            nulled_const(a.null == 1, a.unknowns.as_ptr()),
            a.unknowns.len(),
        );
        let (v_known, n_known) = (nulled_const(a.null == 2, a.knowns.as_ptr()), a.knowns.len());
        let seed = nulled_const(a.null == 3, a.seed.as_ptr());
        let out = nulled(a.null == 4, sensitivity.as_mut_ptr());
        let (n_seed, n_out) = (a.n_seed, a.n_sensitivity);
        // SAFETY: the instance as picked; arrays at least as long as the lengths passed
        // (FMI 3.0's `seed` has one spare), or NULL.
        let raw = self.call_either(
            |b| unsafe {
                b.fmi3GetDirectionalDerivative(
                    c, v_unknown, n_unknown, v_known, n_known, seed, n_seed, out, n_out,
                )
            },
            |f| unsafe {
                (f.get_directional_derivative)(c, v_unknown, n_unknown, v_known, n_known, seed, out)
            },
        );
        if self.check(function, target, raw, p)? == Status::Ok && self.snap(target).is_some() {
            self.check_finite(function, &sensitivity)?;
        }
        Ok(function)
    }

    fn do_step_me(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2DoStep";
        let target = self.pick_target();
        let t = self.snap(target).map_or(0.0, |s| s.time);
        self.describe(format!("{F}({target:?}, {t}, 1e-3) on Model Exchange"));
        let p = self
            .by_target_or_state(Call::DoStep, target)
            .expect("never allowed in ME");
        // SAFETY: the instance as picked; plain values.
        let raw =
            unsafe { (self.fmu.fmi2.library.f.do_step)(self.instance(target), t, 1e-3, FMI2_TRUE) };
        self.check(F, target, raw, &p)?;
        Ok(F)
    }

    /// fmi2GetReal of a few Real variables.
    fn get_real_me(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2GetReal";
        let target = self.pick_target();
        let reals: Vec<u32> = self
            .fmu
            .fmi2
            .description
            .of_type(BaseType::Real)
            .map(|v| v.value_reference)
            .collect();
        let mut vrs: Vec<u32> = (0..1 + self.rng.below(4))
            .map(|_| *self.rng.pick(&reals))
            .collect();
        let unknown = self.odd(0.1);
        if unknown {
            vrs.push(self.fmu.fmi2.description.vr_end() + 5);
        }
        self.describe(format!("{F}({target:?}, {vrs:?})"));
        let wild = self.snap(target).is_some_and(|s| s.wild);
        let p = self
            .by_target_or_state(Call::GetValues, target)
            .unwrap_or_else(|| {
                if unknown {
                    error_any(Vec::new())
                } else if wild {
                    one_of(&[Status::Ok, Status::Error])
                } else {
                    ok()
                }
            });
        let mut values = vec![f64::NAN; vrs.len()];
        // SAFETY: the instance as picked; `vrs.len()` entries behind both arrays.
        let (f, c) = (&self.fmu.fmi2.library.f, self.instance(target));
        let raw = unsafe { (f.get_real)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        if self.check(F, target, raw, &p)? == Status::Ok && self.snap(target).is_some() {
            self.check_finite(F, &values)?;
        }
        Ok(F)
    }

    /// fmi2SetReal of the inputs, to their start values (or a little off them).
    fn set_real_me(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2SetReal";
        let target = self.pick_target();
        let inputs: Vec<(u32, f64)> = self
            .fmu
            .fmi2
            .description
            .of_type(BaseType::Real)
            .filter(|v| v.causality == Causality::Input)
            .map(|v| (v.value_reference, v.start_real().unwrap_or(0.0)))
            .collect();
        if inputs.is_empty() {
            return self.get_real_me();
        }
        let chosen: Vec<(u32, f64)> = (0..1 + self.rng.below(3))
            .map(|_| *self.rng.pick(&inputs))
            .collect();
        let vrs: Vec<u32> = chosen.iter().map(|c| c.0).collect();
        let values: Vec<f64> = chosen
            .iter()
            .map(|c| c.1 + self.rng.uniform(-0.1, 0.1))
            .collect();
        self.describe(format!("{F}({target:?}, {vrs:?}, {values:?})"));
        let p = self
            .by_target_or_state(Call::SetValues, target)
            .unwrap_or_else(|| one_of(&[Status::Ok, Status::Warning, Status::Error]));
        // SAFETY: the instance as picked; `vrs.len()` entries behind both arrays.
        let (f, c) = (&self.fmu.fmi2.library.f, self.instance(target));
        let raw = unsafe { (f.set_real)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check(F, target, raw, &p)?;
        Ok(F)
    }
}

/// A wrong vector length, named as FMI 2.0 (`nx`, `ni`) or FMI 3.0 (`nContinuousStates`,
/// `nEventIndicators`) names it.
fn length_error(fmi2_argument: &str) -> Prediction {
    let fmi3_argument = if fmi2_argument == "ni = " {
        "nEventIndicators = "
    } else {
        "nContinuousStates = "
    };
    error_any(vec![fmi2_argument.to_owned(), fmi3_argument.to_owned()])
}
