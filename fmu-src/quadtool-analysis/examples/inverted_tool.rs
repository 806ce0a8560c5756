//! Beyond the paper, an experiment (issue 7's open problem, the paper's future-work item 2): a
//! law that keeps a tool *below* the centre of mass (`d3 > 0`, unstable by Prop. 2) bounded on the
//! saddle without flipping the vehicle (λ > 0). Not a product law: the `ToolTipTracker` FMU does
//! not offer it.
//!
//! With `d3 = h > 0` the swing (11), (13) linearised at hover is an inverted pendulum on the tool
//! tip: in {O}, the centre of mass's horizontal displacement from where it sits when level,
//! `s = Rz(ψ) d − R d`, obeys `s̈ = (g/h) s − ÿ`. As for a cart under a pole, the tip must be
//! steered *through* the lean: the horizontal tip acceleration is commanded as
//! `ÿ = ÿ_d + κ s + c ṡ − k_e e − b_e ė` (`ṡ = ẋ − ẏ`, `e = y − y_d`) with negative tip gains
//! `k_e = −p⁴ h/g`, `b_e = −4 p³ h/g` and `c = 4p − b_e`, `κ = 6p² + g/h − k_e`, which put all four
//! poles of each tilt channel at `−p` (the quartic `(h s² − g)(s² + b_e s + k_e) + h s²(κ + c s)`).
//! The vertical channel keeps the paper's tip loop (k = b = 4); `u = m̂ ÿ` goes through the
//! allocation (8) and the torque (15) unchanged. The loop is the tracking scenario's (the saddle
//! from rest at y = (0, 0, −1), the 3 % / 5 % estimate errors, 1 ms sampling).
//!
//! `cargo run --release -p quadtool-analysis --example inverted_tool`

use nalgebra::{Matrix3, Vector3};
use quadtool_core::closed_loop::{COMMUNICATION_STEP, TrackingLoop};

fn yaw_rotation(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

struct Outcome {
    escape: Option<f64>,
    least_thrust: f64,
    late_max_error: f64,
    largest_tilt_deg: f64,
}

fn run(l: &TrackingLoop, p: f64, duration: f64) -> Outcome {
    let d = l.plant.vehicle.tool_offset;
    let (g, h) = (l.plant.vehicle.gravity, d.z);
    let k_e = -p.powi(4) * h / g;
    let b_e = -4.0 * p.powi(3) * h / g;
    let c = 4.0 * p - b_e;
    let kappa = 6.0 * p * p + g / h - k_e;
    // The whole command goes through ÿ_d: the law's own gains are zeroed.
    let mut shaped = *l;
    shaped.law.position_gain = 0.0;
    shaped.law.velocity_gain = 0.0;
    let mut state = l.start();
    let step = COMMUNICATION_STEP;
    let mut outcome = Outcome {
        escape: None,
        least_thrust: f64::INFINITY,
        late_max_error: 0.0,
        largest_tilt_deg: 0.0,
    };
    for n in 0..(duration / step).round() as usize {
        let t = n as f64 * step;
        let mut input = l.law_inputs(t, &state);
        let r = input.rotational.rotation;
        let swing = yaw_rotation(r[(1, 0)].atan2(r[(0, 0)])) * d - r * d;
        let swing_rate = state.plant.velocity - state.plant.tool_tip_velocity(&d);
        let e = input.tool_tip_position - input.reference.position;
        let e_rate = input.tool_tip_velocity - input.reference.velocity;
        let mut command = kappa * swing + c * swing_rate - k_e * e - b_e * e_rate;
        command.z = -4.0 * e.z - 4.0 * e_rate.z;
        input.reference.acceleration += command;
        let (next, out) = shaped.step_with_inputs(t, &state, &input, step);
        outcome.least_thrust = outcome.least_thrust.min(out.thrust);
        if t >= duration - 20.0 {
            outcome.late_max_error = outcome.late_max_error.max(e.norm());
        }
        let tilt = (r * Vector3::z()).z.clamp(-1.0, 1.0).acos().to_degrees();
        outcome.largest_tilt_deg = outcome.largest_tilt_deg.max(tilt);
        match next {
            Ok(next) => state = next,
            Err(escaped) => {
                outcome.escape = Some(escaped.time);
                return outcome;
            }
        }
    }
    outcome
}

fn main() {
    println!(
        "tool below the centre of mass, tracking scenario, 60 s; poles of each tilt channel at -p"
    );
    for d3 in [0.1, 0.2, 0.3] {
        for p in [2.0, 3.0, 4.0, 6.0] {
            let o = run(&TrackingLoop::tracking_scenario(4.0, 4.0, 0.0, d3), p, 60.0);
            let escape = o.escape.map_or("-".to_string(), |t| format!("{t:.2} s"));
            println!(
                "d3 = {d3:+} m, p = {p}: escape {escape:>7}, least λ {:>9.2} N, largest tilt {:>6.1} deg, \
                 largest |e| over the last 20 s {:.3} m",
                o.least_thrust,
                o.largest_tilt_deg,
                if o.escape.is_some() {
                    f64::NAN
                } else {
                    o.late_max_error
                }
            );
        }
    }
}
