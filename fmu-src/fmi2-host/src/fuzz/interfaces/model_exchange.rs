//! The FMI 2.0 Model Exchange calls of the fuzzer (the plant; every other FMU refuses
//! fmi2ModelExchange, and all FMUs refuse the ME functions on Co-Simulation instances).

use std::ffi::{CString, c_int};
use std::ptr;

use super::*;
use crate::model_description::{BaseType, Causality};

/// Relative weights of the calls of [`Fuzzer::step_model_exchange`], in its order.
const WEIGHTS: [u32; 26] = [
    3, 2, 4, 6, 8, 2, 2, // life cycle
    6, 6, 8, 10, 12, 14, // modes, time and states
    14, 8, 6, 3, 6, // vectors, directional derivative
    2, 5, 5, 4, 4, 4, // fmi2DoStep, FMU state
    6, 4, // values
];

/// The ODE vectors of [`Fuzzer::vector`].
#[derive(Clone, Copy)]
enum Vector {
    Derivatives,
    EventIndicators,
    States,
    Nominals,
}

impl Fuzzer<'_> {
    pub(super) fn step_model_exchange(&mut self) -> Result<&'static str, String> {
        let k = self.rng.weighted(&WEIGHTS);
        // The FMI 2.0 CS instance of this FMU accepts every call but those of ME (it has
        // directional derivatives too).
        self.allow_other_kind = matches!(k, 7..=16);
        Ok(match k {
            0 => return self.instantiate_model_exchange(),
            1 => self.free_instance_fmi2()?,
            2 => self.setup_experiment_me()?,
            3 => self.simple_me(Call::EnterInitializationMode)?,
            4 => self.simple_me(Call::ExitInitializationMode)?,
            5 => self.simple_me(Call::Terminate)?,
            6 => self.simple_me(Call::Reset)?,
            7 => self.simple_me(Call::EnterEventMode)?,
            8 => self.new_discrete_states()?,
            9 => self.simple_me(Call::EnterContinuousTimeMode)?,
            10 => self.completed_integrator_step()?,
            11 => self.set_time()?,
            12 => self.set_continuous_states()?,
            13 => self.vector(Vector::Derivatives)?,
            14 => self.vector(Vector::EventIndicators)?,
            15 => self.vector(Vector::States)?,
            16 => self.vector(Vector::Nominals)?,
            17 => self.directional_derivative()?,
            18 => self.do_step_me()?,
            19 => self.get_fmu_state()?,
            20 => self.set_fmu_state()?,
            21 => self.free_fmu_state()?,
            22 => self.serialize()?,
            23 => self.deserialize()?,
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

    fn is_plant(&self) -> bool {
        self.fmu.fmi2.description.model_exchange
    }

    fn instantiate_model_exchange(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2Instantiate";
        if self.lives.len() >= self.config.max_instances {
            return self.free_instance_fmi2();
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
        self.instantiated(
            F,
            c,
            expected_ok,
            sink,
            callback_kind == 0,
            name_c,
            logging_on,
        )?;
        Ok(F)
    }

    fn free_instance_fmi2(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2FreeInstance";
        let target = self.pick_target();
        self.describe(format!("{F}({target:?})"));
        self.free_raw(self.instance(target));
        match target {
            Target::Live(i) => self.retire(i, F)?,
            Target::Foreign => self.check_outsider_refused_free(target)?,
            _ => {}
        }
        self.check_lines_elsewhere(Target::Null)?;
        Ok(F)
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
        self.describe(format!(
            "{F}({target:?}, start={start}, stopDefined={stop_defined}, stop={stop})"
        ));
        let stop_time = stop_defined.then_some(stop);
        let p = self
            .by_target_or_state(Call::SetupExperiment, target)
            .unwrap_or_else(|| {
                if !start.is_finite() {
                    error("startTime")
                } else if stop_time.is_some_and(|s| s < start) {
                    error("stopTime")
                } else {
                    ok()
                }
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
            live.snap.stop_time = stop_time;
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
        // SAFETY: the instance as picked.
        let raw = unsafe { c_function(self.instance(target)) };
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

    fn new_discrete_states(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2NewDiscreteStates";
        let target = self.pick_target();
        let null = self.odd(0.05) && target != Target::OtherKind;
        self.describe(format!(
            "{F}({target:?}{})",
            if null { ", eventInfo NULL" } else { "" }
        ));
        let p = self.null_first(
            target,
            null,
            "eventInfo is NULL",
            Call::UpdateDiscreteStates,
        );
        let mut info = EventInfo {
            new_discrete_states_needed: 7,
            terminate_simulation: 7,
            ..EventInfo::default()
        };
        let me = self.fmu.fmi2.library.me.expect("ME functions");
        // SAFETY: the instance as picked; a local EventInfo or NULL.
        let raw = unsafe {
            (me.new_discrete_states)(
                self.instance(target),
                if null { ptr::null_mut() } else { &mut info },
            )
        };
        if self.check(F, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            if info.terminate_simulation > 1
                || info.new_discrete_states_needed != 0
                || info.next_event_time_defined != 0
            {
                return Err(format!("{F} returned OK with {info:?}"));
            }
            live.snap.terminated |= info.terminate_simulation == FMI2_TRUE;
        }
        Ok(F)
    }

    fn completed_integrator_step(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2CompletedIntegratorStep";
        let target = self.pick_target();
        let null = self.odd(0.05) && target != Target::OtherKind;
        self.describe(format!(
            "{F}({target:?}{})",
            if null { ", a flag NULL" } else { "" }
        ));
        let p = self.null_first(target, null, "is NULL", Call::CompletedIntegratorStep);
        let (mut enter, mut terminate) = (7, 7);
        let me = self.fmu.fmi2.library.me.expect("ME functions");
        // SAFETY: the instance as picked; local flags or NULL.
        let raw = unsafe {
            (me.completed_integrator_step)(
                self.instance(target),
                FMI2_TRUE,
                if null { ptr::null_mut() } else { &mut enter },
                &mut terminate,
            )
        };
        if self.check(F, target, raw, &p)? == Status::Ok && (enter != 0 || terminate != 0) {
            return Err(format!(
                "{F} returned OK with enterEventMode = {enter}, terminateSimulation = {terminate}: this plant has no step events"
            ));
        }
        Ok(F)
    }

    fn set_time(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2SetTime";
        let target = self.pick_target();
        let now = self.snap(target).map_or(0.0, |s| s.time);
        let time = match self.choose(&[90, 10]) {
            0 => now + self.rng.uniform(0.0, 1e-2),
            _ => *self.rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
        };
        self.describe(format!("{F}({target:?}, {time})"));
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
        // SAFETY: the instance as picked; a plain value.
        let raw = unsafe { (me.set_time)(self.instance(target), time) };
        if self.check(F, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            live.snap.time = time;
        }
        Ok(F)
    }

    fn set_continuous_states(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi2SetContinuousStates";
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
            "{F}({target:?}, nx={} of {nx_model}{}{})",
            x.len(),
            if null { ", x NULL" } else { "" },
            if known.is_none() {
                ", ones: refused by state"
            } else {
                ""
            }
        ));
        let p = if self.snap(target).is_some() && null && !x.is_empty() {
            error("x is NULL")
        } else if let Some(p) = self.by_target_or_state(Call::SetContinuousStates, target) {
            p
        } else if x.len() != nx_model {
            error("nx = ")
        } else if non_finite {
            error("must be a finite number")
        } else {
            ok()
        };
        let me = self.fmu.fmi2.library.me.expect("ME functions");
        // SAFETY: the instance as picked; `x.len()` values or NULL.
        let raw = unsafe {
            (me.set_continuous_states)(
                self.instance(target),
                if null { ptr::null() } else { x.as_ptr() },
                x.len(),
            )
        };
        if self.check(F, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            live.snap.wild |= wild;
            live.x = None;
        }
        Ok(F)
    }

    fn vector(&mut self, vector: Vector) -> Result<&'static str, String> {
        let description = &self.fmu.fmi2.description;
        let (function, argument, expected, call) = match vector {
            Vector::Derivatives => (
                "fmi2GetDerivatives",
                "nx = ",
                description.states.len(),
                Call::GetOdeVector,
            ),
            Vector::EventIndicators => (
                "fmi2GetEventIndicators",
                "ni = ",
                description.event_indicators,
                Call::GetOdeVector,
            ),
            Vector::States => (
                "fmi2GetContinuousStates",
                "nx = ",
                description.states.len(),
                Call::GetOdeVector,
            ),
            Vector::Nominals => (
                "fmi2GetNominalsOfContinuousStates",
                "nx = ",
                description.states.len(),
                Call::GetNominals,
            ),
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
            if null { ", NULL" } else { "" }
        ));
        let wild = self.snap(target).is_some_and(|s| s.wild);
        let p = if self.snap(target).is_some() && null && n > 0 {
            error("is NULL")
        } else if let Some(p) = self.by_target_or_state(call, target) {
            p
        } else if n != expected {
            error(argument)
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
        // SAFETY: the instance as picked; `n` writable values or NULL.
        let raw = unsafe {
            get(
                self.instance(target),
                if null {
                    ptr::null_mut()
                } else {
                    values.as_mut_ptr()
                },
                n,
            )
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
        let null = if self.odd(0.04) && target != Target::OtherKind {
            1 + self.rng.below(4)
        } else {
            0
        };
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
        let mut sensitivity = vec![f64::NAN; unknowns.len()];
        let n = |k: usize, p: *const u32| if null == k { ptr::null() } else { p };
        // SAFETY: the instance as picked; arrays of the lengths passed, or NULL.
        let raw = unsafe {
            (self.fmu.fmi2.library.f.get_directional_derivative)(
                self.instance(target),
                n(1, unknowns.as_ptr()),
                unknowns.len(),
                n(2, knowns.as_ptr()),
                knowns.len(),
                if null == 3 {
                    ptr::null()
                } else {
                    seed.as_ptr()
                },
                if null == 4 {
                    ptr::null_mut()
                } else {
                    sensitivity.as_mut_ptr()
                },
            )
        };
        if self.check(F, target, raw, &p)? == Status::Ok && self.snap(target).is_some() {
            self.check_finite(F, &sensitivity)?;
        }
        Ok(F)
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
        let raw = unsafe {
            (self.fmu.fmi2.library.f.get_real)(
                self.instance(target),
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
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
        let raw = unsafe {
            (self.fmu.fmi2.library.f.set_real)(
                self.instance(target),
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
            )
        };
        self.check(F, target, raw, &p)?;
        Ok(F)
    }
}
