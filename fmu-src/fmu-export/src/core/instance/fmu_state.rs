//! FMU states: getting, setting and freeing them, and their serialized form (FMI 2.0, 2.1.8;
//! FMI 3.0, 2.3.4). A handle is the address of a snapshot in the instance's list, only ever
//! compared.

use super::{Instance, Refusal};
use crate::core::fmu_state::{self, Snapshot};
use crate::core::logging::Category;
use crate::core::machine::Phase;
use crate::core::model::Model;
use crate::core::status::Status;

impl<M: Model> Instance<M> {
    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            phase: self.phase,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            terminated: self.terminated,
            values_dirty: self.values_dirty,
            model: self.model.clone(),
        }
    }

    fn restore(&mut self, snapshot: &Snapshot<M>) {
        self.phase = snapshot.phase;
        self.time = snapshot.time;
        self.start_time = snapshot.start_time;
        self.stop_time = snapshot.stop_time;
        self.terminated = snapshot.terminated;
        // The model is restored whole, its computed variables too: they are as up to date
        // as they were when the state was saved.
        self.values_dirty = snapshot.values_dirty;
        self.model = snapshot.model.clone();
    }

    fn saved_state_index(&self, handle: *const Snapshot<M>) -> Result<usize, Refusal> {
        self.saved_states.iter().position(|saved| std::ptr::eq(&**saved, handle)).ok_or_else(|| {
            format!(
                "the FMU state {handle:p} was not made by this instance ({}) or was already freed",
                self.logger().instance_name()
            )
        })
    }

    /// Stores `snapshot` into the saved state `existing`, or into a new one when it is NULL.
    fn store(
        &mut self,
        snapshot: Snapshot<M>,
        existing: *const Snapshot<M>,
    ) -> Result<*const Snapshot<M>, Refusal> {
        if existing.is_null() {
            self.saved_states.push(Box::new(snapshot));
            let saved = self.saved_states.last().expect("just pushed");
            Ok(&**saved as *const Snapshot<M>)
        } else {
            let index = self.saved_state_index(existing)?;
            *self.saved_states[index] = snapshot;
            Ok(existing)
        }
    }

    /// Stores the instance's state into the saved state `existing`, or a new one when it is
    /// NULL; the handle.
    pub fn get_fmu_state(
        &mut self,
        existing: *const Snapshot<M>,
    ) -> Result<*const Snapshot<M>, Refusal> {
        let handle = self.store(self.snapshot(), existing)?;
        self.log(
            Status::Ok,
            Category::Events,
            &format!("saved the state at t = {}", self.time),
        );
        Ok(handle)
    }

    pub fn set_fmu_state(&mut self, handle: *const Snapshot<M>) -> Result<Status, Refusal> {
        if handle.is_null() {
            let words = self.words;
            return Err(format!(
                "the FMU state is NULL; pass a state from {} or {}",
                words.get_fmu_state, words.deserialize_fmu_state
            ));
        }
        let index = self.saved_state_index(handle)?;
        let snapshot = (*self.saved_states[index]).clone();
        self.restore(&snapshot);
        self.log(
            Status::Ok,
            Category::Events,
            &format!("restored the state of t = {}", self.time),
        );
        Ok(Status::Ok)
    }

    pub fn free_fmu_state(&mut self, handle: *const Snapshot<M>) -> Result<Status, Refusal> {
        if handle.is_null() {
            return Ok(Status::Ok);
        }
        let index = self.saved_state_index(handle)?;
        self.saved_states.swap_remove(index);
        Ok(Status::Ok)
    }

    fn serialized(&self, handle: *const Snapshot<M>) -> Result<Vec<u8>, Refusal> {
        if handle.is_null() {
            return Err(format!(
                "the FMU state is NULL; pass a state from {}",
                self.words.get_fmu_state
            ));
        }
        let index = self.saved_state_index(handle)?;
        Ok(fmu_state::encode(
            &self.saved_states[index],
            &self.identity.token,
        ))
    }

    pub fn serialized_fmu_state_size(&self, handle: *const Snapshot<M>) -> Result<usize, Refusal> {
        Ok(self.serialized(handle)?.len())
    }

    /// The serialized state `handle`, for a buffer of `capacity` bytes.
    pub fn serialize_fmu_state(
        &self,
        handle: *const Snapshot<M>,
        capacity: usize,
    ) -> Result<Vec<u8>, Refusal> {
        let encoded = self.serialized(handle)?;
        if encoded.len() > capacity {
            return Err(format!(
                "the buffer holds {capacity} bytes but the state needs {}; ask {} first",
                encoded.len(),
                self.words.serialized_fmu_state_size
            ));
        }
        Ok(encoded)
    }

    /// Stores the state serialized in `bytes` into `existing`, or a new saved state when it
    /// is NULL; the handle.
    pub fn deserialize_fmu_state(
        &mut self,
        bytes: &[u8],
        existing: *const Snapshot<M>,
    ) -> Result<*const Snapshot<M>, Refusal> {
        let s = self;
        let snapshot =
            fmu_state::decode::<M>(bytes, &s.identity.token, s.words).map_err(|error| error.0)?;
        // The checksum catches accidents, not edits: a state past initialization must hold
        // parameters that initialization accepts (a forged max_internal_step of 1e-109 made
        // the next step run forever; found by fmu-host's fuzzer).
        // A state of a Model Exchange instance fits only another one, and the same for
        // Co-Simulation: each has phases the other never enters.
        let model_exchange_phase =
            matches!(snapshot.phase, Phase::EventMode | Phase::ContinuousTimeMode);
        let co_simulation_phase = matches!(snapshot.phase, Phase::StepComplete | Phase::StepFailed);
        if (model_exchange_phase && !s.model_exchange) || (co_simulation_phase && s.model_exchange)
        {
            return Err(format!(
                "the serialized state is in {}, a state of the other interface than this instance's ({})",
                s.words.phase(snapshot.phase),
                if s.model_exchange {
                    "Model Exchange"
                } else {
                    "Co-Simulation"
                }
            ));
        }
        if model_exchange_phase
            || matches!(
                snapshot.phase,
                Phase::StepComplete | Phase::StepFailed | Phase::Terminated
            )
        {
            snapshot.model.clone().exit_initialization_mode(snapshot.start_time).map_err(|message| {
                    format!("the serialized state is past initialization, but its parameters are refused: {message}")
                })?;
        }
        s.store(snapshot, existing)
    }
}
