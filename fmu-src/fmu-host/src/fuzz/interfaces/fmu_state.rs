//! The FMU-state calls of the fuzzer, for both FMI versions: get, set, free, the serialized
//! size, serialize and deserialize, with their predictions.

use std::ffi::{c_int, c_void};

use super::*;
use crate::fmi3::sys;
use crate::library::Functions;
use crate::state_bytes;
use fmi_sys::fmi3::Fmi3Binding;

impl Fuzzer<'_> {
    /// The raw status of a call in the fuzzed interface's FMI version: `fmi3` through the
    /// FMI 3.0 binding, else `fmi2` through the FMI 2.0 functions.
    pub(super) fn call_either(
        &self,
        fmi3: impl FnOnce(&Fmi3Binding) -> sys::fmi3Status,
        fmi2: impl FnOnce(&Functions) -> c_int,
    ) -> c_int {
        if self.interface.is_fmi3() {
            fmi3(&self.fmu.binding) as c_int
        } else {
            fmi2(&self.fmu.fmi2.library.f)
        }
    }

    /// FMU-state call `k` of: get, set, free, serialized size, serialize, deserialize.
    pub(super) fn fmu_state_call(&mut self, k: usize) -> Result<&'static str, String> {
        match k {
            0 => self.get_fmu_state(),
            1 => self.set_fmu_state(),
            2 => self.free_fmu_state(),
            3 => self.serialized_size(),
            4 => self.serialize(),
            _ => self.deserialize(),
        }
    }

    /// The prediction of an FMU-state call: refused by target or state; else the error
    /// `null` names (a NULL argument); else OK where the handle or bytes are `acceptable`.
    pub(super) fn predict_fmu_state(
        &mut self,
        target: Target,
        null: Option<&'static str>,
        acceptable: bool,
    ) -> Prediction {
        self.by_target_or_state(Call::FmuState, target)
            .unwrap_or_else(|| match null {
                Some(reason) => error(reason),
                None if acceptable => ok(),
                None => error_any(Vec::new()),
            })
    }

    pub(super) fn get_fmu_state(&mut self) -> Result<&'static str, String> {
        let function = self.named("fmi2GetFMUstate", "fmi3GetFMUState");
        let target = self.pick_target();
        let crowded = matches!(target, Target::Live(i) if self.lives[i].handles.len() >= 12);
        let (existing, kind) = if crowded || self.rng.chance(0.3) {
            self.pick_handle(target)
        } else {
            (0, "NULL")
        };
        let null_pointer = self.odd(0.03);
        self.describe(format!(
            "{function}({target:?}, existing {kind} {existing:#x}{})",
            noted(null_pointer, ", state pointer NULL")
        ));
        let p = self.predict_fmu_state(
            target,
            null_pointer.then_some("is NULL"),
            kind == "own" || kind == "NULL",
        );
        let mut handle = existing as *mut c_void;
        let c = self.instance(target);
        let pointer = nulled(null_pointer, &raw mut handle);
        // SAFETY: the instance as picked; a pointer to a local handle or NULL.
        let raw = self.call_either(
            |b| unsafe { b.fmi3GetFMUState(c, pointer) },
            |f| unsafe { (f.get_fmu_state)(c, pointer) },
        );
        if self.check(function, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            if handle.is_null() || (kind == "own" && handle as usize != existing) {
                return Err(format!(
                    "{function} returned OK with handle {handle:?} (existing {existing:#x})"
                ));
            }
            let snap = live.snap.clone();
            live.handles.retain(|h| h.0 != handle as usize);
            live.handles.push((handle as usize, snap));
        }
        Ok(function)
    }

    /// The target and handle of an FMU-state call and whether its pointer argument is NULL
    /// (drawn with `null_chance` when that is not 0), described as
    /// `function(target, kind handle[label])`.
    pub(super) fn handle_arguments(
        &mut self,
        function: &str,
        null_chance: f64,
        label: &str,
    ) -> (Target, usize, &'static str, bool) {
        let target = self.pick_target();
        let (handle, kind) = self.pick_handle(target);
        let null = null_chance > 0.0 && self.odd(null_chance);
        self.describe(format!(
            "{function}({target:?}, {kind} {handle:#x}{})",
            noted(null, label)
        ));
        (target, handle, kind, null)
    }

    pub(super) fn set_fmu_state(&mut self) -> Result<&'static str, String> {
        let function = self.named("fmi2SetFMUstate", "fmi3SetFMUState");
        let (target, handle, kind, _) = self.handle_arguments(function, 0.0, "");
        let p = self.predict_fmu_state(target, None, kind == "own");
        let c = self.instance(target);
        // SAFETY: the instance as picked; the handle is only looked up by the FMU.
        let raw = self.call_either(
            |b| unsafe { b.fmi3SetFMUState(c, handle as *mut c_void) },
            |f| unsafe { (f.set_fmu_state)(c, handle as *mut c_void) },
        );
        if self.check(function, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            let snap = live.snap_of(handle);
            live.snap = snap;
            live.x = None;
            self.stats.states_restored += 1;
        }
        Ok(function)
    }

    pub(super) fn free_fmu_state(&mut self) -> Result<&'static str, String> {
        let function = self.named("fmi2FreeFMUstate", "fmi3FreeFMUState");
        let (target, handle, kind, null_pointer) =
            self.handle_arguments(function, 0.03, ", pointer NULL");
        let p = self.predict_fmu_state(
            target,
            None,
            null_pointer || kind == "own" || kind == "NULL",
        );
        let mut value = handle as *mut c_void;
        let pointer = nulled(null_pointer, &raw mut value);
        let c = self.instance(target);
        // SAFETY: the instance as picked; a pointer to a local handle or NULL.
        let raw = self.call_either(
            |b| unsafe { b.fmi3FreeFMUState(c, pointer) },
            |f| unsafe { (f.free_fmu_state)(c, pointer) },
        );
        if self.check(function, target, raw, &p)? == Status::Ok
            && !null_pointer
            && kind == "own"
            && let Some(live) = self.live(target)
        {
            if !value.is_null() {
                return Err(format!("{function} returned OK but left the handle set"));
            }
            live.handles.retain(|h| h.0 != handle);
            self.stale.push(handle);
        }
        Ok(function)
    }

    pub(super) fn serialized_size(&mut self) -> Result<&'static str, String> {
        let function = self.named("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize");
        let (target, handle, kind, null_size) =
            self.handle_arguments(function, 0.05, ", size NULL");
        let p = self.predict_fmu_state(target, null_size.then_some("size is NULL"), kind == "own");
        let mut size = usize::MAX;
        let pointer = nulled(null_size, &raw mut size);
        let raw = self.serialized_size_raw(self.instance(target), handle, pointer);
        if self.check(function, target, raw, &p)? == Status::Ok && (size == 0 || size > 1 << 20) {
            return Err(format!("{function} returned OK with size {size}"));
        }
        Ok(function)
    }

    pub(super) fn serialize(&mut self) -> Result<&'static str, String> {
        let function = self.named("fmi2SerializeFMUstate", "fmi3SerializeFMUState");
        let target = self.pick_target();
        let (handle, kind) = self.pick_handle(target);
        let needed = self.needed_size(target, handle, kind);
        let size = match self.choose(&[85, 10, 5]) {
            0 => needed,
            1 => needed.saturating_sub(1 + self.rng.below(8)),
            _ => 0,
        };
        let null_buffer = size > 0 && self.odd(0.03);
        self.describe(format!(
            "{function}({target:?}, {kind} {handle:#x}, size {size} of {needed}{})",
            noted(null_buffer, ", buffer NULL")
        ));
        let p = self.predict_fmu_state(
            target,
            null_buffer.then_some("is NULL"),
            kind == "own" && size == needed,
        );
        let mut bytes = vec![0u8; size];
        let pointer = nulled(null_buffer, bytes.as_mut_ptr());
        let c = self.instance(target);
        // SAFETY: the instance as picked; `size` writable bytes or NULL.
        let raw = self.call_either(
            |b| unsafe { b.fmi3SerializeFMUState(c, handle as *mut c_void, pointer, size) },
            |f| unsafe { (f.serialize_fmu_state)(c, handle as *mut c_void, pointer.cast(), size) },
        );
        if self.check(function, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            let snap = live.snap_of(handle);
            if !state_bytes::checksum_ok(&bytes) {
                return Err(format!("{function} wrote bytes without a valid checksum"));
            }
            let corrupt = if self.rng.chance(0.5) {
                let bit = self.rng.below(bytes.len() * 8);
                state_bytes::with_bit_flipped(&bytes, bit)
            } else {
                bytes[..self.rng.below(bytes.len())].to_vec()
            };
            if self.blobs.len() > 24 {
                self.blobs.drain(2..8);
            }
            self.blobs.push(Blob {
                bytes,
                snap: Some(snap),
            });
            self.blobs.push(Blob {
                bytes: corrupt,
                snap: None,
            });
        }
        Ok(function)
    }

    /// The serialized size of an own handle (asked quietly), else 64.
    pub(super) fn needed_size(&self, target: Target, handle: usize, kind: &str) -> usize {
        let (Target::Live(i), "own") = (target, kind) else {
            return 64;
        };
        let mut size = 0usize;
        if self.serialized_size_raw(self.lives[i].instance, handle, &mut size) == 0 {
            size
        } else {
            64
        }
    }

    /// fmi3SerializedFMUStateSize or fmi2SerializedFMUstateSize, as the interface calls it.
    pub(super) fn serialized_size_raw(
        &self,
        c: *mut c_void,
        handle: usize,
        size: *mut usize,
    ) -> c_int {
        // SAFETY: `c` as the fuzzer picked it; the handle is only looked up by the FMU;
        // `size` NULL or a pointer to the caller's local.
        self.call_either(
            |b| unsafe { b.fmi3SerializedFMUStateSize(c, handle as *mut c_void, size) },
            |f| unsafe { (f.serialized_fmu_state_size)(c, handle as *mut c_void, size) },
        )
    }

    pub(super) fn deserialize(&mut self) -> Result<&'static str, String> {
        let function = self.named("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState");
        let target = self.pick_target();
        let k = self.rng.below(self.blobs.len());
        let (existing, kind) = if self.rng.chance(0.3) {
            self.pick_handle(target)
        } else {
            (0, "NULL")
        };
        // NULL with 0 bytes is no NULL argument: an empty (truncated) state.
        let null_bytes = self.odd(0.03) && !self.blobs[k].bytes.is_empty();
        let null_pointer = self.odd(0.03);
        let accepted = self.blobs[k].snap.clone();
        self.describe(format!(
            "{function}({target:?}, blob {k} ({} bytes, {}), into {kind} {existing:#x}{}{})",
            self.blobs[k].bytes.len(),
            if accepted.is_some() {
                "own"
            } else {
                "to refuse"
            },
            noted(null_bytes, ", bytes NULL"),
            noted(null_pointer, ", state pointer NULL")
        ));
        let p = self.predict_fmu_state(
            target,
            (null_bytes || null_pointer).then_some("is NULL"),
            accepted.is_some() && (kind == "own" || kind == "NULL"),
        );
        let bytes = &self.blobs[k].bytes;
        let data = nulled_const(null_bytes, bytes.as_ptr());
        let mut handle = existing as *mut c_void;
        let pointer = nulled(null_pointer, &raw mut handle);
        let c = self.instance(target);
        // SAFETY: the instance as picked; `bytes.len()` readable bytes or NULL; a pointer to
        // a local handle or NULL.
        let raw = self.call_either(
            |b| unsafe { b.fmi3DeserializeFMUState(c, data, bytes.len(), pointer) },
            |f| unsafe { (f.de_serialize_fmu_state)(c, data.cast(), bytes.len(), pointer) },
        );
        if self.check(function, target, raw, &p)? == Status::Ok
            && let Some(live) = self.live(target)
        {
            if handle.is_null() {
                return Err(format!("{function} returned OK with a NULL handle"));
            }
            live.handles.retain(|h| h.0 != handle as usize);
            live.handles
                .push((handle as usize, accepted.expect("own bytes")));
            self.stats.deserialized += 1;
        }
        Ok(function)
    }
}
