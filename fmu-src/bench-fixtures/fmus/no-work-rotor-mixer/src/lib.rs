//! Benchmark fixture `NoWorkRotorMixer`: the FMI 2.0 CS functions over [`bench_fixtures::NoWorkRotorMixer`].
#![allow(non_snake_case)]

fmu_export::export_fmi2!(bench_fixtures::NoWorkRotorMixer);
