//! The ideal hover (exact model, `β = 0`) of docs/swing-damping.md: the characteristic quartic of
//! one tilt channel, its Routh-Hurwitz bound on the swing damping, and polynomial roots.

use nalgebra::{Complex, DMatrix};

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
