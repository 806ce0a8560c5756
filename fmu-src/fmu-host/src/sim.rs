//! Deterministic workloads over the real C ABI: each FMU driven alone with seeded inputs, and
//! the paper's closed loops composed from several FMUs. They return every output at every
//! communication point, bit for bit, for the determinism, thread, interference and memory
//! tests.

use std::collections::BTreeMap;
use std::hash::Hasher;
use std::sync::Arc;

use fnv::FnvHasher;

use crate::ffi::{FMI2_TRUE, RawStatus, Status};
use crate::fmu::Fmu;
use crate::instance::Instance;
use crate::model_description::{BaseType, Causality};
use crate::prng::Rng;

/// Everything a run produced, in order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Output values (Booleans as 0.0/1.0), all outputs of all instances per step.
    pub samples: Vec<f64>,
    /// The status of every `fmi2DoStep`.
    pub statuses: Vec<Status>,
}

impl Trajectory {
    /// FNV-1a (64 bit) over the samples' bit patterns and the statuses: equal hashes mean
    /// bit-identical runs (up to a 2^-64 chance).
    pub fn hash(&self) -> u64 {
        let mut h = FnvHasher::default();
        // Little-endian words, so that the hash is the same on every platform.
        let words = std::iter::once(self.samples.len() as u64)
            .chain(self.samples.iter().map(|s| s.to_bits()))
            .chain(self.statuses.iter().map(|s| *s as u64));
        for word in words {
            h.write(&word.to_le_bytes());
        }
        h.finish()
    }

    /// Whether two runs are bit-identical (NaN patterns included).
    pub fn bit_identical(&self, other: &Trajectory) -> bool {
        self.statuses == other.statuses
            && self.samples.len() == other.samples.len()
            && self
                .samples
                .iter()
                .zip(&other.samples)
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

/// The output value references of an FMU, by type.
pub fn outputs(fmu: &Fmu) -> (Vec<u32>, Vec<u32>) {
    let of = |t| {
        fmu.description
            .of_type(t)
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.value_reference)
            .collect::<Vec<_>>()
    };
    (of(BaseType::Real), of(BaseType::Boolean))
}

/// Appends every output of `instance` to `trajectory`.
pub fn record(instance: &mut Instance, trajectory: &mut Trajectory) {
    let (reals, booleans) = outputs(instance.fmu());
    let (s, values) = instance.get_real(&reals);
    assert_eq!(
        s,
        Status::Ok,
        "{}: fmi2GetReal {:?}",
        instance.fmu().id,
        instance.log()
    );
    trajectory.samples.extend(values);
    if !booleans.is_empty() {
        let (s, values) = instance.get_boolean(&booleans);
        assert_eq!(s, Status::Ok, "fmi2GetBoolean");
        trajectory
            .samples
            .extend(values.iter().map(|&b| f64::from(b)));
    }
}

/// Seeded, smooth, bounded inputs for one FMU driven alone: every Real input follows
/// `start + a sin(ω t + φ)`, with amplitudes small enough that the plant does not escape.
pub struct SeededInputs {
    vrs: Vec<u32>,
    base: Vec<f64>,
    amplitude: Vec<f64>,
    omega: Vec<f64>,
    phase: Vec<f64>,
}

impl SeededInputs {
    pub fn new(fmu: &Fmu, seed: u64) -> SeededInputs {
        let mut rng = Rng::new(seed);
        let inputs: Vec<_> = fmu
            .description
            .of_type(BaseType::Real)
            .filter(|v| v.causality == Causality::Input)
            .collect();
        let mut s = SeededInputs {
            vrs: inputs.iter().map(|v| v.value_reference).collect(),
            base: Vec::new(),
            amplitude: Vec::new(),
            omega: Vec::new(),
            phase: Vec::new(),
        };
        for v in &inputs {
            let (base, amplitude) = match v.name.as_str() {
                // Hover thrust of the default 1 kg plant plus a little (the plant's command,
                // and the RotorMixer's, which would otherwise sit at f_min = 0).
                "lambda" | "lambda_d" => (9.81, 0.5),
                n if n.starts_with("tau[") || n.starts_with("tau_d[") => (0.0, 0.01),
                n if n.starts_with("tau_e[") => (0.0, 0.01),
                n if n.starts_with("f_e[") => (0.0, 0.2),
                _ => (v.start_real().unwrap_or(0.0), 0.3),
            };
            s.base.push(base);
            s.amplitude.push(amplitude * rng.uniform(0.5, 1.0));
            s.omega.push(rng.uniform(0.5, 6.0));
            s.phase.push(rng.uniform(0.0, std::f64::consts::TAU));
        }
        s
    }

    pub fn values(&self, t: f64) -> Vec<f64> {
        (0..self.vrs.len())
            .map(|i| self.base[i] + self.amplitude[i] * (self.omega[i] * t + self.phase[i]).sin())
            .collect()
    }

    pub fn apply(&self, instance: &mut Instance, t: f64) {
        if !self.vrs.is_empty() {
            let s = instance.set_real(&self.vrs, &self.values(t));
            assert_eq!(s, Status::Ok, "fmi2SetReal {:?}", instance.log());
        }
    }
}

/// One FMU alone, set up at `t = 0` with default parameters and driven by [`SeededInputs`]
/// for `steps` steps of `h`: one step of the run, so that threads can interleave runs.
pub struct SoloRun {
    pub instance: Instance,
    inputs: SeededInputs,
    pub t: f64,
    h: f64,
    steps_left: usize,
    pub trajectory: Trajectory,
}

impl SoloRun {
    pub fn new(fmu: &Arc<Fmu>, name: &str, seed: u64, steps: usize, h: f64) -> SoloRun {
        let mut instance = Instance::expect(fmu, name);
        let s = instance.initialize(0.0, |_| Status::Ok);
        assert!(s <= Status::Warning, "{}: initialization {s:?}", fmu.id);
        let mut run = SoloRun {
            instance,
            inputs: SeededInputs::new(fmu, seed),
            t: 0.0,
            h,
            steps_left: steps,
            trajectory: Trajectory::default(),
        };
        run.inputs.apply(&mut run.instance, 0.0);
        record(&mut run.instance, &mut run.trajectory);
        run
    }

    /// Advances one step; `false` when done.
    pub fn step(&mut self) -> bool {
        if self.steps_left == 0 {
            return false;
        }
        let s = self.instance.do_step(self.t, self.h);
        self.trajectory.statuses.push(s);
        assert_eq!(
            s,
            Status::Ok,
            "{}: fmi2DoStep at t = {}",
            self.instance.fmu().id,
            self.t
        );
        self.t += self.h;
        self.inputs.apply(&mut self.instance, self.t);
        record(&mut self.instance, &mut self.trajectory);
        self.steps_left -= 1;
        true
    }

    pub fn run(mut self) -> Trajectory {
        while self.step() {}
        self.trajectory
    }
}

/// `steps` steps of one FMU alone.
pub fn solo(fmu: &Arc<Fmu>, seed: u64, steps: usize) -> Trajectory {
    SoloRun::new(fmu, &format!("{}-{seed}", fmu.id), seed, steps, 1e-3).run()
}

/// The loaded FMUs a composition draws from, by model identifier.
pub type FmuSet = BTreeMap<String, Arc<Fmu>>;

pub fn fmu_set(fmus: &[Arc<Fmu>]) -> FmuSet {
    fmus.iter().map(|f| (f.id.clone(), f.clone())).collect()
}

/// The closed loops of the paper (docs/design.md, section 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scenario {
    /// Fig. 5: saddle trajectory → tracker → plant, with the controller's 3 % / 5 % errors.
    Tracking,
    /// Fig. 3: as tracking with d3 = +0.2: the plant reports the escape with fmi2Discard.
    Escape,
    /// Fig. 6: plant + worksite + screwdriver rotator about N.
    Screwdriver,
}

impl Scenario {
    pub const ALL: [Scenario; 3] = [Scenario::Tracking, Scenario::Escape, Scenario::Screwdriver];

    pub fn name(self) -> &'static str {
        match self {
            Scenario::Tracking => "tracking",
            Scenario::Escape => "escape",
            Scenario::Screwdriver => "screwdriver",
        }
    }

    pub fn from_name(name: &str) -> Option<Scenario> {
        Scenario::ALL.into_iter().find(|s| s.name() == name)
    }

    pub fn fmu_ids(self) -> &'static [&'static str] {
        match self {
            Scenario::Tracking | Scenario::Escape => {
                &["QuadrotorTool", "ToolTipTracker", "ToolTipTrajectory"]
            }
            Scenario::Screwdriver => &["QuadrotorTool", "Worksite", "ToolRotator"],
        }
    }
}

/// One input exchange: the values of some outputs of one or more instances, set as inputs
/// of another in one `fmi2SetReal`.
struct Link {
    /// The instance whose inputs are set, and their value references.
    to: usize,
    to_vrs: Vec<u32>,
    /// Where the values come from, in the order of `to_vrs`: instances and their outputs.
    from: Vec<(usize, Vec<u32>)>,
    /// The values in passage, allocated once: an exchange allocates nothing.
    values: Vec<f64>,
}

fn names(prefix: &str, shape: &[&str]) -> Vec<String> {
    shape.iter().map(|s| format!("{prefix}{s}")).collect()
}

const V3: [&str; 3] = ["[1]", "[2]", "[3]"];
const M33: [&str; 9] = [
    "[1,1]", "[1,2]", "[1,3]", "[2,1]", "[2,2]", "[2,3]", "[3,1]", "[3,2]", "[3,3]",
];

fn signals(list: &[(&str, &[&str])]) -> Vec<String> {
    list.iter().flat_map(|(p, s)| names(p, s)).collect()
}

/// Sets real parameters by name.
fn set(instance: &mut Instance, values: &[(&str, f64)]) -> Status {
    let vrs: Vec<u32> = values.iter().map(|(n, _)| instance.fmu().vr(n)).collect();
    let v: Vec<f64> = values.iter().map(|&(_, v)| v).collect();
    instance.set_real(&vrs, &v)
}

/// A closed loop of several FMUs, stepped one communication step at a time (Gauss-Seidel
/// through the links in order, then every FMU steps by `h`). The FMUs are taken by the role
/// they play (the model identifiers of [`Scenario::fmu_ids`]), so that other binaries with
/// the same interface (the benchmark's no-work fixtures) can play it.
pub struct Loop {
    pub scenario: Scenario,
    pub instances: Vec<Instance>,
    links: Vec<Link>,
    pub t: f64,
    pub h: f64,
}

impl Loop {
    /// Instantiates and initializes the scenario's FMUs from `fmus` (names `<tag>-<Id>`).
    pub fn new(scenario: Scenario, fmus: &FmuSet, tag: &str) -> Loop {
        Self::with_parameters(scenario, fmus, tag, &[])
    }

    /// As [`Loop::new`], with more real parameters set before initialization, after the
    /// scenario's own: `(role, name, value)`, for instance
    /// `("ToolTipTracker", "swing_damping", 1.0)`.
    pub fn with_parameters(
        scenario: Scenario,
        fmus: &FmuSet,
        tag: &str,
        parameters: &[(&str, &str, f64)],
    ) -> Loop {
        let fmu = |id: &str| {
            fmus.get(id)
                .unwrap_or_else(|| panic!("{scenario:?} needs {id}"))
                .clone()
        };
        let ids = scenario.fmu_ids();
        let mut instances: Vec<Instance> = ids
            .iter()
            .map(|id| Instance::expect(&fmu(id), &format!("{tag}-{id}")))
            .collect();
        let d3 = if scenario == Scenario::Escape {
            0.2
        } else {
            -0.2
        };
        let estimates = [
            ("m", 1.03),
            ("J[1,1]", 0.0206),
            ("J[2,2]", 0.0206),
            ("J[3,3]", 0.0412),
            ("d[3]", d3),
            ("force_sensor_gain", 1.05),
        ];
        for (instance, &id) in instances.iter_mut().zip(ids) {
            let extra: Vec<(&str, f64)> = parameters
                .iter()
                .filter(|(role, _, _)| *role == id)
                .map(|&(_, name, value)| (name, value))
                .collect();
            let s = instance.initialize(0.0, |i| {
                let s = match (scenario, id) {
                    (Scenario::Tracking | Scenario::Escape, "QuadrotorTool") => {
                        // Start at rest with R = I and the tool tip at (0, 0, -1): x = y - d.
                        set(
                            i,
                            &[
                                ("d[3]", d3),
                                ("x[1]", -0.3),
                                ("x[2]", 0.0),
                                ("x[3]", -1.0 - d3),
                            ],
                        )
                    }
                    (_, "ToolTipTracker") => set(i, &estimates),
                    (Scenario::Screwdriver, "QuadrotorTool") => {
                        // Tool tip at the worksite anchor: x = -d.
                        set(i, &[("x[1]", -0.3), ("x[2]", 0.0), ("x[3]", 0.2)])
                    }
                    (Scenario::Screwdriver, "ToolRotator") => {
                        let axis = i.fmu().vr("axis");
                        let s = i.set_integer(&[axis], &[1]);
                        if s != Status::Ok {
                            return s;
                        }
                        set(i, &[("force_sensor_gain", 1.05), ("m", 1.03)])
                    }
                    _ => Status::Ok,
                };
                if s != Status::Ok || extra.is_empty() {
                    return s;
                }
                set(i, &extra)
            });
            assert!(
                s <= Status::Warning,
                "{id}: initialization {s:?}: {:?}",
                instance.log()
            );
        }
        let position = |id: &str| ids.iter().position(|&i| i == id).expect("in the scenario");
        // Outputs and inputs of the same name: `to` takes `from`'s signals, in order.
        let link = |instances: &[Instance], to: &str, from: &[(&str, Vec<String>)]| {
            let to = position(to);
            let vrs = |k: usize, names: &[String]| -> Vec<u32> {
                names.iter().map(|n| instances[k].fmu().vr(n)).collect()
            };
            let to_vrs: Vec<u32> = from.iter().flat_map(|(_, names)| vrs(to, names)).collect();
            Link {
                to,
                values: vec![0.0; to_vrs.len()],
                to_vrs,
                from: from
                    .iter()
                    .map(|(id, names)| (position(id), vrs(position(id), names)))
                    .collect(),
            }
        };
        let state = signals(&[("y", &V3), ("y_dot", &V3), ("R", &M33), ("w", &V3)]);
        let command = signals(&[("lambda", &[""]), ("tau", &V3)]);
        let contact = signals(&[("f_e", &V3), ("tau_e", &V3)]);
        let links = match scenario {
            Scenario::Tracking | Scenario::Escape => vec![
                link(
                    &instances,
                    "ToolTipTracker",
                    &[
                        ("QuadrotorTool", state),
                        (
                            "ToolTipTrajectory",
                            signals(&[("y_d", &V3), ("y_d_dot", &V3), ("y_d_ddot", &V3)]),
                        ),
                    ],
                ),
                link(&instances, "QuadrotorTool", &[("ToolTipTracker", command)]),
            ],
            Scenario::Screwdriver => vec![
                link(&instances, "Worksite", &[("QuadrotorTool", state)]),
                link(
                    &instances,
                    "QuadrotorTool",
                    &[("Worksite", contact.clone())],
                ),
                link(
                    &instances,
                    "ToolRotator",
                    &[
                        ("QuadrotorTool", signals(&[("R", &M33), ("w", &V3)])),
                        ("Worksite", contact),
                    ],
                ),
                link(&instances, "QuadrotorTool", &[("ToolRotator", command)]),
            ],
        };
        Loop {
            scenario,
            instances,
            links,
            t: 0.0,
            h: 1e-3,
        }
    }

    /// Passes every link's values at the current time; allocates nothing. The hot path of
    /// the benchmark: raw calls, statuses compared with fmi2OK, messages only on failure.
    #[inline(always)]
    pub fn exchange(&mut self) {
        let Loop {
            instances, links, ..
        } = self;
        for link in links {
            let mut rest = &mut link.values[..];
            for (from, vrs) in &link.from {
                let source = &instances[*from];
                let (values, tail) = rest.split_at_mut(vrs.len());
                rest = tail;
                // SAFETY: a live instance of its library; `vrs.len()` entries behind both
                // arrays.
                let s = unsafe {
                    (source.fmu().library.f.get_real)(
                        source.raw(),
                        vrs.as_ptr(),
                        vrs.len(),
                        values.as_mut_ptr(),
                    )
                };
                if s != Status::Ok as RawStatus {
                    refused("fmi2GetReal", s, source);
                }
            }
            let to = &instances[link.to];
            // SAFETY: as above.
            let s = unsafe {
                (to.fmu().library.f.set_real)(
                    to.raw(),
                    link.to_vrs.as_ptr(),
                    link.to_vrs.len(),
                    link.values.as_ptr(),
                )
            };
            if s != Status::Ok as RawStatus {
                refused("fmi2SetReal", s, to);
            }
        }
    }

    /// Records every output of every instance.
    pub fn record(&mut self, trajectory: &mut Trajectory) {
        for instance in &mut self.instances {
            record(instance, trajectory);
        }
    }

    /// Steps every instance by `h`; stops at the first status that is not fmi2OK and
    /// returns it (the plant's fmi2Discard at an escape).
    pub fn step(&mut self, trajectory: &mut Trajectory) -> Status {
        self.step_instances(|s| trajectory.statuses.push(s))
    }

    /// `steps` communication steps (exchange, then step), recording nothing and allocating
    /// nothing: the benchmark's loop. Panics at a status that is not fmi2OK.
    pub fn advance(&mut self, steps: usize) {
        for _ in 0..steps {
            self.exchange();
            for instance in &self.instances {
                // SAFETY: a live instance of its library; plain values.
                let s = unsafe {
                    (instance.fmu().library.f.do_step)(instance.raw(), self.t, self.h, FMI2_TRUE)
                };
                if s != Status::Ok as RawStatus {
                    refused("fmi2DoStep", s, instance);
                }
            }
            self.t += self.h;
        }
    }

    fn step_instances(&mut self, mut seen: impl FnMut(Status)) -> Status {
        for instance in &mut self.instances {
            let s = instance.do_step(self.t, self.h);
            seen(s);
            if s != Status::Ok {
                return s;
            }
        }
        self.t += self.h;
        Status::Ok
    }

    /// The instance that plays `id` (a model identifier of [`Scenario::fmu_ids`]).
    pub fn instance(&mut self, id: &str) -> &mut Instance {
        let k = self
            .scenario
            .fmu_ids()
            .iter()
            .position(|&i| i == id)
            .unwrap_or_else(|| panic!("no {id} in the loop"));
        &mut self.instances[k]
    }
}

/// The panic of the loop's hot path, out of its way.
#[cold]
#[inline(never)]
fn refused(call: &str, raw: RawStatus, instance: &Instance) -> ! {
    panic!(
        "{}: {call} returned {raw} ({:?}) at the loop's step; log {:?}",
        instance.name(),
        Status::from_raw(raw),
        instance.log()
    )
}

/// Runs `scenario` for up to `steps` steps of 1 ms (an escape ends it early).
pub fn closed_loop(scenario: Scenario, fmus: &FmuSet, steps: usize, tag: &str) -> Trajectory {
    let mut l = Loop::new(scenario, fmus, tag);
    let mut trajectory = Trajectory::default();
    for step in 0..=steps {
        l.exchange();
        l.record(&mut trajectory);
        if step == steps {
            break;
        }
        match l.step(&mut trajectory) {
            Status::Ok => {}
            Status::Discard => {
                // The plant escaped: its last good state is kept and recorded.
                l.record(&mut trajectory);
                break;
            }
            other => panic!("{scenario:?}: fmi2DoStep returned {other:?}"),
        }
    }
    trajectory
}
