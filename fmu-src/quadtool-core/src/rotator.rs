//! Tool rotation with the tool tip held, Sec. 4.2: the screwdriver about the N-axis,
//! (17)-(19), and the vertical jack about the E-axis, (20).

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::ParameterError;
use crate::plant::RotationalState;
use crate::so3;
use crate::validate;
use crate::vehicle::VehicleModel;
use crate::worksite::Contact;

validate::coded_enum! {
    /// The axis the tool turns about; body and inertial axis coincide in the paper's motions.
    pub enum RotationAxis for "axis" {
        /// 1: screwdriver, `R` of (10).
        North = 1, "N-axis, screwdriver";
        /// 2: vertical jack, `R` of (12).
        East = 2, "E-axis, vertical jack";
    }
}

impl RotationAxis {
    pub fn unit_vector(self) -> Vector3<f64> {
        match self {
            Self::North => Vector3::x(),
            Self::East => Vector3::y(),
        }
    }

    /// The rotation by `angle` about this axis: (10) or (12).
    pub fn rotation(self, angle: f64) -> Matrix3<f64> {
        let (s, c) = angle.sin_cos();
        match self {
            Self::North => Matrix3::new(
                1.0, 0.0, 0.0, //
                0.0, c, -s, //
                0.0, s, c,
            ),
            Self::East => Matrix3::new(
                c, 0.0, s, //
                0.0, 1.0, 0.0, //
                -s, 0.0, c,
            ),
        }
    }

    /// The angle `θ` that `rotation` has about this axis, read as if it were (10) or (12).
    pub fn angle(self, rotation: &Matrix3<f64>) -> f64 {
        match self {
            Self::North => rotation[(2, 1)].atan2(rotation[(2, 2)]),
            Self::East => rotation[(0, 2)].atan2(rotation[(0, 0)]),
        }
    }
}

validate::coded_enum! {
    /// How `θ^d(t)` is generated (beyond the paper for codes 2 and 3; docs/motion.md).
    pub enum ReferenceMode for "reference" {
        /// 1: the paper's (18), `θ^d = θmax sin(ω t)`.
        Sine = 1, "the paper's (18)";
        /// 2: (18) under the start envelope `s(t / ramp_time)`.
        SmoothStart = 2, "smooth start";
        /// 3: the swing of least lateral contact force with (18)'s amplitude and period
        /// ([`LeastForceSwing`]), under the start envelope.
        LeastForce = 3, "least lateral force";
    }
}

/// The pendulum the held tool tip makes of the vehicle, per unit mass: the contact must supply
/// `f = h θ̈ + c θ̇² + g sin θ` across the tool in the rotation plane (row 2 of (17) with
/// `h = −d3`, `c = 0`; row 1 of (20) with `c = d1`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pendulum {
    pub h: f64,
    pub c: f64,
    pub g: f64,
}

/// Quadrature points per branch of a half-swing.
const SWING_QUADRATURE: usize = 4000;

/// One branch of a half-swing in the phase plane: `u(θ) = θ̇²` with `u(end) = 0` under a
/// constant lateral demand `f`, the closed-form solution of `(h/2) u' + c u + g sin θ = f`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Branch {
    pub pendulum: Pendulum,
    pub force: f64,
    pub end: f64,
}

impl Branch {
    /// `u(θ)` (negative where the branch cannot reach).
    pub fn speed_squared(&self, theta: f64) -> f64 {
        let Pendulum { h, c, g } = self.pendulum;
        let (f, e) = (self.force, self.end);
        let k = 2.0 * c / h;
        if k.abs() < 1e-9 {
            // u' = (2/h)(f − g sin θ).
            return 2.0 / h * (f * (theta - e) + g * (theta.cos() - e.cos()));
        }
        // u = f/c + A sin θ + B cos θ + C e^{−kθ}, B = (2g/h)/(1 + k²), A = −k B.
        let b = 2.0 * g / h / (1.0 + k * k);
        let a = -k * b;
        let particular = |t: f64| f / c + a * t.sin() + b * t.cos();
        particular(theta) - particular(e) * (-k * (theta - e)).exp()
    }

    /// `θ̈ = u'/2 = (f − c u − g sin θ) / h` at `(θ, θ̇)`.
    pub fn acceleration(&self, theta: f64, rate: f64) -> f64 {
        let Pendulum { h, c, g } = self.pendulum;
        (self.force - c * rate * rate - g * theta.sin()) / h
    }

    /// `∫ dθ / √u` from `end` to `to`: two halves, each with `θ = a + (b − a) σ²` clustered
    /// at its outer end, so that the integrand stays bounded where `u → 0` (at `end`) and is
    /// resolved where `u` is small and steep (a switch near a dwell, at `to`); infinite if
    /// `u ≤ 0` on the way.
    pub fn duration(&self, to: f64) -> f64 {
        let middle = 0.5 * (self.end + to);
        let half = |from: f64, towards: f64| -> f64 {
            let span = towards - from;
            let mut time = 0.0;
            for i in 0..SWING_QUADRATURE {
                let sigma = (i as f64 + 0.5) / SWING_QUADRATURE as f64;
                let u = self.speed_squared(from + span * sigma * sigma);
                if u <= 0.0 {
                    return f64::INFINITY;
                }
                time += 2.0 * span.abs() * sigma / u.sqrt();
            }
            time / SWING_QUADRATURE as f64
        };
        half(self.end, middle) + half(to, middle)
    }
}

/// A half-swing from rest at `−θmax` to rest at `θmax` with `|f| = force` throughout: the
/// forward branch (from `−θmax`, demand `−force` when braking, `+force` when pushing) up to
/// `switch`, then the backward one (to `θmax`, the opposite demand). Braking makes it the longest
/// half-swing any `|f| ≤ force` allows, pushing the shortest (docs/motion.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfSwing {
    pub forward: Branch,
    pub backward: Branch,
    pub switch: f64,
    /// Time from `−θmax` to the switch and from the switch to `θmax`, s.
    pub first: f64,
    pub second: f64,
}

impl Pendulum {
    /// The bang-bang half-swing of amplitude `theta_max` with `|f| = force`.
    pub fn half_swing(&self, theta_max: f64, force: f64, braking: bool) -> HalfSwing {
        let sign = if braking { -1.0 } else { 1.0 };
        let forward = Branch {
            pendulum: *self,
            force: sign * force,
            end: -theta_max,
        };
        let backward = Branch {
            pendulum: *self,
            force: -sign * force,
            end: theta_max,
        };
        // The branches cross once: forward − backward changes sign between the ends.
        let gap = |t: f64| forward.speed_squared(t) - backward.speed_squared(t);
        let (mut low, mut high) = (-theta_max, theta_max);
        let rising = gap(high) > gap(low);
        for _ in 0..100 {
            let middle = 0.5 * (low + high);
            if (gap(middle) > 0.0) == rising {
                high = middle;
            } else {
                low = middle;
            }
        }
        let switch = 0.5 * (low + high);
        HalfSwing {
            forward,
            backward,
            switch,
            first: forward.duration(switch),
            second: backward.duration(switch),
        }
    }

    /// The least `F` (per unit mass) for which some half-swing `−θmax → θmax` with
    /// `|f| ≤ F` takes `half_period`: the shortest (pushing) must be no longer and the longest
    /// (braking) no shorter; both move monotonically with `F`. Returns `F` and whether the
    /// extreme swing that takes `half_period` brakes.
    pub fn least_force(&self, theta_max: f64, half_period: f64) -> (f64, bool) {
        let time = |force: f64, braking: bool| {
            let s = self.half_swing(theta_max, force, braking);
            s.first + s.second
        };
        let (mut low, mut high) = (0.0, 4.0 * self.g);
        for _ in 0..50 {
            let middle = 0.5 * (low + high);
            if time(middle, false) <= half_period && time(middle, true) >= half_period {
                high = middle;
            } else {
                low = middle;
            }
        }
        let braking =
            (time(high, true) - half_period).abs() <= (time(high, false) - half_period).abs();
        (high, braking)
    }
}

/// Samples per branch of the least-force table.
const SWING_SAMPLES: usize = 256;

/// Reference mode 3: the periodic swing of (18)'s amplitude and period whose largest lateral
/// demand `|h θ̈ + c θ̇² + g sin θ|` is the least possible, tabulated at initialization. Each
/// half-swing runs the bang-bang motion of [`Pendulum::least_force`]; the return stroke retraces
/// it backwards in time (the demand depends on `θ̇²` only). Times are shifted so that `θ = 0`,
/// `θ̇ > 0` at `t = 0`, as (18).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LeastForceSwing {
    /// The largest lateral demand, m/s² (the force per unit mass).
    pub force: f64,
    /// Whether the half-swing brakes (demand against the motion first) or pushes.
    pub braking: bool,
    pub switch: f64,
    /// Durations of the two branches, s.
    pub first: f64,
    pub second: f64,
    /// Time from `−θmax` to `θ = 0`, s.
    pub zero_time: f64,
    /// `(θ, θ̇, θ̈)` at `SWING_SAMPLES + 1` equal steps over each branch, first then second.
    pub samples: Vec<[f64; 3]>,
}

impl LeastForceSwing {
    pub fn new(pendulum: Pendulum, theta_max: f64, omega: f64) -> Self {
        let half_period = std::f64::consts::PI / omega;
        let (force, braking) = pendulum.least_force(theta_max, half_period);
        let swing = pendulum.half_swing(theta_max, force, braking);
        // RK4 in time along each branch: the first forward from rest at −θmax, the second
        // backward from rest at θmax, so both ends are exact.
        let branch = |b: &Branch, duration: f64, forward: bool| -> Vec<[f64; 3]> {
            let dt = duration / SWING_SAMPLES as f64 * if forward { 1.0 } else { -1.0 };
            let substeps = 16;
            let h = dt / substeps as f64;
            let field = |x: [f64; 2]| [x[1], b.acceleration(x[0], x[1])];
            let mut x = [b.end, 0.0];
            let mut out = vec![[x[0], x[1], b.acceleration(x[0], x[1])]];
            for _ in 0..SWING_SAMPLES {
                for _ in 0..substeps {
                    let k1 = field(x);
                    let k2 = field([x[0] + h / 2.0 * k1[0], x[1] + h / 2.0 * k1[1]]);
                    let k3 = field([x[0] + h / 2.0 * k2[0], x[1] + h / 2.0 * k2[1]]);
                    let k4 = field([x[0] + h * k3[0], x[1] + h * k3[1]]);
                    for j in 0..2 {
                        x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
                    }
                }
                out.push([x[0], x[1], b.acceleration(x[0], x[1])]);
            }
            if !forward {
                out.reverse();
            }
            out
        };
        let mut samples = branch(&swing.forward, swing.first, true);
        samples.extend(branch(&swing.backward, swing.second, false));
        let mut profile = Self {
            force,
            braking,
            switch: swing.switch,
            first: swing.first,
            second: swing.second,
            zero_time: 0.0,
            samples,
        };
        // θ = 0 on the up-stroke: by bisection on the (monotone) tabulated half-swing.
        let (mut low, mut high) = (0.0, swing.first + swing.second);
        for _ in 0..80 {
            let middle = 0.5 * (low + high);
            if profile.half_swing_at(middle)[0] < 0.0 {
                low = middle;
            } else {
                high = middle;
            }
        }
        profile.zero_time = 0.5 * (low + high);
        profile
    }

    /// `(θ, θ̇, θ̈)` at `tau` s after rest at `−θmax` (0 ≤ tau ≤ first + second): quintic
    /// Hermite interpolation of the table, exact at its nodes.
    fn half_swing_at(&self, tau: f64) -> [f64; 3] {
        let (offset, duration, base) = if tau < self.first {
            (0.0, self.first, 0)
        } else {
            (self.first, self.second, SWING_SAMPLES + 1)
        };
        let step = duration / SWING_SAMPLES as f64;
        let position = ((tau - offset) / step).clamp(0.0, SWING_SAMPLES as f64);
        let cell = (position.floor() as usize).min(SWING_SAMPLES - 1);
        let s = position - cell as f64;
        let ([p0, v0, a0], [p1, v1, a1]) =
            (self.samples[base + cell], self.samples[base + cell + 1]);
        let (v0, v1, a0, a1) = (v0 * step, v1 * step, a0 * step * step, a1 * step * step);
        let dp = p1 - p0;
        let c3 = 10.0 * dp - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
        let c4 = -15.0 * dp + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
        let c5 = 6.0 * dp - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1;
        let c2 = 0.5 * a0;
        [
            p0 + s * (v0 + s * (c2 + s * (c3 + s * (c4 + s * c5)))),
            (v0 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / step,
            (2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (step * step),
        ]
    }

    /// `(θ, θ̇, θ̈)` at time `t` of the periodic swing.
    pub fn angle(&self, time: f64) -> (f64, f64, f64) {
        let half = self.first + self.second;
        let period = 2.0 * half;
        let tau = (time + self.zero_time).rem_euclid(period);
        if tau <= half {
            let [a, r, c] = self.half_swing_at(tau);
            (a, r, c)
        } else {
            // The return stroke: the same path backwards in time.
            let [a, r, c] = self.half_swing_at(period - tau);
            (a, -r, c)
        }
    }
}

/// The start envelope `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` (τ = t / ramp_time, 1 after the ramp) and its
/// time derivatives: `s`, `ṡ`, `s̈` are 0 at `t = 0` and `s = 1`, `ṡ = s̈ = 0` at the ramp's end.
pub fn start_envelope(time: f64, ramp_time: f64) -> (f64, f64, f64) {
    if time >= ramp_time {
        return (1.0, 0.0, 0.0);
    }
    let tau = time.max(0.0) / ramp_time;
    let tau2 = tau * tau;
    (
        tau2 * tau * (10.0 + tau * (-15.0 + 6.0 * tau)),
        30.0 * tau2 * (1.0 - tau) * (1.0 - tau) / ramp_time,
        60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (ramp_time * ramp_time),
    )
}

/// The desired angle about the axis and its first two time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DesiredAngle {
    pub angle: f64,
    pub rate: f64,
    pub acceleration: f64,
}

/// Per unit mass, what a motion `θ, θ̇, θ̈` about the axis asks of the contact and of the thrust
/// if the tool tip is held still: the force across the tool in the rotation plane (row 2 of (17),
/// row 1 of (20), with the sign that makes it `h θ̈ + g sin θ (+ d1 θ̇²)`, h = −d3) and the thrust
/// of row 3 (`g cos θ + h θ̇² (− d1 θ̈)`).
pub fn contact_demand(p: &RotatorParameters, angle: &DesiredAngle) -> (f64, f64) {
    let (d, g) = (p.vehicle.tool_offset, p.vehicle.gravity);
    let h = -d.z;
    let (theta, rate, acceleration) = (angle.angle, angle.rate, angle.acceleration);
    match p.axis {
        RotationAxis::North => (
            h * acceleration + g * theta.sin(),
            g * theta.cos() + h * rate * rate,
        ),
        RotationAxis::East => (
            h * acceleration + d.x * rate * rate + g * theta.sin(),
            g * theta.cos() + h * rate * rate - d.x * acceleration,
        ),
    }
}

/// `θ^d`, `θ̇^d`, `θ̈^d` at `time` for the parameters' reference mode.
pub fn desired_angle(p: &RotatorParameters, time: f64) -> DesiredAngle {
    let omega = p.angular_frequency();
    let (angle, rate, acceleration) = match p.reference {
        ReferenceMode::Sine | ReferenceMode::SmoothStart => {
            let (sin, cos) = (omega * time).sin_cos();
            let angle = p.theta_max * sin;
            (angle, p.theta_max * omega * cos, -omega * omega * angle)
        }
        ReferenceMode::LeastForce => match &p.swing {
            Some(swing) => swing.angle(time),
            // Not prepared: (18) itself.
            None => {
                let (sin, cos) = (omega * time).sin_cos();
                let angle = p.theta_max * sin;
                (angle, p.theta_max * omega * cos, -omega * omega * angle)
            }
        },
    };
    if p.reference == ReferenceMode::Sine {
        return DesiredAngle {
            angle,
            rate,
            acceleration,
        };
    }
    // (s θ)' = ṡ θ + s θ̇, (s θ)'' = s̈ θ + 2 ṡ θ̇ + s θ̈.
    let (s, s_rate, s_acceleration) = start_envelope(time, p.ramp_time);
    DesiredAngle {
        angle: s * angle,
        rate: s_rate * angle + s * rate,
        acceleration: s_acceleration * angle + 2.0 * s_rate * rate + s * acceleration,
    }
}

/// The law's model of the vehicle (its estimates), the motion it commands and its gains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotatorParameters {
    pub axis: RotationAxis,
    /// `θmax` of (18), rad.
    pub theta_max: f64,
    /// `ω / w_n`: the commanded frequency relative to the natural one.
    pub omega_ratio: f64,
    /// The estimates `m̂`, `Ĵ`, `d̂` and `g`.
    pub vehicle: VehicleModel,
    /// Rate gain `α` of (19), 1/s.
    pub alpha: f64,
    /// Attitude gain `β` of (19), 1/s².
    pub beta: f64,
    /// The measured contact force and torque are `force_sensor_gain · (f_e, τ_e)`.
    pub force_sensor_gain: f64,
    /// How `θ^d` is generated; `Sine` is the paper's (18).
    pub reference: ReferenceMode,
    /// Rise time of the start envelope of modes 2 and 3, s.
    pub ramp_time: f64,
    /// Least thrust, N, that the governor keeps `λ` at or above.
    pub lambda_min: f64,
    /// Whether the governor acts (`λ ≥ lambda_min` at every evaluation).
    pub governor: bool,
    /// Mode 3's swing, derived from the other parameters by [`RotatorParameters::prepared`].
    pub swing: Option<LeastForceSwing>,
}

impl Default for RotatorParameters {
    fn default() -> Self {
        Self {
            axis: RotationAxis::North,
            theta_max: std::f64::consts::FRAC_PI_6,
            omega_ratio: 1.0,
            vehicle: VehicleModel::default(),
            alpha: 20.0,
            beta: 100.0,
            force_sensor_gain: 1.0,
            reference: ReferenceMode::Sine,
            ramp_time: 1.0,
            lambda_min: 0.5,
            governor: false,
            swing: None,
        }
    }
}

impl RotatorParameters {
    pub fn validate(&self) -> Result<(), ParameterError> {
        if !(self.theta_max > 0.0 && self.theta_max < FRAC_PI_2) {
            return Err(validate::refuse(
                "theta_max",
                format!(
                    "theta_max = {} must be in (0, pi/2) rad (the amplitude of the commanded tool \
                     rotation theta_d = theta_max sin(omega t) of (18))",
                    self.theta_max
                ),
            ));
        }
        validate::positive(
            "omega_ratio",
            self.omega_ratio,
            "the commanded frequency over w_n = sqrt(g/|d3|)",
        )?;
        self.vehicle.validate()?;
        // w_n = sqrt(g/|d3|) of (18) must be positive: g = 0 would command no motion.
        validate::positive(
            "g",
            self.vehicle.gravity,
            "gravitational acceleration along +D, in m/s^2",
        )?;
        self.vehicle
            .refuse_level_tool("the natural frequency w_n = sqrt(g/|d3|) of (18) is undefined")?;
        validate::positive("alpha", self.alpha, "the angular rate gain of (19) in 1/s")?;
        validate::positive("beta", self.beta, "the attitude gain of (19) in 1/s^2")?;
        validate::finite(
            "force_sensor_gain",
            self.force_sensor_gain,
            "the measured contact force and torque are force_sensor_gain * (f_e, tau_e)",
        )?;
        if !(self.ramp_time > 0.0 && self.ramp_time.is_finite()) {
            return Err(validate::refuse(
                "ramp_time",
                format!(
                    "ramp_time = {} s must be positive and finite (the rise time of the start \
                     envelope of reference modes 2 and 3); set it to about one period of theta_d \
                     or more, e.g. 1 s",
                    self.ramp_time
                ),
            ));
        }
        let hover = self.vehicle.mass * self.vehicle.gravity;
        if !(self.lambda_min.is_finite() && self.lambda_min < hover) {
            return Err(validate::refuse(
                "lambda_min",
                format!(
                    "lambda_min = {} N must be finite and below the hover thrust m g = {hover} N \
                     (the law's m and g): a floor at or above m g leaves no thrust to hold the \
                     tool level; lower it (e.g. 0.5 N, or 4 f_min of a rotor mixer)",
                    self.lambda_min
                ),
            ));
        }
        Ok(())
    }

    /// The pendulum of this law's model: `h = −d3`, `c = d1` about E (0 about N), `g`.
    pub fn pendulum(&self) -> Pendulum {
        let d = self.vehicle.tool_offset;
        Pendulum {
            h: -d.z,
            c: match self.axis {
                RotationAxis::North => 0.0,
                RotationAxis::East => d.x,
            },
            g: self.vehicle.gravity,
        }
    }

    /// Validated, with mode 3's swing tabulated ([`LeastForceSwing`]; none for modes 1, 2).
    pub fn prepared(mut self) -> Result<Self, ParameterError> {
        self.validate()?;
        self.swing = match self.reference {
            ReferenceMode::LeastForce => Some(LeastForceSwing::new(
                self.pendulum(),
                self.theta_max,
                self.angular_frequency(),
            )),
            _ => None,
        };
        Ok(self)
    }

    /// `ω = omega_ratio · w_n`, the frequency of `θ^d`.
    pub fn angular_frequency(&self) -> f64 {
        self.omega_ratio * self.vehicle.natural_frequency()
    }
}

/// By default level (`R = I`), everything else zero.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RotatorInputs {
    /// `R` and `w`.
    pub rotational: RotationalState,
    /// `f_e` and `τ_e`, in {O}, before the sensor's gain.
    pub contact: Contact,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RotatorOutputs {
    /// `λ`, N.
    pub thrust: f64,
    /// `τ`, N m, in {B}.
    pub torque: Vector3<f64>,
    /// `θ`, the measured angle about the axis, rad.
    pub theta: f64,
    /// `θ^d` of (18), rad.
    pub theta_d: f64,
    /// `w_n = √(g/|d3|)`, rad/s.
    pub omega_n: f64,
}

/// The rotation law at `time`. Assumes parameters that passed `validate`.
pub fn rotation_law(p: &RotatorParameters, time: f64, input: &RotatorInputs) -> RotatorOutputs {
    let (m, d, g) = (p.vehicle.mass, p.vehicle.tool_offset, p.vehicle.gravity);
    let (r, w) = (
        &input.rotational.rotation,
        &input.rotational.angular_velocity,
    );
    let axis = p.axis.unit_vector();

    // (18) and its derivatives, or the mode's own θ^d.
    let desired = desired_angle(p, time);
    let theta_d = desired.angle;
    let theta_d_rate = desired.rate;
    let mut theta_d_acceleration = desired.acceleration;
    let theta = p.axis.angle(r);
    let axis_rate = w.dot(&axis);
    if p.governor && p.axis == RotationAxis::East && d.x != 0.0 {
        // (20)'s thrust falls with m d1 θ̈2^d: cap the commanded acceleration (in torque and
        // thrust alike) where it would take λ below lambda_min.
        let limit = (g * theta.cos() - d.z * axis_rate * axis_rate - p.lambda_min / m) / d.x;
        theta_d_acceleration = if d.x > 0.0 {
            theta_d_acceleration.min(limit)
        } else {
            theta_d_acceleration.max(limit)
        };
    }

    // (19) in 3-D: e_R is the rotation vector of R_dᵀR, which is (θ − θ^d) a for the paper's
    // pure rotations, so the scalar law is recovered exactly.
    let attitude_error = so3::attitude_error(&p.axis.rotation(theta_d), r);
    let desired_rate = theta_d_rate * axis;
    let desired_acceleration = theta_d_acceleration * axis;
    // τ_c of (4) from the measured force and torque.
    let measured_tool_torque = p.force_sensor_gain
        * (d.cross(&(r.transpose() * input.contact.force)) + r.transpose() * input.contact.torque);
    let torque = w.cross(&(p.vehicle.inertia * w))
        + p.vehicle.inertia
            * (desired_acceleration - p.alpha * (w - desired_rate) - p.beta * attitude_error)
        - measured_tool_torque;

    // Third rows of (17) and (20) with f_e = 0; (20)'s ẇ2 is the commanded θ̈2^d.
    let thrust = match p.axis {
        RotationAxis::North => m * g * theta.cos() - m * d.z * axis_rate * axis_rate,
        RotationAxis::East => {
            -m * d.x * theta_d_acceleration - m * d.z * axis_rate * axis_rate + m * g * theta.cos()
        }
    };
    // The governor's guarantee, whatever the state: λ never below lambda_min.
    let thrust = if p.governor {
        thrust.max(p.lambda_min)
    } else {
        thrust
    };

    RotatorOutputs {
        thrust,
        torque,
        theta,
        theta_d,
        omega_n: p.vehicle.natural_frequency(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{Rng, Spoiled, assert_close};

    /// The paper's scalar law (19) for a pure rotation `θ`, `w = θ̇ a` with diagonal J.
    fn scalar_torque(p: &RotatorParameters, time: f64, theta: f64, rate: f64) -> f64 {
        let omega = p.angular_frequency();
        let theta_d = p.theta_max * (omega * time).sin();
        let theta_d_rate = p.theta_max * omega * (omega * time).cos();
        let theta_d_acceleration = -omega * omega * theta_d;
        let j = p.vehicle.inertia.diagonal().dot(&p.axis.unit_vector());
        j * (theta_d_acceleration - p.alpha * (rate - theta_d_rate) - p.beta * (theta - theta_d))
    }

    #[test]
    fn pure_rotations_follow_the_scalar_law() {
        let mut rng = Rng::new(21);
        for axis in [RotationAxis::North, RotationAxis::East] {
            let p = RotatorParameters {
                axis,
                omega_ratio: 0.5,
                ..RotatorParameters::default()
            };
            let a = axis.unit_vector();
            for _ in 0..200 {
                let (time, theta, rate) = (
                    rng.uniform(0.0, 10.0),
                    rng.uniform(-1.2, 1.2),
                    rng.uniform(-3.0, 3.0),
                );
                let input = RotatorInputs {
                    rotational: RotationalState {
                        rotation: axis.rotation(theta),
                        angular_velocity: rate * a,
                    },
                    ..RotatorInputs::default()
                };
                let out = rotation_law(&p, time, &input);
                // Round-off only: the one inexact step is atan2 of the relative rotation.
                assert_close(
                    &out.torque,
                    &(scalar_torque(&p, time, theta, rate) * a),
                    1e-12,
                );
                assert!((out.theta - theta).abs() <= 1e-15);
                assert_eq!(
                    out.theta_d,
                    p.theta_max * (p.angular_frequency() * time).sin()
                );
                let (m, d, g) = (p.vehicle.mass, p.vehicle.tool_offset, p.vehicle.gravity);
                let thrust = match axis {
                    RotationAxis::North => m * g * theta.cos() - m * d.z * rate * rate,
                    RotationAxis::East => {
                        let theta_d_acceleration = -p.angular_frequency().powi(2) * out.theta_d;
                        -m * d.x * theta_d_acceleration - m * d.z * rate * rate
                            + m * g * theta.cos()
                    }
                };
                assert!((out.thrust - thrust).abs() <= 1e-14 * m * g);
            }
        }
    }

    #[test]
    fn starts_level_with_thrust_m_g() {
        for axis in [RotationAxis::North, RotationAxis::East] {
            let p = RotatorParameters {
                axis,
                ..RotatorParameters::default()
            };
            let out = rotation_law(&p, 0.0, &RotatorInputs::default());
            assert_eq!(out.thrust, p.vehicle.mass * p.vehicle.gravity);
            assert_eq!((out.theta, out.theta_d), (0.0, 0.0));
            assert_eq!(out.omega_n, (9.81f64 / 0.2).sqrt());
            // At t = 0 only the feed-forward rate term J α θ̇^d a acts.
            let expected = p.vehicle.inertia
                * (p.alpha * p.theta_max * p.angular_frequency() * axis.unit_vector());
            assert_close(&out.torque, &expected, 1e-15);
        }
    }

    #[test]
    fn measured_contact_reaction_is_cancelled() {
        let mut rng = Rng::new(22);
        let p = RotatorParameters {
            force_sensor_gain: 1.05,
            ..RotatorParameters::default()
        };
        for _ in 0..100 {
            let free = RotatorInputs {
                rotational: RotationalState {
                    rotation: rng.attitude().to_rotation_matrix().into_inner(),
                    angular_velocity: rng.vector(2.0),
                },
                ..RotatorInputs::default()
            };
            let loaded = RotatorInputs {
                contact: Contact {
                    force: rng.vector(10.0),
                    torque: rng.vector(1.0),
                },
                ..free
            };
            let time = rng.uniform(0.0, 5.0);
            let rt = free.rotational.rotation.transpose();
            let tool_torque = 1.05
                * (p.vehicle.tool_offset.cross(&(rt * loaded.contact.force))
                    + rt * loaded.contact.torque);
            let difference =
                rotation_law(&p, time, &free).torque - rotation_law(&p, time, &loaded).torque;
            assert_close(&difference, &tool_torque, 1e-14);
        }
    }

    #[test]
    fn axis_codes() {
        assert_eq!(RotationAxis::try_from(1), Ok(RotationAxis::North));
        assert_eq!(RotationAxis::try_from(2), Ok(RotationAxis::East));
        for code in [0, 3, -1] {
            let error = RotationAxis::try_from(code).unwrap_err();
            assert_eq!(error.parameter, "axis");
            assert!(
                error
                    .message
                    .starts_with(&format!("axis = {code} must be 1"))
            );
        }
        assert_eq!(i32::from(RotationAxis::East), 2);
    }

    #[test]
    fn validate_names_the_bad_parameter() {
        assert_eq!(RotatorParameters::default().validate(), Ok(()));
        let cases: [Spoiled<RotatorParameters>; 17] = [
            ("ramp_time", |p| p.ramp_time = 0.0),
            ("ramp_time", |p| p.ramp_time = -1.0),
            ("ramp_time", |p| p.ramp_time = f64::NAN),
            ("lambda_min", |p| p.lambda_min = 1.03 * 9.81 + 0.1),
            ("lambda_min", |p| p.lambda_min = f64::INFINITY),
            ("theta_max", |p| p.theta_max = 0.0),
            ("theta_max", |p| p.theta_max = FRAC_PI_2),
            ("theta_max", |p| p.theta_max = f64::NAN),
            ("omega_ratio", |p| p.omega_ratio = 0.0),
            ("m", |p| p.vehicle.mass = -1.0),
            ("J", |p| p.vehicle.inertia[(0, 2)] = 0.01),
            ("g", |p| p.vehicle.gravity = 0.0),
            ("d[3]", |p| p.vehicle.tool_offset.z = 0.0),
            ("alpha", |p| p.alpha = 0.0),
            ("alpha", |p| p.alpha = -20.0),
            ("beta", |p| p.beta = 0.0),
            ("force_sensor_gain", |p| p.force_sensor_gain = f64::INFINITY),
        ];
        for (parameter, spoil) in cases {
            let mut p = RotatorParameters {
                vehicle: VehicleModel {
                    mass: 1.03,
                    ..VehicleModel::default()
                },
                ..RotatorParameters::default()
            };
            spoil(&mut p);
            assert_eq!(p.validate().expect_err(parameter).parameter, parameter);
        }
    }

    const SIN_MODES: [ReferenceMode; 2] = [ReferenceMode::Sine, ReferenceMode::SmoothStart];

    fn with_reference(
        axis: RotationAxis,
        omega_ratio: f64,
        reference: ReferenceMode,
    ) -> RotatorParameters {
        RotatorParameters {
            axis,
            theta_max: match axis {
                RotationAxis::North => std::f64::consts::FRAC_PI_6,
                RotationAxis::East => std::f64::consts::FRAC_PI_4,
            },
            omega_ratio,
            reference,
            ..RotatorParameters::default()
        }
        .prepared()
        .unwrap()
    }

    #[test]
    fn the_sine_is_18_bit_for_bit() {
        let p = with_reference(RotationAxis::North, 1.0, ReferenceMode::Sine);
        let omega = p.angular_frequency();
        for i in 0..1000 {
            let t = f64::from(i) * 0.0137;
            let d = desired_angle(&p, t);
            let theta_d = p.theta_max * (omega * t).sin();
            assert_eq!(d.angle, theta_d);
            assert_eq!(d.rate, p.theta_max * omega * (omega * t).cos());
            assert_eq!(d.acceleration, -omega * omega * theta_d);
        }
    }

    #[test]
    fn the_smooth_start_is_the_enveloped_sine() {
        let mut rng = Rng::new(2101);
        for omega_ratio in [0.5, 1.0] {
            let p = RotatorParameters {
                ramp_time: 1.3,
                ..with_reference(RotationAxis::East, omega_ratio, ReferenceMode::SmoothStart)
            };
            let omega = p.angular_frequency();
            for _ in 0..500 {
                let t = rng.uniform(0.0, 3.0);
                // s = 10τ³ − 15τ⁴ + 6τ⁵, ṡ = 30τ²(1 − τ)²/T, s̈ = 60τ(1 − τ)(1 − 2τ)/T².
                let tau = (t / 1.3).min(1.0);
                let s = tau.powi(3) * (10.0 - 15.0 * tau + 6.0 * tau * tau);
                let ds = 30.0 * tau * tau * (1.0 - tau).powi(2) / 1.3;
                let dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (1.3 * 1.3);
                let (x, dx, ddx) = (
                    p.theta_max * (omega * t).sin(),
                    p.theta_max * omega * (omega * t).cos(),
                    -p.theta_max * omega * omega * (omega * t).sin(),
                );
                let d = desired_angle(&p, t);
                assert!((d.angle - s * x).abs() <= 1e-15);
                assert!((d.rate - (ds * x + s * dx)).abs() <= 1e-14);
                assert!((d.acceleration - (dds * x + 2.0 * ds * dx + s * ddx)).abs() <= 1e-13);
                if t >= 1.3 {
                    // After the ramp: (18) itself, bit for bit.
                    let sine = RotatorParameters {
                        reference: ReferenceMode::Sine,
                        ..p.clone()
                    };
                    assert_eq!(d, desired_angle(&sine, t));
                }
            }
        }
    }

    #[test]
    fn the_enveloped_modes_start_at_rest() {
        for axis in [RotationAxis::North, RotationAxis::East] {
            for omega_ratio in [0.5, 1.0] {
                for reference in [ReferenceMode::SmoothStart, ReferenceMode::LeastForce] {
                    let p = with_reference(axis, omega_ratio, reference);
                    assert_eq!(desired_angle(&p, 0.0), DesiredAngle::default());
                    // Continuity at 0: s ~ 10 (t/T)³, so θ = O(t³), θ̇ = O(t²), θ̈ = O(t).
                    for t in [1e-6, 1e-4, 1e-3] {
                        let d = desired_angle(&p, t);
                        let scale =
                            10.0 * p.theta_max * omega_ratio * 7.1 * (t / p.ramp_time).powi(3);
                        assert!(d.angle.abs() <= scale * t.max(1.0), "{t}");
                        assert!(d.rate.abs() <= 3.0 * scale / t + 40.0 * scale);
                        assert!(d.acceleration.abs() <= 6.0 * scale / (t * t) + 1e3 * scale / t);
                    }
                    // The paper's (18) starts at θ̇ = θmax ω instead.
                    let sine = with_reference(axis, omega_ratio, ReferenceMode::Sine);
                    assert_eq!(
                        desired_angle(&sine, 0.0).rate,
                        sine.theta_max * sine.angular_frequency()
                    );
                }
            }
        }
    }

    #[test]
    fn the_least_force_swing_holds_its_demand_at_plus_minus_f() {
        for axis in [RotationAxis::North, RotationAxis::East] {
            for omega_ratio in [0.5, 1.0] {
                let p = with_reference(axis, omega_ratio, ReferenceMode::LeastForce);
                let swing = p.swing.as_ref().unwrap();
                let pendulum = p.pendulum();
                let period = std::f64::consts::TAU / p.angular_frequency();
                // The same period and amplitude as (18).
                assert!(((swing.first + swing.second) * 2.0 - period).abs() <= 1e-9 * period);
                let (mut largest, mut swept, mut previous) = (f64::NEG_INFINITY, 0.0, None::<f64>);
                for i in 0..=4000 {
                    let t = p.ramp_time + f64::from(i) * period / 4000.0;
                    let d = desired_angle(&p, t);
                    let (lateral, _) = contact_demand(&p, &d);
                    // Bang-bang: |f| = F everywhere, up to the interpolation (the demand jumps at
                    // the switch, smeared over one table cell).
                    let near_switch = (d.angle - swing.switch).abs() < 0.02;
                    if !near_switch {
                        assert!(
                            (lateral.abs() - swing.force).abs() <= 1e-4 * swing.force.max(1.0),
                            "{t} {lateral}"
                        );
                    }
                    // θ̇² is the closed-form branch u(θ) of its side of the switch.
                    let braking_sign = if swing.braking { -1.0 } else { 1.0 };
                    let up = d.rate >= 0.0;
                    let forward_side = (d.angle < swing.switch) == up;
                    let branch = Branch {
                        pendulum,
                        force: if forward_side {
                            braking_sign * swing.force
                        } else {
                            -braking_sign * swing.force
                        },
                        end: if d.angle < swing.switch {
                            -p.theta_max
                        } else {
                            p.theta_max
                        },
                    };
                    let branch = if up {
                        branch
                    } else {
                        // On the return stroke the path is retraced: the same u(θ).
                        Branch {
                            force: if d.angle < swing.switch {
                                braking_sign * swing.force
                            } else {
                                -braking_sign * swing.force
                            },
                            ..branch
                        }
                    };
                    if !near_switch {
                        assert!(
                            (d.rate * d.rate - branch.speed_squared(d.angle)).abs()
                                <= 1e-6 * (1.0 + d.rate * d.rate),
                            "{t}"
                        );
                    }
                    largest = largest.max(d.angle.abs());
                    if let Some(previous) = previous {
                        swept += (d.angle - previous).abs();
                    }
                    previous = Some(d.angle);
                }
                assert!((largest - p.theta_max).abs() <= 1e-6);
                assert!((swept - 4.0 * p.theta_max).abs() <= 2f64.to_radians());
                // Periodic, and at θ = 0 on the up-stroke at the multiples of the period.
                let d0 = desired_angle(&p, 10.0 * period);
                assert!(d0.angle.abs() <= 1e-8 && d0.rate > 0.0, "{d0:?}");
            }
        }
    }

    #[test]
    fn the_least_force_of_the_linear_pendulum_is_the_closed_form() {
        // Small swings of the screwdriver's pendulum at ω_n/2: a half-swing takes T_n = 2π/ω_n,
        // and braking with |f| = F turns each quarter into a half-oscillation about ∓F/g; it
        // fits exactly when F = g θmax / 2 (docs/motion.md). At ω_n: F = 0, the free pendulum.
        let pendulum = Pendulum {
            h: 0.2,
            c: 0.0,
            g: 9.81,
        };
        let omega_n = (9.81f64 / 0.2).sqrt();
        let theta_max = 1e-3;
        let (force, braking) = pendulum.least_force(theta_max, std::f64::consts::TAU / omega_n);
        assert!(braking);
        assert!(
            (force - 9.81 * theta_max / 2.0).abs() <= 2e-3 * 9.81 * theta_max / 2.0,
            "{force}"
        );
        let (free, _) = pendulum.least_force(theta_max, std::f64::consts::PI / omega_n);
        assert!(free <= 1e-4 * 9.81 * theta_max, "{free}");
    }

    #[test]
    fn the_governor_keeps_lambda_at_or_above_lambda_min_at_every_point() {
        use crate::closed_loop::{COMMUNICATION_STEP, RotationLoop, SampledLoop};
        use crate::plant::{PlantParameters, PlantState};
        use crate::worksite::WorksiteParameters;
        let mut rng = Rng::new(2102);
        for case in 0..12 {
            let axis = if case % 2 == 0 {
                RotationAxis::East
            } else {
                RotationAxis::North
            };
            let reference = [
                ReferenceMode::Sine,
                ReferenceMode::SmoothStart,
                ReferenceMode::LeastForce,
            ][case % 3];
            let plant = PlantParameters::default();
            let lambda_min = rng.uniform(-1.0, 5.0);
            let law = RotatorParameters {
                axis,
                theta_max: rng.uniform(0.2, 1.0),
                omega_ratio: rng.uniform(0.3, 1.5),
                alpha: rng.uniform(5.0, 40.0),
                beta: rng.uniform(10.0, 400.0),
                reference,
                governor: true,
                lambda_min,
                ramp_time: rng.uniform(0.2, 2.0),
                vehicle: VehicleModel {
                    mass: 1.03,
                    ..plant.vehicle
                },
                ..RotatorParameters::default()
            }
            .prepared()
            .unwrap();
            let closed_loop = RotationLoop {
                plant,
                law,
                worksite: WorksiteParameters::default(),
            };
            let start = PlantState {
                position: -plant.vehicle.tool_offset,
                ..PlantState::default()
            };
            let mut points = 0;
            let _ = closed_loop.run(&start, 2.0, COMMUNICATION_STEP, |_, _, exchange| {
                points += 1;
                assert!(
                    exchange.law.thrust >= lambda_min,
                    "case {case}: {}",
                    exchange.law.thrust
                );
            });
            assert!(points > 0);
        }
    }

    #[test]
    fn the_governor_leaves_a_feasible_command_alone() {
        // The screwdriver at ω_n never asks for less than m g cos θmax: the governor is idle.
        let p = with_reference(RotationAxis::North, 1.0, ReferenceMode::Sine);
        let governed = RotatorParameters {
            governor: true,
            ..p.clone()
        };
        let mut rng = Rng::new(2103);
        for _ in 0..200 {
            let theta = rng.uniform(-0.5, 0.5);
            let input = RotatorInputs {
                rotational: RotationalState {
                    rotation: RotationAxis::North.rotation(theta),
                    angular_velocity: rng.uniform(-3.0, 3.0) * Vector3::x(),
                },
                ..RotatorInputs::default()
            };
            let t = rng.uniform(0.0, 5.0);
            assert_eq!(
                rotation_law(&p, t, &input),
                rotation_law(&governed, t, &input)
            );
        }
    }

    #[test]
    fn reference_codes() {
        assert_eq!(ReferenceMode::try_from(3), Ok(ReferenceMode::LeastForce));
        let error = ReferenceMode::try_from(4).unwrap_err();
        assert_eq!(error.parameter, "reference");
        assert!(error.message.starts_with("reference = 4 must be 1"));
        for mode in SIN_MODES {
            assert!(
                with_reference(RotationAxis::North, 1.0, mode)
                    .swing
                    .is_none()
            );
        }
    }
}
