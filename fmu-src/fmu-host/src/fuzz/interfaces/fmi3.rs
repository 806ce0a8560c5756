//! The FMI 3.0 Co-Simulation calls of the fuzzer.

use std::ffi::{CString, c_int, c_void};
use std::ptr;

use super::*;
use crate::fmi3::{Variable, sys};
use crate::log::CATEGORIES;
use crate::model_description::Causality;

/// Relative weights of the calls of [`Fuzzer::step_fmi3`], in its order.
const WEIGHTS: [u32; 23] = [
    3, 1, 2, 2, 8, 10, 3, 3, // life cycle
    14, 4, 4, 12, 4, 4, // values
    6, 6, 5, 2, 5, 6, // FMU state
    40, 3, 1, // step, Model Exchange on CS, unsupported
];

impl Fuzzer<'_> {
    pub(super) fn step_fmi3(&mut self) -> Result<&'static str, String> {
        Ok(match self.rng.weighted(&WEIGHTS) {
            0 => return self.instantiate_fmi3(),
            1 => self.instantiate_model_exchange_fmi3()?,
            2 => self.free_instance()?,
            3 => self.set_debug_logging_fmi3()?,
            4 => self.enter_initialization_mode_fmi3()?,
            5 => self.simple_fmi3(Call::ExitInitializationMode)?,
            6 => self.simple_fmi3(Call::Terminate)?,
            7 => self.simple_fmi3(Call::Reset)?,
            k @ 8..=13 => {
                self.values_fmi3(k >= 11, ["Float64", "Int32", "Boolean"][(k - 8) % 3])?
            }
            k @ 14..=19 => self.fmu_state_call(k - 14)?,
            20 => self.do_step_fmi3()?,
            21 => self.model_exchange_on_co_simulation()?,
            _ => self.unsupported_fmi3()?,
        })
    }

    fn instantiate_fmi3(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi3InstantiateCoSimulation";
        if self.lives.len() >= self.config.max_instances {
            return self.free_instance();
        }
        self.next_name += 1;
        let k = self.next_name;
        let name: Option<Vec<u8>> = match self.choose(&[85, 5, 4, 3, 3]) {
            0 => Some(format!("fuzz3-{k}").into_bytes()),
            1 => Some(format!("fuzz3-%s%n-{k}").into_bytes()),
            2 => Some(Vec::new()),
            3 => None,
            _ => Some(vec![0xff, 0xfe, b'x']),
        };
        let name_ok = name
            .as_ref()
            .is_some_and(|n| !n.is_empty() && std::str::from_utf8(n).is_ok());
        let name_c = name.map(|n| CString::new(n).expect("no NUL"));
        let right = self.fmu.description.instantiation_token.clone();
        let mut flipped = right.clone().into_bytes();
        flipped[1] = if flipped[1] == b'0' { b'1' } else { b'0' };
        let tokens = [
            Some(right),
            None,
            Some(self.fmu.fmi2.description.guid.clone()),
            Some(String::from_utf8(flipped).expect("ASCII")),
        ];
        let which = self.choose(&[88, 4, 4, 4]);
        let token = tokens[which]
            .as_ref()
            .map(|t| CString::new(t.as_str()).expect("no NUL"));
        let event_mode_used = self.odd(0.05);
        let required: [u32; 2] = [1, 2];
        let n_required = if self.odd(0.05) { 2 } else { 0 };
        let logging_on = self.rng.chance(0.3);
        let callback_kind = self.choose(&[92, 4, 4]);
        let sink = LogSink::new();
        let (environment, callback): (*mut c_void, sys::fmi3LogMessageCallback) =
            match callback_kind {
                0 => (sink.environment(), Some(crate::fmi3::log_message)),
                1 => (sink.environment(), None),
                _ => (ptr::null_mut(), Some(crate::fmi3::log_message)),
            };
        self.describe(format!(
            "{F}(name={:?}, token#{which}, eventModeUsed={event_mode_used}, nRequired={n_required}, loggingOn={logging_on}, callback#{callback_kind})",
            name_c.as_ref().map(|n| n.to_string_lossy())
        ));
        let expected_ok = name_ok && which == 0 && !event_mode_used && n_required == 0;
        // SAFETY: NULL or live NUL-terminated strings, a live array of `n_required` value
        // references, and the sink, which outlives the instance (kept in its `Live`).
        let instance = unsafe {
            self.fmu.binding.fmi3InstantiateCoSimulation(
                name_c.as_ref().map_or(ptr::null(), |n| n.as_ptr()),
                token.as_ref().map_or(ptr::null(), |t| t.as_ptr()),
                c"file:///nonexistent/resources/".as_ptr(),
                false,
                logging_on,
                event_mode_used,
                false,
                required.as_ptr(),
                n_required,
                environment,
                callback,
                None,
            )
        };
        let captured = callback_kind == 0;
        self.instantiated(F, instance, expected_ok, sink, captured, name_c, logging_on)?;
        Ok(F)
    }

    /// The checks after an instantiation, and the new `Live`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn instantiated(
        &mut self,
        function: &'static str,
        instance: *mut c_void,
        expected_ok: bool,
        sink: Box<LogSink>,
        captured: bool,
        name: Option<CString>,
        logging_on: bool,
    ) -> Result<(), String> {
        let lines = sink.take();
        self.check_lines_elsewhere(Target::Null)?;
        if instance.is_null() == expected_ok {
            return Err(format!(
                "{function} returned {}, but the model expects {}; log: {lines:?}",
                returned(instance),
                if expected_ok { "an instance" } else { "NULL" }
            ));
        }
        let shown = name
            .and_then(|n| n.into_string().ok())
            .filter(|n| !n.is_empty())
            .unwrap_or_default();
        let categories = initial_categories(logging_on);
        if captured {
            let fmi3 = self.interface.is_fmi3();
            self.check_lines(function, &lines, Some(&shown), &categories, fmi3)?;
        }
        check_instantiation_lines(function, instance.is_null(), captured, &lines)?;
        if instance.is_null() {
            self.stats.refused_instantiations += 1;
            return Ok(());
        }
        self.stats.instances += 1;
        self.lives.push(Live {
            instance,
            name: shown,
            sink: captured.then_some(sink),
            snap: Snap::fresh(),
            categories,
            handles: Vec::new(),
            x: None,
        });
        Ok(())
    }

    /// `fmi3InstantiateModelExchange`: an instance exactly when the FMI 3.0
    /// modelDescription declares `<ModelExchange>` (freed again at once: the FMI 3.0 Model
    /// Exchange modes are the table's [`Interface::Fmi3ModelExchange`], not driven here yet).
    fn instantiate_model_exchange_fmi3(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi3InstantiateModelExchange";
        let declared = self.fmu.description.model_exchange;
        let token =
            CString::new(self.fmu.description.instantiation_token.as_str()).expect("no NUL");
        let sink = LogSink::new();
        self.describe(format!("{F}(declared={declared})"));
        // SAFETY: live strings and sink for the call; an instance is freed before the sink.
        let instance = unsafe {
            self.fmu.binding.fmi3InstantiateModelExchange(
                c"fuzz3-me".as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                false,
                sink.environment(),
                Some(crate::fmi3::log_message),
            )
        };
        let lines = sink.take();
        if instance.is_null() == declared {
            return Err(format!(
                "{F} returned {} for an FMU that {} <ModelExchange>: {lines:?}",
                returned(instance),
                if declared {
                    "declares"
                } else {
                    "does not declare"
                }
            ));
        }
        if instance.is_null() {
            self.stats.refused_instantiations += 1;
            if !lines.iter().any(|l| {
                l.status == 3 && l.text().starts_with(F) && l.text().contains("Model Exchange")
            }) {
                return Err(format!(
                    "{F} returned NULL without a line saying why: {lines:?}"
                ));
            }
        } else {
            self.stats.instances += 1;
            self.free_raw(instance);
        }
        self.check_lines_elsewhere(Target::Null)?;
        Ok(F)
    }

    /// fmi3FreeInstance or fmi2FreeInstance, as the interface calls it.
    pub(super) fn free_instance(&mut self) -> Result<&'static str, String> {
        let function = self.named("fmi2FreeInstance", "fmi3FreeInstance");
        let target = self.pick_target();
        self.describe(format!("{function}({target:?})"));
        self.free_raw(self.instance(target));
        match target {
            Target::Live(i) => self.retire(i, function)?,
            Target::Foreign | Target::OtherKind => self.check_outsider_refused_free(target)?,
            _ => {}
        }
        self.check_lines_elsewhere(Target::Null)?;
        Ok(function)
    }

    fn set_debug_logging_fmi3(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi3SetDebugLogging";
        let target = self.pick_target();
        let on = self.rng.chance(0.5);
        let n = self.rng.below(3);
        let unknown = self.odd(0.1);
        let mut names: Vec<CString> = (0..n)
            .map(|_| CString::new(*self.rng.pick(&CATEGORIES)).expect("no NUL"))
            .collect();
        if unknown {
            names.push(CString::new("logBogus").expect("no NUL"));
        }
        let pointers: Vec<*const std::ffi::c_char> = names.iter().map(|c| c.as_ptr()).collect();
        let null_array = !pointers.is_empty() && self.odd(0.05);
        self.describe(format!(
            "{F}({target:?}, on={on}, {names:?}{})",
            noted(null_array, " as NULL")
        ));
        let p = self
            .by_target_or_state(Call::SetDebugLogging, target)
            .unwrap_or_else(|| match (null_array, unknown) {
                (true, _) => error("is NULL"),
                (_, true) => error("unknown log category"),
                _ => ok(),
            });
        let array = nulled_const(null_array, pointers.as_ptr());
        // SAFETY: the instance as picked; `pointers.len()` live strings or NULL.
        let raw = unsafe {
            self.fmu
                .binding
                .fmi3SetDebugLogging(self.instance(target), on, pointers.len(), array)
        } as c_int;
        if self.check(F, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            if names.is_empty() {
                live.categories = [on; 6];
            } else {
                for name in &names {
                    let i = CATEGORIES
                        .iter()
                        .position(|c| c.as_bytes() == name.as_bytes())
                        .expect("known");
                    live.categories[i] = on;
                }
            }
        }
        Ok(F)
    }

    pub(super) fn enter_initialization_mode_fmi3(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi3EnterInitializationMode";
        let target = self.pick_target();
        let start = match self.choose(&[80, 10, 6, 4]) {
            0 => 0.0,
            1 => self.rng.uniform(-5.0, 5.0),
            2 => *self.rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
            _ => -0.0,
        };
        let stop_defined = self.rng.chance(0.5);
        let stop = match self.choose(&[80, 10, 10]) {
            0 => start + self.rng.uniform(0.05, 20.0),
            1 => start - 1.0,
            _ => f64::NAN,
        };
        let experiment = (start, stop_defined, stop);
        let p = self.predict_experiment(
            F,
            Call::EnterInitializationMode,
            target,
            experiment,
            |s, start| s.is_finite() && s >= start,
        );
        // SAFETY: the instance as picked; plain values.
        let raw = unsafe {
            self.fmu.binding.fmi3EnterInitializationMode(
                self.instance(target),
                true,
                1e-6,
                start,
                stop_defined,
                stop,
            )
        } as c_int;
        if self.check(F, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            live.snap.state = State::InitializationMode;
            live.snap.time = start;
            live.snap.stop_time = stop_defined.then_some(stop);
        }
        Ok(F)
    }

    /// Describes a call that sets the experiment `(start, stopDefined, stop)` and predicts
    /// it: refused by target or state, else an error for a start that is not finite or for
    /// a defined stop that `stop_ok(stop, start)` rejects.
    pub(super) fn predict_experiment(
        &mut self,
        function: &str,
        call: Call,
        target: Target,
        (start, stop_defined, stop): (f64, bool, f64),
        stop_ok: fn(f64, f64) -> bool,
    ) -> Prediction {
        self.describe(format!(
            "{function}({target:?}, start={start}, stopDefined={stop_defined}, stop={stop})"
        ));
        let stop_time = stop_defined.then_some(stop);
        self.by_target_or_state(call, target).unwrap_or_else(|| {
            if !start.is_finite() {
                error("startTime")
            } else if stop_time.is_some_and(|s| !stop_ok(s, start)) {
                error("stopTime")
            } else {
                ok()
            }
        })
    }

    /// fmi3ExitInitializationMode, fmi3Terminate, fmi3Reset.
    pub(super) fn simple_fmi3(&mut self, call: Call) -> Result<&'static str, String> {
        let function = match call {
            Call::ExitInitializationMode => "fmi3ExitInitializationMode",
            Call::Terminate => "fmi3Terminate",
            _ => "fmi3Reset",
        };
        let target = self.pick_target();
        self.describe(format!("{function}({target:?})"));
        let dirty = self.snap(target).is_some_and(|s| s.dirty || s.wild);
        let p = self.by_target_or_state(call, target).unwrap_or_else(|| {
            if call == Call::ExitInitializationMode && dirty {
                one_of(&[Status::Ok, Status::Warning, Status::Error])
            } else {
                ok()
            }
        });
        let b = &self.fmu.binding;
        let c = self.instance(target);
        // SAFETY: the instance as picked.
        let raw = unsafe {
            match call {
                Call::ExitInitializationMode => b.fmi3ExitInitializationMode(c),
                Call::Terminate => b.fmi3Terminate(c),
                _ => b.fmi3Reset(c),
            }
        } as c_int;
        let interface = self.interface;
        if self.check(function, target, raw, &p)? <= Status::Warning
            && let Some(live) = self.live(target)
        {
            live.snap.state = super::super::machine::after(interface, call, live.snap.state);
            if call == Call::Reset {
                live.snap = Snap::fresh();
            }
        }
        Ok(function)
    }

    /// The FMI 2.0 scalar variable behind the first element of `v`.
    fn fmi2_of(&self, v: &Variable) -> Option<&crate::model_description::ScalarVariable> {
        v.fmi2_first
            .and_then(|vr| self.fmu.fmi2.description.by_vr(vr))
    }

    /// fmi3Get/Set{Float64,Int32,Boolean}.
    pub(super) fn values_fmi3(
        &mut self,
        writing: bool,
        type_name: &'static str,
    ) -> Result<&'static str, String> {
        let function: &'static str = match (writing, type_name) {
            (false, "Float64") => "fmi3GetFloat64",
            (false, "Int32") => "fmi3GetInt32",
            (false, _) => "fmi3GetBoolean",
            (true, "Float64") => "fmi3SetFloat64",
            (true, "Int32") => "fmi3SetInt32",
            (true, _) => "fmi3SetBoolean",
        };
        let target = self.pick_target();
        let variables = &self.fmu.description.variables;
        let of_type: Vec<Variable> = variables
            .iter()
            .filter(|v| v.type_name == type_name && !(writing && v.causality == "independent"))
            .cloned()
            .collect();
        let n = 1 + self.rng.below(3);
        let mut chosen: Vec<Option<Variable>> = (0..n)
            .map(|_| (!of_type.is_empty()).then(|| self.rng.pick(&of_type).clone()))
            .collect();
        // Adversarial references: unknown, of another type, time written.
        match self.choose(&[80, 8, 8, 4]) {
            1 => chosen.push(None),
            2 => {
                let others: Vec<Variable> = variables
                    .iter()
                    .filter(|v| v.type_name != type_name)
                    .cloned()
                    .collect();
                if !others.is_empty() {
                    chosen.push(Some(self.rng.pick(&others).clone()))
                }
            }
            3 => chosen.insert(
                0,
                variables
                    .iter()
                    .find(|v| v.causality == "independent")
                    .cloned(),
            ),
            _ => {}
        }
        let unknown_vr = self.fmu.fmi2.description.vr_end() + 7;
        let vrs: Vec<u32> = chosen
            .iter()
            .map(|v| v.as_ref().map_or(unknown_vr, |v| v.value_reference))
            .collect();
        let count: usize = chosen
            .iter()
            .map(|v| v.as_ref().map_or(1, |v| v.count))
            .sum();
        let n_values = match self.choose(&[85, 8, 7]) {
            0 => count,
            1 => count + 1,
            _ => count.saturating_sub(1),
        };
        let null_vr = !vrs.is_empty() && self.odd(0.03);
        let null_values = n_values > 0 && self.odd(0.03);
        // The prediction, in the export layer's order: state, NULLs, references, count.
        let mut p = self.by_target_or_state(
            if writing {
                Call::SetValues
            } else {
                Call::GetValues
            },
            target,
        );
        if p.is_none() && null_vr {
            p = Some(error("valueReferences is NULL"));
        }
        if p.is_none() && null_values {
            p = Some(error("values is NULL"));
        }
        if p.is_none() {
            for v in &chosen {
                p = match v {
                    None => Some(error("is unknown")),
                    Some(v)
                        if v.causality == "independent" && (writing || type_name != "Float64") =>
                    {
                        Some(error("is time"))
                    }
                    Some(v) if v.type_name != type_name => Some(error("of type")),
                    _ => None,
                };
                if p.is_some() {
                    break;
                }
            }
        }
        if p.is_none() && n_values != count {
            p = Some(error("nValues"));
        }
        // The values to write: start values (tame), or wild ones.
        let mut float64 = vec![f64::NAN; n_values];
        let mut int32 = vec![0x5a5a_i32; n_values];
        let mut boolean = vec![0xa5u8; n_values];
        let mut at_start = true;
        let mut wild = false;
        let mut bad_boolean = false;
        if writing {
            let mut i = 0;
            for v in chosen.iter().flatten() {
                let starts: Vec<String> = self
                    .fmu_start(v)
                    .split_whitespace()
                    .map(str::to_owned)
                    .collect();
                for e in 0..v.count {
                    if i >= n_values {
                        break;
                    }
                    let start = starts.get(e).cloned().unwrap_or_else(|| "0".to_owned());
                    let adversarial = self.odd(0.2);
                    at_start &= !adversarial;
                    match type_name {
                        "Float64" => {
                            let s: f64 = start.parse().unwrap_or(0.0);
                            float64[i] = if adversarial {
                                let x = *self.rng.pick(&[
                                    f64::NAN,
                                    f64::INFINITY,
                                    1e300,
                                    -1e9,
                                    0.0,
                                    s * 1.5,
                                ]);
                                wild |= !x.is_finite() || x.abs() > 1e6;
                                x
                            } else {
                                s
                            };
                        }
                        "Int32" => {
                            int32[i] = if adversarial {
                                wild = true;
                                *self.rng.pick(&[0, -1, 7, i32::MIN, i32::MAX])
                            } else {
                                start.parse().unwrap_or(0)
                            };
                        }
                        _ => {
                            boolean[i] = if adversarial {
                                let b = *self.rng.pick(&[0u8, 1, 2, 255]);
                                bad_boolean |= b > 1;
                                b
                            } else {
                                u8::from(start == "true" || start == "1")
                            };
                        }
                    }
                    i += 1;
                }
            }
            // Extra values (nValues too large) stay as initialized: refused before use.
        }
        if p.is_none() && writing {
            let before_init = self.snap(target).is_some_and(|s| {
                matches!(s.state, State::Instantiated | State::InitializationMode)
            });
            let settable = chosen
                .iter()
                .flatten()
                .all(|v| self.fmi2_of(v).is_some_and(|s| s.settable(before_init)));
            p = Some(if bad_boolean {
                error("neither fmi3True")
            } else if !settable {
                one_of(&[Status::Error])
            } else if at_start {
                ok()
            } else {
                one_of(&[Status::Ok, Status::Warning, Status::Error])
            });
        }
        let wild_now = self.snap(target).is_some_and(|s| s.wild);
        let p = p.unwrap_or_else(|| {
            if wild_now {
                one_of(&[Status::Ok, Status::Error])
            } else {
                ok()
            }
        });
        self.describe(format!(
            "{function}({target:?}, vr={vrs:?}, nValues={n_values} of {count}{}{}{})",
            noted(null_vr, ", vr NULL"),
            noted(null_values, ", values NULL"),
            if writing && !at_start {
                match type_name {
                    "Float64" => format!(", values {float64:?}"),
                    "Int32" => format!(", values {int32:?}"),
                    _ => format!(", values {boolean:?}"),
                }
            } else {
                String::new()
            }
        ));
        let c = self.instance(target);
        let (vr_ptr, n_vr) = (nulled_const(null_vr, vrs.as_ptr()), vrs.len());
        let float64_ptr = nulled(null_values, float64.as_mut_ptr());
        let int32_ptr = nulled(null_values, int32.as_mut_ptr());
        let boolean_ptr: *mut sys::fmi3Boolean = nulled(null_values, boolean.as_mut_ptr()).cast();
        let b = &self.fmu.binding;
        // SAFETY: the instance as picked; `vrs.len()` references and `n_values` values behind
        // the non-NULL pointers (the Booleans as bytes, never read as Rust `bool`).
        let raw = unsafe {
            match function {
                "fmi3GetFloat64" => b.fmi3GetFloat64(c, vr_ptr, n_vr, float64_ptr, n_values),
                "fmi3GetInt32" => b.fmi3GetInt32(c, vr_ptr, n_vr, int32_ptr, n_values),
                "fmi3GetBoolean" => b.fmi3GetBoolean(c, vr_ptr, n_vr, boolean_ptr, n_values),
                "fmi3SetFloat64" => b.fmi3SetFloat64(c, vr_ptr, n_vr, float64_ptr, n_values),
                "fmi3SetInt32" => b.fmi3SetInt32(c, vr_ptr, n_vr, int32_ptr, n_values),
                _ => b.fmi3SetBoolean(c, vr_ptr, n_vr, boolean_ptr, n_values),
            }
        } as c_int;
        let status = self.check(function, target, raw, &p)?;
        if status == Status::Ok && !writing {
            match type_name {
                "Float64" => self.check_finite(function, &float64)?,
                "Boolean" => {
                    if let Some(b) = boolean.iter().find(|b| **b > 1) {
                        return Err(format!("{function} returned OK with a Boolean byte {b}"));
                    }
                }
                _ => {}
            }
        }
        if writing && status <= Status::Warning {
            let parameter = chosen.iter().flatten().any(|v| {
                self.fmi2_of(v)
                    .is_some_and(|s| s.causality == Causality::Parameter)
            });
            if let Some(live) = self.live(target) {
                live.snap.dirty |= parameter && !at_start;
                live.snap.wild |= wild || (!at_start && parameter);
            }
        }
        Ok(function)
    }

    /// The `start` attribute of `v` as written in the FMI 2.0 table (its first element's
    /// variable carries the array's start in FMI 3.0; element by element in FMI 2.0).
    fn fmu_start(&self, v: &Variable) -> String {
        let Some(first) = v.fmi2_first else {
            return String::new();
        };
        (first..first + v.count as u32)
            .map(|vr| {
                self.fmu
                    .fmi2
                    .description
                    .by_vr(vr)
                    .and_then(|s| s.start.clone())
                    .unwrap_or_else(|| "0".to_owned())
            })
            .collect::<Vec<_>>()
            .join(" ")
    }

    pub(super) fn do_step_fmi3(&mut self) -> Result<&'static str, String> {
        const F: &str = "fmi3DoStep";
        let target = self.pick_target();
        let now = self.snap(target).map_or(0.0, |s| s.time);
        let t = match self.choose(&[88, 6, 6]) {
            0 => now,
            1 => now + 0.5,
            _ => f64::NAN,
        };
        let h = match self.choose(&[85, 5, 5, 5]) {
            0 => {
                let random = self.rng.uniform(1e-4, 2e-2);
                *self.rng.pick(&[1e-3, 1e-3, 5e-3, random])
            }
            1 => 0.0,
            2 => -1e-3,
            _ => *self.rng.pick(&[f64::NAN, f64::INFINITY]),
        };
        let null_output = if self.odd(0.04) {
            1 + self.rng.below(4)
        } else {
            0
        };
        self.describe(format!(
            "{F}({target:?}, t={t}, h={h}, null output #{null_output})"
        ));
        let live_state = self.snap(target).map(|s| (s.wild, s.stop_time));
        let p = match (live_state, null_output) {
            (Some(_), k) if k > 0 => error("is NULL"),
            _ => self
                .by_target_or_state(Call::DoStep, target)
                .unwrap_or_else(|| {
                    let (wild, stop) = live_state.expect("a live target");
                    if !(h > 0.0 && h.is_finite()) {
                        error("communicationStepSize")
                    } else if !t.is_finite() || !super::super::is_close(t, now) {
                        error("currentCommunicationPoint")
                    } else if stop.is_some_and(|s| t + h > s && !super::super::is_close(t + h, s)) {
                        error("stopTime")
                    } else if wild {
                        one_of(&[Status::Ok, Status::Warning, Status::Discard, Status::Error])
                    } else {
                        one_of(&[Status::Ok, Status::Warning, Status::Discard])
                    }
                }),
        };
        let (mut event, mut terminate, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        let out = |k: usize, p: *mut u8| if null_output == k { ptr::null_mut() } else { p };
        // SAFETY: the instance as picked; the outputs are locals or NULL.
        let raw = unsafe {
            self.fmu.binding.fmi3DoStep(
                self.instance(target),
                t,
                h,
                false,
                out(1, &raw mut event).cast(),
                out(2, &raw mut terminate).cast(),
                out(3, &raw mut early).cast(),
                nulled(null_output == 4, &mut last),
            )
        } as c_int;
        let status = self.check(F, target, raw, &p)?;
        if status > Status::Discard {
            return Ok(F);
        }
        let Some(live) = self.live(target) else {
            return Ok(F);
        };
        if event != 0 || early != 0 {
            return Err(format!(
                "{F}: eventHandlingNeeded = {event}, earlyReturn = {early}"
            ));
        }
        if status == Status::Discard {
            if terminate != 1 || !(last >= t && last <= t + h + 1e-12) {
                return Err(format!(
                    "{F} returned fmi3Discard with terminateSimulation = {terminate}, lastSuccessfulTime = {last} (step {t} + {h})"
                ));
            }
            live.snap.state = State::StepDiscarded;
            live.snap.time = last;
            self.stats.discards += 1;
        } else {
            if terminate != 0 || !super::super::is_close(last, t + h) {
                return Err(format!(
                    "{F} returned {} with terminateSimulation = {terminate}, lastSuccessfulTime = {last} (step {t} + {h})",
                    status.name()
                ));
            }
            live.snap.time = last;
        }
        Ok(F)
    }

    /// A Model Exchange function on a Co-Simulation instance: refused in every state.
    fn model_exchange_on_co_simulation(&mut self) -> Result<&'static str, String> {
        let target = self.pick_target();
        let c = self.instance(target);
        let b = &self.fmu.binding;
        let mut values = [0.0f64; 64];
        let (mut flag_a, mut flag_b) = (0u8, 0u8);
        let k = self.rng.below(6);
        let (function, call): (&'static str, Call) = [
            ("fmi3EnterContinuousTimeMode", Call::EnterContinuousTimeMode),
            ("fmi3CompletedIntegratorStep", Call::CompletedIntegratorStep),
            ("fmi3SetTime", Call::SetTime),
            ("fmi3SetContinuousStates", Call::SetContinuousStates),
            ("fmi3GetContinuousStateDerivatives", Call::GetOdeVector),
            ("fmi3GetEventIndicators", Call::GetOdeVector),
        ][k];
        self.describe(format!("{function}({target:?})"));
        let p = self
            .by_target_or_state(call, target)
            .expect("refused on CS");
        let n = self.rng.below(8);
        // SAFETY: the instance as picked; 64 values and two flags behind the pointers.
        let raw = unsafe {
            match k {
                0 => b.fmi3EnterContinuousTimeMode(c),
                1 => b.fmi3CompletedIntegratorStep(
                    c,
                    false,
                    (&raw mut flag_a).cast(),
                    (&raw mut flag_b).cast(),
                ),
                2 => b.fmi3SetTime(c, 0.5),
                3 => b.fmi3SetContinuousStates(c, values.as_ptr(), n),
                4 => b.fmi3GetContinuousStateDerivatives(c, values.as_mut_ptr(), n),
                _ => b.fmi3GetEventIndicators(c, values.as_mut_ptr(), n),
            }
        } as c_int;
        self.check(function, target, raw, &p)?;
        Ok(function)
    }

    /// Functions of capabilities these FMUs declare they lack.
    fn unsupported_fmi3(&mut self) -> Result<&'static str, String> {
        let target = self.pick_target();
        let c = self.instance(target);
        let event_mode = self.rng.chance(0.5);
        let (function, reason) = if event_mode {
            ("fmi3EnterEventMode", "hasEventMode")
        } else {
            ("fmi3GetString", "no variables of this type")
        };
        self.describe(format!("{function}({target:?})"));
        let p = match self.by_target_or_state(Call::FmuState, target) {
            Some(p) => p,
            None => error(reason),
        };
        let vr = [1u32];
        let mut text: [*const std::ffi::c_char; 1] = [ptr::null()];
        // SAFETY: the instance as picked; one reference and one string slot.
        let raw = unsafe {
            if event_mode {
                self.fmu.binding.fmi3EnterEventMode(c)
            } else {
                self.fmu
                    .binding
                    .fmi3GetString(c, vr.as_ptr(), 1, text.as_mut_ptr(), 1)
            }
        } as c_int;
        self.check(function, target, raw, &p)?;
        Ok(function)
    }
}

/// What an instantiation returned, for a message.
fn returned(instance: *mut c_void) -> &'static str {
    if instance.is_null() {
        "NULL"
    } else {
        "an instance"
    }
}
