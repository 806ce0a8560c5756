//! `Panicking`: a test fixture FMU, exported by the same layer as the project's FMUs and
//! built like them (`build-scripts/build-fmus.sh`), but never packaged. Its `fmi2DoStep`
//! panics while the input `trigger` is positive, so that `fmu-host`'s `tests/unload.rs` can
//! check that a panic in a shipped-configuration binary still reaches the FMI logger and
//! leaves nothing behind once the binary is unloaded; `fmu-export`'s `tests/panic.rs` drives
//! the same model in process. Its modelDescription is checked in
//! next to it (`modelDescription.xml`; a unit test keeps it current).
#![allow(non_snake_case)]

use fmu_export::{
    Declaration, DefaultExperiment, Dependencies, Model, ModelInfo, Shape, StepOutcome,
    VariableTable,
};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Panicking {
    trigger: f64,
}

impl Model for Panicking {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Panicking",
        description: "A test fixture: fmi2DoStep panics while trigger > 0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 1e-3,
        },
        documentation_html: "",
    };

    fn new() -> Self {
        Panicking { trigger: 0.0 }
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        table
            .add(
                Declaration::real(
                    "trigger",
                    Shape::Scalar,
                    "fmi2DoStep panics while > 0",
                    |s: &Self, _| s.trigger,
                )
                .input()
                .set_real(|s, _, v| s.trigger = v),
            )
            .add(
                Declaration::real(
                    "trigger_out",
                    Shape::Scalar,
                    "trigger, read back",
                    |s: &Self, _| s.trigger,
                )
                .output(Dependencies::AllInputs),
            );
    }

    fn do_step(&mut self, _: f64, _: f64) -> StepOutcome {
        if self.trigger > 0.0 {
            panic!("the fixture's trigger is {}", self.trigger);
        }
        StepOutcome::Complete
    }
}

fmu_export::export_fmi2!(crate::Panicking);

#[cfg(test)]
mod tests {
    #[test]
    fn the_checked_in_model_description_is_current() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription.xml");
        let generated = &fmu_export::fmi2::Fmu::<super::Panicking>::new()
            .description
            .xml;
        let checked_in = std::fs::read_to_string(path).unwrap_or_default();
        if checked_in != *generated {
            if std::env::var_os("PANICKING_FMU_WRITE_DESCRIPTION").is_some() {
                std::fs::write(path, generated).expect("writes modelDescription.xml");
            } else {
                panic!(
                    "{path} is not what the fixture generates: rerun with PANICKING_FMU_WRITE_DESCRIPTION=1 and commit it"
                );
            }
        }
    }
}
