//! Section "threads": N independent tracking scenarios on N threads, beside the machine's
//! own scaling (the compute floor's RK4 loop on as many threads).

use std::hint::black_box;
use std::sync::Barrier;
use std::time::Instant;

use fmu_host::sim::FmuSet;
use quadtool_bench::floor;
use quadtool_bench::stats::Summary;

use crate::fmus::Fmus;
use crate::measure::Rows;
use crate::scenario::{LONG_RUN_SWING_DAMPING, tracking};
use crate::{Effort, H};

const SECTION: &str = "threads";

/// Steps per second of `threads` runs of `steps` steps, one per thread: each thread makes
/// its run with `prepare` (untimed), then all start together.
fn throughput<R: FnOnce()>(
    threads: usize,
    steps: usize,
    prepare: impl Fn(usize) -> R + Sync,
) -> f64 {
    let barrier = Barrier::new(threads + 1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                let (barrier, prepare) = (&barrier, &prepare);
                scope.spawn(move || {
                    let run = prepare(k);
                    barrier.wait();
                    run();
                    Instant::now()
                })
            })
            .collect();
        barrier.wait();
        let start = Instant::now();
        let end = handles
            .into_iter()
            .map(|h| h.join().expect("thread"))
            .max()
            .expect("threads");
        (threads * steps) as f64 / (end - start).as_secs_f64()
    })
}

/// Steps per second of `threads` tracking scenarios of `steps` steps.
fn tracking_throughput(fmus: &FmuSet, threads: usize, steps: usize) -> f64 {
    throughput(threads, steps, |k| {
        let mut scenario = tracking(fmus, &format!("thread{k}"), LONG_RUN_SWING_DAMPING);
        move || scenario.advance(steps)
    })
}

/// RK4 steps per second of the compute floor on `threads` threads, `steps` each.
fn floor_throughput(threads: usize, steps: usize) -> f64 {
    throughput(threads, steps, |_| {
        let f = floor::Plant::new(9.81, [0.0; 3], [0.0; 3], [0.0; 3]);
        let mut state = floor::initial_state();
        move || {
            for _ in 0..steps {
                state = f.rk4_step(black_box(&state), H);
            }
            black_box(state);
        }
    })
}

/// 100 s each (swing damping on, as for the long runs) so that a run is long against the
/// scheduler's time slices.
pub fn section(fmus: &Fmus, effort: Effort, rows: &mut Rows) {
    let real = fmus.tracking_set(false);
    let thread_steps = 100_000usize;
    // The thread counts take turns within each repetition, so that a change of the machine's
    // load hits all of them alike; the speed-up is the median of the per-repetition ratios.
    // The machine's own scaling is measured alongside: the compute floor's RK4 loop (no FMI,
    // no memory traffic) on the same thread counts, in the same repetitions.
    let counts = [1usize, 2, 4, 8];
    let mut throughputs = vec![Vec::new(); counts.len()];
    let mut machine = vec![Vec::new(); counts.len()];
    for _ in 0..effort.scenario_runs.min(5) {
        for (k, &threads) in counts.iter().enumerate() {
            throughputs[k].push(tracking_throughput(&real, threads, thread_steps));
            machine[k].push(floor_throughput(threads, 4 * thread_steps));
        }
    }
    let paired = |runs: &[f64], one: &[f64]| -> Summary {
        Summary::of(
            &runs
                .iter()
                .zip(one)
                .map(|(n, one)| n / one)
                .collect::<Vec<_>>(),
        )
    };
    for (k, &threads) in counts.iter().enumerate() {
        rows.summary(
            SECTION,
            &format!("{threads} thread(s), one 100 s tracking scenario each: throughput"),
            "steps/s",
            Summary::of(&throughputs[k]),
        );
        if threads == 1 {
            continue;
        }
        let speedup = paired(&throughputs[k], &throughputs[0]);
        let what = format!("{threads} threads: throughput / 1 thread (paired by repetition)");
        if threads == 2 {
            rows.target(
                SECTION,
                &what,
                "x",
                speedup,
                ">= 1.8x",
                speedup.median >= 1.8,
            );
        } else {
            rows.summary(SECTION, &what, "x", speedup);
        }
        rows.summary(
            SECTION,
            &format!(
                "{threads} threads, the machine itself: compute-floor RK4 loop, throughput / 1 thread"
            ),
            "x",
            paired(&machine[k], &machine[0]),
        );
    }
}
