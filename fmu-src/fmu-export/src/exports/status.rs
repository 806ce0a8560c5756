//! The status queries and the optional functions this layer does not support.

use std::ffi::c_int;

use super::{StaticFmu, answered, refuse, with_instance};
use crate::ffi::{Boolean, Component, FMI2_FALSE, FMI2_TRUE, FmiString, Integer, Real, Status};
use crate::instance::{Mask, StatusType, StatusValue, masks};
use crate::model::Model;

/// An optional function that this FMU does not support: the states in which it may be
/// called and the modelDescription flag that declares it unsupported.
pub struct Unsupported {
    function: &'static str,
    mask: Mask,
    capability: &'static str,
}

impl Unsupported {
    pub const DIRECTIONAL_DERIVATIVE: Unsupported = Unsupported {
        function: "fmi2GetDirectionalDerivative",
        mask: masks::DIRECTIONAL_DERIVATIVE,
        capability: "providesDirectionalDerivative=\"false\"",
    };
    pub const REAL_INPUT_DERIVATIVES: Unsupported = Unsupported {
        function: "fmi2SetRealInputDerivatives",
        mask: masks::SET_INPUT_DERIVATIVES,
        capability: "canInterpolateInputs=\"false\": inputs are held constant over a step",
    };
    pub const REAL_OUTPUT_DERIVATIVES: Unsupported = Unsupported {
        function: "fmi2GetRealOutputDerivatives",
        mask: masks::GET_OUTPUT_DERIVATIVES,
        capability: "maxOutputDerivativeOrder=\"0\"",
    };
}

/// # Safety
/// `c` as an importer passes it; the function's other arguments are not read.
pub unsafe fn unsupported<M: Model>(
    fmu: &StaticFmu<M>,
    c: Component,
    function: &Unsupported,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, function.function, |instance| {
            instance.unsupported(function.function, function.mask, function.capability)
        })
    }
}

/// # Safety
/// Arguments as an importer passes them.
unsafe fn status_query<M: Model, T>(
    fmu: &StaticFmu<M>,
    c: Component,
    function: &'static str,
    kind: c_int,
    wanted: StatusType,
    value: *mut T,
    write: impl FnOnce(StatusValue) -> T,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(fmu, c, function, |instance| {
            if value.is_null() {
                return refuse(instance, function, "value is NULL");
            }
            answered(instance.get_status(function, kind, wanted), |result| {
                *value = write(result)
            })
        })
    }
}

/// The fmi2Get*Status functions: `$write` turns the answer into the C type.
macro_rules! status_functions {
    ($($name:ident($c_name:literal, $wanted:ident, $type:ty) => $write:expr;)*) => {$(
        /// # Safety
        /// Arguments as an importer passes them.
        pub unsafe fn $name<M: Model>(
            fmu: &StaticFmu<M>,
            c: Component,
            kind: c_int,
            value: *mut $type,
        ) -> Status {
            // SAFETY: forwarded contract.
            unsafe { status_query(fmu, c, $c_name, kind, StatusType::$wanted, value, $write) }
        }
    )*};
}

status_functions! {
    get_status("fmi2GetStatus", Status, Status) => |_| Status::Ok;
    get_real_status("fmi2GetRealStatus", Real, Real) => |answer| match answer {
        StatusValue::LastSuccessfulTime(time) => time,
        StatusValue::Terminated(_) => unreachable!("a Real status"),
    };
    get_integer_status("fmi2GetIntegerStatus", Integer, Integer) => |_| 0;
    get_boolean_status("fmi2GetBooleanStatus", Boolean, Boolean) => |answer| match answer {
        StatusValue::Terminated(true) => FMI2_TRUE,
        _ => FMI2_FALSE,
    };
    get_string_status("fmi2GetStringStatus", String, FmiString) => |_| std::ptr::null();
}
