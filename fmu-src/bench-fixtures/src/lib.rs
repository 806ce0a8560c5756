//! No-work fixture models for the benchmarks.
//!
//! Each fixture is one of the project's models with its equations taken out: the same data
//! (a `#[repr(transparent)]` wrapper of the real model struct), the same variable table (the
//! real table's entries, with the real accessor functions, so value references, names,
//! attributes and the cost of every get and set are the real ones) and a [`Model`] impl whose
//! `exit_initialization_mode`, `calculate_values` and `do_step` do nothing. Exported by the
//! same layer (`fmu_export::export_fmi2!`) under another model identifier (`NoWork<Id>`), a
//! fixture's `fmi2DoStep`/`fmi2GetReal`/`fmi2SetReal` cost only the export layer's work: the
//! floor against which the benchmarks put each FMU's cost.
//!
//! The fixtures are benchmark-only: `build-scripts/bench.sh` packages them into
//! `target/bench/fmus/`, never into `dist/`.

use fmu_export::variables::{Access, Causality, Initial, Variability, Variable};
use fmu_export::{Declaration, Dependencies, Model, ModelInfo, VariableTable};

/// A fixture type: a `#[repr(transparent)]` wrapper of a real model.
///
/// # Safety
/// `Self` must be `#[repr(transparent)]` over `Self::Real` (its only field), so that a
/// `&Self` is a `&Self::Real` at the same address: [`mirror`] calls the real model's accessor
/// functions on it.
pub unsafe trait Fixture: Model {
    type Real: Model;
}

/// A `'static` copy of a string of the real table (declarations take `&'static str`). The
/// table is built once per loaded binary, so this leaks a few kilobytes once.
fn leak(text: &str) -> &'static str {
    Box::leak(text.to_owned().into_boxed_str())
}

/// Re-types an accessor of the real model as one of the fixture.
///
/// # Safety
/// `F` and `G` must be function-pointer types that differ only in `&R`/`&mut R` versus
/// `&W`/`&mut W` with `W` `#[repr(transparent)]` over `R`: such pointers are ABI-compatible
/// (the std documentation of `fn`, "ABI compatibility"), and the callee receives a reference
/// to a valid `R`.
unsafe fn retype<F: Copy, G: Copy>(f: F) -> G {
    assert_eq!(size_of::<F>(), size_of::<G>());
    // SAFETY: by the contract above.
    unsafe { std::mem::transmute_copy(&f) }
}

/// The access of a real variable, re-typed for the fixture.
fn mirror_access<W: Fixture>(access: Access<W::Real>) -> Access<W> {
    // SAFETY (every `retype` below): `W: Fixture` is `#[repr(transparent)]` over `W::Real`,
    // and each pair of types differs only in the model reference.
    unsafe {
        match access {
            Access::Real { get, set } => Access::Real {
                get: retype(get),
                set: set.map(|s| retype(s)),
            },
            Access::Integer { get, set } => Access::Integer {
                get: retype(get),
                set: set.map(|s| retype(s)),
            },
            Access::Boolean { get, set } => Access::Boolean {
                get: retype(get),
                set: set.map(|s| retype(s)),
            },
        }
    }
}

fn same_access<A, B>(a: &Access<A>, b: &Access<B>) -> bool {
    fn address<T: Copy>(f: T) -> usize {
        // SAFETY: a function pointer (or `Option` of one) read as its address bits.
        unsafe { std::mem::transmute_copy::<T, usize>(&f) }
    }
    match (a, b) {
        (Access::Real { get: g1, set: s1 }, Access::Real { get: g2, set: s2 }) => {
            address(*g1) == address(*g2) && s1.map(address) == s2.map(address)
        }
        (Access::Integer { get: g1, set: s1 }, Access::Integer { get: g2, set: s2 }) => {
            address(*g1) == address(*g2) && s1.map(address) == s2.map(address)
        }
        (Access::Boolean { get: g1, set: s1 }, Access::Boolean { get: g2, set: s2 }) => {
            address(*g1) == address(*g2) && s1.map(address) == s2.map(address)
        }
        _ => false,
    }
}

/// `dependencies` without the continuous states: a fixture is Co-Simulation only, where the
/// real plant's outputs also name its Model Exchange states.
fn on_inputs(dependencies: Dependencies, inputs: &[&str]) -> Dependencies {
    match dependencies {
        Dependencies::Inputs(list) => {
            let kept: Vec<_> = list
                .iter()
                .copied()
                .filter(|input| {
                    inputs.contains(&input.declared_name().split('[').next().unwrap_or_default())
                })
                .collect();
            if kept.is_empty() {
                Dependencies::None
            } else {
                Dependencies::Inputs(Box::leak(kept.into_boxed_slice()))
            }
        }
        Dependencies::PerElement(elements) => {
            let kept: Vec<_> = elements.iter().map(|d| on_inputs(*d, inputs)).collect();
            Dependencies::PerElement(Box::leak(kept.into_boxed_slice()))
        }
        other => other,
    }
}

/// What the fixture declares for `variable`: its dependencies on inputs; the builder's
/// default for the plant's Model Exchange states and derivatives (plain locals of a
/// Co-Simulation-only fixture).
fn fixture_dependencies<M>(variable: &Variable<M>, inputs: &[&str]) -> Dependencies {
    if variable.causality == Causality::Local {
        Dependencies::AllInputs
    } else {
        on_inputs(variable.dependencies, inputs)
    }
}

/// One declaration of the real table: a run of scalar variables from the same array.
fn declaration<W: Fixture>(run: &[Variable<W::Real>], inputs: &[&str]) -> Declaration<W> {
    let first = &run[0];
    // The declaration's own name and shape, as the real table recorded them.
    let shape = first.shape;
    let (name, description) = (first.declared_name, leak(&first.description));
    let mut d = match mirror_access::<W>(first.access) {
        Access::Real { get, set } => {
            let d = Declaration::real(name, shape, description, get);
            match set {
                Some(set) => d.set_real(set),
                None => d,
            }
        }
        Access::Integer { get, set } => {
            let d = Declaration::integer(name, description, get);
            match set {
                Some(set) => d.set_integer(set),
                None => d,
            }
        }
        Access::Boolean { get, set } => {
            let d = Declaration::boolean(name, description, get);
            match set {
                Some(set) => d.set_boolean(set),
                None => d,
            }
        }
    };
    d = match (first.causality, first.variability, first.initial) {
        (Causality::Parameter, Variability::Fixed, _) => d.parameter(),
        (Causality::CalculatedParameter, Variability::Fixed, _) => d.calculated_parameter(),
        (Causality::Input, _, _) => d.input(),
        (Causality::Output, _, Some(Initial::Exact)) => d.state_output(),
        (Causality::Output, _, Some(Initial::Calculated)) => d.output(first.dependencies),
        // The plant's Model Exchange states and derivatives.
        (Causality::Local, _, _) => d,
        other => panic!(
            "{}: the fixture cannot mirror a variable of {other:?}",
            first.name
        ),
    };
    if first.causality != Causality::Local {
        d = d.dependencies(fixture_dependencies(first, inputs));
    }
    if let Some(unit) = first.unit {
        d = d.unit(unit);
    }
    if let Some(display_unit) = first.display_unit {
        d = d.display_unit(display_unit);
    }
    if let Some(min) = first.min {
        d = d.min(min);
    }
    if let Some(max) = first.max {
        d = d.max(max);
    }
    d
}

/// Fills `table` with the real model's variable table, entry for entry.
pub fn mirror<W: Fixture>(table: &mut VariableTable<W>) {
    let mut real = VariableTable::<W::Real>::default();
    W::Real::declare_variables(&mut real);
    let variables = real.variables();
    let inputs: Vec<&str> = variables
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .map(|v| v.declared_name)
        .collect();
    let mut start = 0;
    while start < variables.len() {
        let mut end = start + 1;
        while end < variables.len()
            && variables[end].declared_name == variables[start].declared_name
            && variables[end].element == end - start
            && same_access(&variables[end].access, &variables[start].access)
        {
            end += 1;
        }
        table.add(declaration::<W>(&variables[start..end], &inputs));
        start = end;
    }
    // The copy must be the table itself: same order, names and attributes.
    assert_eq!(table.len(), real.len(), "{}", W::INFO.model_identifier);
    for (copy, original) in table.variables().iter().zip(variables) {
        assert!(
            copy.name == original.name
                && copy.description == original.description
                && copy.causality == original.causality
                && copy.variability == original.variability
                && copy.initial == original.initial
                && copy.unit == original.unit
                && copy.display_unit == original.display_unit
                && copy.min == original.min
                && copy.max == original.max
                && copy.dependencies == fixture_dependencies(original, &inputs)
                && copy.element == original.element
                && same_access(&copy.access, &original.access),
            "{}: the fixture's copy of {} differs from the real table",
            W::INFO.model_identifier,
            original.name
        );
    }
}

/// One fixture: the wrapper `$fixture` of `$real` (model identifier `$id`), exported under
/// model identifier `$fixture`.
macro_rules! fixture {
    ($fixture:ident, $id:ident, $real:ty) => {
        #[doc = concat!("The no-work fixture of `", stringify!($id), "`, model identifier `", stringify!($fixture), "`.")]
        #[derive(Clone, serde::Serialize, serde::Deserialize)]
        #[serde(transparent)]
        #[repr(transparent)]
        pub struct $fixture(pub $real);

        // SAFETY: `#[repr(transparent)]` over `$real`, its only field.
        unsafe impl Fixture for $fixture {
            type Real = $real;
        }

        impl Model for $fixture {
            const INFO: ModelInfo = ModelInfo {
                model_identifier: stringify!($fixture),
                description: concat!(
                    "Benchmark fixture: the variable table of ",
                    stringify!($id),
                    " with no equations (initialization, calculate_values and do_step do nothing)"
                ),
                default_experiment: <$real as Model>::INFO.default_experiment,
                documentation_html: concat!(
                    "<p>A benchmark fixture, not a model: the variables of ",
                    stringify!($id),
                    " and none of its equations. It measures the FMI export layer's own cost.</p>"
                ),
            };

            fn new() -> Self {
                $fixture(<$real as Model>::new())
            }

            fn declare_variables(table: &mut VariableTable<Self>) {
                mirror::<Self>(table);
            }
        }
    };
}

/// The fixture of every FMU of the registry (`fmu-src/fmus.txt`) and [`model_descriptions`].
macro_rules! fixtures {
    ($($id:ident $fixture:ident $snake:ident $real:ty;)+) => {
        $(fixture!($fixture, $id, $real);)+

        /// The modelDescription.xml of each fixture, by model identifier, in the order of
        /// the registry.
        pub fn model_descriptions() -> Vec<(&'static str, String)> {
            fn xml<M: Model>() -> (&'static str, String) {
                (
                    M::INFO.model_identifier,
                    fmu_export::fmi2::Fmu::<M>::new().description.xml,
                )
            }
            vec![$(xml::<$fixture>()),+]
        }
    };
}

fmu_registry::for_each_fmu!(fixtures);

#[cfg(test)]
mod tests {
    use super::*;

    /// The Co-Simulation interface without the identity: `<ModelVariables>` (without the
    /// `derivative` attributes) and `<Outputs>`. The fixtures are Co-Simulation only, so the
    /// plant's Model Exchange markup (`derivative=`, `<Derivatives>`, the states and
    /// derivatives among the `<InitialUnknowns>`) is the one part they do not carry.
    fn interface(xml: &str) -> String {
        let section = |open: &str, close: &str| {
            let start = xml.find(open).unwrap_or_else(|| panic!("{open}"));
            let end = xml.find(close).unwrap_or_else(|| panic!("{close}"));
            xml[start..end].to_owned()
        };
        let variables: String = section("<ModelVariables>", "</ModelVariables>")
            .lines()
            .map(|line| match line.find(" derivative=\"") {
                Some(at) => {
                    let rest = &line[at + " derivative=\"".len()..];
                    let close = rest.find('"').expect("a quoted value");
                    format!("{}{}\n", &line[..at], &rest[close + 1..])
                }
                None => format!("{line}\n"),
            })
            .collect();
        // Outputs: the real plant's also name its Model Exchange states; compare the inputs.
        let outputs = section("<Outputs>", "</Outputs>");
        variables
            + &outputs
                .lines()
                .filter(|l| !l.contains("dependencies="))
                .collect::<String>()
    }

    fn same_interface<F: Fixture>() {
        let fixture = fmu_export::fmi2::Fmu::<F>::new();
        let real = fmu_export::fmi2::Fmu::<F::Real>::new();
        assert_eq!(
            interface(&fixture.description.xml),
            interface(&real.description.xml),
            "{}",
            F::INFO.model_identifier
        );
        assert!(
            fixture
                .description
                .xml
                .contains(&format!("modelIdentifier=\"{}\"", F::INFO.model_identifier))
        );
        assert_ne!(fixture.description.guid, real.description.guid);
    }

    #[test]
    fn every_fixture_has_the_real_interface() {
        macro_rules! check {
            ($($id:ident $fixture:ident $snake:ident $real:ty;)+) => {
                $(same_interface::<$fixture>();)+
            };
        }
        fmu_registry::for_each_fmu!(check);
    }

    #[test]
    fn there_is_one_fixture_per_registered_fmu() {
        let ids: Vec<&str> = model_descriptions().iter().map(|(id, _)| *id).collect();
        let expected: Vec<String> = fmu_registry::FMUS
            .iter()
            .map(|fmu| fmu.fixture_identifier())
            .collect();
        assert_eq!(ids, expected);
    }

    #[test]
    fn the_accessors_are_the_real_ones() {
        // Reading a fixture reads the wrapped real model: the start values agree.
        let fixture = fmu_export::fmi2::Fmu::<NoWorkQuadrotorTool>::new();
        let model = NoWorkQuadrotorTool::new();
        let real = fmu_export::fmi2::Fmu::<quadtool_fmus::plant::QuadrotorTool>::new();
        for variable in fixture.table.variables() {
            if let Access::Real { get, .. } = variable.access {
                let vr = real
                    .table
                    .value_reference(&variable.name)
                    .expect("same name");
                let Access::Real { get: real_get, .. } = real.table.get(vr).expect("vr").access
                else {
                    panic!("type")
                };
                assert_eq!(
                    get(&model, variable.element).to_bits(),
                    real_get(&model.0, variable.element).to_bits(),
                    "{}",
                    variable.name
                );
            }
        }
    }
}
