//! The version-free core: what an FMU is and does whatever FMI version calls it.
//!
//! - [`model`] and [`variables`]: what a model supplies, its equations and its variable table;
//! - [`instance`]: one instance, its state machine ([`machine`]) and everything it does, in
//!   safe Rust; its saved and serialized states ([`fmu_state`]);
//! - [`logging`]: the importer's logger, and [`words`], the names each front end gives the
//!   functions, states and statuses the core's log lines mention;
//! - [`boundary`]: where a C call becomes a call of an instance (the handle check, panics),
//!   and [`calls`], the bodies of the functions whose C arguments both standards share;
//! - [`description`]: what both modelDescription writers share, and the GUID fingerprint;
//! - [`unload`]: what a binary frees when the importer unloads it.
//!
//! Nothing here knows a C type of FMI 2.0 or FMI 3.0: the front ends `fmi2` and `fmi3`
//! depend on the core, never the reverse.

pub mod boundary;
pub mod calls;
pub mod description;
pub mod fmu_state;
pub mod instance;
pub mod logging;
pub mod machine;
pub mod model;
pub mod status;
pub mod unload;
pub mod variables;
pub mod words;
