//! Instantiate/free cycles and full simulations, the workload that
//! `build-scripts/valgrind.sh` runs under memcheck (no error, no definitely lost byte).
//! Natively they are a quick check that nothing grows without bound.

use std::ffi::CString;
use std::ptr;

use fmu_host::log::LogSink;
use fmu_host::sim::{self, Scenario};
use fmu_host::testing::*;
use fmu_host::{Instance, Status};

/// 10^4 instantiate/free cycles per FMU (also under valgrind), every 16th through a
/// whole life: initialize, step, save, serialize, deserialize, restore, free states; and
/// refused instantiations (which allocate a logger for the refusal) in between.
#[test]
fn ten_thousand_instantiate_free_cycles_per_fmu() {
    let cycles = 10_000;
    for fmu in fmus() {
        let wrong = CString::new("{wrong}").unwrap();
        for k in 0..cycles {
            let mut i = Instance::expect(fmu, "cycle");
            if k % 16 == 0 {
                assert_eq!(i.initialize(0.0, |_| Status::Ok), Status::Ok);
                assert_eq!(i.do_step(0.0, H), Status::Ok);
                let (_, mut s) = i.get_state(ptr::null_mut());
                let bytes = i.serialize(s).unwrap();
                let (st, mut d) = i.deserialize(&bytes, ptr::null_mut());
                assert_eq!(st, Status::Ok);
                assert_eq!(i.set_state(d), Status::Ok);
                assert_eq!(i.free_state(&mut d), Status::Ok);
                // One left for fmi2FreeInstance to free.
                let _ = &mut s;
                // An error path: its message is built and logged.
                assert_eq!(i.do_step(5.0, H), Status::Error);
                assert_eq!(i.log().len(), 1);
            }
            if k % 8 == 0 {
                let sink = LogSink::new();
                let callbacks = sink.callbacks(false);
                // SAFETY: live strings and callback table.
                let c = unsafe {
                    (fmu.library.f.instantiate)(
                        c"x".as_ptr(),
                        1,
                        wrong.as_ptr(),
                        ptr::null(),
                        &callbacks,
                        0,
                        0,
                    )
                };
                assert!(c.is_null());
                assert_eq!(sink.take().len(), 1);
            }
            drop(i);
        }
    }
}

/// The paper's closed loops, whole (shortened under valgrind).
#[test]
fn full_simulations() {
    let set = sim::fmu_set(fmus());
    let steps = scaled(5000, 2000);
    for scenario in Scenario::ALL {
        let t = sim::closed_loop(scenario, &set, steps, "full");
        assert!(!t.samples.is_empty());
        assert!(t.samples.iter().all(|v| v.is_finite()), "{scenario:?}");
    }
    for fmu in fmus() {
        let t = sim::solo(fmu, 5, steps);
        assert_eq!(t.statuses.len(), steps);
    }
}

/// A planted leak: an instance that is never freed, which memcheck must report as definitely
/// lost. `build-scripts/valgrind.sh` runs it under memcheck (`--ignored`, with
/// `FMI2_HOST_PLANT_LEAK=1`) and fails unless memcheck reports the block that
/// fmi2Instantiate allocated; without the variable it refuses to run.
#[test]
#[ignore = "plants a leak for memcheck: build-scripts/valgrind.sh runs it with FMI2_HOST_PLANT_LEAK=1"]
fn planted_leak_when_asked() {
    assert!(
        std::env::var_os("FMI2_HOST_PLANT_LEAK").is_some_and(|v| v == "1"),
        "this test only plants a leak for memcheck to find: run it through build-scripts/valgrind.sh \
         (FMI2_HOST_PLANT_LEAK=1 under valgrind)"
    );
    let i = Instance::expect(&fmus()[0], "leaked");
    // Never freed: the instance (allocated by the FMU) and its sink are lost.
    let component = i.raw() as usize;
    std::mem::forget(i);
    assert_ne!(component, 0);
}
