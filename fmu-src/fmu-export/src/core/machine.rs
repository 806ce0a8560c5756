//! The state machine: the phases of an instance and, for each operation, the phases in
//! which it may be called (FMI 2.0, 3.2.3 for Model Exchange and 4.2.4 for Co-Simulation;
//! FMI 3.0, 3.2 and 4.2 name the same states otherwise), following the Reference FMUs.
//! `Error` is the phase after a caught panic. A Co-Simulation instance never enters
//! `EventMode` or `ContinuousTimeMode`, a Model Exchange instance never `StepComplete` or
//! `StepFailed`.

use serde::{Deserialize, Serialize};

use super::words::Words;

/// The FMI state an instance was in when a snapshot was taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    /// Model Exchange only, as the two below.
    EventMode,
    ContinuousTimeMode,
}

impl Phase {
    pub const ALL: [Phase; 8] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::Terminated,
        Phase::Error,
        Phase::EventMode,
        Phase::ContinuousTimeMode,
    ];
}

/// A bit set of [`Phase`]s in which a function may be called.
#[derive(Clone, Copy)]
pub struct Mask(u8);

impl Mask {
    const fn of(phases: &[Phase]) -> Mask {
        let mut bits = 0u8;
        let mut i = 0;
        while i < phases.len() {
            bits |= 1 << phases[i] as u8;
            i += 1;
        }
        Mask(bits)
    }

    /// This set and `phase`.
    const fn and(self, phase: Phase) -> Mask {
        Mask(self.0 | 1 << phase as u8)
    }

    pub fn contains(self, phase: Phase) -> bool {
        self.0 & (1 << phase as u8) != 0
    }

    /// The phases of the set, in `words`.
    pub fn describe(self, words: &Words) -> String {
        let names: Vec<&str> = Phase::ALL
            .into_iter()
            .filter(|&p| self.contains(p))
            .map(|p| words.phase(p))
            .collect();
        if names.is_empty() {
            "no state of a synchronously stepping FMU".to_owned()
        } else {
            names.join(", ")
        }
    }
}

use Phase::{
    ContinuousTimeMode, Error as ErrorPhase, EventMode, InitializationMode, Instantiated,
    StepComplete, StepFailed, Terminated,
};

pub const SET_DEBUG_LOGGING: Mask = GET_VALUES.and(Instantiated);
pub const FREE_INSTANCE: Mask = SET_DEBUG_LOGGING;
pub const SETUP_EXPERIMENT: Mask = Mask::of(&[Instantiated]);
pub const ENTER_INITIALIZATION_MODE: Mask = Mask::of(&[Instantiated]);
pub const EXIT_INITIALIZATION_MODE: Mask = Mask::of(&[InitializationMode]);
pub const TERMINATE: Mask = Mask::of(&[StepComplete, StepFailed, EventMode, ContinuousTimeMode]);
pub const RESET: Mask = FREE_INSTANCE;
pub const GET_VALUES: Mask = Mask::of(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    ErrorPhase,
    EventMode,
    ContinuousTimeMode,
]);
pub const SET_VALUES: Mask = Mask::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    EventMode,
    ContinuousTimeMode,
]);
pub const FMU_STATE: Mask = FREE_INSTANCE;
pub const DIRECTIONAL_DERIVATIVE: Mask = GET_VALUES;
pub const SET_INPUT_DERIVATIVES: Mask = Mask::of(&[Instantiated, InitializationMode, StepComplete]);
pub const GET_OUTPUT_DERIVATIVES: Mask =
    Mask::of(&[StepComplete, StepFailed, Terminated, ErrorPhase]);
pub const DO_STEP: Mask = Mask::of(&[StepComplete]);
pub const CANCEL_STEP: Mask = Mask::of(&[]);
pub const GET_STATUS: Mask = Mask::of(&[StepComplete, StepFailed, Terminated]);

// Model Exchange (FMI 2.0, 3.2.3).
pub const ENTER_EVENT_MODE: Mask = Mask::of(&[EventMode, ContinuousTimeMode]);
pub const NEW_DISCRETE_STATES: Mask = Mask::of(&[EventMode]);
pub const ENTER_CONTINUOUS_TIME_MODE: Mask = Mask::of(&[EventMode]);
pub const COMPLETED_INTEGRATOR_STEP: Mask = Mask::of(&[ContinuousTimeMode]);
pub const SET_TIME: Mask = Mask::of(&[EventMode, ContinuousTimeMode]);
pub const SET_CONTINUOUS_STATES: Mask = Mask::of(&[ContinuousTimeMode]);
/// The Model Exchange states from which the model's state can be read.
const MODEL_EXCHANGE_READABLE: Mask =
    Mask::of(&[EventMode, ContinuousTimeMode, Terminated, ErrorPhase]);
pub const GET_DERIVATIVES: Mask = MODEL_EXCHANGE_READABLE.and(InitializationMode);
pub const GET_EVENT_INDICATORS: Mask = GET_DERIVATIVES;
pub const GET_CONTINUOUS_STATES: Mask = GET_DERIVATIVES;
pub const GET_NOMINALS: Mask = MODEL_EXCHANGE_READABLE.and(Instantiated);
/// `fmi3GetNumberOfContinuousStates` and `fmi3GetNumberOfEventIndicators`: any state after
/// instantiation (FMI 3.0, 3.2.1).
pub const VECTOR_LENGTH: Mask = FREE_INSTANCE;
