//! What the FMI 2.0 and FMI 3.0 modelDescription writers share: units, escaping, the
//! `<ModelStructure>` predicates, the check of a variable table, and the fingerprint that
//! is the GUID (FMI 2.0) or the instantiation token (FMI 3.0): a fingerprint of the
//! interface, so any change to it gives a new one.

use std::fmt::Write;
use std::hash::Hasher;

use fnv::FnvHasher;

use super::logging::Category;
use super::model::Model;
use super::variables::{
    Access, Causality, Dependencies, Initial, Input, Variable, VariableTable, format_real,
};
use super::words::Words;

/// SI base-unit exponents `(kg, m, s, rad)` of every unit an FMU of this layer may use.
const UNITS: &[(&str, [i32; 4])] = &[
    ("kg", [1, 0, 0, 0]),
    ("m", [0, 1, 0, 0]),
    ("s", [0, 0, 1, 0]),
    ("rad", [0, 0, 0, 1]),
    ("1/s", [0, 0, -1, 0]),
    ("1/s2", [0, 0, -2, 0]),
    ("m/s", [0, 1, -1, 0]),
    ("m/s2", [0, 1, -2, 0]),
    ("rad/s", [0, 0, -1, 1]),
    ("rad/s2", [0, 0, -2, 1]),
    ("N", [1, 1, -2, 0]),
    ("N.m", [1, 2, -2, 0]),
    ("N/m", [1, 0, -2, 0]),
    ("N.s/m", [1, 0, -1, 0]),
    ("N.m.s", [1, 2, -1, 0]),
    ("kg.m2", [1, 2, 0, 0]),
];

/// Display units `(unit, display unit, factor)`: a value `x` in `unit` is shown as
/// `factor * x` in the display unit (FMI 2.0, 2.2.2).
const DISPLAY_UNITS: &[(&str, &str, f64)] = &[("rad", "deg", 180.0 / std::f64::consts::PI)];

/// Whether the layer knows how to declare `unit` in `<UnitDefinitions>`.
pub fn is_known_unit(unit: &str) -> bool {
    UNITS.iter().any(|(name, _)| *name == unit)
}

fn display_factor(unit: &str, display_unit: &str) -> Option<f64> {
    DISPLAY_UNITS
        .iter()
        .find(|(u, d, _)| *u == unit && *d == display_unit)
        .map(|(_, _, factor)| *factor)
}

/// Escapes text for an XML attribute value.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            _ => out.push(c),
        }
    }
    out
}

/// Stands for the GUID in the text that is fingerprinted.
pub const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// FNV-1a, 64 bit, from a chosen offset basis.
fn fnv1a(bytes: &[u8], basis: u64) -> u64 {
    let mut hasher = FnvHasher::with_key(basis);
    hasher.write(bytes);
    hasher.finish()
}

/// A 128-bit fingerprint of `text`, written as a GUID.
pub fn fingerprint(text: &str) -> String {
    let a = fnv1a(text.as_bytes(), 0xCBF2_9CE4_8422_2325);
    let b = fnv1a(text.as_bytes(), 0x6C62_272E_07BB_0142);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xFFFF,
        a & 0xFFFF,
        b >> 48,
        b & 0xFFFF_FFFF_FFFF
    )
}

/// The generating tool, as written into the XML.
pub const GENERATION_TOOL: &str = concat!("quadtool-fmu ", env!("CARGO_PKG_VERSION"));

/// Fingerprints a modelDescription written with the placeholders, then fills them in: the
/// finished text and its GUID (FMI 2.0) or instantiation token (FMI 3.0).
pub(crate) fn seal(xml: &str) -> (String, String) {
    let guid = fingerprint(xml);
    (fill_placeholders(xml, &guid), guid)
}

/// Stands for the release attributes in the text that is fingerprinted, so that the GUID
/// depends on the interface only, not on the generating tool, the version or the licence.
const RELEASE_PLACEHOLDER: &str = "{release}";

/// The attributes of `<fmiModelDescription>` that describe a release of an FMU rather than
/// its interface; the packager (fmu-build) chooses them.
pub struct Release<'a> {
    pub version: &'a str,
    /// `copyright` and `license`; left out when empty.
    pub copyright: &'a str,
    pub license: &'a str,
}

/// What the writers put in: the layer's own version, no licence.
pub const UNRELEASED: Release<'static> = Release {
    version: env!("CARGO_PKG_VERSION"),
    copyright: "",
    license: "",
};

fn release_attributes(release: &Release) -> String {
    let mut text = format!(
        "generationTool=\"{GENERATION_TOOL}\"\n  version=\"{}\"",
        escape(release.version)
    );
    for (name, value) in [
        ("copyright", release.copyright),
        ("license", release.license),
    ] {
        if !value.is_empty() {
            let _ = write!(text, "\n  {name}=\"{}\"", escape(value));
        }
    }
    text
}

/// `xml` (as written by either writer) with the attributes of `release`; the GUID or
/// instantiationToken stays.
pub fn with_release(xml: &str, release: &Release) -> String {
    xml.replacen(
        &release_attributes(&UNRELEASED),
        &release_attributes(release),
        1,
    )
}

/// The fingerprinted `xml` with its GUID and release attributes filled in.
pub(crate) fn fill_placeholders(xml: &str, guid: &str) -> String {
    xml.replacen(GUID_PLACEHOLDER, guid, 1).replacen(
        RELEASE_PLACEHOLDER,
        &release_attributes(&UNRELEASED),
        1,
    )
}

/// The text of `xml` that its GUID (or instantiationToken) `guid` is the fingerprint of:
/// the release attributes, whatever they are, and the GUID put back as placeholders.
pub fn fingerprinted_text(xml: &str, guid: &str) -> String {
    let start = xml.find("generationTool=").unwrap_or(0);
    let end = xml[start..]
        .find("variableNamingConvention=")
        .map_or(start, |at| start + at - "\n  ".len());
    format!("{}{RELEASE_PLACEHOLDER}{}", &xml[..start], &xml[end..]).replacen(
        guid,
        GUID_PLACEHOLDER,
        1,
    )
}

/// The continuous states of `M` and their derivatives, as value-reference indices:
/// `(state, derivative)` pairs, element by element, in state-vector order.
pub fn state_derivative_pairs<M: Model>(table: &VariableTable<M>) -> Vec<(usize, usize)> {
    let variables = table.variables();
    let index = |declared: &str, element: usize| {
        variables
            .iter()
            .position(|v| v.declared_name == declared && v.element == element)
    };
    let mut pairs = Vec::new();
    for state in M::MODEL_EXCHANGE.iter().flat_map(|me| me.states) {
        for (i, v) in variables.iter().enumerate() {
            if v.declared_name == state.state {
                let derivative = index(state.derivative, v.element).unwrap_or_else(|| {
                    panic!(
                        "{}: no derivative {} element {}",
                        v.name, state.derivative, v.element
                    )
                });
                pairs.push((i, derivative));
            }
        }
    }
    pairs
}

/// A known of `<ModelStructure>`: an input, or a continuous state of a Model Exchange model.
pub(crate) fn is_known<M: Model>(variable: &Variable<M>) -> bool {
    variable.causality == Causality::Input
        || M::MODEL_EXCHANGE
            .iter()
            .flat_map(|me| me.states)
            .any(|s| s.state == variable.declared_name)
}

pub(crate) fn is_state_derivative<M: Model>(variable: &Variable<M>) -> bool {
    M::MODEL_EXCHANGE
        .iter()
        .flat_map(|me| me.states)
        .any(|s| s.derivative == variable.declared_name)
}

/// An element of the event indicators of a Model Exchange model.
pub(crate) fn is_event_indicator<M: Model>(variable: &Variable<M>) -> bool {
    M::MODEL_EXCHANGE.is_some_and(|me| me.event_indicators == variable.declared_name)
}

/// FMI 2.0, 2.2.8 and FMI 3.0, 2.4.8: outputs with initial calculated (approx is never
/// declared), calculated parameters, and under Model Exchange the state derivatives and the
/// states with initial calculated.
pub(crate) fn is_initial_unknown<M: Model>(v: &Variable<M>) -> bool {
    (v.causality == Causality::Output && v.initial == Some(Initial::Calculated))
        || v.causality == Causality::CalculatedParameter
        || is_state_derivative::<M>(v)
        || (is_state::<M>(v) && v.initial != Some(Initial::Exact))
}

fn is_state<M: Model>(variable: &Variable<M>) -> bool {
    variable.causality != Causality::Input && is_known::<M>(variable)
}

/// The `unit`, `displayUnit`, `min` and `max` attributes, in this order, where declared;
/// the same in the FMI 2.0 and FMI 3.0 modelDescription.
pub(crate) fn write_unit_and_range<M>(xml: &mut String, variable: &Variable<M>) {
    if let Some(unit) = variable.unit {
        let _ = write!(xml, " unit=\"{}\"", escape(unit));
    }
    if let Some(display_unit) = variable.display_unit {
        let _ = write!(xml, " displayUnit=\"{}\"", escape(display_unit));
    }
    if let Some(min) = variable.min {
        let _ = write!(xml, " min=\"{}\"", format_real(min));
    }
    if let Some(max) = variable.max {
        let _ = write!(xml, " max=\"{}\"", format_real(max));
    }
}

/// `<UnitDefinitions>` of every unit the table uses, with their display units (the same in
/// FMI 2.0 and 3.0).
pub(crate) fn unit_definitions<M>(table: &VariableTable<M>) -> String {
    let mut xml = String::new();
    let mut units: Vec<&str> = table.variables().iter().filter_map(|v| v.unit).collect();
    units.sort_unstable();
    units.dedup();
    xml.push_str("  <UnitDefinitions>\n");
    for unit in units {
        let (_, [kg, m, s, rad]) = UNITS
            .iter()
            .find(|(name, _)| *name == unit)
            .unwrap_or_else(|| panic!("unit {unit:?} is not in the export layer's unit table"));
        let _ = write!(xml, "    <Unit name=\"{}\">\n      <BaseUnit", escape(unit));
        for (exponent, symbol) in [(kg, "kg"), (m, "m"), (s, "s"), (rad, "rad")] {
            if *exponent != 0 {
                let _ = write!(xml, " {symbol}=\"{exponent}\"");
            }
        }
        xml.push_str("/>\n");
        let mut display_units: Vec<&str> = table
            .variables()
            .iter()
            .filter(|v| v.unit == Some(unit))
            .filter_map(|v| v.display_unit)
            .collect();
        display_units.sort_unstable();
        display_units.dedup();
        for display_unit in display_units {
            let factor = display_factor(unit, display_unit).unwrap_or_else(|| {
                panic!("{display_unit:?} is not a display unit of {unit:?} in the export layer's unit table")
            });
            let _ = writeln!(
                xml,
                "      <DisplayUnit name=\"{}\" factor=\"{}\"/>",
                escape(display_unit),
                format_real(factor)
            );
        }
        xml.push_str("    </Unit>\n");
    }
    xml.push_str("  </UnitDefinitions>\n");
    xml
}

/// `<LogCategories>` and `<DefaultExperiment>` (the same elements in FMI 2.0 and 3.0), the
/// categories described in the front end's `words`.
pub(crate) fn log_categories_and_experiment<M: Model>(words: &Words) -> String {
    let mut xml = String::from("  <LogCategories>\n");
    for category in Category::ALL {
        let _ = writeln!(
            xml,
            "    <Category name=\"{}\" description=\"{}\"/>",
            category.name(),
            escape(&category.description(words))
        );
    }
    xml.push_str("  </LogCategories>\n");
    let experiment = M::INFO.default_experiment;
    let _ = writeln!(
        xml,
        "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
        format_real(experiment.start_time),
        format_real(experiment.stop_time),
        format_real(experiment.step_size)
    );
    xml
}

/// The XML declaration and the `<fmiModelDescription` attributes both FMI versions
/// share, up to `variableNamingConvention`; `token` names the instantiation token's
/// attribute (`guid` in FMI 2.0, `instantiationToken` in FMI 3.0).
pub(crate) fn write_root_start<M: Model>(xml: &mut String, fmi_version: &str, token: &str) {
    let info = M::INFO;
    let _ = write!(
        xml,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
<fmiModelDescription\n  fmiVersion=\"{fmi_version}\"\n  modelName=\"{id}\"\n  {token}=\"{GUID_PLACEHOLDER}\"\n  description=\"{}\"\n  \
{RELEASE_PLACEHOLDER}\n  variableNamingConvention=\"structured\"",
        escape(info.description),
        id = info.model_identifier,
    );
}

/// Checks the table against FMI's rules that the builder cannot enforce by construction.
pub fn check_table<M: Model>(table: &VariableTable<M>) -> Result<(), String> {
    let defaults = M::new();
    if let Some(me) = M::MODEL_EXCHANGE {
        let mut indicators = table
            .variables()
            .iter()
            .filter(|v| is_event_indicator::<M>(v));
        if indicators.clone().next().is_none()
            || !indicators.all(|v| matches!(v.access, Access::Real { .. }))
        {
            return Err(format!(
                "the event indicators {:?} must be a declared Real variable",
                me.event_indicators
            ));
        }
    }
    for variable in table.variables() {
        if let Some(display_unit) = variable.display_unit
            && variable
                .unit
                .is_none_or(|unit| display_factor(unit, display_unit).is_none())
        {
            return Err(format!(
                "{}: display unit {display_unit:?} is not a display unit of its unit {:?} in the export layer's unit table",
                variable.name, variable.unit
            ));
        }
        check_range(variable, &defaults)?;
        check_dependencies(table, variable)?;
        if let Some(unit) = variable.unit
            && !is_known_unit(unit)
        {
            return Err(format!(
                "{}: unit {unit:?} is not in the export layer's unit table",
                variable.name
            ));
        }
        if variable.description.is_empty() {
            return Err(format!(
                "{}: every variable needs a description",
                variable.name
            ));
        }
        if !matches!(variable.access, Access::Real { .. }) && variable.unit.is_some() {
            return Err(format!(
                "{}: only Real variables carry a unit",
                variable.name
            ));
        }
    }
    Ok(())
}

/// `min <= start <= max`, on Reals and Integers only.
fn check_range<M>(variable: &Variable<M>, defaults: &M) -> Result<(), String> {
    if variable.min.is_none() && variable.max.is_none() {
        return Ok(());
    }
    let start = match variable.access {
        Access::Real { get, .. } => get(defaults, variable.element),
        Access::Integer { get, .. } => f64::from(get(defaults)),
        Access::Boolean { .. } => {
            return Err(format!("{}: a Boolean has no min or max", variable.name));
        }
    };
    let (min, max) = (
        variable.min.unwrap_or(f64::NEG_INFINITY),
        variable.max.unwrap_or(f64::INFINITY),
    );
    if min.is_nan() || max.is_nan() || min > max {
        return Err(format!("{}: min {min} is above max {max}", variable.name));
    }
    if variable.has_start() && !(min..=max).contains(&start) {
        return Err(format!(
            "{}: the start value {start} is outside min {min} .. max {max}",
            variable.name
        ));
    }
    Ok(())
}

/// Every input an output's dependencies name is an input of the table, and a per-element
/// list has one entry per element.
fn check_dependencies<M: Model>(
    table: &VariableTable<M>,
    output: &Variable<M>,
) -> Result<(), String> {
    fn named_inputs<M: Model>(
        table: &VariableTable<M>,
        output: &Variable<M>,
        dependencies: Dependencies,
    ) -> Result<(), String> {
        match dependencies {
            Dependencies::None | Dependencies::AllInputs => Ok(()),
            Dependencies::PerElement(elements)
                if elements.len() != output.shape.element_count() =>
            {
                Err(format!(
                    "{}: {} per-element dependencies for {} elements",
                    output.name,
                    elements.len(),
                    output.shape.element_count()
                ))
            }
            Dependencies::PerElement(elements) => elements
                .iter()
                .try_for_each(|d| named_inputs(table, output, *d)),
            Dependencies::Inputs(inputs) => inputs.iter().try_for_each(|input| {
                let name = input.declared_name();
                let found = table.variables().iter().any(|v| {
                    is_known::<M>(v)
                        && match input {
                            Input::Element(_) => v.name == name,
                            _ => v.declared_name == name,
                        }
                });
                if found {
                    Ok(())
                } else {
                    Err(format!(
                        "{}: depends on {name}, which is neither an input nor a continuous state",
                        output.name
                    ))
                }
            }),
        }
    }
    if output.causality != Causality::Output
        && !is_state_derivative::<M>(output)
        && !is_event_indicator::<M>(output)
        && output.dependencies != Dependencies::AllInputs
    {
        return Err(format!(
            "{}: only outputs, state derivatives and event indicators declare dependencies",
            output.name
        ));
    }
    named_inputs(table, output, output.dependencies)
}
