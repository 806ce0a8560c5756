//! Writes the FMI 3.0 `modelDescription.xml` from the same variable table as the FMI 2.0 one:
//! each declaration is one FMI 3.0 variable (an array with `<Dimension>`s where it has a
//! shape), and the instantiation token is the fingerprint of the text, as the GUID is.

use std::fmt::Write;

use super::vocabulary::translate;
use super::{ArrayVariable, Interface, TIME_VALUE_REFERENCE};
use crate::model::Model;
use crate::model_description::{
    GUID_PLACEHOLDER, escape, fingerprint, log_categories_and_experiment, unit_definitions,
    write_root_start, write_unit_and_range,
};
use crate::variables::{BaseType, Causality, Initial, Shape, VariableTable};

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

/// The value references of the inputs that some element of `output` depends on.
fn dependencies<M>(
    interface: &Interface,
    table: &VariableTable<M>,
    output: &ArrayVariable,
) -> Vec<u32> {
    let variables = table.variables();
    interface
        .arrays
        .iter()
        .enumerate()
        .filter(|(_, input)| {
            variables[output.first..output.first + output.count]
                .iter()
                .any(|element| {
                    variables[input.first..input.first + input.count]
                        .iter()
                        .any(|input_element| table.depends_on(element, input_element))
                })
        })
        .map(|(index, _)| Interface::value_reference(index))
        .collect()
}

/// The FMI 3.0 modelDescription of `M` and its instantiation token.
pub fn model_description<M: Model>(
    interface: &Interface,
    table: &VariableTable<M>,
) -> (String, String) {
    let info = M::INFO;
    let defaults = M::new();
    let mut xml = String::with_capacity(32 * 1024);
    write_root_start::<M>(&mut xml, "3.0", "instantiationToken");
    xml.push_str(">\n");
    let _ = write!(
        xml,
        "  <CoSimulation\n    modelIdentifier=\"{}\"\n    canBeInstantiatedOnlyOncePerProcess=\"false\"\n    \
canGetAndSetFMUState=\"true\"\n    canSerializeFMUState=\"true\"\n    providesDirectionalDerivatives=\"false\"\n    \
providesAdjointDerivatives=\"false\"\n    providesPerElementDependencies=\"false\"\n    \
canHandleVariableCommunicationStepSize=\"true\"\n    maxOutputDerivativeOrder=\"0\"\n    \
providesIntermediateUpdate=\"false\"\n    mightReturnEarlyFromDoStep=\"false\"\n    \
canReturnEarlyAfterIntermediateUpdate=\"false\"\n    hasEventMode=\"false\"\n    providesEvaluateDiscreteStates=\"false\"/>\n",
        info.model_identifier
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
        write_variable(
            &mut xml,
            Interface::value_reference(index),
            array,
            table,
            &defaults,
        );
    }
    xml.push_str("  </ModelVariables>\n");

    xml.push_str("  <ModelStructure>\n");
    let causality = |array: &ArrayVariable| table.variables()[array.first].causality;
    for (index, array) in interface.arrays.iter().enumerate() {
        if causality(array) != Causality::Output {
            continue;
        }
        let dependencies = dependencies(interface, table, array);
        let listed: Vec<String> = dependencies.iter().map(u32::to_string).collect();
        let _ = write!(
            xml,
            "    <Output valueReference=\"{}\" dependencies=\"{}\"",
            Interface::value_reference(index),
            listed.join(" ")
        );
        if !listed.is_empty() {
            let kinds = vec!["dependent"; listed.len()];
            let _ = write!(xml, " dependenciesKind=\"{}\"", kinds.join(" "));
        }
        xml.push_str("/>\n");
    }
    // FMI 3.0, 2.4.8: outputs with initial calculated and calculated parameters; no
    // dependencies listed, meaning "may depend on every known".
    for (index, array) in interface.arrays.iter().enumerate() {
        let first = &table.variables()[array.first];
        if (first.causality == Causality::Output && first.initial == Some(Initial::Calculated))
            || first.causality == Causality::CalculatedParameter
        {
            let _ = writeln!(
                xml,
                "    <InitialUnknown valueReference=\"{}\"/>",
                Interface::value_reference(index)
            );
        }
    }
    xml.push_str("  </ModelStructure>\n");
    xml.push_str("</fmiModelDescription>\n");

    let token = fingerprint(&xml);
    let xml = xml.replacen(GUID_PLACEHOLDER, &token, 1);
    (xml, token)
}
