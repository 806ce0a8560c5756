//! Several FMU binaries in one process: different FMUs, and two copies of the same FMU
//! (the file copied to two paths, so the loader maps it twice), opened with RTLD_LOCAL and
//! with RTLD_GLOBAL. None interferes with another: each gives the results it gives alone,
//! alone meaning in a process of its own (the `sim` binary).

use std::sync::Arc;

use fmu_host::fmu::{copy_library, temp_dir};
use fmu_host::library::LoadMode;
use fmu_host::sim::{self, FmuSet, Scenario, SoloRun};
use fmu_host::testing::*;
use fmu_host::{FMU_IDS, Fmu, Status};

fn steps() -> usize {
    scaled(1000, 40)
}

/// The hash a workload has in a process of its own.
fn alone(args: &[&str]) -> u64 {
    let text = run_helper(env!("CARGO_BIN_EXE_sim"), args);
    u64::from_str_radix(output_field(&text, "hash"), 16).expect("hex")
}

fn solo_alone(id: &str, seed: u64) -> u64 {
    alone(&[
        "solo",
        id,
        "--seed",
        &seed.to_string(),
        "--steps",
        &steps().to_string(),
    ])
}

/// Two copies of each FMU, loaded with `mode`, stepped interleaved with the original.
fn copies_do_not_interfere(mode: LoadMode) {
    let dir = temp_dir(&format!("copies-{mode:?}"));
    for (k, id) in FMU_IDS.iter().enumerate() {
        let original = fmu(id);
        let a = Fmu::load_from(id, &copy_library(id, &dir.join("a")).unwrap(), mode).unwrap();
        let b = Fmu::load_from(id, &copy_library(id, &dir.join("b")).unwrap(), mode).unwrap();
        let addresses = [
            original.library.do_step_address(),
            a.library.do_step_address(),
            b.library.do_step_address(),
        ];
        assert!(
            addresses[0] != addresses[1]
                && addresses[1] != addresses[2]
                && addresses[0] != addresses[2],
            "{id}: the copies were not mapped separately: {addresses:x?}"
        );
        let seed = 7 + k as u64;
        let mut runs: Vec<SoloRun> = [&original, &a, &b]
            .iter()
            .enumerate()
            .map(|(n, f)| SoloRun::new(f, &format!("copy{n}"), seed, steps(), H))
            .collect();
        while runs.iter_mut().fold(false, |any, r| r.step() | any) {}
        let hashes: Vec<u64> = runs.iter().map(|r| r.trajectory.hash()).collect();
        let reference = solo_alone(id, seed);
        assert!(
            hashes.iter().all(|&h| h == reference),
            "{id} ({mode:?}): original and copies {hashes:x?}, alone {reference:x}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn two_copies_of_each_fmu_loaded_locally_do_not_interfere() {
    copies_do_not_interfere(LoadMode::Local);
}

#[test]
fn two_copies_of_each_fmu_loaded_globally_do_not_interfere() {
    copies_do_not_interfere(LoadMode::Global);
}

/// The closed loops from different FMUs in one process, one of them from copies loaded
/// with RTLD_GLOBAL, run interleaved: each as alone.
#[test]
fn different_fmus_and_global_copies_in_one_closed_loop_give_the_results_of_a_process_of_their_own()
{
    let dir = temp_dir("global-loop");
    let global: FmuSet = FMU_IDS
        .iter()
        .map(|id| {
            let path = copy_library(id, &dir.join("g")).unwrap();
            (
                id.to_string(),
                Fmu::load_from(id, &path, LoadMode::Global).unwrap(),
            )
        })
        .collect();
    let local: FmuSet = sim::fmu_set(fmus());
    for scenario in Scenario::ALL {
        let n = steps();
        let want = alone(&[scenario.name(), "--steps", &n.to_string()]);
        let from_local = sim::closed_loop(scenario, &local, n, "local");
        let from_global = sim::closed_loop(scenario, &global, n, "global");
        assert_eq!(from_local.hash(), want, "{scenario:?} from the originals");
        assert_eq!(
            from_global.hash(),
            want,
            "{scenario:?} from RTLD_GLOBAL copies"
        );
    }
    // Interleaved: the tracking loop from the originals and the screwdriver loop from the
    // global copies, stepped in turn.
    let mut one = sim::Loop::new(Scenario::Tracking, &local, "one");
    let mut two = sim::Loop::new(Scenario::Screwdriver, &global, "two");
    let (mut t1, mut t2) = (sim::Trajectory::default(), sim::Trajectory::default());
    for step in 0..=steps() {
        one.exchange();
        two.exchange();
        one.record(&mut t1);
        two.record(&mut t2);
        if step < steps() {
            assert_eq!(one.step(&mut t1), Status::Ok);
            assert_eq!(two.step(&mut t2), Status::Ok);
        }
    }
    assert_eq!(
        t1.hash(),
        sim::closed_loop(Scenario::Tracking, &local, steps(), "ref").hash()
    );
    assert_eq!(
        t2.hash(),
        alone(&["screwdriver", "--steps", &steps().to_string()])
    );
    drop((one, two));
    let _ = std::fs::remove_dir_all(dir);
}

/// A component of one copy handed to the other copy of the same FMU: same GUID, same code,
/// so it is accepted, and it works (the instance carries its own variable table).
#[test]
fn a_component_of_another_copy_of_the_same_fmu_works() {
    let dir = temp_dir("cross-copy");
    let id = "QuadrotorTool";
    let a = Fmu::load_from(
        id,
        &copy_library(id, &dir.join("a")).unwrap(),
        LoadMode::Local,
    )
    .unwrap();
    let b: Arc<Fmu> = Fmu::load_from(
        id,
        &copy_library(id, &dir.join("b")).unwrap(),
        LoadMode::Global,
    )
    .unwrap();
    let mut i = ready(&a, "cross");
    // SAFETY: a live instance of the same FMU (another copy of its binary).
    let s = unsafe { (b.library.f.do_step)(i.raw(), 0.0, H, 1) };
    assert_eq!(s, 0, "{:?}", i.log());
    assert_eq!(
        i.real_status(fmu_host::ffi::FMI2_LAST_SUCCESSFUL_TIME),
        (Status::Ok, H)
    );
    drop(i);
    let _ = std::fs::remove_dir_all(dir);
}
