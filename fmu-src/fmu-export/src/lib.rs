//! The FMI export layer: one version-free core and two front ends of equal standing.
//!
//! A model implements [`Model`] (its variable table and equations, no C in sight); in a
//! `cdylib` crate whose library name is the model identifier, `fmu_export::export_fmi2!(M);`
//! exports the FMI 2.0 functions for it and `fmu_export::export_fmi3!(M);` the FMI 3.0 ones
//! (one binary may serve both).
//!
//! - [`core`]: the model trait, the variable table, the instance and its state machine,
//!   FMU states, logging, the C boundary and the unload hook: everything that does not
//!   depend on the FMI version;
//! - [`fmi2`] and [`fmi3`]: each front end's C types, its exported functions (one plain
//!   function per C function: state check and arguments, then one method of the instance)
//!   and its modelDescription writer. Each depends on the core only.
//!
//! `unsafe` code lives in this crate where raw pointers become slices and strings and at
//! the C entry points, each block with the reason it is sound.

pub mod core;
pub mod fmi2;
pub mod fmi3;

pub use self::core::model::{
    ContinuousState, DefaultExperiment, DirectionalDerivative, Model, ModelExchange, ModelInfo,
    StepOutcome,
};
pub use self::core::variables::{self, Declaration, Dependencies, Shape, VariableTable};
