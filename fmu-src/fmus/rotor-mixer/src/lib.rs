//! The `RotorMixer` FMU: the FMI 2.0 Co-Simulation functions over [`quadtool_fmus::rotor_mixer::RotorMixer`].
#![allow(non_snake_case)]

fmi2_export::export_fmu!(quadtool_fmus::rotor_mixer::RotorMixer);
