//! The six `dist/fmi3/*.fmu`, imported and run by the `fmi` crate's FMI 3.0 importer (its
//! modelDescription reader is fmi-schema's, strict about every attribute), and the FMI 3.0
//! plant against the FMI 2.0 one through the same crate: Co-Simulation outputs and Model
//! Exchange derivatives bit for bit.
//!
//! Nothing here runs into the escape: how FMI 3.0 reports it (fmi3DoStep's status and flags)
//! is pinned in tests/test_fmi3.py.

use fmi::fmi2::Fmi2Res;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{
    CoSimulation as Fmi2CoSimulation, Common as Fmi2Common, InstanceCS as Fmi2InstanceCS,
    ModelExchange as Fmi2ModelExchange,
};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::schema::{
    AbstractVariableTrait, ArrayableVariableTrait, Causality, Dimension, TypeDefinition,
    TypedVariableTrait,
};
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, Fmi3Res, GetSet, ModelExchange};
use fmi::traits::FmiImport;
use fmu_host::fmu::{BUILD_HINT, FMU_IDS, workspace_root};

const PLANT: &str = "QuadrotorTool";

/// The design's communication step, s.
const H: f64 = 1e-3;

/// `dist/fmi3/<id>.fmu` through `fmi::import::from_path`; a missing build fails the test with
/// the command to run.
fn import3(id: &str) -> Fmi3Import {
    let path = workspace_root()
        .join("dist")
        .join("fmi3")
        .join(format!("{id}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: {BUILD_HINT}",
        path.display()
    );
    fmi::import::from_path(&path).unwrap_or_else(|e| {
        panic!(
            "the fmi crate's FMI 3.0 importer cannot import {}: {e}",
            path.display()
        )
    })
}

fn import2(id: &str) -> Fmi2Import {
    let path = workspace_root().join("dist").join(format!("{id}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: {BUILD_HINT}",
        path.display()
    );
    fmi::import::from_path(&path)
        .unwrap_or_else(|e| panic!("the fmi crate cannot import {}: {e}", path.display()))
}

/// A Float64 variable of the FMI 3.0 description: its value reference, causality and the
/// FMI 2.0 names of its elements (`x` -> `x[1]`..`x[3]`, `R` -> `R[1,1]`..`R[3,3]`).
struct Float64 {
    name: String,
    value_reference: u32,
    causality: Causality,
    declared_type: Option<String>,
    elements: Vec<String>,
}

fn float64s(fmu: &Fmi3Import) -> Vec<Float64> {
    fmu.model_description()
        .model_variables
        .float64()
        .into_iter()
        .map(|v| {
            let dimensions: Vec<u64> = v
                .dimensions()
                .iter()
                .map(|d| match d {
                    Dimension::Fixed(n) => *n,
                    Dimension::Variable(_) => panic!("{}: no structural parameters here", v.name()),
                })
                .collect();
            let name = v.name().to_owned();
            let elements = match dimensions[..] {
                [] => vec![name.clone()],
                [n] => (1..=n).map(|i| format!("{name}[{i}]")).collect(),
                [rows, columns] => (1..=rows)
                    .flat_map(|i| (1..=columns).map(move |j| (i, j)))
                    .map(|(i, j)| format!("{name}[{i},{j}]"))
                    .collect(),
                _ => panic!("{name}: more than two dimensions"),
            };
            Float64 {
                name,
                value_reference: v.value_reference(),
                causality: v.causality(),
                declared_type: v.declared_type().map(str::to_owned),
                elements,
            }
        })
        .collect()
}

fn variable<'a>(variables: &'a [Float64], name: &str) -> &'a Float64 {
    variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no Float64 {name}"))
}

fn vr2(fmu: &Fmi2Import, name: &str) -> u32 {
    fmu.model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("no FMI 2.0 variable {name}"))
        .value_reference
}

fn instantiate_cs(fmu: &Fmi3Import, name: &str) -> InstanceCS {
    fmu.instantiate_cs(name, false, true, false, false, &[])
        .unwrap_or_else(|e| panic!("fmi3InstantiateCoSimulation of {name}: {e}"))
}

fn ok<T, E: std::fmt::Debug>(result: Result<T, E>, what: &str) -> T {
    result.unwrap_or_else(|e| panic!("{what}: {e:?}"))
}

#[test]
fn every_fmi3_fmu_imports_instantiates_initializes_and_steps() {
    for id in FMU_IDS {
        let fmu = import3(id);
        let description = fmu.model_description();
        assert_eq!(description.fmi_version, "3.0");
        let co_simulation = description
            .co_simulation
            .as_ref()
            .expect("a Co-Simulation FMU");
        assert_eq!(co_simulation.model_identifier, id);
        assert_eq!(
            description.model_exchange.is_some(),
            id == PLANT,
            "{id}: Model Exchange"
        );

        // Units and display units as the crate reads them: through each variable's declared
        // type, whose unit is in <UnitDefinitions>.
        let types: Vec<(String, Option<String>, Option<String>)> = description
            .type_definitions
            .iter()
            .flat_map(|t| &t.type_definitions)
            .filter_map(|t| match t {
                TypeDefinition::Float64(t) => {
                    Some((t.name.clone(), t.unit.clone(), t.display_unit.clone()))
                }
                _ => None,
            })
            .collect();
        let units: Vec<&str> = description
            .unit_definitions
            .iter()
            .flat_map(|u| &u.units)
            .map(|u| u.name.as_str())
            .collect();
        let variables = float64s(&fmu);
        for v in &variables {
            if let Some(declared) = &v.declared_type {
                let (_, unit, _) = types
                    .iter()
                    .find(|(name, _, _)| name == declared)
                    .unwrap_or_else(|| panic!("{id}: {} has an undeclared type", v.name));
                let unit = unit.as_deref().expect("a declared type carries a unit");
                assert!(units.contains(&unit), "{id}: unit {unit} not defined");
            }
        }
        if id == PLANT {
            let unit_of = |name: &str| {
                let declared = variable(&variables, name).declared_type.clone();
                types
                    .iter()
                    .find(|(t, _, _)| Some(t) == declared.as_ref())
                    .map(|(_, unit, display)| (unit.clone(), display.clone()))
            };
            assert_eq!(unit_of("x"), Some((Some("m".into()), None)));
            assert_eq!(
                unit_of("roll"),
                Some((Some("rad".into()), Some("deg".into())))
            );
        }

        let mut instance = instantiate_cs(&fmu, &format!("{id}-fmi3"));
        assert_eq!(instance.get_version(), "3.0");
        ok(
            instance.enter_initialization_mode(None, 0.0, None),
            "fmi3EnterInitializationMode",
        );
        assert_eq!(
            ok(
                instance.exit_initialization_mode(),
                "fmi3ExitInitializationMode"
            ),
            Fmi3Res::OK,
            "{id}"
        );
        let mut t = 0.0;
        for _ in 0..10 {
            let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
            let status = instance.do_step(
                t,
                H,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            );
            assert_eq!(status, Ok(Fmi3Res::OK), "{id}: fmi3DoStep at {t}");
            assert!(!terminate && !early && !event, "{id}: at {t}");
            t += H;
        }
        let refs: Vec<u32> = variables
            .iter()
            .filter(|v| v.causality != Causality::Independent)
            .map(|v| v.value_reference)
            .collect();
        let count: usize = variables
            .iter()
            .filter(|v| v.causality != Causality::Independent)
            .map(|v| v.elements.len())
            .sum();
        let mut values = vec![f64::NAN; count];
        ok(instance.get_float64(&refs, &mut values), "fmi3GetFloat64");
        assert!(values.iter().all(|v| v.is_finite()), "{id}: {values:?}");
    }
}

/// The plant's parameters, start state and inputs of the comparisons (FMI 2.0 names): a
/// tilted, spinning start and inputs that change every step, far from the escape.
const PLANT_START: [(&str, f64); 6] = [
    ("roll_start", 0.1),
    ("pitch_start", -0.05),
    ("w_start[1]", 0.3),
    ("w_start[3]", -0.2),
    ("x[1]", 0.25),
    ("v[2]", 0.1),
];

fn plant_inputs(n: usize) -> [(&'static str, f64); 7] {
    let s = (n as f64 * 0.01).sin();
    [
        ("lambda", 9.81 + 0.5 * s),
        ("tau[1]", 0.01 * s),
        ("tau[2]", -0.02 * s),
        ("tau[3]", 0.005),
        ("f_e[1]", 0.1 * s),
        ("f_e[3]", -0.2),
        ("tau_e[2]", 0.01),
    ]
}

/// FMI 3.0 array element `name` (`w_start[1]`) -> (array, 0-based index).
fn element_of(name: &str) -> (&str, usize) {
    match name.split_once('[') {
        None => (name, 0),
        Some((base, index)) => (
            base,
            index.trim_end_matches(']').parse::<usize>().unwrap() - 1,
        ),
    }
}

/// Sets FMI 2.0-named scalars on an FMI 3.0 instance (read, change the element, write back).
fn set3<I: GetSet>(instance: &mut I, variables: &[Float64], values: &[(&str, f64)]) {
    for (name, value) in values {
        let (base, index) = element_of(name);
        let v = variable(variables, base);
        let mut all = vec![f64::NAN; v.elements.len()];
        ok(
            instance.get_float64(&[v.value_reference], &mut all),
            "fmi3GetFloat64",
        );
        all[index] = *value;
        assert_eq!(
            instance.set_float64(&[v.value_reference], &all),
            Ok(Fmi3Res::OK),
            "fmi3SetFloat64 {name}"
        );
    }
}

fn set2<I: Fmi2Common>(instance: &mut I, fmu: &Fmi2Import, values: &[(&str, f64)]) {
    for (name, value) in values {
        assert!(
            matches!(
                instance.set_real(&[vr2(fmu, name)], &[*value]),
                Ok(Fmi2Res::OK)
            ),
            "fmi2SetReal {name}"
        );
    }
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn the_fmi3_plant_steps_as_the_fmi2_plant_bit_for_bit() {
    let (fmu3, fmu2) = (import3(PLANT), import2(PLANT));
    let variables = float64s(&fmu3);
    let outputs: Vec<&Float64> = variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let refs3: Vec<u32> = outputs.iter().map(|v| v.value_reference).collect();
    let names2: Vec<&str> = outputs
        .iter()
        .flat_map(|v| v.elements.iter().map(String::as_str))
        .collect();
    let refs2: Vec<u32> = names2.iter().map(|n| vr2(&fmu2, n)).collect();
    // fmi3GetFloat64 in Instantiated is the lead's part of issue 18: set before
    // initialization through fmi3SetFloat64 of whole arrays read in Initialization Mode.
    let mut fmi3 = instantiate_cs(&fmu3, "plant-fmi3");
    ok(
        fmi3.enter_initialization_mode(None, 0.0, None),
        "fmi3EnterInitializationMode",
    );
    set3(&mut fmi3, &variables, &PLANT_START);
    ok(
        fmi3.exit_initialization_mode(),
        "fmi3ExitInitializationMode",
    );
    let mut fmi2: Fmi2InstanceCS = ok(
        fmu2.instantiate_cs("plant-fmi2", false, true),
        "fmi2Instantiate",
    );
    ok(
        fmi2.setup_experiment(None, 0.0, None),
        "fmi2SetupExperiment",
    );
    ok(
        Fmi2Common::enter_initialization_mode(&mut fmi2),
        "fmi2EnterInitializationMode",
    );
    set2(&mut fmi2, &fmu2, &PLANT_START);
    ok(
        Fmi2Common::exit_initialization_mode(&mut fmi2),
        "fmi2ExitInitializationMode",
    );

    let mut t = 0.0;
    let (mut values3, mut values2) = (vec![f64::NAN; refs2.len()], vec![f64::NAN; refs2.len()]);
    for n in 0..500 {
        ok(fmi3.get_float64(&refs3, &mut values3), "fmi3GetFloat64");
        ok(fmi2.get_real(&refs2, &mut values2), "fmi2GetReal");
        assert_eq!(
            bits(&values3),
            bits(&values2),
            "step {n}: FMI 3.0 {values3:?}\nFMI 2.0 {values2:?}\n({names2:?})"
        );
        let inputs = plant_inputs(n);
        set3(&mut fmi3, &variables, &inputs);
        set2(&mut fmi2, &fmu2, &inputs);
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
        assert_eq!(
            fmi3.do_step(
                t,
                H,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last
            ),
            Ok(Fmi3Res::OK),
            "fmi3DoStep at {t}"
        );
        assert!(!terminate, "no escape in this run");
        assert!(
            matches!(fmi2.do_step(t, H, true), Ok(Fmi2Res::OK)),
            "fmi2DoStep at {t}"
        );
        t += H;
    }
    // The motion is not trivial: it moved and turned.
    let x = values2[names2.iter().position(|n| *n == "x[1]").unwrap()];
    let roll = values2[names2.iter().position(|n| *n == "roll").unwrap()];
    assert!(
        (x - 0.25).abs() > 1e-3 && (roll - 0.1).abs() > 1e-3,
        "x[1] {x}, roll {roll}"
    );
}

#[test]
fn the_fmi3_model_exchange_derivatives_equal_the_fmi2_ones_bit_for_bit() {
    let (fmu3, fmu2) = (import3(PLANT), import2(PLANT));
    let variables = float64s(&fmu3);
    let mut fmi3 = ok(
        fmu3.instantiate_me("plant-me-fmi3", false, true),
        "fmi3InstantiateModelExchange",
    );
    ok(
        fmi3.enter_initialization_mode(None, 0.0, None),
        "fmi3EnterInitializationMode",
    );
    set3(&mut fmi3, &variables, &PLANT_START);
    ok(
        fmi3.exit_initialization_mode(),
        "fmi3ExitInitializationMode",
    );
    ok(
        fmi3.enter_continuous_time_mode(),
        "fmi3EnterContinuousTimeMode",
    );
    let mut fmi2 = ok(
        fmu2.instantiate_me("plant-me-fmi2", false, true),
        "fmi2Instantiate",
    );
    ok(
        fmi2.setup_experiment(None, 0.0, None),
        "fmi2SetupExperiment",
    );
    ok(
        Fmi2Common::enter_initialization_mode(&mut fmi2),
        "fmi2EnterInitializationMode",
    );
    set2(&mut fmi2, &fmu2, &PLANT_START);
    ok(
        Fmi2Common::exit_initialization_mode(&mut fmi2),
        "fmi2ExitInitializationMode",
    );
    let mut flags = fmi::EventFlags::default();
    ok(
        fmi2.new_discrete_states(&mut flags),
        "fmi2NewDiscreteStates",
    );
    ok(
        fmi2.enter_continuous_time_mode(),
        "fmi2EnterContinuousTimeMode",
    );

    let n3 = ok(
        fmi3.get_number_of_continuous_states(),
        "fmi3GetNumberOfContinuousStates",
    );
    assert_eq!(n3, 13, "x, v, q, w");
    let (mut states3, mut states2) = (vec![f64::NAN; n3], vec![f64::NAN; n3]);
    ok(
        fmi3.get_continuous_states(&mut states3),
        "fmi3GetContinuousStates",
    );
    ok(
        fmi2.get_continuous_states(&mut states2),
        "fmi2GetContinuousStates",
    );
    assert_eq!(bits(&states3), bits(&states2), "the start states");

    // At the start, then at states and inputs of an off-nominal point (q off the unit sphere,
    // as a solver leaves it): the same derivatives.
    let (mut derivatives3, mut derivatives2) = (vec![f64::NAN; n3], vec![f64::NAN; n3]);
    for n in 0..20 {
        if n > 0 {
            let k = n as f64;
            let states: Vec<f64> = (0..n3)
                .map(|i| states2[i] + 0.01 * k * ((i + 1) as f64).sin())
                .collect();
            ok(fmi3.set_time(k * H), "fmi3SetTime");
            ok(fmi2.set_time(k * H), "fmi2SetTime");
            ok(
                fmi3.set_continuous_states(&states),
                "fmi3SetContinuousStates",
            );
            ok(
                fmi2.set_continuous_states(&states),
                "fmi2SetContinuousStates",
            );
            let inputs = plant_inputs(n);
            set3(&mut fmi3, &variables, &inputs);
            set2(&mut fmi2, &fmu2, &inputs);
        }
        ok(
            fmi3.get_continuous_state_derivatives(&mut derivatives3),
            "fmi3GetContinuousStateDerivatives",
        );
        ok(
            fmi2.get_derivatives(&mut derivatives2),
            "fmi2GetDerivatives",
        );
        assert!(derivatives2.iter().all(|d| d.is_finite()));
        assert_eq!(
            bits(&derivatives3),
            bits(&derivatives2),
            "point {n}: FMI 3.0 {derivatives3:?}\nFMI 2.0 {derivatives2:?}"
        );
    }
    // der(v) is not gravity alone: the inputs reached it.
    assert!(derivatives2[3..6].iter().any(|d| d.abs() > 1e-3));
}
