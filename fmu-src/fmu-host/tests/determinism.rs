//! Determinism: the same inputs give bit-identical outputs across runs in one process and
//! across processes (the `sim` binary, run twice, prints the hash of its trajectory).

use std::process::Command;

use fmu_host::sim::{self, Scenario};
use fmu_host::testing::*;

fn steps() -> usize {
    scaled(2000, 50)
}

fn in_a_new_process(args: &[String]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_sim"))
        .args(args)
        .output()
        .expect("runs the sim binary");
    assert!(
        output.status.success(),
        "sim {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).trim().to_owned()
}

fn hash_of(line: &str) -> u64 {
    let hex = line
        .split_whitespace()
        .find_map(|w| w.strip_prefix("hash="))
        .unwrap_or_else(|| panic!("no hash in {line:?}"));
    u64::from_str_radix(hex, 16).unwrap()
}

#[test]
fn each_fmu_alone_is_bit_identical_across_runs_and_processes() {
    for (k, fmu) in fmus().iter().enumerate() {
        let seed = 100 + k as u64;
        let first = sim::solo(fmu, seed, steps());
        let second = sim::solo(fmu, seed, steps());
        assert!(
            first.bit_identical(&second),
            "{}: two runs in one process differ",
            fmu.id
        );
        let has_inputs = fmu
            .description
            .variables
            .iter()
            .any(|v| v.causality == fmu_host::model_description::Causality::Input);
        if has_inputs {
            assert_ne!(
                first.hash(),
                sim::solo(fmu, seed + 1, steps()).hash(),
                "{}: the inputs matter",
                fmu.id
            );
        }
        let args: Vec<String> = [
            "solo",
            &fmu.id,
            "--seed",
            &seed.to_string(),
            "--steps",
            &steps().to_string(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let (a, b) = (in_a_new_process(&args), in_a_new_process(&args));
        assert_eq!(a, b, "{}: two processes differ", fmu.id);
        assert_eq!(
            hash_of(&a),
            first.hash(),
            "{}: another process differs from this one",
            fmu.id
        );
        println!("{}: {a}", fmu.id);
    }
}

#[test]
fn the_closed_loops_are_bit_identical_across_runs_and_processes() {
    let set = sim::fmu_set(fmus());
    for scenario in Scenario::ALL {
        let first = sim::closed_loop(scenario, &set, steps(), "first");
        let second = sim::closed_loop(scenario, &set, steps(), "second");
        assert!(
            first.bit_identical(&second),
            "{scenario:?}: two runs differ"
        );
        assert!(!first.samples.is_empty());
        if scenario == Scenario::Escape && !under_valgrind() {
            assert_eq!(first.statuses.last(), Some(&fmu_host::Status::Discard));
        }
        let args = vec![
            scenario.name().to_owned(),
            "--steps".into(),
            steps().to_string(),
        ];
        let (a, b) = (in_a_new_process(&args), in_a_new_process(&args));
        assert_eq!(a, b, "{scenario:?}: two processes differ");
        assert_eq!(
            hash_of(&a),
            first.hash(),
            "{scenario:?}: another process differs"
        );
        println!("{scenario:?}: {a}");
    }
}
