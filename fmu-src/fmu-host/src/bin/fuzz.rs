//! The long fuzz run: random FMI call sequences through the real C ABI of each built FMU,
//! checked against the model of the FMI 2.0 state machine (see `fmu_host::fuzz`) and the
//! table of the FMI 3.0 CS and Model Exchange ones (`fmu_host::fuzz::machine`).
//!
//! ```text
//! cargo run --release -p fmu-host --bin fuzz -- --calls 1000000 [--seed S] [--fmu Id]... [--jobs N]
//!     [--interface fmi2cs|fmi3cs|fmi2me|fmi3me]... [--interface-calls N]
//! ```
//! Each FMU is fuzzed with `--calls` calls of FMI 2.0 CS from seed `S` and, one after the
//! other on the same thread, `--interface-calls` (default: `--calls`) of FMI 3.0 CS, FMI 2.0
//! ME and FMI 3.0 ME (which every FMU without `<ModelExchange>` in that version's
//! modelDescription must refuse); `--interface` picks some of the four (default all). Another FMU supplies the foreign
//! component and foreign serialized states), FMUs in parallel on `--jobs` threads (default:
//! the available cores). A watchdog reports a hang when one call has not returned after
//! `--hang-seconds` (default 60) and aborts. Exit status 0 only if every FMU passed.

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use fmu_host::fmi3::Fmu3;
use fmu_host::fuzz::machine::Interface;
use fmu_host::fuzz::{self, FuzzConfig, Progress};
use fmu_host::{FMU_IDS, usage_error};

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
    let mut fmi2_co_simulation = false;
    let mut interfaces: Vec<Interface> = Vec::new();
    let mut interface_calls: Option<u64> = None;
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
            "--interface-calls" => interface_calls = Some(number()),
            "--interface" => match value.as_str() {
                "fmi2cs" => fmi2_co_simulation = true,
                "fmi3cs" => interfaces.push(Interface::Fmi3CoSimulation),
                "fmi2me" => interfaces.push(Interface::Fmi2ModelExchange),
                "fmi3me" => interfaces.push(Interface::Fmi3ModelExchange),
                other => {
                    return usage_error(format!(
                        "fuzz: --interface {other:?}: fmi2cs, fmi3cs, fmi2me or fmi3me"
                    ));
                }
            },
            other => {
                return usage_error(format!(
                    "fuzz: unknown argument {other:?}\nusage: fuzz [--calls N] [--seed S] [--fmu Id]... [--jobs N] [--hang-seconds S] [--print-trace]"
                ));
            }
        }
        i += 2;
    }
    if !fmi2_co_simulation && interfaces.is_empty() {
        fmi2_co_simulation = true;
        interfaces = vec![
            Interface::Fmi3CoSimulation,
            Interface::Fmi2ModelExchange,
            Interface::Fmi3ModelExchange,
        ];
    }
    let mut interface_config = config.clone();
    interface_config.calls = interface_calls.unwrap_or(config.calls);
    if ids.is_empty() {
        ids = FMU_IDS.iter().map(|s| (*s).to_owned()).collect();
    }
    let fmus: Vec<(Arc<Fmu3>, Arc<Fmu3>)> = match ids
        .iter()
        .map(|id| {
            let k = FMU_IDS.iter().position(|f| f == id).unwrap_or(0);
            let foreign = FMU_IDS[(k + 1) % FMU_IDS.len()];
            Ok((Fmu3::load(id)?, Fmu3::load(foreign)?))
        })
        .collect::<Result<Vec<_>, String>>()
    {
        Ok(f) => f,
        Err(e) => {
            return usage_error(format!("fuzz: {e}"));
        }
    };
    println!(
        "fuzzing {} FMU(s), seed {}, {} thread(s): {} calls each of {}",
        fmus.len(),
        config.seed,
        jobs,
        config.calls,
        if fmi2_co_simulation {
            "FMI 2.0 CS"
        } else {
            "nothing"
        },
    );
    if !interfaces.is_empty() {
        let names: Vec<&str> = interfaces.iter().map(|i| i.name()).collect();
        println!(
            "  and {} calls each of {}",
            interface_config.calls,
            names.join(", ")
        );
    }
    let started = Instant::now();
    let mut failed = false;
    for chunk in fmus.chunks(jobs) {
        let results: Vec<_> = std::thread::scope(|scope| {
            let handles: Vec<_> = chunk
                .iter()
                .map(|(target, foreign)| {
                    let config = config.clone();
                    let interface_config = interface_config.clone();
                    let interfaces = interfaces.clone();
                    scope.spawn(move || {
                        let progress = Arc::new(Progress::default());
                        let watched = progress.clone();
                        let id = target.id().to_owned();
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
                        let result = if fmi2_co_simulation {
                            Some(fuzz::run(&target.fmi2, &foreign.fmi2, &config, Some(&progress)))
                        } else {
                            None
                        };
                        let elapsed = t0.elapsed();
                        let mut others = Vec::new();
                        for &interface in &interfaces {
                            let t1 = Instant::now();
                            let stats = fuzz::run_interface(
                                interface,
                                target,
                                foreign,
                                &interface_config,
                                Some(&progress),
                            );
                            others.push((stats, t1.elapsed()));
                        }
                        done.store(true, Ordering::Relaxed);
                        let _ = watchdog.join();
                        (target.id().to_owned(), result, elapsed, others)
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("a fuzz thread panicked"))
                .collect()
        });
        for (id, result, elapsed, others) in results {
            for (outcome, elapsed) in others {
                match outcome {
                    Ok(stats) => println!(
                        "{id}: PASS in {:.1} s ({:.0} calls/s): {stats}",
                        elapsed.as_secs_f64(),
                        stats.calls as f64 / elapsed.as_secs_f64()
                    ),
                    Err(failure) => {
                        failed = true;
                        println!("{id}: FAIL\n{failure}");
                    }
                }
            }
            match result {
                None => {}
                Some(Ok(stats)) => {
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
                Some(Err(failure)) => {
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
