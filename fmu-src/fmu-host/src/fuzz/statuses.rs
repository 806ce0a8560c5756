//! The status queries: fmi2GetStatus and its typed siblings.

use std::ffi::c_int;

use super::Fuzzer;
use super::arguments::*;
use super::model::*;
use crate::ffi::*;

impl Fuzzer<'_> {
    pub(super) fn status(&mut self, function: Function) -> Result<(), String> {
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
        let p = if let Some(p) = self.null_or_state(function, target, null_value) {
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
                GetStatus => (f.get_status)(c, kind, or_null_mut(null_value, &raw mut int)),
                GetRealStatus => {
                    (f.get_real_status)(c, kind, or_null_mut(null_value, &raw mut real))
                }
                GetIntegerStatus => {
                    (f.get_integer_status)(c, kind, or_null_mut(null_value, &raw mut int))
                }
                GetBooleanStatus => {
                    (f.get_boolean_status)(c, kind, or_null_mut(null_value, &raw mut int))
                }
                _ => (f.get_string_status)(c, kind, or_null_mut(null_value, &raw mut text)),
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
