//! The FMI faces of the quadtool models. Each module is one FMU: a struct holding the
//! model core's parameters, inputs and state, its variable table (names, units and
//! descriptions) and the [`fmu_export::Model`] impl that calls the core.
//! No FMI glue lives here and no physics: those are `fmu-export` and `quadtool-core`.

#[macro_use]
mod common;

pub mod plant;
pub mod rotator;
pub mod rotor_mixer;
pub mod tracker;
pub mod trajectory;
pub mod worksite;
