//! fmi3GetFMUState, fmi3SetFMUState, fmi3FreeFMUState and the serialization functions
//! (FMI 3.0, 2.3.4), over the bodies both front ends share.

use super::ffi::{FmuState, InstanceHandle as C, Status as CStatus};
use super::{Fmu, WORDS};
use crate::core::calls;
use crate::core::model::Model;

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn get_fmu_state<M: Model>(fmu: &Fmu<M>, c: C, state: *mut FmuState) -> CStatus {
    let front_end = (&WORDS, &fmu.identity);
    // SAFETY: forwarded contract.
    unsafe { calls::get_fmu_state::<M>(front_end, c, "fmi3GetFMUState", state) as CStatus }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn set_fmu_state<M: Model>(fmu: &Fmu<M>, c: C, state: FmuState) -> CStatus {
    let front_end = (&WORDS, &fmu.identity);
    // SAFETY: forwarded contract.
    unsafe { calls::set_fmu_state::<M>(front_end, c, "fmi3SetFMUState", state) as CStatus }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn free_fmu_state<M: Model>(fmu: &Fmu<M>, c: C, state: *mut FmuState) -> CStatus {
    let front_end = (&WORDS, &fmu.identity);
    // SAFETY: forwarded contract.
    unsafe { calls::free_fmu_state::<M>(front_end, c, "fmi3FreeFMUState", state) as CStatus }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    state: FmuState,
    size: *mut usize,
) -> CStatus {
    let front_end = (&WORDS, &fmu.identity);
    let function = "fmi3SerializedFMUStateSize";
    // SAFETY: forwarded contract.
    unsafe { calls::serialized_fmu_state_size::<M>(front_end, c, function, state, size) as CStatus }
}

/// # Safety
/// Arguments as an importer passes them: `size` writable bytes behind `bytes`.
pub unsafe fn serialize_fmu_state<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    state: FmuState,
    bytes: *mut u8,
    size: usize,
) -> CStatus {
    let front_end = (&WORDS, &fmu.identity);
    let function = "fmi3SerializeFMUState";
    // SAFETY: forwarded contract.
    unsafe {
        calls::serialize_fmu_state::<M>(front_end, c, function, state, (bytes, size)) as CStatus
    }
}

/// # Safety
/// Arguments as an importer passes them: `size` bytes behind `bytes`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    fmu: &Fmu<M>,
    c: C,
    bytes: *const u8,
    size: usize,
    state: *mut FmuState,
) -> CStatus {
    let front_end = (&WORDS, &fmu.identity);
    let function = "fmi3DeserializeFMUState";
    // SAFETY: forwarded contract.
    unsafe {
        calls::deserialize_fmu_state::<M>(front_end, c, function, (bytes, size), state) as CStatus
    }
}
