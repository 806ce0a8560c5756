//! Choosing a call's arguments: its target, value references and values, state handles;
//! well-formed in a tame call, often adversarial otherwise.

use std::ptr;

use super::Fuzzer;
use super::model::*;
use crate::ffi::*;
use crate::model_description::{BaseType, ScalarVariable};

/// The state handles of the instances whose index `keep` accepts, in order (all but the
/// target's). `handles` has each instance's handles with the model's snapshot of each.
pub(super) fn handles_where<'a, S: 'a>(
    handles: impl Iterator<Item = &'a [(usize, S)]>,
    keep: impl Fn(usize) -> bool,
) -> Vec<usize> {
    handles
        .enumerate()
        .filter(|(j, _)| keep(*j))
        .flat_map(|(_, h)| h.iter().map(|h| h.0))
        .collect()
}

impl Fuzzer<'_> {
    /// True with probability `p` in an adversarial call, never in a well-formed one.
    pub(super) fn odd(&mut self, p: f64) -> bool {
        !self.tame && self.rng.chance(p)
    }

    /// An option by weight in an adversarial call; the first (well-formed) one otherwise.
    pub(super) fn choose(&mut self, weights: &[u32]) -> usize {
        if self.tame {
            0
        } else {
            self.rng.weighted(weights)
        }
    }

    pub(super) fn pick_target(&mut self) -> Target {
        if self.lives.is_empty() || self.odd(0.06) {
            return match self.rng.below(4) {
                0 | 1 => Target::Null,
                2 => Target::Foreign,
                _ => Target::Fake(self.rng.below(self.fakes.len())),
            };
        }
        // The states that are hard to reach get their share of calls.
        let rare: Vec<usize> = (0..self.lives.len())
            .filter(|&i| matches!(self.lives[i].snap.phase, Phase::StepFailed | Phase::Error))
            .collect();
        if !rare.is_empty() && self.rng.chance(0.7) {
            return Target::Live(*self.rng.pick(&rare));
        }
        Target::Live(self.rng.below(self.lives.len()))
    }

    pub(super) fn component(&mut self, target: Target) -> Component {
        match target {
            Target::Live(i) => self.lives[i].component,
            Target::Null => ptr::null_mut(),
            Target::Foreign => self.foreign_component,
            Target::Fake(i) => self.fakes[i].as_mut_ptr().cast(),
        }
    }

    pub(super) fn phase_of(&self, target: Target) -> Option<Phase> {
        match target {
            Target::Live(i) => Some(self.lives[i].snap.phase),
            _ => None,
        }
    }

    /// A prediction for a call on a target that is no instance of this FMU.
    pub(super) fn not_mine(target: Target, function: Function) -> Prediction {
        match target {
            Target::Foreign => error(format!(
                "{}: this component was instantiated from another FMU",
                function.name()
            )),
            _ => Prediction {
                expect: Expect::Is(Status::Error),
                reasons: Vec::new(),
            },
        }
    }

    /// Value references for a call of type `t`: mostly of that type, sometimes of another,
    /// unknown, or duplicated. Returns them and whether all are of type `t`.
    pub(super) fn vrs(&mut self, t: BaseType) -> (Vec<u32>, bool) {
        let of_type: Vec<u32> = self
            .target
            .description
            .of_type(t)
            .map(|v| v.value_reference)
            .collect();
        let end = self.target.description.vr_end();
        let n = match self.rng.weighted(&[5, 40, 45, 10]) {
            0 => 0,
            1 => 1,
            2 => 2 + self.rng.below(7),
            _ => of_type.len().max(1),
        };
        let mut out = Vec::with_capacity(n);
        let mut all_typed = true;
        for k in 0..n {
            let choice = self.choose(&[84, 6, 6, 4]);
            let vr = match choice {
                0 if !of_type.is_empty() => {
                    if n == of_type.len() && k < of_type.len() {
                        of_type[k]
                    } else {
                        *self.rng.pick(&of_type)
                    }
                }
                3 if !out.is_empty() => *self.rng.pick(&out),
                1 | 3 => self.rng.below(end as usize) as u32,
                _ => match self.rng.below(4) {
                    0 => end,
                    1 => u32::MAX,
                    2 => end + self.rng.below(1000) as u32,
                    _ => self.rng.next_u64() as u32 | 0x8000_0000,
                },
            };
            let typed = self
                .variables
                .get(vr as usize)
                .and_then(Option::as_ref)
                .is_some_and(|v| v.base_type == t);
            all_typed &= typed;
            out.push(vr);
        }
        (out, all_typed)
    }

    /// A Real for `vr`: returns it and whether it is sane (outputs stay finite with it).
    pub(super) fn real_value(&mut self, vr: u32) -> (f64, bool) {
        let v = self.variables.get(vr as usize).and_then(Option::as_ref);
        let start = v.and_then(ScalarVariable::start_real).unwrap_or(0.0);
        let name = v.map(|v| v.name.clone()).unwrap_or_default();
        let (value, sane) = match self.choose(&[55, 12, 10, 6, 17]) {
            0 => (
                start + self.rng.uniform(-0.5, 0.5) * start.abs().max(1.0),
                true,
            ),
            1 => (start, true),
            2 => (
                self.rng.uniform(1e3, 1e8) * if self.rng.chance(0.5) { 1.0 } else { -1.0 },
                false,
            ),
            3 => (
                *self.rng.pick(&[
                    1e300,
                    -1e300,
                    f64::MAX,
                    f64::MIN,
                    f64::MIN_POSITIVE,
                    5e-324,
                    -5e-324,
                ]),
                false,
            ),
            _ => (
                *self
                    .rng
                    .pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, -f64::NAN]),
                false,
            ),
        };
        // The plant's work per step is h / max_internal_step RK4 sub-steps, with no upper
        // bound (see docs/misuse-matrix.md): keep the sub-step at least 0.1 ms so that no
        // call runs for long. Negative and non-finite values still get through (refused).
        if self.is_plant && name == "max_internal_step" && (0.0..1e-4).contains(&value) {
            return (1e-4, false);
        }
        // Rotation-matrix inputs other than R = I make no rotation: outputs may be refused.
        let sane = sane && !name.starts_with("R[") || (name.starts_with("R[") && value == start);
        (value, sane)
    }

    pub(super) fn integer_value(&mut self) -> i32 {
        match self.choose(&[60, 40]) {
            0 => 1 + self.rng.below(3) as i32,
            _ => {
                let random = self.rng.next_u64() as i32;
                *self.rng.pick(&[0, -1, 4, 7, i32::MIN, i32::MAX, random])
            }
        }
    }

    pub(super) fn boolean_value(&mut self) -> Boolean {
        match self.choose(&[85, 15]) {
            0 => self.rng.below(2) as Boolean,
            _ => *self.rng.pick(&[2, -1, 255, i32::MIN]),
        }
    }

    /// A state handle for `target`: mostly one of its own, else NULL, freed, another
    /// instance's, or made up.
    pub(super) fn handle_for(&mut self, target: Target) -> FmuState {
        // Collected exactly as long (not through `handles_where`): the FMU's heap, and so
        // which freed handle addresses come back, depends on the host's allocations too.
        let own: Vec<usize> = match target {
            Target::Live(i) => self.lives[i].handles.iter().map(|h| h.0).collect(),
            _ => Vec::new(),
        };
        match self.choose(&[70, 6, 10, 8, 6]) {
            0 if !own.is_empty() => *self.rng.pick(&own) as FmuState,
            2 if !self.stale.is_empty() => *self.rng.pick(&self.stale) as FmuState,
            3 => {
                let others = handles_where(self.lives.iter().map(|l| &l.handles[..]), |j| {
                    Target::Live(j) != target
                });
                if others.is_empty() {
                    ptr::null_mut()
                } else {
                    *self.rng.pick(&others) as FmuState
                }
            }
            4 => (*self.rng.pick(&[1usize, 8, 0xdead_beef, usize::MAX - 7])) as FmuState,
            _ => ptr::null_mut(),
        }
    }

    pub(super) fn handle_index(&self, target: Target, handle: FmuState) -> Option<usize> {
        match target {
            Target::Live(i) => self.lives[i]
                .handles
                .iter()
                .position(|h| h.0 == handle as usize),
            _ => None,
        }
    }

    pub(super) fn live(&mut self, target: Target) -> Option<&mut Live> {
        match target {
            Target::Live(i) => Some(&mut self.lives[i]),
            _ => None,
        }
    }
}

/// `p`, or NULL where the call passes NULL for it.
pub(super) fn or_null<T>(null: bool, p: *const T) -> *const T {
    if null { ptr::null() } else { p }
}

/// `p`, or NULL where the call passes NULL for it.
pub(super) fn or_null_mut<T>(null: bool, p: *mut T) -> *mut T {
    if null { ptr::null_mut() } else { p }
}

/// A call's `fmi2FMUstate*` argument as the trace shows it.
pub(super) fn shown_state_pointer(null: bool, handle: FmuState) -> String {
    if null {
        "NULL".to_owned()
    } else {
        format!("&{handle:p}")
    }
}
