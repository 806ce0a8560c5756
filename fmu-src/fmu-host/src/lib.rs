//! `fmu-host`: a minimal FMI 2.0 and FMI 3.0 importer (Co-Simulation and Model Exchange) for
//! this project's tests, fuzzing and benchmarks.
//!
//! It `dlopen`s a built FMU shared object ([`library`]), resolves its FMI 2.0 functions
//! (and through `fmi-sys` its FMI 3.0 ones, [`fmi3`]) as typed raw C function pointers (so
//! that misuse is possible on purpose: NULL pointers, wrong states, random arguments),
//! captures each instance's log lines through a C logger ([`log`], `src/logger.c`: FMI 2.0's
//! logger is variadic, which stable Rust cannot define), and offers a thin convenience wrapper ([`instance`]), the project's workloads ([`sim`]), a
//! call-sequence fuzzer with a model of the FMI state machine ([`fuzz`]) and helpers for the
//! serialized state format ([`state_bytes`]), and support for tests over the built FMUs
//! ([`testing`]).
//!
//! Every `unsafe` block carries a `// SAFETY:` comment.

pub mod calls;
pub mod ffi;
pub mod fmi3;
pub mod fmu;
pub mod fuzz;
pub mod instance;
pub mod library;
pub mod log;
pub mod model_description;
pub mod prng;
pub mod sim;
pub mod state_bytes;
pub mod testing;

pub use ffi::Status;
pub use fmu::{FMU_IDS, Fmu};
pub use instance::Instance;
pub use log::{LogLine, LogSink};

/// A command-line tool's exit on a usage or setup error: prints `message` to stderr and
/// gives exit code 2 (the project's tools use 1 for a failed run).
pub fn usage_error(message: impl std::fmt::Display) -> std::process::ExitCode {
    eprintln!("{message}");
    std::process::ExitCode::from(2)
}
