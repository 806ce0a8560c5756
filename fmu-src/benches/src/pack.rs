//! Packages the no-work fixture FMUs into a benchmark-only directory (never `dist/`).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;

/// `lib<Id>.so` as cargo builds the fixture crates.
pub fn library_path(shared_objects: &Path, id: &str) -> PathBuf {
    shared_objects.join(format!("lib{id}.so"))
}

/// Writes `<out>/<Id>.fmu` for every fixture from `<shared_objects>/lib<Id>.so`; returns the
/// paths written.
pub fn package_fixtures(shared_objects: &Path, out: &Path) -> Result<Vec<PathBuf>, String> {
    fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut written = Vec::new();
    for (id, xml) in bench_fixtures::model_descriptions() {
        let library = library_path(shared_objects, id);
        let binary = fs::read(&library).map_err(|e| {
            format!(
                "cannot read {} ({e}): build the fixtures first (cargo build --release -p no-work-…-fmu)",
                library.display()
            )
        })?;
        let path = out.join(format!("{id}.fmu"));
        let file = fs::File::create(&path)
            .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        let mut zip = zip::ZipWriter::new(file);
        let options = SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(zip::DateTime::default());
        let documentation = format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{id}</title></head>\
             <body><h1>{id}</h1><p>A benchmark fixture of the quadtool project: the variables of one of \
             its FMUs and none of its equations.</p></body></html>\n"
        );
        let members: [(String, &[u8], u32); 3] = [
            ("modelDescription.xml".to_owned(), xml.as_bytes(), 0o644),
            (format!("binaries/linux64/{id}.so"), &binary, 0o755),
            (
                "documentation/index.html".to_owned(),
                documentation.as_bytes(),
                0o644,
            ),
        ];
        for (name, bytes, mode) in members {
            zip.start_file(name.as_str(), options.unix_permissions(mode))
                .map_err(|e| format!("{}: {e}", path.display()))?;
            zip.write_all(bytes)
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        zip.finish()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}
