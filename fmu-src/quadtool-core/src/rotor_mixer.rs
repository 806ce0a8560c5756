//! The rotor mixer (beyond the paper): what four real rotors in an X layout can deliver of a
//! commanded thrust `λ_d` and torque `τ_d`, and the first-order lag of their motors.
//!
//! Rotor `i` sits at `l (cos ψ_i, sin ψ_i, 0)` in {B} (N-E-D), `ψ_i` = 45°, 135°, 225°, 315°,
//! pushes with `f_i` along −D and drags the body about D with `s_i c_τ f_i`,
//! `s = (+1, −1, +1, −1)`. So `(λ, τ) = M f` with, writing `k = l/√2`,
//!
//! ```text
//!       ⎡  1   1   1   1 ⎤
//!   M = ⎢ −k  −k   k   k ⎥   (τ1 = −Σ l sin ψ_i f_i)
//!       ⎢  k  −k  −k   k ⎥   (τ2 =  Σ l cos ψ_i f_i)
//!       ⎣  c  −c   c  −c ⎦   (τ3 =  Σ s_i c_τ f_i)
//! ```
//!
//! `M = D H` with `D = diag(1, k, k, c_τ)` and `H` a ±1 matrix with orthogonal rows,
//! `H Hᵀ = 4 I`; so `M⁻¹ = Hᵀ D⁻¹ / 4`, in closed form.

use std::f64::consts::FRAC_1_SQRT_2;
use std::fmt;

use nalgebra::{Matrix4, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::validate;

/// The signs of `M`: row 0 thrust, rows 1-3 the torques about N, E, D.
const SIGNS: [[f64; 4]; 4] = [
    [1.0, 1.0, 1.0, 1.0],
    [-1.0, -1.0, 1.0, 1.0],
    [1.0, -1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0, -1.0],
];

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MixerParameters {
    /// `l`, m: distance of each rotor from the centre of mass.
    pub arm_length: f64,
    /// `c_τ`, m: drag torque per unit thrust.
    pub yaw_coefficient: f64,
    /// Least thrust of one rotor, N.
    pub f_min: f64,
    /// Greatest thrust of one rotor, N.
    pub f_max: f64,
    /// `T_m`, s: motor time constant (0: the rotors follow at once).
    pub motor_time_constant: f64,
}

impl Default for MixerParameters {
    fn default() -> Self {
        Self {
            arm_length: 0.2,
            yaw_coefficient: 0.016,
            f_min: 0.0,
            f_max: 6.0,
            motor_time_constant: 0.02,
        }
    }
}

/// A parameter value the mixer accepts but that no real rotor has.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MixerWarning {
    /// `f_min < 0`: rotors that pull as well as push (an idealisation, e.g. to compare with
    /// the plant driven directly).
    ReversibleRotors { f_min: f64 },
}

impl fmt::Display for MixerWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MixerWarning::ReversibleRotors { f_min } => write!(
                f,
                "f_min = {f_min} < 0: the rotors pull as well as push, which fixed-pitch rotors \
                 cannot; use f_min >= 0 for real rotors"
            ),
        }
    }
}

impl MixerParameters {
    pub fn validate(&self) -> Result<Vec<MixerWarning>, ParameterError> {
        validate::positive("arm_length", self.arm_length, "the rotor arm length in m")?;
        validate::positive(
            "yaw_coefficient",
            self.yaw_coefficient,
            "the rotor drag torque per unit thrust in m",
        )?;
        validate::finite("f_min", self.f_min, "the least rotor thrust in N")?;
        validate::finite("f_max", self.f_max, "the greatest rotor thrust in N")?;
        if self.f_max <= self.f_min {
            return Err(validate::refuse(
                "f_max",
                format!(
                    "f_max = {} must be greater than f_min = {} (the rotor thrust range in N)",
                    self.f_max, self.f_min
                ),
            ));
        }
        validate::non_negative(
            "motor_time_constant",
            self.motor_time_constant,
            "the motor time constant in s; 0 = the rotors follow at once",
        )?;
        Ok(if self.f_min < 0.0 {
            vec![MixerWarning::ReversibleRotors { f_min: self.f_min }]
        } else {
            Vec::new()
        })
    }

    /// `k = l/√2`, the lever of each rotor about the N and E axes.
    fn lever(&self) -> f64 {
        self.arm_length * FRAC_1_SQRT_2
    }

    /// The scale of each row of `M`: `D = diag(1, k, k, c_τ)`.
    fn row_scales(&self) -> [f64; 4] {
        let k = self.lever();
        [1.0, k, k, self.yaw_coefficient]
    }

    /// The mixer `M`: `(λ, τ) = M f`.
    pub fn mixer(&self) -> Matrix4<f64> {
        let d = self.row_scales();
        Matrix4::from_fn(|row, rotor| d[row] * SIGNS[row][rotor])
    }

    /// The allocation `M⁻¹ = Hᵀ D⁻¹ / 4`.
    pub fn allocation(&self) -> Matrix4<f64> {
        let d = self.row_scales();
        Matrix4::from_fn(|rotor, row| SIGNS[row][rotor] / (4.0 * d[row]))
    }

    /// `(λ, τ)` that the rotor thrusts `f` deliver: `M f`.
    pub fn delivered(&self, f: &Vector4<f64>) -> (f64, Vector3<f64>) {
        let wrench = self.mixer() * f;
        (wrench[0], Vector3::new(wrench[1], wrench[2], wrench[3]))
    }

    /// The rotor thrusts that deliver as much of `(λ_d, τ_d)` as the limits allow, and what
    /// had to be given up. Inside the limits this is `M⁻¹ (λ_d, τ_d)`. Outside, in this
    /// order: the yaw torque is scaled towards 0 (by the largest feasible fraction), then,
    /// with no yaw torque left, roll and pitch torque are scaled together (direction kept),
    /// then, with no torque left, the thrust is clamped to `[4 f_min, 4 f_max]`; finally each
    /// rotor is clamped to `[f_min, f_max]`, which removes only round-off. Each fraction is
    /// the least of one closed-form bound per rotor: no iteration.
    pub fn allocate(&self, thrust: f64, torque: &Vector3<f64>) -> Allocation {
        let (low, high) = (self.f_min, self.f_max);
        let inverse = self.allocation();
        let column = |j: usize| Vector4::from_fn(|i, _| inverse[(i, j)]);
        let thrust_part = column(0) * thrust;
        let roll_pitch = column(1) * torque[0] + column(2) * torque[1];
        let yaw = column(3) * torque[2];
        let inside = |f: &Vector4<f64>| f.iter().all(|&f_i| (low..=high).contains(&f_i));

        let full = thrust_part + roll_pitch + yaw;
        let (commanded, give_up, thrust_kept, torque_kept) = if inside(&full) {
            (full, GiveUp::Nothing, thrust, *torque)
        } else if inside(&(thrust_part + roll_pitch)) {
            let base = thrust_part + roll_pitch;
            let kept = largest_fraction(&base, &yaw, low, high);
            let torque_kept = Vector3::new(torque[0], torque[1], kept * torque[2]);
            (base + yaw * kept, GiveUp::Yaw { kept }, thrust, torque_kept)
        } else if (low..=high).contains(&(thrust / 4.0)) {
            let kept = largest_fraction(&thrust_part, &roll_pitch, low, high);
            let torque_kept = Vector3::new(kept * torque[0], kept * torque[1], 0.0);
            (
                thrust_part + roll_pitch * kept,
                GiveUp::RollPitch { kept },
                thrust,
                torque_kept,
            )
        } else {
            let clamped = thrust.clamp(4.0 * low, 4.0 * high);
            (
                Vector4::repeat(clamped / 4.0),
                GiveUp::Thrust,
                clamped,
                Vector3::zeros(),
            )
        };
        Allocation {
            rotor_thrust: commanded.map(|f_i| f_i.clamp(low, high)),
            give_up,
            thrust_kept,
            torque_kept,
        }
    }

    /// The motor lag over `h`, exact for a command `f_c` held over the step:
    /// `f(t+h) = f_c + (f(t) − f_c) e^{−h/T_m}`; with `T_m = 0`, `f_c`.
    pub fn lag(&self, f: &Vector4<f64>, commanded: &Vector4<f64>, h: f64) -> Vector4<f64> {
        if self.motor_time_constant == 0.0 {
            return *commanded;
        }
        let decay = (-h / self.motor_time_constant).exp();
        commanded + (f - commanded) * decay
    }
}

/// The largest `s` in `[0, 1]` with `base + s·part` inside `[low, high]`, for `base` inside:
/// each rotor whose `part` points out bounds `s` by the distance to the limit it moves to.
fn largest_fraction(base: &Vector4<f64>, part: &Vector4<f64>, low: f64, high: f64) -> f64 {
    base.iter()
        .zip(part.iter())
        .map(|(&b, &p)| {
            if p > 0.0 {
                (high - b) / p
            } else if p < 0.0 {
                (low - b) / p
            } else {
                1.0
            }
        })
        .fold(1.0, f64::min)
        .max(0.0)
}

/// What an allocation had to give up of the command.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum GiveUp {
    /// The command is inside the limits: nothing.
    #[default]
    Nothing,
    /// Part of the yaw torque: the fraction `kept` of it remains.
    Yaw { kept: f64 },
    /// All of the yaw torque and part of the roll and pitch torque (`kept` of it).
    RollPitch { kept: f64 },
    /// All torque, and the thrust was clamped to `[4 f_min, 4 f_max]`.
    Thrust,
}

impl GiveUp {
    /// The stage of the give-up order reached: 0 nothing, 1 yaw, 2 roll and pitch, 3 thrust.
    pub fn stage(&self) -> i32 {
        match self {
            GiveUp::Nothing => 0,
            GiveUp::Yaw { .. } => 1,
            GiveUp::RollPitch { .. } => 2,
            GiveUp::Thrust => 3,
        }
    }
}

/// The rotor thrusts commanded for one `(λ_d, τ_d)`; by default all zero, nothing given up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Allocation {
    /// `f_c`, N, each in `[f_min, f_max]`.
    pub rotor_thrust: Vector4<f64>,
    pub give_up: GiveUp,
    /// The thrust (N) and torque (N m) kept of the command, which `M f_c` delivers up to
    /// round-off: each depends on the commands the give-up order makes it depend on.
    pub thrust_kept: f64,
    pub torque_kept: Vector3<f64>,
}

impl Allocation {
    /// Whether the allocation had to give up part of the command.
    pub fn saturated(&self) -> bool {
        self.give_up != GiveUp::Nothing
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    fn wide() -> MixerParameters {
        MixerParameters {
            f_min: -1e3,
            f_max: 1e3,
            ..MixerParameters::default()
        }
    }

    #[test]
    fn allocation_inverts_the_mixer() {
        let mut rng = Rng::new(12);
        let mut worst: f64 = 0.0;
        for _ in 0..100 {
            let p = MixerParameters {
                arm_length: rng.uniform(0.05, 1.0),
                yaw_coefficient: rng.uniform(0.001, 0.1),
                ..MixerParameters::default()
            };
            let error = (p.mixer() * p.allocation() - Matrix4::identity()).amax();
            assert!(error <= 4.0 * f64::EPSILON, "M M⁻¹ − I: {error}");
            let error = (p.allocation() * p.mixer() - Matrix4::identity()).amax();
            assert!(error <= 4.0 * f64::EPSILON, "M⁻¹ M − I: {error}");
            worst = worst.max(error);
        }
        println!("largest |M M⁻¹ − I|, |M⁻¹ M − I|: {worst:e}");
    }

    #[test]
    fn mixer_is_the_x_layout() {
        // Each column from the geometry of its rotor, independently of the sign table.
        let p = MixerParameters::default();
        let m = p.mixer();
        for i in 0..4 {
            let psi = (45.0 + 90.0 * i as f64).to_radians();
            let s = if i % 2 == 0 { 1.0 } else { -1.0 };
            let column = [
                1.0,
                -p.arm_length * psi.sin(),
                p.arm_length * psi.cos(),
                s * p.yaw_coefficient,
            ];
            for (row, expected) in column.iter().enumerate() {
                assert!((m[(row, i)] - expected).abs() <= 1e-15, "M[{row},{i}]");
            }
        }
    }

    #[test]
    fn inside_the_limits_the_command_is_delivered_exactly() {
        let p = MixerParameters::default();
        let mut rng = Rng::new(7);
        let mut checked = 0;
        let mut worst: f64 = 0.0;
        for _ in 0..1000 {
            let thrust = rng.uniform(0.0, 24.0);
            let torque = Vector3::new(
                rng.uniform(-0.5, 0.5),
                rng.uniform(-0.5, 0.5),
                rng.uniform(-0.05, 0.05),
            );
            let allocation = p.allocate(thrust, &torque);
            if allocation.saturated() {
                continue;
            }
            checked += 1;
            let (lambda, tau) = p.delivered(&allocation.rotor_thrust);
            assert!((lambda - thrust).abs() <= 8.0 * f64::EPSILON * 24.0);
            assert!((tau - torque).amax() <= 8.0 * f64::EPSILON * 24.0);
            worst = worst
                .max((lambda - thrust).abs())
                .max((tau - torque).amax());
        }
        println!("largest |M f − (λ_d, τ_d)| inside the limits: {worst:e} (N, N m)");
        assert!(checked > 300, "only {checked} commands inside the limits");
    }

    #[test]
    fn hover_is_four_equal_thrusts() {
        let p = MixerParameters::default();
        let allocation = p.allocate(9.81, &Vector3::zeros());
        assert_eq!(allocation.give_up, GiveUp::Nothing);
        assert_eq!(allocation.rotor_thrust, Vector4::repeat(9.81 / 4.0));
    }

    /// Checks that `allocation` keeps exactly the fraction it reports: the rotors deliver the
    /// thrust, the kept torques, and one rotor sits on a limit (the fraction is the largest).
    fn assert_on_limit(p: &MixerParameters, allocation: &Allocation) {
        let on_limit = allocation
            .rotor_thrust
            .iter()
            .any(|&f| (f - p.f_min).abs() <= 1e-12 || (f - p.f_max).abs() <= 1e-12);
        assert!(on_limit, "{allocation:?}");
    }

    /// The allocation of `(thrust, torque)`, which must reach give-up `stage` (1 yaw, 2 roll
    /// and pitch) keeping a fraction strictly between 0 and 1 of it, with some rotor on a
    /// limit and the thrust delivered: that fraction and the torque delivered.
    fn partly_given_up(
        p: &MixerParameters,
        thrust: f64,
        torque: &Vector3<f64>,
        stage: i32,
    ) -> (f64, Vector3<f64>) {
        let allocation = p.allocate(thrust, torque);
        let kept = match allocation.give_up {
            GiveUp::Yaw { kept } | GiveUp::RollPitch { kept }
                if allocation.give_up.stage() == stage =>
            {
                kept
            }
            _ => panic!("not give-up stage {stage}: {allocation:?}"),
        };
        assert!(kept > 0.0 && kept < 1.0);
        assert_on_limit(p, &allocation);
        let (lambda, tau) = p.delivered(&allocation.rotor_thrust);
        assert!((lambda - thrust).abs() <= 1e-14);
        (kept, tau)
    }

    #[test]
    fn yaw_is_given_up_first() {
        let p = MixerParameters::default();
        let (thrust, torque) = (9.81, Vector3::new(0.3, -0.2, 0.2));
        let (kept, tau) = partly_given_up(&p, thrust, &torque, 1);
        assert!((tau.xy() - torque.xy()).amax() <= 1e-14);
        assert!((tau[2] - kept * torque[2]).abs() <= 1e-14);
        // The largest fraction: a little more yaw leaves the limits.
        let more = p.allocation() * Vector4::new(thrust, 0.3, -0.2, 0.2 * (kept + 1e-9));
        assert!(more.iter().any(|&f| f > p.f_max || f < p.f_min));
    }

    #[test]
    fn roll_and_pitch_are_scaled_together_with_no_yaw_left() {
        let p = MixerParameters::default();
        let (thrust, torque) = (9.81, Vector3::new(3.0, -2.0, 0.05));
        let (kept, tau) = partly_given_up(&p, thrust, &torque, 2);
        assert!((tau.xy() - kept * torque.xy()).amax() <= 1e-14);
        assert!(tau[2].abs() <= 1e-15);
        // Hover thrust 2.45 N per rotor, 0 N below: the direction of (τ1, τ2) is kept.
        assert!((tau[0] * torque[1] - tau[1] * torque[0]).abs() <= 1e-14);
    }

    #[test]
    fn thrust_is_clamped_last() {
        let p = MixerParameters::default();
        let torque = Vector3::new(0.5, 0.5, 0.05);
        let up = p.allocate(30.0, &torque);
        assert_eq!(up.give_up, GiveUp::Thrust);
        assert_eq!(up.rotor_thrust, Vector4::repeat(p.f_max));
        let down = p.allocate(-4.5, &torque);
        assert_eq!(down.give_up, GiveUp::Thrust);
        assert_eq!(down.rotor_thrust, Vector4::repeat(p.f_min));
    }

    #[test]
    fn every_allocation_is_inside_the_limits_and_deterministic() {
        let p = MixerParameters::default();
        let mut rng = Rng::new(3);
        for _ in 0..1000 {
            let thrust = rng.uniform(-10.0, 40.0);
            let torque = rng.vector(5.0);
            let allocation = p.allocate(thrust, &torque);
            assert!(
                allocation
                    .rotor_thrust
                    .iter()
                    .all(|&f| (p.f_min..=p.f_max).contains(&f))
            );
            // What the rotors deliver is what the allocation says it kept.
            let (lambda, tau) = p.delivered(&allocation.rotor_thrust);
            assert!(
                (lambda - allocation.thrust_kept).abs() <= 1e-13,
                "{allocation:?}"
            );
            assert!(
                (tau - allocation.torque_kept).amax() <= 1e-13,
                "{allocation:?}"
            );
            assert_eq!(allocation, p.allocate(thrust, &torque));
        }
    }

    #[test]
    fn wide_limits_never_saturate() {
        let p = wide();
        let allocation = p.allocate(-4.5, &Vector3::new(10.0, -12.0, 1.0));
        assert_eq!(allocation.give_up, GiveUp::Nothing);
    }

    #[test]
    fn lag_is_the_exact_exponential_for_any_step() {
        let p = MixerParameters::default();
        let f = Vector4::new(0.0, 1.0, 6.0, 2.5);
        let commanded = Vector4::new(3.0, 3.0, 0.5, 2.5);
        let (mut worst, mut worst_halves): (f64, f64) = (0.0, 0.0);
        for h in [1e-6, 1e-3, 0.02, 0.1, 1.0, 100.0] {
            let lagged = p.lag(&f, &commanded, h);
            for i in 0..4 {
                let expected = commanded[i] + (f[i] - commanded[i]) * (-h / 0.02_f64).exp();
                assert!((lagged[i] - expected).abs() <= 4.0 * f64::EPSILON * 6.0);
                worst = worst.max((lagged[i] - expected).abs());
            }
            let halves = p.lag(&p.lag(&f, &commanded, h / 2.0), &commanded, h / 2.0);
            assert!(
                (halves - lagged).amax() <= 16.0 * f64::EPSILON * 6.0,
                "h = {h}"
            );
            worst_halves = worst_halves.max((halves - lagged).amax());
        }
        println!(
            "lag: largest error {worst:e} N against the formula, {worst_halves:e} N two h/2 against one h"
        );
        assert_eq!(p.lag(&f, &commanded, 1e3), commanded);
    }

    #[test]
    fn no_motor_lag_passes_the_command_through() {
        let p = MixerParameters {
            motor_time_constant: 0.0,
            ..MixerParameters::default()
        };
        let commanded = Vector4::new(3.0, 1.0, 0.5, 2.5);
        for h in [1e-9, 1e-3, 1.0] {
            assert_eq!(p.lag(&Vector4::zeros(), &commanded, h), commanded);
        }
    }

    #[test]
    fn validate_refuses_each_bad_parameter_by_name() {
        let base = MixerParameters::default();
        assert_eq!(base.validate(), Ok(Vec::new()));
        let cases = [
            (
                "arm_length",
                MixerParameters {
                    arm_length: 0.0,
                    ..base
                },
            ),
            (
                "arm_length",
                MixerParameters {
                    arm_length: f64::NAN,
                    ..base
                },
            ),
            (
                "yaw_coefficient",
                MixerParameters {
                    yaw_coefficient: -0.01,
                    ..base
                },
            ),
            (
                "yaw_coefficient",
                MixerParameters {
                    yaw_coefficient: 0.0,
                    ..base
                },
            ),
            ("f_max", MixerParameters { f_max: 0.0, ..base }),
            (
                "f_max",
                MixerParameters {
                    f_max: f64::INFINITY,
                    ..base
                },
            ),
            (
                "f_min",
                MixerParameters {
                    f_min: f64::NAN,
                    ..base
                },
            ),
            (
                "motor_time_constant",
                MixerParameters {
                    motor_time_constant: -1e-3,
                    ..base
                },
            ),
            (
                "motor_time_constant",
                MixerParameters {
                    motor_time_constant: f64::INFINITY,
                    ..base
                },
            ),
        ];
        for (parameter, p) in cases {
            assert_eq!(p.validate().expect_err(parameter).parameter, parameter);
        }
        assert_eq!(
            wide().validate(),
            Ok(vec![MixerWarning::ReversibleRotors { f_min: -1e3 }])
        );
    }
}
