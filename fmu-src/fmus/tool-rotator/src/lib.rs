//! The `ToolRotator` FMU: the FMI 2.0 and FMI 3.0 Co-Simulation functions over [`quadtool_fmus::rotator::ToolRotator`].
#![allow(non_snake_case)]

fmu_export::export_fmi2!(quadtool_fmus::rotator::ToolRotator);
fmu_export::export_fmi3!(quadtool_fmus::rotator::ToolRotator);
