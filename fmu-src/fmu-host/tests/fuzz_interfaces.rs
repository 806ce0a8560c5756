//! The short fuzz run of the FMI 3.0 CS functions of every FMU and of the FMI 2.0 and 3.0 ME
//! functions (the plant's, where its modelDescription of that version declares
//! `<ModelExchange>`; every other FMU must refuse them), checked after every call against
//! the table of `fmu_host::fuzz::machine`. Seeded: the same calls every run.

use fmu_host::FMU_IDS;
use fmu_host::fmi3::Fmu3;
use fmu_host::fuzz::machine::{Interface, State};
use fmu_host::fuzz::{self, FuzzConfig};
use fmu_host::testing;

fn fuzz_one(id: &str, interface: Interface) {
    let k = FMU_IDS
        .iter()
        .position(|f| *f == id)
        .expect("one of the FMUs");
    let target = Fmu3::expect(id);
    let foreign = Fmu3::expect(FMU_IDS[(k + 1) % FMU_IDS.len()]);
    let calls = testing::scaled(60_000, 5_000) as u64;
    let config = FuzzConfig {
        seed: 11,
        calls,
        ..FuzzConfig::default()
    };
    let stats = fuzz::run_interface(interface, &target, &foreign, &config, None)
        .unwrap_or_else(|f| panic!("{f}"));
    println!("{id}: {stats}");
    assert_eq!(stats.calls, calls);
    if testing::under_valgrind() {
        // For memcheck: the coverage is the native run's.
        return;
    }
    let reached = |s: State| stats.per_state[s as usize] > 0;
    let assert_reached = |states: &[State]| {
        for &s in states {
            assert!(reached(s), "{id}: no {} call in {s:?}", interface.name());
        }
    };
    // Whether the FMU declares Model Exchange in the fuzzed version's modelDescription.
    let plant = if interface.is_fmi3() {
        target.description.model_exchange
    } else {
        target.fmi2.description.model_exchange
    };
    match interface {
        Interface::Fmi3CoSimulation => {
            assert_reached(&[
                State::Instantiated,
                State::InitializationMode,
                State::StepMode,
                State::Terminated,
            ]);
            assert!(stats.states_restored > 0 && stats.deserialized > 0);
            assert!(stats.refused_instantiations > 0 && stats.instances > 0);
            if plant {
                assert!(
                    stats.discards > 0 && reached(State::StepDiscarded),
                    "the plant escapes now and then"
                );
            }
        }
        _ if plant => {
            assert_reached(&[
                State::Instantiated,
                State::InitializationMode,
                State::EventMode,
                State::ContinuousTimeMode,
                State::Terminated,
            ]);
            assert!(stats.states_restored > 0 && stats.deserialized > 0);
        }
        _ => {
            assert_eq!(stats.instances, 0, "{id} must refuse {}", interface.name());
            assert!(stats.refused_instantiations > 0);
        }
    }
}

macro_rules! fuzz_tests {
    ($($name:ident: $id:literal, $interface:ident;)*) => {$(
        #[test]
        fn $name() {
            fuzz_one($id, Interface::$interface);
        }
    )*};
}

/// The FMI 3.0 CS run of every FMU of the registry (`fmu-src/fmus.txt`), one test each:
/// `fmi3_co_simulation::<snake_case name>`.
mod fmi3_co_simulation {
    use super::*;

    macro_rules! fmi3_tests {
        ($($id:ident $fixture:ident $snake:ident $model:ty;)*) => {$(
            #[test]
            fn $snake() {
                fuzz_one(stringify!($id), Interface::Fmi3CoSimulation);
            }
        )*};
    }

    fmu_registry::for_each_fmu!(fmi3_tests);
}

// Model Exchange: driven on the plant, and the refusal of a sample of the others.
fuzz_tests! {
    model_exchange_quadrotor_tool: "QuadrotorTool", Fmi2ModelExchange;
    model_exchange_refused_by_tool_tip_tracker: "ToolTipTracker", Fmi2ModelExchange;
    model_exchange_refused_by_rotor_mixer: "RotorMixer", Fmi2ModelExchange;
    fmi3_model_exchange_quadrotor_tool: "QuadrotorTool", Fmi3ModelExchange;
    fmi3_model_exchange_refused_by_worksite: "Worksite", Fmi3ModelExchange;
}
