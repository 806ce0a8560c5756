//! The oracle: after every call, the returned status and the log lines are checked against
//! the model's prediction.

use std::ffi::c_int;

use super::Fuzzer;
use super::model::*;
use crate::ffi::*;
use crate::log::{LogLine, LogSink};

/// No instance of `others` (those not called) may have logged during a call on `target`.
pub(super) fn no_lines_elsewhere<'s>(
    target: impl std::fmt::Debug,
    others: impl IntoIterator<Item = (&'s str, &'s LogSink)>,
) -> Result<(), String> {
    for (name, sink) in others {
        if !sink.is_empty() {
            return Err(format!(
                "{name} logged during a call on {target:?}: {:?}",
                sink.take()
            ));
        }
    }
    Ok(())
}

/// An instantiation's lines agree with its result: NULL exactly when an error line says why,
/// and no line at all when no log callback was passed (`captured` false).
pub(super) fn check_instantiation_lines(
    function: &str,
    refused: bool,
    captured: bool,
    lines: &[LogLine],
) -> Result<(), String> {
    let errors = lines
        .iter()
        .filter(|l| l.status == Status::Error as c_int)
        .count();
    if !captured && !lines.is_empty() {
        Err(format!(
            "lines arrived through a log callback that was not passed: {lines:?}"
        ))
    } else if refused && captured && errors == 0 {
        Err(format!(
            "{function} returned NULL without an error line: {lines:?}"
        ))
    } else if !refused && errors > 0 {
        Err(format!("{function} succeeded but logged {lines:?}"))
    } else {
        Ok(())
    }
}

const PANIC_TEXT: &str = "a Rust panic, caught at the FMI boundary";

impl Fuzzer<'_> {
    /// Checks a returned status and the log lines of the call against the prediction.
    pub(super) fn check(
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
        status_lines(function.name(), status, &lines, &p.reasons, &categories)?;
        Ok(status)
    }

    pub(super) fn check_lines(
        &self,
        function: Function,
        lines: &[LogLine],
        name: &str,
        categories: &[bool; 6],
    ) -> Result<(), String> {
        for line in lines {
            line_checks(line, categories)?;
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
    pub(super) fn check_lines_elsewhere(&self, target: Target) -> Result<(), String> {
        let lives = self.lives.iter().enumerate().filter_map(|(i, live)| {
            Some((live.name.as_str(), live.sink.as_deref()?)).filter(|_| Target::Live(i) != target)
        });
        let foreign =
            (target != Target::Foreign).then_some(("the foreign instance", &*self.foreign_sink));
        no_lines_elsewhere(target, lives.chain(foreign))
    }

    pub(super) fn count_phase(&mut self, function: Function, target: Target) {
        if let Some(phase) = self.phase_of(target) {
            self.stats.per_phase[phase as usize] += 1;
            self.stats.per_function_phase[function as usize][phase as usize] += 1;
        }
    }

    /// The prediction when the target is no instance of this FMU, or (for a live target) a
    /// NULL argument (`null`) or the state refuses the call, either reason being acceptable.
    pub(super) fn null_or_state(
        &mut self,
        function: Function,
        target: Target,
        null: bool,
    ) -> Option<Prediction> {
        if self.phase_of(target).is_none() {
            return Some(Self::not_mine(target, function));
        }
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
    pub(super) fn by_state(&mut self, function: Function, target: Target) -> Option<Prediction> {
        match self.phase_of(target) {
            None => Some(Self::not_mine(target, function)),
            Some(phase) if !allowed(function, phase) => {
                self.stats.mask_refusals += 1;
                Some(refused_by_state(phase))
            }
            Some(_) => None,
        }
    }
}

/// The lines a returned status needs: for an error an error line (with one of `reasons`, if
/// any), for a warning or discard a line of its category unless that is off, and no line of
/// a worse status. For the FMI 2.0 CS oracle and that of the other interfaces.
pub(super) fn status_lines(
    function: &str,
    status: Status,
    lines: &[LogLine],
    reasons: &[String],
    categories: &[bool; 6],
) -> Result<(), String> {
    let count = |s: Status| lines.iter().filter(|l| l.status == s as c_int).count();
    match status {
        Status::Error => {
            if count(Status::Error) == 0 {
                return Err(format!(
                    "{function} returned an error without an error log line (lines: {lines:?})"
                ));
            }
            if !reasons.is_empty()
                && !lines.iter().any(|l| {
                    l.status == Status::Error as c_int
                        && reasons.iter().any(|r| l.text().contains(r.as_str()))
                })
            {
                return Err(format!(
                    "{function} returned an error, but no error line gives a reason of {reasons:?}: {lines:?}"
                ));
            }
        }
        Status::Discard | Status::Warning => {
            let category = if status == Status::Discard {
                "logStatusDiscard"
            } else {
                "logStatusWarning"
            };
            if category_enabled(categories, category) && count(status) == 0 {
                return Err(format!(
                    "{function} returned {} without a {category} line: {lines:?}",
                    status.name()
                ));
            }
        }
        _ => {}
    }
    if lines.iter().any(|l| l.status > status as c_int) {
        return Err(format!(
            "{function} returned {} but logged a worse status: {lines:?}",
            status.name()
        ));
    }
    Ok(())
}

/// What every log line must be, whatever the interface: no caught panic, a category that is
/// on, and the category of its status.
pub(super) fn line_checks(line: &LogLine, categories: &[bool; 6]) -> Result<(), String> {
    if line.text().contains(PANIC_TEXT) {
        return Err(format!("a panic was caught inside the FMU: {line}"));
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
    Ok(())
}
