//! The state machines of the interfaces beyond FMI 2.0 Co-Simulation, as one table: FMI 3.0
//! Co-Simulation (FMI 3.0, 4.3: Step Mode, and Step Discarded after `terminateSimulation`),
//! FMI 2.0 Model Exchange (FMI 2.0, 3.2.3) and FMI 3.0 Model Exchange (FMI 3.0, 3.2: the
//! same modes under the same names), for an FMU without Event Mode in Co-Simulation,
//! clocks or configuration mode. It is the independent copy the fuzzer and the misuse tests
//! hold the export layer's masks (`fmu-export/src/instance/masks.rs`) to.

/// The interface type and FMI version an instance was made through.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Interface {
    Fmi3CoSimulation,
    Fmi2ModelExchange,
    Fmi3ModelExchange,
}

impl Interface {
    pub fn name(self) -> &'static str {
        match self {
            Interface::Fmi3CoSimulation => "FMI 3.0 CS",
            Interface::Fmi2ModelExchange => "FMI 2.0 ME",
            Interface::Fmi3ModelExchange => "FMI 3.0 ME",
        }
    }

    pub fn is_model_exchange(self) -> bool {
        self != Interface::Fmi3CoSimulation
    }

    pub fn is_fmi3(self) -> bool {
        self != Interface::Fmi2ModelExchange
    }
}

/// The states an instance of one of the [`Interface`]s goes through.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// Co-Simulation: between steps (FMI 2.0's StepComplete).
    StepMode,
    /// Co-Simulation, after a step that ended the simulation (FMI 2.0's StepFailed).
    StepDiscarded,
    EventMode,
    ContinuousTimeMode,
    Terminated,
}

impl State {
    pub const ALL: [State; 7] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepMode,
        State::StepDiscarded,
        State::EventMode,
        State::ContinuousTimeMode,
        State::Terminated,
    ];

    /// The name the FMU's log lines use: FMI 3.0's names, which are FMI 2.0's for the Model
    /// Exchange modes.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepMode => "StepMode",
            State::StepDiscarded => "StepDiscarded",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
            State::Terminated => "Terminated",
        }
    }
}

/// The calls of the table, by what they do (one call may be several C functions: the value
/// getters of every type, the FMU-state functions).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    /// FMI 2.0's fmi2SetupExperiment (FMI 3.0 passes its arguments to EnterInitializationMode).
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues,
    SetValues,
    FmuState,
    DoStep,
    EnterEventMode,
    /// fmi2NewDiscreteStates, fmi3UpdateDiscreteStates.
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    /// fmi2GetDerivatives, fmi3GetContinuousStateDerivatives; fmi*GetEventIndicators,
    /// fmi*GetContinuousStates.
    GetOdeVector,
    GetNominals,
    /// fmi3GetNumberOfContinuousStates, fmi3GetNumberOfEventIndicators.
    VectorLength,
    DirectionalDerivative,
}

impl Call {
    /// The calls of Model Exchange only: refused on a Co-Simulation instance in every state.
    pub fn is_model_exchange_only(self) -> bool {
        matches!(
            self,
            Call::EnterEventMode
                | Call::UpdateDiscreteStates
                | Call::EnterContinuousTimeMode
                | Call::CompletedIntegratorStep
                | Call::SetTime
                | Call::SetContinuousStates
                | Call::GetOdeVector
                | Call::GetNominals
                | Call::VectorLength
        )
    }
}

/// Whether `interface` allows `call` in `state`. Model Exchange calls on a Co-Simulation
/// instance and `DoStep` on a Model Exchange one are never allowed.
pub fn allowed(interface: Interface, call: Call, state: State) -> bool {
    use State::*;
    if call.is_model_exchange_only() && !interface.is_model_exchange() {
        return false;
    }
    match call {
        Call::SetDebugLogging
        | Call::FreeInstance
        | Call::Reset
        | Call::FmuState
        | Call::VectorLength => true,
        Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
        Call::ExitInitializationMode => state == InitializationMode,
        Call::Terminate => matches!(
            state,
            StepMode | StepDiscarded | EventMode | ContinuousTimeMode
        ),
        Call::GetValues | Call::DirectionalDerivative => state != Instantiated,
        Call::SetValues => matches!(
            state,
            Instantiated | InitializationMode | StepMode | EventMode | ContinuousTimeMode
        ),
        Call::DoStep => !interface.is_model_exchange() && state == StepMode,
        Call::EnterEventMode | Call::SetTime => matches!(state, EventMode | ContinuousTimeMode),
        Call::UpdateDiscreteStates | Call::EnterContinuousTimeMode => state == EventMode,
        Call::CompletedIntegratorStep | Call::SetContinuousStates => state == ContinuousTimeMode,
        Call::GetOdeVector => matches!(
            state,
            InitializationMode | EventMode | ContinuousTimeMode | Terminated
        ),
        Call::GetNominals => matches!(
            state,
            Instantiated | EventMode | ContinuousTimeMode | Terminated
        ),
    }
}

/// The state after `call` succeeded in `state` (for the calls that change it;
/// `DoStep` and `SetFMUState` depend on their results and are not here).
pub fn after(interface: Interface, call: Call, state: State) -> State {
    match call {
        Call::EnterInitializationMode => State::InitializationMode,
        Call::ExitInitializationMode if interface.is_model_exchange() => State::EventMode,
        Call::ExitInitializationMode => State::StepMode,
        Call::Terminate => State::Terminated,
        Call::Reset => State::Instantiated,
        Call::EnterEventMode => State::EventMode,
        Call::EnterContinuousTimeMode => State::ContinuousTimeMode,
        _ => state,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_exchange_calls_are_refused_on_co_simulation_in_every_state() {
        for state in State::ALL {
            assert!(!allowed(Interface::Fmi3CoSimulation, Call::SetTime, state));
            assert!(!allowed(Interface::Fmi2ModelExchange, Call::DoStep, state));
        }
        assert!(allowed(
            Interface::Fmi2ModelExchange,
            Call::SetTime,
            State::EventMode
        ));
    }

    #[test]
    fn initialization_ends_in_the_interface_s_mode() {
        let exit = |i| after(i, Call::ExitInitializationMode, State::InitializationMode);
        assert_eq!(exit(Interface::Fmi3CoSimulation), State::StepMode);
        assert_eq!(exit(Interface::Fmi2ModelExchange), State::EventMode);
        assert_eq!(exit(Interface::Fmi3ModelExchange), State::EventMode);
    }
}
