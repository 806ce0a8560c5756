//! fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate and the serialization functions, for
//! either front end (`export_fmi2!` passes `FrontEnd::Fmi2`, the FMI 3.0 functions `Fmi3`).

use std::ffi::c_char;

use super::{
    FrontEnd, StaticFmu, answered, null_argument, refuse, slice, slice_mut, with_instance_of,
};
use crate::ffi::{Component, FmuStateHandle, Status};
use crate::model::Model;
use crate::state::Snapshot;

front_end_functions! {
    get_fmu_state_of("fmi2GetFMUstate", state: *mut FmuStateHandle) => |instance| {
        if state.is_null() {
            let message = "FMUstate is NULL; pass a pointer to an fmi2FMUstate (NULL for a new one)";
            return refuse(instance, "fmi2GetFMUstate", message);
        }
        answered(
            instance.get_fmu_state(*state as *const Snapshot<M>),
            |handle| *state = handle as FmuStateHandle,
        )
    };

    // The handle is only compared, never dereferenced.
    set_fmu_state_of("fmi2SetFMUstate", state: FmuStateHandle) => |instance| {
        instance.set_fmu_state(state as *const Snapshot<M>)
    };

    free_fmu_state_of("fmi2FreeFMUstate", state: *mut FmuStateHandle) => |instance| {
        if state.is_null() {
            return Status::Ok;
        }
        let status = instance.free_fmu_state(*state as *const Snapshot<M>);
        if status == Status::Ok {
            *state = std::ptr::null_mut();
        }
        status
    };

    serialized_fmu_state_size_of("fmi2SerializedFMUstateSize", state: FmuStateHandle, size: *mut usize) => |instance| {
        if size.is_null() {
            return refuse(instance, "fmi2SerializedFMUstateSize", "size is NULL");
        }
        answered(
            instance.serialized_fmu_state_size(state as *const Snapshot<M>),
            |n| *size = n,
        )
    };

    /// `size` writable bytes behind `bytes`.
    serialize_fmu_state_of("fmi2SerializeFMUstate", state: FmuStateHandle, bytes: *mut c_char, size: usize) => |instance| {
        let Ok(buffer) = slice_mut(bytes.cast::<u8>(), size) else {
            return null_argument(instance, "fmi2SerializeFMUstate", "serializedState", size);
        };
        answered(
            instance.serialize_fmu_state(state as *const Snapshot<M>, size),
            |encoded| buffer[..encoded.len()].copy_from_slice(&encoded),
        )
    };

    /// `size` readable bytes behind `bytes`.
    deserialize_fmu_state_of("fmi2DeSerializeFMUstate", bytes: *const c_char, size: usize, state: *mut FmuStateHandle) => |instance| {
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
    };
}
