//! The small model of the export layer's tests (`layer.rs`, FMI 2.0; `fmi3.rs`, FMI 3.0).

use fmu_export::variables::Input;
use fmu_export::{
    Declaration, DefaultExperiment, Dependencies, Model, ModelInfo, Shape, StepOutcome,
    VariableTable,
};
use serde::{Deserialize, Serialize};

/// The value references of `Decay`'s variables, one line each: FMI 2.0 numbers the table's
/// scalars from 0 (`x` is `x[1]` and `x[2]`; its line has `x[1]`'s), FMI 3.0 the declarations
/// from 1 (0 is `time`). `decay::fmi2::P`, `decay::fmi3::P`, ...
macro_rules! value_references {
    ($($name:ident: $fmi2:literal, $fmi3:literal;)*) => {
        pub mod fmi2 {
            $(pub const $name: u32 = $fmi2;)*
        }
        pub mod fmi3 {
            $(pub const $name: u32 = $fmi3;)*
        }
    };
}

value_references! {
    P: 0, 1;
    MODE: 1, 2;
    U: 2, 3;
    X: 3, 4;
    Y: 5, 5;
    STOPPED: 6, 6;
}

/// `x' = -p x + u`, integrated exactly over a step; `y = 2 x + u` has direct feedthrough.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Decay {
    pub rate: f64,
    pub input: f64,
    pub state: [f64; 2],
    pub output: f64,
    pub mode: i32,
    pub stopped: bool,
}

impl Decay {
    fn check_rate(&self) -> Result<(), String> {
        if self.rate < 0.0 {
            return Err(format!("p = {} must be >= 0", self.rate));
        }
        Ok(())
    }
}

impl Model for Decay {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Decay",
        description: "First-order decay & \"test\" <model>",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.1,
        },
        documentation_html: "<p>test</p>",
    };

    fn new() -> Self {
        Decay {
            rate: 0.5,
            input: 0.0,
            state: [1.0, -2.0],
            output: 2.0,
            mode: 1,
            stopped: false,
        }
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        table
            .add(
                Declaration::real("p", Shape::Scalar, "decay rate", |s: &Self, _| s.rate)
                    .parameter()
                    .unit("1/s")
                    .set_real(|s, _, v| s.rate = v),
            )
            .add(
                Declaration::integer("mode", "a mode", |s: &Self| s.mode)
                    .parameter()
                    .set_integer(|s, v| s.mode = v),
            )
            .add(
                Declaration::real("u", Shape::Scalar, "input", |s: &Self, _| s.input)
                    .input()
                    .set_real(|s, _, v| s.input = v),
            )
            .add(
                Declaration::real("x", Shape::Vector(2), "state", |s: &Self, i| s.state[i])
                    .state_output()
                    .unit("m")
                    .set_real(|s, i, v| s.state[i] = v),
            )
            .add(
                Declaration::real("y", Shape::Scalar, "output", |s: &Self, _| s.output)
                    .output(Dependencies::Inputs(&[Input::All("u")]))
                    .unit("m"),
            )
            .add(
                Declaration::boolean("stopped", "stopped early", |s: &Self| s.stopped)
                    .output(Dependencies::None),
            );
    }

    fn exit_initialization_mode(&mut self, _start_time: f64) -> Result<Vec<String>, String> {
        self.check_rate()?;
        Ok(if self.rate == 0.0 {
            vec!["p = 0: nothing decays".into()]
        } else {
            vec![]
        })
    }

    fn calculate_values(&mut self, _time: f64) -> Result<(), String> {
        // Like the tracker's: outputs cannot be computed with a refused parameter.
        self.check_rate()?;
        self.output = 2.0 * self.state[0] + self.input;
        Ok(())
    }

    fn do_step(&mut self, _time: f64, h: f64) -> StepOutcome {
        if self.input > 100.0 {
            self.stopped = true;
            return StepOutcome::Terminated {
                elapsed: h / 2.0,
                reason: "input above 100".into(),
            };
        }
        let decay = (-self.rate * h).exp();
        for x in &mut self.state {
            *x *= decay;
        }
        StepOutcome::Complete
    }
}
