//! `fmi2DoStep`, `fmi2GetReal` and `fmi2SetReal` do not allocate.
//!
//! The export layer's FMI 2.0 functions (`fmu_export::fmi2`, what `export_fmi2!` exports) are
//! called directly on each of the models, linked into this test binary, whose global
//! allocator counts the allocations of the calling thread. After initialization and one
//! warm-up step, a thousand communication steps of "set the inputs, step, read the outputs"
//! must allocate nothing. (`build-scripts/bench.sh` checks the same on the built shared
//! objects under valgrind.)

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::{CString, c_char};

use fmu_export::Model;
use fmu_export::core::unload::StaticFmu;
use fmu_export::fmi2::ffi::{
    CallbackFunctions, CallbackLogger, Component, FMI2_CO_SIMULATION, FMI2_FALSE, FMI2_TRUE, Status,
};
use fmu_export::fmi2::{self as exports, Fmu};
use quadtool_fmus::plant::QuadrotorTool;
use quadtool_fmus::rotator::ToolRotator;
use quadtool_fmus::tracker::ToolTipTracker;
use quadtool_fmus::trajectory::ToolTipTrajectory;
use quadtool_fmus::worksite::Worksite;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting the allocations (and reallocations) of each thread.
struct Counting;

// SAFETY: forwards to `System`; the counter is a thread-local `Cell` with a const
// initializer, which neither allocates nor recurses.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, pointer: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded.
        unsafe { System.realloc(pointer, layout, size) }
    }
    unsafe fn dealloc(&self, pointer: *mut u8, layout: Layout) {
        // SAFETY: forwarded.
        unsafe { System.dealloc(pointer, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// One model's instance, driven through the exported functions.
struct Driven<M: Model> {
    fmu: &'static StaticFmu<Fmu<M>>,
    c: Component,
    _sink: Box<fmu_host::LogSink>,
}

fn logger() -> CallbackLogger {
    // SAFETY: fmu-host's C logger has the FMI logger's C signature; the status argument is
    // a C `int` there and the layer's `#[repr(C)]` `Status` enum here, passed the same way.
    Some(unsafe {
        std::mem::transmute::<
            unsafe extern "C" fn(
                *mut std::ffi::c_void,
                *const c_char,
                i32,
                *const c_char,
                *const c_char,
                ...
            ),
            unsafe extern "C" fn(
                *mut std::ffi::c_void,
                *const c_char,
                Status,
                *const c_char,
                *const c_char,
                ...
            ),
        >(fmu_host::ffi::fmu_host_logger)
    })
}

impl<M: Model> Driven<M> {
    fn new(fmu: &'static StaticFmu<Fmu<M>>, reals: &[(&str, f64)]) -> Self {
        let sink = fmu_host::LogSink::new();
        let callbacks = CallbackFunctions {
            logger: logger(),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: sink.environment(),
        };
        let guid = CString::new(fmu.description.guid.as_str()).unwrap();
        // SAFETY: live strings and callbacks; the sink outlives the instance.
        let c = unsafe {
            exports::instantiate::<M>(
                fmu,
                c"bench".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(
            !c.is_null(),
            "{}: {:?}",
            M::INFO.model_identifier,
            sink.take()
        );
        let mut driven = Driven {
            fmu,
            c,
            _sink: sink,
        };
        // SAFETY: a live component.
        unsafe {
            assert_eq!(
                exports::setup_experiment::<M>(fmu, c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
                Status::Ok
            );
            assert_eq!(exports::enter_initialization_mode::<M>(fmu, c), Status::Ok);
        }
        for (name, value) in reals {
            let vr = driven.vr(name);
            driven.set(&[vr], &[*value]);
        }
        // SAFETY: a live component.
        unsafe {
            assert!(exports::exit_initialization_mode::<M>(fmu, c) <= Status::Warning);
        }
        driven
    }

    fn vr(&self, name: &str) -> u32 {
        self.fmu
            .table
            .value_reference(name)
            .unwrap_or_else(|| panic!("{} has no {name}", M::INFO.model_identifier))
    }

    fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| self.vr(n)).collect()
    }

    fn set(&mut self, vr: &[u32], values: &[f64]) {
        // SAFETY: a live component, `vr.len()` entries behind both.
        let status = unsafe {
            exports::set_real::<M>(self.fmu, self.c, vr.as_ptr(), vr.len(), values.as_ptr())
        };
        assert_eq!(status, Status::Ok);
    }

    fn get(&mut self, vr: &[u32], values: &mut [f64]) {
        // SAFETY: a live component, `vr.len()` entries behind both.
        let status = unsafe {
            exports::get_real::<M>(self.fmu, self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        };
        assert_eq!(status, Status::Ok);
    }

    fn step(&mut self, t: f64, h: f64) {
        // SAFETY: a live component.
        let status = unsafe { exports::do_step::<M>(self.fmu, self.c, t, h, FMI2_TRUE) };
        assert_eq!(status, Status::Ok);
    }

    /// Allocations of `steps` communication steps of set inputs / step / get outputs (twice:
    /// recomputed, then clean), after one warm-up step.
    fn allocations_per_steps(
        &mut self,
        inputs: &[&str],
        input_values: &[f64],
        outputs: &[&str],
        steps: usize,
    ) -> usize {
        let (inputs, outputs) = (self.vrs(inputs), self.vrs(outputs));
        let mut values = vec![0.0; outputs.len()];
        let mut t = 0.0;
        let h = 1e-3;
        let mut cycle = |this: &mut Self, t: &mut f64| {
            this.set(&inputs, input_values);
            this.step(*t, h);
            *t += h;
            this.get(&outputs, &mut values);
            this.get(&outputs, &mut values);
            this.get(&outputs[..1], &mut values[..1]);
        };
        cycle(self, &mut t);
        let before = allocations();
        for _ in 0..steps {
            cycle(self, &mut t);
        }
        allocations() - before
    }
}

impl<M: Model> Drop for Driven<M> {
    fn drop(&mut self) {
        // SAFETY: a live component, freed once.
        unsafe { exports::free_instance::<M>(self.fmu, self.c) }
    }
}

static PLANT: StaticFmu<Fmu<QuadrotorTool>> = StaticFmu::new(Fmu::new);
static TRACKER: StaticFmu<Fmu<ToolTipTracker>> = StaticFmu::new(Fmu::new);
static ROTATOR: StaticFmu<Fmu<ToolRotator>> = StaticFmu::new(Fmu::new);
static TRAJECTORY: StaticFmu<Fmu<ToolTipTrajectory>> = StaticFmu::new(Fmu::new);
static WORKSITE: StaticFmu<Fmu<Worksite>> = StaticFmu::new(Fmu::new);

const PLANT_OUT: [&str; 18] = [
    "y[1]", "y[2]", "y[3]", "y_dot[1]", "y_dot[2]", "y_dot[3]", "R[1,1]", "R[1,2]", "R[1,3]",
    "R[2,1]", "R[2,2]", "R[2,3]", "R[3,1]", "R[3,2]", "R[3,3]", "w[1]", "w[2]", "w[3]",
];

const TRAJECTORY_OUT: [&str; 9] = [
    "y_d[1]",
    "y_d[2]",
    "y_d[3]",
    "y_d_dot[1]",
    "y_d_dot[2]",
    "y_d_dot[3]",
    "y_d_ddot[1]",
    "y_d_ddot[2]",
    "y_d_ddot[3]",
];

#[test]
fn stepping_getting_and_setting_reals_does_not_allocate() {
    let steps = 1000;
    // The counter counts: making an instance allocates it.
    let before = allocations();
    drop(Driven::new(&WORKSITE, &[]));
    assert!(
        allocations() > before,
        "the counting allocator saw no allocation"
    );
    let mut report = Vec::new();
    for max_internal_step in [1e-3, 1e-4] {
        let mut plant = Driven::new(&PLANT, &[("max_internal_step", max_internal_step)]);
        let n = plant.allocations_per_steps(
            &[
                "lambda", "tau[1]", "tau[2]", "tau[3]", "f_e[1]", "f_e[2]", "f_e[3]",
            ],
            &[9.9, 0.001, -0.002, 0.0005, 0.1, 0.0, -0.1],
            &PLANT_OUT,
            steps,
        );
        report.push((
            format!("QuadrotorTool (max_internal_step {max_internal_step})"),
            n,
        ));
    }
    let mut tracker = Driven::new(&TRACKER, &[]);
    let mut tracker_inputs: Vec<&str> = PLANT_OUT.to_vec();
    tracker_inputs.extend(TRAJECTORY_OUT);
    let mut values = vec![0.0; tracker_inputs.len()];
    for (i, v) in values.iter_mut().enumerate() {
        *v = 0.01 * i as f64;
    }
    // R = I (rows 1..3 of R at positions 6..15).
    for (k, v) in values[6..15].iter_mut().enumerate() {
        *v = if k % 4 == 0 { 1.0 } else { 0.0 };
    }
    let n = tracker.allocations_per_steps(
        &tracker_inputs,
        &values,
        &[
            "lambda", "tau[1]", "tau[2]", "tau[3]", "e[1]", "e[2]", "e[3]",
        ],
        steps,
    );
    report.push(("ToolTipTracker".to_owned(), n));
    let mut rotator = Driven::new(&ROTATOR, &[]);
    let n = rotator.allocations_per_steps(
        &["w[1]", "w[2]", "w[3]", "f_e[1]", "f_e[2]", "f_e[3]"],
        &[0.1, -0.1, 0.05, 1.0, 2.0, -3.0],
        &["lambda", "tau[1]", "tau[2]", "tau[3]", "theta", "theta_d"],
        steps,
    );
    report.push(("ToolRotator".to_owned(), n));
    let mut trajectory = Driven::new(&TRAJECTORY, &[]);
    let n = trajectory.allocations_per_steps(&[], &[], &TRAJECTORY_OUT, steps);
    report.push(("ToolTipTrajectory".to_owned(), n));
    let mut worksite = Driven::new(&WORKSITE, &[]);
    let n = worksite.allocations_per_steps(
        &[
            "y[1]", "y[2]", "y[3]", "y_dot[1]", "y_dot[2]", "y_dot[3]", "w[1]",
        ],
        &[0.01, -0.02, 0.003, 0.1, 0.0, -0.1, 0.2],
        &[
            "f_e[1]", "f_e[2]", "f_e[3]", "tau_e[1]", "tau_e[2]", "tau_e[3]",
        ],
        steps,
    );
    report.push(("Worksite".to_owned(), n));
    for (fmu, n) in &report {
        println!(
            "{fmu}: {n} allocations in {steps} steps of fmi2SetReal + fmi2DoStep + 3 fmi2GetReal"
        );
    }
    assert!(report.iter().all(|(_, n)| *n == 0), "{report:?}");
}
