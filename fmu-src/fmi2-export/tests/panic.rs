//! A panic inside a model stops at the FMI boundary: the call returns fmi2Error, the panic's
//! message reaches the FMI logger (not the host's stderr), and the instance is left in the
//! Error state, from which fmi2Reset recovers it.

use std::ffi::{CStr, c_char, c_void};
use std::sync::Mutex;

use fmi2_export::ffi::{
    CallbackFunctions, CallbackLogger, ComponentEnvironment, FMI2_CO_SIMULATION, Status,
};
use fmi2_export::{
    Declaration, DefaultExperiment, Dependencies, Model, ModelInfo, Shape, StepOutcome,
    VariableTable, exports, exports::StaticFmu,
};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Panicky {
    trigger: f64,
}

impl Model for Panicky {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Panicky",
        description: "panics in fmi2DoStep when trigger > 0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.1,
        },
        documentation_html: "",
    };
    fn new() -> Self {
        Panicky { trigger: 0.0 }
    }
    fn declare_variables(table: &mut VariableTable<Self>) {
        table
            .add(
                Declaration::real("trigger", Shape::Scalar, "panic when > 0", |s: &Self, _| {
                    s.trigger
                })
                .input()
                .set_real(|s, _, v| s.trigger = v),
            )
            .add(
                Declaration::real("echo", Shape::Scalar, "the trigger", |s: &Self, _| {
                    s.trigger
                })
                .output(Dependencies::AllInputs),
            );
    }
    fn exit_initialization_mode(&mut self, _: f64) -> Result<Vec<String>, String> {
        Ok(vec![])
    }
    fn calculate_values(&mut self, _: f64) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64) -> StepOutcome {
        assert!(self.trigger <= 0.0, "trigger = {} went off", self.trigger);
        StepOutcome::Complete
    }
}

static FMU: StaticFmu<Panicky> = StaticFmu::new();

/// What the logger received: (status, category, message).
type Lines = Mutex<Vec<(Status, String, String)>>;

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
    // SAFETY: the layer passes NUL-terminated strings and the `Lines` given at instantiation.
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

#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
#[test]
fn a_panic_becomes_fmi2_error_with_its_message_in_the_log() {
    let lines: Lines = Mutex::new(Vec::new());
    // SAFETY: see `record`; same ABI for the arguments read on this target.
    let logger: CallbackLogger = Some(unsafe {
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
    });
    let callbacks = CallbackFunctions {
        logger,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: &lines as *const Lines as *mut c_void,
    };
    let guid = std::ffi::CString::new(FMU.description.guid.clone()).unwrap();
    // SAFETY: valid strings and callbacks that outlive the instance.
    unsafe {
        let c = exports::instantiate::<Panicky>(
            &FMU,
            c"p".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(
            exports::enter_initialization_mode::<Panicky>(&FMU, c),
            Status::Ok
        );
        assert_eq!(
            exports::exit_initialization_mode::<Panicky>(&FMU, c),
            Status::Ok
        );
        assert_eq!(
            exports::do_step::<Panicky>(&FMU, c, 0.0, 0.1, 1),
            Status::Ok
        );
        assert_eq!(
            exports::set_real::<Panicky>(&FMU, c, [0u32].as_ptr(), 1, [2.5].as_ptr()),
            Status::Ok
        );
        assert_eq!(
            exports::do_step::<Panicky>(&FMU, c, 0.1, 0.1, 1),
            Status::Error
        );
        {
            let lines = lines.lock().unwrap();
            let (status, category, message) = lines.last().expect("a log line");
            assert_eq!(*status, Status::Error);
            assert_eq!(category, "logStatusError");
            assert!(
                message.contains("fmi2DoStep") && message.contains("trigger = 2.5 went off"),
                "{message}"
            );
            assert!(message.contains("Error state"), "{message}");
        }
        // In the Error state only reading, resetting, restoring and freeing are allowed.
        let mut echo = [0.0];
        assert_eq!(
            exports::get_real::<Panicky>(&FMU, c, [1u32].as_ptr(), 1, echo.as_mut_ptr()),
            Status::Ok
        );
        assert_eq!(echo[0], 2.5);
        assert_eq!(
            exports::do_step::<Panicky>(&FMU, c, 0.1, 0.1, 1),
            Status::Error
        );
        assert_eq!(exports::reset::<Panicky>(&FMU, c), Status::Ok);
        assert_eq!(
            exports::enter_initialization_mode::<Panicky>(&FMU, c),
            Status::Ok
        );
        assert_eq!(
            exports::exit_initialization_mode::<Panicky>(&FMU, c),
            Status::Ok
        );
        assert_eq!(
            exports::do_step::<Panicky>(&FMU, c, 0.0, 0.1, 1),
            Status::Ok
        );
        exports::free_instance::<Panicky>(&FMU, c);
    }
}
