//! Load/instantiate/step/free/unload cycles of one FMU binary, in a process of their own, for
//! `tests/unload.rs`. Each cycle copies the binary into a fresh directory (as FMPy does for
//! every FMU it opens), `dlopen`s the copy, runs one instance through initialization and ten
//! steps, frees it and `dlclose`s the copy. With `--helper-thread` the last step runs on a
//! thread of its own, which exits only after the unload. With `--panic-input NAME` that
//! thread first sets the real input NAME to 1, on which the FMU panics (the `Panicking`
//! fixture): the step must return fmi2Error with the panic's message in the FMI log.
//!
//! ```text
//! unload-cycles <Id> <shared object> <modelDescription.xml> <cycles> [--helper-thread] [--panic-input NAME]
//! ```
//!
//! After a few warm-up cycles (the loader's and libc's one-time allocations) it runs
//! `<cycles>` measured ones and prints `rss_before_kib=… rss_after_kib=… mappings_left=…`:
//! VmRSS before and after them, and how many lines of `/proc/self/maps` still name a copy.
//! Exits 1 when a copy is still mapped right after its `dlclose`. Linux only (`/proc`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::{Arc, mpsc};

use fmu_host::fmu::temp_dir;
use fmu_host::library::{Library, LoadMode};
use fmu_host::model_description::ModelDescription;
use fmu_host::{Fmu, Instance, Status, usage_error};

const WARM_UP_CYCLES: usize = 10;
const STEPS: usize = 10;
const H: f64 = 1e-3;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [id, binary, xml, cycles, options @ ..] = args.as_slice() else {
        return usage();
    };
    let (binary, xml) = (PathBuf::from(binary), PathBuf::from(xml));
    let Ok(cycles) = cycles.parse::<usize>() else {
        return usage();
    };
    let mut helper = Helper::None;
    let mut options = options.iter();
    while let Some(option) = options.next() {
        helper = match (option.as_str(), helper) {
            ("--helper-thread", Helper::Panics(name)) => Helper::Panics(name),
            ("--helper-thread", _) => Helper::Steps,
            ("--panic-input", _) => match options.next() {
                Some(name) => Helper::Panics(name.clone()),
                None => return usage(),
            },
            _ => return usage(),
        };
    }
    let description = match ModelDescription::from_file(&xml) {
        Ok(d) => d,
        Err(e) => {
            return usage_error(format!("unload-cycles: {e}"));
        }
    };
    let root = temp_dir(&format!("unload-{id}"));
    let cycle = |k: usize| -> Result<(), String> {
        let dir = root.join(format!("cycle-{k}"));
        run_cycle(id, &binary, &description, &dir, &helper)?;
        std::fs::remove_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))
    };
    let result = (|| {
        for k in 0..WARM_UP_CYCLES {
            cycle(k)?;
        }
        let before = rss_kib()?;
        for k in WARM_UP_CYCLES..WARM_UP_CYCLES + cycles {
            cycle(k)?;
        }
        let after = rss_kib()?;
        let left = mappings_under(&root)?;
        println!("rss_before_kib={before} rss_after_kib={after} mappings_left={left}");
        Ok::<(), String>(())
    })();
    let _ = std::fs::remove_dir_all(&root);
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("unload-cycles: {id}: {e}");
            ExitCode::FAILURE
        }
    }
}

fn usage() -> ExitCode {
    usage_error(
        "usage: unload-cycles <Id> <shared object> <modelDescription.xml> <cycles> [--helper-thread] [--panic-input NAME]",
    )
}

/// What the last step of a cycle runs on.
enum Helper {
    /// The main thread.
    None,
    /// A helper thread that exits after the unload.
    Steps,
    /// A helper thread that sets this input to 1 first, making the FMU panic.
    Panics(String),
}

/// One load/instantiate/step/free/unload cycle of a fresh copy of `binary` in `dir`.
fn run_cycle(
    id: &str,
    binary: &Path,
    description: &ModelDescription,
    dir: &Path,
    helper: &Helper,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let copy = dir.join(format!("{id}.so"));
    std::fs::copy(binary, &copy).map_err(|e| format!("copying {}: {e}", binary.display()))?;
    let fmu = Arc::new(Fmu {
        id: id.to_owned(),
        library: Library::load(&copy, LoadMode::Local)?,
        description: description.clone(),
    });
    let mut instance = Instance::new(&fmu, "cycle", false)
        .map_err(|lines| format!("fmi2Instantiate refused: {lines:?}"))?;
    let status = instance.initialize(0.0, |_| Status::Ok);
    if status != Status::Ok {
        return Err(format!("initialization: {status:?}"));
    }
    for k in 0..STEPS - 1 {
        let status = instance.do_step(k as f64 * H, H);
        if status != Status::Ok {
            return Err(format!("step {k}: {status:?}"));
        }
    }
    let last_step_time = (STEPS - 1) as f64 * H;
    // The helper thread steps, hands the instance back and waits until the binary is
    // unloaded before it exits.
    let trigger = match helper {
        Helper::Panics(name) => Some(
            description
                .variable(name)
                .ok_or_else(|| format!("no variable {name}"))?
                .value_reference,
        ),
        _ => None,
    };
    let mut thread = None;
    let last_step = if let Helper::None = helper {
        instance.do_step(last_step_time, H)
    } else {
        let (back, returned) = mpsc::channel();
        let (unloaded, wait_for_unload) = mpsc::channel::<()>();
        let helper = std::thread::spawn(move || {
            let status = match trigger.map(|vr| instance.set_real(&[vr], &[1.0])) {
                Some(refused) if refused != Status::Ok => refused,
                _ => instance.do_step(last_step_time, H),
            };
            back.send((instance, status))
                .expect("the main thread waits");
            let _ = wait_for_unload.recv();
        });
        let (returned, status) = returned
            .recv()
            .map_err(|_| "the helper thread died".to_owned())?;
        instance = returned;
        thread = Some((helper, unloaded));
        status
    };
    let expected = match trigger {
        None => Status::Ok,
        Some(_) => {
            let log = instance.log();
            let reported = log.iter().any(|line| {
                line.status() == Some(Status::Error)
                    && line.text().contains("a Rust panic")
                    && line.text().contains("the fixture's trigger is 1")
            });
            if !reported {
                return Err(format!("the panic is not in the FMI log: {log:?}"));
            }
            Status::Error
        }
    };
    drop(instance);
    // The last reference: `dlclose`.
    drop(fmu);
    let left = mappings_under(dir)?;
    if let Some((helper, unloaded)) = thread {
        let _ = unloaded.send(());
        helper
            .join()
            .map_err(|_| "the helper thread panicked".to_owned())?;
    }
    if last_step != expected {
        return Err(format!(
            "the last step: {last_step:?}, expected {expected:?}"
        ));
    }
    if left != 0 {
        return Err(format!(
            "{left} mappings of {} remain after dlclose",
            copy.display()
        ));
    }
    Ok(())
}

/// VmRSS of this process, in KiB.
fn rss_kib() -> Result<u64, String> {
    let status = std::fs::read_to_string("/proc/self/status").map_err(|e| e.to_string())?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .ok_or_else(|| "no VmRSS in /proc/self/status".to_owned())
}

/// Lines of `/proc/self/maps` that map a file under `dir`.
fn mappings_under(dir: &Path) -> Result<usize, String> {
    let maps = std::fs::read_to_string("/proc/self/maps").map_err(|e| e.to_string())?;
    let dir = dir.to_string_lossy();
    Ok(maps.lines().filter(|l| l.contains(dir.as_ref())).count())
}
