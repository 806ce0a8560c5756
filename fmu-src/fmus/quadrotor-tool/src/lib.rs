//! The `QuadrotorTool` FMU: the FMI 2.0 and FMI 3.0 functions (Co-Simulation and Model
//! Exchange) over [`quadtool_fmus::plant::QuadrotorTool`].
#![allow(non_snake_case)]

fmu_export::export_fmi2!(quadtool_fmus::plant::QuadrotorTool);
fmu_export::export_fmi3!(quadtool_fmus::plant::QuadrotorTool);
