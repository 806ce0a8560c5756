//! FMI 2.0's words in FMI 3.0's: the instance's state machine and checks are shared by both
//! front ends and phrase their log lines and descriptions in FMI 2.0 terms; an FMI 3.0
//! importer reads them with the FMI 3.0 names of the same functions, statuses and states.

use std::borrow::Cow;

/// `(FMI 2.0 word, FMI 3.0 word)`; any other word starting with `fmi2` gets the prefix `fmi3`.
const WORDS: &[(&str, &str)] = &[
    ("fmi2Instantiate", "fmi3InstantiateCoSimulation"),
    ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
    ("fmi2GetReal", "fmi3GetFloat64"),
    ("fmi2SetReal", "fmi3SetFloat64"),
    ("fmi2GetInteger", "fmi3GetInt32"),
    ("fmi2SetInteger", "fmi3SetInt32"),
    ("fmi2GetFMUstate", "fmi3GetFMUState"),
    ("fmi2SetFMUstate", "fmi3SetFMUState"),
    ("fmi2FreeFMUstate", "fmi3FreeFMUState"),
    ("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"),
    ("fmi2SerializeFMUstate", "fmi3SerializeFMUState"),
    ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
    ("fmi2FMUstate", "fmi3FMUState"),
    ("fmi2Terminated", "terminateSimulation"),
    ("fmi2LastSuccessfulTime", "lastSuccessfulTime"),
    ("fmi2GetRealStatus", "fmi3DoStep's lastSuccessfulTime"),
    ("fmi2CoSimulation", "fmi3InstantiateCoSimulation"),
    ("StepComplete", "StepMode"),
    ("StepFailed", "StepDiscarded"),
    ("GUID", "instantiationToken"),
    // Model Exchange and the directional derivatives: functions and arguments.
    ("fmi2ModelExchange", "fmi3InstantiateModelExchange"),
    ("fmi2GetDerivatives", "fmi3GetContinuousStateDerivatives"),
    ("fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates"),
    ("nx", "nContinuousStates"),
    ("ni", "nEventIndicators"),
    ("dvKnown", "seed"),
    ("dvUnknown", "sensitivity"),
    ("vKnown_ref", "knowns"),
    ("vUnknown_ref", "unknowns"),
    ("fmuGUID", "instantiationToken"),
];

/// `text` with every FMI 2.0 word replaced by its FMI 3.0 counterpart.
pub fn translate(text: &str) -> Cow<'_, str> {
    if !text.contains("fmi2") && !text.contains("Step") && !text.contains("GUID") {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 16);
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_alphanumeric() || c == '_') {
        out.push_str(&rest[..start]);
        let word_and_rest = &rest[start..];
        let end = word_and_rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(word_and_rest.len());
        let word = &word_and_rest[..end];
        match WORDS.iter().find(|(fmi2, _)| *fmi2 == word) {
            Some((_, fmi3)) => out.push_str(fmi3),
            None => match word.strip_prefix("fmi2") {
                Some(tail) => {
                    out.push_str("fmi3");
                    out.push_str(tail);
                }
                None => out.push_str(word),
            },
        }
        rest = &word_and_rest[end..];
    }
    out.push_str(rest);
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::translate;

    #[test]
    fn fmi2_words_become_fmi3_words() {
        assert_eq!(
            translate(
                "fmi2DoStep: not allowed in state StepComplete; fmi2Terminated is true, fmi2Discard"
            ),
            "fmi3DoStep: not allowed in state StepMode; terminateSimulation is true, fmi3Discard"
        );
        assert_eq!(
            translate("call fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance (GUID {1-2})"),
            "call fmi3Reset, fmi3SetFMUState or fmi3FreeInstance (instantiationToken {1-2})"
        );
        assert_eq!(translate("x = 1.5e-3 m"), "x = 1.5e-3 m");
        assert_eq!(
            translate("fmi2GetDerivatives: nx = 12, but QuadrotorTool has 13; dvKnown[0] = NaN"),
            "fmi3GetContinuousStateDerivatives: nContinuousStates = 12, but QuadrotorTool has 13; seed[0] = NaN"
        );
    }
}
