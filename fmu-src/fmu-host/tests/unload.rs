//! The FMUs unload cleanly. Each FMU goes through load/instantiate/step/free/unload cycles,
//! every load from a fresh copy of the file (what FMPy does for every FMU it opens, a Dask
//! worker running a sweep hundreds of times), in a child process (`unload-cycles`): after
//! every `dlclose` no mapping of the copy is left, and the resident memory the cycles add is
//! within 5 KiB per cycle of what a do-nothing C FMU (`tests/fixtures/trivial_fmu.c`) adds.
//! In one variant the last step of each cycle runs on a helper thread that exits only after
//! the unload: it must exit without a crash (nothing of the FMU runs at its exit). In a third
//! the helper thread makes the `Panicking` fixture FMU (`fmu-src/test-fixtures`, built like
//! the shipped FMUs) panic: the panic's message reaches the FMI logger, and the panic leaves
//! nothing behind either.
#![cfg(target_os = "linux")]

use std::ffi::OsStr;
use std::path::Path;

use fmu_host::FMU_IDS;
use fmu_host::fmu::{library_path, model_description_path};
use fmu_host::testing::{output_field, run_helper};

const CYCLES: u64 = 200;
/// What an FMU may add per cycle beyond the C FMU (issue 10).
const MARGIN_BYTES: i64 = 5 * 1024;

const TRIVIAL_XML: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/trivial_fmu.xml"
);
const PANICKING_XML: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../test-fixtures/panicking-fmu/modelDescription.xml"
);
const HELPER_THREAD: &[&str] = &["--helper-thread"];

/// What the cycles left: resident memory added per cycle, mappings of the copies left.
#[derive(Debug)]
struct Left {
    bytes_per_cycle: i64,
    mappings: usize,
}

/// `unload-cycles` on `binary` with `options` (see src/bin/unload-cycles.rs).
fn cycles(id: &str, binary: &Path, xml: &Path, options: &[&str]) -> Left {
    assert!(
        binary.exists(),
        "{} is missing: {}",
        binary.display(),
        fmu_host::fmu::BUILD_HINT
    );
    let cycles = CYCLES.to_string();
    let mut args = vec![
        OsStr::new(id),
        binary.as_os_str(),
        xml.as_os_str(),
        OsStr::new(&cycles),
    ];
    args.extend(options.iter().map(OsStr::new));
    let stdout = run_helper(env!("CARGO_BIN_EXE_unload-cycles"), &args);
    let field = |name: &str| -> i64 {
        output_field(&stdout, name)
            .parse()
            .unwrap_or_else(|e| panic!("{name}: {e} in {stdout:?}"))
    };
    let added_kib = field("rss_after_kib") - field("rss_before_kib");
    Left {
        bytes_per_cycle: added_kib * 1024 / CYCLES as i64,
        mappings: field("mappings_left") as usize,
    }
}

fn c_floor(options: &[&str]) -> Left {
    let floor = cycles(
        "TrivialC",
        Path::new(env!("TRIVIAL_FMU")),
        Path::new(TRIVIAL_XML),
        options,
    );
    assert_eq!(floor.mappings, 0, "the C FMU stays mapped: {floor:?}");
    floor
}

#[track_caller]
fn assert_at_the_c_floor(id: &str, left: &Left, floor: &Left) {
    println!("{id}: {left:?}; C FMU: {floor:?}");
    assert_eq!(
        left.mappings, 0,
        "{id}: mappings left after {CYCLES} cycles"
    );
    assert!(
        left.bytes_per_cycle <= floor.bytes_per_cycle + MARGIN_BYTES,
        "{id}: {} B of resident memory per load/unload cycle, the C FMU {} B (margin {MARGIN_BYTES} B)",
        left.bytes_per_cycle,
        floor.bytes_per_cycle
    );
}

fn every_fmu_unloads_to_the_c_floor(options: &[&str]) {
    let floor = c_floor(options);
    for id in FMU_IDS {
        let left = cycles(id, &library_path(id), &model_description_path(id), options);
        assert_at_the_c_floor(id, &left, &floor);
    }
}

#[test]
fn load_step_unload_cycles_leave_no_mapping_and_no_more_memory_than_a_c_fmu() {
    every_fmu_unloads_to_the_c_floor(&[]);
}

#[test]
fn a_thread_that_stepped_the_fmu_exits_after_the_unload_without_a_crash() {
    every_fmu_unloads_to_the_c_floor(HELPER_THREAD);
}

#[test]
fn a_panic_on_a_helper_thread_reaches_the_logger_and_leaves_nothing_after_the_unload() {
    let floor = c_floor(HELPER_THREAD);
    let id = "Panicking";
    let options = ["--helper-thread", "--panic-input", "trigger"];
    let left = cycles(id, &library_path(id), Path::new(PANICKING_XML), &options);
    assert_at_the_c_floor(id, &left, &floor);
}
