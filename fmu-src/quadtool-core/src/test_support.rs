//! Deterministic random inputs and comparisons for the unit tests.

use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3};

use crate::plant::{PlantInputs, PlantParameters, PlantState};
use crate::so3;
use crate::vehicle::VehicleModel;

/// The default plant with an asymmetric `J`, products of inertia included, so that every
/// term of `w × J w` and `J⁻¹` is non-zero.
pub fn asymmetric_plant() -> PlantParameters {
    PlantParameters {
        vehicle: VehicleModel {
            inertia: Matrix3::new(
                0.02, 0.001, -0.002, 0.001, 0.03, 0.0015, -0.002, 0.0015, 0.05,
            ),
            ..VehicleModel::default()
        },
        ..PlantParameters::default()
    }
}

/// A tumbling start and inputs under which every term of (1), (2), (4) is non-zero: thrust
/// off gravity, torque, contact force and torque (the plant's tests and benches).
pub fn driven_motion() -> (PlantState, PlantInputs) {
    let state = PlantState {
        position: Vector3::new(0.1, -0.2, -1.0),
        velocity: Vector3::new(0.3, 0.1, -0.2),
        attitude: so3::attitude_from_euler_zyx(0.2, -0.1, 0.5),
        angular_velocity: Vector3::new(1.0, -0.5, 0.8),
    };
    let inputs = PlantInputs {
        thrust: 12.0,
        torque: Vector3::new(0.05, -0.03, 0.02),
        contact_force: Vector3::new(1.0, -2.0, 0.5),
        contact_torque: Vector3::new(0.02, 0.01, -0.03),
        body_force: Vector3::zeros(),
    };
    (state, inputs)
}

/// splitmix64: tiny, fast, and the same sequence on every machine.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [low, high).
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        // The top 53 bits fill an f64 mantissa exactly.
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        low + (high - low) * unit
    }

    /// Each component uniform in [-scale, scale).
    pub fn vector(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(-scale, scale),
            self.uniform(-scale, scale),
            self.uniform(-scale, scale),
        )
    }

    pub fn attitude(&mut self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_scaled_axis(self.vector(std::f64::consts::PI))
    }

    /// Position and velocity each within 1 (m, m/s), any attitude, `w` within `angular_rate`.
    pub fn plant_state(&mut self, angular_rate: f64) -> PlantState {
        PlantState {
            position: self.vector(1.0),
            velocity: self.vector(1.0),
            attitude: self.attitude(),
            angular_velocity: self.vector(angular_rate),
        }
    }
}

/// Runs `check` on `cases` random cases, each given its number and the one generator seeded
/// with `seed`.
pub fn random_cases(seed: u64, cases: usize, mut check: impl FnMut(usize, &mut Rng)) {
    let mut rng = Rng::new(seed);
    for case in 0..cases {
        check(case, &mut rng);
    }
}

/// `‖actual − expected‖ ≤ tolerance · max(1, ‖expected‖)`: relative for large values,
/// absolute near zero.
#[track_caller]
pub fn assert_close<const R: usize, const C: usize>(
    actual: &SMatrix<f64, R, C>,
    expected: &SMatrix<f64, R, C>,
    tolerance: f64,
) {
    let error = (actual - expected).norm();
    let scale = expected.norm().max(1.0);
    assert!(
        error <= tolerance * scale,
        "|actual - expected| = {error:e} > {tolerance:e} * {scale}\nactual   = {actual}\nexpected = {expected}"
    );
}

/// A change that spoils a valid parameter set, and the parameter that validation must blame.
pub type Spoiled<P> = (&'static str, fn(&mut P));
