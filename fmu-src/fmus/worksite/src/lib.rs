//! The `Worksite` FMU: the FMI 2.0 Co-Simulation functions over [`quadtool_fmus::worksite::Worksite`].
#![allow(non_snake_case)]

fmi2_export::export_fmu!(quadtool_fmus::worksite::Worksite);
