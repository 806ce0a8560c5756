//! The variable table's builder and checks: element-wise dependencies, calculated
//! parameters, display units and ranges, and what the modelDescription writer makes of them.

use fmu_export::core::description::check_table;
use fmu_export::fmi2::model_description::model_description;
use fmu_export::variables::{Causality, Input};
use fmu_export::{
    Declaration, DefaultExperiment, Dependencies, Model, ModelInfo, Shape, VariableTable,
};
use serde::{Deserialize, Serialize};

/// `out[i] = m[i,:] · v + a[i]`, `first = a[1]`, `half = k / 2` (a calculated parameter).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Rows {
    k: f64,
    angle: f64,
    mode: i32,
    a: [f64; 2],
    v: [f64; 2],
    m: [f64; 4],
}

fn out(s: &Rows, i: usize) -> f64 {
    s.m[2 * i] * s.v[0] + s.m[2 * i + 1] * s.v[1] + s.a[i]
}

impl Model for Rows {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Rows",
        description: "rows",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.1,
        },
        documentation_html: "<p>rows</p>",
    };

    fn new() -> Self {
        Rows {
            k: 2.0,
            mode: 1,
            ..Rows::default()
        }
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        table
            .add(
                Declaration::real("k", Shape::Scalar, "gain", |s: &Self, _| s.k)
                    .parameter()
                    .min(0.0)
                    .set_real(|s, _, v| s.k = v),
            )
            .add(
                Declaration::real("angle", Shape::Scalar, "an angle", |s: &Self, _| s.angle)
                    .parameter()
                    .unit("rad")
                    .display_unit("deg")
                    .set_real(|s, _, v| s.angle = v),
            )
            .add(
                Declaration::integer("mode", "a mode", |s: &Self| s.mode)
                    .parameter()
                    .min(1.0)
                    .max(3.0)
                    .set_integer(|s, v| s.mode = v),
            )
            .add(
                Declaration::real("a", Shape::Vector(2), "offsets", |s: &Self, i| s.a[i])
                    .input()
                    .set_real(|s, i, v| s.a[i] = v),
            )
            .add(
                Declaration::real("v", Shape::Vector(2), "vector", |s: &Self, i| s.v[i])
                    .input()
                    .set_real(|s, i, v| s.v[i] = v),
            )
            .add(
                Declaration::real("m", Shape::Matrix(2, 2), "matrix", |s: &Self, i| s.m[i])
                    .input()
                    .set_real(|s, i, v| s.m[i] = v),
            )
            .add(
                Declaration::real("out", Shape::Vector(2), "rows", out).output(
                    Dependencies::Inputs(&[
                        Input::SameElement("a"),
                        Input::SameRow("m"),
                        Input::All("v"),
                    ]),
                ),
            )
            .add(
                Declaration::real(
                    "pair",
                    Shape::Vector(2),
                    "a[1], then nothing",
                    |s: &Self, i| {
                        if i == 0 { s.a[0] } else { 0.0 }
                    },
                )
                .output(Dependencies::PerElement(&[
                    Dependencies::Inputs(&[Input::Element("a[1]")]),
                    Dependencies::None,
                ])),
            )
            .add(
                Declaration::real("half", Shape::Scalar, "k / 2", |s: &Self, _| s.k / 2.0)
                    .calculated_parameter(),
            );
    }
}

fn table() -> VariableTable<Rows> {
    let mut table = VariableTable::default();
    Rows::declare_variables(&mut table);
    table
}

/// The names of the inputs `output` depends on, in value-reference order.
fn dependencies(table: &VariableTable<Rows>, output: &str) -> Vec<String> {
    let output = table.get(table.value_reference(output).unwrap()).unwrap();
    table
        .variables()
        .iter()
        .filter(|input| table.depends_on(output, input))
        .map(|input| input.name.clone())
        .collect()
}

#[test]
fn dependencies_are_resolved_element_by_element() {
    let table = table();
    assert_eq!(check_table(&table), Ok(()));
    assert_eq!(
        dependencies(&table, "out[1]"),
        ["a[1]", "v[1]", "v[2]", "m[1,1]", "m[1,2]"]
    );
    assert_eq!(
        dependencies(&table, "out[2]"),
        ["a[2]", "v[1]", "v[2]", "m[2,1]", "m[2,2]"]
    );
    assert_eq!(dependencies(&table, "pair[1]"), ["a[1]"]);
    assert!(dependencies(&table, "pair[2]").is_empty());
}

#[test]
fn the_model_description_declares_display_units_ranges_and_calculated_parameters() {
    let xml = model_description(&table()).xml;
    for expected in [
        "<Unit name=\"rad\">\n      <BaseUnit rad=\"1\"/>\n      <DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/>\n    </Unit>",
        "<Real unit=\"rad\" displayUnit=\"deg\" start=\"0\"/>",
        "<Real min=\"0\" start=\"2\"/>",
        "<Integer min=\"1\" max=\"3\" start=\"1\"/>",
        "name=\"half\" valueReference=\"15\" description=\"k / 2\" causality=\"calculatedParameter\" variability=\"fixed\" initial=\"calculated\">\n      <Real/>",
        // out[1] (index 12): a[1] (4), v[1..2] (6, 7), m[1,1..2] (8, 9).
        "<Unknown index=\"12\" dependencies=\"4 6 7 8 9\"",
        "<Unknown index=\"14\" dependencies=\"4\" dependenciesKind=\"dependent\"/>",
        "<Unknown index=\"15\" dependencies=\"\"/>",
        "<InitialUnknowns>\n      <Unknown index=\"12\"/>\n      <Unknown index=\"13\"/>\n      <Unknown index=\"14\"/>\n      <Unknown index=\"15\"/>\n      <Unknown index=\"16\"/>\n    </InitialUnknowns>",
    ] {
        assert!(xml.contains(expected), "{expected}\nnot in\n{xml}");
    }
    let half = table().value_reference("half").unwrap();
    assert_eq!(
        table().get(half).unwrap().causality,
        Causality::CalculatedParameter
    );
}

/// Adds a bad declaration to the table.
type Spoil = fn(&mut VariableTable<Rows>);

/// A table with a declaration added by `spoil`, checked.
fn checked(spoil: Spoil) -> Result<(), String> {
    let mut table = table();
    spoil(&mut table);
    check_table(&table)
}

#[test]
fn check_table_refuses_what_fmi_or_the_layer_cannot_declare() {
    let cases: [(Spoil, &str); 5] = [
        (
            |t| {
                t.add(
                    Declaration::real("x", Shape::Scalar, "no such input", |s: &Rows, _| s.k)
                        .output(Dependencies::Inputs(&[Input::All("w")])),
                );
            },
            "x: depends on w, which is neither an input nor a continuous state",
        ),
        (
            |t| {
                t.add(
                    Declaration::real("x", Shape::Vector(2), "one entry short", |s: &Rows, _| s.k)
                        .output(Dependencies::PerElement(&[Dependencies::None])),
                );
            },
            "x[1]: 1 per-element dependencies for 2 elements",
        ),
        (
            |t| {
                t.add(
                    Declaration::real("x", Shape::Scalar, "degrees of nothing", |s: &Rows, _| s.k)
                        .calculated_parameter()
                        .display_unit("deg"),
                );
            },
            "x: display unit \"deg\" is not a display unit of its unit None in the export layer's unit table",
        ),
        (
            |t| {
                t.add(
                    Declaration::real("x", Shape::Scalar, "start below min", |s: &Rows, _| s.k)
                        .parameter()
                        .min(3.0)
                        .set_real(|s, _, v| s.k = v),
                );
            },
            "x: the start value 2 is outside min 3 .. max inf",
        ),
        (
            |t| {
                t.add(
                    Declaration::real("x", Shape::Scalar, "empty range", |s: &Rows, _| s.k)
                        .parameter()
                        .min(3.0)
                        .max(1.0)
                        .set_real(|s, _, v| s.k = v),
                );
            },
            "x: min 3 is above max 1",
        ),
    ];
    for (spoil, message) in cases {
        assert_eq!(checked(spoil), Err(message.to_owned()));
    }
}
