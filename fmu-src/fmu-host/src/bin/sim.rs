//! Runs one deterministic workload over the real C ABI and prints the hash of its output
//! trajectory (for the cross-process determinism test, and by hand):
//!
//! ```text
//! cargo run --release -p fmu-host --bin sim -- solo QuadrotorTool [--seed S] [--steps N]
//! cargo run --release -p fmu-host --bin sim -- tracking|escape|screwdriver [--steps N]
//! ```
//! Output: `hash=<16 hex digits> samples=<n> steps=<n> last=<status>`.

use std::process::ExitCode;

use fmu_host::sim::{self, Scenario};
use fmu_host::{Fmu, usage_error};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut steps = 1000usize;
    let mut seed = 1u64;
    let mut positional = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let value = |i: usize| args.get(i + 1).and_then(|v| v.parse().ok());
        match args[i].as_str() {
            "--steps" => {
                steps = value(i).expect("--steps N");
                i += 1;
            }
            "--seed" => {
                seed = value(i).map(|v: usize| v as u64).expect("--seed S");
                i += 1;
            }
            other => positional.push(other.to_owned()),
        }
        i += 1;
    }
    let load = |id: &str| match Fmu::load(id) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("sim: {e}");
            std::process::exit(2);
        }
    };
    let trajectory = match positional.as_slice() {
        [mode, id] if mode == "solo" => sim::solo(&load(id), seed, steps),
        [name] => match Scenario::from_name(name) {
            Some(scenario) => {
                let fmus: Vec<_> = scenario.fmu_ids().iter().map(|id| load(id)).collect();
                sim::closed_loop(scenario, &sim::fmu_set(&fmus), steps, "sim")
            }
            None => return usage_error(format!("sim: unknown scenario {name:?}")),
        },
        _ => {
            return usage_error(
                "usage: sim solo <ModelIdentifier> [--seed S] [--steps N] | sim tracking|escape|screwdriver [--steps N]",
            );
        }
    };
    println!(
        "hash={:016x} samples={} steps={} last={:?}",
        trajectory.hash(),
        trajectory.samples.len(),
        trajectory.statuses.len(),
        trajectory.statuses.last()
    );
    ExitCode::SUCCESS
}
