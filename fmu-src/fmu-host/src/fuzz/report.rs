//! The settings of a fuzz run and what it reports: statistics, or the failure with the calls
//! that led to it.

use std::fmt::Write as _;
use std::sync::Mutex;
use std::sync::atomic::AtomicU64;

use super::model::Function;

/// Settings of a fuzz run.
#[derive(Clone, Debug)]
pub struct FuzzConfig {
    pub seed: u64,
    pub calls: u64,
    /// Live instances of the fuzzed FMU at most.
    pub max_instances: usize,
    /// How many of the last calls a failure report shows.
    pub trace_len: usize,
}

impl Default for FuzzConfig {
    fn default() -> Self {
        FuzzConfig {
            seed: 1,
            calls: 10_000,
            max_instances: 4,
            trace_len: 40,
        }
    }
}

/// Progress for a watchdog in another thread.
#[derive(Default)]
pub struct Progress {
    pub calls: AtomicU64,
    pub current: Mutex<String>,
}

/// What a run did.
#[derive(Clone, Debug, Default)]
pub struct FuzzStats {
    pub calls: u64,
    pub per_function: Vec<u64>,
    /// Count of each returned status, fmi2OK to fmi2Pending.
    pub statuses: [u64; 6],
    pub instances: u64,
    pub refused_instantiations: u64,
    pub log_lines: u64,
    pub mask_refusals: u64,
    pub discards: u64,
    pub states_saved: u64,
    pub states_restored: u64,
    pub deserialized: u64,
    pub deserialize_refused: u64,
    /// Calls per FMI state of the target (for coverage).
    pub per_phase: [u64; 6],
    /// Calls per function and FMI state of the target.
    pub per_function_phase: Vec<[u64; 6]>,
    /// The last calls of the run (as many as `FuzzConfig::trace_len`).
    pub last_calls: Vec<String>,
}

impl std::fmt::Display for FuzzStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} calls ({} fmi2OK, {} fmi2Warning, {} fmi2Discard, {} fmi2Error); {} instances (+{} refused), \
             {} refusals by state, {} escapes/discards, {} states saved, {} restored, {} deserialized, \
             {} corrupt/foreign bytes refused, {} log lines; calls per state {:?}; functions never called: {}",
            self.calls,
            self.statuses[0],
            self.statuses[1],
            self.statuses[2],
            self.statuses[3],
            self.instances,
            self.refused_instantiations,
            self.mask_refusals,
            self.discards,
            self.states_saved,
            self.states_restored,
            self.deserialized,
            self.deserialize_refused,
            self.log_lines,
            self.per_phase,
            {
                let missing: Vec<&str> = Function::ALL
                    .iter()
                    .filter(|f| self.per_function.get(**f as usize).copied().unwrap_or(0) == 0)
                    .map(|f| f.name())
                    .collect();
                if missing.is_empty() {
                    "none".to_owned()
                } else {
                    missing.join(", ")
                }
            }
        )
    }
}

/// A failed oracle: where, and the calls that led there.
#[derive(Debug)]
pub struct FuzzFailure {
    pub fmu: String,
    pub seed: u64,
    pub call: u64,
    pub message: String,
    pub trace: Vec<String>,
}

impl std::fmt::Display for FuzzFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "fuzzing {} (seed {}) failed at call #{}: {}",
            self.fmu, self.seed, self.call, self.message
        )?;
        writeln!(
            f,
            "replay: cargo run --release -p fmu-host --bin fuzz -- --fmu {} --seed {} --calls {}",
            self.fmu,
            self.seed,
            self.call + 1
        )?;
        writeln!(f, "last calls:")?;
        for line in &self.trace {
            writeln!(f, "  {line}")?;
        }
        Ok(())
    }
}

/// One short line of statistics per function, for reports.
pub fn per_function_table(stats: &FuzzStats) -> String {
    let mut out = String::new();
    for f in Function::ALL {
        let _ = writeln!(out, "{:32} {}", f.name(), stats.per_function[f as usize]);
    }
    out
}
