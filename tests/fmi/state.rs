//! FMU states: saved and restored states continue bit-identically, in
//! memory and through their byte form; bad bytes are rejected, never a crash.

use crate::support::*;
use fmi2_importer::{Instance, Status};
use sma_actuator::fmi2::fmu_state::fnv1a;
use sma_actuator::fmi2::variables::vr;

/// Heats for 3 s so the state has history (a transformation under way).
fn warmed(name: &str) -> Instance<'static> {
    let mut i = ready(name);
    run(&mut i, 0.0, 0.25, 12, 7.0);
    i
}

#[test]
fn get_and_set_state_continue_bit_identically() {
    let mut i = warmed("state");
    let saved = i.get_fmu_state().unwrap();
    let first = run(&mut i, 3.0, 0.1, 40, 2.0);
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(i.get_real(&[vr::TIME]).unwrap(), vec![3.0]);
    assert_eq!(run(&mut i, 3.0, 0.1, 40, 2.0), first);
    assert_eq!(i.free_fmu_state(saved), Status::Ok);
}

#[test]
fn a_state_moves_to_another_instance() {
    let mut a = warmed("from");
    let saved = a.get_fmu_state().unwrap();
    let expected = run(&mut a, 3.0, 0.1, 20, 7.0);
    let mut b = ready("to");
    assert_eq!(b.set_fmu_state(&saved), Status::Ok);
    assert_eq!(run(&mut b, 3.0, 0.1, 20, 7.0), expected);
    assert_eq!(a.free_fmu_state(saved), Status::Ok);
}

#[test]
fn an_existing_state_is_updated_in_place() {
    let mut i = warmed("update");
    let mut saved = i.get_fmu_state().unwrap();
    let ptr = saved.as_ptr();
    run(&mut i, 3.0, 0.1, 10, 7.0);
    assert_eq!(i.update_fmu_state(&mut saved), Status::Ok);
    assert_eq!(saved.as_ptr(), ptr, "same allocation");
    let expected = run(&mut i, 4.0, 0.1, 10, 0.0);
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(run(&mut i, 4.0, 0.1, 10, 0.0), expected);
    i.free_fmu_state(saved);
}

#[test]
fn serialize_and_deserialize_continue_bit_identically() {
    let mut i = warmed("bytes");
    let saved = i.get_fmu_state().unwrap();
    let bytes = i.serialize_fmu_state(&saved).unwrap();
    i.free_fmu_state(saved);
    let expected = run(&mut i, 3.0, 0.1, 40, 7.0);
    let mut other = ready("bytes-2");
    let restored = other.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(other.set_fmu_state(&restored), Status::Ok);
    let again = other.get_fmu_state().unwrap();
    let bytes_again = other.serialize_fmu_state(&again).unwrap();
    assert!(
        bytes_again == bytes,
        "the restored state serializes to the same bytes"
    );
    assert_eq!(run(&mut other, 3.0, 0.1, 40, 7.0), expected);
    other.free_fmu_state(again);
    other.free_fmu_state(restored);
}

#[test]
fn the_state_machine_state_is_part_of_the_state() {
    let mut i = initializing("mode");
    let saved = i.get_fmu_state().unwrap();
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(
        i.do_step(0.0, 0.1, false),
        Status::Error,
        "back in InitializationMode"
    );
    i.free_fmu_state(saved);
}

fn serialized() -> Vec<u8> {
    let mut i = warmed("source");
    let s = i.get_fmu_state().unwrap();
    let bytes = i.serialize_fmu_state(&s).unwrap();
    i.free_fmu_state(s);
    bytes
}

fn rejects(bytes: &[u8], why: &str) {
    let mut i = ready("reject");
    assert_eq!(
        i.deserialize_fmu_state(bytes).map(|_| ()),
        Err(Status::Error),
        "{why}"
    );
    assert_last(
        &i,
        Status::Error,
        &["fmi2DeSerializeFMUstate: cannot restore the FMU state", why],
    );
}

#[test]
fn garbage_truncated_and_foreign_bytes_are_rejected() {
    let good = serialized();
    rejects(&[], "shorter than the 36-byte header");
    rejects(
        b"PK\x03\x04 not a state at all, just some bytes",
        "bad magic",
    );
    rejects(&good[..good.len() - 1], "the header says");
    rejects(&good[..40], "the header says");
    let mut longer = good.clone();
    longer.push(b' ');
    rejects(&longer, "the header says");
    let mut version = good.clone();
    // A state of the previous format (version 5: no air velocity and no
    // convection model in it) is refused, saying so.
    version[8] = 5;
    rejects(&version, "format version 5, this FMU reads version 6 only");
    version[8] = 7;
    rejects(&version, "format version 7");
    let mut foreign = good.clone();
    foreign[12] ^= 1;
    rejects(&foreign, "another interface");
    let mut payload = good.clone();
    let mid = 36 + (good.len() - 36) / 2;
    payload[mid] ^= 0x01;
    rejects(&payload, "checksum mismatch");
}

#[test]
fn every_single_bit_flip_is_rejected() {
    let good = serialized();
    let mut i = ready("flips");
    // Every byte of the header, then a stride through the payload.
    let positions = (0..36).chain((36..good.len()).step_by(7));
    for at in positions {
        for bit in [0x01u8, 0x80] {
            let mut bad = good.clone();
            bad[at] ^= bit;
            assert_eq!(
                i.deserialize_fmu_state(&bad).map(|_| ()),
                Err(Status::Error),
                "byte {at}"
            );
            i = ready("flips");
        }
    }
}

#[test]
fn a_checksummed_but_undecodable_payload_is_rejected() {
    // A valid header around a payload that is not a snapshot: built by
    // hand with the format's own FNV-1a.
    let good = serialized();
    let payload = br#"{"not":"a snapshot"}"#;
    let mut bytes = good[..20].to_vec();
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&fnv1a(payload).to_le_bytes());
    bytes.extend_from_slice(payload);
    rejects(&bytes, "undecodable payload");
}

#[test]
fn serialize_needs_the_announced_size() {
    let i = warmed("size");
    let (f, c) = (i.raw(), i.component());
    let mut state = std::ptr::null_mut();
    let mut size = 0usize;
    unsafe {
        assert_eq!((f.fmi2GetFMUstate)(c, &mut state), 0);
        assert_eq!((f.fmi2SerializedFMUstateSize)(c, state, &mut size), 0);
        let mut small = vec![0i8; size - 1];
        assert_eq!(
            (f.fmi2SerializeFMUstate)(c, state, small.as_mut_ptr(), size - 1),
            3
        );
    }
    assert_last(&i, Status::Error, &["the state needs"]);
}

#[test]
fn a_state_taken_inside_a_step_ahead_restores_bit_identically() {
    // 1 ms steps at constant 7 V are served from steps of the solver's own
    // size: the state is taken between two of their ends; the voltage change
    // afterwards redoes the served step from its start.
    let mut i = ready("inside");
    run(&mut i, 0.0, 1e-3, 2345, 7.0);
    let saved = i.get_fmu_state().unwrap();
    let bytes = i.serialize_fmu_state(&saved).unwrap();
    let t = 2345.0 * 1e-3;
    let continued = |i: &mut Instance| {
        let mut rows = run(i, t, 1e-3, 1500, 7.0);
        rows.extend(run(i, t + 1.5, 1e-3, 500, 0.0));
        rows
    };
    let first = continued(&mut i);
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(continued(&mut i), first, "after fmi2SetFMUstate");
    let mut other = ready("inside-2");
    let restored = other.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(other.set_fmu_state(&restored), Status::Ok);
    assert_eq!(
        continued(&mut other),
        first,
        "after fmi2DeSerializeFMUstate"
    );
    i.free_fmu_state(saved);
    other.free_fmu_state(restored);
}
