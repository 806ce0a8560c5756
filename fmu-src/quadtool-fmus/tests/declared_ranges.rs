//! The `min`/`max` of every parameter against the model's own checks. The export layer
//! refuses a value outside them when it is set (`fmi2SetReal`, `fmi3SetFloat64`, ...); the
//! model (through its Rust API, which has no such gate) must refuse the same values at
//! initialization, naming the parameter, so that the modelDescription says no more and no
//! less than the model.

use fmu_export::Model;
use fmu_export::fmi2::Fmu;
use fmu_export::variables::{Access, Causality, Variable};
use quadtool_fmus::plant::QuadrotorTool;
use quadtool_fmus::rotator::ToolRotator;
use quadtool_fmus::rotor_mixer::RotorMixer;
use quadtool_fmus::tracker::ToolTipTracker;
use quadtool_fmus::trajectory::ToolTipTrajectory;
use quadtool_fmus::worksite::Worksite;

/// Values just and well outside the declared range of `variable`.
fn outside<M>(variable: &Variable<M>) -> Vec<f64> {
    let integer = matches!(variable.access, Access::Integer { .. });
    let mut values = Vec::new();
    if let Some(min) = variable.min {
        values.push(if integer { min - 1.0 } else { min.next_down() });
        values.push(min - 1.0);
    }
    if let Some(max) = variable.max {
        values.push(if integer { max + 1.0 } else { max.next_up() });
        values.push(max + 1.0);
    }
    values
}

/// Checks every bounded parameter of `M`; returns how many were checked.
fn bounded_parameters_are_refused_outside_their_range<M: Model>() -> usize {
    let table = Fmu::<M>::new().table;
    let mut checked = 0;
    for variable in table.variables() {
        if variable.causality != Causality::Parameter {
            continue;
        }
        for value in outside(variable) {
            let mut model = M::new();
            match variable.access {
                Access::Real { set: Some(set), .. } => set(&mut model, variable.element, value),
                Access::Integer { set: Some(set), .. } => set(&mut model, value as i32),
                _ => panic!(
                    "{}: a bounded parameter without a Real or Integer setter",
                    variable.name
                ),
            }
            let refusal = model.exit_initialization_mode(0.0).expect_err(&format!(
                "{} = {value} is outside its declared range",
                variable.name
            ));
            let phrase = format!("parameter {} refused", variable.name);
            assert!(
                refusal.contains(&phrase),
                "{} = {value}: {refusal}",
                variable.name
            );
        }
        checked += usize::from(variable.min.is_some() || variable.max.is_some());
    }
    checked
}

/// [`bounded_parameters_are_refused_outside_their_range`] of each model type, in order.
macro_rules! checked_per_model {
    ($($model:ty),*) => {
        [$(bounded_parameters_are_refused_outside_their_range::<$model>()),*]
    };
}

#[test]
fn every_declared_range_is_the_models_own() {
    let counts = checked_per_model![
        QuadrotorTool,
        ToolTipTracker,
        ToolRotator,
        ToolTipTrajectory,
        Worksite,
        RotorMixer
    ];
    // m, g, max_angular_rate, max_internal_step | m, g, k, b, alpha, beta | axis, theta_max,
    // omega_ratio, m, g, alpha, beta, reference, governor, ramp_time | shape, radius | K, B,
    // B_rot | arm_length, yaw_coefficient, motor_time_constant, layout, allocation, the four
    // weights, rotor_count
    assert_eq!(counts, [4, 6, 10, 2, 3, 10]);
}
