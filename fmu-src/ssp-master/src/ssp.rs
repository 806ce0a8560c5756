//! What the master reads from an SSP file (SSP 1.0): the components and their FMUs, the
//! component ParameterBindings (SSV files), the connections, the output connectors and the
//! fixed step (the OSP `FixedStepAlgorithm`'s `baseStepSize`, which libcosim reads).

use std::io::{Cursor, Read};
use std::path::Path;

use crate::Error;

const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// The FMI types a connector or a bound value has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
}

impl Type {
    fn from_tag(tag: &str) -> Option<Type> {
        match tag {
            "Real" => Some(Type::Real),
            "Integer" => Some(Type::Integer),
            "Boolean" => Some(Type::Boolean),
            _ => None,
        }
    }
}

/// One bound start value of a component (`ssv:Parameter`).
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    pub name: String,
    pub value: Value,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

pub struct Component {
    pub name: String,
    /// The FMU file's bytes, from the SSP.
    pub fmu: Vec<u8>,
    pub bindings: Vec<Binding>,
    /// The output connectors, in SSD order.
    pub outputs: Vec<(String, Type)>,
}

/// `startElement.startConnector -> endElement.endConnector`, by component index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    pub from: (usize, String),
    pub to: (usize, String),
}

pub struct System {
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    /// The communication step, s.
    pub step_size: f64,
    /// The DefaultExperiment's stop time, s.
    pub stop_time: f64,
}

fn attribute<'a>(node: roxmltree::Node<'a, '_>, name: &str) -> Result<&'a str, Error> {
    node.attribute(name).ok_or_else(|| {
        Error::Ssp(format!(
            "<{}> has no attribute {name}",
            node.tag_name().name()
        ))
    })
}

fn children<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    namespace: &'static str,
    name: &'static str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    node.children()
        .filter(move |c| c.tag_name().namespace() == Some(namespace) && c.tag_name().name() == name)
}

fn child<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    namespace: &'static str,
    name: &'static str,
) -> Result<roxmltree::Node<'a, 'i>, Error> {
    children(node, namespace, name)
        .next()
        .ok_or_else(|| Error::Ssp(format!("<{}> has no <{name}>", node.tag_name().name())))
}

fn number(text: &str, what: &str) -> Result<f64, Error> {
    text.parse()
        .map_err(|_| Error::Ssp(format!("{what}: {text:?} is not a number")))
}

fn file(archive: &mut zip::ZipArchive<Cursor<Vec<u8>>>, name: &str) -> Result<Vec<u8>, Error> {
    let mut entry = archive
        .by_name(name)
        .map_err(|e| Error::Ssp(format!("{name} in the SSP: {e}")))?;
    let mut bytes = Vec::new();
    entry.read_to_end(&mut bytes)?;
    Ok(bytes)
}

fn text(bytes: Vec<u8>, name: &str) -> Result<String, Error> {
    String::from_utf8(bytes).map_err(|_| Error::Ssp(format!("{name} is not UTF-8")))
}

/// The values of one SSV file.
fn parameter_values(xml: &str, name: &str) -> Result<Vec<Binding>, Error> {
    let document =
        roxmltree::Document::parse(xml).map_err(|e| Error::Ssp(format!("{name}: {e}")))?;
    let mut values = Vec::new();
    for p in children(
        child(document.root_element(), SSV, "Parameters")?,
        SSV,
        "Parameter",
    ) {
        let typed = p
            .children()
            .find(|c| c.is_element())
            .ok_or_else(|| Error::Ssp(format!("{name}: a Parameter without a value")))?;
        let raw = attribute(typed, "value")?;
        let what = format!("{name}: {}", attribute(p, "name")?);
        let value = match Type::from_tag(typed.tag_name().name()) {
            Some(Type::Real) => Value::Real(number(raw, &what)?),
            Some(Type::Integer) => Value::Integer(
                raw.parse()
                    .map_err(|_| Error::Ssp(format!("{what}: {raw:?} is not an Integer")))?,
            ),
            Some(Type::Boolean) => Value::Boolean(matches!(raw, "true" | "1")),
            None => {
                return Err(Error::Ssp(format!(
                    "{what}: type {} is not supported",
                    typed.tag_name().name()
                )));
            }
        };
        values.push(Binding {
            name: attribute(p, "name")?.to_owned(),
            value,
        });
    }
    Ok(values)
}

/// Reads the SSP file at `path`.
pub fn read(path: &Path) -> Result<System, Error> {
    let mut archive = zip::ZipArchive::new(Cursor::new(std::fs::read(path)?))
        .map_err(|e| Error::Ssp(format!("{}: {e}", path.display())))?;
    let ssd = text(
        file(&mut archive, "SystemStructure.ssd")?,
        "SystemStructure.ssd",
    )?;
    let document = roxmltree::Document::parse(&ssd)
        .map_err(|e| Error::Ssp(format!("SystemStructure.ssd: {e}")))?;
    let root = document.root_element();
    let system = child(root, SSD, "System")?;
    let mut components = Vec::new();
    for c in children(child(system, SSD, "Elements")?, SSD, "Component") {
        let name = attribute(c, "name")?.to_owned();
        let mut outputs = Vec::new();
        if let Some(connectors) = children(c, SSD, "Connectors").next() {
            for connector in children(connectors, SSD, "Connector") {
                if connector.attribute("kind") == Some("output") {
                    let typed = connector
                        .children()
                        .find(|t| t.is_element() && t.tag_name().namespace() == Some(SSC))
                        .and_then(|t| Type::from_tag(t.tag_name().name()))
                        .ok_or_else(|| {
                            Error::Ssp(format!(
                                "{name}.{}: an output of an unsupported type",
                                attribute(connector, "name").unwrap_or("?")
                            ))
                        })?;
                    outputs.push((attribute(connector, "name")?.to_owned(), typed));
                }
            }
        }
        let mut bindings = Vec::new();
        for b in
            children(c, SSD, "ParameterBindings").flat_map(|p| children(p, SSD, "ParameterBinding"))
        {
            let source = attribute(b, "source")?;
            bindings.extend(parameter_values(
                &text(file(&mut archive, source)?, source)?,
                source,
            )?);
        }
        let fmu = file(&mut archive, attribute(c, "source")?)?;
        components.push(Component {
            name,
            fmu,
            bindings,
            outputs,
        });
    }
    let index = |name: &str| {
        components
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| Error::Ssp(format!("a connection names no component {name:?}")))
    };
    let mut connections = Vec::new();
    if let Some(list) = children(system, SSD, "Connections").next() {
        for c in children(list, SSD, "Connection") {
            connections.push(Connection {
                from: (
                    index(attribute(c, "startElement")?)?,
                    attribute(c, "startConnector")?.to_owned(),
                ),
                to: (
                    index(attribute(c, "endElement")?)?,
                    attribute(c, "endConnector")?.to_owned(),
                ),
            });
        }
    }
    let experiment = child(root, SSD, "DefaultExperiment")?;
    let step = experiment
        .descendants()
        .find(|n| {
            n.tag_name().namespace() == Some(OSP) && n.tag_name().name() == "FixedStepAlgorithm"
        })
        .ok_or_else(|| Error::Ssp("no osp:FixedStepAlgorithm in the DefaultExperiment".into()))?;
    Ok(System {
        name: attribute(root, "name")?.to_owned(),
        components,
        connections,
        step_size: number(attribute(step, "baseStepSize")?, "baseStepSize")?,
        stop_time: number(attribute(experiment, "stopTime")?, "stopTime")?,
    })
}
