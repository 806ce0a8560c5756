//! Criterion benches of the model core (no FMI): the plant's right-hand side, one RK4 step,
//! one 1 ms `advance` (one RK4 sub-step plus the escape check), the tracking law, the
//! rotation law and the reference trajectory, beside the compute floor of
//! `quadtool_bench::floor`. `build-scripts/bench.sh` runs them and quotes their medians.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use quadtool_bench::floor;
use quadtool_core::plant::{
    self, Dynamics, PlantInputs, PlantParameters, PlantState, RotationalState,
};
use quadtool_core::rotator::{self, RotatorInputs, RotatorParameters};
use quadtool_core::so3;
use quadtool_core::test_support;
use quadtool_core::tracker::{self, TrackerInputs, TrackerParameters};
use quadtool_core::trajectory::{self, Reference, TrajectoryParameters};
use quadtool_core::worksite::Contact;

/// A tumbling, driven plant: every term of (1), (2), (4) is non-zero.
fn driven_plant() -> (PlantParameters, PlantState, PlantInputs) {
    let (state, inputs) = test_support::driven_motion();
    (PlantParameters::default(), state, inputs)
}

fn plant_benches(c: &mut Criterion) {
    let (p, s, u) = driven_plant();
    let dynamics = Dynamics::new(&p, &u);
    c.bench_function("plant right-hand side", |b| {
        b.iter(|| black_box(&dynamics).state_rate(black_box(&s)))
    });
    c.bench_function("plant RK4 step (1 ms)", |b| {
        b.iter(|| plant::rk4_step(black_box(&p), black_box(&s), black_box(&u), 1e-3))
    });
    c.bench_function("plant advance 1 ms (1 sub-step + escape check)", |b| {
        b.iter(|| plant::advance(black_box(&p), black_box(&s), black_box(&u), 1e-3))
    });
    let f = floor::Plant::new(
        12.0,
        [0.05, -0.03, 0.02],
        [1.0, -2.0, 0.5],
        [0.02, 0.01, -0.03],
    );
    let mut fs = floor::initial_state();
    fs[10..13].copy_from_slice(&[1.0, -0.5, 0.8]);
    c.bench_function("compute floor RK4 step (1 ms)", |b| {
        b.iter(|| black_box(&f).rk4_step(black_box(&fs), 1e-3))
    });
}

fn controller_benches(c: &mut Criterion) {
    let tracker_parameters = TrackerParameters::default();
    let rotational = RotationalState {
        rotation: so3::attitude_from_euler_zyx(0.05, -0.04, 0.1)
            .to_rotation_matrix()
            .into_inner(),
        angular_velocity: Vector3::new(0.2, -0.1, 0.05),
    };
    let tracker_inputs = TrackerInputs {
        tool_tip_position: Vector3::new(0.45, 0.1, -1.15),
        tool_tip_velocity: Vector3::new(0.05, 0.4, 0.02),
        rotational,
        reference: Reference {
            position: Vector3::new(0.5, 0.0, -1.2),
            velocity: Vector3::new(0.0, 0.5, 0.0),
            acceleration: Vector3::new(-0.5, 0.0, 0.8),
        },
        contact_force: Vector3::zeros(),
    };
    let integral = Vector3::new(0.01, -0.02, 0.0);
    c.bench_function("tracking law (14), (8), (15)", |b| {
        b.iter(|| {
            tracker::tracking_law(
                black_box(&tracker_parameters),
                black_box(&tracker_inputs),
                black_box(&integral),
            )
        })
    });
    let rotator_parameters = RotatorParameters::default();
    let rotator_inputs = RotatorInputs {
        rotational,
        contact: Contact {
            force: Vector3::new(-3.0, 1.0, 2.0),
            torque: Vector3::zeros(),
        },
    };
    c.bench_function("rotation law (17)-(20)", |b| {
        b.iter(|| {
            rotator::rotation_law(
                black_box(&rotator_parameters),
                black_box(0.37),
                black_box(&rotator_inputs),
            )
        })
    });
    let trajectory_parameters = TrajectoryParameters::default();
    c.bench_function("saddle reference trajectory", |b| {
        b.iter(|| trajectory::reference(black_box(&trajectory_parameters), black_box(3.21)))
    });
}

criterion_group!(benches, plant_benches, controller_benches);
criterion_main!(benches);
