//! The variable table: one entry per FMI scalar variable, with its attributes and the
//! accessors that read and write it in the model. The modelDescription.xml is written from
//! this table, so the interface has a single source.

/// `causality` of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

/// `variability` of a scalar variable: the ones the builder declares (no constants, no
/// tunable parameters: every parameter of these models is checked once, at initialization).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Discrete,
    Continuous,
}

/// `initial` of a scalar variable: the ones the builder declares (no `approx`: every
/// start value the models give is exact or absent).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

impl Variability {
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

impl Initial {
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// Which inputs an output depends on directly (`<ModelStructure><Outputs>`). It must hold
/// for every parameter value: a term that a parameter can switch off still counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dependencies {
    /// Depends on the state only: no direct feedthrough (`dependencies=""`).
    None,
    /// Depends on every input.
    AllInputs,
    /// Every element of the output depends on these inputs.
    Inputs(&'static [Input]),
    /// Element `i` of the output has the dependencies `[i]` (one entry per element).
    PerElement(&'static [Dependencies]),
}

/// Inputs that an element of an output depends on, named by their declared name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// Every element of the input (`All("w")`: `w[1]`..`w[3]`; a scalar by its name).
    All(&'static str),
    /// The input's element with the output element's index (`y[i]` for `u[i]`).
    SameElement(&'static str),
    /// Row `i` of a matrix input, for output element `i` (`R[i,1]`..`R[i,3]` for `u[i]`).
    SameRow(&'static str),
    /// One element, by its full name (`"R[3,2]"`).
    Element(&'static str),
}

impl Input {
    /// The declared name this entry refers to.
    pub fn declared_name(self) -> &'static str {
        match self {
            Input::All(name)
            | Input::SameElement(name)
            | Input::SameRow(name)
            | Input::Element(name) => name,
        }
    }

    /// Whether output element `element` depends on `input` through this entry.
    fn covers<M>(self, element: usize, input: &Variable<M>) -> bool {
        match self {
            Input::All(name) => input.declared_name == name,
            Input::SameElement(name) => input.declared_name == name && input.element == element,
            Input::SameRow(name) => {
                input.declared_name == name
                    && matches!(input.shape, Shape::Matrix(_, columns) if input.element / columns == element)
            }
            Input::Element(name) => input.name == name,
        }
    }
}

impl Dependencies {
    /// Whether output element `element` depends on `input`.
    fn cover<M>(self, element: usize, input: &Variable<M>) -> bool {
        match self {
            Dependencies::None => false,
            Dependencies::AllInputs => true,
            Dependencies::Inputs(inputs) => inputs.iter().any(|i| i.covers(element, input)),
            Dependencies::PerElement(elements) => elements
                .get(element)
                .is_some_and(|d| d.cover(element, input)),
        }
    }
}

/// How a variable's value is read and written: plain function pointers, so the table is
/// data and dispatch is an index. `element` is the position inside an array variable
/// (row-major for matrices), 0 for scalars.
pub enum Access<M> {
    Real {
        get: fn(&M, usize) -> f64,
        set: Option<fn(&mut M, usize, f64)>,
    },
    Integer {
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    },
}

impl<M> Clone for Access<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Access<M> {}

/// The FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
}

impl BaseType {
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
        }
    }
}

/// One FMI scalar variable.
pub struct Variable<M> {
    /// The FMI name: `declared_name` with the element's index (`R[2,3]`).
    pub name: String,
    /// The name of the declaration this variable is an element of (`R`).
    pub declared_name: &'static str,
    /// The declaration's shape; `element` is the position in it.
    pub shape: Shape,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub unit: Option<&'static str>,
    /// The unit an importer shows the value in (`deg` for an angle in `rad`).
    pub display_unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub dependencies: Dependencies,
    pub element: usize,
    pub access: Access<M>,
}

impl<M> Variable<M> {
    pub fn base_type(&self) -> BaseType {
        match self.access {
            Access::Real { .. } => BaseType::Real,
            Access::Integer { .. } => BaseType::Integer,
            Access::Boolean { .. } => BaseType::Boolean,
        }
    }

    /// Whether the model computes this variable in `calculate_values`: all but the
    /// parameters, the inputs and the states (the variables with `initial="exact"`).
    pub fn is_computed(&self) -> bool {
        !matches!(self.causality, Causality::Parameter | Causality::Input)
            && self.initial != Some(Initial::Exact)
    }

    /// Whether the modelDescription gives this variable a start value (FMI 2.0, 2.2.7).
    pub fn has_start(&self) -> bool {
        match self.causality {
            Causality::Parameter | Causality::Input => true,
            _ => self.initial == Some(Initial::Exact),
        }
    }

    /// The start value, formatted for XML, read from a default-constructed model.
    pub fn start_text(&self, model: &M) -> String {
        match self.access {
            Access::Real { get, .. } => format_real(get(model, self.element)),
            Access::Integer { get, .. } => get(model).to_string(),
            Access::Boolean { get, .. } => get(model).to_string(),
        }
    }
}

/// Shortest text that reads back to the same `f64`.
pub fn format_real(value: f64) -> String {
    let text = format!("{value:?}");
    text.strip_suffix(".0").map(str::to_owned).unwrap_or(text)
}

/// The shape of a declared variable: scalar, vector `name[i]` or matrix `name[i,j]`.
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    Scalar,
    Vector(usize),
    Matrix(usize, usize),
}

impl Shape {
    /// The number of scalar variables.
    pub fn element_count(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Vector(n) => n,
            Shape::Matrix(rows, cols) => rows * cols,
        }
    }

    fn elements(self) -> Vec<(String, usize)> {
        match self {
            Shape::Scalar => vec![(String::new(), 0)],
            Shape::Vector(n) => (0..n).map(|i| (format!("[{}]", i + 1), i)).collect(),
            Shape::Matrix(rows, cols) => (0..rows)
                .flat_map(|r| {
                    (0..cols).map(move |c| (format!("[{},{}]", r + 1, c + 1), r * cols + c))
                })
                .collect(),
        }
    }
}

/// A declaration of one (possibly array-valued) variable, built fluently and added to the
/// table with [`VariableTable::add`].
pub struct Declaration<M> {
    name: &'static str,
    shape: Shape,
    description: &'static str,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    unit: Option<&'static str>,
    display_unit: Option<&'static str>,
    min: Option<f64>,
    max: Option<f64>,
    dependencies: Dependencies,
    access: Access<M>,
}

impl<M> Declaration<M> {
    fn new(name: &'static str, shape: Shape, description: &'static str, access: Access<M>) -> Self {
        Declaration {
            name,
            shape,
            description,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            dependencies: Dependencies::AllInputs,
            access,
        }
    }

    /// A Real variable (or array of Reals) read by `get(model, element)`.
    pub fn real(
        name: &'static str,
        shape: Shape,
        description: &'static str,
        get: fn(&M, usize) -> f64,
    ) -> Self {
        Self::new(name, shape, description, Access::Real { get, set: None })
    }

    pub fn integer(name: &'static str, description: &'static str, get: fn(&M) -> i32) -> Self {
        Self::new(
            name,
            Shape::Scalar,
            description,
            Access::Integer { get, set: None },
        )
    }

    pub fn boolean(name: &'static str, description: &'static str, get: fn(&M) -> bool) -> Self {
        Self::new(
            name,
            Shape::Scalar,
            description,
            Access::Boolean { get, set: None },
        )
    }

    /// A parameter fixed at initialization.
    pub fn parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self
    }

    /// A quantity computed from the parameters alone (`initial="calculated"`), readable
    /// from initialization on.
    pub fn calculated_parameter(mut self) -> Self {
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Calculated);
        self
    }

    /// An input, held over each communication step.
    pub fn input(mut self) -> Self {
        self.causality = Causality::Input;
        if self.variability == Variability::Continuous
            && !matches!(self.access, Access::Real { .. })
        {
            self.variability = Variability::Discrete;
        }
        self
    }

    /// An output computed by the model (`initial="calculated"`).
    pub fn output(mut self, dependencies: Dependencies) -> Self {
        self.causality = Causality::Output;
        self.initial = Some(Initial::Calculated);
        self.dependencies = dependencies;
        if !matches!(self.access, Access::Real { .. }) {
            self.variability = Variability::Discrete;
        }
        self
    }

    /// An output that is also a state with an exact start value the importer may set
    /// before initialization.
    pub fn state_output(mut self) -> Self {
        self.causality = Causality::Output;
        self.initial = Some(Initial::Exact);
        self.dependencies = Dependencies::None;
        self
    }

    pub fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    /// The knowns (inputs, and continuous states under Model Exchange) it depends on:
    /// for a state output or a state derivative.
    pub fn dependencies(mut self, dependencies: Dependencies) -> Self {
        self.dependencies = dependencies;
        self
    }

    /// The unit importers show the value in; it must be a display unit of `unit` in the
    /// export layer's unit table (`deg` of `rad`).
    pub fn display_unit(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }

    /// The smallest value the model accepts; `fmi2SetReal`/`fmi2SetInteger` refuse less.
    pub fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// The largest value the model accepts; `fmi2SetReal`/`fmi2SetInteger` refuse more.
    pub fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    /// How to write a Real variable.
    pub fn set_real(mut self, set: fn(&mut M, usize, f64)) -> Self {
        match &mut self.access {
            Access::Real { set: s, .. } => *s = Some(set),
            _ => panic!("set_real on the non-Real variable {}", self.name),
        }
        self
    }

    pub fn set_integer(mut self, set: fn(&mut M, i32)) -> Self {
        match &mut self.access {
            Access::Integer { set: s, .. } => *s = Some(set),
            _ => panic!("set_integer on the non-Integer variable {}", self.name),
        }
        self
    }

    pub fn set_boolean(mut self, set: fn(&mut M, bool)) -> Self {
        match &mut self.access {
            Access::Boolean { set: s, .. } => *s = Some(set),
            _ => panic!("set_boolean on the non-Boolean variable {}", self.name),
        }
        self
    }
}

/// What `fmi2GetReal` needs of a Real variable, in 16 bytes: its loop reads these, four to
/// a cache line, instead of the [`Variable`]s, which span several each.
pub struct RealReader<M> {
    pub get: fn(&M, usize) -> f64,
    /// [`Variable::element`].
    pub element: u32,
    /// [`Variable::is_computed`].
    pub computed: bool,
}

/// All variables of one model, indexed by value reference (the value reference of a
/// variable is its position in the table).
pub struct VariableTable<M> {
    variables: Vec<Variable<M>>,
    /// By value reference as well: `Some` for the Real variables.
    real_readers: Vec<Option<RealReader<M>>>,
}

impl<M> Default for VariableTable<M> {
    fn default() -> Self {
        VariableTable {
            variables: Vec::new(),
            real_readers: Vec::new(),
        }
    }
}

impl<M> VariableTable<M> {
    /// Adds a declaration, expanding arrays into scalar variables with structured names.
    ///
    /// Panics on a declaration that breaks FMI's rules (a settable output without an exact
    /// start, an input without a setter): that is a bug in the model's table, caught by the
    /// model's own tests and the packager, never at run time in an importer.
    pub fn add(&mut self, declaration: Declaration<M>) -> &mut Self {
        let settable = match declaration.access {
            Access::Real { set, .. } => set.is_some(),
            Access::Integer { set, .. } => set.is_some(),
            Access::Boolean { set, .. } => set.is_some(),
        };
        let needs_setter = matches!(
            declaration.causality,
            Causality::Parameter | Causality::Input
        ) || declaration.initial == Some(Initial::Exact);
        assert_eq!(
            settable, needs_setter,
            "variable {}: a setter is required exactly for parameters, inputs and exact-start outputs",
            declaration.name
        );
        for (suffix, element) in declaration.shape.elements() {
            // A derivative `der(x)` names its elements `der(x[1])` (FMI 2.0, 2.2.9).
            let name = match declaration
                .name
                .strip_prefix("der(")
                .and_then(|n| n.strip_suffix(')'))
            {
                Some(state) => format!("der({state}{suffix})"),
                None => format!("{}{}", declaration.name, suffix),
            };
            assert!(
                self.variables.iter().all(|v| v.name != name),
                "variable {name} declared twice"
            );
            let variable = Variable {
                name,
                declared_name: declaration.name,
                shape: declaration.shape,
                description: declaration.description.to_owned(),
                causality: declaration.causality,
                variability: declaration.variability,
                initial: declaration.initial,
                unit: declaration.unit,
                display_unit: declaration.display_unit,
                min: declaration.min,
                max: declaration.max,
                dependencies: declaration.dependencies,
                element,
                access: declaration.access,
            };
            self.real_readers.push(match variable.access {
                Access::Real { get, .. } => Some(RealReader {
                    get,
                    element: u32::try_from(element).expect("fewer than 2^32 elements"),
                    computed: variable.is_computed(),
                }),
                _ => None,
            });
            self.variables.push(variable);
        }
        self
    }

    pub fn variables(&self) -> &[Variable<M>] {
        &self.variables
    }

    /// How each Real variable is read, by value reference (`None` for the others).
    pub fn real_readers(&self) -> &[Option<RealReader<M>>] {
        &self.real_readers
    }

    /// The variable with this value reference.
    pub fn get(&self, value_reference: u32) -> Option<&Variable<M>> {
        self.variables.get(value_reference as usize)
    }

    /// The value reference of the variable with this name.
    pub fn value_reference(&self, name: &str) -> Option<u32> {
        self.variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32)
    }

    pub fn len(&self) -> usize {
        self.variables.len()
    }

    pub fn is_empty(&self) -> bool {
        self.variables.is_empty()
    }

    /// Whether `output` directly depends on `input`.
    pub fn depends_on(&self, output: &Variable<M>, input: &Variable<M>) -> bool {
        input.causality == Causality::Input && self.names(output, input)
    }

    /// Whether the dependencies of `unknown` name `known` (an input, or a continuous state
    /// of a Model Exchange model).
    pub fn names(&self, unknown: &Variable<M>, known: &Variable<M>) -> bool {
        unknown.dependencies.cover(unknown.element, known)
    }
}
