//! The rotor mixer (beyond the paper): what real rotors can deliver of a commanded thrust
//! `λ_d` and torque `τ_d`, and the first-order lag of their motors.
//!
//! Any multirotor of up to [`MAX_ROTORS`] rotors (Interface v3): rotor `i` sits at `p_i` in
//! {B}, pushes with `f_i ∈ [f_min, f_max]` along its unit axis `a_i` and drags the body with
//! `−s_i c_τ f_i a_i` (spin `s_i = ±1`). The wrench `v = (λ, τ1, τ2, τ3, F1, F2) = B f`, with
//! `λ = −F3` and `τ = Σ (p_i × a_i − s_i c_τ a_i) f_i`, `F = Σ f_i a_i`; see [`Layout`] for the
//! built-in geometries and [`Allocator`] for the two allocations.
//!
//! The quad X (layout 1, Interface v2):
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

use nalgebra::{DMatrix, DVector, Matrix4, SMatrix, SVector, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::bounded_least_squares;
use crate::validate;

/// The most rotors a layout may have.
pub const MAX_ROTORS: usize = 8;
/// One value per rotor; 0 past the layout's rotor count.
pub type Rotors = SVector<f64, MAX_ROTORS>;
/// One row per rotor: its position or axis in {B}.
pub type RotorVectors = SMatrix<f64, MAX_ROTORS, 3>;
/// `v = (λ, τ1, τ2, τ3, F1, F2)`: thrust along −D, torque, and the force along N and E, in {B}.
pub type Wrench = SVector<f64, 6>;
/// `B`: the wrench of each rotor per unit thrust, one column per rotor (0 past the count).
pub type Effectiveness = SMatrix<f64, 6, MAX_ROTORS>;

/// `ε` of the allocation's regularisation `ε ‖f − f₀‖²` (in the units of the weighted
/// wrench squared per N²): small enough that inside the limits `B f` equals the command to
/// `ε / σ²` of it (σ the smallest nonzero singular value of `W B`, about 0.03 for the yaw
/// row at the default weights: 1e-12 relative), large enough to pick one `f` where the
/// rotors are redundant (the hexa X).
pub const REGULARIZATION: f64 = 1e-15;

/// A command `B f − v_d` that differs by more than this (N, N m) counts as given up.
pub const GIVE_UP_TOLERANCE: f64 = 1e-9;

validate::coded_enum! {
    /// The rotor geometry.
    pub enum Layout for "layout" {
        /// 1: four rotors in an X, `ψ_i = 45° + 90° (i − 1)`, all pushing along −D (v2).
        QuadX = 1, "quad X";
        /// 2: six rotors, `ψ_i = 30° + 60° (i − 1)`, all pushing along −D, spins alternating.
        HexaX = 2, "hexa X";
        /// 3: the hexa X with each axis tilted about its own arm by `±tilt`, alternating
        /// (fully actuated for tilt ≠ 0: Rajappa et al. 2015, Ryll et al. 2019).
        TiltedHexa = 3, "tilted hexa";
        /// 4: `rotor_count` rotors at `rotor_position`, along `rotor_axis`, with `rotor_spin`.
        Custom = 4, "custom";
    }
}

validate::coded_enum! {
    /// How the command is shared among the rotors.
    pub enum Allocator for "allocation" {
        /// 1: the closed-form inverse with v2's give-up order (quad X only).
        GiveUpOrder = 1, "sequential give-up (quad X)";
        /// 2: bounded weighted least squares, solved by an active-set method.
        WeightedLeastSquares = 2, "bounded weighted least squares";
    }
}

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
    /// Code of the [`Layout`].
    pub layout: i32,
    /// Code of the [`Allocator`].
    pub allocation: i32,
    /// The tilt of the tilted hexa's axes about their arms, rad.
    pub tilt: f64,
    /// The custom layout's rotor count (1..=8), positions (m), axes and spins (±1).
    pub rotor_count: i32,
    pub rotor_position: RotorVectors,
    pub rotor_axis: RotorVectors,
    pub rotor_spin: Rotors,
    /// `W`'s diagonal: thrust, roll and pitch torque, yaw torque, lateral force.
    pub weight_thrust: f64,
    pub weight_roll_pitch: f64,
    pub weight_yaw: f64,
    pub weight_lateral: f64,
    /// The spin-down time constant, s, for a rotor whose command is below its thrust;
    /// negative: the same as `motor_time_constant`.
    pub motor_time_constant_down: f64,
}

impl Default for MixerParameters {
    fn default() -> Self {
        // The custom layout starts as the quad X.
        let mut rotor_position = RotorVectors::zeros();
        let mut rotor_axis = RotorVectors::zeros();
        let mut rotor_spin = Rotors::zeros();
        for i in 0..4 {
            let psi = (45.0 + 90.0 * i as f64).to_radians();
            rotor_position[(i, 0)] = 0.2 * psi.cos();
            rotor_position[(i, 1)] = 0.2 * psi.sin();
            rotor_axis[(i, 2)] = -1.0;
            rotor_spin[i] = if i % 2 == 0 { 1.0 } else { -1.0 };
        }
        Self {
            arm_length: 0.2,
            yaw_coefficient: 0.016,
            f_min: 0.0,
            f_max: 6.0,
            motor_time_constant: 0.02,
            layout: 1,
            allocation: 1,
            tilt: 0.0,
            rotor_count: 4,
            rotor_position,
            rotor_axis,
            rotor_spin,
            weight_thrust: 100.0,
            weight_roll_pitch: 1000.0,
            weight_yaw: 1.0,
            weight_lateral: 100.0,
            motor_time_constant_down: -1.0,
        }
    }
}

/// One rotor: position `p` (m) and unit axis `a` in {B}, spin `s = ±1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotor {
    pub position: Vector3<f64>,
    pub axis: Vector3<f64>,
    pub spin: f64,
}

/// A validated geometry: its rotors and `B`.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    pub layout: Layout,
    pub allocator: Allocator,
    pub rotors: Vec<Rotor>,
    pub effectiveness: Effectiveness,
}

impl Geometry {
    pub fn count(&self) -> usize {
        self.rotors.len()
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
        validate::finite(
            "motor_time_constant_down",
            self.motor_time_constant_down,
            "the spin-down time constant in s; negative = motor_time_constant",
        )?;
        for (name, value) in [
            ("weight_thrust", self.weight_thrust),
            ("weight_roll_pitch", self.weight_roll_pitch),
            ("weight_yaw", self.weight_yaw),
            ("weight_lateral", self.weight_lateral),
        ] {
            validate::positive(name, value, "a priority weight of the allocation")?;
        }
        // Out of range even where the layout does not read it (an FMU's declared range).
        if !(1..=MAX_ROTORS as i32).contains(&self.rotor_count) {
            return Err(validate::refuse(
                "rotor_count",
                format!(
                    "rotor_count = {} is out of range: a custom layout has 1 to {MAX_ROTORS} rotors",
                    self.rotor_count
                ),
            ));
        }
        self.geometry()?;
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

    /// The spin-down time constant in effect.
    pub fn spin_down_time_constant(&self) -> f64 {
        if self.motor_time_constant_down < 0.0 {
            self.motor_time_constant
        } else {
            self.motor_time_constant_down
        }
    }

    /// Whether the rotors follow their command at once (no lag up or down).
    pub fn instantaneous(&self) -> bool {
        self.motor_time_constant == 0.0 && self.spin_down_time_constant() == 0.0
    }

    /// The lag of every rotor over `h`, exact for a held command: each rotor follows
    /// [`lag`](Self::lag)'s exponential with `T_m` when it spins up and with the spin-down
    /// constant when its command is below its thrust. Both equal (the default), it is `lag`
    /// rotor by rotor, bit for bit.
    pub fn lag_rotors(&self, f: &Rotors, commanded: &Rotors, h: f64) -> Rotors {
        let decay = |time_constant: f64| {
            if time_constant == 0.0 {
                0.0
            } else {
                (-h / time_constant).exp()
            }
        };
        let (up, down) = (
            decay(self.motor_time_constant),
            decay(self.spin_down_time_constant()),
        );
        Rotors::from_fn(|i, _| {
            let time_constant = if commanded[i] < f[i] {
                self.spin_down_time_constant()
            } else {
                self.motor_time_constant
            };
            if time_constant == 0.0 {
                commanded[i]
            } else {
                let d = if commanded[i] < f[i] { down } else { up };
                commanded[i] + (f[i] - commanded[i]) * d
            }
        })
    }

    /// The rotors of the layout, unvalidated.
    fn rotors(&self, layout: Layout) -> Result<Vec<Rotor>, ParameterError> {
        let ring = |count: usize, first: f64, tilt: f64| -> Vec<Rotor> {
            (0..count)
                .map(|i| {
                    let psi = (first + 360.0 / count as f64 * i as f64).to_radians();
                    let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                    // −e3 turned about the arm (cos ψ, sin ψ, 0) by sign·tilt (Rodrigues).
                    let alpha = sign * tilt;
                    Rotor {
                        position: Vector3::new(psi.cos(), psi.sin(), 0.0) * self.arm_length,
                        axis: Vector3::new(
                            -psi.sin() * alpha.sin(),
                            psi.cos() * alpha.sin(),
                            -alpha.cos(),
                        ),
                        spin: sign,
                    }
                })
                .collect()
        };
        Ok(match layout {
            Layout::QuadX => ring(4, 45.0, 0.0),
            Layout::HexaX => ring(6, 30.0, 0.0),
            Layout::TiltedHexa => ring(6, 30.0, self.tilt),
            Layout::Custom => {
                let count = self.rotor_count;
                if !(1..=MAX_ROTORS as i32).contains(&count) {
                    return Err(validate::refuse(
                        "rotor_count",
                        format!(
                            "rotor_count = {count} is out of range: a custom layout has 1 to {MAX_ROTORS} rotors"
                        ),
                    ));
                }
                let mut rotors = Vec::new();
                for i in 0..count as usize {
                    let position = Vector3::new(
                        self.rotor_position[(i, 0)],
                        self.rotor_position[(i, 1)],
                        self.rotor_position[(i, 2)],
                    );
                    let axis = Vector3::new(
                        self.rotor_axis[(i, 0)],
                        self.rotor_axis[(i, 1)],
                        self.rotor_axis[(i, 2)],
                    );
                    if !position.iter().all(|x| x.is_finite()) {
                        return Err(validate::refuse(
                            "rotor_position",
                            format!(
                                "rotor_position of rotor {} = {position:?} is not finite (m, in {{B}})",
                                i + 1
                            ),
                        ));
                    }
                    let norm = axis.norm();
                    if !norm.is_finite() || norm == 0.0 {
                        return Err(validate::refuse(
                            "rotor_axis",
                            format!(
                                "rotor_axis of rotor {} = ({}, {}, {}) has no direction: give each rotor's thrust                                  axis in {{B}} as a nonzero vector (it is normalised)",
                                i + 1,
                                axis[0],
                                axis[1],
                                axis[2]
                            ),
                        ));
                    }
                    let spin = self.rotor_spin[i];
                    if spin != 1.0 && spin != -1.0 {
                        return Err(validate::refuse(
                            "rotor_spin",
                            format!(
                                "rotor_spin of rotor {} = {spin}: each rotor's spin is +1 or -1",
                                i + 1
                            ),
                        ));
                    }
                    rotors.push(Rotor {
                        position,
                        axis: axis / norm,
                        spin,
                    });
                }
                rotors
            }
        })
    }

    /// The validated geometry and `B`. Refused: an unknown layout or allocation code, a tilt
    /// outside (−90°, 90°), a bad custom rotor, allocation 1 on any layout but the quad X,
    /// and a layout whose rotors cannot produce thrust and roll and pitch torque.
    pub fn geometry(&self) -> Result<Geometry, ParameterError> {
        let layout = Layout::try_from(self.layout)?;
        let allocator = Allocator::try_from(self.allocation)?;
        if !(self.tilt.is_finite() && self.tilt.abs() < std::f64::consts::FRAC_PI_2) {
            return Err(validate::refuse(
                "tilt",
                format!(
                    "tilt = {} rad must be finite and within (-pi/2, pi/2)",
                    self.tilt
                ),
            ));
        }
        if allocator == Allocator::GiveUpOrder && layout != Layout::QuadX {
            return Err(validate::refuse(
                "allocation",
                format!(
                    "allocation = 1 (the quad X's closed-form give-up order) does not apply to layout = {};                      use allocation = 2 (bounded weighted least squares)",
                    self.layout
                ),
            ));
        }
        let rotors = self.rotors(layout)?;
        let mut effectiveness = Effectiveness::zeros();
        if layout == Layout::QuadX {
            // v2's M, bit for bit; no lateral force.
            effectiveness
                .fixed_view_mut::<4, 4>(0, 0)
                .copy_from(&self.mixer());
        } else {
            for (i, rotor) in rotors.iter().enumerate() {
                let torque = rotor.position.cross(&rotor.axis)
                    - rotor.axis * (rotor.spin * self.yaw_coefficient);
                let column = Wrench::new(
                    -rotor.axis[2],
                    torque[0],
                    torque[1],
                    torque[2],
                    rotor.axis[0],
                    rotor.axis[1],
                );
                effectiveness.set_column(i, &column);
            }
        }
        let n = rotors.len();
        let upward: f64 = (0..n).map(|i| effectiveness[(0, i)]).sum();
        let thrust_roll_pitch = DMatrix::from_fn(3, n, |row, i| effectiveness[(row, i)]);
        let singular = thrust_roll_pitch.singular_values();
        let largest = singular.max();
        let rank = singular.iter().filter(|&&s| s > 1e-9 * largest).count();
        if upward <= 0.0 || rank < 3 {
            let parameter = if layout == Layout::Custom {
                "rotor_axis"
            } else {
                "layout"
            };
            return Err(validate::refuse(
                parameter,
                format!(
                    "the {n} rotors of layout = {} cannot produce thrust and roll and pitch torque independently                      (the thrust, roll and pitch rows of B have rank {rank} of 3, summed upward thrust per N                      {upward:.3}): place the rotors around the centre of mass with axes that push along -D",
                    self.layout
                ),
            ));
        }
        Ok(Geometry {
            layout,
            allocator,
            rotors,
            effectiveness,
        })
    }

    /// The wrench `B f` the rotor thrusts `f` deliver. For the quad X the thrust and torque
    /// are v2's `M f`, bit for bit.
    pub fn wrench(&self, geometry: &Geometry, f: &Rotors) -> Wrench {
        if geometry.layout == Layout::QuadX {
            let (lambda, tau) = self.delivered(&f.fixed_rows::<4>(0).into_owned());
            Wrench::new(lambda, tau[0], tau[1], tau[2], 0.0, 0.0)
        } else {
            geometry.effectiveness * f
        }
    }

    /// `W`'s diagonal.
    pub fn weights(&self) -> Wrench {
        Wrench::new(
            self.weight_thrust,
            self.weight_roll_pitch,
            self.weight_roll_pitch,
            self.weight_yaw,
            self.weight_lateral,
            self.weight_lateral,
        )
    }

    /// The rotor thrusts for `(λ_d, τ_d)` by the geometry's allocator, with what they
    /// deliver before the lag.
    pub fn command(&self, geometry: &Geometry, thrust: f64, torque: &Vector3<f64>) -> RotorCommand {
        match geometry.allocator {
            Allocator::GiveUpOrder => {
                let allocation = self.allocate(thrust, torque);
                let mut rotor_thrust = Rotors::zeros();
                rotor_thrust
                    .fixed_rows_mut::<4>(0)
                    .copy_from(&allocation.rotor_thrust);
                RotorCommand {
                    rotor_thrust,
                    thrust: allocation.thrust_kept,
                    torque: allocation.torque_kept,
                    body_force: Vector3::zeros(),
                    give_up: allocation.give_up.stage(),
                    iterations: 0,
                }
            }
            Allocator::WeightedLeastSquares => {
                let solution = self.least_squares(geometry, thrust, torque);
                let n = geometry.count();
                let rotor_thrust = Rotors::from_fn(|i, _| if i < n { solution.x[i] } else { 0.0 });
                let v = self.wrench(geometry, &rotor_thrust);
                let commanded = Wrench::new(thrust, torque[0], torque[1], torque[2], 0.0, 0.0);
                let given_up = (v - commanded).amax() > GIVE_UP_TOLERANCE;
                RotorCommand {
                    rotor_thrust,
                    thrust: v[0],
                    torque: Vector3::new(v[1], v[2], v[3]),
                    body_force: Vector3::new(v[4], v[5], 0.0),
                    give_up: if given_up { GIVE_UP_LEAST_SQUARES } else { 0 },
                    iterations: solution.iterations,
                }
            }
        }
    }

    /// The hover share `f₀`: the commanded thrust split equally, in the limits.
    pub fn hover_share(&self, geometry: &Geometry, thrust: f64) -> f64 {
        let upward: f64 = (0..geometry.count())
            .map(|i| geometry.effectiveness[(0, i)])
            .sum();
        (thrust / upward).clamp(self.f_min, self.f_max)
    }

    /// Allocation 2: the minimiser of `‖W (B f − v_d)‖² + ε ‖f − f₀‖²` over
    /// `f_min ≤ f ≤ f_max`, `v_d = (λ_d, τ_d, 0, 0)`, by [`bounded_least_squares::solve`].
    pub fn least_squares(
        &self,
        geometry: &Geometry,
        thrust: f64,
        torque: &Vector3<f64>,
    ) -> bounded_least_squares::Solution {
        let n = geometry.count();
        let w = self.weights();
        let a = DMatrix::from_fn(6, n, |row, i| w[row] * geometry.effectiveness[(row, i)]);
        let commanded = [thrust, torque[0], torque[1], torque[2], 0.0, 0.0];
        let b = DVector::from_fn(6, |row, _| w[row] * commanded[row]);
        let share = self.hover_share(geometry, thrust);
        bounded_least_squares::solve(
            &a,
            &b,
            REGULARIZATION,
            &DVector::from_element(n, share),
            &DVector::from_element(n, self.f_min),
            &DVector::from_element(n, self.f_max),
        )
    }
}

/// `give_up` of allocation 2 when it gave part of the command up (which part: `unallocated`).
pub const GIVE_UP_LEAST_SQUARES: i32 = 4;

/// The rotor thrusts commanded for one `(λ_d, τ_d)` and what they deliver.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RotorCommand {
    /// `f_c`, N, each in `[f_min, f_max]`; 0 past the rotor count.
    pub rotor_thrust: Rotors,
    /// The delivered thrust (N), torque and body force (N m, N; in {B}).
    pub thrust: f64,
    pub torque: Vector3<f64>,
    pub body_force: Vector3<f64>,
    /// Allocation 1: the stage of the give-up order (0 to 3); allocation 2: 0 nothing given
    /// up, [`GIVE_UP_LEAST_SQUARES`] some.
    pub give_up: i32,
    /// Steps of the active-set method (allocation 2).
    pub iterations: usize,
}

impl RotorCommand {
    pub fn saturated(&self) -> bool {
        self.give_up != 0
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

    fn layout(layout: i32, tilt: f64) -> MixerParameters {
        MixerParameters {
            layout,
            allocation: 2,
            tilt,
            ..MixerParameters::default()
        }
    }

    #[test]
    fn each_layout_is_its_geometry_by_hand() {
        // Rotor i at ψ_i, spin s_i = ±1, axis tilted about the arm by α_i = s_i·tilt:
        // a = (−sin ψ sin α, cos ψ sin α, −cos α), so λ = cos α and
        // τ = p × a − s c a = (−l sin ψ cos α + s c sin ψ sin α, l cos ψ cos α − s c cos ψ sin α,
        //                      l sin α + s c cos α), F = (a1, a2).
        for (code, count, first, tilt) in [
            (2, 6, 30.0_f64, 0.0_f64),
            (3, 6, 30.0, 25_f64.to_radians()),
            (3, 6, 30.0, -0.4),
            (1, 4, 45.0, 0.0),
        ] {
            let p = layout(code, tilt);
            let g = p.geometry().expect("valid");
            assert_eq!(g.count(), count);
            let (l, c) = (p.arm_length, p.yaw_coefficient);
            for i in 0..count {
                let psi = (first + 360.0 / count as f64 * i as f64).to_radians();
                let s = if i % 2 == 0 { 1.0 } else { -1.0 };
                let alpha = s * tilt;
                let expected = [
                    alpha.cos(),
                    -l * psi.sin() * alpha.cos() + s * c * psi.sin() * alpha.sin(),
                    l * psi.cos() * alpha.cos() - s * c * psi.cos() * alpha.sin(),
                    l * alpha.sin() + s * c * alpha.cos(),
                    -psi.sin() * alpha.sin(),
                    psi.cos() * alpha.sin(),
                ];
                for (row, e) in expected.iter().enumerate() {
                    let b = g.effectiveness[(row, i)];
                    assert!(
                        (b - e).abs() <= 1e-15,
                        "layout {code} B[{row},{i}] = {b}, by hand {e}"
                    );
                }
            }
            for i in count..MAX_ROTORS {
                assert_eq!(g.effectiveness.column(i).amax(), 0.0);
            }
        }
    }

    #[test]
    fn quad_x_keeps_v2_bit_for_bit() {
        // The default is layout 1 with allocation 1: v2's M and give-up order, and its lag.
        let p = MixerParameters::default();
        let g = p.geometry().expect("valid");
        let mut rng = Rng::new(5);
        for _ in 0..200 {
            let thrust = rng.uniform(-5.0, 30.0);
            let torque = rng.vector(1.0);
            let v2 = p.allocate(thrust, &torque);
            let v3 = p.command(&g, thrust, &torque);
            assert_eq!(
                v3.rotor_thrust.fixed_rows::<4>(0).into_owned(),
                v2.rotor_thrust
            );
            assert_eq!((v3.thrust, v3.torque), (v2.thrust_kept, v2.torque_kept));
            assert_eq!(v3.give_up, v2.give_up.stage());
            let f = Rotors::from_fn(|i, _| if i < 4 { rng.uniform(0.0, 6.0) } else { 0.0 });
            let lagged = p.lag_rotors(&f, &v3.rotor_thrust, 1e-3);
            let v2_lagged = p.lag(&f.fixed_rows::<4>(0).into_owned(), &v2.rotor_thrust, 1e-3);
            assert_eq!(lagged.fixed_rows::<4>(0).into_owned(), v2_lagged);
            let (lambda, tau) = p.delivered(&v2_lagged);
            let w = p.wrench(&g, &lagged);
            assert_eq!((w[0], Vector3::new(w[1], w[2], w[3])), (lambda, tau));
        }
    }

    #[test]
    fn spin_down_has_its_own_time_constant() {
        let p = MixerParameters {
            motor_time_constant: 0.02,
            motor_time_constant_down: 0.05,
            ..MixerParameters::default()
        };
        let f = Rotors::from_fn(|i, _| if i < 4 { 3.0 } else { 0.0 });
        let commanded =
            Rotors::from_fn(|i, _| [5.0, 1.0, 3.0, 0.0][i.min(3)] * f64::from(u8::from(i < 4)));
        let h = 0.01;
        let lagged = p.lag_rotors(&f, &commanded, h);
        assert_eq!(lagged[0], 5.0 + (3.0 - 5.0) * (-h / 0.02_f64).exp());
        assert_eq!(lagged[1], 1.0 + (3.0 - 1.0) * (-h / 0.05_f64).exp());
        assert_eq!(lagged[2], 3.0);
        assert_eq!(lagged[3], 0.0 + (3.0 - 0.0) * (-h / 0.05_f64).exp());
    }

    #[test]
    fn inside_the_limits_least_squares_delivers_the_command() {
        let mut rng = Rng::new(21);
        for (code, tilt) in [(1, 0.0), (2, 0.0), (3, 0.35)] {
            let p = layout(code, tilt);
            let g = p.geometry().expect("valid");
            let (mut checked, mut worst) = (0, 0.0_f64);
            for _ in 0..500 {
                let thrust = rng.uniform(5.0, 20.0);
                let torque = Vector3::new(
                    rng.uniform(-0.3, 0.3),
                    rng.uniform(-0.3, 0.3),
                    rng.uniform(-0.05, 0.05),
                );
                let c = p.command(&g, thrust, &torque);
                let interior = c
                    .rotor_thrust
                    .iter()
                    .take(g.count())
                    .all(|&f| f > p.f_min && f < p.f_max);
                if !interior {
                    continue;
                }
                checked += 1;
                let v = p.wrench(&g, &c.rotor_thrust);
                let error =
                    (v - Wrench::new(thrust, torque[0], torque[1], torque[2], 0.0, 0.0)).amax();
                assert!(error <= 1e-12, "layout {code}: |B f - v_d| = {error:e}");
                worst = worst.max(error);
                assert!(!c.saturated());
            }
            println!("layout {code}: {checked} interior commands, largest |B f - v_d| {worst:e}");
            assert!(checked > 100);
        }
    }

    #[test]
    fn bad_geometry_is_refused_by_name() {
        let custom = |edit: fn(&mut MixerParameters)| {
            let mut p = MixerParameters {
                layout: 4,
                allocation: 2,
                ..MixerParameters::default()
            };
            edit(&mut p);
            p.validate().expect_err("refused")
        };
        assert_eq!(custom(|p| p.rotor_count = 0).parameter, "rotor_count");
        assert_eq!(custom(|p| p.rotor_count = 9).parameter, "rotor_count");
        let zero_axis = custom(|p| p.rotor_axis.row_mut(2).fill(0.0));
        assert_eq!(zero_axis.parameter, "rotor_axis");
        assert!(
            zero_axis.message.contains("rotor 3"),
            "{}",
            zero_axis.message
        );
        assert_eq!(custom(|p| p.rotor_spin[1] = 0.5).parameter, "rotor_spin");
        // Two rotors on one line through the centre of mass: no pitch torque.
        let coaxial = custom(|p| p.rotor_count = 2);
        assert_eq!(coaxial.parameter, "rotor_axis");
        assert!(
            coaxial.message.contains("rank 2 of 3"),
            "{}",
            coaxial.message
        );
        // Every rotor on the centre of mass: thrust only.
        let central = custom(|p| p.rotor_position.fill(0.0));
        assert!(
            central.message.contains("rank 1 of 3"),
            "{}",
            central.message
        );
        // Axes along +D only: no thrust upwards.
        let upside_down = custom(|p| p.rotor_axis.column_mut(2).fill(1.0));
        assert!(
            upside_down.message.contains("upward"),
            "{}",
            upside_down.message
        );
        let p = MixerParameters {
            layout: 2,
            ..MixerParameters::default()
        };
        assert_eq!(
            p.validate().expect_err("alloc 1 on a hexa").parameter,
            "allocation"
        );
        assert_eq!(
            layout(5, 0.0).validate().expect_err("code").parameter,
            "layout"
        );
        assert_eq!(
            layout(3, 2.0).validate().expect_err("tilt").parameter,
            "tilt"
        );
        assert!(layout(3, 0.5).validate().is_ok());
    }
}
