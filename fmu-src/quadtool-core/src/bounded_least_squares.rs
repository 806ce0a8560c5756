//! Bounded, regularised linear least squares by a primal active-set method (Björck 1996,
//! Sec. 5.2; as Härkegård 2002 uses it for control allocation):
//!
//! ```text
//!   minimise  ‖A x − b‖² + ε ‖x − x₀‖²   over  lo ≤ x ≤ hi
//! ```
//!
//! With `ε > 0` the problem is strictly convex, so its minimiser is unique. The method keeps
//! a working set of variables held at a bound and a feasible iterate `x`:
//! 1. Solve the problem with the working set held and the other (free) variables
//!    unbounded: `y` (a QR least-squares solve, backward stable for any `ε`).
//! 2. If `y` is inside the bounds, move to it. The gradient `g = Aᵀ(A x − b) + ε (x − x₀)`
//!    gives each held variable's multiplier (`g_i` at a lower bound, `−g_i` at an upper
//!    one). If none is negative (below a round-off tolerance) `x` is the minimiser; else the
//!    most negative is freed (lowest index on a tie).
//! 3. Else move from `x` towards `y` as far as the bounds allow and hold the first variable
//!    that reaches one (lowest index on a tie).
//!
//! Each step strictly lowers the cost or grows the working set, so no working set recurs and
//! the method ends after finitely many steps (in practice at most about twice the number of
//! variables); [`MAX_ITERATIONS`] bounds it against round-off. Every choice is a fixed rule
//! on the data: the result is a deterministic function of `(A, b, ε, x₀, lo, hi)`.

use nalgebra::{DMatrix, DVector};

/// The most steps of the method; a problem of `n ≤ 8` variables ends in far fewer.
pub const MAX_ITERATIONS: usize = 100;

/// Where a variable of the solution sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    Free,
    Lower,
    Upper,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    pub x: DVector<f64>,
    /// The working set at the end: which variables are held at a bound.
    pub bounds: Vec<Bound>,
    /// Steps taken (1 when the start's working set is already optimal).
    pub iterations: usize,
    /// False only if [`MAX_ITERATIONS`] were used up (round-off); `x` is then feasible but
    /// perhaps not the minimiser.
    pub converged: bool,
}

/// The minimiser of `‖A x − b‖² + ε ‖x − x₀‖²` over `lo ≤ x ≤ hi` (`lo ≤ hi`, `ε > 0`).
pub fn solve(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    epsilon: f64,
    x0: &DVector<f64>,
    lo: &DVector<f64>,
    hi: &DVector<f64>,
) -> Solution {
    let n = a.ncols();
    // Start at x₀ clamped into the bounds, each clamped variable held.
    let mut x = DVector::from_fn(n, |i, _| x0[i].clamp(lo[i], hi[i]));
    let mut bounds: Vec<Bound> = (0..n)
        .map(|i| {
            if x0[i] < lo[i] {
                Bound::Lower
            } else if x0[i] > hi[i] {
                Bound::Upper
            } else {
                Bound::Free
            }
        })
        .collect();
    // The round-off bound of each gradient element, |A|ᵀ (|A| |x| + |b|) ε_mach (with x at
    // its largest, the bounds), times a margin: a multiplier above −tolerance_i is taken as 0.
    let reach = DVector::from_fn(n, |i, _| lo[i].abs().max(hi[i].abs()).max(x0[i].abs()));
    let a_abs = a.abs();
    let tolerance = (a_abs.transpose() * (&a_abs * &reach + b.abs())
        + reach.map(|r| 2.0 * epsilon * r))
        * (64.0 * f64::EPSILON);
    for iteration in 1..=MAX_ITERATIONS {
        let y = free_optimum(a, b, epsilon, x0, &x, &bounds);
        // The first free variable that the move from x to y takes out of its bounds.
        let mut blocking: Option<(f64, usize, Bound)> = None;
        for i in (0..n).filter(|&i| bounds[i] == Bound::Free) {
            let (limit, side) = if y[i] < lo[i] {
                (lo[i], Bound::Lower)
            } else if y[i] > hi[i] {
                (hi[i], Bound::Upper)
            } else {
                continue;
            };
            let step = ((limit - x[i]) / (y[i] - x[i])).clamp(0.0, 1.0);
            if blocking.is_none_or(|(best, _, _)| step < best) {
                blocking = Some((step, i, side));
            }
        }
        if let Some((step, j, side)) = blocking {
            for i in (0..n).filter(|&i| bounds[i] == Bound::Free) {
                x[i] += step * (y[i] - x[i]);
                x[i] = x[i].clamp(lo[i], hi[i]);
            }
            x[j] = if side == Bound::Lower { lo[j] } else { hi[j] };
            bounds[j] = side;
            continue;
        }
        for i in (0..n).filter(|&i| bounds[i] == Bound::Free) {
            x[i] = y[i];
        }
        let gradient = a.transpose() * (a * &x - b) + (&x - x0) * epsilon;
        let mut freed: Option<(f64, usize)> = None;
        for i in 0..n {
            let multiplier = match bounds[i] {
                Bound::Free => continue,
                Bound::Lower => gradient[i],
                Bound::Upper => -gradient[i],
            };
            if multiplier < -tolerance[i] && freed.is_none_or(|(best, _)| multiplier < best) {
                freed = Some((multiplier, i));
            }
        }
        match freed {
            Some((_, i)) => bounds[i] = Bound::Free,
            None => {
                return Solution {
                    x,
                    bounds,
                    iterations: iteration,
                    converged: true,
                };
            }
        }
    }
    Solution {
        x,
        bounds,
        iterations: MAX_ITERATIONS,
        converged: false,
    }
}

/// `x` with its free variables replaced by the minimiser over them alone, the held ones
/// fixed: with `F` the free columns, `d = b − A x_held − A_F x₀_F`, the free part is
/// `x₀_F + z`, `z` the least-squares solution of `[A_F; √ε I] z = [d; 0]` (QR, no normal
/// equations).
fn free_optimum(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    epsilon: f64,
    x0: &DVector<f64>,
    x: &DVector<f64>,
    bounds: &[Bound],
) -> DVector<f64> {
    let free: Vec<usize> = (0..a.ncols())
        .filter(|&i| bounds[i] == Bound::Free)
        .collect();
    let mut y = x.clone();
    if free.is_empty() {
        return y;
    }
    let a_free = a.select_columns(&free);
    let mut start = x.clone();
    for &i in &free {
        start[i] = x0[i];
    }
    let d = b - a * &start;
    // The step z minimises ‖A_F z − d‖² + ε ‖z‖²: the least-squares problem of the stacked
    // [A_F; √ε I] z = [d; 0], full column rank, solved by a Householder QR (backward stable:
    // the residual of every channel is exact to round-off, whatever the conditioning).
    let (m, k) = (a_free.nrows(), a_free.ncols());
    let root = epsilon.sqrt();
    let stacked = DMatrix::from_fn(m + k, k, |row, column| {
        if row < m {
            a_free[(row, column)]
        } else if row - m == column {
            root
        } else {
            0.0
        }
    });
    let mut rhs = DVector::from_fn(m + k, |row, _| if row < m { d[row] } else { 0.0 });
    let qr = stacked.qr();
    qr.q_tr_mul(&mut rhs);
    let r = qr.r();
    let step = r
        .solve_upper_triangular(&rhs.rows(0, k).into_owned())
        .unwrap_or_else(|| DVector::zeros(k));
    for (k, &i) in free.iter().enumerate() {
        y[i] = x0[i] + step[k];
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    fn cost(
        a: &DMatrix<f64>,
        b: &DVector<f64>,
        e: f64,
        x0: &DVector<f64>,
        x: &DVector<f64>,
    ) -> f64 {
        (a * x - b).norm_squared() + e * (x - x0).norm_squared()
    }

    /// The minimiser by brute force: for every assignment of each variable to free, lower or
    /// upper, the free optimum; the best feasible one (3^n cases, n ≤ 5).
    fn brute_force(
        a: &DMatrix<f64>,
        b: &DVector<f64>,
        e: f64,
        x0: &DVector<f64>,
        lo: &DVector<f64>,
        hi: &DVector<f64>,
    ) -> DVector<f64> {
        let n = a.ncols();
        let mut best: Option<(f64, DVector<f64>)> = None;
        for code in 0..3usize.pow(n as u32) {
            let mut x = x0.clone();
            let bounds: Vec<Bound> = (0..n)
                .map(|i| match (code / 3usize.pow(i as u32)) % 3 {
                    0 => Bound::Free,
                    1 => {
                        x[i] = lo[i];
                        Bound::Lower
                    }
                    _ => {
                        x[i] = hi[i];
                        Bound::Upper
                    }
                })
                .collect();
            let y = free_optimum(a, b, e, x0, &x, &bounds);
            if (0..n).all(|i| y[i] >= lo[i] - 1e-12 && y[i] <= hi[i] + 1e-12) {
                let c = cost(a, b, e, x0, &y);
                if best.as_ref().is_none_or(|(bc, _)| c < *bc) {
                    best = Some((c, y));
                }
            }
        }
        best.expect("x₀ clamped is feasible").1
    }

    #[test]
    fn matches_brute_force_over_every_working_set() {
        let mut rng = Rng::new(20);
        let mut worst: f64 = 0.0;
        let mut most_iterations = 0;
        for _ in 0..300 {
            let (m, n) = (
                3 + (rng.uniform(0.0, 4.0) as usize),
                2 + (rng.uniform(0.0, 4.0) as usize),
            );
            let a = DMatrix::from_fn(m, n, |_, _| rng.uniform(-1.0, 1.0));
            let b = DVector::from_fn(m, |_, _| rng.uniform(-3.0, 3.0));
            let x0 = DVector::from_fn(n, |_, _| rng.uniform(-0.5, 0.5));
            let lo = DVector::from_element(n, -1.0);
            let hi = DVector::from_element(n, 1.0);
            let e = 1e-3;
            let solution = solve(&a, &b, e, &x0, &lo, &hi);
            assert!(solution.converged);
            most_iterations = most_iterations.max(solution.iterations);
            let expected = brute_force(&a, &b, e, &x0, &lo, &hi);
            let error = (&solution.x - &expected).amax();
            assert!(error <= 1e-10, "{error:e}: {solution:?} vs {expected}");
            worst = worst.max(error);
            assert_eq!(solution, solve(&a, &b, e, &x0, &lo, &hi));
        }
        println!("active set vs brute force: worst {worst:e}, at most {most_iterations} steps");
    }

    #[test]
    fn inside_the_bounds_it_is_the_unconstrained_solution() {
        let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 0.0, 1.0]);
        let b = DVector::from_vec(vec![1.0, 0.25]);
        let x0 = DVector::zeros(2);
        let solution = solve(
            &a,
            &b,
            0.0,
            &x0,
            &DVector::from_element(2, -10.0),
            &DVector::from_element(2, 10.0),
        );
        assert_eq!(solution.iterations, 1);
        assert!((&a * &solution.x - &b).amax() <= 1e-15);
    }
}
