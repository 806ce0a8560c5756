//! Parameter checks shared by every model. Messages name the FMI variable, the value that came
//! and what is expected, so that they can go to the log as they are.

use nalgebra::{Matrix3, Vector3};

use crate::ParameterError;

/// FMI names of the elements of the tool offset `d[1..3]`.
pub(crate) const TOOL_OFFSET_NAMES: [&str; 3] = ["d[1]", "d[2]", "d[3]"];

const INERTIA_NAMES: [[&str; 3]; 3] = [
    ["J[1,1]", "J[1,2]", "J[1,3]"],
    ["J[2,1]", "J[2,2]", "J[2,3]"],
    ["J[3,1]", "J[3,2]", "J[3,3]"],
];

/// Relative asymmetry of `J` that is still taken for round-off.
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// Smallest Cholesky pivot of `J`, relative to its largest element, taken as positive.
const PIVOT_TOLERANCE: f64 = 1e-12;

/// Declares an enumeration that a model reads from an FMI Integer parameter: each variant
/// with its code and the words that name it in the refusal of any other code, and
/// `TryFrom<i32>` and `From<_> for i32` from that one list.
macro_rules! coded_enum {
    (
        $(#[$meta:meta])*
        pub enum $enum:ident for $parameter:literal {
            $($(#[$variant_meta:meta])* $variant:ident = $code:literal, $words:literal;)+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        pub enum $enum {
            $($(#[$variant_meta])* $variant,)+
        }

        impl TryFrom<i32> for $enum {
            type Error = $crate::ParameterError;

            fn try_from(code: i32) -> Result<Self, $crate::ParameterError> {
                match code {
                    $($code => Ok(Self::$variant),)+
                    _ => Err($crate::validate::not_a_code($parameter, code, &[$(($code, $words)),+])),
                }
            }
        }

        impl From<$enum> for i32 {
            fn from(value: $enum) -> i32 {
                match value {
                    $($enum::$variant => $code,)+
                }
            }
        }
    };
}
pub(crate) use coded_enum;

/// `shape = 4 must be 1 (saddle), 2 (hold) or 3 (approach)`.
pub(crate) fn not_a_code(
    parameter: &'static str,
    code: i32,
    choices: &[(i32, &str)],
) -> ParameterError {
    let named: Vec<String> = choices
        .iter()
        .map(|(code, words)| format!("{code} ({words})"))
        .collect();
    let (last, rest) = named
        .split_last()
        .expect("a coded enumeration has variants");
    let choices = if rest.is_empty() {
        last.clone()
    } else {
        format!("{} or {last}", rest.join(", "))
    };
    refuse(parameter, format!("{parameter} = {code} must be {choices}"))
}

pub(crate) fn refuse(parameter: &'static str, message: String) -> ParameterError {
    ParameterError { parameter, message }
}

pub(crate) fn finite(
    parameter: &'static str,
    value: f64,
    meaning: &str,
) -> Result<(), ParameterError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(refuse(
            parameter,
            format!("{parameter} = {value} must be a finite number ({meaning})"),
        ))
    }
}

pub(crate) fn positive(
    parameter: &'static str,
    value: f64,
    meaning: &str,
) -> Result<(), ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(refuse(
            parameter,
            format!("{parameter} = {value} must be a finite number > 0 ({meaning})"),
        ))
    }
}

pub(crate) fn non_negative(
    parameter: &'static str,
    value: f64,
    meaning: &str,
) -> Result<(), ParameterError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(refuse(
            parameter,
            format!("{parameter} = {value} must be a finite number >= 0 ({meaning})"),
        ))
    }
}

pub(crate) fn finite_vector(
    names: &[&'static str; 3],
    vector: &Vector3<f64>,
    meaning: &str,
) -> Result<(), ParameterError> {
    names
        .iter()
        .zip(vector.iter())
        .try_for_each(|(&name, &value)| finite(name, value, meaning))
}

/// The body-frame inertia tensor: finite, symmetric and positive definite.
pub(crate) fn inertia(inertia: &Matrix3<f64>) -> Result<(), ParameterError> {
    const MEANING: &str = "the body-frame inertia tensor in kg m^2";
    for (i, names) in INERTIA_NAMES.iter().enumerate() {
        for (j, &name) in names.iter().enumerate() {
            finite(name, inertia[(i, j)], MEANING)?;
        }
    }
    let tolerance = SYMMETRY_TOLERANCE * inertia.amax();
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        let (upper, lower) = (inertia[(i, j)], inertia[(j, i)]);
        if (upper - lower).abs() > tolerance {
            return Err(refuse(
                "J",
                format!(
                    "J must be symmetric ({MEANING}), but {} = {upper} and {} = {lower}",
                    INERTIA_NAMES[i][j], INERTIA_NAMES[j][i]
                ),
            ));
        }
    }
    // Cholesky alone accepts a singular J whose last pivot rounds to a tiny positive number.
    let smallest_pivot = inertia
        .cholesky()
        .map_or(0.0, |factor| factor.l().diagonal().map(|l| l * l).min());
    if smallest_pivot <= PIVOT_TOLERANCE * inertia.amax() {
        return Err(refuse(
            "J",
            format!(
                "J = {} must be positive definite ({MEANING}): its Cholesky factorisation fails",
                matrix_text(inertia)
            ),
        ));
    }
    Ok(())
}

/// The vehicle model every law and the plant carry: mass, inertia and tool offset.
pub(crate) fn vehicle(
    mass: f64,
    inertia_tensor: &Matrix3<f64>,
    tool_offset: &Vector3<f64>,
) -> Result<(), ParameterError> {
    positive("m", mass, "the vehicle's mass in kg")?;
    inertia(inertia_tensor)?;
    finite_vector(
        &TOOL_OFFSET_NAMES,
        tool_offset,
        "the tool-tip offset from the centre of mass, in the body frame, in m",
    )
}

fn matrix_text(m: &Matrix3<f64>) -> String {
    let row = |i: usize| format!("[{}, {}, {}]", m[(i, 0)], m[(i, 1)], m[(i, 2)]);
    format!("[{}, {}, {}]", row(0), row(1), row(2))
}

#[cfg(test)]
mod tests {
    use crate::rotator::RotationAxis;
    use crate::trajectory::TrajectoryShape;

    #[test]
    fn coded_enumerations_round_trip_and_name_every_code_in_the_refusal() {
        for axis in [RotationAxis::North, RotationAxis::East] {
            assert_eq!(RotationAxis::try_from(i32::from(axis)), Ok(axis));
        }
        for shape in [
            TrajectoryShape::Saddle,
            TrajectoryShape::Hold,
            TrajectoryShape::Approach,
        ] {
            assert_eq!(TrajectoryShape::try_from(i32::from(shape)), Ok(shape));
        }
        let axis = RotationAxis::try_from(3).unwrap_err();
        assert_eq!(axis.parameter, "axis");
        assert_eq!(
            axis.message,
            "axis = 3 must be 1 (N-axis, screwdriver) or 2 (E-axis, vertical jack)"
        );
        let shape = TrajectoryShape::try_from(0).unwrap_err();
        assert_eq!(shape.parameter, "shape");
        assert_eq!(
            shape.message,
            "shape = 0 must be 1 (saddle), 2 (hold) or 3 (approach)"
        );
    }
}
