//! Generates `$OUT_DIR/registry.rs` from the registry table `fmu-src/fmus.txt`.

use std::fmt::Write as _;
use std::path::PathBuf;

#[path = "src/table.rs"]
mod table;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let path = manifest.join("../fmus.txt");
    println!("cargo:rerun-if-changed={}", path.display());
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read the FMU registry {}: {e}", path.display()));
    let rows =
        table::parse(&text).unwrap_or_else(|e| panic!("the FMU registry {}: {e}", path.display()));

    let mut out = String::new();
    let n = rows.len();
    writeln!(out, "/// The registered FMUs, in the order of the table.").unwrap();
    writeln!(out, "pub const FMUS: [Fmu; {n}] = [").unwrap();
    for row in &rows {
        writeln!(
            out,
            "    Fmu {{ model_identifier: {:?}, package: {:?}, model: {:?} }},",
            row.model_identifier, row.package, row.model
        )
        .unwrap();
    }
    writeln!(out, "];").unwrap();
    writeln!(out, "/// The model identifiers of [`FMUS`], in its order.").unwrap();
    writeln!(out, "pub const MODEL_IDENTIFIERS: [&str; {n}] = [").unwrap();
    for row in &rows {
        writeln!(out, "    {:?},", row.model_identifier).unwrap();
    }
    writeln!(out, "];").unwrap();
    writeln!(
        out,
        "/// Calls macro `$callback` once, with every registered FMU in the order of the table as\n\
         /// `<model identifier> <fixture identifier> <snake_case name> <model type>;` (identifiers\n\
         /// and a type path), so that a crate can declare one item per FMU.\n\
         #[macro_export]\n\
         macro_rules! for_each_fmu {{\n    ($callback:ident) => {{\n        $callback! {{"
    )
    .unwrap();
    for row in &rows {
        writeln!(
            out,
            // NoWork: `fmu_registry::FIXTURE_PREFIX`.
            "            {id} NoWork{id} {snake} {model};",
            id = row.model_identifier,
            snake = table::snake_case(&row.model_identifier),
            model = row.model
        )
        .unwrap();
    }
    writeln!(out, "        }}\n    }};\n}}").unwrap();

    let target =
        PathBuf::from(std::env::var_os("OUT_DIR").expect("set by cargo")).join("registry.rs");
    std::fs::write(&target, out)
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", target.display()));
}
