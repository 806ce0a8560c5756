//! The registry (`fmu-src/fmus.txt`) and the workspace agree: every registered FMU has its
//! crate, its committed modelDescription files and its no-work bench fixture, and nothing
//! is built, packaged or committed that is not registered.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use fmu_registry::{FMUS, Fmu, TABLE_PATH, table};

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A crate of `fmu-src/fmus/` or `fmu-src/bench-fixtures/fmus/`: its directory, its
/// `[lib]` name and its `src/lib.rs`.
struct Crate {
    directory: PathBuf,
    lib_name: Option<String>,
    source: String,
}

/// The `name = "…"` of each section of a Cargo.toml, by section header.
fn names(manifest: &str) -> BTreeMap<String, String> {
    let mut section = String::new();
    let mut names = BTreeMap::new();
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            section = line.to_owned();
        } else if let Some(value) = line.strip_prefix("name")
            && let Some(value) = value.trim_start().strip_prefix('=')
        {
            names.insert(section.clone(), value.trim().trim_matches('"').to_owned());
        }
    }
    names
}

/// The crates under `directory`, by cargo package name.
fn crates(directory: &str) -> BTreeMap<String, Crate> {
    let directory = workspace_root().join(directory);
    let mut crates = BTreeMap::new();
    for entry in fs::read_dir(&directory).unwrap_or_else(|e| panic!("{}: {e}", directory.display()))
    {
        let path = entry.expect("a directory entry").path();
        let manifest = path.join("Cargo.toml");
        let Ok(text) = fs::read_to_string(&manifest) else {
            continue;
        };
        let names = names(&text);
        let package = names
            .get("[package]")
            .unwrap_or_else(|| panic!("{}: no package name", manifest.display()))
            .clone();
        let source = fs::read_to_string(path.join("src/lib.rs")).unwrap_or_default();
        crates.insert(
            package,
            Crate {
                directory: path,
                lib_name: names.get("[lib]").cloned(),
                source,
            },
        );
    }
    crates
}

/// The file stems of the `.xml` files in `directory`.
fn xml_stems(directory: &str) -> Vec<String> {
    let directory = workspace_root().join(directory);
    let mut stems: Vec<String> = fs::read_dir(&directory)
        .unwrap_or_else(|e| panic!("{}: {e}", directory.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "xml"))
        .map(|path| path.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    stems.sort();
    stems
}

fn sorted(mut names: Vec<String>) -> Vec<String> {
    names.sort();
    names
}

#[test]
fn the_compiled_list_is_the_committed_table() {
    let text = fs::read_to_string(TABLE_PATH).expect("fmu-src/fmus.txt");
    let rows = table::parse(&text).expect("the registry parses");
    let compiled: Vec<(&str, &str, &str)> = FMUS
        .iter()
        .map(|f| (f.model_identifier, f.package, f.model))
        .collect();
    let committed: Vec<(&str, &str, &str)> = rows
        .iter()
        .map(|r| {
            (
                r.model_identifier.as_str(),
                r.package.as_str(),
                r.model.as_str(),
            )
        })
        .collect();
    assert_eq!(compiled, committed);
}

#[test]
fn every_fmu_crate_is_registered_and_exports_its_model() {
    let crates = crates("fmu-src/fmus");
    assert_eq!(
        sorted(crates.keys().cloned().collect()),
        sorted(FMUS.iter().map(|f| f.package.to_owned()).collect()),
        "the crates of fmu-src/fmus/ and the packages of fmu-src/fmus.txt differ: \
         register each FMU crate with one line in fmu-src/fmus.txt"
    );
    for fmu in FMUS {
        let krate = &crates[fmu.package];
        assert_eq!(
            krate.lib_name.as_deref(),
            Some(fmu.model_identifier),
            "{}: the [lib] name must be the model identifier (the shared object lib<Id>.so)",
            krate.directory.display()
        );
        for export in ["export_fmi2!", "export_fmi3!"] {
            assert!(
                krate.source.contains(&format!("{export}({})", fmu.model)),
                "{}/src/lib.rs must call fmu_export::{export}({}) as registered",
                krate.directory.display(),
                fmu.model
            );
        }
    }
}

#[test]
fn every_fmu_has_its_committed_model_descriptions_and_no_other_is_committed() {
    let ids = sorted(FMUS.iter().map(|f| f.model_identifier.to_owned()).collect());
    for directory in ["modelDescription", "modelDescription/fmi3"] {
        assert_eq!(
            xml_stems(directory),
            ids,
            "{directory}/ must hold <Id>.xml of each FMU of fmu-src/fmus.txt and nothing else: \
             run build-scripts/build-fmus.sh and commit the result"
        );
    }
}

#[test]
fn every_fmu_has_its_no_work_bench_fixture() {
    let crates = crates("fmu-src/bench-fixtures/fmus");
    assert_eq!(
        sorted(crates.keys().cloned().collect()),
        sorted(FMUS.iter().map(Fmu::fixture_package).collect()),
        "each FMU of fmu-src/fmus.txt needs its fixture crate no-work-<package> in \
         fmu-src/bench-fixtures/fmus/ (a copy of another with the names changed), and no other"
    );
    for fmu in FMUS {
        let krate = &crates[&fmu.fixture_package()];
        let fixture = fmu.fixture_identifier();
        assert_eq!(
            krate.lib_name.as_deref(),
            Some(fixture.as_str()),
            "{}: the [lib] name must be {fixture}",
            krate.directory.display()
        );
        assert!(
            krate
                .source
                .contains(&format!("export_fmi2!(bench_fixtures::{fixture})")),
            "{}/src/lib.rs must call fmu_export::export_fmi2!(bench_fixtures::{fixture})",
            krate.directory.display()
        );
    }
}

#[test]
fn a_bad_line_is_refused_with_its_number() {
    let error = table::parse("A a-fmu m::A\nB b-fmu\n").unwrap_err();
    assert!(error.starts_with("line 2: 2 columns"), "{error}");
    let error = table::parse("A a-fmu m::A\nA c-fmu m::C\n").unwrap_err();
    assert!(
        error.contains("line 2") && error.contains("already registered"),
        "{error}"
    );
    let error = table::parse("A A_fmu m::A\n").unwrap_err();
    assert!(error.contains("package \"A_fmu\""), "{error}");
    let error = table::parse("# only a comment\n").unwrap_err();
    assert_eq!(error, "no FMU registered");
    assert_eq!(
        table::snake_case("ToolTipTrajectory"),
        "tool_tip_trajectory"
    );
}
