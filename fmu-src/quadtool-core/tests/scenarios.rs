//! The paper's closed loops (docs/design.md, section 5), run by the core's master
//! (`closed_loop`) as a co-simulation master runs the FMUs: outputs sampled at each 1 ms
//! communication point, inputs held over the step.

use quadtool_core::closed_loop::{
    COMMUNICATION_STEP as STEP, RotationLoop, SampledLoop, TrackingLoop,
};
use quadtool_core::plant::{Escape, PlantParameters, PlantState};
use quadtool_core::rotator::{RotationAxis, RotatorParameters};
use quadtool_core::tracker::TrackerParameters;
use quadtool_core::trajectory::TrajectoryParameters;
use quadtool_core::vehicle::VehicleModel;
use quadtool_core::worksite::WorksiteParameters;

struct Tracking {
    worst_late_error: f64,
    escape: Option<(f64, Escape)>,
}

fn run_tracking(closed_loop: &TrackingLoop, duration: f64) -> Tracking {
    let mut worst_late_error: f64 = 0.0;
    // At rest, level, with the tool tip at the saddle's centre y = (0, 0, −1).
    let end = closed_loop.run(&closed_loop.start(), duration, STEP, |time, _, out| {
        if time >= 0.5 * duration {
            worst_late_error = worst_late_error.max(out.tracking_error.norm());
        }
    });
    Tracking {
        worst_late_error,
        escape: end.err().map(|e| (e.time, e.escape)),
    }
}

#[test]
fn tracking_follows_the_saddle() {
    // The paper's gains and controller model errors: 3 % on mass and inertia, 5 % on the force
    // sensor.
    let run = run_tracking(&TrackingLoop::tracking_scenario(4.0, 4.0, 0.0, -0.2), 20.0);
    println!(
        "tracking (Fig. 5): worst |e| over the last 10 s = {:.4} m",
        run.worst_late_error
    );
    assert!(run.escape.is_none(), "{:?}", run.escape);
    // The internal pendulum mode keeps the error oscillating (docs/design.md, section 2.4);
    // it stays bounded.
    assert!(run.worst_late_error < 0.15);
}

#[test]
fn with_an_exact_model_and_no_damping_the_tool_tip_obeys_m_y_ddot_equals_u() {
    // Exact estimates and β = 0 make ẇ = ẇ^d, so (7) gives m ÿ = u and e → 0; what is left
    // comes from holding the law's outputs over each 1 ms step.
    let exact = TrackingLoop {
        plant: PlantParameters::default(),
        law: TrackerParameters {
            angular_damping: 0.0,
            ..TrackerParameters::default()
        },
        path: TrajectoryParameters::default(),
    };
    let run = run_tracking(&exact, 20.0);
    println!(
        "tracking, exact model, beta = 0: worst |e| over the last 10 s = {:.3e} m",
        run.worst_late_error
    );
    assert!(run.escape.is_none(), "{:?}", run.escape);
    assert!(run.worst_late_error < 1e-3);
}

#[test]
fn a_tool_below_the_centre_of_mass_escapes() {
    let run = run_tracking(&TrackingLoop::tracking_scenario(4.0, 4.0, 0.0, 0.2), 2.0);
    let (time, escape) = run.escape.expect("Prop. 2 predicts an escape");
    println!("escape (Fig. 3): at t = {time:.3} s: {escape}");
    assert!(time < 1.0);
}

struct Rotation {
    worst_tool_tip_offset: f64,
    // These two after the first 2 s, once the start from rest has settled.
    worst_late_angle_error: f64,
    worst_late_contact_force: f64,
    least_thrust: f64,
}

fn run_rotation(axis: RotationAxis, theta_max: f64, omega_ratio: f64) -> Rotation {
    let plant = PlantParameters::default();
    let d = plant.vehicle.tool_offset;
    let closed_loop = RotationLoop {
        plant,
        law: RotatorParameters {
            axis,
            theta_max,
            omega_ratio,
            vehicle: VehicleModel {
                mass: 1.03 * plant.vehicle.mass,
                inertia: 1.03 * plant.vehicle.inertia,
                ..plant.vehicle
            },
            force_sensor_gain: 1.05,
            ..RotatorParameters::default()
        },
        worksite: WorksiteParameters::default(),
    };
    // Tool tip at the worksite's anchor, y(0) = 0.
    let start = PlantState {
        position: -d,
        ..PlantState::default()
    };
    let mut run = Rotation {
        worst_tool_tip_offset: 0.0,
        worst_late_angle_error: 0.0,
        worst_late_contact_force: 0.0,
        least_thrust: f64::INFINITY,
    };
    let end = closed_loop.run(&start, 10.0, STEP, |time, state, exchange| {
        let out = &exchange.law;
        run.worst_tool_tip_offset = run
            .worst_tool_tip_offset
            .max(state.tool_tip_position(&d).norm());
        if time >= 2.0 {
            run.worst_late_angle_error = run
                .worst_late_angle_error
                .max((out.theta - out.theta_d).abs());
            run.worst_late_contact_force = run
                .worst_late_contact_force
                .max(exchange.contact.force.norm());
        }
        run.least_thrust = run.least_thrust.min(out.thrust);
    });
    assert_eq!(end.err(), None);
    run
}

fn report(name: &str, omega_ratio: f64, run: &Rotation) {
    println!(
        "{name}, omega_ratio {omega_ratio}: worst |y| = {:.4} m, least λ = {:.3} N; after 2 s: \
         worst |f_e| = {:.2} N, worst |θ − θd| = {:.4} rad",
        run.worst_tool_tip_offset,
        run.least_thrust,
        run.worst_late_contact_force,
        run.worst_late_angle_error
    );
}

#[test]
fn screwdriver_turns_with_the_tool_tip_held() {
    let [natural, slow] = [1.0, 0.5].map(|omega_ratio| {
        let run = run_rotation(
            RotationAxis::North,
            std::f64::consts::FRAC_PI_6,
            omega_ratio,
        );
        report("screwdriver (Fig. 6)", omega_ratio, &run);
        assert!(run.worst_tool_tip_offset < 0.05);
        assert!(run.worst_late_angle_error < 0.05);
        assert!(run.least_thrust > 0.0);
        run
    });
    // At w_n, θ^d solves the linearised second row of (17), so the worksite pushes less (Fig. 6).
    assert!(natural.worst_late_contact_force < slow.worst_late_contact_force);
}

#[test]
fn jack_turns_with_the_tool_tip_held() {
    let slow = run_rotation(RotationAxis::East, std::f64::consts::FRAC_PI_4, 0.5);
    report("jack (Fig. 7)", 0.5, &slow);
    assert!(slow.worst_tool_tip_offset < 0.05 && slow.worst_late_angle_error < 0.05);
    // At w_n the paper notes the commanded thrust turns negative.
    let fast = run_rotation(RotationAxis::East, std::f64::consts::FRAC_PI_4, 1.0);
    report("jack (Fig. 7)", 1.0, &fast);
    assert!(fast.least_thrust < 0.0);
}
