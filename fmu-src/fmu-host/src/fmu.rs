//! Finding the built FMUs of this workspace and loading them with their modelDescription.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::library::{Library, LoadMode};
use crate::model_description::ModelDescription;

/// The model identifiers of the project's FMUs, in the order of the registry
/// (`fmu-src/fmus.txt`); the fuzzer's foreign instance of FMU `k` is FMU `k + 1`.
pub const FMU_IDS: [&str; fmu_registry::FMUS.len()] = fmu_registry::MODEL_IDENTIFIERS;

/// What to do when the binaries are missing.
pub const BUILD_HINT: &str = "build the FMUs first: ./build-scripts/build-fmus.sh";

/// The workspace root (two levels above this crate).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The cargo target the shipped binaries are built for by `build-scripts/build-fmus.sh`
/// (`cargo zigbuild --target x86_64-unknown-linux-gnu.2.17`: the glibc 2.17 symbol floor);
/// cargo puts them under `<target dir>/x86_64-unknown-linux-gnu/release`.
pub const SHIPPED_TARGET: &str = "x86_64-unknown-linux-gnu";

/// Where the shared objects are: `$FMI2_HOST_LIB_DIR`, else the shipped binaries under
/// `$CARGO_TARGET_DIR` (else `<workspace>/target`): the tests load what the .fmu files hold.
pub fn library_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("FMI2_HOST_LIB_DIR") {
        return PathBuf::from(dir);
    }
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| workspace_root().join("target"), PathBuf::from);
    target_dir.join(SHIPPED_TARGET).join("release")
}

/// `lib<Id>.so` as cargo builds it (the .fmu holds the same file as `<Id>.so`).
pub fn library_path(id: &str) -> PathBuf {
    library_dir().join(format!("lib{id}.so"))
}

pub fn model_description_path(id: &str) -> PathBuf {
    workspace_root().join(format!("modelDescription/{id}.xml"))
}

/// A loaded FMU binary with its interface.
pub struct Fmu {
    pub id: String,
    pub library: Library,
    pub description: ModelDescription,
}

impl Fmu {
    /// Loads the project's FMU `id` (`RTLD_LOCAL`), with a clear message if it is not built.
    pub fn load(id: &str) -> Result<Arc<Fmu>, String> {
        Self::load_from(id, &library_path(id), LoadMode::Local)
    }

    /// Loads the binary at `path` (for instance a copy of the project's) as FMU `id`.
    pub fn load_from(id: &str, path: &Path, mode: LoadMode) -> Result<Arc<Fmu>, String> {
        if !path.exists() {
            return Err(format!("{} is missing: {BUILD_HINT}", path.display()));
        }
        let xml = model_description_path(id);
        let description = ModelDescription::from_file(&xml)?;
        if description.model_identifier != id {
            return Err(format!(
                "{} describes {}, not {id}",
                xml.display(),
                description.model_identifier
            ));
        }
        let library = Library::load(path, mode)?;
        Ok(Arc::new(Fmu {
            id: id.to_owned(),
            library,
            description,
        }))
    }

    /// Loads `id` or panics with the build hint: for tests.
    pub fn expect(id: &str) -> Arc<Fmu> {
        Self::load(id).unwrap_or_else(|e| panic!("{e}"))
    }

    /// All six, for tests parametrized over the FMUs.
    pub fn all() -> Vec<Arc<Fmu>> {
        FMU_IDS.iter().map(|id| Self::expect(id)).collect()
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.description.vr(name)
    }
}

/// Copies the project's binary of `id` to `<dir>/<Id>.so` (a second, separate copy that the
/// dynamic loader maps again instead of sharing).
pub fn copy_library(id: &str, dir: &Path) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let target = dir.join(format!("{id}.so"));
    std::fs::copy(library_path(id), &target)
        .map_err(|e| format!("copying {id} to {}: {e}", target.display()))?;
    Ok(target)
}

/// A fresh temporary directory under the system's, unique to this process and `tag`.
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fmu-host-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}
