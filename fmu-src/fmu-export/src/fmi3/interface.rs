//! FMI 3.0's view of a model's variable table: each declaration is one variable (`x`, a
//! Float64 array of 3, instead of FMI 2.0's `x[1]`..`x[3]`), and value reference 0 is the
//! independent variable `time`.

use super::ffi::ValueReference;
use crate::core::instance::{Refusal, VariableNames};
use crate::core::model::Model;
use crate::core::variables::{BaseType, Shape, VariableTable};

/// The value reference of `time`, the independent variable FMI 3.0 requires.
pub const TIME_VALUE_REFERENCE: u32 = 0;

/// The FMI 3.0 element name of a base type.
pub fn type_name(base_type: BaseType) -> &'static str {
    super::WORDS.base_type(base_type)
}

/// One FMI 3.0 variable: a declaration of the table, `count` consecutive table entries.
#[derive(Clone, Debug)]
pub struct ArrayVariable {
    pub name: &'static str,
    /// The table index (FMI 2.0 value reference) of the first element.
    pub first: usize,
    pub count: usize,
    pub shape: Shape,
    pub base_type: BaseType,
}

/// What an FMI 3.0 value reference names.
#[derive(Clone, Copy, Debug)]
pub enum Resolved<'a> {
    Time,
    Array(&'a ArrayVariable),
}

/// The FMI 3.0 variables of a table, in value-reference order from 1 on (0 is `time`).
pub struct Interface {
    pub arrays: Vec<ArrayVariable>,
}

impl Interface {
    pub fn new<M>(table: &VariableTable<M>) -> Self {
        let mut arrays: Vec<ArrayVariable> = Vec::new();
        for (index, variable) in table.variables().iter().enumerate() {
            match arrays.last_mut() {
                Some(last) if last.name == variable.declared_name => last.count += 1,
                _ => arrays.push(ArrayVariable {
                    name: variable.declared_name,
                    first: index,
                    count: 1,
                    shape: variable.shape,
                    base_type: variable.base_type(),
                }),
            }
        }
        Interface { arrays }
    }

    /// The FMI 3.0 value reference of `arrays[index]`.
    pub fn value_reference(index: usize) -> u32 {
        u32::try_from(index + 1).expect("fewer than 2^32 variables")
    }

    pub fn resolve(&self, value_reference: u32) -> Option<Resolved<'_>> {
        if value_reference == TIME_VALUE_REFERENCE {
            return Some(Resolved::Time);
        }
        self.arrays
            .get(value_reference as usize - 1)
            .map(Resolved::Array)
    }

    /// The FMI 3.0 variable that holds the table entry `table_index` (its FMI 2.0 value
    /// reference): its value reference, the variable and the element's index in it.
    pub fn locate(&self, table_index: u32) -> Option<(u32, &ArrayVariable, usize)> {
        let index = table_index as usize;
        let position = self.arrays.partition_point(|a| a.first + a.count <= index);
        let array = self.arrays.get(position)?;
        Some((Self::value_reference(position), array, index - array.first))
    }

    /// The FMI 3.0 value reference of the variable `name`.
    pub fn value_reference_of(&self, name: &str) -> Option<u32> {
        if name == "time" {
            return Some(TIME_VALUE_REFERENCE);
        }
        self.arrays
            .iter()
            .position(|a| a.name == name)
            .map(Self::value_reference)
    }

    /// The table entries behind FMI 3.0 value references of type `expected`, `None` for
    /// `time`. Refused when a reference is unknown or of another type, when `time` is
    /// written (`writing` names the function), or when `n_values` (the argument
    /// `length_name`) is not the references' total element count.
    pub fn elements<M: Model>(
        &self,
        value_references: &[ValueReference],
        expected: BaseType,
        (length_name, n_values): (&str, usize),
        writing: Option<&str>,
    ) -> Result<Vec<Option<u32>>, Refusal> {
        let mut elements = Vec::with_capacity(n_values);
        for &vr in value_references {
            match self.resolve(vr) {
                None => {
                    return Err(format!(
                        "value reference {vr} is unknown: {} has value references 0 to {}",
                        M::INFO.model_identifier,
                        self.arrays.len()
                    ));
                }
                Some(Resolved::Time) if expected != BaseType::Real => {
                    return Err(format!(
                        "value reference {vr} is time, of type Float64: use fmi3GetFloat64"
                    ));
                }
                Some(Resolved::Time) if writing.is_some() => {
                    return Err(format!(
                        "value reference {vr} is time, the independent variable: it starts at fmi3EnterInitializationMode's \
                         startTime and advances with fmi3DoStep; {} cannot set it",
                        writing.unwrap_or_default()
                    ));
                }
                Some(Resolved::Time) => elements.push(None),
                Some(Resolved::Array(array)) if array.base_type != expected => {
                    let actual = type_name(array.base_type);
                    return Err(format!(
                        "value reference {vr} is {} of type {actual}, not {}: use fmi3Get{actual}/fmi3Set{actual}",
                        array.name,
                        type_name(expected)
                    ));
                }
                Some(Resolved::Array(array)) => elements
                    .extend((array.first..array.first + array.count).map(|i| Some(i as u32))),
            }
        }
        if elements.len() != n_values {
            return Err(format!(
                "{length_name} = {n_values}, but the {} value references name {} values (an array counts all of its elements)",
                value_references.len(),
                elements.len()
            ));
        }
        Ok(elements)
    }
}

/// A table entry is named with its FMI 3.0 value reference and, in an array, its element.
impl VariableNames for Interface {
    fn describe(&self, table_index: u32, name: &str) -> String {
        match self.locate(table_index) {
            None => format!("{name} (value reference {table_index})"),
            Some((value_reference, array, _)) if array.count == 1 => {
                format!("{name} (value reference {value_reference})")
            }
            Some((value_reference, array, element)) => format!(
                "{name} (value reference {value_reference}, element {} of {})",
                element + 1,
                array.count
            ),
        }
    }
}
