//! The calls of the life cycle: platform queries, logging, instantiation and freeing, the
//! experiment, initialization, termination and reset, and the step.

use std::ffi::{CString, c_int};
use std::ptr;

use super::Fuzzer;
use super::model::*;
use super::oracle::check_instantiation_lines;
use crate::ffi::*;
use crate::log::{CATEGORIES, LogSink};

impl Fuzzer<'_> {
    pub(super) fn platform(&mut self, function: Function) -> Result<(), String> {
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

    pub(super) fn set_debug_logging(&mut self) -> Result<(), String> {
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

    pub(super) fn instantiate(&mut self) -> Result<(), String> {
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
        // tests/misuse_matrix and tests/test_model_exchange.py).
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
        }
        check_instantiation_lines("fmi2Instantiate", c.is_null(), captured, &lines)?;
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

    pub(super) fn free_instance(&mut self) -> Result<(), String> {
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

    pub(super) fn trim_stale(&mut self) {
        if self.stale.len() > 64 {
            self.stale.drain(..32);
        }
    }

    pub(super) fn setup_experiment(&mut self) -> Result<(), String> {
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

    pub(super) fn simple(&mut self, function: Function) -> Result<(), String> {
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

    pub(super) fn do_step(&mut self) -> Result<(), String> {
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
}
