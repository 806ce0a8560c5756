//! The `RotorMixer` FMU: the FMI 2.0 and FMI 3.0 Co-Simulation functions over [`quadtool_fmus::rotor_mixer::RotorMixer`].
#![allow(non_snake_case)]

fmu_export::export_fmi2!(quadtool_fmus::rotor_mixer::RotorMixer);
fmu_export::export_fmi3!(quadtool_fmus::rotor_mixer::RotorMixer);
