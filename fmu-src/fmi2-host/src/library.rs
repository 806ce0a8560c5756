//! Loading an FMU's shared object and resolving its 34 FMI 2.0 CS functions.

use std::ffi::{CStr, OsStr};
use std::path::{Path, PathBuf};

use libloading::os::unix::{Library as UnixLibrary, RTLD_GLOBAL, RTLD_LOCAL, RTLD_NOW};

use crate::ffi::*;

/// How the shared object is opened: `RTLD_NOW | RTLD_LOCAL` (what FMPy and most importers do)
/// or `RTLD_NOW | RTLD_GLOBAL` (what some do, and what makes symbol clashes between FMUs
/// possible).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadMode {
    Local,
    Global,
}

/// The FMI 2.0 CS functions of one loaded binary, as raw C function pointers. They are valid
/// while the [`Library`] that holds them is alive; calling them is `unsafe` and nothing stops
/// a caller from passing NULLs, wrong states or random arguments: that is the point.
#[derive(Clone, Copy)]
pub struct Functions {
    pub get_types_platform: GetTypesPlatformFn,
    pub get_version: GetVersionFn,
    pub set_debug_logging: SetDebugLoggingFn,
    pub instantiate: InstantiateFn,
    pub free_instance: FreeInstanceFn,
    pub setup_experiment: SetupExperimentFn,
    pub enter_initialization_mode: ComponentFn,
    pub exit_initialization_mode: ComponentFn,
    pub terminate: ComponentFn,
    pub reset: ComponentFn,
    pub get_real: GetRealFn,
    pub get_integer: GetIntegerFn,
    pub get_boolean: GetBooleanFn,
    pub get_string: GetStringFn,
    pub set_real: SetRealFn,
    pub set_integer: SetIntegerFn,
    pub set_boolean: SetBooleanFn,
    pub set_string: SetStringFn,
    pub get_fmu_state: GetFmuStateFn,
    pub set_fmu_state: SetFmuStateFn,
    pub free_fmu_state: FreeFmuStateFn,
    pub serialized_fmu_state_size: SerializedFmuStateSizeFn,
    pub serialize_fmu_state: SerializeFmuStateFn,
    pub de_serialize_fmu_state: DeSerializeFmuStateFn,
    pub get_directional_derivative: GetDirectionalDerivativeFn,
    pub set_real_input_derivatives: SetRealInputDerivativesFn,
    pub get_real_output_derivatives: GetRealOutputDerivativesFn,
    pub do_step: DoStepFn,
    pub cancel_step: ComponentFn,
    pub get_status: GetStatusFn,
    pub get_real_status: GetRealStatusFn,
    pub get_integer_status: GetIntegerStatusFn,
    pub get_boolean_status: GetBooleanStatusFn,
    pub get_string_status: GetStringStatusFn,
}

/// The names of the 34 functions, in the order of [`Functions`].
pub const FUNCTION_NAMES: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The 10 functions of the FMI 2.0 Model Exchange part of the API (fmi2Functions.h), which
/// every binary of the export layer exports too (one C API per binary); only a model that
/// declares `<ModelExchange>` accepts them.
pub const MODEL_EXCHANGE_FUNCTION_NAMES: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetNominalsOfContinuousStates",
];

/// A loaded FMU binary.
pub struct Library {
    pub path: PathBuf,
    pub mode: LoadMode,
    pub f: Functions,
    // Declared last: dropped after `f`, whose pointers point into it.
    _library: UnixLibrary,
}

/// Resolves `name` to a function pointer of type `T`.
///
/// # Safety
/// `T` must be the C type of the symbol `name` in `library`.
unsafe fn resolve<T: Copy>(library: &UnixLibrary, path: &Path, name: &str) -> Result<T, String> {
    let symbol = format!("{name}\0");
    // SAFETY: `T` is the symbol's type by this function's contract; the pointer is copied out
    // and used only while `library` is kept alive by the `Library` that stores both.
    unsafe { library.get::<T>(symbol.as_bytes()) }
        .map(|s| *s)
        .map_err(|e| format!("{} does not export {name}: {e}", path.display()))
}

impl Library {
    /// `dlopen`s `path` with `RTLD_NOW` and the given scope and resolves all 34 functions.
    pub fn load(path: &Path, mode: LoadMode) -> Result<Library, String> {
        let flags = RTLD_NOW
            | match mode {
                LoadMode::Local => RTLD_LOCAL,
                LoadMode::Global => RTLD_GLOBAL,
            };
        // SAFETY: dlopen runs the object's initialisers: for this project's FMUs those of the
        // Rust runtime they link (no constructor of their own); any other object is the
        // caller's choice to load.
        let library = unsafe { UnixLibrary::open(Some(OsStr::new(path)), flags) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        macro_rules! resolve_all {
            ($($field:ident: $name:literal),* $(,)?) => {
                Functions {
                    $(
                        // SAFETY: the field's type is the FMI 2.0 C type of that function.
                        $field: unsafe { resolve(&library, path, $name)? },
                    )*
                }
            };
        }
        let f = resolve_all!(
            get_types_platform: "fmi2GetTypesPlatform",
            get_version: "fmi2GetVersion",
            set_debug_logging: "fmi2SetDebugLogging",
            instantiate: "fmi2Instantiate",
            free_instance: "fmi2FreeInstance",
            setup_experiment: "fmi2SetupExperiment",
            enter_initialization_mode: "fmi2EnterInitializationMode",
            exit_initialization_mode: "fmi2ExitInitializationMode",
            terminate: "fmi2Terminate",
            reset: "fmi2Reset",
            get_real: "fmi2GetReal",
            get_integer: "fmi2GetInteger",
            get_boolean: "fmi2GetBoolean",
            get_string: "fmi2GetString",
            set_real: "fmi2SetReal",
            set_integer: "fmi2SetInteger",
            set_boolean: "fmi2SetBoolean",
            set_string: "fmi2SetString",
            get_fmu_state: "fmi2GetFMUstate",
            set_fmu_state: "fmi2SetFMUstate",
            free_fmu_state: "fmi2FreeFMUstate",
            serialized_fmu_state_size: "fmi2SerializedFMUstateSize",
            serialize_fmu_state: "fmi2SerializeFMUstate",
            de_serialize_fmu_state: "fmi2DeSerializeFMUstate",
            get_directional_derivative: "fmi2GetDirectionalDerivative",
            set_real_input_derivatives: "fmi2SetRealInputDerivatives",
            get_real_output_derivatives: "fmi2GetRealOutputDerivatives",
            do_step: "fmi2DoStep",
            cancel_step: "fmi2CancelStep",
            get_status: "fmi2GetStatus",
            get_real_status: "fmi2GetRealStatus",
            get_integer_status: "fmi2GetIntegerStatus",
            get_boolean_status: "fmi2GetBooleanStatus",
            get_string_status: "fmi2GetStringStatus",
        );
        Ok(Library {
            path: path.to_owned(),
            mode,
            f,
            _library: library,
        })
    }

    /// `fmi2GetTypesPlatform()` as text.
    pub fn types_platform(&self) -> String {
        // SAFETY: the function takes no argument and returns a static NUL-terminated string.
        unsafe { text((self.f.get_types_platform)()) }
    }

    /// `fmi2GetVersion()` as text.
    pub fn version(&self) -> String {
        // SAFETY: as for `types_platform`.
        unsafe { text((self.f.get_version)()) }
    }

    /// The address at which this copy of the binary has `fmi2DoStep`: two loads of one file
    /// share it, two copies of the file do not.
    pub fn do_step_address(&self) -> usize {
        self.f.do_step as usize
    }
}

/// # Safety
/// `pointer` must be NULL or a NUL-terminated string.
unsafe fn text(pointer: *const std::ffi::c_char) -> String {
    if pointer.is_null() {
        "<NULL>".to_owned()
    } else {
        // SAFETY: non-NULL and NUL-terminated by contract.
        unsafe { CStr::from_ptr(pointer) }
            .to_string_lossy()
            .into_owned()
    }
}
