//! Value access: reading and writing Reals, Integers and Booleans by table index (the FMI
//! 2.0 value reference; FMI 3.0's front end expands its arrays to these first), with the
//! checks of value references, types, values and settability.

use super::{Instance, Refusal, describe_real};
use crate::core::machine::Phase;
use crate::core::model::Model;
use crate::core::status::Status;
use crate::core::variables::{Access, BaseType, Causality, Initial, RealReader, Variable};

/// The C Boolean values, as both standards give them.
const TRUE: i32 = 1;
const FALSE: i32 = 0;

/// What the read loop of [`Instance::get_values`] needs of a variable of one base type.
trait Reader<M> {
    type Value: Copy;
    /// [`Variable::is_computed`].
    fn is_computed(&self) -> bool;
    /// The value; `Err` carries a Real that is not a finite number.
    fn read(&self, model: &M) -> Result<Self::Value, f64>;
}

impl<M> Reader<M> for &RealReader<M> {
    type Value = f64;
    #[inline(always)]
    fn is_computed(&self) -> bool {
        self.computed
    }
    #[inline(always)]
    fn read(&self, model: &M) -> Result<f64, f64> {
        let value = (self.get)(model, self.element as usize);
        if value.is_finite() {
            Ok(value)
        } else {
            Err(value)
        }
    }
}

/// The getter of an Integer or a Boolean variable, with [`Variable::is_computed`]. Both are
/// read as C `int`: a Boolean as 1 or 0 (`i32::from(bool)`).
enum DiscreteReader<M> {
    Integer(fn(&M) -> i32, bool),
    Boolean(fn(&M) -> bool, bool),
}

impl<M> Reader<M> for DiscreteReader<M> {
    type Value = i32;
    fn is_computed(&self) -> bool {
        match *self {
            DiscreteReader::Integer(_, computed) | DiscreteReader::Boolean(_, computed) => computed,
        }
    }
    fn read(&self, model: &M) -> Result<i32, f64> {
        Ok(match *self {
            DiscreteReader::Integer(get, _) => get(model),
            DiscreteReader::Boolean(get, _) => i32::from(get(model)),
        })
    }
}

/// Why a variable cannot be written now.
#[derive(Clone, Copy)]
enum NotSettable {
    FixedParameter,
    /// An output's start value after initialization.
    StartAfterInitialization,
    /// A variable the model computes.
    Computed,
}

impl<M: Model> Instance<M> {
    /// The variable behind `value_reference`, of type `expected`: an index into the table.
    /// The message of a refusal is built out of line ([`Instance::lookup_refusal`]), so that
    /// this check stays a bounds and type test in the loops of the value functions.
    #[inline(always)]
    fn lookup(
        &self,
        value_reference: u32,
        expected: BaseType,
    ) -> Result<&'static Variable<M>, Refusal> {
        let table = self.table;
        match table.get(value_reference) {
            Some(variable) if variable.base_type() == expected => Ok(variable),
            _ => Err(self.lookup_refusal(value_reference, expected)),
        }
    }

    #[cold]
    #[inline(never)]
    fn lookup_refusal(&self, value_reference: u32, expected: BaseType) -> Refusal {
        match self.table.get(value_reference) {
            None => format!(
                "value reference {value_reference} is unknown: {} has value references 0 to {}",
                M::INFO.model_identifier,
                self.table.len().saturating_sub(1)
            ),
            Some(variable) => {
                let (words, actual) = (self.words, self.words.base_type(variable.base_type()));
                format!(
                    "value reference {value_reference} is {} of type {actual}, not {}: use {p}Get{actual}/{p}Set{actual}",
                    variable.name,
                    words.base_type(expected),
                    p = words.prefix,
                )
            }
        }
    }

    /// `variable`, the table entry `value_reference`, for a log line, as the front end's
    /// importer knows it: e.g. `y[1] (value reference 17)` for FMI 2.0 and
    /// `y[1] (value reference 5, element 1 of 3)` for FMI 3.0, whose `y` is one array variable.
    #[cold]
    #[inline(never)]
    fn describe_variable(&self, value_reference: u32, variable: &Variable<M>) -> String {
        self.names.describe(value_reference, &variable.name)
    }

    /// Brings the computed variables up to date; `Err` carries the model's reason.
    #[inline(always)]
    pub(super) fn update_values(&mut self) -> Result<(), String> {
        if self.values_dirty {
            let time = self.time;
            self.model.calculate_values(time)?;
            self.values_dirty = false;
        }
        Ok(())
    }

    /// The refusal of a read of a Real that evaluated to NaN or an infinity.
    #[cold]
    #[inline(never)]
    fn not_finite(&self, value_reference: u32, value: f64) -> Refusal {
        let name = self
            .table
            .get(value_reference)
            .map_or("?", |v| v.name.as_str());
        format!(
            "{name} evaluated to {}; check the parameters and inputs that it depends on",
            describe_real(value)
        )
    }

    /// The refusal of a read whose computed variables cannot be computed, naming them.
    #[cold]
    #[inline(never)]
    fn not_computed(&self, value_references: &[u32], reason: &str) -> Refusal {
        let names: Vec<&str> = value_references
            .iter()
            .filter_map(|&vr| self.table.get(vr))
            .filter(|variable| variable.is_computed())
            .map(|variable| variable.name.as_str())
            .collect();
        format!(
            "cannot compute the outputs: {reason}. Not read: {}; parameters, states and inputs are read back",
            names.join(", ")
        )
    }

    /// Reads values of one base type into `values`. `find` looks a value reference up:
    /// `None` if it is unknown or of another type.
    #[inline(always)]
    fn get_values<R: Reader<M>>(
        &mut self,
        expected: BaseType,
        value_references: &[u32],
        values: &mut [R::Value],
        find: impl Fn(u32) -> Option<R>,
    ) -> Result<Status, Refusal> {
        // The common case in one pass: one lookup per value reference, the model's
        // calculation at the first computed variable if the values are dirty. Anything
        // else (a value reference refused, a calculation that fails, a value that is not
        // a finite number) is left to the careful reading, which starts over (reading
        // has no effect) and refuses in the order it documents.
        for (&value_reference, value) in value_references.iter().zip(values.iter_mut()) {
            let Some(reader) = find(value_reference) else {
                return self.get_values_carefully(expected, value_references, values, find);
            };
            if reader.is_computed() && self.update_values().is_err() {
                return self.get_values_carefully(expected, value_references, values, find);
            }
            match reader.read(&self.model) {
                Ok(v) => *value = v,
                Err(_) => {
                    return self.get_values_carefully(expected, value_references, values, find);
                }
            }
        }
        Ok(Status::Ok)
    }

    /// [`Instance::get_values`] when something is refused: every value reference is checked
    /// first (the first unknown one or one of another type is refused), then the model
    /// calculates if a computed variable is asked for, then the values are read: the first
    /// that is not a finite number is refused, and if the calculation failed, the computed
    /// variables are refused (all named) after the others were read.
    #[cold]
    #[inline(never)]
    fn get_values_carefully<R: Reader<M>>(
        &mut self,
        expected: BaseType,
        value_references: &[u32],
        values: &mut [R::Value],
        find: impl Fn(u32) -> Option<R>,
    ) -> Result<Status, Refusal> {
        let mut computed_asked = false;
        for &value_reference in value_references {
            let reader = find(value_reference)
                .ok_or_else(|| self.lookup_refusal(value_reference, expected))?;
            computed_asked |= reader.is_computed();
        }
        // Only computed variables need the model's calculation, and only they are refused
        // when it fails (a refused exit from initialization leaves parameters that cannot
        // be computed with, but can be read back).
        let computed = if computed_asked {
            self.update_values()
        } else {
            Ok(())
        };
        for (&value_reference, value) in value_references.iter().zip(values.iter_mut()) {
            let reader = find(value_reference)
                .ok_or_else(|| self.lookup_refusal(value_reference, expected))?;
            if computed.is_ok() || !reader.is_computed() {
                *value = reader
                    .read(&self.model)
                    .map_err(|v| self.not_finite(value_reference, v))?;
            }
        }
        computed.map_err(|reason| self.not_computed(value_references, &reason))?;
        Ok(Status::Ok)
    }

    pub fn get_reals(
        &mut self,
        value_references: &[u32],
        values: &mut [f64],
    ) -> Result<Status, Refusal> {
        let readers = self.table.real_readers();
        self.get_values(
            BaseType::Real,
            value_references,
            values,
            move |value_reference| readers.get(value_reference as usize)?.as_ref(),
        )
    }

    pub fn get_integers(
        &mut self,
        value_references: &[u32],
        values: &mut [i32],
    ) -> Result<Status, Refusal> {
        self.get_discrete(BaseType::Integer, value_references, values)
    }

    /// Reads Booleans as C `int`s, 1 or 0.
    pub fn get_booleans(
        &mut self,
        value_references: &[u32],
        values: &mut [i32],
    ) -> Result<Status, Refusal> {
        self.get_discrete(BaseType::Boolean, value_references, values)
    }

    /// [`Instance::get_values`] of the Integer or the Boolean variables (`expected`).
    #[inline(always)]
    fn get_discrete(
        &mut self,
        expected: BaseType,
        value_references: &[u32],
        values: &mut [i32],
    ) -> Result<Status, Refusal> {
        let variables = self.table.variables();
        let find = move |value_reference: u32| {
            let variable = variables.get(value_reference as usize)?;
            let computed = variable.is_computed();
            match variable.access {
                Access::Integer { get, .. } if expected == BaseType::Integer => {
                    Some(DiscreteReader::Integer(get, computed))
                }
                Access::Boolean { get, .. } if expected == BaseType::Boolean => {
                    Some(DiscreteReader::Boolean(get, computed))
                }
                _ => None,
            }
        };
        self.get_values(expected, value_references, values, find)
    }

    /// Reading or writing Strings: this layer's FMUs have none, so every value reference
    /// is refused.
    pub fn no_strings(&self, value_references: &[u32]) -> Result<Status, Refusal> {
        match value_references.first() {
            None => Ok(Status::Ok),
            Some(&vr) => Err(self.no_string_variable(vr)),
        }
    }

    fn no_string_variable(&self, value_reference: u32) -> Refusal {
        match self.table.get(value_reference) {
            Some(variable) => format!(
                "value reference {value_reference} is {} of type {}, not String: {} has no String variables",
                variable.name,
                self.words.base_type(variable.base_type()),
                M::INFO.model_identifier
            ),
            None => format!(
                "value reference {value_reference} is unknown; {} has no String variables",
                M::INFO.model_identifier
            ),
        }
    }

    /// The settability rule (FMI 2.0, 2.2.7 and 4.2.4; FMI 3.0, 2.4.7.4): `None` when
    /// `variable` may be written now, else why not.
    #[inline(always)]
    fn not_settable(&self, variable: &Variable<M>) -> Option<NotSettable> {
        let before_initialization =
            matches!(self.phase, Phase::Instantiated | Phase::InitializationMode);
        match variable.causality {
            Causality::Input => None,
            Causality::Parameter => (!before_initialization).then_some(NotSettable::FixedParameter),
            _ if variable.initial == Some(Initial::Exact) => {
                (!before_initialization).then_some(NotSettable::StartAfterInitialization)
            }
            _ => Some(NotSettable::Computed),
        }
    }

    /// The message of a write that [`Instance::not_settable`] refuses.
    #[cold]
    #[inline(never)]
    fn refuse_setting(
        &self,
        value_reference: u32,
        variable: &Variable<M>,
        reason: NotSettable,
    ) -> Refusal {
        let (named, words) = (
            self.describe_variable(value_reference, variable),
            self.words,
        );
        let phase = words.phase(self.phase);
        match reason {
            NotSettable::FixedParameter => format!(
                "{named} is a fixed parameter: it can be set only before {}, and the instance is in {phase}; \
                 call {} to change it",
                words.exit_initialization_mode, words.reset
            ),
            NotSettable::StartAfterInitialization => format!(
                "{named} is an output; its start value can be set only before {}, and the instance is in {phase}",
                words.exit_initialization_mode
            ),
            NotSettable::Computed => format!(
                "{named} is {} computed by the FMU and cannot be set",
                match variable.causality {
                    Causality::Output => "an output",
                    Causality::CalculatedParameter => "a calculatedParameter",
                    _ => "a local variable",
                }
            ),
        }
    }

    /// Writes values of one base type, all or nothing: every value is checked first.
    fn set_values<T: Copy>(
        &mut self,
        expected: BaseType,
        value_references: &[u32],
        values: &[T],
        check: impl Fn(&Variable<M>, T) -> Result<(), Refusal>,
        write: impl Fn(&mut M, &Variable<M>, T),
    ) -> Result<Status, Refusal> {
        for (i, (&value_reference, &value)) in value_references.iter().zip(values).enumerate() {
            let variable = self.lookup(value_reference, expected)?;
            check(variable, value).map_err(|message| {
                let named = self.describe_variable(value_reference, variable);
                format!("value[{i}]: {named} {message}")
            })?;
            if let Some(reason) = self.not_settable(variable) {
                return Err(self.refuse_setting(value_reference, variable, reason));
            }
        }
        for (&value_reference, &value) in value_references.iter().zip(values) {
            let variable = self.lookup(value_reference, expected)?;
            write(&mut self.model, variable, value);
        }
        if !value_references.is_empty() {
            self.values_dirty = true;
        }
        Ok(Status::Ok)
    }

    pub fn set_reals(
        &mut self,
        value_references: &[u32],
        values: &[f64],
    ) -> Result<Status, Refusal> {
        self.set_values(
            BaseType::Real,
            value_references,
            values,
            |variable, value| {
                if !value.is_finite() {
                    return Err(format!(
                        "= {}: values must be finite numbers",
                        describe_real(value)
                    ));
                }
                if let Some(min) = variable.min.filter(|&min| value < min) {
                    return Err(format!("= {value} is below its minimum {min}"));
                }
                if let Some(max) = variable.max.filter(|&max| value > max) {
                    return Err(format!("= {value} is above its maximum {max}"));
                }
                Ok(())
            },
            |model, variable, value| {
                if let Access::Real { set: Some(set), .. } = variable.access {
                    set(model, variable.element, value);
                }
            },
        )
    }

    pub fn set_integers(
        &mut self,
        value_references: &[u32],
        values: &[i32],
    ) -> Result<Status, Refusal> {
        self.set_values(
            BaseType::Integer,
            value_references,
            values,
            |variable, value| {
                let value = f64::from(value);
                if variable.min.is_some_and(|min| value < min)
                    || variable.max.is_some_and(|max| value > max)
                {
                    return Err(format!(
                        "= {value} is outside its range {} to {}",
                        variable.min.unwrap_or(f64::NEG_INFINITY),
                        variable.max.unwrap_or(f64::INFINITY)
                    ));
                }
                Ok(())
            },
            |model, variable, value| {
                if let Access::Integer { set: Some(set), .. } = variable.access {
                    set(model, value);
                }
            },
        )
    }

    /// Writes Booleans given as C `int`s: anything but 1 or 0 is refused.
    pub fn set_booleans(
        &mut self,
        value_references: &[u32],
        values: &[i32],
    ) -> Result<Status, Refusal> {
        let words = self.words;
        self.set_values(
            BaseType::Boolean,
            value_references,
            values,
            |_, value| match value {
                TRUE | FALSE => Ok(()),
                other => Err(format!("= {other} is neither {}", words.boolean_values)),
            },
            |model, variable, value| {
                if let Access::Boolean { set: Some(set), .. } = variable.access {
                    set(model, value == TRUE);
                }
            },
        )
    }
}
