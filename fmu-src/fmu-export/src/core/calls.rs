//! The bodies of the functions whose C arguments are the same in FMI 2.0 and FMI 3.0 (FMU
//! states, the Model Exchange vectors, time and states): each front end's function calls
//! one of these with its own names, and converts the status.

use std::ffi::c_void;

use super::boundary::{Identity, answered, enter, slice, slice_mut};
use super::fmu_state::Snapshot;
use super::instance::OdeVector;
use super::machine::{self, Mask};
use super::model::Model;
use super::status::Status;
use super::words::Words;

/// A front end, as these functions need it: its words and its identity.
pub type FrontEnd<'a> = (&'a Words, &'a Identity);

/// Stores the instance's state into `*state`, a new one when it is NULL.
///
/// # Safety
/// `c` as an importer passes it, `state` NULL or writable.
pub unsafe fn get_fmu_state<M: Model>(
    front_end: FrontEnd,
    c: *mut c_void,
    function: &'static str,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: forwarded contract: `state`, checked for NULL, is writable.
    unsafe {
        enter::<M>(front_end, c, function, |instance| {
            if state.is_null() {
                return Err(format!(
                    "FMUstate is NULL; pass a pointer to an {} (NULL for a new one)",
                    front_end.0.fmu_state
                ));
            }
            instance.allow(machine::FMU_STATE)?;
            answered(
                instance.get_fmu_state(*state as *const Snapshot<M>),
                |handle| *state = handle as *mut c_void,
            )
        })
    }
}

/// Restores the saved state `state`; the handle is only compared, never dereferenced.
///
/// # Safety
/// `c` as an importer passes it.
pub unsafe fn set_fmu_state<M: Model>(
    front_end: FrontEnd,
    c: *mut c_void,
    function: &'static str,
    state: *mut c_void,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter::<M>(front_end, c, function, |instance| {
            instance.allow(machine::FMU_STATE)?;
            instance.set_fmu_state(state as *const Snapshot<M>)
        })
    }
}

/// Frees the saved state `*state` and sets it NULL.
///
/// # Safety
/// `c` as an importer passes it, `state` NULL or writable.
pub unsafe fn free_fmu_state<M: Model>(
    front_end: FrontEnd,
    c: *mut c_void,
    function: &'static str,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: forwarded contract: `state`, checked for NULL, is writable.
    unsafe {
        enter::<M>(front_end, c, function, |instance| {
            if state.is_null() {
                return Ok(Status::Ok);
            }
            instance.allow(machine::FMU_STATE)?;
            let status = instance.free_fmu_state(*state as *const Snapshot<M>)?;
            *state = std::ptr::null_mut();
            Ok(status)
        })
    }
}

/// The size of the serialized state `state` into `*size`.
///
/// # Safety
/// `c` as an importer passes it, `size` NULL or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    front_end: FrontEnd,
    c: *mut c_void,
    function: &'static str,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    // SAFETY: forwarded contract: `size`, checked for NULL, is writable.
    unsafe {
        enter::<M>(front_end, c, function, |instance| {
            if size.is_null() {
                return Err("size is NULL".to_owned());
            }
            instance.allow(machine::FMU_STATE)?;
            answered(
                instance.serialized_fmu_state_size(state as *const Snapshot<M>),
                |n| *size = n,
            )
        })
    }
}

/// Serializes the state `state` into the `size` bytes behind `bytes`.
///
/// # Safety
/// `c` as an importer passes it, `size` writable bytes behind `bytes` (or NULL).
pub unsafe fn serialize_fmu_state<M: Model>(
    front_end: FrontEnd,
    c: *mut c_void,
    function: &'static str,
    state: *mut c_void,
    (bytes, size): (*mut u8, usize),
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter::<M>(front_end, c, function, |instance| {
            let buffer = slice_mut(bytes, size, "serializedState")?;
            instance.allow(machine::FMU_STATE)?;
            answered(
                instance.serialize_fmu_state(state as *const Snapshot<M>, size),
                |encoded| buffer[..encoded.len()].copy_from_slice(&encoded),
            )
        })
    }
}

/// Reads the serialized state in the `size` bytes behind `bytes` into `*state`, a new
/// saved state when it is NULL.
///
/// # Safety
/// `c` as an importer passes it, `size` bytes behind `bytes` (or NULL), `state` NULL or
/// writable.
pub unsafe fn deserialize_fmu_state<M: Model>(
    front_end: FrontEnd,
    c: *mut c_void,
    function: &'static str,
    (bytes, size): (*const u8, usize),
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: forwarded contract: `state`, checked for NULL, is writable.
    unsafe {
        enter::<M>(front_end, c, function, |instance| {
            let bytes = slice(bytes, size, "serializedState")?;
            if state.is_null() {
                return Err(format!(
                    "FMUstate is NULL; pass a pointer to an {}",
                    front_end.0.fmu_state
                ));
            }
            instance.allow(machine::FMU_STATE)?;
            answered(
                instance.deserialize_fmu_state(bytes, *state as *const Snapshot<M>),
                |handle| *state = handle as *mut c_void,
            )
        })
    }
}

/// Sets the time of a Model Exchange instance.
///
/// # Safety
/// `c` as an importer passes it.
pub unsafe fn set_time<M: Model>(
    front_end: FrontEnd,
    c: *mut c_void,
    function: &'static str,
    time: f64,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter::<M>(front_end, c, function, |instance| {
            instance.allow_model_exchange(machine::SET_TIME)?;
            instance.set_time(time)
        })
    }
}

/// Sets the continuous states from the `n` values behind `states`, the argument `argument`.
///
/// # Safety
/// `c` as an importer passes it, `n` values behind `states` (or NULL).
pub unsafe fn set_continuous_states<M: Model>(
    front_end: FrontEnd,
    c: *mut c_void,
    (function, argument): (&'static str, &str),
    states: *const f64,
    n: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter::<M>(front_end, c, function, |instance| {
            let states = slice(states, n, argument)?;
            instance.allow_model_exchange(machine::SET_CONTINUOUS_STATES)?;
            instance.set_continuous_states(states)
        })
    }
}

/// One of the model's vectors into the `n` values behind `values`, the argument `argument`.
///
/// # Safety
/// `c` as an importer passes it, `n` writable values behind `values` (or NULL).
pub unsafe fn get_vector<M: Model>(
    front_end: FrontEnd,
    c: *mut c_void,
    (function, argument): (&'static str, &str),
    vector: OdeVector,
    (values, n): (*mut f64, usize),
) -> Status {
    let mask: Mask = match vector {
        OdeVector::States => machine::GET_CONTINUOUS_STATES,
        OdeVector::Derivatives => machine::GET_DERIVATIVES,
        OdeVector::Nominals => machine::GET_NOMINALS,
        OdeVector::EventIndicators => machine::GET_EVENT_INDICATORS,
    };
    // SAFETY: forwarded contract.
    unsafe {
        enter::<M>(front_end, c, function, |instance| {
            let out = slice_mut(values, n, argument)?;
            instance.allow_model_exchange(mask)?;
            instance.get_vector(vector, out)
        })
    }
}
