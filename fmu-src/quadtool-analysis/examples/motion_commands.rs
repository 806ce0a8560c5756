//! Prints, for the four rotation scenarios, the least lateral contact force any command of
//! (18)'s amplitude and period allows, then each ToolRotator reference mode against the paper's
//! (18) in closed loop, with ideal actuators and through the quad X rotor mixer (issue 21;
//! docs/motion.md).
//!
//! `cargo run --release -p quadtool-analysis --example motion_commands`

use quadtool_analysis::{ROTATION_SCENARIOS, run_rotation, scenario_law};
use quadtool_core::rotator::{DesiredAngle, ReferenceMode, contact_demand};
use quadtool_core::rotor_mixer::MixerParameters;

fn main() {
    println!(
        "| scenario | (18): max lateral demand [N/kg] | least possible [N/kg] (half-swing) | jack's turning-point bound for λ ≥ 0.5 N [N/kg] |"
    );
    println!("|---|---|---|---|");
    for (name, axis, theta_max, omega_ratio) in ROTATION_SCENARIOS {
        let law = scenario_law(axis, theta_max, omega_ratio, ReferenceMode::Sine, false);
        let pendulum = law.pendulum();
        let omega = law.angular_frequency();
        let sine = (0..2000)
            .map(|i| {
                let phase = i as f64 * std::f64::consts::TAU / 2000.0;
                let (s, c) = phase.sin_cos();
                let angle = DesiredAngle {
                    angle: theta_max * s,
                    rate: theta_max * omega * c,
                    acceleration: -omega * omega * theta_max * s,
                };
                contact_demand(&law, &angle).0.abs()
            })
            .fold(0.0, f64::max);
        let (least, braking) = pendulum.least_force(theta_max, std::f64::consts::PI / omega);
        // At rest at −θmax: h θ̈ = f + g sin θmax and λ/m = g cos θmax − d1 θ̈ ≥ 0.5/m.
        let turning = if pendulum.c > 0.0 {
            (-(pendulum.h / pendulum.c * (pendulum.g * theta_max.cos() - 0.5 / law.vehicle.mass)
                - pendulum.g * theta_max.sin()))
            .max(0.0)
        } else {
            0.0
        };
        println!(
            "| {name} | {sine:.3} | {least:.3} ({}) | {turning:.3} |",
            if braking { "braking" } else { "pushing" }
        );
    }
    println!();
    let mixer = MixerParameters::default();
    println!(
        "| scenario | reference | actuators | completes | peak |f_e| [N] (t) | after 1 s [N] | min λ [N] | tip error [mm] | swept/cycle [deg] |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, axis, theta_max, omega_ratio) in ROTATION_SCENARIOS {
        for (label, reference, governor) in [
            ("(18)", ReferenceMode::Sine, false),
            ("smooth start", ReferenceMode::SmoothStart, false),
            ("least force", ReferenceMode::LeastForce, false),
            ("least force + governor", ReferenceMode::LeastForce, true),
        ] {
            let law = scenario_law(axis, theta_max, omega_ratio, reference, governor);
            for (actuators, m) in [("ideal", None), ("quad X", Some(&mixer))] {
                let f = run_rotation(&law, m, 10.0);
                println!(
                    "| {name} | {label} | {actuators} | {} | {:.2} ({:.3} s) | {:.3} | {:.2} | {:.1} | {:.1} |",
                    if f.completes { "yes" } else { "no" },
                    f.peak_force,
                    f.peak_time,
                    f.force_after,
                    f.min_thrust,
                    f.tip_error_after * 1e3,
                    f.swept_per_cycle.to_degrees()
                );
            }
        }
    }
}
