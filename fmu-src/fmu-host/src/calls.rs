//! One call of any of the 31 functions that take a component, with plausible arguments:
//! for tests that hand every function the same wrong thing (a wrong state, a NULL or foreign
//! component).

use std::ffi::c_int;
use std::ptr;

use crate::ffi::*;
use crate::fmu::Fmu;
use crate::fuzz::Function;
use crate::model_description::BaseType;

/// Calls `function` on `c` with well-formed arguments: the first variable of the function's
/// type and its start value, `h = 1e-3` from `t`, a NULL or fresh state handle, a valid
/// status kind. Returns `None` for the functions that take no component or return nothing
/// (the platform queries, fmi2Instantiate, fmi2FreeInstance), which it does not call.
///
/// # Safety
/// `c` must be NULL, a live instance of any FMU of this export layer, or at least 64 readable
/// bytes that are no instance.
pub unsafe fn call_plausibly(
    fmu: &Fmu,
    function: Function,
    c: Component,
    t: f64,
) -> Option<RawStatus> {
    let f = &fmu.library.f;
    let d = &fmu.description;
    let first = |t: BaseType| d.of_type(t).next();
    let real = first(BaseType::Real);
    let vr_real = [real.map_or(0, |v| v.value_reference)];
    let value_real = [real.and_then(|v| v.start_real()).unwrap_or(0.0)];
    let integer = first(BaseType::Integer);
    let vr_integer = [integer.map_or(0, |v| v.value_reference)];
    let value_integer: [Integer; 1] = [integer
        .and_then(|v| v.start.as_deref())
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)];
    let boolean = first(BaseType::Boolean);
    let vr_boolean = [boolean.map_or(0, |v| v.value_reference)];
    let mut out_real = [0.0f64];
    let mut out_int: [c_int; 1] = [0];
    let mut out_string: [FmiString; 1] = [ptr::null()];
    let in_string: [FmiString; 1] = [c"x".as_ptr()];
    let mut state: FmuState = ptr::null_mut();
    let mut size = 0usize;
    let mut buffer = [0u8; 64];
    let category = [c"logEvents".as_ptr()];
    let order: [Integer; 1] = [1];
    let mut status_out: RawStatus = 0;
    let mut real_out = 0.0f64;
    let mut text_out: FmiString = ptr::null();
    use Function::*;
    // SAFETY: `c` is as the caller promises; every other pointer is NULL or a local of the
    // C type with at least as many elements as the count passed.
    let raw = unsafe {
        match function {
            GetTypesPlatform | GetVersion | Instantiate | FreeInstance => return None,
            SetDebugLogging => (f.set_debug_logging)(c, FMI2_TRUE, 1, category.as_ptr()),
            SetupExperiment => (f.setup_experiment)(c, FMI2_FALSE, 0.0, t, FMI2_FALSE, 0.0),
            EnterInitializationMode => (f.enter_initialization_mode)(c),
            ExitInitializationMode => (f.exit_initialization_mode)(c),
            Terminate => (f.terminate)(c),
            Reset => (f.reset)(c),
            GetReal => (f.get_real)(c, vr_real.as_ptr(), 1, out_real.as_mut_ptr()),
            GetInteger => (f.get_integer)(c, vr_integer.as_ptr(), 1, out_int.as_mut_ptr()),
            GetBoolean => (f.get_boolean)(c, vr_boolean.as_ptr(), 1, out_int.as_mut_ptr()),
            GetString => (f.get_string)(c, vr_real.as_ptr(), 0, out_string.as_mut_ptr()),
            SetReal => (f.set_real)(c, vr_real.as_ptr(), 1, value_real.as_ptr()),
            SetInteger => (f.set_integer)(c, vr_integer.as_ptr(), 1, value_integer.as_ptr()),
            SetBoolean => (f.set_boolean)(c, vr_boolean.as_ptr(), 0, value_integer.as_ptr()),
            SetString => (f.set_string)(c, vr_real.as_ptr(), 0, in_string.as_ptr()),
            GetFmuState => {
                let s = (f.get_fmu_state)(c, &mut state);
                if s == 0 {
                    (f.free_fmu_state)(c, &mut state);
                }
                s
            }
            SetFmuState => (f.set_fmu_state)(c, state),
            FreeFmuState => (f.free_fmu_state)(c, &mut state),
            SerializedFmuStateSize => (f.serialized_fmu_state_size)(c, state, &mut size),
            SerializeFmuState => {
                (f.serialize_fmu_state)(c, state, buffer.as_mut_ptr().cast(), buffer.len())
            }
            DeSerializeFmuState => {
                (f.de_serialize_fmu_state)(c, buffer.as_ptr().cast(), buffer.len(), &mut state)
            }
            GetDirectionalDerivative => (f.get_directional_derivative)(
                c,
                vr_real.as_ptr(),
                1,
                vr_real.as_ptr(),
                1,
                value_real.as_ptr(),
                out_real.as_mut_ptr(),
            ),
            SetRealInputDerivatives => (f.set_real_input_derivatives)(
                c,
                vr_real.as_ptr(),
                1,
                order.as_ptr(),
                value_real.as_ptr(),
            ),
            GetRealOutputDerivatives => (f.get_real_output_derivatives)(
                c,
                vr_real.as_ptr(),
                1,
                order.as_ptr(),
                out_real.as_mut_ptr(),
            ),
            DoStep => (f.do_step)(c, t, 1e-3, FMI2_TRUE),
            CancelStep => (f.cancel_step)(c),
            GetStatus => (f.get_status)(c, FMI2_DO_STEP_STATUS, &mut status_out),
            GetRealStatus => (f.get_real_status)(c, FMI2_LAST_SUCCESSFUL_TIME, &mut real_out),
            GetIntegerStatus => (f.get_integer_status)(c, FMI2_DO_STEP_STATUS, &mut out_int[0]),
            GetBooleanStatus => (f.get_boolean_status)(c, FMI2_TERMINATED, &mut out_int[0]),
            GetStringStatus => (f.get_string_status)(c, FMI2_PENDING_STATUS, &mut text_out),
        }
    };
    Some(raw)
}
