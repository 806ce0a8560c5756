//! What a front end calls the things the core's log lines name: its functions, states,
//! statuses, flags and arguments. The core writes a line with the words of the front end
//! that made the instance, so an FMI 3.0 importer reads FMI 3.0 names and an FMI 2.0 one
//! FMI 2.0 names; nothing is reworded afterwards.

use super::machine::Phase;
use super::status::Status;
use super::variables::BaseType;

/// One front end's words, as `fmu_export::fmi2::WORDS` and `fmu_export::fmi3::WORDS` give them.
#[derive(Debug)]
pub struct Words {
    /// `fmi2` or `fmi3`: the prefix of the typed value functions (`fmi2GetReal`).
    pub prefix: &'static str,
    /// The name of each [`Phase`], in its order.
    pub phases: [&'static str; 8],
    /// The name of each [`Status`], in its order.
    pub statuses: [&'static str; 6],
    /// The C type name of each [`BaseType`]: Real, Integer, Boolean (FMI 2.0) or Float64,
    /// Int32, Boolean (FMI 3.0).
    pub base_types: [&'static str; 3],
    /// The Boolean values, as a refusal of another value names them.
    pub boolean_values: &'static str,
    /// The identity the importer passes at instantiation: GUID or instantiation token.
    pub identity: &'static str,
    /// How an importer instantiates Co-Simulation.
    pub co_simulation: &'static str,
    /// The function that sets the start and stop time.
    pub setup_experiment: &'static str,
    pub exit_initialization_mode: &'static str,
    pub do_step: &'static str,
    pub terminate: &'static str,
    pub reset: &'static str,
    pub free_instance: &'static str,
    pub get_fmu_state: &'static str,
    pub set_fmu_state: &'static str,
    pub serialized_fmu_state_size: &'static str,
    pub serialize_fmu_state: &'static str,
    pub deserialize_fmu_state: &'static str,
    /// The C type of a saved FMU state.
    pub fmu_state: &'static str,
    /// The Model Exchange function at which the model handles its events.
    pub new_discrete_states: &'static str,
    /// The flag that tells the importer the simulation has ended.
    pub terminated: &'static str,
    /// The arguments of the Model Exchange and directional-derivative functions.
    pub state_count: &'static str,
    pub event_indicator_count: &'static str,
    pub states: &'static str,
    pub seed: &'static str,
    pub sensitivity: &'static str,
}

impl Words {
    pub fn phase(&self, phase: Phase) -> &'static str {
        self.phases[phase as usize]
    }

    pub fn status(&self, status: Status) -> &'static str {
        self.statuses[status as usize]
    }

    pub fn base_type(&self, base_type: BaseType) -> &'static str {
        self.base_types[base_type as usize]
    }
}
