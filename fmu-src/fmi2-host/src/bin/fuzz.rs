//! The long fuzz run: random FMI call sequences through the real C ABI of each built FMU,
//! checked against the model of the FMI 2.0 state machine (see `fmi2_host::fuzz`).
//!
//! ```text
//! cargo run --release -p fmi2-host --bin fuzz -- --calls 1000000 [--seed S] [--fmu Id]... [--jobs N]
//! ```
//! Each FMU is fuzzed with `--calls` calls from seed `S` (another FMU supplies the foreign
//! component and foreign serialized states), FMUs in parallel on `--jobs` threads (default:
//! the available cores). A watchdog reports a hang when one call has not returned after
//! `--hang-seconds` (default 60) and aborts. Exit status 0 only if every FMU passed.

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use fmi2_host::fuzz::{self, FuzzConfig, Progress};
use fmi2_host::{FMU_IDS, Fmu};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut config = FuzzConfig {
        calls: 1_000_000,
        ..FuzzConfig::default()
    };
    let mut ids: Vec<String> = Vec::new();
    let mut jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut hang_seconds = 60u64;
    let mut print_trace = false;
    let mut i = 0;
    while i < args.len() {
        let value = args.get(i + 1).cloned().unwrap_or_default();
        let number = || -> u64 {
            value.replace('_', "").parse().unwrap_or_else(|_| {
                eprintln!("fuzz: {} needs a number, got {value:?}", args[i]);
                std::process::exit(2)
            })
        };
        if args[i] == "--print-trace" {
            print_trace = true;
            i += 1;
            continue;
        }
        match args[i].as_str() {
            "--calls" => config.calls = number(),
            "--seed" => config.seed = number(),
            "--jobs" => jobs = number().max(1) as usize,
            "--hang-seconds" => hang_seconds = number(),
            "--fmu" => ids.push(value.clone()),
            other => {
                eprintln!(
                    "fuzz: unknown argument {other:?}\nusage: fuzz [--calls N] [--seed S] [--fmu Id]... [--jobs N] [--hang-seconds S] [--print-trace]"
                );
                return ExitCode::from(2);
            }
        }
        i += 2;
    }
    if ids.is_empty() {
        ids = FMU_IDS.iter().map(|s| (*s).to_owned()).collect();
    }
    let fmus: Vec<(Arc<Fmu>, Arc<Fmu>)> = match ids
        .iter()
        .map(|id| {
            let k = FMU_IDS.iter().position(|f| f == id).unwrap_or(0);
            let foreign = FMU_IDS[(k + 1) % FMU_IDS.len()];
            Ok((Fmu::load(id)?, Fmu::load(foreign)?))
        })
        .collect::<Result<Vec<_>, String>>()
    {
        Ok(f) => f,
        Err(e) => {
            eprintln!("fuzz: {e}");
            return ExitCode::from(2);
        }
    };
    println!(
        "fuzzing {} FMU(s), {} calls each, seed {}, {} thread(s)",
        fmus.len(),
        config.calls,
        config.seed,
        jobs
    );
    let started = Instant::now();
    let mut failed = false;
    for chunk in fmus.chunks(jobs) {
        let results: Vec<_> = std::thread::scope(|scope| {
            let handles: Vec<_> = chunk
                .iter()
                .map(|(target, foreign)| {
                    let config = config.clone();
                    scope.spawn(move || {
                        let progress = Arc::new(Progress::default());
                        let watched = progress.clone();
                        let id = target.id.clone();
                        let done = Arc::new(std::sync::atomic::AtomicBool::new(false));
                        let finished = done.clone();
                        let watchdog = std::thread::spawn(move || {
                            let mut last = u64::MAX;
                            let mut since = Instant::now();
                            while !finished.load(Ordering::Relaxed) {
                                std::thread::sleep(Duration::from_millis(200));
                                let now = watched.calls.load(Ordering::Relaxed);
                                if now != last {
                                    last = now;
                                    since = Instant::now();
                                } else if since.elapsed() > Duration::from_secs(hang_seconds) {
                                    eprintln!(
                                        "fuzz: HANG in {id}: call #{now} has not returned after {hang_seconds} s: {}",
                                        watched.current.lock().unwrap_or_else(|e| e.into_inner())
                                    );
                                    std::process::abort();
                                }
                            }
                        });
                        let t0 = Instant::now();
                        let result = fuzz::run(target, foreign, &config, Some(&progress));
                        done.store(true, Ordering::Relaxed);
                        let _ = watchdog.join();
                        (target.id.clone(), result, t0.elapsed())
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("a fuzz thread panicked"))
                .collect()
        });
        for (id, result, elapsed) in results {
            match result {
                Ok(stats) => {
                    println!(
                        "{id}: PASS in {:.1} s ({:.0} calls/s): {stats}",
                        elapsed.as_secs_f64(),
                        stats.calls as f64 / elapsed.as_secs_f64()
                    );
                    if print_trace {
                        for line in &stats.last_calls {
                            println!("  {line}");
                        }
                    }
                }
                Err(failure) => {
                    failed = true;
                    println!("{id}: FAIL\n{failure}");
                }
            }
        }
    }
    println!("total {:.1} s", started.elapsed().as_secs_f64());
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
