//! Section "memory": the heap of an instance, of initialization and of stepping, measured
//! in a child process of its own with glibc's tcache off.

use std::path::Path;
use std::sync::Arc;

use fmu_export::Model;
use fmu_host::Fmu;
use fmu_host::ffi::FMI2_FALSE;
use fmu_host::instance::Instantiation;
use fmu_host::model_description::{BaseType, Causality};
use serde_json::Value;

use crate::H;
use crate::fmus::{Fmus, Raw};
use crate::measure::Rows;

/// Heap bytes in use (glibc `mallinfo2`: arena chunks in use plus mmapped chunks, chunk
/// headers included). The shared objects allocate with the same malloc (Rust's `System`
/// allocator), so their allocations are counted too.
fn heap_in_use() -> usize {
    // SAFETY: mallinfo2 takes no argument and returns a plain struct.
    let info = unsafe { libc::mallinfo2() };
    info.uordblks + info.hblkhd
}

struct Memory {
    first_instance: usize,
    instance: usize,
    initialization: usize,
    stepping: usize,
}

/// Instances made per FMU for the memory figure: their mean is the figure.
const MEMORY_INSTANCES: usize = 16;

/// `fmi2Instantiate` with every argument prepared beforehand, so that the heap delta is the
/// FMU's own. Run in a process with glibc's tcache off
/// (`GLIBC_TUNABLES=glibc.malloc.tcache_count=0`): mallinfo2 counts chunks parked in the
/// tcache as in use, so a reused chunk would look free of charge.
fn memory_of(fmu: &Arc<Fmu>) -> Memory {
    let f = fmu.library.f;
    let instantiation = Instantiation::new(fmu, "memory", false);
    let make = || {
        let c = instantiation.call(fmu);
        assert!(
            !c.is_null(),
            "{}: fmi2Instantiate failed: {:?}",
            fmu.id,
            instantiation.sink.take()
        );
        c
    };
    let mut instances = Vec::with_capacity(MEMORY_INSTANCES);
    let outputs: Vec<u32> = fmu
        .description
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.base_type == BaseType::Real)
        .map(|v| v.value_reference)
        .collect();
    let mut values = vec![0.0; outputs.len()];
    let h0 = heap_in_use();
    let first = make();
    let h1 = heap_in_use();
    for _ in 0..MEMORY_INSTANCES {
        instances.push(make());
    }
    let h2 = heap_in_use();
    let c = instances[0];
    // SAFETY: a live component (the defaults are valid parameters).
    unsafe {
        assert_eq!(
            (f.setup_experiment)(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
            0
        );
        assert_eq!((f.enter_initialization_mode)(c), 0);
        assert!((f.exit_initialization_mode)(c) <= 1);
    }
    let h3 = heap_in_use();
    let raw = Raw { f, c };
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_eq!(raw.step(t, H), 0);
        assert_eq!(raw.get(&outputs, &mut values), 0);
        t += H;
    }
    let h4 = heap_in_use();
    // SAFETY: live components, each freed once.
    unsafe {
        for c in instances {
            (f.free_instance)(c);
        }
        (f.free_instance)(first);
    }
    let instance = (h2 - h1) / MEMORY_INSTANCES;
    Memory {
        first_instance: h1 - h0,
        instance,
        initialization: h3.saturating_sub(h2),
        stepping: h4.saturating_sub(h3),
    }
}

fn size_of_instance<M: Model>() -> usize {
    size_of::<fmu_export::core::instance::Instance<M>>()
}

/// The memory figures, in this process (see [`memory_of`] for the tcache): the child's work.
pub fn memory(out: &Path) -> Result<(), String> {
    let fmus = Fmus::load()?;
    macro_rules! sizes {
        ($($id:ident $fixture:ident $snake:ident $model:ty;)*) => {
            [$(size_of_instance::<$model>()),*]
        };
    }
    let sizes = fmu_registry::for_each_fmu!(sizes);
    let mut rows = Rows(Vec::new());
    let section = "memory";
    for (pair, size) in fmus.pairs().iter().zip(sizes) {
        let m = memory_of(&pair.real);
        let id = &pair.real.id;
        rows.value(
            section,
            &format!("{id}: heap per instance (fmi2Instantiate, mean of {MEMORY_INSTANCES})"),
            "B",
            m.instance as f64,
        );
        rows.value(
            section,
            &format!("{id}: of which the boxed Instance<{id}> (size_of)"),
            "B",
            size as f64,
        );
        rows.value(
            section,
            &format!("{id}: once per loaded binary (variable table, modelDescription; at the first fmi2Instantiate)"),
            "B",
            m.first_instance.saturating_sub(m.instance) as f64,
        );
        rows.value(
            section,
            &format!("{id}: heap added by initialization"),
            "B",
            m.initialization as f64,
        );
        rows.value(
            section,
            &format!("{id}: heap added by 1000 fmi2DoStep + fmi2GetReal"),
            "B",
            m.stepping as f64,
        );
    }
    rows.write(out)
}

/// Runs [`memory`] in a child process of its own with glibc's tcache off and adds its rows.
pub fn section(out: &Path, rows: &mut Rows) -> Result<(), String> {
    let memory_json = out.with_extension("memory.json");
    let status = std::process::Command::new(std::env::current_exe().map_err(|e| e.to_string())?)
        .arg("memory")
        .arg(&memory_json)
        .env("GLIBC_TUNABLES", "glibc.malloc.tcache_count=0")
        .status()
        .map_err(|e| format!("memory child: {e}"))?;
    if !status.success() {
        return Err(format!("the memory child failed: {status}"));
    }
    let text = std::fs::read_to_string(&memory_json).map_err(|e| e.to_string())?;
    let Value::Array(memory_rows) = serde_json::from_str(&text).map_err(|e| e.to_string())? else {
        return Err("memory rows".to_owned());
    };
    rows.0.extend(memory_rows);
    Ok(())
}
