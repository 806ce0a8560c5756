//! The status queries (FMI 2.0, 4.2.3) and the optional functions this layer does not
//! support.

use std::ffi::c_int;

use super::Fmu;
use super::ffi::{
    Boolean, Component, FMI2_DO_STEP_STATUS, FMI2_FALSE, FMI2_LAST_SUCCESSFUL_TIME,
    FMI2_PENDING_STATUS, FMI2_TERMINATED, FMI2_TRUE, FmiString, Integer, Real, Status,
    ValueReference,
};
use super::functions::enter;
use crate::core::instance::{Instance, Refusal};
use crate::core::logging::Category;
use crate::core::machine::{self, Mask};
use crate::core::model::Model;

/// What a status query asks for: the C type of its answer.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Wanted {
    Status,
    Real,
    Integer,
    Boolean,
    String,
}

/// The answer to a status query.
enum Answer {
    LastSuccessfulTime(f64),
    Terminated(bool),
}

/// The answer of `function` for `kind`: `Ok(None)` after a log line when the FMU answers
/// fmi2Discard (a kind that exists only for other functions or after fmi2Pending).
fn answer<M: Model>(
    instance: &Instance<M>,
    function: &str,
    kind: c_int,
    wanted: Wanted,
) -> Result<Option<Answer>, Refusal> {
    let answer = match (kind, wanted) {
        (FMI2_LAST_SUCCESSFUL_TIME, Wanted::Real) => Answer::LastSuccessfulTime(instance.time()),
        (FMI2_TERMINATED, Wanted::Boolean) => Answer::Terminated(instance.terminated()),
        (FMI2_DO_STEP_STATUS | FMI2_PENDING_STATUS, _) => {
            instance.log(
                super::ffi::Status::Discard,
                Category::StatusDiscard,
                &format!(
                    "{function}: fmi2DoStepStatus and fmi2PendingStatus exist only after fmi2DoStep returned \
                     fmi2Pending, which this synchronous FMU never does"
                ),
            );
            return Ok(None);
        }
        (FMI2_LAST_SUCCESSFUL_TIME | FMI2_TERMINATED, _) => {
            let (name, getter) = if kind == FMI2_TERMINATED {
                ("fmi2Terminated", "fmi2GetBooleanStatus")
            } else {
                ("fmi2LastSuccessfulTime", "fmi2GetRealStatus")
            };
            instance.log(
                super::ffi::Status::Discard,
                Category::StatusDiscard,
                &format!("{function}: {name} is not available here; ask {getter}"),
            );
            return Ok(None);
        }
        (other, _) => {
            return Err(format!(
                "status kind {other} is not an fmi2StatusKind (0 fmi2DoStepStatus, 1 fmi2PendingStatus, \
                 2 fmi2LastSuccessfulTime, 3 fmi2Terminated)"
            ));
        }
    };
    Ok(Some(answer))
}

/// A status query into `*value`, written by `write`.
///
/// # Safety
/// Arguments as an importer passes them: `value` NULL or writable.
unsafe fn status_query<M: Model, T>(
    fmu: &Fmu<M>,
    c: Component,
    (function, kind, wanted): (&'static str, c_int, Wanted),
    value: *mut T,
    write: impl FnOnce(Answer) -> T,
) -> Status {
    // SAFETY: forwarded contract: `value`, checked for NULL, is writable.
    unsafe {
        enter(fmu, c, function, |instance| {
            if value.is_null() {
                return Err("value is NULL".to_owned());
            }
            instance.allow(machine::GET_STATUS)?;
            Ok(match answer(instance, function, kind, wanted)? {
                Some(answer) => {
                    *value = write(answer);
                    Status::Ok
                }
                None => Status::Discard,
            })
        })
    }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn get_status<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    kind: c_int,
    value: *mut Status,
) -> Status {
    let query = ("fmi2GetStatus", kind, Wanted::Status);
    // SAFETY: forwarded contract.
    unsafe { status_query(fmu, c, query, value, |_| Status::Ok) }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn get_real_status<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    kind: c_int,
    value: *mut Real,
) -> Status {
    let query = ("fmi2GetRealStatus", kind, Wanted::Real);
    let write = |answer| match answer {
        Answer::LastSuccessfulTime(time) => time,
        Answer::Terminated(_) => f64::NAN,
    };
    // SAFETY: forwarded contract.
    unsafe { status_query(fmu, c, query, value, write) }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn get_integer_status<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    kind: c_int,
    value: *mut Integer,
) -> Status {
    let query = ("fmi2GetIntegerStatus", kind, Wanted::Integer);
    // SAFETY: forwarded contract.
    unsafe { status_query(fmu, c, query, value, |_| 0) }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn get_boolean_status<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    kind: c_int,
    value: *mut Boolean,
) -> Status {
    let query = ("fmi2GetBooleanStatus", kind, Wanted::Boolean);
    let write = |answer| match answer {
        Answer::Terminated(true) => FMI2_TRUE,
        _ => FMI2_FALSE,
    };
    // SAFETY: forwarded contract.
    unsafe { status_query(fmu, c, query, value, write) }
}

/// # Safety
/// Arguments as an importer passes them.
pub unsafe fn get_string_status<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    kind: c_int,
    value: *mut FmiString,
) -> Status {
    let query = ("fmi2GetStringStatus", kind, Wanted::String);
    // SAFETY: forwarded contract.
    unsafe { status_query(fmu, c, query, value, |_| std::ptr::null()) }
}

/// A function of a capability the modelDescription declares absent: the state check of
/// its `mask`, then the refusal naming the declaration.
///
/// # Safety
/// `c` as an importer passes it.
unsafe fn unsupported<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    function: &'static str,
    (mask, capability): (Mask, &'static str),
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        enter(fmu, c, function, |instance| {
            instance.allow(mask)?;
            instance.unsupported(capability)
        })
    }
}

/// # Safety
/// `c` as an importer passes it; the other arguments are not read.
pub unsafe fn set_real_input_derivatives<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const Integer,
    _value: *const Real,
) -> Status {
    let capability = "canInterpolateInputs=\"false\": inputs are held constant over a step";
    let refusal = (machine::SET_INPUT_DERIVATIVES, capability);
    // SAFETY: forwarded contract.
    unsafe { unsupported(fmu, c, "fmi2SetRealInputDerivatives", refusal) }
}

/// # Safety
/// `c` as an importer passes it; the other arguments are not read.
pub unsafe fn get_real_output_derivatives<M: Model>(
    fmu: &Fmu<M>,
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const Integer,
    _value: *mut Real,
) -> Status {
    let refusal = (
        machine::GET_OUTPUT_DERIVATIVES,
        "maxOutputDerivativeOrder=\"0\"",
    );
    // SAFETY: forwarded contract.
    unsafe { unsupported(fmu, c, "fmi2GetRealOutputDerivatives", refusal) }
}
