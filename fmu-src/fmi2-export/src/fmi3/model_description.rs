//! Writes the FMI 3.0 `modelDescription.xml` from the same variable table as the FMI 2.0 one:
//! each declaration is one FMI 3.0 variable (an array with `<Dimension>`s where it has a
//! shape), and the instantiation token is the fingerprint of the text, as the GUID is.

use std::fmt::Write;

use super::vocabulary::translate;
use super::{ArrayVariable, Interface, TIME_VALUE_REFERENCE};
use crate::model::Model;
use crate::model_description::{
    escape, fill_placeholders, fingerprint, is_event_indicator, is_initial_unknown, is_known,
    log_categories_and_experiment, unit_definitions, write_root_start, write_unit_and_range,
};
use crate::variables::{BaseType, Causality, Shape, VariableTable};

/// The FMI 3.0 element name of a base type.
pub(crate) fn type_name(base_type: BaseType) -> &'static str {
    match base_type {
        BaseType::Real => "Float64",
        BaseType::Integer => "Int32",
        BaseType::Boolean => "Boolean",
    }
}

fn write_variable<M>(
    xml: &mut String,
    vr: u32,
    array: &ArrayVariable,
    table: &VariableTable<M>,
    defaults: &M,
    derivative_of: Option<u32>,
) {
    let first = &table.variables()[array.first];
    let _ = write!(
        xml,
        "    <{} name=\"{}\" valueReference=\"{vr}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
        type_name(array.base_type),
        escape(array.name),
        escape(&translate(&first.description)),
        first.causality.name(),
        first.variability.name()
    );
    if let Some(initial) = first.initial {
        let _ = write!(xml, " initial=\"{}\"", initial.name());
    }
    if let Some(state) = derivative_of {
        let _ = write!(xml, " derivative=\"{state}\"");
    }
    write_unit_and_range(xml, first);
    if first.has_start() {
        let starts: Vec<String> = table.variables()[array.first..array.first + array.count]
            .iter()
            .map(|element| element.start_text(defaults))
            .collect();
        let _ = write!(xml, " start=\"{}\"", starts.join(" "));
    }
    let dimensions: &[usize] = match array.shape {
        Shape::Scalar => &[],
        Shape::Vector(n) => &[n][..],
        Shape::Matrix(rows, columns) => &[rows, columns][..],
    };
    if dimensions.is_empty() {
        xml.push_str("/>\n");
    } else {
        xml.push_str(">\n");
        for n in dimensions {
            let _ = writeln!(xml, "      <Dimension start=\"{n}\"/>");
        }
        let _ = writeln!(xml, "    </{}>", type_name(array.base_type));
    }
}

/// The value references of the knowns (inputs, and the continuous states of a Model
/// Exchange model) that some element of `unknown` depends on.
fn dependencies<M: Model>(
    interface: &Interface,
    table: &VariableTable<M>,
    unknown: &ArrayVariable,
) -> Vec<u32> {
    let variables = table.variables();
    interface
        .arrays
        .iter()
        .enumerate()
        .filter(|(_, known)| {
            variables[unknown.first..unknown.first + unknown.count]
                .iter()
                .any(|element| {
                    variables[known.first..known.first + known.count]
                        .iter()
                        .any(|k| is_known::<M>(k) && table.names(element, k))
                })
        })
        .map(|(index, _)| Interface::value_reference(index))
        .collect()
}

/// One `<Output>`, `<ContinuousStateDerivative>` or `<EventIndicator>` with its dependencies.
fn write_unknown<M: Model>(
    xml: &mut String,
    element: &str,
    index: usize,
    interface: &Interface,
    table: &VariableTable<M>,
) {
    let dependencies = dependencies(interface, table, &interface.arrays[index]);
    let listed: Vec<String> = dependencies.iter().map(u32::to_string).collect();
    let _ = write!(
        xml,
        "    <{element} valueReference=\"{}\" dependencies=\"{}\"",
        Interface::value_reference(index),
        listed.join(" ")
    );
    if !listed.is_empty() {
        let kinds = vec!["dependent"; listed.len()];
        let _ = write!(xml, " dependenciesKind=\"{}\"", kinds.join(" "));
    }
    xml.push_str("/>\n");
}

/// The attributes `<ModelExchange>` and `<CoSimulation>` share (fmi3InterfaceType).
fn interface_attributes<M: Model>() -> String {
    format!(
        "    modelIdentifier=\"{}\"\n    canBeInstantiatedOnlyOncePerProcess=\"false\"\n    \
canGetAndSetFMUState=\"true\"\n    canSerializeFMUState=\"true\"\n    providesDirectionalDerivatives=\"{}\"\n    \
providesAdjointDerivatives=\"false\"\n    providesPerElementDependencies=\"false\"\n",
        M::INFO.model_identifier,
        M::DIRECTIONAL_DERIVATIVE.is_some()
    )
}

/// The FMI 3.0 modelDescription of `M` and its instantiation token.
pub fn model_description<M: Model>(
    interface: &Interface,
    table: &VariableTable<M>,
) -> (String, String) {
    let defaults = M::new();
    let mut xml = String::with_capacity(32 * 1024);
    write_root_start::<M>(&mut xml, "3.0", "instantiationToken");
    xml.push_str(">\n");
    let interface_attributes = interface_attributes::<M>();
    if M::MODEL_EXCHANGE.is_some() {
        let _ = write!(
            xml,
            "  <ModelExchange\n{interface_attributes}    needsCompletedIntegratorStep=\"false\"\n    \
providesEvaluateDiscreteStates=\"false\"/>\n"
        );
    }
    let _ = write!(
        xml,
        "  <CoSimulation\n{interface_attributes}    canHandleVariableCommunicationStepSize=\"true\"\n    \
maxOutputDerivativeOrder=\"0\"\n    providesIntermediateUpdate=\"false\"\n    mightReturnEarlyFromDoStep=\"false\"\n    \
canReturnEarlyAfterIntermediateUpdate=\"false\"\n    hasEventMode=\"false\"\n    providesEvaluateDiscreteStates=\"false\"/>\n"
    );
    xml.push_str(&unit_definitions(table));
    xml.push_str(&log_categories_and_experiment::<M>(translate));

    xml.push_str("  <ModelVariables>\n");
    let _ = writeln!(
        xml,
        "    <Float64 name=\"time\" valueReference=\"{TIME_VALUE_REFERENCE}\" description=\"Simulation time\" \
causality=\"independent\" variability=\"continuous\"/>"
    );
    for (index, array) in interface.arrays.iter().enumerate() {
        // FMI 3.0, 2.4.7.4: a state derivative names its state by value reference.
        let derivative_of = M::MODEL_EXCHANGE
            .iter()
            .flat_map(|me| me.states)
            .find(|s| s.derivative == array.name)
            .and_then(|s| interface.value_reference_of(s.state));
        write_variable(
            &mut xml,
            Interface::value_reference(index),
            array,
            table,
            &defaults,
            derivative_of,
        );
    }
    xml.push_str("  </ModelVariables>\n");

    xml.push_str("  <ModelStructure>\n");
    // FMI 3.0, 2.4.8, in the schema's order: outputs, state derivatives, initial unknowns,
    // event indicators.
    let first = |array: &ArrayVariable| &table.variables()[array.first];
    for (index, array) in interface.arrays.iter().enumerate() {
        if first(array).causality == Causality::Output {
            write_unknown(&mut xml, "Output", index, interface, table);
        }
    }
    // In state-vector order.
    for state in M::MODEL_EXCHANGE.iter().flat_map(|me| me.states) {
        let index = interface
            .arrays
            .iter()
            .position(|a| a.name == state.derivative)
            .expect("every state has its derivative declared");
        write_unknown(
            &mut xml,
            "ContinuousStateDerivative",
            index,
            interface,
            table,
        );
    }
    // No dependencies listed, meaning "may depend on every known".
    for (index, array) in interface.arrays.iter().enumerate() {
        if is_initial_unknown::<M>(first(array)) {
            let _ = writeln!(
                xml,
                "    <InitialUnknown valueReference=\"{}\"/>",
                Interface::value_reference(index)
            );
        }
    }
    for (index, array) in interface.arrays.iter().enumerate() {
        if is_event_indicator::<M>(first(array)) {
            write_unknown(&mut xml, "EventIndicator", index, interface, table);
        }
    }
    xml.push_str("  </ModelStructure>\n");
    xml.push_str("</fmiModelDescription>\n");

    let token = fingerprint(&xml);
    let xml = fill_placeholders(&xml, &token);
    (xml, token)
}
