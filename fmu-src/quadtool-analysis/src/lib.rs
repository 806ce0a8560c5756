//! Beyond the paper (issue 7): the stability of the tool-tip tracking loop of Sec. 4.1 and of
//! its internal (pendulum) mode, with and without swing damping, and the figures of merit of a
//! tracking run.
//!
//! Research code, in no FMU. The closed loop is the model core's [`TrackingLoop`]: the plant (1),
//! (2) driven by the tracking law (14), (8), (15) with the reference `y_d(t)` of a
//! `TrajectoryParameters`. Its state is the plant's `x, ẋ, R, w` and the law's `∫ ẇ^d dt` of
//! (15): 15 dimensions, `R` counting 3. Two versions of it:
//!
//! - the *continuous* loop ([`ContinuousLoop::flow`]): the law is re-evaluated at every RK4
//!   stage of the core's plant dynamics, as if there were no sampling. It is the one linearised
//!   here, at hover ([`ContinuousLoop::hover`], [`ContinuousLoop::jacobian`]) and over one period
//!   of the saddle ([`ContinuousLoop::periodic_orbit`], [`ContinuousLoop::monodromy`], Floquet
//!   multipliers);
//! - the *sampled* loop (the core's [`SampledLoop::step`], [`run_tracking`]): the law's outputs
//!   are held over each communication step, exactly as a co-simulation master runs the FMUs.
//!
//! Deviations from a state live in the [`Chart`] `(δx, δẋ, δφ, δw, δz)` with
//! `R = R₀ exp(S(δφ))` (`δφ` in {B}) and `z = ∫ẇ^d dt`.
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

mod chart;
mod continuous;
mod ideal_hover;
mod spectrum;
mod tracking_run;

pub use chart::{
    ANGULAR_VELOCITY, ATTITUDE, Chart, DIM, Deviation, LoopMatrix, POSITION, RATE_INTEGRAL,
    VELOCITY, deviation,
};
pub use continuous::{CONTINUOUS_STEP, ContinuousLoop, OrbitError, PeriodicOrbit};
pub use ideal_hover::{
    hover_characteristic_polynomial, hover_swing_damping_bound, polynomial_roots,
};
pub use spectrum::{
    Spectrum, eigenvalues, floquet_exponent, floquet_spectrum, follow, follow_by, frozen_spectrum,
    hover_spectrum, sampled_hover_spectrum,
};
pub use tracking_run::{
    FORCED_HARMONICS, TrackingRun, run_tracking, swing_amplitude, swing_velocity,
};

#[cfg(doc)]
use quadtool_core::closed_loop::{SampledLoop, TrackingLoop};

mod rotation_run;
pub use rotation_run::{
    ROTATION_SCENARIOS, RotationFigures, TRANSIENT, run_rotation, scenario_law,
};
