//! The FMU registry: the table `fmu-src/fmus.txt`, one FMU a line, as Rust data.
//!
//! The table is the one place where an FMU is registered. The shell scripts and the Python
//! scenario code read the text; the Rust crates read it through this crate, whose build
//! script turns it into [`FMUS`], [`MODEL_IDENTIFIERS`] and the macro [`for_each_fmu!`]
//! (one item per FMU: the packager's entries, the host's fuzz tests, the bench fixtures).
//! The crate has no dependencies, so the test host (`fmu-host`) stays independent of the
//! export layer.
//!
//! Naming conventions that follow from a line `<Id> <package> <model>`:
//! - the FMU's crate is `<package>` in `fmu-src/fmus/`, its `[lib]` name `<Id>`;
//! - its modelDescription is `modelDescription/<Id>.xml` and `modelDescription/fmi3/<Id>.xml`;
//! - its no-work bench fixture is the model `bench_fixtures::NoWork<Id>`, exported by the
//!   crate `no-work-<package>` in `fmu-src/bench-fixtures/fmus/` with `[lib]` name `NoWork<Id>`.

pub mod table;

/// One registered FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fmu {
    /// The modelIdentifier: `dist/<Id>.fmu`, the shared object `lib<Id>.so`.
    pub model_identifier: &'static str,
    /// The cargo package of its crate in `fmu-src/fmus/`.
    pub package: &'static str,
    /// The Rust type path of the model it exports.
    pub model: &'static str,
}

/// A fixture's model identifier is this prefix and the FMU's.
pub const FIXTURE_PREFIX: &str = "NoWork";

impl Fmu {
    /// The model identifier of its no-work bench fixture, `NoWork<Id>`.
    pub fn fixture_identifier(&self) -> String {
        format!("{FIXTURE_PREFIX}{}", self.model_identifier)
    }

    /// The cargo package of its no-work bench fixture, `no-work-<package>`.
    pub fn fixture_package(&self) -> String {
        format!("no-work-{}", self.package)
    }
}

/// The registry table as committed, `fmu-src/fmus.txt`.
pub const TABLE_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../fmus.txt");

include!(concat!(env!("OUT_DIR"), "/registry.rs"));
