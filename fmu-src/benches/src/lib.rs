//! Benchmarks of the quadtool FMUs (`build-scripts/bench.sh` runs them all).
//!
//! - `benches/model_core.rs`: criterion benches of the model core (plant right-hand side, one
//!   RK4 step, the tracker and rotator laws) and of the compute floor;
//! - `src/bin/quadtool-bench/`: the native benchmark driver. It `dlopen`s the built shared
//!   objects (through the project's importer, `fmu-host`) and times `fmi2DoStep`,
//!   `fmi2GetReal`/`fmi2SetReal`, the tracking scenario, threads and memory, against the
//!   no-work fixture FMUs of `bench-fixtures` and the compute floor of [`floor`], in one run;
//!   it also packages the fixtures (`pack`);
//! - `tests/no_alloc.rs`: `fmi2DoStep`, `fmi2GetReal` and `fmi2SetReal` do not allocate.

pub mod floor;
pub mod pack;
pub mod stats;
