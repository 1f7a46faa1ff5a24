//! Serialized-state fuzzing (issue 5): fmi2DeSerializeFMUstate on random
//! bytes, every truncation of valid states, every single bit flip, random
//! multiple flips, changed magic / version / GUID hash, lying payload
//! lengths, and payloads rewritten with the checksum fixed up (a state that
//! passes every byte-level check but says something else). Every rejection
//! is fmi2Error with a message naming the function; nothing crashes; a
//! buffer that is accepted must re-serialize to the original bytes (the
//! only exception: payloads whose checksum was fixed up on purpose, which
//! are then checked to be usable without a panic or a non-finite output).
//!
//! The byte form (crates/sma-instance/src/fmu_state.rs, version 6): magic `SMAFMUS\0` (8),
//! version u32 (6), FNV-1a 64 of the GUID (8), payload length u64 (8),
//! FNV-1a 64 of the payload (8), payload (JSON).
//!
//! `SMA_STATE_FUZZ_CASES` scales the random parts (default 2000).

use crate::support::rng::{seeded, Rng as _, SplitMix64};
use crate::support::*;
use fmi2_importer::{Instance, Status};
use sma_actuator::fmi2::fmu_state::{fnv1a, HEADER, MAGIC};
use sma_actuator::fmi2::variables::{vr, VARIABLES};

fn cases() -> u64 {
    env_number("SMA_STATE_FUZZ_CASES", 2000)
}

/// SplitMix64 (`rand_xoshiro`'s), seeded: the same bytes on every run.
struct Rng(SplitMix64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0.next_u64()
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

fn word(bytes: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap())
}

/// A header and payload with length and checksum made to match.
fn with_payload(header_of: &[u8], payload: &[u8]) -> Vec<u8> {
    let mut out = header_of[..HEADER].to_vec();
    out[20..28].copy_from_slice(&(payload.len() as u64).to_le_bytes());
    out[28..36].copy_from_slice(&fnv1a(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

/// Serialized states of instances in several states (the richest first:
/// 3 s heated, a transformation under way).
fn valid_states() -> Vec<(&'static str, Vec<u8>)> {
    let mut out = Vec::new();
    let mut take = |what: &'static str, i: &mut Instance| {
        let s = i.get_fmu_state().expect("get state");
        let b = i.serialize_fmu_state(&s).expect("serialize");
        assert_eq!(i.free_fmu_state(s), Status::Ok);
        out.push((what, b));
    };
    let mut i = ready("heated");
    run(&mut i, 0.0, 0.25, 12, 7.0);
    take("StepComplete, heated 3 s", &mut i);
    take("Instantiated", &mut instance("fresh"));
    take("InitializationMode", &mut initializing("init"));
    take("Terminated", &mut terminated("done"));
    take("Error", &mut errored("err"));
    out
}

/// The layout this test knows, spelt out rather than taken from the crate:
/// a change of the format must update it.
fn check_layout(bytes: &[u8]) {
    assert_eq!(HEADER, 36, "header length");
    assert_eq!(&bytes[..8], b"SMAFMUS\0", "magic");
    assert_eq!(
        u32::from_le_bytes(bytes[8..12].try_into().unwrap()),
        6,
        "version"
    );
    assert_eq!(
        word(bytes, 20) as usize,
        bytes.len() - HEADER,
        "payload length"
    );
    assert_eq!(word(bytes, 28), fnv1a(&bytes[HEADER..]), "checksum");
}

/// Tallies of one run of the checks.
#[derive(Default, Debug)]
struct Tally {
    tried: u64,
    rejected: u64,
    accepted_identical: u64,
}

/// Deserializes `bytes` on `i`: rejected with fmi2Error and a message, or
/// accepted and then re-serializing to exactly `original`.
fn check(i: &mut Instance, bytes: &[u8], original: &[u8], what: &str, tally: &mut Tally) {
    tally.tried += 1;
    i.take_messages();
    match i.deserialize_fmu_state(bytes) {
        Err(status) => {
            assert_eq!(status, Status::Error, "{what}: status");
            let m = i.take_messages();
            assert!(
                m.iter()
                    .any(|m| m.status == Status::Error
                        && m.text().contains("fmi2DeSerializeFMUstate")),
                "{what}: rejected without an error message: {m:?}"
            );
            tally.rejected += 1;
        }
        Ok(state) => {
            let again = i.serialize_fmu_state(&state);
            assert_eq!(i.free_fmu_state(state), Status::Ok);
            let again = again.unwrap_or_else(|s| panic!("{what}: accepted, then {s:?}"));
            assert!(
                again == original,
                "{what}: a mutated buffer ({} bytes) was accepted as a different state",
                bytes.len()
            );
            tally.accepted_identical += 1;
        }
    }
}

#[test]
fn every_truncation_is_rejected() {
    let mut i = ready("truncate");
    for (what, bytes) in valid_states() {
        check_layout(&bytes);
        let mut t = Tally::default();
        for n in 0..bytes.len() {
            check(
                &mut i,
                &bytes[..n],
                &bytes,
                &format!("{what}: first {n} bytes"),
                &mut t,
            );
        }
        assert_eq!(t.rejected, bytes.len() as u64, "{what}: {t:?}");
        eprintln!(
            "{what}: {} truncations of {} bytes rejected",
            t.rejected,
            bytes.len()
        );
        // The full buffer is still accepted, as itself.
        check(&mut i, &bytes, &bytes, what, &mut t);
        assert_eq!(t.accepted_identical, 1);
    }
}

#[test]
fn every_single_bit_flip_is_rejected() {
    let mut i = ready("flip");
    let states = valid_states();
    let mut total = 0;
    for (what, bytes) in &states {
        let mut t = Tally::default();
        let mut b = bytes.clone();
        for bit in 0..bytes.len() * 8 {
            b[bit / 8] ^= 1 << (bit % 8);
            check(
                &mut i,
                &b,
                bytes,
                &format!("{what}: bit {bit} flipped"),
                &mut t,
            );
            b[bit / 8] ^= 1 << (bit % 8);
        }
        assert_eq!(t.rejected, bytes.len() as u64 * 8, "{what}: {t:?}");
        total += t.rejected;
    }
    eprintln!("{total} single bit flips rejected");
}

#[test]
fn multiple_bit_flips_and_byte_changes_are_rejected() {
    let mut i = ready("flips");
    let states = valid_states();
    let mut rng = Rng(seeded(0x5eed_0005));
    let mut t = Tally::default();
    for k in 0..cases() {
        let (what, bytes) = &states[k as usize % states.len()];
        let mut b = bytes.clone();
        let flips = 2 + rng.below(15);
        for _ in 0..flips {
            let bit = rng.below(b.len() * 8);
            b[bit / 8] ^= 1 << (bit % 8);
        }
        // Also a run of bytes overwritten, in half the cases.
        if k % 2 == 1 {
            let at = rng.below(b.len());
            let n = 1 + rng.below(16.min(b.len() - at));
            let garbage = rng.bytes(n);
            b[at..at + n].copy_from_slice(&garbage);
        }
        check(&mut i, &b, bytes, &format!("{what}: case {k}"), &mut t);
    }
    eprintln!("multiple flips: {t:?}");
    assert_eq!(t.rejected + t.accepted_identical, cases());
}

#[test]
fn random_bytes_are_rejected() {
    let mut i = ready("random");
    let (_, valid) = &valid_states()[0];
    let mut rng = Rng(seeded(0xbad_b17e5));
    let mut t = Tally::default();
    for k in 0..cases() {
        let n = rng.below(2 * valid.len());
        let mut b = rng.bytes(n);
        // A third with the right magic, a third with the whole valid header
        // (payload length and checksum then lie).
        match k % 3 {
            1 if n >= 8 => b[..8].copy_from_slice(&MAGIC),
            2 if n >= HEADER => b[..HEADER].copy_from_slice(&valid[..HEADER]),
            _ => {}
        }
        check(
            &mut i,
            &b,
            valid,
            &format!("random case {k} ({n} bytes)"),
            &mut t,
        );
    }
    eprintln!("random bytes: {t:?}");
    assert_eq!(t.rejected, cases(), "{t:?}");
}

#[test]
fn wrong_magic_version_guid_and_lying_lengths_are_rejected() {
    let mut i = ready("header");
    let (_, valid) = &valid_states()[0];
    let payload_len = (valid.len() - HEADER) as u64;
    let mut t = Tally::default();
    let mut set = |at: usize, field: &[u8], what: &str, t: &mut Tally| {
        let mut b = valid.clone();
        b[at..at + field.len()].copy_from_slice(field);
        check(&mut i, &b, valid, what, t);
    };
    for magic in [*b"SMAFMUS\x01", *b"smafmus\0", [0; 8], *b"\0SMAFMUS"] {
        set(0, &magic, "magic", &mut t);
    }
    for version in [0u32, 1, 2, 3, 4, 5, 7, 0x100, 1 << 31, u32::MAX] {
        set(
            8,
            &version.to_le_bytes(),
            &format!("version {version}"),
            &mut t,
        );
    }
    for guid_hash in [0u64, u64::MAX, word(valid, 12) ^ 1, fnv1a(b"another GUID")] {
        set(12, &guid_hash.to_le_bytes(), "GUID hash", &mut t);
    }
    for len in [
        0,
        1,
        payload_len - 1,
        payload_len + 1,
        payload_len * 2,
        valid.len() as u64,
        1 << 32,
        u64::MAX,
        u64::MAX - payload_len,
    ] {
        set(
            20,
            &len.to_le_bytes(),
            &format!("payload length {len}"),
            &mut t,
        );
    }
    for sum in [0u64, u64::MAX, word(valid, 28).wrapping_add(1)] {
        set(28, &sum.to_le_bytes(), "checksum", &mut t);
    }
    // Garbage after the declared payload, header unchanged.
    let mut longer = valid.clone();
    longer.extend_from_slice(b"{}");
    check(&mut i, &longer, valid, "2 bytes appended", &mut t);
    // A shorter payload with length and checksum to match (a state cut at
    // the JSON level).
    let payload = &valid[HEADER..];
    for n in [0, 1, payload.len() / 2, payload.len() - 1] {
        let b = with_payload(valid, &payload[..n]);
        check(
            &mut i,
            &b,
            valid,
            &format!("payload cut to {n}, header fixed"),
            &mut t,
        );
    }
    eprintln!("header and lengths: {t:?}");
    assert_eq!(t.rejected, t.tried, "{t:?}");
}

#[test]
fn a_rejected_buffer_leaves_a_reused_state_unchanged() {
    let mut i = ready("reuse");
    run(&mut i, 0.0, 0.25, 8, 7.0);
    let saved = i.get_fmu_state().unwrap();
    let before = i.serialize_fmu_state(&saved).unwrap();
    let raw = fmu().raw();
    let c = i.component();
    let mut ptr = saved.as_ptr();
    let mut bad = before.clone();
    let n = bad.len();
    bad[n - 3] ^= 0x40;
    let status =
        unsafe { (raw.fmi2DeSerializeFMUstate)(c, bad.as_ptr().cast(), bad.len(), &mut ptr) };
    assert_eq!(status, sma_actuator::fmi2::types::fmi2Error);
    assert_eq!(ptr, saved.as_ptr(), "the FMUstate argument is untouched");
    assert_eq!(
        i.serialize_fmu_state(&saved).unwrap(),
        before,
        "and so is the state"
    );
    // A valid buffer of another state overwrites it in place.
    let other = valid_states().remove(1).1;
    let status =
        unsafe { (raw.fmi2DeSerializeFMUstate)(c, other.as_ptr().cast(), other.len(), &mut ptr) };
    assert_eq!(status, sma_actuator::fmi2::types::fmi2OK);
    assert_eq!(ptr, saved.as_ptr(), "reused in place");
    assert_eq!(i.serialize_fmu_state(&saved).unwrap(), other);
    assert_eq!(i.free_fmu_state(saved), Status::Ok);
}

#[test]
fn deeply_nested_and_malformed_json_payloads_are_rejected() {
    let mut i = ready("json");
    let (_, valid) = &valid_states()[0];
    let payload = String::from_utf8(valid[HEADER..].to_vec()).expect("JSON payload");
    let mut t = Tally::default();
    let nested = "[".repeat(200_000);
    let objects = "{\"a\":".repeat(100_000);
    let cases: Vec<(String, String)> = vec![
        ("empty".into(), String::new()),
        ("null".into(), "null".into()),
        ("an array".into(), "[]".into()),
        ("an empty object".into(), "{}".into()),
        ("200000 nested arrays".into(), nested),
        ("100000 nested objects".into(), objects),
        (
            "not UTF-8".into(),
            String::from_utf8_lossy(b"\xff\xfe").into_owned(),
        ),
        ("the payload twice".into(), format!("{payload}{payload}")),
        ("a number where the object is".into(), "1e999".into()),
        ("mode Fatal".into(), replace_mode(&payload, "Fatal")),
        (
            "mode StepInProgress".into(),
            replace_mode(&payload, "StepInProgress"),
        ),
        (
            "mode Instantiated with a model".into(),
            replace_mode(&payload, "Instantiated"),
        ),
        ("mode unknown".into(), replace_mode(&payload, "Bogus")),
        (
            "no actuator in StepComplete".into(),
            replace_actuator(&payload),
        ),
    ];
    for (what, p) in &cases {
        let b = with_payload(valid, p.as_bytes());
        check(&mut i, &b, valid, what, &mut t);
    }
    eprintln!("malformed payloads: {t:?}");
    assert_eq!(t.rejected, t.tried, "{t:?}");
}

fn replace_mode(payload: &str, mode: &str) -> String {
    let at = payload.find("\"mode\":\"").expect("a mode field") + 8;
    let end = at + payload[at..].find('"').unwrap();
    format!("{}{mode}{}", &payload[..at], &payload[end..])
}

fn replace_actuator(payload: &str) -> String {
    let key = "\"actuator\":";
    let at = payload.find(key).expect("an actuator field") + key.len();
    // The actuator object runs to its matching brace.
    let mut depth = 0;
    let mut end = at;
    for (k, ch) in payload[at..].char_indices() {
        match ch {
            '{' | '[' => depth += 1,
            '}' | ']' => {
                depth -= 1;
                if depth == 0 {
                    end = at + k + 1;
                    break;
                }
            }
            _ => {}
        }
    }
    format!("{}null{}", &payload[..at], &payload[end..])
}

/// The byte ranges of the JSON numbers in `payload`.
fn numbers(payload: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut k = 0;
    let mut in_string = false;
    while k < payload.len() {
        let c = payload[k];
        if in_string {
            if c == b'\\' {
                k += 1;
            } else if c == b'"' {
                in_string = false;
            }
            k += 1;
            continue;
        }
        if c == b'"' {
            in_string = true;
            k += 1;
            continue;
        }
        if c == b'-' || c.is_ascii_digit() {
            let start = k;
            while k < payload.len()
                && matches!(payload[k], b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9')
            {
                k += 1;
            }
            out.push((start, k));
            continue;
        }
        k += 1;
    }
    out
}

/// Payloads rewritten with the checksum fixed up: every number in a valid
/// state replaced in turn by extreme values. Such a buffer passes every
/// byte-level check, so the FMU may accept it; then it must still never
/// panic (fmi2Fatal) and never give a non-finite output with fmi2OK, in
/// fmi2SetFMUstate, fmi2GetReal of every Real or a step.
#[test]
fn checksummed_payload_rewrites_never_panic_or_give_non_finite_outputs() {
    let states = valid_states();
    let (_, valid) = &states[0];
    let payload = &valid[HEADER..];
    let spots = numbers(payload);
    let replacements: [&[u8]; 9] = [
        b"1e308",
        b"-1e308",
        b"0",
        b"-1",
        b"1e-320",
        b"4294967296",
        b"18446744073709551616",
        b"0.5",
        b"-0.0",
    ];
    let reals: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.type_name == "Real")
        .map(|v| v.value_reference)
        .collect();
    let budget = cases() as usize * 2;
    let stride = (spots.len() * replacements.len() / budget.max(1)).max(1);
    let (mut tried, mut accepted, mut rejected) = (0u64, 0u64, 0u64);
    let mut loader = ready("loader");
    let mut failures = Vec::new();
    for (k, (&(a, b), r)) in spots
        .iter()
        .flat_map(|s| replacements.iter().map(move |r| (s, *r)))
        .enumerate()
        .filter(|(k, _)| k.is_multiple_of(stride))
    {
        let mut p = payload[..a].to_vec();
        p.extend_from_slice(r);
        p.extend_from_slice(&payload[b..]);
        let bytes = with_payload(valid, &p);
        let what = format!(
            "number {k}/{} `{}` at byte {a} -> `{}` (after `{}`)",
            spots.len() * replacements.len(),
            String::from_utf8_lossy(&payload[a..b]),
            String::from_utf8_lossy(r),
            String::from_utf8_lossy(&payload[a.saturating_sub(40)..a])
        );
        tried += 1;
        loader.take_messages();
        let state = match loader.deserialize_fmu_state(&bytes) {
            Err(s) => {
                assert_eq!(s, Status::Error, "{what}");
                rejected += 1;
                continue;
            }
            Ok(state) => state,
        };
        accepted += 1;
        let mut i = ready("user");
        let s = i.set_fmu_state(&state);
        assert_eq!(loader.free_fmu_state(state), Status::Ok);
        if s == Status::Fatal {
            failures.push(format!(
                "{what}: fmi2SetFMUstate Fatal: {:?}",
                i.last_message()
            ));
            continue;
        }
        if s != Status::Ok {
            continue;
        }
        match i.get_real(&reals) {
            Err(Status::Fatal) => {
                failures.push(format!("{what}: fmi2GetReal Fatal: {:?}", i.last_message()));
                continue;
            }
            Ok(v) => {
                if let Some(j) = v.iter().position(|x| !x.is_finite()) {
                    failures.push(format!(
                        "{what}: fmi2GetReal OK with {} = {}",
                        VARIABLES
                            .iter()
                            .find(|s| s.value_reference == reals[j])
                            .unwrap()
                            .name,
                        v[j]
                    ));
                }
            }
            Err(_) => {}
        }
        let t = i.get_real(&[vr::TIME]).map(|v| v[0]).unwrap_or(0.0);
        let step = i.do_step(t, 0.01, false);
        if step == Status::Fatal {
            failures.push(format!("{what}: fmi2DoStep Fatal: {:?}", i.last_message()));
        }
    }
    eprintln!(
        "checksummed rewrites: {tried} tried, {accepted} accepted, {rejected} rejected, {} failures",
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {tried} rewritten states broke the FMU; first ones:\n{}",
        failures.len(),
        failures[..failures.len().min(10)].join("\n")
    );
}
