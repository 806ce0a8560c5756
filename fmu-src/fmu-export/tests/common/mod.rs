//! A logger callback for the tests that check what the layer logs.

use std::ffi::{CStr, c_char, c_void};
use std::sync::Mutex;

use fmu_export::fmi2::ffi::{CallbackFunctions, CallbackLogger, ComponentEnvironment, Status};

/// What the logger received: (status, category, message).
pub type Lines = Mutex<Vec<(Status, String, String)>>;

/// A logger that reads the message as the sixth argument. The FMI logger is variadic and
/// stable Rust cannot define a variadic function; on x86-64 System V the one variadic
/// argument after the format travels exactly like a sixth fixed argument, and the layer
/// always passes the format "%s" with the message, which the test checks.
unsafe extern "C" fn record(
    environment: ComponentEnvironment,
    _instance: *const c_char,
    status: Status,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the layer passes NUL-terminated strings and the `Lines` given as environment.
    unsafe {
        assert_eq!(CStr::from_ptr(format), c"%s");
        let lines = &*(environment as *const Lines);
        let text = |p| CStr::from_ptr(p).to_string_lossy().into_owned();
        lines
            .lock()
            .unwrap()
            .push((status, text(category), text(message)));
    }
}

/// The callback that appends to the `Lines` passed as the component environment.
pub fn recorder() -> CallbackLogger {
    // SAFETY: see `record`; same ABI for the arguments read on this target.
    Some(unsafe {
        std::mem::transmute::<
            *const (),
            unsafe extern "C" fn(
                ComponentEnvironment,
                *const c_char,
                Status,
                *const c_char,
                *const c_char,
                ...
            ),
        >(record as *const ())
    })
}

/// FMI 2.0 callbacks that record into `lines`, which must outlive the instance.
pub fn callbacks(lines: &Lines) -> CallbackFunctions {
    CallbackFunctions {
        logger: recorder(),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: lines as *const Lines as *mut c_void,
    }
}

/// The last line logged.
pub fn last(lines: &Lines) -> (Status, String, String) {
    lines.lock().unwrap().last().cloned().expect("a log line")
}
