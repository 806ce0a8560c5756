//! Loading the project's FMUs with their no-work fixtures, and instances of them set up for
//! the hot loops.

use std::sync::Arc;

use fmu_host::ffi::{Component, FMI2_TRUE};
use fmu_host::library::{Functions, Library, LoadMode};
use fmu_host::model_description::ModelDescription;
use fmu_host::sim::FmuSet;
use fmu_host::{Fmu, Instance, Status};

/// A real FMU and its no-work fixture.
pub struct Pair {
    pub real: Arc<Fmu>,
    pub fixture: Arc<Fmu>,
}

fn load_fixture(id: &str, xml: &str) -> Result<Arc<Fmu>, String> {
    let path = fmu_host::fmu::library_path(id);
    if !path.exists() {
        return Err(format!(
            "{} is missing: build the fixtures (build-scripts/bench.sh does)",
            path.display()
        ));
    }
    Ok(Arc::new(Fmu {
        id: id.to_owned(),
        library: Library::load(&path, LoadMode::Local)?,
        description: ModelDescription::parse(xml)?,
    }))
}

/// Every FMU of the registry (`fmu-src/fmus.txt`) with its no-work fixture.
pub struct Fmus {
    pairs: Vec<Pair>,
}

impl Fmus {
    pub fn load() -> Result<Fmus, String> {
        let xml: Vec<(&str, String)> = bench_fixtures::model_descriptions();
        let pair = |real: &str| -> Result<Pair, String> {
            let fixture_id = format!("{}{real}", fmu_registry::FIXTURE_PREFIX);
            let (_, text) = xml
                .iter()
                .find(|(id, _)| *id == fixture_id)
                .ok_or_else(|| format!("no fixture for {real}"))?;
            Ok(Pair {
                real: Fmu::load(real)?,
                fixture: load_fixture(&fixture_id, text)?,
            })
        };
        let pairs = fmu_registry::MODEL_IDENTIFIERS
            .into_iter()
            .map(pair)
            .collect::<Result<_, _>>()?;
        Ok(Fmus { pairs })
    }

    /// Every pair, in the order of the registry.
    pub fn pairs(&self) -> &[Pair] {
        &self.pairs
    }

    /// The pair of FMU `id`.
    pub fn pair(&self, id: &str) -> &Pair {
        self.pairs
            .iter()
            .find(|pair| pair.real.id == id)
            .unwrap_or_else(|| panic!("{id} is not in fmu-src/fmus.txt"))
    }

    pub fn plant(&self) -> &Pair {
        self.pair("QuadrotorTool")
    }

    /// The FMUs of the tracking scenario by the role they play: ours, or the no-work
    /// fixtures in their places.
    pub fn tracking_set(&self, fixtures: bool) -> FmuSet {
        ["QuadrotorTool", "ToolTipTracker", "ToolTipTrajectory"]
            .into_iter()
            .map(|id| self.pair(id))
            .map(|pair| {
                let fmu = if fixtures { &pair.fixture } else { &pair.real };
                (pair.real.id.clone(), fmu.clone())
            })
            .collect()
    }
}

/// An initialized instance, with real parameters and start values set by name.
pub fn instantiate(fmu: &Arc<Fmu>, name: &str, reals: &[(&str, f64)]) -> Instance {
    let mut instance = Instance::expect(fmu, name);
    let status = instance.initialize(0.0, |i| {
        for (n, v) in reals {
            let s = i.set_real(&[fmu.vr(n)], &[*v]);
            if s != Status::Ok {
                return s;
            }
        }
        Status::Ok
    });
    assert!(
        status <= Status::Warning,
        "{} refused initialization: {:?}",
        fmu.id,
        instance.log()
    );
    instance
}

/// The raw C functions of an instance, for hot loops.
#[derive(Clone, Copy)]
pub struct Raw {
    pub f: Functions,
    pub c: Component,
}

impl Raw {
    pub fn of(instance: &Instance) -> Raw {
        Raw {
            f: instance.fmu().library.f,
            c: instance.raw(),
        }
    }

    #[inline(always)]
    pub fn step(self, t: f64, h: f64) -> i32 {
        // SAFETY: a live, initialized component of this library.
        unsafe { (self.f.do_step)(self.c, t, h, FMI2_TRUE) }
    }

    #[inline(always)]
    pub fn get(self, vr: &[u32], values: &mut [f64]) -> i32 {
        debug_assert_eq!(vr.len(), values.len());
        // SAFETY: a live component; `vr.len()` entries behind both arrays.
        unsafe { (self.f.get_real)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }

    #[inline(always)]
    pub fn set(self, vr: &[u32], values: &[f64]) -> i32 {
        debug_assert_eq!(vr.len(), values.len());
        // SAFETY: a live component; `vr.len()` entries behind both arrays.
        unsafe { (self.f.set_real)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }
}

fn expand(signals: &[&str]) -> Vec<String> {
    let matrices = ["R", "J"];
    signals
        .iter()
        .flat_map(|s| {
            if matrices.contains(s) {
                (1..=3)
                    .flat_map(|i| (1..=3).map(move |j| format!("{s}[{i},{j}]")))
                    .collect::<Vec<_>>()
            } else if ["lambda", "lambda_d", "theta", "theta_d", "omega_n"].contains(s) {
                vec![(*s).to_owned()]
            } else if *s == "f_rotor" {
                (1..=4).map(|i| format!("{s}[{i}]")).collect()
            } else {
                (1..=3).map(|i| format!("{s}[{i}]")).collect()
            }
        })
        .collect()
}

/// The value references of the signals' elements (`R` is `R[1,1]` .. `R[3,3]`).
pub fn vrs(fmu: &Fmu, signals: &[&str]) -> Vec<u32> {
    expand(signals).iter().map(|n| fmu.vr(n)).collect()
}

pub struct Signals {
    pub inputs: &'static [&'static str],
    pub outputs: &'static [&'static str],
}

/// The signals each FMU exchanges in the paper's scenarios (docs/design.md, section 4).
pub fn signals(id: &str) -> Signals {
    match id {
        "QuadrotorTool" => Signals {
            inputs: &["lambda", "tau", "f_e", "tau_e"],
            outputs: &["y", "y_dot", "R", "w"],
        },
        "ToolTipTracker" => Signals {
            inputs: &["y", "y_dot", "R", "w", "y_d", "y_d_dot", "y_d_ddot"],
            outputs: &["lambda", "tau"],
        },
        "ToolRotator" => Signals {
            inputs: &["R", "w", "f_e", "tau_e"],
            outputs: &["lambda", "tau"],
        },
        "ToolTipTrajectory" => Signals {
            inputs: &[],
            outputs: &["y_d", "y_d_dot", "y_d_ddot"],
        },
        "Worksite" => Signals {
            inputs: &["y", "y_dot", "R", "w"],
            outputs: &["f_e", "tau_e"],
        },
        "RotorMixer" => Signals {
            inputs: &["lambda_d", "tau_d"],
            outputs: &["lambda", "tau", "f_rotor"],
        },
        other => panic!("unknown FMU {other}"),
    }
}

/// Inputs that keep each model in a sensible state while it is stepped alone: the plant
/// hovers, the mixer shares the hover thrust, the controllers see a level vehicle (R = I), the worksite a tool tip near its anchor.
pub fn input_values(id: &str, n: usize) -> Vec<f64> {
    let mut values = vec![0.0; n];
    match id {
        // The plant hovers; the mixer is asked for the hover thrust.
        "QuadrotorTool" | "RotorMixer" => values[0] = 9.81,
        "ToolTipTracker" | "Worksite" => {
            // y (0..3), y_dot (3..6), R (6..15) = I, w, ...
            values[2] = -1.2;
            for k in [6, 10, 14] {
                values[k] = 1.0;
            }
        }
        "ToolRotator" => {
            for k in [0, 4, 8] {
                values[k] = 1.0;
            }
        }
        _ => {}
    }
    values
}

/// The plant (or its fixture) hovering, with `max_internal_step`.
pub fn plant_with_step(pair: &Pair, max_internal_step: f64, fixture: bool) -> Instance {
    let fmu = if fixture { &pair.fixture } else { &pair.real };
    instantiate(
        fmu,
        "plant",
        &[("max_internal_step", max_internal_step), ("lambda", 9.81)],
    )
}

/// An instance of `fmu` (FMU `id` or its fixture) with default parameters and the inputs of
/// [`input_values`].
pub fn instance_for(fmu: &Arc<Fmu>, id: &str) -> Instance {
    let mut instance = instantiate(fmu, "bench", &[]);
    let inputs = vrs(fmu, signals(id).inputs);
    if !inputs.is_empty() {
        let values = input_values(id, inputs.len());
        assert_eq!(instance.set_real(&inputs, &values), Status::Ok);
    }
    instance
}
