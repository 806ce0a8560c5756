//! The FMUs checked with the crates of the rust-fmi project, an importer this project did not
//! write: `tests/fmi_import.rs` imports and runs every `dist/*.fmu` with the `fmi` crate, and
//! `tests/c_abi.rs` proves the export layer's C types against `fmi-sys`, the bindgen
//! translation of the official FMI 2.0 and FMI 3.0 headers. Both crates are dev-dependencies
//! of this crate only, so that nothing of them reaches the shipped shared objects. The library
//! itself is empty.
