//! Beyond the paper (issue 21): runs of the screwdriver and jack scenarios (Sec. 4.2, Figs. 6
//! and 7) over the model core, with ideal actuators or through the quad X rotor mixer, and the
//! figures of merit by which the tool-rotation commands are compared (docs/motion.md).

use nalgebra::Vector4;
use quadtool_core::closed_loop::{COMMUNICATION_STEP, RotationLoop};
use quadtool_core::plant::{self, PlantInputs, PlantParameters, PlantState};
use quadtool_core::rotator::{ReferenceMode, RotationAxis, RotatorParameters};
use quadtool_core::rotor_mixer::MixerParameters;
use quadtool_core::vehicle::VehicleModel;
use quadtool_core::worksite::WorksiteParameters;

/// "After the transient": t ≥ 1 s, as the scenario summary counts it.
pub const TRANSIENT: f64 = 1.0;

/// The four rotation scenarios: (name, axis, θmax, ω / ω_n).
pub const ROTATION_SCENARIOS: [(&str, RotationAxis, f64, f64); 4] = [
    (
        "screwdriver_w1",
        RotationAxis::North,
        std::f64::consts::FRAC_PI_6,
        1.0,
    ),
    (
        "screwdriver_w05",
        RotationAxis::North,
        std::f64::consts::FRAC_PI_6,
        0.5,
    ),
    (
        "jack_w05",
        RotationAxis::East,
        std::f64::consts::FRAC_PI_4,
        0.5,
    ),
    (
        "jack_w1",
        RotationAxis::East,
        std::f64::consts::FRAC_PI_4,
        1.0,
    ),
];

/// The scenario's law: the paper's gains and its 3 % / 5 % estimate errors, with `reference`.
pub fn scenario_law(
    axis: RotationAxis,
    theta_max: f64,
    omega_ratio: f64,
    reference: ReferenceMode,
    governor: bool,
) -> RotatorParameters {
    let vehicle = PlantParameters::default().vehicle;
    RotatorParameters {
        axis,
        theta_max,
        omega_ratio,
        vehicle: VehicleModel {
            mass: 1.03 * vehicle.mass,
            inertia: 1.03 * vehicle.inertia,
            ..vehicle
        },
        force_sensor_gain: 1.05,
        reference,
        governor,
        ..RotatorParameters::default()
    }
}

/// What a run is judged by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationFigures {
    /// Reached the stop time without the plant's escape.
    pub completes: bool,
    /// Largest `|f_e|` over the run, N, and when.
    pub peak_force: f64,
    pub peak_time: f64,
    /// Largest `|f_e|` for t ≥ 1 s, N.
    pub force_after: f64,
    /// Least commanded thrust (the law's λ), N.
    pub min_thrust: f64,
    /// Largest `|y − y_s|` for t ≥ 1 s, m.
    pub tip_error_after: f64,
    /// The measured angle's total variation per period over the whole periods after
    /// `max(1 s, ramp_time)`, rad (4 θmax for a full swing).
    pub swept_per_cycle: f64,
}

/// Runs `law` in the scenario (plant of the paper, tool tip in the worksite at the origin) for
/// `duration` s, at the 1 ms communication step, directly or through `mixer` (rotors start at
/// the allocation of the first command).
pub fn run_rotation(
    law: &RotatorParameters,
    mixer: Option<&MixerParameters>,
    duration: f64,
) -> RotationFigures {
    let law = law.clone().prepared().expect("the study's laws are valid");
    let closed_loop = RotationLoop {
        plant: PlantParameters::default(),
        law: law.clone(),
        worksite: WorksiteParameters::default(),
    };
    let h = COMMUNICATION_STEP;
    let d = closed_loop.plant.vehicle.tool_offset;
    let mut state = PlantState {
        position: -d,
        ..PlantState::default()
    };
    let period = std::f64::consts::TAU / law.angular_frequency();
    let count_from = TRANSIENT.max(if law.reference == ReferenceMode::Sine {
        0.0
    } else {
        law.ramp_time
    });
    let cycles = ((duration - count_from) / period).floor();
    let count_to = count_from + cycles * period;
    let mut figures = RotationFigures {
        completes: true,
        peak_force: 0.0,
        peak_time: 0.0,
        force_after: 0.0,
        min_thrust: f64::INFINITY,
        tip_error_after: 0.0,
        swept_per_cycle: 0.0,
    };
    let mut rotors: Option<Vector4<f64>> = None;
    let mut previous_theta: Option<f64> = None;
    let steps = (duration / h).round() as u64;
    for n in 0..steps {
        let time = n as f64 * h;
        let exchange = closed_loop.exchange(time, &state);
        let force = exchange.contact.force.norm();
        if force > figures.peak_force {
            (figures.peak_force, figures.peak_time) = (force, time);
        }
        figures.min_thrust = figures.min_thrust.min(exchange.law.thrust);
        if time >= TRANSIENT {
            figures.force_after = figures.force_after.max(force);
            figures.tip_error_after = figures
                .tip_error_after
                .max(state.tool_tip_position(&d).norm());
        }
        if time >= count_from && time <= count_to {
            if let Some(previous) = previous_theta {
                figures.swept_per_cycle += (exchange.law.theta - previous).abs();
            }
            previous_theta = Some(exchange.law.theta);
        }
        let (thrust, torque) = match mixer {
            None => (exchange.law.thrust, exchange.law.torque),
            Some(mixer) => {
                let allocation = mixer.allocate(exchange.law.thrust, &exchange.law.torque);
                let f = rotors.unwrap_or(allocation.rotor_thrust);
                rotors = Some(mixer.lag(&f, &allocation.rotor_thrust, h));
                mixer.delivered(&f)
            }
        };
        let inputs = PlantInputs {
            thrust,
            torque,
            contact_force: exchange.contact.force,
            contact_torque: exchange.contact.torque,
            body_force: nalgebra::Vector3::zeros(),
        };
        let advance = plant::advance(&closed_loop.plant, &state, &inputs, h);
        if advance.escape.is_some() {
            figures.completes = false;
            break;
        }
        state = advance.state;
    }
    if cycles > 0.0 {
        figures.swept_per_cycle /= cycles;
    }
    figures
}
