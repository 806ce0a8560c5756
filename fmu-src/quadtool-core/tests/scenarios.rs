//! The paper's closed loops (DESIGN, "The paper's scenarios"), composed as a co-simulation
//! master would: outputs sampled at each 1 ms communication point, inputs held over the step.

use nalgebra::Vector3;
use quadtool_core::plant::{self, Escape, PlantInputs, PlantParameters, PlantState};
use quadtool_core::rotator::{self, RotationAxis, RotatorInputs, RotatorParameters};
use quadtool_core::tracker::{self, TrackerInputs, TrackerParameters};
use quadtool_core::trajectory::{self, TrajectoryParameters};
use quadtool_core::worksite::{self, WorksiteParameters};

const STEP: f64 = 1e-3;

/// The paper's controller model errors: 3 % on mass and inertia, 5 % on the force sensor.
fn tracker_estimates(plant: &PlantParameters) -> TrackerParameters {
    TrackerParameters {
        mass: 1.03 * plant.mass,
        inertia: 1.03 * plant.inertia,
        tool_offset: plant.tool_offset,
        force_sensor_gain: 1.05,
        ..TrackerParameters::default()
    }
}

struct Tracking {
    worst_late_error: f64,
    escape: Option<(f64, Escape)>,
}

fn run_tracking(plant: &PlantParameters, law: &TrackerParameters, duration: f64) -> Tracking {
    let (plant, law, tool_offset) = (*plant, *law, plant.tool_offset);
    let path = TrajectoryParameters::default();
    // At rest, level, with the tool tip at y = (0, 0, −1).
    let mut state = PlantState {
        position: Vector3::new(0.0, 0.0, -1.0) - tool_offset,
        ..PlantState::default()
    };
    let mut rate_integral = Vector3::zeros();
    let mut worst_late_error: f64 = 0.0;
    let steps = (duration / STEP).round() as usize;
    for step in 0..steps {
        let time = step as f64 * STEP;
        let reference = trajectory::reference(&path, time);
        let out = tracker::tracking_law(
            &law,
            &TrackerInputs {
                tool_tip_position: state.tool_tip_position(&tool_offset),
                tool_tip_velocity: state.tool_tip_velocity(&tool_offset),
                rotation: state.rotation(),
                angular_velocity: state.angular_velocity,
                reference_position: reference.position,
                reference_velocity: reference.velocity,
                reference_acceleration: reference.acceleration,
                contact_force: Vector3::zeros(),
            },
            &rate_integral,
        );
        if time >= 0.5 * duration {
            worst_late_error = worst_late_error.max(out.tracking_error.norm());
        }
        let inputs = PlantInputs {
            thrust: out.thrust,
            torque: out.torque,
            ..PlantInputs::default()
        };
        let advance = plant::advance(&plant, &state, &inputs, STEP);
        if let Some(escape) = advance.escape {
            return Tracking {
                worst_late_error,
                escape: Some((time + advance.elapsed, escape)),
            };
        }
        state = advance.state;
        rate_integral =
            tracker::advance_rate_integral(&rate_integral, &out.desired_angular_acceleration, STEP);
    }
    Tracking {
        worst_late_error,
        escape: None,
    }
}

#[test]
fn tracking_follows_the_saddle() {
    let plant = PlantParameters::default();
    let run = run_tracking(&plant, &tracker_estimates(&plant), 20.0);
    println!(
        "tracking (Fig. 5): worst |e| over the last 10 s = {:.4} m",
        run.worst_late_error
    );
    assert!(run.escape.is_none(), "{:?}", run.escape);
    // The internal pendulum mode keeps the error oscillating (DESIGN); it stays bounded.
    assert!(run.worst_late_error < 0.15);
}

#[test]
fn with_an_exact_model_and_no_damping_the_tool_tip_obeys_m_y_ddot_equals_u() {
    // Exact estimates and β = 0 make ẇ = ẇ^d, so (7) gives m ÿ = u and e → 0; what is left
    // comes from holding the law's outputs over each 1 ms step.
    let plant = PlantParameters::default();
    let exact = TrackerParameters {
        angular_damping: 0.0,
        ..TrackerParameters::default()
    };
    let run = run_tracking(&plant, &exact, 20.0);
    println!(
        "tracking, exact model, beta = 0: worst |e| over the last 10 s = {:.3e} m",
        run.worst_late_error
    );
    assert!(run.escape.is_none(), "{:?}", run.escape);
    assert!(run.worst_late_error < 1e-3);
}

#[test]
fn a_tool_below_the_centre_of_mass_escapes() {
    let plant = PlantParameters {
        tool_offset: Vector3::new(0.3, 0.0, 0.2),
        ..PlantParameters::default()
    };
    let run = run_tracking(&plant, &tracker_estimates(&plant), 2.0);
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
    let d = plant.tool_offset;
    let law = RotatorParameters {
        axis,
        theta_max,
        omega_ratio,
        mass: 1.03 * plant.mass,
        inertia: 1.03 * plant.inertia,
        force_sensor_gain: 1.05,
        ..RotatorParameters::default()
    };
    let site = WorksiteParameters::default();
    // Tool tip at the worksite's anchor, y(0) = 0.
    let mut state = PlantState {
        position: -d,
        ..PlantState::default()
    };
    let mut run = Rotation {
        worst_tool_tip_offset: 0.0,
        worst_late_angle_error: 0.0,
        worst_late_contact_force: 0.0,
        least_thrust: f64::INFINITY,
    };
    for step in 0..10_000 {
        let time = step as f64 * STEP;
        let (y, y_dot, r) = (
            state.tool_tip_position(&d),
            state.tool_tip_velocity(&d),
            state.rotation(),
        );
        let contact = worksite::contact(&site, &y, &y_dot, &r, &state.angular_velocity);
        let out = rotator::rotation_law(
            &law,
            time,
            &RotatorInputs {
                rotation: r,
                angular_velocity: state.angular_velocity,
                contact_force: contact.force,
                contact_torque: contact.torque,
            },
        );
        run.worst_tool_tip_offset = run.worst_tool_tip_offset.max(y.norm());
        if time >= 2.0 {
            run.worst_late_angle_error = run
                .worst_late_angle_error
                .max((out.theta - out.theta_d).abs());
            run.worst_late_contact_force = run.worst_late_contact_force.max(contact.force.norm());
        }
        run.least_thrust = run.least_thrust.min(out.thrust);
        let inputs = PlantInputs {
            thrust: out.thrust,
            torque: out.torque,
            contact_force: contact.force,
            contact_torque: contact.torque,
        };
        let advance = plant::advance(&plant, &state, &inputs, STEP);
        assert_eq!(advance.escape, None, "at t = {time}");
        state = advance.state;
    }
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
