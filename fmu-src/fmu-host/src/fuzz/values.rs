//! The calls on values: fmi2Get/Set of Reals, Integers, Booleans and Strings, and the
//! derivative functions (`fmi2GetDirectionalDerivative` only where the modelDescription
//! provides it, the plant; the input and output derivatives by no FMU).

use std::ffi::c_int;
use std::ptr;

use super::Fuzzer;
use super::arguments::*;
use super::model::*;
use crate::ffi::*;
use crate::model_description::{BaseType, Causality};

impl Fuzzer<'_> {
    /// The instance, its component and the value references (and whether all are of type
    /// `t`) of a call on values of type `t`.
    fn value_call(&mut self, t: BaseType) -> (Target, Component, Vec<u32>, bool) {
        let target = self.pick_target();
        let c = self.component(target);
        let (vrs, typed) = self.vrs(t);
        (target, c, vrs, typed)
    }

    /// Describes fmi2GetString or fmi2SetString (`function`) and predicts it: refused for a
    /// NULL value array or in the state, else for any value reference (these FMUs have no
    /// String variables).
    fn string_call(
        &mut self,
        function: Function,
        target: Target,
        vrs: &[u32],
        null_value: bool,
    ) -> Prediction {
        self.describe(format!(
            "{}({target:?}, vr={vrs:?}, null_value={null_value})",
            function.name()
        ));
        if let Some(p) = self.null_or_state(function, target, null_value) {
            p
        } else if vrs.is_empty() {
            ok()
        } else {
            error("no String variables")
        }
    }

    /// Whether to pass a NULL value-reference array and a NULL value array: now and then,
    /// where there are `n` > 0 values.
    fn null_arrays(&mut self, n: usize) -> (bool, bool) {
        let null_vr = n > 0 && self.odd(0.03);
        let null_value = n > 0 && self.odd(0.03);
        (null_vr, null_value)
    }

    /// Calls fmi2Get/Set{Real,Integer,Boolean} (`function`) with the value references `vrs`
    /// and `reals` or `ints` (of `vrs.len()` elements each, or empty for the other type) as
    /// the value array, passing NULL for either array where asked.
    #[allow(clippy::too_many_arguments)]
    fn call_values(
        &self,
        function: Function,
        c: Component,
        vrs: &[ValueReference],
        null_vr: bool,
        null_value: bool,
        reals: &mut [f64],
        ints: &mut [c_int],
    ) -> RawStatus {
        let f = &self.target.library.f;
        let n = vrs.len();
        let vr_ptr = if null_vr { ptr::null() } else { vrs.as_ptr() };
        let real = or_null_mut(null_value, reals.as_mut_ptr());
        let int = or_null_mut(null_value, ints.as_mut_ptr());
        // SAFETY: `c` as for every call; `vr_ptr` is NULL or `n` value references; the value
        // array is NULL or `n` elements of the function's type, writable for the getters.
        unsafe {
            match function {
                Function::GetReal => (f.get_real)(c, vr_ptr, n, real),
                Function::GetInteger => (f.get_integer)(c, vr_ptr, n, int),
                Function::GetBoolean => (f.get_boolean)(c, vr_ptr, n, int),
                Function::SetReal => (f.set_real)(c, vr_ptr, n, real),
                Function::SetInteger => (f.set_integer)(c, vr_ptr, n, int),
                Function::SetBoolean => (f.set_boolean)(c, vr_ptr, n, int),
                _ => unreachable!("{function:?} gets or sets no values"),
            }
        }
    }

    pub(super) fn get_values(&mut self, function: Function) -> Result<(), String> {
        let t = function.value_type();
        let (target, c, vrs, typed) = self.value_call(t);
        let n = vrs.len();
        let (null_vr, null_value) = self.null_arrays(n);
        self.describe(format!(
            "{}({target:?}, vr={vrs:?}{}{})",
            function.name(),
            if null_vr { ", vr=NULL" } else { "" },
            if null_value { ", value=NULL" } else { "" }
        ));
        let p = if let Some(p) = self.null_or_state(function, target, null_vr || null_value) {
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
        let mut reals = vec![f64::from_bits(0x7FF8_DEAD_0000_0001); n];
        let mut ints: Vec<c_int> = vec![0x5A5A_5A5A; n];
        let raw = self.call_values(
            function, c, &vrs, null_vr, null_value, &mut reals, &mut ints,
        );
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

    pub(super) fn get_string(&mut self) -> Result<(), String> {
        let (target, c, vrs, _) = self.value_call(BaseType::String);
        let n = vrs.len();
        let null_value = n > 0 && self.odd(0.05);
        let p = self.string_call(Function::GetString, target, &vrs, null_value);
        let mut out: Vec<FmiString> = vec![ptr::null(); n];
        let value = or_null_mut(null_value, out.as_mut_ptr());
        // SAFETY: `c` as for every call; `n` value references and NULL or `n` writable slots.
        let raw = unsafe { (self.target.library.f.get_string)(c, vrs.as_ptr(), n, value) };
        self.check(Function::GetString, target, raw, &p)?;
        Ok(())
    }

    pub(super) fn set_values(&mut self, function: Function) -> Result<(), String> {
        let t = function.value_type();
        let (target, c, vrs, _) = self.value_call(t);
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
        let (null_vr, null_value) = self.null_arrays(n);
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
        let p = if let Some(p) = self.null_or_state(function, target, null_vr || null_value) {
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
        let raw = self.call_values(
            function, c, &vrs, null_vr, null_value, &mut reals, &mut ints,
        );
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

    pub(super) fn set_string(&mut self) -> Result<(), String> {
        let (target, c, vrs, _) = self.value_call(BaseType::String);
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
        let p = self.string_call(Function::SetString, target, &vrs, null_value);
        let value = or_null(null_value, strings.as_ptr());
        // SAFETY: `c` as for every call; `n` value references and NULL or `n` string pointers
        // (each NULL or a static string).
        let raw = unsafe { (self.target.library.f.set_string)(c, vrs.as_ptr(), n, value) };
        self.check(Function::SetString, target, raw, &p)?;
        Ok(())
    }

    pub(super) fn derivatives(&mut self, function: Function) -> Result<(), String> {
        let (target, c, vrs, _) = self.value_call(BaseType::Real);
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
}
