//! `fmu-build`: writes each FMU's `modelDescription.xml` from its variable table and packages
//! the built shared objects into `.fmu` archives.
//!
//! ```text
//! fmu-build descriptions                                   write modelDescription/ (FMI 2.0 and fmi3/)
//! fmu-build package <shared-object-dir> <dist-dir> <assets-dir>
//!                                                          write modelDescription/, dist/*.fmu (FMI 2.0)
//!                                                          and dist/fmi3/*.fmu (FMI 3.0), one binary in both,
//!                                                          with the licences and icons from <assets-dir>
//! fmu-build check                                          fail if modelDescription/ is stale or an
//!                                                          FMU's GUID is not in CHANGELOG.md
//! ```
//!
//! Each FMU's `version` is its newest entry in CHANGELOG.md ([`fmu_build::release`]).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fmu_build::release::{self, COPYRIGHT, LICENSE};
use fmu_build::{Entry, entry, read_library, write_fmu_with};
use fmu_export::core::description::{Release, with_release};

/// Every FMU of the registry (`fmu-src/fmus.txt`), in its order, as generated (version: the
/// export layer's).
fn interfaces() -> Vec<Entry> {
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

fn changelog() -> Result<String, String> {
    let path = workspace_root().join("CHANGELOG.md");
    fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// Every FMU with its release attributes: the version from CHANGELOG.md, the copyright and
/// licence. They are not part of the GUID.
fn entries() -> Result<Vec<Entry>, String> {
    let changelog = changelog()?;
    interfaces()
        .into_iter()
        .map(|mut entry| {
            let version = release::version_of(entry.model_identifier, &changelog)?;
            let release = Release {
                version: &version,
                copyright: COPYRIGHT,
                license: LICENSE,
            };
            entry.model_description = with_release(&entry.model_description, &release);
            entry.fmi3_model_description = with_release(&entry.fmi3_model_description, &release);
            Ok(entry)
        })
        .collect()
}

/// What is wrong between the FMUs' GUIDs and CHANGELOG.md.
fn changelog_problems() -> Result<Vec<String>, String> {
    let interfaces = interfaces();
    let fmus: Vec<(&str, &str, &str)> = interfaces
        .iter()
        .map(|e| (e.model_identifier, e.guid.as_str(), e.token.as_str()))
        .collect();
    Ok(release::check_changelog(&fmus, &changelog()?))
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn write_descriptions(entries: &[Entry]) -> Result<(), String> {
    let fmi3_descriptions = workspace_root().join("modelDescription/fmi3");
    fs::create_dir_all(&fmi3_descriptions)
        .map_err(|e| format!("cannot create {}: {e}", fmi3_descriptions.display()))?;
    for entry in entries {
        let id = entry.model_identifier;
        for (path, xml) in [
            (model_description_path(id), &entry.model_description),
            (
                fmi3_model_description_path(id),
                &entry.fmi3_model_description,
            ),
        ] {
            fs::write(&path, xml).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        }
    }
    Ok(())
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

fn package(shared_objects: &Path, dist: &Path, assets: &Path) -> Result<(), String> {
    for directory in [dist.to_path_buf(), dist.join("fmi3")] {
        fs::create_dir_all(&directory)
            .map_err(|e| format!("cannot create {}: {e}", directory.display()))?;
    }
    let entries = entries()?;
    write_descriptions(&entries)?;
    for entry in &entries {
        let id = entry.model_identifier;
        let binary = read_library(
            shared_objects,
            id,
            "build the FMU crates first (cargo build --release)",
        )?;
        write_fmu_with(
            &dist.join(format!("{id}.fmu")),
            "linux64",
            id,
            &entry.model_description,
            &binary,
            &entry.documentation,
            &release::extra_members(assets, id, 2)?,
        )?;
        write_fmu_with(
            &dist.join(format!("fmi3/{id}.fmu")),
            "x86_64-linux",
            id,
            &entry.fmi3_model_description,
            &binary,
            &entry.documentation,
            &release::extra_members(assets, id, 3)?,
        )?;
    }
    for problem in changelog_problems()? {
        eprintln!("fmu-build: warning: {problem}");
    }
    Ok(())
}

/// The modelDescription files that differ from what the variable tables generate.
fn stale_model_descriptions() -> Result<Vec<String>, String> {
    Ok(entries()?
        .into_iter()
        .filter(|entry| {
            let id = entry.model_identifier;
            let read = |path: PathBuf| fs::read_to_string(path).ok();
            read(model_description_path(id)).as_deref() != Some(&entry.model_description)
                || read(fmi3_model_description_path(id)).as_deref()
                    != Some(&entry.fmi3_model_description)
        })
        .map(|entry| entry.model_identifier.to_owned())
        .collect())
}

fn check() -> Result<(), String> {
    let mut problems = changelog_problems()?;
    let stale = stale_model_descriptions()?;
    if !stale.is_empty() {
        problems.push(format!(
            "modelDescription/ is stale for {}: run build-scripts/build-fmus.sh and commit the result",
            stale.join(", ")
        ));
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("\n"))
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["descriptions"] => entries().and_then(|entries| write_descriptions(&entries)),
        ["package", shared_objects, dist, assets] => package(
            Path::new(shared_objects),
            Path::new(dist),
            Path::new(assets),
        ),
        ["check"] => check(),
        _ => Err(
            "usage: fmu-build descriptions | fmu-build package <shared-object-dir> \
                  <dist-dir> <assets-dir> | fmu-build check"
                .to_owned(),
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
    fn every_fmu_version_matches_its_interface_in_the_changelog() {
        let problems = changelog_problems().expect("CHANGELOG.md readable");
        assert!(problems.is_empty(), "{}", problems.join("\n"));
    }

    #[test]
    fn committed_model_descriptions_match_the_variable_tables() {
        let stale = stale_model_descriptions().expect("CHANGELOG.md readable");
        assert!(
            stale.is_empty(),
            "modelDescription/ is stale for {stale:?}: run build-scripts/build-fmus.sh"
        );
    }
}
