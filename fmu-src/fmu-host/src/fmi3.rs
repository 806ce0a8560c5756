//! The FMI 3.0 side of the host: the same binaries loaded through `fmi-sys`'s
//! [`Fmi3Binding`] (bindgen of the official FMI 3.0 headers, so the C types are the
//! standard's, not a copy), the part of the FMI 3.0 modelDescription a fuzzer needs, and the
//! FMI 3.0 log callback into a [`LogSink`].
//!
//! `fmi3Boolean` is C's `bool`; an importer that wants to pass other bytes (misuse) or read
//! what an FMU wrote without trusting it keeps them as `u8` and casts the pointer, never
//! creating a Rust `bool` from them.

use std::ffi::{CStr, OsStr, c_char, c_void};
use std::path::Path;
use std::sync::Arc;

use fmi_sys::fmi3::Fmi3Binding;
use libloading::os::unix::{Library as UnixLibrary, RTLD_LOCAL, RTLD_NOW};

pub use fmi_sys::fmi3 as sys;

use crate::fmu::{Fmu, library_path, workspace_root};
use crate::log::LogSink;

/// One FMI 3.0 variable (an array counts all its elements).
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    /// `Float64`, `Int32` or `Boolean`.
    pub type_name: String,
    pub causality: String,
    /// The number of elements: the product of the `<Dimension>` starts, 1 for a scalar.
    pub count: usize,
    /// The FMI 2.0 value reference of the first element (the same table, scalar by scalar),
    /// `None` for `time`.
    pub fmi2_first: Option<u32>,
}

/// The part of an FMI 3.0 modelDescription.xml the fuzzer and misuse tests need.
#[derive(Clone, Debug)]
pub struct Description {
    pub instantiation_token: String,
    pub variables: Vec<Variable>,
    /// Whether it declares `<ModelExchange>`.
    pub model_exchange: bool,
    /// The value references of the state derivatives (the variables with a `derivative`
    /// attribute) and, in the same order, of the states they are the derivatives of.
    pub derivatives: Vec<u32>,
    pub states: Vec<u32>,
}

impl Description {
    pub fn parse(text: &str) -> Result<Description, String> {
        let document = roxmltree::Document::parse(text).map_err(|e| e.to_string())?;
        let root = document.root_element();
        let token = root
            .attribute("instantiationToken")
            .ok_or("no instantiationToken")?
            .to_owned();
        let model_variables = root
            .children()
            .find(|n| n.has_tag_name("ModelVariables"))
            .ok_or("no <ModelVariables>")?;
        let mut variables = Vec::new();
        let mut next_fmi2 = 0u32;
        let (mut derivatives, mut states) = (Vec::new(), Vec::new());
        for node in model_variables.children().filter(|n| n.is_element()) {
            let name = node.attribute("name").ok_or("a variable without name")?;
            let value_reference = node
                .attribute("valueReference")
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| format!("{name}: valueReference"))?;
            let count = node
                .children()
                .filter(|n| n.has_tag_name("Dimension"))
                .map(|d| d.attribute("start").and_then(|s| s.parse::<usize>().ok()))
                .product::<Option<usize>>()
                .ok_or_else(|| format!("{name}: a <Dimension> without a numeric start"))?;
            let causality = node.attribute("causality").unwrap_or("local").to_owned();
            if let Some(state) = node.attribute("derivative") {
                derivatives.push(value_reference);
                states.push(state.parse().map_err(|_| format!("{name}: derivative"))?);
            }
            let fmi2_first = (causality != "independent").then(|| {
                let first = next_fmi2;
                next_fmi2 += count as u32;
                first
            });
            variables.push(Variable {
                name: name.to_owned(),
                value_reference,
                type_name: node.tag_name().name().to_owned(),
                causality,
                count,
                fmi2_first,
            });
        }
        Ok(Description {
            instantiation_token: token,
            variables,
            model_exchange: root.children().any(|n| n.has_tag_name("ModelExchange")),
            derivatives,
            states,
        })
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// The FMI 3.0 modelDescription of `id`, as `build-fmus.sh` writes it.
pub fn model_description_path(id: &str) -> std::path::PathBuf {
    workspace_root().join(format!("modelDescription/fmi3/{id}.xml"))
}

/// One FMU binary loaded as FMI 3.0, beside its FMI 2.0 view (the same file, loaded again:
/// `dlopen` hands back the same mapping, so both views share the binary's state).
pub struct Fmu3 {
    pub fmi2: Arc<Fmu>,
    pub description: Description,
    pub binding: Fmi3Binding,
}

/// The FMI 3.0 functions the fuzzer and the misuse tests call; loading fails if one is
/// missing, so that a call never hits `fmi-sys`'s "function not loaded" panic.
const USED: [&str; 36] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateModelExchange",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat64",
    "fmi3GetInt32",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3SetFloat64",
    "fmi3SetInt32",
    "fmi3SetBoolean",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3DoStep",
    "fmi3EnterEventMode",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetDirectionalDerivative",
    "fmi3UpdateDiscreteStates",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
];

impl Fmu3 {
    /// Loads FMU `id` (`RTLD_NOW | RTLD_LOCAL`) as FMI 2.0 and FMI 3.0.
    pub fn load(id: &str) -> Result<Arc<Fmu3>, String> {
        let fmi2 = Fmu::load(id)?;
        let path = library_path(id);
        let xml = model_description_path(id);
        let text = std::fs::read_to_string(&xml)
            .map_err(|e| format!("cannot read {}: {e}", xml.display()))?;
        let description =
            Description::parse(&text).map_err(|e| format!("{}: {e}", xml.display()))?;
        Ok(Arc::new(Fmu3 {
            fmi2,
            description,
            binding: load_binding(&path)?,
        }))
    }

    pub fn expect(id: &str) -> Arc<Fmu3> {
        Self::load(id).unwrap_or_else(|e| panic!("{e}"))
    }

    pub fn id(&self) -> &str {
        &self.fmi2.id
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.description
            .variable(name)
            .unwrap_or_else(|| panic!("{} has no FMI 3.0 variable {name:?}", self.id()))
            .value_reference
    }
}

fn load_binding(path: &Path) -> Result<Fmi3Binding, String> {
    // SAFETY: as in `Library::load`: dlopen runs the initialisers of the Rust runtime the
    // project's FMUs link, nothing of their own.
    let library = unsafe { UnixLibrary::open(Some(OsStr::new(path)), RTLD_NOW | RTLD_LOCAL) }
        .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
    for name in USED {
        let symbol = format!("{name}\0");
        // SAFETY: only the symbol's presence is asked; the pointer is not used.
        if unsafe { library.get::<*const c_void>(symbol.as_bytes()) }.is_err() {
            return Err(format!("{} does not export {name}", path.display()));
        }
    }
    // SAFETY: the binding resolves every symbol with the type of the official header.
    let binding = unsafe { Fmi3Binding::from_library(library) }
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(binding)
}

/// `fmi3LogMessageCallback` into the [`LogSink`] passed as `instanceEnvironment` (nothing
/// for NULL). The FMI 3.0 callback is not variadic, so it needs no C.
///
/// # Safety
/// `environment` is NULL or a live `LogSink`; the strings are NULL or NUL-terminated.
pub unsafe extern "C" fn log_message(
    environment: sys::fmi3InstanceEnvironment,
    status: sys::fmi3Status,
    category: sys::fmi3String,
    message: sys::fmi3String,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: by this function's contract.
    let (sink, category, message) = unsafe {
        (
            &*(environment as *const LogSink),
            owned(category),
            owned(message),
        )
    };
    sink.push(crate::log::LogLine {
        instance_name: None,
        status: status as i32,
        category,
        format: None,
        message,
    });
}

/// # Safety
/// `pointer` NULL or NUL-terminated.
unsafe fn owned(pointer: *const c_char) -> Option<String> {
    // SAFETY: by contract.
    (!pointer.is_null()).then(|| {
        unsafe { CStr::from_ptr(pointer) }
            .to_string_lossy()
            .into_owned()
    })
}
