//! `QuadrotorTool` as Model Exchange: its 13 continuous states `x, v, q, w`
//! ([`quadtool_core::plant_ode`]), their derivative variables, the escape as a state event,
//! and exact directional derivatives (for Model Exchange and Co-Simulation).

use fmu_export::{
    ContinuousState, Declaration, Dependencies, ModelExchange, Shape, VariableTable,
    variables::Input::{All, Element, SameElement},
};
use quadtool_core::plant::{Escape, PlantInputs};
use quadtool_core::plant_ode::{self, OdeState, STATE_COUNT};

use super::QuadrotorTool;
use crate::common::{Elements, VECTOR};

/// The state vector, in the order of [`plant_ode`].
const STATES: &[ContinuousState] = &[
    ContinuousState {
        state: "x",
        derivative: "der(x)",
    },
    ContinuousState {
        state: "v",
        derivative: "der(v)",
    },
    ContinuousState {
        state: "q",
        derivative: "der(q)",
    },
    ContinuousState {
        state: "w",
        derivative: "der(w)",
    },
];

pub(super) const MODEL_EXCHANGE: ModelExchange<QuadrotorTool> = ModelExchange {
    states: STATES,
    event_indicators: "escape_indicator",
    get_states: |m, out| out.copy_from_slice(&m.ode_state()),
    set_states: |m, x| {
        let x = to_array(x);
        plant_ode::check_attitude_coordinates(&x)?;
        m.set_ode_state(&x);
        Ok(())
    },
    derivatives: |m, out| {
        out.copy_from_slice(&plant_ode::derivatives(
            &m.parameters,
            &m.inputs,
            &m.ode_state(),
        ))
    },
    nominals: |m, out| out.copy_from_slice(&plant_ode::nominals(&m.parameters)),
    event_update: QuadrotorTool::escape_event,
};

fn to_array(x: &[f64]) -> OdeState {
    std::array::from_fn(|i| x[i])
}

/// The index of element `element` of state `name` in the state vector.
fn state_index(name: &str, element: usize) -> Option<usize> {
    let start = match name {
        "x" => plant_ode::POSITION,
        "v" => plant_ode::VELOCITY,
        "q" => plant_ode::ATTITUDE,
        "w" => plant_ode::ANGULAR_VELOCITY,
        _ => return None,
    };
    Some(start + element)
}

impl QuadrotorTool {
    /// The escape (Prop. 2) as a state event: the indicator `max_angular_rate − |w|` reached
    /// zero, or the state is not finite.
    fn escape_event(&mut self) -> Option<String> {
        let x = self.ode_state();
        let indicator = plant_ode::escape_indicator(&self.parameters, &x);
        let escape = if !x.iter().all(|c| c.is_finite()) {
            Escape::NonFiniteState
        } else if indicator <= 0.0 {
            Escape::AngularRateLimit {
                angular_rate: self.state.angular_velocity.norm(),
                limit: self.parameters.max_angular_rate,
            }
        } else {
            return None;
        };
        self.diverged = true;
        Some(escape.to_string())
    }
}

/// The states' derivatives, `q` and the escape's event indicator, after the variables of the
/// Co-Simulation interface (so that no value reference moves). Their dependencies are those
/// of (1), (2), (4) and `q̇ = ½ q ⊗ (0, w)` for every parameter value.
pub(super) fn declare_ode_variables(table: &mut VariableTable<QuadrotorTool>) {
    // q̇ = ½ q ⊗ (0, w): element i does not involve q_i.
    const QUATERNION_RATE: Dependencies = Dependencies::PerElement(&[
        Dependencies::Inputs(&[Element("q[2]"), Element("q[3]"), Element("q[4]"), All("w")]),
        Dependencies::Inputs(&[Element("q[1]"), Element("q[3]"), Element("q[4]"), All("w")]),
        Dependencies::Inputs(&[Element("q[1]"), Element("q[2]"), Element("q[4]"), All("w")]),
        Dependencies::Inputs(&[Element("q[1]"), Element("q[2]"), Element("q[3]"), All("w")]),
    ]);
    table
        .add(Declaration::real(
            "q",
            Shape::Vector(4),
            "Attitude quaternion (scalar first) as integrated; R is the rotation of q/|q|",
            |s: &QuadrotorTool, i| s.ode_state()[6 + i],
        ))
        .add(
            Declaration::real(
                "der(x)",
                VECTOR,
                "Time derivative of x",
                |s: &QuadrotorTool, i| s.derivatives()[i],
            )
            .dependencies(Dependencies::Inputs(&[SameElement("v")]))
            .unit("m/s"),
        )
        .add(
            Declaration::real(
                "der(v)",
                VECTOR,
                "Time derivative of v, (1)",
                |s: &QuadrotorTool, i| s.derivatives()[3 + i],
            )
            .dependencies(Dependencies::Inputs(&[
                All("q"),
                All("lambda"),
                SameElement("f_e"),
                All("body_force"),
            ]))
            .unit("m/s2"),
        )
        .add(
            Declaration::real(
                "der(q)",
                Shape::Vector(4),
                "Time derivative of q: ½ q ⊗ (0, w)",
                |s: &QuadrotorTool, i| s.derivatives()[6 + i],
            )
            .dependencies(QUATERNION_RATE)
            .unit("1/s"),
        )
        .add(
            Declaration::real(
                "der(w)",
                VECTOR,
                "Time derivative of w, (2) with (4)",
                |s: &QuadrotorTool, i| s.derivatives()[10 + i],
            )
            .dependencies(Dependencies::Inputs(&[
                All("q"),
                All("w"),
                All("tau"),
                All("f_e"),
                All("tau_e"),
            ]))
            .unit("rad/s2"),
        )
        .add(
            Declaration::real(
                "escape_indicator",
                Shape::Scalar,
                "Event indicator of the escape (Prop. 2), max_angular_rate - |w|: where it reaches 0 the simulation ends",
                |s: &QuadrotorTool, _| plant_ode::escape_indicator(&s.parameters, &s.ode_state()),
            )
            .dependencies(Dependencies::Inputs(&[All("w")]))
            .unit("rad/s"),
        );
}

/// `fmi2GetDirectionalDerivative` and `fmi3GetDirectionalDerivative`: the tangent of the
/// derivatives and outputs along the seed of states and inputs, from
/// [`plant_ode::derivatives_tangent`] and [`plant_ode::outputs_tangent`] (exact, no
/// differencing).
pub(super) fn directional_derivative(
    m: &QuadrotorTool,
    table: &VariableTable<QuadrotorTool>,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    sensitivity: &mut [f64],
) -> Result<(), String> {
    let name = |vr: u32| {
        table
            .get(vr)
            .map(|v| (v.declared_name, v.element, v.name.as_str()))
            .ok_or_else(|| format!("value reference {vr} is unknown"))
    };
    let mut dx = [0.0; STATE_COUNT];
    let mut du = PlantInputs::default();
    for (&vr, &value) in knowns.iter().zip(seed) {
        let (declared, element, full) = name(vr)?;
        match declared {
            "lambda" => du.thrust += value,
            "tau" => du.torque[element] += value,
            "f_e" => du.contact_force[element] += value,
            "tau_e" => du.contact_torque[element] += value,
            "body_force" => du.body_force[element] += value,
            _ => match state_index(declared, element) {
                Some(i) => dx[i] += value,
                None => {
                    return Err(format!(
                        "the known {full} is not one: the knowns are the continuous states \
                         (x, v, q, w) and the inputs (lambda, tau, f_e, tau_e, body_force)"
                    ));
                }
            },
        }
    }
    let x = m.ode_state();
    let derivatives = plant_ode::derivatives_tangent(&m.parameters, &m.inputs, &x, &dx, &du);
    let outputs = plant_ode::outputs_tangent(&m.parameters, &x, &dx);
    for (&vr, out) in unknowns.iter().zip(sensitivity.iter_mut()) {
        let (declared, element, full) = name(vr)?;
        *out = match declared {
            "der(x)" | "der(v)" | "der(q)" | "der(w)" => {
                let state = &declared[4..declared.len() - 1];
                derivatives[state_index(state, element).expect("a state's derivative")]
            }
            "R" => outputs.rotation.at(element),
            "y" => outputs.tool_tip_position[element],
            "y_dot" => outputs.tool_tip_velocity[element],
            "roll" => outputs.roll,
            "pitch" => outputs.pitch,
            "yaw" => outputs.yaw,
            _ => match state_index(declared, element) {
                Some(i) => dx[i],
                None => {
                    return Err(format!(
                        "the unknown {full} is not one: the unknowns are the state derivatives \
                         and the Real outputs (x, v, q, w, R, y, y_dot, roll, pitch, yaw)"
                    ));
                }
            },
        };
    }
    Ok(())
}
