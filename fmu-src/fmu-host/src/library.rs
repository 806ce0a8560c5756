//! Loading an FMU's shared object and resolving its FMI 2.0 functions: the 34 of
//! Co-Simulation (with the common ones) and, where it exports them, the 10 of Model Exchange.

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

/// Declares a struct of raw C function pointers, the array of their C names (in field order)
/// and `resolve`, from one list of field, C type and symbol.
macro_rules! fmi2_functions {
    ($(#[$doc:meta])* $struct:ident, $names:ident: [$count:literal] {
        $($field:ident: $type:ty = $name:literal,)*
    }) => {
        $(#[$doc])*
        #[derive(Clone, Copy)]
        pub struct $struct {
            $(pub $field: $type,)*
        }

        /// The C names of the functions, in field order.
        pub const $names: [&str; $count] = [$($name,)*];

        impl $struct {
            /// Resolves every function of `library`.
            fn resolve(library: &UnixLibrary, path: &Path) -> Result<$struct, String> {
                Ok($struct {
                    $(
                        // SAFETY: the field's type is the FMI 2.0 C type of that function.
                        $field: unsafe { resolve(library, path, $name)? },
                    )*
                })
            }
        }
    };
}

fmi2_functions! {
    /// The FMI 2.0 CS functions of one loaded binary, as raw C function pointers. They are
    /// valid while the [`Library`] that holds them is alive; calling them is `unsafe` and
    /// nothing stops a caller from passing NULLs, wrong states or random arguments: that is
    /// the point.
    Functions, FUNCTION_NAMES: [34] {
    get_types_platform: GetTypesPlatformFn = "fmi2GetTypesPlatform",
    get_version: GetVersionFn = "fmi2GetVersion",
    set_debug_logging: SetDebugLoggingFn = "fmi2SetDebugLogging",
    instantiate: InstantiateFn = "fmi2Instantiate",
    free_instance: FreeInstanceFn = "fmi2FreeInstance",
    setup_experiment: SetupExperimentFn = "fmi2SetupExperiment",
    enter_initialization_mode: ComponentFn = "fmi2EnterInitializationMode",
    exit_initialization_mode: ComponentFn = "fmi2ExitInitializationMode",
    terminate: ComponentFn = "fmi2Terminate",
    reset: ComponentFn = "fmi2Reset",
    get_real: GetValuesFn<Real> = "fmi2GetReal",
    get_integer: GetValuesFn<Integer> = "fmi2GetInteger",
    get_boolean: GetValuesFn<Boolean> = "fmi2GetBoolean",
    get_string: GetValuesFn<FmiString> = "fmi2GetString",
    set_real: SetValuesFn<Real> = "fmi2SetReal",
    set_integer: SetValuesFn<Integer> = "fmi2SetInteger",
    set_boolean: SetValuesFn<Boolean> = "fmi2SetBoolean",
    set_string: SetValuesFn<FmiString> = "fmi2SetString",
    get_fmu_state: GetFmuStateFn = "fmi2GetFMUstate",
    set_fmu_state: SetFmuStateFn = "fmi2SetFMUstate",
    free_fmu_state: FreeFmuStateFn = "fmi2FreeFMUstate",
    serialized_fmu_state_size: SerializedFmuStateSizeFn = "fmi2SerializedFMUstateSize",
    serialize_fmu_state: SerializeFmuStateFn = "fmi2SerializeFMUstate",
    de_serialize_fmu_state: DeSerializeFmuStateFn = "fmi2DeSerializeFMUstate",
    get_directional_derivative: GetDirectionalDerivativeFn = "fmi2GetDirectionalDerivative",
    set_real_input_derivatives: SetRealInputDerivativesFn = "fmi2SetRealInputDerivatives",
    get_real_output_derivatives: GetRealOutputDerivativesFn = "fmi2GetRealOutputDerivatives",
    do_step: DoStepFn = "fmi2DoStep",
    cancel_step: ComponentFn = "fmi2CancelStep",
    get_status: GetStatusFn = "fmi2GetStatus",
    get_real_status: GetRealStatusFn = "fmi2GetRealStatus",
    get_integer_status: GetIntegerStatusFn = "fmi2GetIntegerStatus",
    get_boolean_status: GetBooleanStatusFn = "fmi2GetBooleanStatus",
    get_string_status: GetStringStatusFn = "fmi2GetStringStatus",
}}

fmi2_functions! {
    /// The 10 functions of the FMI 2.0 Model Exchange part of the API (fmi2Functions.h), which
    /// every binary of the export layer exports too (one C API per binary); only a model that
    /// declares `<ModelExchange>` accepts them. `fmi2GetDirectionalDerivative` is among the
    /// 34 of [`Functions`].
    ModelExchangeFunctions, MODEL_EXCHANGE_FUNCTION_NAMES: [10] {
    enter_event_mode: ComponentFn = "fmi2EnterEventMode",
    new_discrete_states: NewDiscreteStatesFn = "fmi2NewDiscreteStates",
    enter_continuous_time_mode: ComponentFn = "fmi2EnterContinuousTimeMode",
    completed_integrator_step: CompletedIntegratorStepFn = "fmi2CompletedIntegratorStep",
    set_time: SetTimeFn = "fmi2SetTime",
    set_continuous_states: SetContinuousStatesFn = "fmi2SetContinuousStates",
    get_event_indicators: GetVectorFn = "fmi2GetEventIndicators",
    get_continuous_states: GetVectorFn = "fmi2GetContinuousStates",
    get_derivatives: GetVectorFn = "fmi2GetDerivatives",
    get_nominals_of_continuous_states: GetVectorFn = "fmi2GetNominalsOfContinuousStates",
}}

/// A loaded FMU binary.
pub struct Library {
    pub path: PathBuf,
    pub mode: LoadMode,
    pub f: Functions,
    /// The Model Exchange functions, `None` for a binary without them (a C test fixture).
    pub me: Option<ModelExchangeFunctions>,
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
    /// `dlopen`s `path` with `RTLD_NOW` and the given scope and resolves the 34 Co-Simulation
    /// functions (each one required) and the 10 Model Exchange ones (if all are exported).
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
        let f = Functions::resolve(&library, path)?;
        let me = ModelExchangeFunctions::resolve(&library, path).ok();
        Ok(Library {
            path: path.to_owned(),
            mode,
            f,
            me,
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
