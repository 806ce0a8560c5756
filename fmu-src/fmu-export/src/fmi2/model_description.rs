//! Writes the FMI 2.0 `modelDescription.xml` from a model's variable table: one
//! `<ScalarVariable>` per table entry, its value reference the entry's index, and the GUID
//! the fingerprint of the text.

use std::fmt::Write;

use crate::core::description::{
    escape, is_initial_unknown, is_known, log_categories_and_experiment, seal,
    state_derivative_pairs, unit_definitions, write_root_start, write_unit_and_range,
};
use crate::core::model::{Model, event_indicator_count};
use crate::core::variables::{Causality, Variable, VariableTable};

/// The modelDescription.xml of `M` and its GUID.
pub struct ModelDescription {
    pub xml: String,
    pub guid: String,
}

fn write_variable<M>(
    xml: &mut String,
    vr: usize,
    variable: &Variable<M>,
    defaults: &M,
    derivative_of: Option<usize>,
) {
    let _ = write!(
        xml,
        "    <ScalarVariable name=\"{}\" valueReference=\"{vr}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
        escape(&variable.name),
        escape(&variable.description),
        variable.causality.name(),
        variable.variability.name()
    );
    if let Some(initial) = variable.initial {
        let _ = write!(xml, " initial=\"{}\"", initial.name());
    }
    xml.push_str(">\n      <");
    xml.push_str(variable.base_type().name());
    if let Some(state) = derivative_of {
        let _ = write!(xml, " derivative=\"{}\"", state + 1);
    }
    write_unit_and_range(xml, variable);
    if variable.has_start() {
        let _ = write!(xml, " start=\"{}\"", variable.start_text(defaults));
    }
    xml.push_str("/>\n    </ScalarVariable>\n");
}

/// One list of `<ModelStructure>`; an empty one is left out.
fn write_unknowns<M: Model>(
    xml: &mut String,
    table: &VariableTable<M>,
    list: &str,
    indices: &[usize],
    with_dependencies: bool,
) {
    if indices.is_empty() {
        return;
    }
    let _ = writeln!(xml, "    <{list}>");
    for &index in indices {
        write_unknown(xml, table, index, with_dependencies);
    }
    let _ = writeln!(xml, "    </{list}>");
}

fn write_unknown<M: Model>(
    xml: &mut String,
    table: &VariableTable<M>,
    index: usize,
    with_dependencies: bool,
) {
    let _ = write!(xml, "      <Unknown index=\"{}\"", index + 1);
    if with_dependencies {
        let output = &table.variables()[index];
        let dependencies: Vec<String> = table
            .variables()
            .iter()
            .enumerate()
            .filter(|(_, known)| is_known::<M>(known) && table.names(output, known))
            .map(|(i, _)| (i + 1).to_string())
            .collect();
        let _ = write!(xml, " dependencies=\"{}\"", dependencies.join(" "));
        if !dependencies.is_empty() {
            let kinds = vec!["dependent"; dependencies.len()];
            let _ = write!(xml, " dependenciesKind=\"{}\"", kinds.join(" "));
        }
    }
    xml.push_str("/>\n");
}

/// Writes the modelDescription of `M` from its variable table.
pub fn model_description<M: Model>(table: &VariableTable<M>) -> ModelDescription {
    let info = M::INFO;
    let defaults = M::new();
    let mut xml = String::with_capacity(64 * 1024);
    write_root_start::<M>(&mut xml, "2.0", "guid");
    let _ = writeln!(
        xml,
        "\n  numberOfEventIndicators=\"{}\">",
        event_indicator_count(table),
    );
    let provides_directional_derivative = M::DIRECTIONAL_DERIVATIVE.is_some();
    if M::MODEL_EXCHANGE.is_some() {
        let _ = write!(
            xml,
            "  <ModelExchange\n    modelIdentifier=\"{}\"\n    completedIntegratorStepNotNeeded=\"true\"\n    \
canBeInstantiatedOnlyOncePerProcess=\"false\"\n    canNotUseMemoryManagementFunctions=\"true\"\n    \
canGetAndSetFMUstate=\"true\"\n    canSerializeFMUstate=\"true\"\n    providesDirectionalDerivative=\"{provides_directional_derivative}\"/>\n",
            info.model_identifier
        );
    }
    let _ = write!(
        xml,
        "  <CoSimulation\n    modelIdentifier=\"{}\"\n    canHandleVariableCommunicationStepSize=\"true\"\n    \
canInterpolateInputs=\"false\"\n    maxOutputDerivativeOrder=\"0\"\n    canRunAsynchronuously=\"false\"\n    \
canBeInstantiatedOnlyOncePerProcess=\"false\"\n    canNotUseMemoryManagementFunctions=\"true\"\n    \
canGetAndSetFMUstate=\"true\"\n    canSerializeFMUstate=\"true\"\n    providesDirectionalDerivative=\"{provides_directional_derivative}\"/>\n",
        info.model_identifier
    );

    xml.push_str(&unit_definitions(table));

    xml.push_str(&log_categories_and_experiment::<M>(&super::WORDS));

    let pairs = state_derivative_pairs(table);
    xml.push_str("  <ModelVariables>\n");
    for (vr, variable) in table.variables().iter().enumerate() {
        let _ = writeln!(xml, "    <!-- {} -->", vr + 1);
        let derivative_of = pairs.iter().find(|(_, d)| *d == vr).map(|(s, _)| *s);
        write_variable(&mut xml, vr, variable, &defaults, derivative_of);
    }
    xml.push_str("  </ModelVariables>\n");

    xml.push_str("  <ModelStructure>\n");
    let outputs: Vec<usize> = (0..table.len())
        .filter(|&i| table.variables()[i].causality == Causality::Output)
        .collect();
    write_unknowns(&mut xml, table, "Outputs", &outputs, true);
    let derivatives: Vec<usize> = pairs.iter().map(|&(_, derivative)| derivative).collect();
    write_unknowns(&mut xml, table, "Derivatives", &derivatives, true);
    // Their dependencies are left out, meaning "may depend on every known".
    let initial_unknowns: Vec<usize> = (0..table.len())
        .filter(|&i| is_initial_unknown::<M>(&table.variables()[i]))
        .collect();
    write_unknowns(&mut xml, table, "InitialUnknowns", &initial_unknowns, false);
    xml.push_str("  </ModelStructure>\n");
    xml.push_str("</fmiModelDescription>\n");

    let (xml, guid) = seal(&xml);
    ModelDescription { xml, guid }
}
