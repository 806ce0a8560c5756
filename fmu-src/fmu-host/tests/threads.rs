//! Many instances on many threads: 64 instances of the six FMUs spread over 8 threads give
//! results bit-identical to running them one after another.

use std::sync::{Arc, Barrier};
use std::time::Instant;

use fmu_host::sim::{SoloRun, Trajectory};
use fmu_host::testing::*;
use fmu_host::{FMU_IDS, Fmu, Instance, Status};

const INSTANCES: usize = 64;
const THREADS: usize = 8;

fn variant(k: usize) -> (Arc<Fmu>, u64) {
    (fmu(FMU_IDS[k % FMU_IDS.len()]), 1000 + k as u64)
}

fn steps() -> usize {
    scaled(2000, 40)
}

fn one_after_another() -> Vec<Trajectory> {
    (0..INSTANCES)
        .map(|k| {
            let (fmu, seed) = variant(k);
            SoloRun::new(&fmu, &format!("seq-{k}"), seed, steps(), H).run()
        })
        .collect()
}

/// Each thread makes its 8 instances itself and steps them round-robin, all threads
/// starting together.
fn on_threads() -> Vec<Trajectory> {
    let barrier = Arc::new(Barrier::new(THREADS));
    let mut results: Vec<Option<Trajectory>> = vec![None; INSTANCES];
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|thread| {
                let barrier = barrier.clone();
                scope.spawn(move || {
                    let mine: Vec<usize> = (thread..INSTANCES).step_by(THREADS).collect();
                    barrier.wait();
                    let mut runs: Vec<(usize, SoloRun)> = mine
                        .iter()
                        .map(|&k| {
                            let (fmu, seed) = variant(k);
                            (k, SoloRun::new(&fmu, &format!("thr-{k}"), seed, steps(), H))
                        })
                        .collect();
                    loop {
                        let mut any = false;
                        for (_, run) in &mut runs {
                            any |= run.step();
                        }
                        if !any {
                            break;
                        }
                    }
                    runs.into_iter()
                        .map(|(k, run)| (k, run.trajectory.clone()))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            for (k, t) in h.join().expect("a worker panicked") {
                results[k] = Some(t);
            }
        }
    });
    results
        .into_iter()
        .map(|t| t.expect("every instance ran"))
        .collect()
}

#[test]
fn sixty_four_instances_on_eight_threads_match_one_after_another_bit_for_bit() {
    let t0 = Instant::now();
    let sequential = one_after_another();
    let t_seq = t0.elapsed();
    let t1 = Instant::now();
    let threaded = on_threads();
    let t_thr = t1.elapsed();
    let samples: usize = sequential.iter().map(|t| t.samples.len()).sum();
    for (k, (a, b)) in sequential.iter().zip(&threaded).enumerate() {
        assert!(
            a.bit_identical(b),
            "instance {k} ({}) differs between the sequential and the threaded run",
            FMU_IDS[k % FMU_IDS.len()]
        );
        assert_eq!(a.hash(), b.hash());
    }
    // Distinct seeds give distinct runs: the comparison is not between empty trajectories.
    assert_ne!(sequential[0].hash(), sequential[FMU_IDS.len()].hash());
    println!(
        "{INSTANCES} instances ({} per FMU) x {} steps of 1 ms on {THREADS} threads: {samples} output samples bit-identical \
         to the sequential run; {} fmi2DoStep calls (each with an fmi2SetReal and an fmi2GetReal); sequential {:.2} s, threaded {:.2} s",
        INSTANCES / FMU_IDS.len(),
        steps(),
        INSTANCES * steps(),
        t_seq.as_secs_f64(),
        t_thr.as_secs_f64()
    );
}

/// Instances made on one thread, moved to others for stepping and back for freeing.
#[test]
fn instances_move_between_threads() {
    let fmus = fmus();
    let mut instances: Vec<Instance> = fmus.iter().map(|f| ready(f, "mover")).collect();
    let reference: Vec<Vec<f64>> = fmus
        .iter()
        .map(|f| {
            let mut i = ready(f, "stay");
            for k in 0..scaled(200, 20) {
                assert_eq!(i.do_step(k as f64 * H, H), Status::Ok);
            }
            i.reals(&fmu_host::sim::outputs(f).0)
        })
        .collect();
    for round in 0..4 {
        instances = std::thread::scope(|scope| {
            let handles: Vec<_> = instances
                .into_iter()
                .map(|mut i| {
                    scope.spawn(move || {
                        let n = scaled(50, 5);
                        for k in round * n..(round + 1) * n {
                            assert_eq!(i.do_step(k as f64 * H, H), Status::Ok);
                        }
                        i
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
    }
    for ((i, f), want) in instances.iter_mut().zip(fmus).zip(reference) {
        let got = i.reals(&fmu_host::sim::outputs(f).0);
        assert!(
            got.iter()
                .zip(&want)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{}",
            f.id
        );
    }
}
