//! `fmu-build`: writes each FMU's `modelDescription.xml` from its variable table and packages
//! the built shared objects into `.fmu` archives.
//!
//! ```text
//! fmu-build package <shared-object-dir> <dist-dir>   write modelDescription/, dist/*.fmu (FMI 2.0)
//!                                                    and dist/fmi3/*.fmu (FMI 3.0), one binary in both
//! fmu-build check                                    fail if modelDescription/ is stale
//! ```

use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fmu_build::{Entry, entry, read_library, write_fmu};

/// Every FMU of the registry (`fmu-src/fmus.txt`), in its order.
fn entries() -> Vec<Entry> {
    macro_rules! entries {
        ($($id:ident $fixture:ident $snake:ident $model:ty;)*) => {
            vec![$(entry::<$model>()),*]
        };
    }
    let entries = fmu_registry::for_each_fmu!(entries);
    for (entry, fmu) in entries.iter().zip(fmu_registry::FMUS) {
        assert_eq!(
            entry.model_identifier, fmu.model_identifier,
            "{} exports the model identifier {}: fix its line in fmu-src/fmus.txt",
            fmu.model, entry.model_identifier
        );
    }
    entries
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn model_description_path(model_identifier: &str) -> PathBuf {
    workspace_root()
        .join("modelDescription")
        .join(format!("{model_identifier}.xml"))
}

fn fmi3_model_description_path(model_identifier: &str) -> PathBuf {
    workspace_root()
        .join("modelDescription/fmi3")
        .join(format!("{model_identifier}.xml"))
}

fn package(shared_objects: &Path, dist: &Path) -> Result<(), String> {
    let fmi3_descriptions = workspace_root().join("modelDescription/fmi3");
    for directory in [dist.to_path_buf(), dist.join("fmi3"), fmi3_descriptions] {
        fs::create_dir_all(&directory)
            .map_err(|e| format!("cannot create {}: {e}", directory.display()))?;
    }
    for entry in entries() {
        let id = entry.model_identifier;
        let md_path = model_description_path(id);
        fs::write(&md_path, &entry.model_description)
            .map_err(|e| format!("cannot write {}: {e}", md_path.display()))?;
        let binary = read_library(
            shared_objects,
            id,
            "build the FMU crates first (cargo build --release)",
        )?;
        let md3_path = fmi3_model_description_path(id);
        fs::write(&md3_path, &entry.fmi3_model_description)
            .map_err(|e| format!("cannot write {}: {e}", md3_path.display()))?;
        write_fmu(
            &dist.join(format!("{id}.fmu")),
            "linux64",
            id,
            &entry.model_description,
            &binary,
            &entry.documentation,
        )?;
        write_fmu(
            &dist.join(format!("fmi3/{id}.fmu")),
            "x86_64-linux",
            id,
            &entry.fmi3_model_description,
            &binary,
            &entry.documentation,
        )?;
    }
    Ok(())
}

/// The modelDescription files that differ from what the variable tables generate.
fn stale_model_descriptions() -> Vec<String> {
    entries()
        .into_iter()
        .filter(|entry| {
            let id = entry.model_identifier;
            let read = |path: PathBuf| fs::read_to_string(path).ok();
            read(model_description_path(id)).as_deref() != Some(&entry.model_description)
                || read(fmi3_model_description_path(id)).as_deref()
                    != Some(&entry.fmi3_model_description)
        })
        .map(|entry| entry.model_identifier.to_owned())
        .collect()
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["package", shared_objects, dist] => package(Path::new(shared_objects), Path::new(dist)),
        ["check"] => match stale_model_descriptions().as_slice() {
            [] => Ok(()),
            stale => Err(format!(
                "modelDescription/ is stale for {}: run build-scripts/build-fmus.sh and commit the result",
                stale.join(", ")
            )),
        },
        _ => Err(
            "usage: fmu-build package <shared-object-dir> <dist-dir> | fmu-build check".to_owned(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("fmu-build: {message}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_model_descriptions_match_the_variable_tables() {
        let stale = stale_model_descriptions();
        assert!(
            stale.is_empty(),
            "modelDescription/ is stale for {stale:?}: run build-scripts/build-fmus.sh"
        );
    }
}
