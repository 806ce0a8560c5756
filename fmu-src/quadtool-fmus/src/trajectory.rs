//! `ToolTipTrajectory`: the desired tool-tip path (Fig. 5's saddle, hold, approach).

use fmu_export::{Dependencies, Model, ModelInfo, VariableTable};
use quadtool_core::trajectory::{self, Reference, TrajectoryParameters, TrajectoryShape};
use serde::{Deserialize, Serialize};

use crate::common::{
    REFERENCE_ACCELERATION, REFERENCE_POSITION, REFERENCE_VELOCITY, VECTOR, calculated, choice,
    refusal,
};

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

/// `modelDescription`'s one-line description.
const DESCRIPTION: &str = "Desired tool-tip trajectory: saddle (Fig. 5), hold, or minimum-jerk approach; analytic derivatives";

impl Model for ToolTipTrajectory {
    const INFO: ModelInfo = model_info!("ToolTipTrajectory", 20.0, DESCRIPTION);

    fn new() -> Self {
        let parameters = TrajectoryParameters::default();
        calculated(ToolTipTrajectory {
            shape: parameters.shape.into(),
            parameters,
            validated: false,
            reference: trajectory::reference(&parameters, 0.0),
        })
    }

    fn declare_variables(table: &mut VariableTable<Self>) {
        table.add(choice(
            "shape",
            "1 = saddle (Fig. 5), 2 = hold at center, 3 = minimum-jerk approach from center to target",
            3,
            |s: &Self| s.shape,
            |s, v| s.shape = v,
        ));
        parameters!(table, Self;
            center[VECTOR] => parameters.center, "Centre of the saddle; hold point; start of the approach, in {O}",
                unit "m";
            radius => parameters.radius, "Saddle radius r", unit "m", min 0.0;
            omega => parameters.omega, "Saddle angular frequency", unit "rad/s";
            amplitude => parameters.amplitude,
                "Saddle height amplitude a: y_d[3] = center[3] - a cos(2 omega t)", unit "m";
            target[VECTOR] => parameters.target, "End point of the approach, in {O}", unit "m";
            // No min: the saddle and the hold ignore it, and their checks accept any value.
            duration => parameters.duration, "Duration of the approach (shape 3; > 0 there)", unit "s";
        );
        table
            .add(
                REFERENCE_POSITION
                    .declaration(|s: &Self, i| s.reference.position[i])
                    .output(Dependencies::None),
            )
            .add(
                REFERENCE_VELOCITY
                    .declaration(|s: &Self, i| s.reference.velocity[i])
                    .output(Dependencies::None),
            )
            .add(
                REFERENCE_ACCELERATION
                    .declaration(|s: &Self, i| s.reference.acceleration[i])
                    .output(Dependencies::None),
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
}
