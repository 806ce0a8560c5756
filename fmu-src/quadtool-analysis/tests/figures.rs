//! Issue 7's figures, and the linear analysis against the sampled loop (the co-simulation's
//! arithmetic).

use nalgebra::Complex;
use quadtool_analysis::{
    ATTITUDE, Chart, ContinuousLoop, Deviation, TrackingRun, eigenvalues, floquet_spectrum, follow,
    hover_characteristic_polynomial, hover_spectrum, polynomial_roots, run_tracking,
};
use quadtool_core::closed_loop::{COMMUNICATION_STEP, TrackingLoop, TrackingState};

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
        let mut l = TrackingLoop::tracking_scenario(k, b, c, -0.2).exact_estimates();
        l.law.angular_damping = 0.0;
        let l = l.holding();
        let got = eigenvalues(&l.jacobian(0.0, &l.hover()));
        let quartic = polynomial_roots(&hover_characteristic_polynomial(1.0, k, b, c, -0.2, 9.81));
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

// --- From the sampled loop (the co-simulation's arithmetic) ----------------------------------
//
// The tracking scenario: the saddle from rest with y(0) = (0, 0, −1), the paper's 3 % / 5 %
// estimate errors, α = 10, β = 0.02, d3 = −0.2, h = 1 ms.

const H: f64 = COMMUNICATION_STEP;

/// The tracking scenario at gains `k`, `b`, swing damping `c` and d3 = −0.2, run for
/// `duration` s, the error taken over the last `late_window` s.
fn tracking(k: f64, b: f64, c: f64, duration: f64, late_window: f64) -> TrackingRun {
    run_tracking(
        &TrackingLoop::tracking_scenario(k, b, c, -0.2),
        duration,
        late_window,
        H,
    )
}

#[test]
fn stiff_gains_escape_with_the_paper_law_and_stay_bounded_with_swing_damping() {
    let paper_stiff = tracking(16.0, 8.0, 0.0, 60.0, 20.0);
    let damped_stiff = tracking(16.0, 8.0, 4.0, 60.0, 20.0);
    // The paper's law at its own gains over its own 20 s (over 60 s it is marginal: see the
    // next test), error over the last 10 s.
    let paper = tracking(4.0, 4.0, 0.0, 20.0, 10.0);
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
    let paper = tracking(4.0, 4.0, 0.0, 40.0, 20.0);
    let damped = tracking(4.0, 4.0, 4.0, 40.0, 20.0);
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
    let l = TrackingLoop::tracking_scenario(4.0, 4.0, -0.5, -0.2);
    assert!(hover_spectrum(&l, -0.5).internal_abscissa() > 0.1);
    let run = run_tracking(&l, 60.0, 20.0, H);
    // Seen: escape at 6.5 s.
    assert!(run.escape_time.expect("c < 0 pumps the swing") < 20.0);
}

/// The verdict of the linear analysis: the internal mode's growth rate along the saddle
/// (Floquet) for d3 < 0, at hover for d3 > 0 (whose orbit is too unstable to shoot).
fn linear_growth(k: f64, b: f64, c: f64, d3: f64) -> f64 {
    let l = TrackingLoop::tracking_scenario(k, b, c, d3);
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
        let run = run_tracking(&TrackingLoop::tracking_scenario(k, b, c, d3), 60.0, 20.0, H);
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
        let l = TrackingLoop::tracking_scenario(k, b, c, -0.2);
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
        let swing = |s: &TrackingState, phase: usize| {
            let d = s.plant.angular_velocity - phases[phase].plant.angular_velocity;
            d.x.hypot(d.y)
        };
        // The envelope: the largest swing over a period, sampled 64 times per period.
        let envelope = |state: &mut TrackingState, period_index: usize| {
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
