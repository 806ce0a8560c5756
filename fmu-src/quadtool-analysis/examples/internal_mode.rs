//! Prints the eigenvalues of the tracking loop's internal (pendulum) mode with and without swing
//! damping (issue 7; docs/swing-damping.md):
//!
//! 1. at hover (`y_d` constant), the continuous loop linearised: the paper's 3 % / 5 % estimate
//!    errors, exact estimates, the ideal quartic (exact, `β = 0`) and the 1 ms sampled loop;
//! 2. along the saddle of Fig. 5: the Floquet exponents of the continuous loop's periodic orbit,
//!    and the range of the frozen-time eigenvalues over the orbit;
//! 3. the trade-off of 60 s sampled runs of the tracking scenario (as the co-simulation runs the
//!    FMUs): escape time, tracking RMS error and residual swing over the last 20 s.
//!
//! `cargo run --release -p quadtool-analysis --example internal_mode [-- --quick]`

use nalgebra::Complex;
use quadtool_analysis::{
    ContinuousLoop, Spectrum, floquet_spectrum, frozen_spectrum, hover_characteristic_polynomial,
    hover_spectrum, hover_swing_damping_bound, polynomial_roots, run_tracking,
    sampled_hover_spectrum,
};
use quadtool_core::closed_loop::{COMMUNICATION_STEP, TrackingLoop};

const D3: f64 = -0.2;

fn z(value: Complex<f64>) -> String {
    format!("{:+8.4} {:+8.4}i", value.re, value.im)
}

/// The internal mode's eigenvalue with `Im ≥ 0` and the largest real part, and the other one of
/// the two pairs (roll and pitch swing).
fn pair(spectrum: &Spectrum) -> (Complex<f64>, Complex<f64>) {
    let mut upper: Vec<Complex<f64>> = spectrum
        .internal_values()
        .into_iter()
        .filter(|v| v.im >= 0.0)
        .collect();
    upper.sort_by(|a, b| b.re.total_cmp(&a.re));
    let first = upper[0];
    (first, *upper.get(1).unwrap_or(&first))
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let gains: [(f64, f64); 2] = [(4.0, 4.0), (16.0, 8.0)];
    let dampings: &[f64] = if quick {
        &[-0.5, 0.0, 2.0, 4.0]
    } else {
        &[-1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0]
    };
    let reference = TrackingLoop::tracking_scenario(4.0, 4.0, 0.0, D3);
    println!(
        "Tracking loop of Sec. 4.1 with swing damping u += c m (x_dot - y_dot); d = (0.3, 0, {D3}) m, \
         sqrt(g/|d3|) = {:.4} rad/s, saddle period {:.4} s.",
        reference.pendulum_frequency(),
        reference.period()
    );
    println!(
        "Estimates: the paper's (m^ = 1.03 m, J^ = 1.03 J, force sensor 1.05) unless marked exact; \
         alpha = 10 1/s, beta = 0.02 N m s.\n"
    );

    println!(
        "1. Hover (y_d constant): internal mode, roll and pitch swing (one of each conjugate pair)"
    );
    println!(
        "{:>4} {:>5} {:>5} | {:^20} {:^20} | {:^20} | {:^20} | {:^20}",
        "k",
        "b",
        "c",
        "continuous",
        "(2nd pair)",
        "exact estimates",
        "ideal quartic",
        "sampled, h = 1 ms"
    );
    for (k, b) in gains {
        for &c in dampings {
            let l = TrackingLoop::tracking_scenario(k, b, c, D3);
            let continuous = hover_spectrum(&l, c);
            let exact = hover_spectrum(&l.exact_estimates(), c);
            let sampled = sampled_hover_spectrum(&l, c, COMMUNICATION_STEP);
            let quartic =
                polynomial_roots(&hover_characteristic_polynomial(1.0, k, b, c, D3, 9.81));
            // The quartic's internal root: the branch that starts at i sqrt(g/|d3|) for c = 0.
            let omega = l.pendulum_frequency();
            let ideal = *quartic
                .iter()
                .filter(|r| r.im >= 0.0)
                .min_by(|a, b| {
                    (*a - Complex::new(0.0, omega))
                        .norm()
                        .total_cmp(&(*b - Complex::new(0.0, omega)).norm())
                })
                .expect("a quartic has roots");
            let (first, second) = pair(&continuous);
            println!(
                "{k:>4} {b:>5} {c:>5} | {} {} | {} | {} | {}",
                z(first),
                z(second),
                z(pair(&exact).0),
                z(ideal),
                z(pair(&sampled).0)
            );
        }
        println!(
            "     ideal hover (exact, beta = 0) is stable for 0 < c < {:.2} 1/s (Routh-Hurwitz); c < 0 never",
            hover_swing_damping_bound(1.0, k, b, D3, 9.81)
        );
    }

    println!(
        "\n2. Saddle (Fig. 5): Floquet exponents of the continuous loop's periodic orbit, internal mode"
    );
    println!(
        "{:>4} {:>5} {:>5} | {:^20} | {:>6} | {:>12} | frozen-time internal Re over the orbit",
        "k", "b", "c", "Floquet exponent", "|mu|", "all but yaw"
    );
    for (k, b) in gains {
        for &c in dampings {
            let l = TrackingLoop::tracking_scenario(k, b, c, D3);
            let hover = hover_spectrum(&l, c);
            match l.saddle_orbit() {
                Ok(orbit) => {
                    let floquet = floquet_spectrum(&orbit, &hover);
                    let leading = floquet.internal_leading();
                    // Frozen-time linearisations at 16 points of the orbit.
                    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
                    let mut state = orbit.start;
                    let samples = 16;
                    for n in 0..samples {
                        let t = orbit.period * n as f64 / samples as f64;
                        let frozen = frozen_spectrum(&l, t, &state, &hover);
                        low = low.min(frozen.internal_abscissa());
                        high = high.max(frozen.internal_abscissa());
                        state = l
                            .flow(t, &state, orbit.period / samples as f64)
                            .expect("the orbit was integrated once already");
                    }
                    println!(
                        "{k:>4} {b:>5} {c:>5} | {} | {:>6.4} | {:>+12.4} | [{low:+.4}, {high:+.4}]",
                        z(leading),
                        (leading.re * orbit.period).exp(),
                        floquet.abscissa()
                    );
                }
                Err(error) => println!("{k:>4} {b:>5} {c:>5} | no periodic orbit found: {error:?}"),
            }
        }
    }

    println!(
        "\n3. Tracking scenario, 60 s sampled runs (h = 1 ms, from rest at y = (0, 0, -1)); last 20 s:"
    );
    println!(
        "{:>4} {:>5} {:>5} | {:>9} | {:>11} | {:>11} | {:>12} | {:>10}",
        "k", "b", "c", "escape s", "RMS |e| m", "max |e| m", "swing m/s", "least λ N"
    );
    for (k, b) in gains {
        for &c in dampings {
            let run = run_tracking(
                &TrackingLoop::tracking_scenario(k, b, c, D3),
                60.0,
                20.0,
                COMMUNICATION_STEP,
            );
            let escape = run
                .escape_time
                .map_or("-".to_string(), |t| format!("{t:.3}"));
            println!(
                "{k:>4} {b:>5} {c:>5} | {escape:>9} | {:>11.5} | {:>11.5} | {:>12.6} | {:>10.3}",
                run.late_rms_error, run.late_max_error, run.late_swing, run.least_thrust
            );
        }
    }
    // The paper's law over the paper's 20 s (it escapes before 60 s even at k = 4).
    let paper = run_tracking(
        &TrackingLoop::tracking_scenario(4.0, 4.0, 0.0, D3),
        20.0,
        10.0,
        COMMUNICATION_STEP,
    );
    println!(
        "paper's law, k = b = 4, 20 s run, last 10 s: RMS |e| = {:.5} m, max |e| = {:.5} m, swing = {:.4} m/s",
        paper.late_rms_error, paper.late_max_error, paper.late_swing
    );
}
