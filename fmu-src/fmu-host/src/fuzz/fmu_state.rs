//! The calls on FMU states: get, set and free, the serialized size, serializing, and
//! deserializing own, foreign, corrupted and forged bytes.

use std::ptr;

use super::Fuzzer;
use super::arguments::*;
use super::model::*;
use crate::ffi::*;
use crate::state_bytes;

impl Fuzzer<'_> {
    pub(super) fn get_fmu_state(&mut self) -> Result<(), String> {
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
            shown_state_pointer(null_pointer, existing)
        ));
        let index = self.handle_index(target, existing);
        let p = if let Some(p) = self.null_or_state(Function::GetFmuState, target, null_pointer) {
            p
        } else {
            null_or_own_handle(existing, index)
        };
        let get_fmu_state = self.target.library.f.get_fmu_state;
        let (raw, state) = call_on_handle(get_fmu_state, c, null_pointer, existing);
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
        self.keep_handle(Function::GetFmuState, i, index, existing, state, snap)
    }

    /// Records the handle that `function` returned with fmi2OK for live instance `i` (into
    /// its handle `index` if it was given one, as `existing`) and the model's `snap` of it.
    fn keep_handle(
        &mut self,
        function: Function,
        i: usize,
        index: Option<usize>,
        existing: FmuState,
        state: FmuState,
        snap: Snap,
    ) -> Result<(), String> {
        let name = function.name();
        match index {
            Some(k) => {
                if state != existing {
                    return Err(format!("{name} into an existing handle returned another"));
                }
                self.lives[i].handles[k].1 = snap;
            }
            None => {
                if state.is_null() {
                    return Err(format!("{name} returned fmi2OK and a NULL state"));
                }
                if self.lives[i].handles.iter().any(|h| h.0 == state as usize) {
                    return Err(format!(
                        "{name} returned handle {state:p}, which is already in use"
                    ));
                }
                self.stale.retain(|&s| s != state as usize);
                self.lives[i].handles.push((state as usize, snap));
            }
        }
        Ok(())
    }

    pub(super) fn set_fmu_state(&mut self) -> Result<(), String> {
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
        } else if let Some(p) = refused_handle(handle, index) {
            p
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

    pub(super) fn free_fmu_state(&mut self) -> Result<(), String> {
        let target = self.pick_target();
        let c = self.component(target);
        let null_pointer = self.odd(0.03);
        let handle = self.handle_for(target);
        self.describe(format!(
            "fmi2FreeFMUstate({target:?}, {})",
            shown_state_pointer(null_pointer, handle)
        ));
        let index = self.handle_index(target, handle);
        let p = if matches!(target, Target::Null | Target::Foreign | Target::Fake(_)) {
            Self::not_mine(target, Function::FreeFmuState)
        } else if null_pointer {
            ok()
        } else if let Some(p) = self.by_state(Function::FreeFmuState, target) {
            p
        } else {
            null_or_own_handle(handle, index)
        };
        let free_fmu_state = self.target.library.f.free_fmu_state;
        let (raw, state) = call_on_handle(free_fmu_state, c, null_pointer, handle);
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

    pub(super) fn serialize(&mut self, function: Function) -> Result<(), String> {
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
        let p = if let Some(p) =
            self.null_or_state(Function::SerializedFmuStateSize, target, null_size)
        {
            p
        } else if let Some(p) = refused_handle(handle, index) {
            p
        } else {
            ok()
        };
        let mut size = usize::MAX;
        let size_pointer: *mut usize = or_null_mut(null_size, &raw mut size);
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
        let p =
            if let Some(p) = self.null_or_state(Function::SerializeFmuState, target, null_buffer) {
                p
            } else if let Some(p) = refused_handle(handle, index) {
                p
            } else if capacity < known {
                error("the buffer holds")
            } else {
                ok()
            };
        let mut buffer = vec![0xA5u8; capacity];
        let pointer: *mut Byte = or_null_mut(null_buffer, buffer.as_mut_ptr().cast());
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
    pub(super) fn bytes_to_deserialize(&mut self) -> (Vec<u8>, Decode, String) {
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

    pub(super) fn deserialize(&mut self) -> Result<(), String> {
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
            shown_state_pointer(null_pointer, existing)
        ));
        let p = if let Some(p) = self.null_or_state(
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
        let pointer: *mut FmuState = or_null_mut(null_pointer, &raw mut state);
        let data: *const Byte = or_null(null_bytes, bytes.as_ptr().cast());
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
        self.keep_handle(
            Function::DeSerializeFmuState,
            i,
            index,
            existing,
            state,
            snap,
        )
    }
}

/// The prediction for a handle passed in `*FMUstate` (`index` if it is one of the
/// instance's): NULL asks for a new state, one's own is reused, any other is refused.
fn null_or_own_handle(handle: FmuState, index: Option<usize>) -> Prediction {
    if handle.is_null() || index.is_some() {
        ok()
    } else {
        error("was not made by this instance")
    }
}

/// Calls fmi2GetFMUstate or fmi2FreeFMUstate (`function`) with a NULL `FMUstate*` or one to
/// a copy of `handle`: the raw status and the handle as the call left it.
fn call_on_handle(
    function: unsafe extern "C" fn(Component, *mut FmuState) -> RawStatus,
    c: Component,
    null_pointer: bool,
    handle: FmuState,
) -> (RawStatus, FmuState) {
    let mut state = handle;
    let pointer: *mut FmuState = or_null_mut(null_pointer, &raw mut state);
    // SAFETY: `c` as for every call; `pointer` is NULL or a local handle, which fmi2FreeFMUstate
    // only compares and fmi2GetFMUstate may replace.
    let raw = unsafe { function(c, pointer) };
    (raw, state)
}

/// The prediction for a handle that is NULL or not one of the instance's (`index`), if so.
fn refused_handle(handle: FmuState, index: Option<usize>) -> Option<Prediction> {
    if handle.is_null() {
        Some(error("the FMU state is NULL"))
    } else if index.is_none() {
        Some(error("was not made by this instance"))
    } else {
        None
    }
}
