//! The part of a modelDescription.xml an importer needs: identity and the variable table.

use std::path::Path;

/// Declares an FMI 2.0 enumeration and `NAMES`, each variant's spelling in the XML (2.2.7).
macro_rules! xml_enum {
    ($enum:ident { $($variant:ident = $name:literal),+ $(,)? }) => {
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $enum {
            $($variant),+
        }

        impl $enum {
            const NAMES: &[(&str, Self)] = &[$(($name, Self::$variant)),+];
        }
    };
}

xml_enum!(BaseType { Real = "Real", Integer = "Integer", Boolean = "Boolean", String = "String",
    Enumeration = "Enumeration" });
xml_enum!(Causality { Parameter = "parameter", CalculatedParameter = "calculatedParameter",
    Input = "input", Output = "output", Local = "local", Independent = "independent" });
xml_enum!(Variability { Constant = "constant", Fixed = "fixed", Tunable = "tunable",
    Discrete = "discrete", Continuous = "continuous" });
xml_enum!(Initial { Exact = "exact", Approx = "approx", Calculated = "calculated" });

/// The value `text` names in `table`, or `text` back as the error.
fn named<'t, T: Copy>(table: &[(&str, T)], text: &'t str) -> Result<T, &'t str> {
    table
        .iter()
        .find(|(n, _)| *n == text)
        .map(|&(_, value)| value)
        .ok_or(text)
}

#[derive(Clone, Debug, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub base_type: BaseType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    /// The `start` attribute as written.
    pub start: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl ScalarVariable {
    pub fn start_real(&self) -> Option<f64> {
        self.start.as_deref().and_then(|s| s.parse().ok())
    }

    /// Whether FMI 2.0 (2.2.7, 4.2.4) lets an importer set this variable before
    /// `fmi2ExitInitializationMode` (`before_init`) or after it.
    pub fn settable(&self, before_init: bool) -> bool {
        if self.variability == Variability::Constant {
            return false;
        }
        match self.causality {
            Causality::Input => true,
            Causality::Parameter => before_init || self.variability == Variability::Tunable,
            _ => before_init && self.initial == Some(Initial::Exact),
        }
    }
}

#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub model_name: String,
    pub model_identifier: String,
    pub guid: String,
    pub default_step_size: Option<f64>,
    pub variables: Vec<ScalarVariable>,
    /// Whether it declares `<ModelExchange>` besides `<CoSimulation>`.
    pub model_exchange: bool,
    /// `providesDirectionalDerivative` of `<CoSimulation>`.
    pub provides_directional_derivative: bool,
    /// The value references of the continuous states (the `derivative` attributes' targets).
    pub states: Vec<u32>,
    /// The value references of the state derivatives (the variables with a `derivative`
    /// attribute), in the order of `states`.
    pub derivatives: Vec<u32>,
    /// `numberOfEventIndicators`.
    pub event_indicators: usize,
}

fn attribute<'a>(node: roxmltree::Node<'a, '_>, name: &str) -> Result<&'a str, String> {
    node.attribute(name)
        .ok_or_else(|| format!("<{}> has no {name}", node.tag_name().name()))
}

impl ModelDescription {
    pub fn from_file(path: &Path) -> Result<ModelDescription, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    pub fn parse(text: &str) -> Result<ModelDescription, String> {
        let document = roxmltree::Document::parse(text).map_err(|e| e.to_string())?;
        let root = document.root_element();
        let co_simulation = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .ok_or("no <CoSimulation>: not a Co-Simulation FMU")?;
        let default_step_size = root
            .children()
            .find(|n| n.has_tag_name("DefaultExperiment"))
            .and_then(|n| n.attribute("stepSize"))
            .and_then(|s| s.parse().ok());
        let mut variables = Vec::new();
        let mut derivative_of: Vec<usize> = Vec::new();
        let mut derivatives = Vec::new();
        let model_variables = root
            .children()
            .find(|n| n.has_tag_name("ModelVariables"))
            .ok_or("no <ModelVariables>")?;
        for node in model_variables
            .children()
            .filter(|n| n.has_tag_name("ScalarVariable"))
        {
            let name = attribute(node, "name")?.to_owned();
            let value_reference = attribute(node, "valueReference")?
                .parse()
                .map_err(|e| format!("{name}: valueReference: {e}"))?;
            let type_node = node
                .children()
                .find(|n| n.is_element())
                .ok_or_else(|| format!("{name} has no type element"))?;
            let base_type = named(BaseType::NAMES, type_node.tag_name().name())
                .map_err(|other| format!("{name}: unknown type <{other}>"))?;
            let causality = named(
                Causality::NAMES,
                node.attribute("causality").unwrap_or("local"),
            )
            .map_err(|other| format!("{name}: causality {other}"))?;
            let variability = named(
                Variability::NAMES,
                node.attribute("variability").unwrap_or("continuous"),
            )
            .map_err(|other| format!("{name}: variability {other}"))?;
            let initial = node
                .attribute("initial")
                .map(|text| named(Initial::NAMES, text))
                .transpose()
                .map_err(|other| format!("{name}: initial {other}"))?;
            // FMI 2.0, 2.2.7: parameters and inputs without `initial` are "exact".
            let initial = initial.or(match causality {
                Causality::Parameter | Causality::Input => Some(Initial::Exact),
                _ => None,
            });
            let number = |a: &str| type_node.attribute(a).and_then(|s| s.parse().ok());
            if let Some(index) = type_node.attribute("derivative") {
                derivatives.push(value_reference);
                derivative_of.push(
                    index
                        .parse()
                        .map_err(|e| format!("{name}: derivative: {e}"))?,
                );
            }
            variables.push(ScalarVariable {
                name,
                value_reference,
                base_type,
                causality,
                variability,
                initial,
                start: type_node.attribute("start").map(str::to_owned),
                min: number("min"),
                max: number("max"),
            });
        }
        Ok(ModelDescription {
            model_name: attribute(root, "modelName")?.to_owned(),
            model_identifier: attribute(co_simulation, "modelIdentifier")?.to_owned(),
            guid: attribute(root, "guid")?.to_owned(),
            default_step_size,
            model_exchange: root.children().any(|n| n.has_tag_name("ModelExchange")),
            provides_directional_derivative: co_simulation
                .attribute("providesDirectionalDerivative")
                == Some("true"),
            states: derivative_of
                .iter()
                .map(|&index| {
                    variables
                        .get(index.wrapping_sub(1))
                        .map(|v: &ScalarVariable| v.value_reference)
                        .ok_or_else(|| format!("derivative=\"{index}\" names no ScalarVariable"))
                })
                .collect::<Result<_, _>>()?,
            derivatives,
            event_indicators: root
                .attribute("numberOfEventIndicators")
                .and_then(|n| n.parse().ok())
                .unwrap_or(0),
            variables,
        })
    }

    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The value reference of `name`; panics with the FMU's name if there is none (a test
    /// that names a variable of the interface relies on it).
    pub fn vr(&self, name: &str) -> u32 {
        self.variable(name)
            .unwrap_or_else(|| panic!("{} has no variable {name:?}", self.model_identifier))
            .value_reference
    }

    pub fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| self.vr(n)).collect()
    }

    pub fn by_vr(&self, vr: u32) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    pub fn of_type(&self, base_type: BaseType) -> impl Iterator<Item = &ScalarVariable> {
        self.variables
            .iter()
            .filter(move |v| v.base_type == base_type)
    }

    /// One past the largest value reference.
    pub fn vr_end(&self) -> u32 {
        self.variables
            .iter()
            .map(|v| v.value_reference + 1)
            .max()
            .unwrap_or(0)
    }
}
