//! `ToolTipTrajectory`: the desired tool-tip path (Fig. 5's saddle, hold, approach).

use fmi2_export::{
    Declaration, DefaultExperiment, Dependencies, Model, ModelInfo, Shape, StepOutcome,
    VariableTable,
};
use quadtool_core::trajectory::{self, Reference, TrajectoryParameters, TrajectoryShape};
use serde::{Deserialize, Serialize};

use crate::common::{VECTOR, refusal};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ToolTipTrajectory {
    shape: i32,
    parameters: TrajectoryParameters,
    validated: bool,
    reference: Reference,
}

impl ToolTipTrajectory {
    fn validate(&mut self) -> Result<(), String> {
        self.parameters.shape = TrajectoryShape::try_from(self.shape).map_err(refusal)?;
        self.parameters.validate().map_err(refusal)
    }
}

impl Model for ToolTipTrajectory {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "ToolTipTrajectory",
        description: "Desired tool-tip trajectory: saddle (Fig. 5), hold, or minimum-jerk approach; analytic derivatives",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 20.0,
            step_size: 1e-3,
        },
        documentation_html: include_str!("../doc/ToolTipTrajectory.html"),
    };

    fn new() -> Self {
        let parameters = TrajectoryParameters::default();
        let mut model = ToolTipTrajectory {
            shape: parameters.shape.into(),
            parameters,
            validated: false,
            reference: trajectory::reference(&parameters, 0.0),
        };
        model.calculate_values(0.0).expect("the defaults are valid");
        model
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        table
            .add(
                Declaration::integer("shape", "1 = saddle (Fig. 5), 2 = hold at center, 3 = minimum-jerk approach from center to target", |s: &Self| {
                    s.shape
                })
                .parameter()
                .set_integer(|s, v| s.shape = v),
            )
            .add(
                Declaration::real("center", VECTOR, "Centre of the saddle; hold point; start of the approach, in {O}", |s: &Self, i| {
                    s.parameters.center[i]
                })
                .parameter()
                .unit("m")
                .set_real(|s, i, v| s.parameters.center[i] = v),
            )
            .add(
                Declaration::real("radius", Shape::Scalar, "Saddle radius r", |s: &Self, _| s.parameters.radius)
                    .parameter()
                    .unit("m")
                    .set_real(|s, _, v| s.parameters.radius = v),
            )
            .add(
                Declaration::real("omega", Shape::Scalar, "Saddle angular frequency", |s: &Self, _| s.parameters.omega)
                    .parameter()
                    .unit("rad/s")
                    .set_real(|s, _, v| s.parameters.omega = v),
            )
            .add(
                Declaration::real("amplitude", Shape::Scalar, "Saddle height amplitude a: y_d[3] = center[3] - a cos(2 omega t)", |s: &Self, _| {
                    s.parameters.amplitude
                })
                .parameter()
                .unit("m")
                .set_real(|s, _, v| s.parameters.amplitude = v),
            )
            .add(
                Declaration::real("target", VECTOR, "End point of the approach, in {O}", |s: &Self, i| s.parameters.target[i])
                    .parameter()
                    .unit("m")
                    .set_real(|s, i, v| s.parameters.target[i] = v),
            )
            .add(
                Declaration::real("duration", Shape::Scalar, "Duration of the approach", |s: &Self, _| s.parameters.duration)
                    .parameter()
                    .unit("s")
                    .set_real(|s, _, v| s.parameters.duration = v),
            )
            .add(
                Declaration::real("y_d", VECTOR, "Desired tool-tip position, in {O}", |s: &Self, i| s.reference.position[i])
                    .output(Dependencies::None)
                    .unit("m"),
            )
            .add(
                Declaration::real("y_d_dot", VECTOR, "Desired tool-tip velocity, in {O}", |s: &Self, i| s.reference.velocity[i])
                    .output(Dependencies::None)
                    .unit("m/s"),
            )
            .add(
                Declaration::real("y_d_ddot", VECTOR, "Desired tool-tip acceleration, in {O}", |s: &Self, i| s.reference.acceleration[i])
                    .output(Dependencies::None)
                    .unit("m/s2"),
            );
    }

    fn exit_initialization_mode(&mut self, _start_time: f64) -> Result<Vec<String>, String> {
        self.validate()?;
        self.validated = true;
        Ok(Vec::new())
    }

    fn calculate_values(&mut self, time: f64) -> Result<(), String> {
        if !self.validated {
            self.validate()?;
        }
        self.reference = trajectory::reference(&self.parameters, time);
        Ok(())
    }

    fn do_step(&mut self, _time: f64, _h: f64) -> StepOutcome {
        StepOutcome::Complete
    }
}
