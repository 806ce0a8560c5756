//! The `ToolTipTracker` FMU: the FMI 2.0 and FMI 3.0 Co-Simulation functions over [`quadtool_fmus::tracker::ToolTipTracker`].
#![allow(non_snake_case)]

fmi2_export::export_fmu!(quadtool_fmus::tracker::ToolTipTracker);
fmi2_export::export_fmi3!(quadtool_fmus::tracker::ToolTipTracker);
