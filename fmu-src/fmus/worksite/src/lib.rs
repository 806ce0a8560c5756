//! The `Worksite` FMU: the FMI 2.0 and FMI 3.0 Co-Simulation functions over [`quadtool_fmus::worksite::Worksite`].
#![allow(non_snake_case)]

fmi2_export::export_fmu!(quadtool_fmus::worksite::Worksite);
fmi2_export::export_fmi3!(quadtool_fmus::worksite::Worksite);
