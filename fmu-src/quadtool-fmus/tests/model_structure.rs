//! `<ModelStructure>` against the models themselves, by perturbation: at an operating point
//! with every input generic, and for several parameter sets (the defaults and non-default
//! ones that switch terms on, such as `swing_damping`, `yaw_acceleration` and `B_rot`), each
//! input is moved on its own and the outputs that change are compared with the declared
//! dependencies. Every output that changes must be declared (for every parameter set), and
//! every declared dependency must be seen for some parameter set.

use std::collections::BTreeSet;

use fmu_export::Model;
use fmu_export::fmi2::Fmu;
use fmu_export::variables::{Access, Causality, Variable, VariableTable};
use nalgebra::Rotation3;
use quadtool_fmus::plant::QuadrotorTool;
use quadtool_fmus::rotator::ToolRotator;
use quadtool_fmus::rotor_mixer::RotorMixer;
use quadtool_fmus::tracker::ToolTipTracker;
use quadtool_fmus::trajectory::ToolTipTrajectory;
use quadtool_fmus::worksite::Worksite;

/// A parameter set: FMI names and values (Integers as whole numbers).
type Parameters = &'static [(&'static str, f64)];

/// Time of the operating point (not 0, so that sin(omega t) terms are generic).
const TIME: f64 = 0.37;

/// (output, input) pairs of scalar variable names.
type Pairs = BTreeSet<(String, String)>;

fn set<M>(table: &VariableTable<M>, model: &mut M, name: &str, value: f64) {
    let vr = table
        .value_reference(name)
        .unwrap_or_else(|| panic!("no variable {name}"));
    let variable = table.get(vr).expect("a value reference from the table");
    match variable.access {
        Access::Real { set: Some(set), .. } => set(model, variable.element, value),
        Access::Integer { set: Some(set), .. } => set(model, value as i32),
        Access::Boolean { set: Some(set), .. } => set(model, value != 0.0),
        _ => panic!("{name} cannot be set"),
    }
}

fn read<M>(variable: &Variable<M>, model: &M) -> f64 {
    match variable.access {
        Access::Real { get, .. } => get(model, variable.element),
        Access::Integer { get, .. } => f64::from(get(model)),
        Access::Boolean { get, .. } => f64::from(u8::from(get(model))),
    }
}

/// Generic input values: a proper rotation for `R`, and distinct values in (-1, 1) for the rest.
fn operating_point<M>(table: &VariableTable<M>, model: &mut M) {
    let rotation = Rotation3::from_euler_angles(0.3, -0.4, 0.8).into_inner();
    let mut seed = 0x9E37_79B9_7F4A_7C15_u64;
    for variable in table.variables() {
        if variable.causality != Causality::Input {
            continue;
        }
        let value = if variable.name.starts_with("R[") {
            rotation[(variable.element / 3, variable.element % 3)]
        } else {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 1.8 - 0.9
        };
        set(table, model, &variable.name, value);
    }
}

/// The (output, input) pairs that change when the input alone is moved.
fn measured<M: Model>(table: &VariableTable<M>, parameters: Parameters) -> Pairs {
    let mut model = M::new();
    for &(name, value) in parameters {
        set(table, &mut model, name, value);
    }
    model
        .exit_initialization_mode(0.0)
        .unwrap_or_else(|e| panic!("{parameters:?}: {e}"));
    operating_point(table, &mut model);
    model
        .calculate_values(TIME)
        .expect("outputs at the operating point");
    let outputs: Vec<&Variable<M>> = table
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let base: Vec<f64> = outputs.iter().map(|v| read(v, &model)).collect();
    assert!(
        base.iter().all(|x| x.is_finite()),
        "{parameters:?}: {base:?}"
    );
    let mut pairs = Pairs::new();
    for input in table.variables() {
        if input.causality != Causality::Input {
            continue;
        }
        let mut moved = model.clone();
        set(table, &mut moved, &input.name, read(input, &model) + 0.1);
        moved
            .calculate_values(TIME)
            .expect("outputs after the move");
        for (output, before) in outputs.iter().zip(&base) {
            if read(output, &moved) != *before {
                pairs.insert((output.name.clone(), input.name.clone()));
            }
        }
    }
    pairs
}

fn declared<M>(table: &VariableTable<M>) -> Pairs {
    let variables = table.variables();
    variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .flat_map(|output| {
            variables
                .iter()
                .filter(|input| table.depends_on(output, input))
                .map(|input| (output.name.clone(), input.name.clone()))
        })
        .collect()
}

/// Checks the declared structure of `M` against each parameter set; returns the counts of
/// undeclared and of never-seen dependencies (both asserted to be zero by the callers).
fn check<M: Model>(parameter_sets: &[Parameters]) -> (usize, usize) {
    let table = Fmu::<M>::new().table;
    let declared = declared(&table);
    let mut undeclared = Pairs::new();
    let mut seen = Pairs::new();
    for &parameters in parameter_sets {
        let measured = measured::<M>(&table, parameters);
        undeclared.extend(measured.difference(&declared).cloned());
        seen.extend(measured);
    }
    let never_seen: Pairs = declared.difference(&seen).cloned().collect();
    let id = M::INFO.model_identifier;
    println!(
        "{id}: {} declared, {} seen, {} undeclared {undeclared:?}, {} declared but never seen {never_seen:?}",
        declared.len(),
        seen.len(),
        undeclared.len(),
        never_seen.len()
    );
    (undeclared.len(), never_seen.len())
}

fn assert_true<M: Model>(parameter_sets: &[Parameters]) {
    let (undeclared, never_seen) = check::<M>(parameter_sets);
    let id = M::INFO.model_identifier;
    assert_eq!(undeclared, 0, "{id}: outputs change with undeclared inputs");
    assert_eq!(never_seen, 0, "{id}: declared dependencies never seen");
}

#[test]
fn quadrotor_tool_outputs_depend_on_the_state_only() {
    assert_true::<QuadrotorTool>(&[
        &[],
        &[("d[2]", 0.05), ("roll_start", 0.2), ("yaw_start", -0.3)],
    ]);
}

#[test]
fn tool_tip_tracker_structure_holds_for_every_term() {
    assert_true::<ToolTipTracker>(&[
        &[],
        &[
            ("swing_damping", 0.8),
            ("yaw_acceleration", 0.5),
            ("force_sensor_gain", 0.9),
            ("d[2]", 0.05),
            // Off-diagonal J couples tau[3] to the roll and pitch rows of (8).
            ("J[1,3]", 0.003),
            ("J[3,1]", 0.003),
        ],
        &[("force_sensor_gain", 0.0), ("swing_damping", -0.3)],
    ]);
}

#[test]
fn tool_rotator_structure_holds_for_both_axes() {
    assert_true::<ToolRotator>(&[
        &[],
        &[("axis", 2.0), ("omega_ratio", 0.5), ("d[2]", 0.05)],
        // J[1,1] != J[2,2]: the gyroscopic term w x J w couples tau[3] to w[1] and w[2].
        &[("J[2,2]", 0.03)],
        &[("force_sensor_gain", 0.0), ("d[1]", 0.0)],
    ]);
}

#[test]
fn tool_tip_trajectory_outputs_depend_on_no_input() {
    assert_true::<ToolTipTrajectory>(&[&[], &[("shape", 3.0)], &[("shape", 2.0)]]);
}

#[test]
fn worksite_structure_holds_with_rotational_friction() {
    assert_true::<Worksite>(&[&[], &[("B_rot", 0.1), ("y_s[3]", 0.02)], &[("K", 0.0)]]);
}

#[test]
fn rotor_mixer_outputs_depend_on_the_inputs_without_motor_lag() {
    assert_true::<RotorMixer>(&[
        // T_m > 0: every output but saturated follows the rotor state.
        &[],
        // T_m = 0, inside the limits: the allocation M⁻¹ of the inputs.
        &[
            ("motor_time_constant", 0.0),
            ("f_min", -1e3),
            ("f_max", 1e3),
        ],
        // T_m = 0, each give-up stage at the operating point (lambda_d = -0.58,
        // tau_d = (0.30, 0.36, 0.42): rotors at (6.6, -8.0, 6.4, -5.6) N without limits).
        // Inside, but a move of any input saturates:
        &[
            ("motor_time_constant", 0.0),
            ("f_min", -8.0),
            ("f_max", 6.62),
        ],
        // Yaw given up (its fraction depends on every input):
        &[
            ("motor_time_constant", 0.0),
            ("f_min", -2.0),
            ("f_max", 2.0),
        ],
        // Roll and pitch scaled (their fraction depends on the thrust too):
        &[
            ("motor_time_constant", 0.0),
            ("f_min", -1.0),
            ("f_max", 1.0),
        ],
        // Thrust clamped:
        &[("motor_time_constant", 0.0)],
        // Allocation 2 (Interface v3), saturated: every channel trades against every other.
        &[("motor_time_constant", 0.0), ("allocation", 2.0)],
        // The tilted hexa, saturated: its lateral force (body_force) depends on every input.
        &[
            ("motor_time_constant", 0.0),
            ("allocation", 2.0),
            ("layout", 3.0),
            ("tilt", 0.4),
        ],
        // An 8-rotor custom layout: the quad X's rotors and four more near the body axes,
        // wide limits so that no rotor sits on one.
        &[
            ("motor_time_constant", 0.0),
            ("allocation", 2.0),
            ("layout", 4.0),
            ("rotor_count", 8.0),
            ("f_min", -1e3),
            ("f_max", 1e3),
            ("rotor_position[5,1]", 0.3),
            ("rotor_position[6,2]", 0.3),
            ("rotor_position[7,1]", -0.3),
            ("rotor_position[7,2]", 0.1),
            ("rotor_position[8,1]", 0.1),
            ("rotor_position[8,2]", -0.3),
            ("rotor_axis[5,3]", -1.0),
            ("rotor_axis[6,3]", -1.0),
            ("rotor_axis[7,3]", -1.0),
            ("rotor_axis[8,3]", -1.0),
            ("rotor_spin[5]", -1.0),
            ("rotor_spin[6]", 1.0),
            ("rotor_spin[7]", -1.0),
            ("rotor_spin[8]", 1.0),
        ],
    ]);
}
