//! Packages the no-work fixture FMUs into a benchmark-only directory (never `dist/`), with
//! the packager of the shipped FMUs (`fmu-build`).

use std::fs;
use std::path::{Path, PathBuf};

/// Writes `<out>/<Id>.fmu` for every fixture from `<shared_objects>/lib<Id>.so`; returns the
/// paths written.
pub fn package_fixtures(shared_objects: &Path, out: &Path) -> Result<Vec<PathBuf>, String> {
    fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut written = Vec::new();
    for (id, xml) in bench_fixtures::model_descriptions() {
        let binary = fmu_build::read_library(
            shared_objects,
            id,
            "build the fixtures first (cargo build --release -p no-work-…-fmu)",
        )?;
        let documentation = format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{id}</title></head>\
             <body><h1>{id}</h1><p>A benchmark fixture of the quadtool project: the variables of one of \
             its FMUs and none of its equations.</p></body></html>\n"
        );
        let path = out.join(format!("{id}.fmu"));
        fmu_build::write_fmu(&path, "linux64", id, &xml, &binary, &documentation)?;
        written.push(path);
    }
    Ok(written)
}
