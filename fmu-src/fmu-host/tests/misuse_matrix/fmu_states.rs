//! Rows on FMU state handles and serialized states (truncated, bit-flipped, foreign,
//! forged) and the buffer of fmi2SerializeFMUstate.

use std::ptr;

use fmu_host::fuzz::Phase;
use fmu_host::state_bytes;
use fmu_host::testing::*;
use fmu_host::{Instance, Status};

use super::status;

/// Row "a freed instance's state handle reused", "a freed state handle", "another
/// instance's handle": refused (the handle is looked up, never dereferenced).
#[test]
fn state_handles_that_are_freed_or_not_this_instances_are_refused() {
    for fmu in fmus() {
        let mut a = ready(fmu, "a");
        let (_, handle) = a.get_state(ptr::null_mut());
        let mut b = ready(fmu, "b");
        let (_, own) = b.get_state(ptr::null_mut());
        // Another instance's live handle.
        let phrase = "was not made by this instance (b) or was already freed";
        assert_refused(
            "another's",
            b.set_state(handle),
            &b.log(),
            &["fmi2SetFMUstate: the FMU state", phrase],
        );
        // A freed instance's handle.
        drop(a);
        assert_ne!(handle, own);
        assert_refused("freed instance's", b.set_state(handle), &b.log(), &[phrase]);
        let mut h = handle;
        assert_refused(
            "free it",
            b.free_state(&mut h),
            &b.log(),
            &["fmi2FreeFMUstate: the FMU state", phrase],
        );
        assert_eq!(h, handle, "a refused free leaves the handle");
        assert_eq!(b.serialize(handle), Err(Status::Error));
        assert!(has_error(
            &b.log(),
            &["fmi2SerializedFMUstateSize: the FMU state", phrase]
        ));
        let (s, _) = b.get_state(handle);
        assert_refused(
            "get into it",
            s,
            &b.log(),
            &["fmi2GetFMUstate: the FMU state", phrase],
        );
        // Its own handle, freed and reused.
        let mut h = own;
        assert_eq!(b.free_state(&mut h), Status::Ok);
        assert!(h.is_null(), "fmi2FreeFMUstate sets the handle to NULL");
        assert_refused("freed", b.set_state(own), &b.log(), &[phrase]);
        assert_refused(
            "NULL",
            b.set_state(ptr::null_mut()),
            &b.log(),
            &["fmi2SetFMUstate: the FMU state is NULL"],
        );
        assert_eq!(b.do_step(0.0, H), Status::Ok);
    }
}

fn serialized(fmu: &std::sync::Arc<fmu_host::Fmu>) -> (Instance, Vec<u8>) {
    let mut i = ready(fmu, "bytes");
    assert_eq!(i.do_step(0.0, H), Status::Ok);
    let (_, s) = i.get_state(ptr::null_mut());
    let bytes = i.serialize(s).unwrap();
    (i, bytes)
}

fn deserialize_refused(i: &mut Instance, bytes: &[u8], phrases: &[&str], what: &str) {
    let (s, handle) = i.deserialize(bytes, ptr::null_mut());
    assert!(handle.is_null(), "{what}: a refused state gives no handle");
    let lines = i.log();
    assert_refused(
        what,
        s,
        &lines,
        &[&["fmi2DeSerializeFMUstate: "], phrases].concat(),
    );
}

/// Row "serialized bytes truncated": every prefix is refused.
#[test]
fn truncated_serialized_states_are_refused() {
    for fmu in fmus() {
        let (mut i, bytes) = serialized(fmu);
        for n in 0..bytes.len() {
            let (s, handle) = i.deserialize(&bytes[..n], ptr::null_mut());
            assert_eq!(s, Status::Error, "{}: {n} of {} bytes", fmu.id, bytes.len());
            assert!(handle.is_null());
            let lines = i.log();
            assert!(
                has_error(&lines, &["is truncated"])
                    || has_error(&lines, &["wrong magic number"])
                    || has_error(&lines, &["is corrupted"]),
                "{}: {n} bytes: {lines:?}",
                fmu.id
            );
        }
        deserialize_refused(
            &mut i,
            &bytes[..bytes.len() - 1],
            &["the serialized state is truncated"],
            "one byte short",
        );
        let mut longer = bytes.clone();
        longer.push(0);
        deserialize_refused(
            &mut i,
            &longer,
            &["the serialized state has 1 bytes after its checksum"],
            "one byte more",
        );
        assert_eq!(
            i.deserialize(&bytes, ptr::null_mut()).0,
            Status::Ok,
            "the intact bytes"
        );
    }
}

/// Row "serialized bytes bit-flipped": every single-bit flip is refused (CRC-32 catches
/// every one; flips in the header fail its own checks first).
#[test]
fn every_single_bit_flip_of_a_serialized_state_is_refused() {
    let mut total = 0;
    for fmu in fmus() {
        let (mut i, bytes) = serialized(fmu);
        for bit in 0..bytes.len() * 8 {
            let flipped = state_bytes::with_bit_flipped(&bytes, bit);
            let (s, handle) = i.deserialize(&flipped, ptr::null_mut());
            assert_eq!(
                s,
                Status::Error,
                "{}: bit {bit} flipped was accepted",
                fmu.id
            );
            assert!(handle.is_null());
            assert!(has_error(&i.log(), &["fmi2DeSerializeFMUstate: "]));
            total += 1;
        }
        deserialize_refused(
            &mut i,
            &state_bytes::with_bit_flipped(&bytes, bytes.len() * 8 - 40),
            &["the serialized state is corrupted: checksum"],
            "payload bit",
        );
        deserialize_refused(
            &mut i,
            &state_bytes::with_bit_flipped(&bytes, 0),
            &["wrong magic number"],
            "magic bit",
        );
    }
    println!("{total} single-bit flips refused");
}

/// Row "serialized bytes of another FMU", "another format version", "another GUID".
#[test]
fn serialized_states_of_another_fmu_version_or_interface_are_refused() {
    for fmu in fmus() {
        let (mut i, bytes) = serialized(fmu);
        let them = other(fmu);
        let (_, theirs) = serialized(&them);
        deserialize_refused(
            &mut i,
            &theirs,
            &[&format!(
                "the serialized state belongs to the FMU \"{}\", not to \"{}\"",
                them.id, fmu.id
            )],
            "another FMU's",
        );
        for version in [0u16, 2, u16::MAX] {
            deserialize_refused(
                &mut i,
                &state_bytes::with_version(&bytes, version),
                &[&format!(
                    "the serialized state has format version {version}, this FMU reads version 1"
                )],
                "another version",
            );
        }
        // The same FMU with another interface (GUID), checksum fixed.
        let layout = state_bytes::layout(&bytes).unwrap();
        let mut other_guid = bytes.clone();
        let at = layout.payload - 4 - layout.guid.len() + 1;
        other_guid[at] = if other_guid[at] == b'0' { b'1' } else { b'0' };
        state_bytes::fix_checksum(&mut other_guid);
        deserialize_refused(
            &mut i,
            &other_guid,
            &["this FMU has GUID", "its interface differs"],
            "another GUID",
        );
        deserialize_refused(
            &mut i,
            b"not a state at all",
            &["wrong magic number"],
            "garbage",
        );
        deserialize_refused(&mut i, &[], &["the serialized state is truncated"], "empty");
    }
}

/// Row "fmi2SerializeFMUstate into a buffer that is too small".
#[test]
fn serialize_refuses_a_buffer_that_is_too_small() {
    for fmu in fmus() {
        let mut i = ready(fmu, "small");
        let (_, s) = i.get_state(ptr::null_mut());
        let mut size = 0usize;
        // SAFETY: a live instance, its handle, a local size.
        assert_eq!(
            unsafe { (fmu.library.f.serialized_fmu_state_size)(i.raw(), s, &mut size) },
            0
        );
        let mut buffer = vec![0u8; size - 1];
        // SAFETY: `size - 1` writable bytes.
        let raw = unsafe {
            (fmu.library.f.serialize_fmu_state)(i.raw(), s, buffer.as_mut_ptr().cast(), size - 1)
        };
        assert_refused(
            "too small",
            status(raw),
            &i.log(),
            &[&format!(
                "fmi2SerializeFMUstate: the buffer holds {} bytes but the state needs {size}",
                size - 1
            )],
        );
        assert!(buffer.iter().all(|&b| b == 0), "nothing written");
    }
}

/// Row "a restored state of the wrong FMI state": a forged state (valid checksum) puts
/// the instance into StepFailed or Error, where the state machine still holds.
#[test]
fn forged_states_put_the_instance_into_a_state_where_the_rules_still_hold() {
    for fmu in fmus() {
        for phase in [Phase::StepFailed, Phase::Error] {
            let (mut i, t) = in_phase(fmu, phase, "forged");
            assert_refused(
                "step",
                i.do_step(t, H),
                &i.log(),
                &[&format!(
                    "fmi2DoStep: not allowed in state {}",
                    phase.name()
                )],
            );
            assert!(i.get_real(&[0]).0 <= Status::Error);
            i.log();
            assert_eq!(i.reset(), Status::Ok);
            assert_eq!(i.initialize(0.0, |_| Status::Ok), Status::Ok);
        }
    }
}
