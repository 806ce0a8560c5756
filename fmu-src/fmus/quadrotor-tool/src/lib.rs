//! The `QuadrotorTool` FMU: the FMI 2.0 and FMI 3.0 Co-Simulation functions over [`quadtool_fmus::plant::QuadrotorTool`].
#![allow(non_snake_case)]

fmi2_export::export_fmu!(quadtool_fmus::plant::QuadrotorTool);
fmi2_export::export_fmi3!(quadtool_fmus::plant::QuadrotorTool);
