//! fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate and the serialization functions, for
//! either front end (`export_fmu!` passes `FrontEnd::Fmi2`, the FMI 3.0 functions `Fmi3`).

use std::ffi::c_char;

use super::{
    FrontEnd, StaticFmu, answered, null_argument, refuse, slice, slice_mut, with_instance_of,
};
use crate::ffi::{Component, FmuStateHandle, Status};
use crate::model::Model;
use crate::state::Snapshot;

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn get_fmu_state_of<M: Model>(
    fmu: &StaticFmu<M>,
    front_end: FrontEnd,
    c: Component,
    state: *mut FmuStateHandle,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance_of(fmu, front_end, c, "fmi2GetFMUstate", |instance| {
            if state.is_null() {
                let message =
                    "FMUstate is NULL; pass a pointer to an fmi2FMUstate (NULL for a new one)";
                return refuse(instance, "fmi2GetFMUstate", message);
            }
            answered(
                instance.get_fmu_state(*state as *const Snapshot<M>),
                |handle| *state = handle as FmuStateHandle,
            )
        })
    }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn set_fmu_state_of<M: Model>(
    fmu: &StaticFmu<M>,
    front_end: FrontEnd,
    c: Component,
    state: FmuStateHandle,
) -> Status {
    // SAFETY: forwarded contract; the handle is only compared, never dereferenced.
    unsafe {
        with_instance_of(fmu, front_end, c, "fmi2SetFMUstate", |instance| {
            instance.set_fmu_state(state as *const Snapshot<M>)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn free_fmu_state_of<M: Model>(
    fmu: &StaticFmu<M>,
    front_end: FrontEnd,
    c: Component,
    state: *mut FmuStateHandle,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance_of(fmu, front_end, c, "fmi2FreeFMUstate", |instance| {
            if state.is_null() {
                return Status::Ok;
            }
            let status = instance.free_fmu_state(*state as *const Snapshot<M>);
            if status == Status::Ok {
                *state = std::ptr::null_mut();
            }
            status
        })
    }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn serialized_fmu_state_size_of<M: Model>(
    fmu: &StaticFmu<M>,
    front_end: FrontEnd,
    c: Component,
    state: FmuStateHandle,
    size: *mut usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance_of(
            fmu,
            front_end,
            c,
            "fmi2SerializedFMUstateSize",
            |instance| {
                if size.is_null() {
                    return refuse(instance, "fmi2SerializedFMUstateSize", "size is NULL");
                }
                answered(
                    instance.serialized_fmu_state_size(state as *const Snapshot<M>),
                    |n| *size = n,
                )
            },
        )
    }
}

/// # Safety
/// Arguments as an importer passes them: `size` writable bytes behind `bytes`.
pub unsafe fn serialize_fmu_state_of<M: Model>(
    fmu: &StaticFmu<M>,
    front_end: FrontEnd,
    c: Component,
    state: FmuStateHandle,
    bytes: *mut c_char,
    size: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance_of(fmu, front_end, c, "fmi2SerializeFMUstate", |instance| {
            let Ok(buffer) = slice_mut(bytes.cast::<u8>(), size) else {
                return null_argument(instance, "fmi2SerializeFMUstate", "serializedState", size);
            };
            answered(
                instance.serialize_fmu_state(state as *const Snapshot<M>, size),
                |encoded| buffer[..encoded.len()].copy_from_slice(&encoded),
            )
        })
    }
}

/// # Safety
/// Arguments as an importer passes them: `size` readable bytes behind `bytes`.
pub unsafe fn deserialize_fmu_state_of<M: Model>(
    fmu: &StaticFmu<M>,
    front_end: FrontEnd,
    c: Component,
    bytes: *const c_char,
    size: usize,
    state: *mut FmuStateHandle,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance_of(fmu, front_end, c, "fmi2DeSerializeFMUstate", |instance| {
            let Ok(bytes) = slice(bytes.cast::<u8>(), size) else {
                return null_argument(instance, "fmi2DeSerializeFMUstate", "serializedState", size);
            };
            if state.is_null() {
                let message = "FMUstate is NULL; pass a pointer to an fmi2FMUstate";
                return refuse(instance, "fmi2DeSerializeFMUstate", message);
            }
            answered(
                instance.deserialize_fmu_state(bytes, *state as *const Snapshot<M>),
                |handle| *state = handle as FmuStateHandle,
            )
        })
    }
}
