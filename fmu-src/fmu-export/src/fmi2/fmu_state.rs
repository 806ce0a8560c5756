//! fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate and the serialization functions
//! (FMI 2.0, 2.1.8), over the bodies both front ends share.

use super::ffi::{Byte, Component, FmuStateHandle, Status};
use super::{Fmu, WORDS};
use crate::core::calls;
use crate::core::model::Model;

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn get_fmu_state<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    state: *mut FmuStateHandle,
) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    // SAFETY: forwarded contract.
    unsafe { calls::get_fmu_state::<M>(front_end, c, "fmi2GetFMUstate", state) }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn set_fmu_state<M: Model>(fmu: &Fmu<M>, c: Component, state: FmuStateHandle) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    // SAFETY: forwarded contract.
    unsafe { calls::set_fmu_state::<M>(front_end, c, "fmi2SetFMUstate", state) }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn free_fmu_state<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    state: *mut FmuStateHandle,
) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    // SAFETY: forwarded contract.
    unsafe { calls::free_fmu_state::<M>(front_end, c, "fmi2FreeFMUstate", state) }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    state: FmuStateHandle,
    size: *mut usize,
) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    let function = "fmi2SerializedFMUstateSize";
    // SAFETY: forwarded contract.
    unsafe { calls::serialized_fmu_state_size::<M>(front_end, c, function, state, size) }
}

/// # Safety
/// Arguments as an importer passes them: `size` writable bytes behind `bytes`.
pub unsafe fn serialize_fmu_state<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    state: FmuStateHandle,
    bytes: *mut Byte,
    size: usize,
) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    let buffer = (bytes.cast::<u8>(), size);
    // SAFETY: forwarded contract.
    unsafe { calls::serialize_fmu_state::<M>(front_end, c, "fmi2SerializeFMUstate", state, buffer) }
}

/// # Safety
/// Arguments as an importer passes them: `size` bytes behind `bytes`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    bytes: *const Byte,
    size: usize,
    state: *mut FmuStateHandle,
) -> Status {
    let front_end = (&WORDS, &fmu.identity);
    let serialized = (bytes.cast::<u8>(), size);
    let function = "fmi2DeSerializeFMUstate";
    // SAFETY: forwarded contract.
    unsafe { calls::deserialize_fmu_state::<M>(front_end, c, function, serialized, state) }
}
