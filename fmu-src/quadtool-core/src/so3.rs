//! Rotation helpers on SO(3).

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The skew-symmetric matrix `S(v)` of (3): `hat(v) * u == v × u`.
pub fn hat(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(
        0.0, -v.z, v.y, //
        v.z, 0.0, -v.x, //
        -v.y, v.x, 0.0,
    )
}

/// The inverse of [`hat`]. A matrix that is not exactly skew-symmetric is first projected on
/// its skew-symmetric part, so round-off in `m` does not bias the result.
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// ZYX Euler angles `(roll, pitch, yaw)` with `rotation = Rz(yaw) Ry(pitch) Rx(roll)`;
/// pitch in [-π/2, π/2], roll and yaw in (-π, π].
pub fn euler_zyx(rotation: &Matrix3<f64>) -> (f64, f64, f64) {
    (roll_zyx(rotation), pitch_zyx(rotation), yaw_zyx(rotation))
}

/// The roll angle of [`euler_zyx`] alone.
pub fn roll_zyx(r: &Matrix3<f64>) -> f64 {
    r[(2, 1)].atan2(r[(2, 2)])
}

/// The pitch angle of [`euler_zyx`] alone.
pub fn pitch_zyx(r: &Matrix3<f64>) -> f64 {
    // atan2 rather than asin(-R31): accurate near ±π/2 too.
    (-r[(2, 0)]).atan2(r[(0, 0)].hypot(r[(1, 0)]))
}

/// The yaw angle of [`euler_zyx`] alone.
pub fn yaw_zyx(r: &Matrix3<f64>) -> f64 {
    r[(1, 0)].atan2(r[(0, 0)])
}

/// The attitude `Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn attitude_from_euler_zyx(roll: f64, pitch: f64, yaw: f64) -> UnitQuaternion<f64> {
    // nalgebra applies roll first, then pitch, then yaw: the ZYX convention.
    UnitQuaternion::from_euler_angles(roll, pitch, yaw)
}

/// The rotation vector `φ a` of `desiredᵀ actual`, in the body frame: the attitude error that
/// reduces to `(θ − θ^d) a` when both are rotations about one axis `a` (|θ − θ^d| < π).
///
/// `½ vee(R_dᵀR − RᵀR_d)` is `sin φ · a`; rescaling it by `φ / sin φ` keeps its direction
/// and makes (19)'s attitude term `β (θ − θ_d)` exact rather than `β sin(θ − θ_d)`.
pub fn attitude_error(desired: &Matrix3<f64>, actual: &Matrix3<f64>) -> Vector3<f64> {
    let relative = desired.transpose() * actual;
    let sin_times_axis = 0.5 * vee(&(relative - relative.transpose()));
    let sin_angle = sin_times_axis.norm();
    if sin_angle == 0.0 {
        // No error, or a half turn, whose axis the skew part cannot tell.
        return Vector3::zeros();
    }
    let cos_angle = 0.5 * (relative.trace() - 1.0);
    sin_times_axis * (sin_angle.atan2(cos_angle) / sin_angle)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::test_support::{assert_close, random_cases};

    #[test]
    fn hat_is_the_cross_product_and_vee_inverts_it() {
        random_cases(1, 100, |_, rng| {
            let (v, u) = (rng.vector(3.0), rng.vector(3.0));
            assert_close(&(hat(&v) * u), &v.cross(&u), 1e-15);
            assert_eq!(vee(&hat(&v)), v);
            assert_eq!(hat(&v).transpose(), -hat(&v));
        });
    }

    #[test]
    fn euler_angles_are_zyx_and_round_trip() {
        random_cases(2, 100, |_, rng| {
            let roll = rng.uniform(-PI, PI);
            let pitch = rng.uniform(-1.5, 1.5);
            let yaw = rng.uniform(-PI, PI);
            let composed = (UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
                * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch)
                * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll))
            .to_rotation_matrix();
            let built = attitude_from_euler_zyx(roll, pitch, yaw).to_rotation_matrix();
            assert_close(built.matrix(), composed.matrix(), 1e-15);
            let (r, p, y) = euler_zyx(built.matrix());
            assert!(
                (r - roll).abs() < 1e-12 && (p - pitch).abs() < 1e-12 && (y - yaw).abs() < 1e-12
            );
        });
    }

    #[test]
    fn attitude_error_is_the_angle_difference_about_one_axis() {
        random_cases(3, 100, |_, rng| {
            let axis = nalgebra::Unit::new_normalize(rng.vector(1.0));
            let desired = rng.uniform(-1.5, 1.5);
            let actual = rng.uniform(-1.5, 1.5);
            let rotation = |angle| {
                *UnitQuaternion::from_axis_angle(&axis, angle)
                    .to_rotation_matrix()
                    .matrix()
            };
            let error = attitude_error(&rotation(desired), &rotation(actual));
            // atan2 keeps full relative precision, so only round-off of the products remains.
            assert_close(&error, &((actual - desired) * axis.into_inner()), 1e-14);
        });
        assert_eq!(
            attitude_error(&Matrix3::identity(), &Matrix3::identity()),
            Vector3::zeros()
        );
    }
}
