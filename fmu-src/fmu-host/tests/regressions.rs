//! Regression tests for what the fuzzer found.

use std::ptr;

use fmu_host::fuzz::Phase;
use fmu_host::model_description::BaseType;
use fmu_host::state_bytes;
use fmu_host::testing::*;
use fmu_host::{Instance, Status};

/// Overwrites the one occurrence of `old`'s little-endian bytes in a serialized state with
/// `new`'s, and repairs the checksum.
fn overwrite_f64(bytes: &mut [u8], old: f64, new: f64) {
    let pattern = old.to_le_bytes();
    let at: Vec<usize> = (0..=bytes.len() - pattern.len())
        .filter(|&k| bytes[k..k + pattern.len()] == pattern)
        .collect();
    assert_eq!(at.len(), 1, "{old} occurs {} times in the state", at.len());
    bytes[at[0]..at[0] + pattern.len()].copy_from_slice(&new.to_le_bytes());
    state_bytes::fix_checksum(bytes);
}

/// Fuzzer, seed 1, call #734165 of QuadrotorTool: a serialized state with a valid checksum
/// but an edited payload (max_internal_step = 1.09e-109, never accepted by
/// fmi2ExitInitializationMode) was accepted by fmi2DeSerializeFMUstate, and the next
/// fmi2DoStep(h = 1e-3) ran forever (~10^106 RK4 sub-steps). Now a state past
/// initialization whose parameters initialization would refuse is itself refused. The same
/// holds for every FMU's out-of-range parameter. Values below a declared min cannot be set
/// through fmi2SetReal, so those are forged as the fuzzer did: a valid marker value is set,
/// and its bytes in the serialized payload are overwritten. (This test does not step such a
/// state, so that a regression shows as a failure, not a hang.)
#[test]
fn a_forged_state_past_initialization_with_refused_parameters_is_refused() {
    // (FMU, parameter, value set, value forged over it in the payload, refusal)
    let cases: [(&str, &str, f64, Option<f64>, &str); 6] = [
        (
            "QuadrotorTool",
            "max_internal_step",
            1.2345678e-4,
            Some(1.0900377190420866e-109),
            "parameter max_internal_step refused",
        ),
        ("QuadrotorTool", "J[1,3]", 1e-3, None, "parameter J refused"),
        (
            "ToolTipTracker",
            "d[3]",
            0.0,
            None,
            "parameter d[3] refused",
        ),
        (
            "ToolRotator",
            "theta_max",
            std::f64::consts::FRAC_PI_2,
            None,
            "parameter theta_max refused",
        ),
        (
            "ToolTipTrajectory",
            "radius",
            0.3456789,
            Some(-0.5),
            "parameter radius refused",
        ),
        (
            "Worksite",
            "B_rot",
            0.123456789,
            Some(-0.5),
            "parameter B_rot refused",
        ),
    ];
    for (id, name, value, forged_value, phrase) in cases {
        let fmu = fmu(id);
        let (mut i, _) = in_phase(&fmu, Phase::InitializationMode, "forged");
        let v = fmu.description.variable(name).unwrap();
        let s = match v.base_type {
            BaseType::Integer => i.set_integer(&[v.value_reference], &[value as i32]),
            _ => i.set_real(&[v.value_reference], &[value]),
        };
        assert_eq!(s, Status::Ok);
        let (_, handle) = i.get_state(ptr::null_mut());
        let mut bytes = i.serialize(handle).unwrap();
        if let Some(forged_value) = forged_value {
            overwrite_f64(&mut bytes, value, forged_value);
        }
        // In InitializationMode the state is fine (the parameter may still be changed).
        let (s, _) = i.deserialize(&bytes, ptr::null_mut());
        assert_eq!(s, Status::Ok, "{id}: {:?}", i.log());
        for phase in [Phase::StepComplete, Phase::StepFailed, Phase::Terminated] {
            let forged = state_bytes::with_phase(&bytes, phase as u8);
            assert!(state_bytes::checksum_ok(&forged));
            let mut j = Instance::expect(&fmu, "victim");
            let (s, h) = j.deserialize(&forged, ptr::null_mut());
            assert!(h.is_null());
            assert_refused(
                &format!("{id} {name} = {value} forged into {phase:?}"),
                s,
                &j.log(),
                &[
                    "fmi2DeSerializeFMUstate: the serialized state is past initialization, but its parameters are refused",
                    phrase,
                ],
            );
        }
    }
}
