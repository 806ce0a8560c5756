//! The chart of the tracking loop's state: deviations `(δx, δẋ, δφ, δw, δz)` with
//! `R = R₀ exp(S(δφ))` (`δφ` in {B}) and `z = ∫ẇ^d dt`.

use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3};
use quadtool_core::closed_loop::TrackingState;
use quadtool_core::plant::PlantState;

/// Dimension of the closed loop's state: `x, ẋ, R, w` of the plant (R counts 3) and `∫ẇ^d dt`.
pub const DIM: usize = 15;

/// A matrix on the closed loop's chart: a Jacobian or a monodromy matrix.
pub type LoopMatrix = SMatrix<f64, DIM, DIM>;

/// A deviation `(δx, δẋ, δφ, δw, δz)` in the chart.
pub type Deviation = SVector<f64, DIM>;

/// Offsets of the blocks of a [`Deviation`].
pub const POSITION: usize = 0;
pub const VELOCITY: usize = 3;
pub const ATTITUDE: usize = 6;
pub const ANGULAR_VELOCITY: usize = 9;
pub const RATE_INTEGRAL: usize = 12;

/// The deviation with blocks `[δx, δẋ, δφ, δw, δz]`.
pub fn deviation(blocks: [Vector3<f64>; 5]) -> Deviation {
    let offsets = [
        POSITION,
        VELOCITY,
        ATTITUDE,
        ANGULAR_VELOCITY,
        RATE_INTEGRAL,
    ];
    let mut delta = Deviation::zeros();
    for (offset, v) in offsets.into_iter().zip(blocks) {
        delta.fixed_rows_mut::<3>(offset).copy_from(&v);
    }
    delta
}

/// Moving a [`TrackingState`] in the chart.
pub trait Chart {
    /// `self ⊕ δ`: the state displaced by `δ` in the chart.
    fn displaced(&self, delta: &Deviation) -> Self;
    /// `self ⊖ base`: the deviation `δ` with `base ⊕ δ = self`.
    fn deviation_from(&self, base: &Self) -> Deviation;
}

impl Chart for TrackingState {
    fn displaced(&self, delta: &Deviation) -> Self {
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

    fn deviation_from(&self, base: &Self) -> Deviation {
        let relative = base.plant.attitude.inverse() * self.plant.attitude;
        deviation([
            self.plant.position - base.plant.position,
            self.plant.velocity - base.plant.velocity,
            relative.scaled_axis(),
            self.plant.angular_velocity - base.plant.angular_velocity,
            self.rate_integral - base.rate_integral,
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadtool_core::test_support::random_cases;

    #[test]
    fn chart_round_trips() {
        random_cases(3, 20, |_, rng| {
            let base = TrackingState {
                plant: rng.plant_state(2.0),
                rate_integral: rng.vector(1.0),
            };
            let delta = Deviation::from_fn(|_, _| rng.uniform(-0.3, 0.3));
            let back = base.displaced(&delta).deviation_from(&base);
            assert!((back - delta).norm() < 1e-12, "{}", (back - delta).norm());
        });
    }
}
