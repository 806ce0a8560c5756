//! Beyond the paper (issue 7): the stability of the tool-tip tracking loop of Sec. 4.1 and of
//! its internal (pendulum) mode, with and without swing damping, and the figures of merit of a
//! tracking run.
//!
//! The closed loop is the plant (1), (2) driven by the tracking law (14), (8), (15) with the
//! reference `y_d(t)` of a [`TrajectoryParameters`]. Its state is the plant's `x, ẋ, R, w` and
//! the law's `∫ ẇ^d dt` of (15): 15 dimensions, `R` counting 3. Two versions of it:
//!
//! - the *continuous* loop ([`ClosedLoop::flow`]): the law is re-evaluated at every RK4 stage,
//!   as if there were no sampling. It is the one linearised here, at hover ([`ClosedLoop::hover`],
//!   [`ClosedLoop::jacobian`]) and over one period of the saddle ([`ClosedLoop::periodic_orbit`],
//!   [`ClosedLoop::monodromy`], Floquet multipliers);
//! - the *sampled* loop ([`ClosedLoop::sampled_step`], [`run_tracking`]): the law's outputs are
//!   held over each communication step, exactly as a co-simulation master runs the FMUs.
//!
//! Deviations from a state live in the chart `(δx, δẋ, δφ, δw, δz)` with `R = R₀ exp(S(δφ))`
//! (`δφ` in {B}) and `z = ∫ẇ^d dt`.
//!
//! Why the internal mode is undamped, and why `swing_damping` damps it (docs/swing-damping.md):
//! with (8) solved exactly the tool tip obeys `m ÿ = u` (Sec. 3.2), and the rest of the motion is
//! the internal dynamics (9). Linearised at hover about `N^B` (10), (11) row 2 reads
//! `−m d3 θ̈ + m g θ = u'2`: a pendulum of length `|d3|` hanging from the tool tip (`d3 < 0`),
//! `ω_n = √(g/|d3|)`, with no damping term. The pivot's acceleration `ÿ = u/m` is the only way to
//! reach it. Swing damping adds `c m (ẋ − ẏ)` to (14); at hover `ẋ − ẏ ≈ (0, d3 θ̇, 0)`, so
//! `u'2 ⊃ c m d3 θ̇` and the pendulum becomes `θ̈ + c θ̇ + (g/|d3|) θ = 0` when the tip holds
//! still: damped for `c > 0`, anti-damped for `c < 0`. With the tip loop `m ë + b ė + k e = u_c`
//! closed around it the characteristic polynomial of each tilt channel is
//! [`hover_characteristic_polynomial`].

use nalgebra::{Complex, DMatrix, Matrix3, Quaternion, SMatrix, SVector, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::plant::{self, Escape, PlantInputs, PlantParameters, PlantState};
use crate::so3::hat;
use crate::tracker::{self, TrackerInputs, TrackerOutputs, TrackerParameters};
use crate::trajectory::{self, Reference, TrajectoryParameters, TrajectoryShape};

/// Dimension of the closed loop's state: `x, ẋ, R, w` of the plant (R counts 3) and `∫ẇ^d dt`.
pub const DIM: usize = 15;

/// A matrix on the closed loop's chart: a Jacobian or a monodromy matrix.
pub type LoopMatrix = SMatrix<f64, DIM, DIM>;

/// A deviation `(δx, δẋ, δφ, δw, δz)` in the chart of the module documentation.
pub type Deviation = SVector<f64, DIM>;

/// Offsets of the blocks of a [`Deviation`].
pub const POSITION: usize = 0;
pub const VELOCITY: usize = 3;
pub const ATTITUDE: usize = 6;
pub const ANGULAR_VELOCITY: usize = 9;
pub const RATE_INTEGRAL: usize = 12;

/// The RK4 step of the continuous loop, s: the pendulum (7 rad/s), the tip loop and the rate loop
/// (`α` = 10 1/s) are all resolved to far below the finite-difference steps.
pub const CONTINUOUS_STEP: f64 = 1e-3;

/// The communication step of the paper's scenarios, s.
pub const COMMUNICATION_STEP: f64 = 1e-3;

/// The state of the closed loop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoopState {
    pub plant: PlantState,
    /// `∫ ẇ^d dt` of (15), rad/s.
    pub rate_integral: Vector3<f64>,
}

impl LoopState {
    /// At rest, level, with the tool tip at `tool_tip` (the tracking scenario's start).
    pub fn at_rest(tool_tip: Vector3<f64>, tool_offset: &Vector3<f64>) -> Self {
        Self {
            plant: PlantState {
                position: tool_tip - tool_offset,
                ..PlantState::default()
            },
            rate_integral: Vector3::zeros(),
        }
    }

    /// `self ⊕ δ`: the state displaced by `δ` in the chart.
    pub fn displaced(&self, delta: &Deviation) -> Self {
        let block = |i: usize| Vector3::new(delta[i], delta[i + 1], delta[i + 2]);
        Self {
            plant: PlantState {
                position: self.plant.position + block(POSITION),
                velocity: self.plant.velocity + block(VELOCITY),
                attitude: self.plant.attitude * UnitQuaternion::from_scaled_axis(block(ATTITUDE)),
                angular_velocity: self.plant.angular_velocity + block(ANGULAR_VELOCITY),
            },
            rate_integral: self.rate_integral + block(RATE_INTEGRAL),
        }
    }

    /// `self ⊖ base`: the deviation `δ` with `base ⊕ δ = self`.
    pub fn deviation_from(&self, base: &Self) -> Deviation {
        let mut delta = Deviation::zeros();
        let relative = base.plant.attitude.inverse() * self.plant.attitude;
        let blocks = [
            (POSITION, self.plant.position - base.plant.position),
            (VELOCITY, self.plant.velocity - base.plant.velocity),
            (ATTITUDE, relative.scaled_axis()),
            (
                ANGULAR_VELOCITY,
                self.plant.angular_velocity - base.plant.angular_velocity,
            ),
            (RATE_INTEGRAL, self.rate_integral - base.rate_integral),
        ];
        for (offset, v) in blocks {
            delta.fixed_rows_mut::<3>(offset).copy_from(&v);
        }
        delta
    }

    pub fn is_finite(&self) -> bool {
        self.plant.is_finite() && self.rate_integral.iter().all(|c| c.is_finite())
    }
}

/// The plant, the tracking law (with its own estimates) and the reference, closed as in the
/// tracking scenario: the law reads `y`, `ẏ`, `R`, `w` of the plant and `y_d` of the path; no
/// contact (`f_e = 0`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoop {
    pub plant: PlantParameters,
    pub law: TrackerParameters,
    pub path: TrajectoryParameters,
}

/// The time derivative of a [`LoopState`], with the attitude as `q̇` of the unit quaternion.
#[derive(Clone, Copy, Debug)]
struct LoopRate {
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    attitude: Quaternion<f64>,
    angular_velocity: Vector3<f64>,
    rate_integral: Vector3<f64>,
}

/// A point of the continuous RK4: the quaternion as a plain 4-vector, renormalised after a step.
#[derive(Clone, Copy, Debug)]
struct Point {
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    attitude: Quaternion<f64>,
    angular_velocity: Vector3<f64>,
    rate_integral: Vector3<f64>,
}

impl Point {
    fn from_state(s: &LoopState) -> Self {
        Self {
            position: s.plant.position,
            velocity: s.plant.velocity,
            attitude: s.plant.attitude.into_inner(),
            angular_velocity: s.plant.angular_velocity,
            rate_integral: s.rate_integral,
        }
    }

    fn moved(&self, rate: &LoopRate, h: f64) -> Self {
        Self {
            position: self.position + rate.position * h,
            velocity: self.velocity + rate.velocity * h,
            attitude: self.attitude + rate.attitude * h,
            angular_velocity: self.angular_velocity + rate.angular_velocity * h,
            rate_integral: self.rate_integral + rate.rate_integral * h,
        }
    }

    fn state(&self) -> LoopState {
        LoopState {
            plant: PlantState {
                position: self.position,
                velocity: self.velocity,
                attitude: UnitQuaternion::new_normalize(self.attitude),
                angular_velocity: self.angular_velocity,
            },
            rate_integral: self.rate_integral,
        }
    }
}

/// The right-hand side of (1), (2) and `Ṙ = R S(w)` for held inputs, as in `plant::advance`
/// (which keeps its own private): `m ẍ = −λ R e3 + m g e3 + f_e`, `J ẇ + w × J w = τ + τ_c`,
/// `τ_c = d × Rᵀ f_e + Rᵀ τ_e` (4). The unit test `plant_rate_matches_the_plant` holds the two
/// together.
fn plant_rate(
    p: &PlantParameters,
    attitude: &Quaternion<f64>,
    velocity: &Vector3<f64>,
    w: &Vector3<f64>,
    u: &PlantInputs,
) -> (Vector3<f64>, Vector3<f64>, Quaternion<f64>, Vector3<f64>) {
    let e3 = Vector3::z();
    let r = *UnitQuaternion::new_normalize(*attitude)
        .to_rotation_matrix()
        .matrix();
    let acceleration = (u.contact_force - u.thrust * (r * e3)) / p.mass + p.gravity * e3;
    let tool_torque =
        p.tool_offset.cross(&(r.transpose() * u.contact_force)) + r.transpose() * u.contact_torque;
    let inverse_inertia = p
        .inertia
        .try_inverse()
        .unwrap_or(Matrix3::from_element(f64::NAN));
    let angular_acceleration =
        inverse_inertia * (u.torque + tool_torque - w.cross(&(p.inertia * w)));
    let attitude_rate = attitude * Quaternion::from_imag(*w) * 0.5;
    (*velocity, acceleration, attitude_rate, angular_acceleration)
}

fn escape_of(state: &PlantState, max_angular_rate: f64) -> Option<Escape> {
    if !state.is_finite() {
        return Some(Escape::NonFiniteState);
    }
    let angular_rate = state.angular_velocity.norm();
    (angular_rate > max_angular_rate).then_some(Escape::AngularRateLimit {
        angular_rate,
        limit: max_angular_rate,
    })
}

/// Where and why a run stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Escaped {
    /// The last good time, s.
    pub time: f64,
    pub escape: Escape,
}

impl ClosedLoop {
    /// The tracking scenario (DESIGN, Fig. 5): the paper's vehicle, the saddle, and a law whose
    /// estimates are the paper's (m̂ = 1.03 m, Ĵ = 1.03 J, force sensor 1.05, d̂ = d) with gains
    /// `k`, `b`, swing damping `c` and the tool offset `d3` in plant and law alike.
    pub fn tracking_scenario(k: f64, b: f64, c: f64, d3: f64) -> Self {
        let plant = PlantParameters {
            tool_offset: Vector3::new(0.3, 0.0, d3),
            ..PlantParameters::default()
        };
        let law = TrackerParameters {
            mass: 1.03 * plant.mass,
            inertia: 1.03 * plant.inertia,
            tool_offset: plant.tool_offset,
            force_sensor_gain: 1.05,
            position_gain: k,
            velocity_gain: b,
            swing_damping: c,
            ..TrackerParameters::default()
        };
        Self {
            plant,
            law,
            path: TrajectoryParameters::default(),
        }
    }

    /// As [`Self::tracking_scenario`] with a law that knows the plant exactly (no 3 % / 5 %
    /// errors).
    pub fn exact_estimates(self) -> Self {
        Self {
            law: TrackerParameters {
                mass: self.plant.mass,
                inertia: self.plant.inertia,
                tool_offset: self.plant.tool_offset,
                gravity: self.plant.gravity,
                force_sensor_gain: 1.0,
                ..self.law
            },
            ..self
        }
    }

    /// The same loop holding the tool tip at the path's centre (`y_d` constant: hover).
    pub fn holding(self) -> Self {
        Self {
            path: TrajectoryParameters {
                shape: TrajectoryShape::Hold,
                ..self.path
            },
            ..self
        }
    }

    pub fn with_swing_damping(self, c: f64) -> Self {
        Self {
            law: TrackerParameters {
                swing_damping: c,
                ..self.law
            },
            ..self
        }
    }

    /// `√(g/|d3|)`, rad/s: the frequency of the undamped internal mode at hover (11) for
    /// `d3 < 0`, its growth rate for `d3 > 0`.
    pub fn pendulum_frequency(&self) -> f64 {
        (self.plant.gravity / self.plant.tool_offset.z.abs()).sqrt()
    }

    /// The period of the saddle, `2π/ω`, s.
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.path.omega.abs()
    }

    /// The law's inputs at `state`: what the plant and the path output at `time`.
    pub fn law_inputs(&self, time: f64, state: &LoopState) -> TrackerInputs {
        let d = self.plant.tool_offset;
        let Reference {
            position,
            velocity,
            acceleration,
        } = trajectory::reference(&self.path, time);
        TrackerInputs {
            tool_tip_position: state.plant.tool_tip_position(&d),
            tool_tip_velocity: state.plant.tool_tip_velocity(&d),
            rotation: state.plant.rotation(),
            angular_velocity: state.plant.angular_velocity,
            reference_position: position,
            reference_velocity: velocity,
            reference_acceleration: acceleration,
            contact_force: Vector3::zeros(),
        }
    }

    /// The law's outputs at `state`, (14), (8), (15).
    pub fn law_outputs(&self, time: f64, state: &LoopState) -> TrackerOutputs {
        tracker::tracking_law(
            &self.law,
            &self.law_inputs(time, state),
            &state.rate_integral,
        )
    }

    fn rate(&self, time: f64, point: &Point) -> LoopRate {
        let state = point.state();
        let out = self.law_outputs(time, &state);
        let inputs = PlantInputs {
            thrust: out.thrust,
            torque: out.torque,
            ..PlantInputs::default()
        };
        let (position, velocity, attitude, angular_velocity) = plant_rate(
            &self.plant,
            &point.attitude,
            &point.velocity,
            &point.angular_velocity,
            &inputs,
        );
        LoopRate {
            position,
            velocity,
            attitude,
            angular_velocity,
            rate_integral: out.desired_angular_acceleration,
        }
    }

    fn rk4(&self, time: f64, start: &Point, h: f64) -> Point {
        let k1 = self.rate(time, start);
        let k2 = self.rate(time + h / 2.0, &start.moved(&k1, h / 2.0));
        let k3 = self.rate(time + h / 2.0, &start.moved(&k2, h / 2.0));
        let k4 = self.rate(time + h, &start.moved(&k3, h));
        let mean = LoopRate {
            position: (k1.position + (k2.position + k3.position) * 2.0 + k4.position) / 6.0,
            velocity: (k1.velocity + (k2.velocity + k3.velocity) * 2.0 + k4.velocity) / 6.0,
            attitude: (k1.attitude + (k2.attitude + k3.attitude) * 2.0 + k4.attitude) / 6.0,
            angular_velocity: (k1.angular_velocity
                + (k2.angular_velocity + k3.angular_velocity) * 2.0
                + k4.angular_velocity)
                / 6.0,
            rate_integral: (k1.rate_integral
                + (k2.rate_integral + k3.rate_integral) * 2.0
                + k4.rate_integral)
                / 6.0,
        };
        start.moved(&mean, h)
    }

    /// The continuous loop (no sampling: the law re-evaluated at each RK4 stage) from `state` at
    /// `time` over `duration`, in equal steps of at most [`CONTINUOUS_STEP`]; stops like the
    /// plant at a non-finite state or `|w|` above `max_angular_rate`.
    pub fn flow(&self, time: f64, state: &LoopState, duration: f64) -> Result<LoopState, Escaped> {
        let steps = (duration / CONTINUOUS_STEP).ceil().max(1.0) as usize;
        let h = duration / steps as f64;
        let mut point = Point::from_state(state);
        let mut last = *state;
        for n in 0..steps {
            let t = time + n as f64 * h;
            point = self.rk4(t, &point, h);
            let next = point.state();
            if let Some(escape) = escape_of(&next.plant, self.plant.max_angular_rate) {
                return Err(Escaped { time: t, escape });
            }
            point = Point::from_state(&next);
            last = next;
        }
        Ok(last)
    }

    /// One communication step of the sampled loop, as the co-simulation runs the FMUs: the law's
    /// outputs at `time` held over `h` by `plant::advance`, `∫ẇ^d dt` advanced by `ẇ^d h`.
    /// Returns the new state and the law's outputs at `time`.
    pub fn sampled_step(
        &self,
        time: f64,
        state: &LoopState,
        h: f64,
    ) -> (Result<LoopState, Escaped>, TrackerOutputs) {
        let out = self.law_outputs(time, state);
        let inputs = PlantInputs {
            thrust: out.thrust,
            torque: out.torque,
            ..PlantInputs::default()
        };
        let advance = plant::advance(&self.plant, &state.plant, &inputs, h);
        let next = match advance.escape {
            Some(escape) => Err(Escaped {
                time: time + advance.elapsed,
                escape,
            }),
            None => Ok(LoopState {
                plant: advance.state,
                rate_integral: tracker::advance_rate_integral(
                    &state.rate_integral,
                    &out.desired_angular_acceleration,
                    h,
                ),
            }),
        };
        (next, out)
    }

    /// The time derivative of a deviation `δ` from a solution passing through `base` at `time`,
    /// exact (not linearised): `δ̇φ = w − exp(−S(δφ)) w₀` up to a factor `I + O(δφ)` whose first
    /// order cancels in the central differences of [`Self::jacobian`].
    fn deviation_rate(&self, time: f64, base: &LoopState, delta: &Deviation) -> Deviation {
        let moved = base.displaced(delta);
        let r0 = self.rate(time, &Point::from_state(base));
        let r = self.rate(time, &Point::from_state(&moved));
        let e = UnitQuaternion::from_scaled_axis(delta.fixed_rows::<3>(ATTITUDE).into_owned());
        let w0 = base.plant.angular_velocity;
        let mut out = Deviation::zeros();
        let blocks = [
            (POSITION, r.position - r0.position),
            (VELOCITY, r.velocity - r0.velocity),
            (
                ATTITUDE,
                moved.plant.angular_velocity - e.inverse_transform_vector(&w0),
            ),
            (ANGULAR_VELOCITY, r.angular_velocity - r0.angular_velocity),
            (RATE_INTEGRAL, r.rate_integral - r0.rate_integral),
        ];
        for (offset, v) in blocks {
            out.fixed_rows_mut::<3>(offset).copy_from(&v);
        }
        out
    }

    /// `A(t) = ∂δ̇/∂δ` of the continuous loop at `(time, state)`: its linearisation there, by
    /// central differences. At an equilibrium its eigenvalues decide local stability; along a
    /// moving solution it is the frozen-time linearisation (a heuristic: see [`Self::monodromy`]).
    pub fn jacobian(&self, time: f64, state: &LoopState) -> LoopMatrix {
        let mut a = LoopMatrix::zeros();
        for j in 0..DIM {
            let step = 1e-6;
            let mut delta = Deviation::zeros();
            delta[j] = step;
            let ahead = self.deviation_rate(time, state, &delta);
            let behind = self.deviation_rate(time, state, &(-delta));
            a.set_column(j, &((ahead - behind) / (2.0 * step)));
        }
        a
    }

    /// The hover equilibrium of [`Self::holding`]: level, at rest, the tool tip at
    /// `center + (0, 0, (m − m̂) g / k)`. The steady offset is the price of the mass estimate:
    /// (8) asks for `λ = m̂ g − u3`, the plant needs `m g`, so `u3 = −k e3 = (m̂ − m) g`.
    /// Valid for a loop whose path holds (the state is an equilibrium only then).
    pub fn hover(&self) -> LoopState {
        let offset =
            (self.plant.mass - self.law.mass) * self.plant.gravity / self.law.position_gain;
        LoopState::at_rest(
            self.path.center + Vector3::new(0.0, 0.0, offset),
            &self.plant.tool_offset,
        )
    }

    /// The monodromy matrix `∂φ_T(s)/∂s` of the continuous loop over `period` from `state` at
    /// `time` (central differences of the flow, in the chart). If `state` starts a periodic
    /// orbit its eigenvalues are the Floquet multipliers: the orbit is asymptotically stable when
    /// all (but the neutral ones) lie inside the unit circle.
    pub fn monodromy(
        &self,
        time: f64,
        state: &LoopState,
        period: f64,
    ) -> Result<LoopMatrix, Escaped> {
        let end = self.flow(time, state, period)?;
        let mut m = LoopMatrix::zeros();
        for j in 0..DIM {
            let step = 1e-6;
            let mut delta = Deviation::zeros();
            delta[j] = step;
            let ahead = self.flow(time, &state.displaced(&delta), period)?;
            let behind = self.flow(time, &state.displaced(&(-delta)), period)?;
            let column = (ahead.deviation_from(&end) - behind.deviation_from(&end)) / (2.0 * step);
            m.set_column(j, &column);
        }
        Ok(m)
    }

    /// The periodic orbit of the continuous loop (period [`Self::period`]), by Newton's method on
    /// `φ_T(s) ⊖ s = 0` from `guess` at t = 0, with a least-squares step (SVD) because the
    /// monodromy has neutral directions (`ż3 = ẇ3^d = 0`: the yaw integral is a constant of the
    /// motion). Returns the orbit's start and its monodromy matrix.
    pub fn periodic_orbit(&self, guess: &LoopState) -> Result<PeriodicOrbit, OrbitError> {
        let period = self.period();
        let mut state = *guess;
        let mut last_residual = f64::INFINITY;
        for iteration in 0..12 {
            let end = self
                .flow(0.0, &state, period)
                .map_err(OrbitError::Escaped)?;
            let residual = end.deviation_from(&state);
            let monodromy = self
                .monodromy(0.0, &state, period)
                .map_err(OrbitError::Escaped)?;
            let norm = residual.norm();
            if norm < 1e-9 {
                return Ok(PeriodicOrbit {
                    start: state,
                    period,
                    monodromy,
                    residual: norm,
                    iterations: iteration,
                });
            }
            if norm.is_nan() || norm >= 10.0 * last_residual {
                return Err(OrbitError::NoConvergence { residual: norm });
            }
            last_residual = norm;
            // (Φ − I) δ = −r, in the least-squares sense (neutral directions stay put).
            let jacobian = DMatrix::from_fn(DIM, DIM, |i, j| {
                monodromy[(i, j)] - if i == j { 1.0 } else { 0.0 }
            });
            let rhs = DMatrix::from_fn(DIM, 1, |i, _| -residual[i]);
            let svd = jacobian.svd(true, true);
            let solution = svd
                .solve(&rhs, 1e-8 * svd.singular_values.max())
                .map_err(|_| OrbitError::NoConvergence { residual: norm })?;
            let step = Deviation::from_fn(|i, _| solution[(i, 0)]);
            state = state.displaced(&step);
        }
        Err(OrbitError::NoConvergence {
            residual: last_residual,
        })
    }
}

impl ClosedLoop {
    /// A first guess at the saddle's periodic orbit: the tool tip on the path at t = 0, level, not
    /// turning. [`ClosedLoop::periodic_orbit`] converges from it in a few Newton steps whenever
    /// the orbit is not violently unstable (the orbit tilts the vehicle by a few degrees).
    pub fn orbit_guess(&self) -> LoopState {
        let reference = trajectory::reference(&self.path, 0.0);
        let mut guess = LoopState::at_rest(reference.position, &self.plant.tool_offset);
        guess.plant.velocity = reference.velocity;
        guess
    }

    /// The saddle's periodic orbit of the continuous loop: Newton from [`Self::orbit_guess`],
    /// and if that fails, from the orbit of the same loop with more swing damping, continued back
    /// in steps of `c`.
    pub fn saddle_orbit(&self) -> Result<PeriodicOrbit, OrbitError> {
        let direct = self.periodic_orbit(&self.orbit_guess());
        if direct.is_ok() {
            return direct;
        }
        let c = self.law.swing_damping;
        let helper = self.with_swing_damping(c.max(0.0) + 4.0);
        let mut orbit = helper.periodic_orbit(&helper.orbit_guess())?;
        let steps = 16;
        for n in 1..=steps {
            let c_n =
                helper.law.swing_damping + (c - helper.law.swing_damping) * n as f64 / steps as f64;
            orbit = self.with_swing_damping(c_n).periodic_orbit(&orbit.start)?;
        }
        Ok(orbit)
    }
}

/// A periodic orbit of the continuous loop and its monodromy matrix.
#[derive(Clone, Copy, Debug)]
pub struct PeriodicOrbit {
    /// The state at t = 0 (and at every multiple of the period).
    pub start: LoopState,
    pub period: f64,
    pub monodromy: LoopMatrix,
    /// `|φ_T(s) ⊖ s|` at the returned start.
    pub residual: f64,
    pub iterations: usize,
}

impl PeriodicOrbit {
    /// The Floquet multipliers `μ`, the eigenvalues of the monodromy matrix.
    pub fn multipliers(&self) -> Vec<Complex<f64>> {
        eigenvalues(&self.monodromy)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OrbitError {
    /// The loop escaped during a shooting run.
    Escaped(Escaped),
    NoConvergence {
        residual: f64,
    },
}

/// The eigenvalues of a loop matrix (Schur decomposition), sorted by decreasing real part, then
/// by increasing imaginary part.
pub fn eigenvalues(a: &LoopMatrix) -> Vec<Complex<f64>> {
    let mut values: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
    values.sort_by(|x, y| y.re.total_cmp(&x.re).then(x.im.total_cmp(&y.im)));
    values
}

/// The Floquet exponent `ln(μ)/T` of a multiplier `μ`: its real part is the growth rate, 1/s;
/// its imaginary part is known only up to multiples of `2π/T`.
pub fn floquet_exponent(multiplier: Complex<f64>, period: f64) -> Complex<f64> {
    multiplier.ln() / period
}

/// The coefficients `[a0, a1, a2, a3, a4]` (of `s⁰ … s⁴`, monic) of the characteristic polynomial
/// of one tilt channel at hover, for an exact model and `β = 0` (docs/swing-damping.md):
/// `(|d3| s² + g)(m s² + b s + k) + c m |d3| s³ = 0` (a tool above the centre of mass, `d3 < 0`).
/// At `c = 0` it factors into the tip loop `m s² + b s + k` and the undamped pendulum
/// `s² + g/|d3|`.
pub fn hover_characteristic_polynomial(
    m: f64,
    k: f64,
    b: f64,
    c: f64,
    d3: f64,
    g: f64,
) -> [f64; 5] {
    let h = -d3;
    // (−d3 s² + g)(m s² + b s + k) − c m d3 s³, divided by m h.
    let lead = m * h;
    [
        g * k / lead,
        g * b / lead,
        (h * k + m * g) / lead,
        (h * b + c * m * h) / lead,
        1.0,
    ]
}

/// Routh-Hurwitz for the quartic of [`hover_characteristic_polynomial`]: with `c > 0` all of its
/// roots are in the open left half-plane if and only if `c < (b/m)(g/|d3| − k/m)/(k/m)`; with
/// `c < 0` never (`d3 < 0`). Returns the bound `c_max` (∞-free: negative when `k/m ≥ g/|d3|`, in
/// which case no `c > 0` stabilises the ideal hover).
pub fn hover_swing_damping_bound(m: f64, k: f64, b: f64, d3: f64, g: f64) -> f64 {
    let (damping, stiffness, pendulum) = (b / m, k / m, g / d3.abs());
    damping * (pendulum - stiffness) / stiffness
}

/// The roots of a monic polynomial `[a0, …, a_{n−1}, 1]` (eigenvalues of its companion matrix).
pub fn polynomial_roots(coefficients: &[f64]) -> Vec<Complex<f64>> {
    let n = coefficients.len() - 1;
    let companion = DMatrix::from_fn(n, n, |i, j| {
        if i == n - 1 {
            -coefficients[j] / coefficients[n]
        } else if j == i + 1 {
            1.0
        } else {
            0.0
        }
    });
    let mut roots: Vec<Complex<f64>> = companion.complex_eigenvalues().iter().copied().collect();
    roots.sort_by(|x, y| y.re.total_cmp(&x.re).then(x.im.total_cmp(&y.im)));
    roots
}

/// Reorders `next` to follow `previous` (eigenvalues of a matrix that changed a little): the
/// globally closest pairs under `distance` are matched first, each element used once.
pub fn follow_by(
    previous: &[Complex<f64>],
    next: &[Complex<f64>],
    distance: impl Fn(&Complex<f64>, &Complex<f64>) -> f64,
) -> Vec<Complex<f64>> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(previous.len() * next.len());
    for (i, p) in previous.iter().enumerate() {
        for (j, q) in next.iter().enumerate() {
            pairs.push((distance(p, q), i, j));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut taken_previous = vec![false; previous.len()];
    let mut taken_next = vec![false; next.len()];
    let mut out = vec![Complex::new(f64::NAN, f64::NAN); previous.len()];
    for (_, i, j) in pairs {
        if !taken_previous[i] && !taken_next[j] {
            taken_previous[i] = true;
            taken_next[j] = true;
            out[i] = next[j];
        }
    }
    out
}

/// [`follow_by`] with the plain distance `|p − q|`.
pub fn follow(previous: &[Complex<f64>], next: &[Complex<f64>]) -> Vec<Complex<f64>> {
    follow_by(previous, next, |p, q| (p - q).norm())
}

/// Growth rates (eigenvalues of a Jacobian, or Floquet exponents) of the 15 modes of the loop,
/// and which four of them are the internal (pendulum) mode: the roll and pitch swing, two complex
/// pairs near `±i √(g/|d3|)` for `c = 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// The swing damping `c` of the loop, 1/s.
    pub swing_damping: f64,
    /// 1/s. For Floquet exponents the imaginary part is taken on the branch nearest the hover
    /// eigenvalue each one continues.
    pub values: Vec<Complex<f64>>,
    /// Indices into `values` of the internal mode.
    pub internal: [usize; 4],
}

impl Spectrum {
    pub fn internal_values(&self) -> [Complex<f64>; 4] {
        self.internal.map(|i| self.values[i])
    }

    /// The other eleven: tip loop (6), rate loop (3), yaw angle and yaw integral (0, 0).
    pub fn others(&self) -> Vec<Complex<f64>> {
        (0..self.values.len())
            .filter(|i| !self.internal.contains(i))
            .map(|i| self.values[i])
            .collect()
    }

    /// The largest real part of the internal mode, 1/s: `< 0` damped, `> 0` growing.
    pub fn internal_abscissa(&self) -> f64 {
        self.internal_values()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The internal mode's eigenvalue with the largest real part and `Im ≥ 0`.
    pub fn internal_leading(&self) -> Complex<f64> {
        let mut values = self.internal_values();
        values.sort_by(|x, y| y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im)));
        values[0]
    }

    /// The largest real part of all but the two neutral modes (the yaw angle and the yaw
    /// integral, exactly 0 at hover and along the saddle: `ẇ3^d = 0` feeds neither back), 1/s.
    /// The loop is locally asymptotically stable up to yaw when this is `< 0`.
    pub fn abscissa(&self) -> f64 {
        let mut real: Vec<f64> = self.values.iter().map(|z| z.re).collect();
        real.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
        real[2..].iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// `self`'s modes continued into `next` (the same loop changed a little): the internal mode
    /// keeps its indices.
    fn followed_by(&self, swing_damping: f64, next: &[Complex<f64>]) -> Self {
        Self {
            swing_damping,
            values: follow(&self.values, next),
            internal: self.internal,
        }
    }
}

/// The eigenvalues of the hover Jacobian of `closed_loop` (made to hold its path's centre) with
/// swing damping `c`. The internal mode is the branch that starts at the four eigenvalues nearest
/// `±i √(g/|d3|)` at `c = 0`, followed in steps of `c` of at most 0.05 1/s.
pub fn hover_spectrum(closed_loop: &ClosedLoop, c: f64) -> Spectrum {
    let base = closed_loop.holding();
    let spectrum_at = |c: f64| {
        let l = base.with_swing_damping(c);
        eigenvalues(&l.jacobian(0.0, &l.hover()))
    };
    let mut spectrum = internal_nearest(
        0.0,
        spectrum_at(0.0),
        base.pendulum_frequency(),
        base.plant.tool_offset.z > 0.0,
    );
    let steps = (c.abs() / 0.05).ceil() as usize;
    for n in 1..=steps {
        let c_n = c * n as f64 / steps as f64;
        spectrum = spectrum.followed_by(c_n, &spectrum_at(c_n));
    }
    spectrum
}

/// Labels the four values nearest `±i omega` (a hanging pendulum, `d3 < 0`) or `±omega` (an
/// inverted one, `d3 > 0`: Prop. 2) as the internal mode.
fn internal_nearest(
    swing_damping: f64,
    values: Vec<Complex<f64>>,
    omega: f64,
    inverted: bool,
) -> Spectrum {
    let mut order: Vec<usize> = (0..values.len()).collect();
    let targets = if inverted {
        [Complex::new(omega, 0.0), Complex::new(-omega, 0.0)]
    } else {
        [Complex::new(0.0, omega), Complex::new(0.0, -omega)]
    };
    let distance = |z: &Complex<f64>| (z - targets[0]).norm().min((z - targets[1]).norm());
    order.sort_by(|&i, &j| distance(&values[i]).total_cmp(&distance(&values[j])));
    Spectrum {
        swing_damping,
        values,
        internal: [order[0], order[1], order[2], order[3]],
    }
}

/// The hover spectrum of the *sampled* loop: the exponents `ln(μ)/h` of the one-step map of
/// [`ClosedLoop::sampled_step`] (the law held over each step `h`, as in the co-simulation),
/// labelled by continuation from the continuous loop's [`hover_spectrum`].
pub fn sampled_hover_spectrum(closed_loop: &ClosedLoop, c: f64, h: f64) -> Spectrum {
    let l = closed_loop.holding().with_swing_damping(c);
    let s = l.hover();
    let step = |state: &LoopState| {
        l.sampled_step(0.0, state, h)
            .0
            .expect("a small step from hover does not escape")
    };
    let base = step(&s);
    let mut map = LoopMatrix::zeros();
    for j in 0..DIM {
        let epsilon = 1e-6;
        let mut delta = Deviation::zeros();
        delta[j] = epsilon;
        let ahead = step(&s.displaced(&delta)).deviation_from(&base);
        let behind = step(&s.displaced(&(-delta))).deviation_from(&base);
        map.set_column(j, &((ahead - behind) / (2.0 * epsilon)));
    }
    let exponents: Vec<Complex<f64>> = eigenvalues(&map).iter().map(|mu| mu.ln() / h).collect();
    hover_spectrum(closed_loop, c).followed_by(c, &exponents)
}

/// The frozen-time spectrum along a moving solution: the eigenvalues of [`ClosedLoop::jacobian`]
/// at `(time, state)`, labelled by continuation from `hover` (the same loop's hover spectrum).
/// Frozen-time eigenvalues do not decide the stability of a time-varying loop; see
/// [`floquet_spectrum`].
pub fn frozen_spectrum(
    closed_loop: &ClosedLoop,
    time: f64,
    state: &LoopState,
    hover: &Spectrum,
) -> Spectrum {
    let values = eigenvalues(&closed_loop.jacobian(time, state));
    hover.followed_by(closed_loop.law.swing_damping, &values)
}

/// The Floquet exponents of a periodic orbit, labelled by continuation from `hover` (the same
/// loop's hover spectrum): each multiplier `μ` is matched in growth rate and, modulo `2π/T`, in
/// frequency, and its exponent `ln(μ)/T` is put on the branch nearest the hover eigenvalue.
pub fn floquet_spectrum(orbit: &PeriodicOrbit, hover: &Spectrum) -> Spectrum {
    let period = orbit.period;
    let branch = std::f64::consts::TAU / period;
    let on_branch_near = |target: &Complex<f64>, mu: &Complex<f64>| {
        let z = floquet_exponent(*mu, period);
        let turns = ((target.im - z.im) / branch).round();
        Complex::new(z.re, z.im + turns * branch)
    };
    let multipliers = orbit.multipliers();
    let candidates: Vec<Complex<f64>> = multipliers.clone();
    let matched = follow_by(&hover.values, &candidates, |target, mu| {
        (on_branch_near(target, mu) - target).norm()
    });
    let values = hover
        .values
        .iter()
        .zip(&matched)
        .map(|(target, mu)| on_branch_near(target, mu))
        .collect();
    Spectrum {
        swing_damping: hover.swing_damping,
        values,
        internal: hover.internal,
    }
}

/// The figures of merit of a sampled tracking run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingRun {
    /// The run's length, s.
    pub duration: f64,
    /// `Some(t)`: the plant escaped at `t` (its last good time).
    pub escape_time: Option<f64>,
    /// RMS of `|e| = |y − y_d|` over the late window, m.
    pub late_rms_error: f64,
    /// Largest `|e|` over the late window, m.
    pub late_max_error: f64,
    /// Residual swing amplitude over the late window, m/s: the largest `|ẋ − ẏ − p(t)|`, where
    /// `p` is the least-squares fit of `ẋ − ẏ` by the saddle's harmonics 0…5 (`kω`): what is left
    /// is the free swing, not the motion the path forces.
    pub late_swing: f64,
    /// Largest `|ẋ − ẏ|` over the late window, forced part included, m/s.
    pub late_max_relative_speed: f64,
    /// Smallest thrust `λ` commanded over the run, N.
    pub least_thrust: f64,
    /// Smallest thrust over the late window, N.
    pub late_least_thrust: f64,
    /// The run ended upside down (`R33 < 0`) or still commanded `λ < 0` in the late window: it
    /// is bounded only because the vehicle turned over (the tool is then above the centre of
    /// mass), which a real quadrotor cannot do.
    pub flipped: bool,
    /// Start of the late window, s.
    pub late_start: f64,
}

/// Harmonics of the saddle's frequency fitted out of `ẋ − ẏ` before its residual is measured.
pub const FORCED_HARMONICS: usize = 5;

/// Runs the sampled loop (the co-simulation, step `h`) from rest with the tool tip at the path's
/// centre, for `duration`, and measures the late window `[duration − late_window, duration]`.
pub fn run_tracking(
    closed_loop: &ClosedLoop,
    duration: f64,
    late_window: f64,
    h: f64,
) -> TrackingRun {
    let mut state = LoopState::at_rest(closed_loop.path.center, &closed_loop.plant.tool_offset);
    let steps = (duration / h).round() as usize;
    let late_start = duration - late_window;
    let d = closed_loop.plant.tool_offset;
    let mut late: Vec<(f64, Vector3<f64>)> = Vec::new();
    let (mut sum_sq, mut count, mut max_error) = (0.0, 0usize, 0.0f64);
    let mut least_thrust = f64::INFINITY;
    let mut late_least_thrust = f64::INFINITY;
    let mut escape_time = None;
    for n in 0..=steps {
        let time = n as f64 * h;
        let (next, out) = closed_loop.sampled_step(time, &state, h);
        least_thrust = least_thrust.min(out.thrust);
        if time >= late_start - 1e-9 {
            let error = out.tracking_error.norm();
            sum_sq += error * error;
            count += 1;
            max_error = max_error.max(error);
            late_least_thrust = late_least_thrust.min(out.thrust);
            let relative = state.plant.velocity - state.plant.tool_tip_velocity(&d);
            late.push((time, relative));
        }
        if n == steps {
            break;
        }
        match next {
            Ok(s) => state = s,
            Err(escaped) => {
                escape_time = Some(escaped.time);
                break;
            }
        }
    }
    let (late_swing, late_max_relative_speed) = if escape_time.is_none() {
        swing_amplitude(&late, closed_loop.path.omega)
    } else {
        (f64::NAN, f64::NAN)
    };
    TrackingRun {
        duration,
        escape_time,
        late_rms_error: if escape_time.is_none() {
            (sum_sq / count.max(1) as f64).sqrt()
        } else {
            f64::NAN
        },
        late_max_error: if escape_time.is_none() {
            max_error
        } else {
            f64::NAN
        },
        late_swing,
        late_max_relative_speed,
        least_thrust,
        late_least_thrust,
        flipped: escape_time.is_none()
            && (state.plant.rotation()[(2, 2)] < 0.0 || late_least_thrust < 0.0),
        late_start,
    }
}

/// `(residual, max)` of a sampled vector signal: the largest norm of what is left after a
/// least-squares fit by harmonics `0…FORCED_HARMONICS` of `omega` (component by component), and
/// the largest norm of the signal itself.
pub fn swing_amplitude(samples: &[(f64, Vector3<f64>)], omega: f64) -> (f64, f64) {
    let basis = |t: f64| {
        let mut row = Vec::with_capacity(2 * FORCED_HARMONICS + 1);
        row.push(1.0);
        for j in 1..=FORCED_HARMONICS {
            let (s, c) = (j as f64 * omega * t).sin_cos();
            row.push(c);
            row.push(s);
        }
        row
    };
    let n = 2 * FORCED_HARMONICS + 1;
    let design = DMatrix::from_fn(samples.len(), n, |i, j| basis(samples[i].0)[j]);
    let values = DMatrix::from_fn(samples.len(), 3, |i, j| samples[i].1[j]);
    let normal = design.transpose() * &design;
    let fitted = match normal.cholesky() {
        Some(ch) => &design * ch.solve(&(design.transpose() * &values)),
        None => DMatrix::zeros(samples.len(), 3),
    };
    let residual = values.clone() - fitted;
    let norm_of_rows = |m: &DMatrix<f64>| {
        (0..m.nrows())
            .map(|i| m.row(i).norm())
            .fold(0.0f64, f64::max)
    };
    (norm_of_rows(&residual), norm_of_rows(&values))
}

/// The relative velocity of the centre of mass to the tool tip, `ẋ − ẏ = −R S(w) d` (Sec. 3), at
/// a state: what swing damping feeds back.
pub fn swing_velocity(state: &PlantState, tool_offset: &Vector3<f64>) -> Vector3<f64> {
    -(state.rotation() * hat(&state.angular_velocity) * tool_offset)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{Rng, assert_close};

    #[test]
    fn plant_rate_matches_the_plant() {
        // One RK4 step with held inputs through plant_rate equals plant::rk4_step.
        let mut rng = Rng::new(7);
        let p = PlantParameters::default();
        for _ in 0..50 {
            let s = PlantState {
                position: rng.vector(1.0),
                velocity: rng.vector(1.0),
                attitude: rng.attitude(),
                angular_velocity: rng.vector(3.0),
            };
            let u = PlantInputs {
                thrust: rng.uniform(5.0, 15.0),
                torque: rng.vector(0.1),
                contact_force: rng.vector(2.0),
                contact_torque: rng.vector(0.05),
            };
            let h = 1e-3;
            let rate = |pt: &Point| {
                let (position, velocity, attitude, angular_velocity) =
                    plant_rate(&p, &pt.attitude, &pt.velocity, &pt.angular_velocity, &u);
                LoopRate {
                    position,
                    velocity,
                    attitude,
                    angular_velocity,
                    rate_integral: Vector3::zeros(),
                }
            };
            let start = Point::from_state(&LoopState {
                plant: s,
                rate_integral: Vector3::zeros(),
            });
            let k1 = rate(&start);
            let k2 = rate(&start.moved(&k1, h / 2.0));
            let k3 = rate(&start.moved(&k2, h / 2.0));
            let k4 = rate(&start.moved(&k3, h));
            let mean = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>| {
                (a + (b + c) * 2.0 + d) / 6.0
            };
            let mine = start.moved(
                &LoopRate {
                    position: mean(k1.position, k2.position, k3.position, k4.position),
                    velocity: mean(k1.velocity, k2.velocity, k3.velocity, k4.velocity),
                    attitude: (k1.attitude + (k2.attitude + k3.attitude) * 2.0 + k4.attitude) / 6.0,
                    angular_velocity: mean(
                        k1.angular_velocity,
                        k2.angular_velocity,
                        k3.angular_velocity,
                        k4.angular_velocity,
                    ),
                    rate_integral: Vector3::zeros(),
                },
                h,
            );
            let theirs = plant::rk4_step(&p, &s, &u, h);
            let mine = mine.state().plant;
            assert_close(&mine.position, &theirs.position, 1e-14);
            assert_close(&mine.velocity, &theirs.velocity, 1e-14);
            assert_close(&mine.angular_velocity, &theirs.angular_velocity, 1e-13);
            assert!((mine.attitude.coords - theirs.attitude.coords).norm() < 1e-14);
        }
    }

    #[test]
    fn chart_round_trips() {
        let mut rng = Rng::new(3);
        for _ in 0..20 {
            let base = LoopState {
                plant: PlantState {
                    position: rng.vector(1.0),
                    velocity: rng.vector(1.0),
                    attitude: rng.attitude(),
                    angular_velocity: rng.vector(2.0),
                },
                rate_integral: rng.vector(1.0),
            };
            let delta = Deviation::from_fn(|_, _| rng.uniform(-0.3, 0.3));
            let back = base.displaced(&delta).deviation_from(&base);
            assert!((back - delta).norm() < 1e-12, "{}", (back - delta).norm());
        }
    }

    #[test]
    fn hover_is_an_equilibrium_of_the_continuous_loop() {
        for c in [0.0, 2.0] {
            let l = ClosedLoop::tracking_scenario(4.0, 4.0, c, -0.2).holding();
            let start = l.hover();
            let end = l.flow(0.0, &start, 5.0).unwrap();
            assert!(end.deviation_from(&start).norm() < 1e-12);
        }
    }

    #[test]
    fn jacobian_matches_the_flow() {
        // exp(A t) δ ≈ φ_t(s ⊕ δ) ⊖ φ_t(s) for a small δ and a short t at hover.
        let l = ClosedLoop::tracking_scenario(4.0, 4.0, 1.0, -0.2).holding();
        let s = l.hover();
        let a = l.jacobian(0.0, &s);
        let delta = Deviation::from_fn(|i, _| 1e-6 * ((i % 5) as f64 - 2.0));
        let t = 0.05;
        let predicted = (a * t).exp() * delta;
        let simulated = l
            .flow(0.0, &s.displaced(&delta), t)
            .unwrap()
            .deviation_from(&l.flow(0.0, &s, t).unwrap());
        assert!(
            (predicted - simulated).norm() < 1e-3 * delta.norm(),
            "{} vs {}",
            predicted,
            simulated
        );
    }

    #[test]
    fn exact_hover_spectrum_is_the_quartic_of_the_derivation() {
        // Exact estimates, β = 0: the roll and pitch channels (tip error, tilt) give the roots of
        // the quartic (twice); the vertical tip loop those of m s² + b s + k (pitch swing drives
        // it through c m d1 θ̇2 but is not driven back); the rate loop −α (thrice); the yaw angle
        // and its integral 0 (twice).
        for (k, b, c) in [
            (4.0, 4.0, 0.0),
            (4.0, 4.0, 3.0),
            (16.0, 8.0, 2.0),
            (4.0, 4.0, -1.0),
        ] {
            let mut l = ClosedLoop::tracking_scenario(k, b, c, -0.2).exact_estimates();
            l.law.angular_damping = 0.0;
            let l = l.holding();
            let got = eigenvalues(&l.jacobian(0.0, &l.hover()));
            let quartic =
                polynomial_roots(&hover_characteristic_polynomial(1.0, k, b, c, -0.2, 9.81));
            let vertical = polynomial_roots(&[k, b, 1.0]);
            let mut expected: Vec<Complex<f64>> = quartic
                .iter()
                .chain(&quartic)
                .chain(&vertical)
                .copied()
                .collect();
            expected.extend([Complex::new(-10.0, 0.0); 3]);
            expected.extend([Complex::new(0.0, 0.0); 2]);
            // Match each expected root to a distinct computed eigenvalue.
            let matched = follow(&expected, &got);
            for (e, m) in expected.iter().zip(&matched) {
                // Double roots (and the yaw Jordan block) split by √ε-ish under the finite
                // differences.
                assert!((e - m).norm() < 1e-4, "k {k} c {c}: {e} vs {m}");
            }
        }
    }

    #[test]
    fn routh_hurwitz_bound_agrees_with_the_roots() {
        for (k, b) in [(4.0, 4.0), (16.0, 8.0), (30.0, 4.0)] {
            let bound = hover_swing_damping_bound(1.0, k, b, -0.2, 9.81);
            for c in [-0.5, 0.5 * bound, 0.99 * bound, 1.01 * bound, 2.0 * bound] {
                let roots =
                    polynomial_roots(&hover_characteristic_polynomial(1.0, k, b, c, -0.2, 9.81));
                let stable = roots.iter().all(|z| z.re < 0.0);
                assert_eq!(stable, c > 0.0 && c < bound, "k {k} b {b} c {c}: {roots:?}");
            }
        }
        // Past k/m = g/|d3| no positive c stabilises the ideal hover.
        assert!(hover_swing_damping_bound(1.0, 60.0, 8.0, -0.2, 9.81) < 0.0);
    }

    #[test]
    fn swing_velocity_is_x_dot_minus_y_dot() {
        let mut rng = Rng::new(5);
        let d = Vector3::new(0.3, 0.0, -0.2);
        let s = PlantState {
            position: rng.vector(1.0),
            velocity: rng.vector(1.0),
            attitude: rng.attitude(),
            angular_velocity: rng.vector(2.0),
        };
        assert_close(
            &swing_velocity(&s, &d),
            &(s.velocity - s.tool_tip_velocity(&d)),
            1e-15,
        );
    }

    #[test]
    fn swing_amplitude_ignores_the_forced_harmonics() {
        let forced = |t: f64| {
            Vector3::new(
                0.3 * t.cos() + 0.1,
                0.2 * (2.0 * t).sin(),
                0.05 * (3.0 * t).cos(),
            )
        };
        let samples: Vec<(f64, Vector3<f64>)> = (0..20_000)
            .map(|n| {
                let t = 40.0 + n as f64 * 1e-3;
                (
                    t,
                    forced(t) + Vector3::new(0.0, 0.02 * (7.0 * t).sin(), 0.0),
                )
            })
            .collect();
        let (residual, max) = swing_amplitude(&samples, 1.0);
        assert!((residual - 0.02).abs() < 2e-3, "{residual}");
        assert!(max > 0.3);
    }

    // --- Issue 7's figures, from the sampled loop (the co-simulation's arithmetic) -------------
    //
    // The tracking scenario: the saddle from rest with y(0) = (0, 0, −1), the paper's 3 % / 5 %
    // estimate errors, α = 10, β = 0.02, d3 = −0.2, h = 1 ms.

    const H: f64 = COMMUNICATION_STEP;

    #[test]
    fn stiff_gains_escape_with_the_paper_law_and_stay_bounded_with_swing_damping() {
        let paper_stiff = run_tracking(
            &ClosedLoop::tracking_scenario(16.0, 8.0, 0.0, -0.2),
            60.0,
            20.0,
            H,
        );
        let damped_stiff = run_tracking(
            &ClosedLoop::tracking_scenario(16.0, 8.0, 4.0, -0.2),
            60.0,
            20.0,
            H,
        );
        // The paper's law at its own gains over its own 20 s (over 60 s it is marginal: see the
        // next test), error over the last 10 s.
        let paper = run_tracking(
            &ClosedLoop::tracking_scenario(4.0, 4.0, 0.0, -0.2),
            20.0,
            10.0,
            H,
        );
        println!(
            "k = 16: paper's law {paper_stiff:?}\n        c = 4: {damped_stiff:?}\nk = 4, 20 s: {paper:?}"
        );
        // Seen: escape at 1.309 s; bounded with RMS |e| 0.0190 m (late window) against 0.0675 m.
        let escape = paper_stiff
            .escape_time
            .expect("the paper's law escapes at k = 16");
        assert!(escape < 3.0, "{escape}");
        assert_eq!(damped_stiff.escape_time, None);
        assert!(!damped_stiff.flipped && damped_stiff.late_least_thrust > 0.0);
        assert!(paper.escape_time.is_none());
        assert!(
            damped_stiff.late_rms_error < 0.025,
            "{}",
            damped_stiff.late_rms_error
        );
        assert!(damped_stiff.late_rms_error < paper.late_rms_error / 3.0);
        assert!(
            damped_stiff.late_swing < 1e-3,
            "{}",
            damped_stiff.late_swing
        );
    }

    #[test]
    fn at_the_paper_gains_swing_damping_shrinks_the_late_swing_more_than_tenfold() {
        // 40 s runs, last 20 s: the sampled paper's law escapes at ≈ 49.8 s of a 60 s run (its
        // swing grows; the engines' Jacobi exchange, one step later, keeps it bounded for 60 s).
        let paper = run_tracking(
            &ClosedLoop::tracking_scenario(4.0, 4.0, 0.0, -0.2),
            40.0,
            20.0,
            H,
        );
        let damped = run_tracking(
            &ClosedLoop::tracking_scenario(4.0, 4.0, 4.0, -0.2),
            40.0,
            20.0,
            H,
        );
        println!("k = 4, 40 s: paper {paper:?}\n             c = 4: {damped:?}");
        assert!(paper.escape_time.is_none() && damped.escape_time.is_none());
        // Seen: 0.77 m/s against 2.8e-4 m/s.
        assert!(paper.late_swing > 0.1, "{}", paper.late_swing);
        assert!(damped.late_swing * 10.0 < paper.late_swing);
        assert!(damped.late_swing < 1e-3, "{}", damped.late_swing);
        // The tip pays little: its error stays the static offset (m − m̂) g / k = 7.4 cm of the
        // mass estimate plus under 2 cm (seen: RMS 0.0754 m, largest 0.0899 m; the paper's law
        // has RMS 0.0646 m here, its large swing shifting the mean thrust).
        let offset = 0.03 * 9.81 / 4.0;
        assert!(
            damped.late_rms_error < offset + 0.005,
            "{}",
            damped.late_rms_error
        );
        assert!(
            damped.late_max_error < offset + 0.02,
            "{}",
            damped.late_max_error
        );
    }

    #[test]
    fn negative_swing_damping_destabilises() {
        let l = ClosedLoop::tracking_scenario(4.0, 4.0, -0.5, -0.2);
        assert!(hover_spectrum(&l, -0.5).internal_abscissa() > 0.1);
        let run = run_tracking(&l, 60.0, 20.0, H);
        // Seen: escape at 6.5 s.
        assert!(run.escape_time.expect("c < 0 pumps the swing") < 20.0);
    }

    /// The verdict of the linear analysis: the internal mode's growth rate along the saddle
    /// (Floquet) for d3 < 0, at hover for d3 > 0 (whose orbit is too unstable to shoot).
    fn linear_growth(k: f64, b: f64, c: f64, d3: f64) -> f64 {
        let l = ClosedLoop::tracking_scenario(k, b, c, d3);
        let hover = hover_spectrum(&l, c);
        if d3 > 0.0 {
            return hover.abscissa();
        }
        let orbit = l.saddle_orbit().expect("the saddle's orbit");
        floquet_spectrum(&orbit, &hover).abscissa()
    }

    #[test]
    fn linear_stability_agrees_with_the_simulations() {
        // (k, b, c, d3): stable where the 60 s run stays bounded with a decaying swing, unstable
        // where it escapes. Not on the list: points whose orbit is stable but whose start (0.54 m
        // from the path, at rest) is outside its basin, such as k = 16, c = 1 (escape at 1.5 s,
        // growth rate −0.03 1/s): a linearisation says nothing about so large a transient.
        let cases = [
            (4.0, 4.0, 4.0, -0.2),
            (16.0, 8.0, 4.0, -0.2),
            (8.0, 8f64.sqrt() * 2.0, 4.0, -0.1),
            (2.0, 2f64.sqrt() * 2.0, 2.0, -0.3),
            (16.0, 8.0, 0.0, -0.2),
            (4.0, 4.0, -0.5, -0.2),
            (4.0, 4.0, 4.0, 0.2),
            (16.0, 8.0, 4.0, 0.1),
        ];
        for (k, b, c, d3) in cases {
            let growth = linear_growth(k, b, c, d3);
            let run = run_tracking(&ClosedLoop::tracking_scenario(k, b, c, d3), 60.0, 20.0, H);
            println!("k {k} b {b:.3} c {c} d3 {d3}: growth {growth:+.4} 1/s, run {run:?}");
            if growth < 0.0 {
                assert_eq!(run.escape_time, None, "k {k} c {c} d3 {d3}");
                assert!(!run.flipped, "k {k} c {c} d3 {d3}");
                assert!(
                    run.late_swing < 1e-2,
                    "k {k} c {c} d3 {d3}: {}",
                    run.late_swing
                );
            } else {
                assert!(run.escape_time.is_some(), "k {k} c {c} d3 {d3}");
            }
        }
    }

    #[test]
    fn floquet_multipliers_predict_the_growth_of_a_small_perturbation() {
        // Along the saddle, a small swing about the periodic orbit grows or decays per period by
        // the internal multiplier's modulus e^{σT}.
        for (k, b, c) in [(16.0, 8.0, 0.0), (16.0, 8.0, 4.0)] {
            let l = ClosedLoop::tracking_scenario(k, b, c, -0.2);
            let orbit = l.saddle_orbit().unwrap();
            let sigma = floquet_spectrum(&orbit, &hover_spectrum(&l, c)).internal_abscissa();
            let mut delta = Deviation::zeros();
            delta[ATTITUDE] = 1e-5;
            // The swing's size: the roll and pitch rates' deviation from the orbit's at the same
            // phase (the neutral yaw modes leave them be).
            let mut phases = vec![orbit.start];
            for n in 0..64 {
                let t = n as f64 * orbit.period / 64.0;
                let next = l.flow(t, &phases[n], orbit.period / 64.0).unwrap();
                phases.push(next);
            }
            let swing = |s: &LoopState, phase: usize| {
                let d = s.plant.angular_velocity - phases[phase].plant.angular_velocity;
                d.x.hypot(d.y)
            };
            // The envelope: the largest swing over a period, sampled 64 times per period.
            let envelope = |state: &mut LoopState, period_index: usize| {
                let mut largest: f64 = 0.0;
                for n in 0..64 {
                    let t = (period_index as f64 + n as f64 / 64.0) * orbit.period;
                    *state = l.flow(t, state, orbit.period / 64.0).unwrap();
                    // The orbit's point at the same phase.
                    largest = largest.max(swing(state, n + 1));
                }
                largest
            };
            let periods = 7;
            let mut state = orbit.start.displaced(&delta);
            let first = envelope(&mut state, 0);
            for p in 1..periods - 1 {
                envelope(&mut state, p);
            }
            let last = envelope(&mut state, periods - 1);
            let measured = (last / first).ln() / ((periods - 1) as f64 * orbit.period);
            println!("k {k} c {c}: Floquet σ = {sigma:+.4} 1/s, measured {measured:+.4} 1/s");
            assert!((measured - sigma).abs() < 0.01, "{measured} vs {sigma}");
        }
    }
}
