//! Benchmark fixture `NoWorkToolTipTrajectory`: the FMI 2.0 CS functions over [`bench_fixtures::NoWorkToolTipTrajectory`].
#![allow(non_snake_case)]

fmi2_export::export_fmu!(bench_fixtures::NoWorkToolTipTrajectory);
