//! Golden FMU states: serialized states written by an earlier build
//! (tests/golden/, with the outputs that build computed after them) are read
//! by this one and continue bit-identically, or are refused as
//! docs/versions.md says.
//!
//! `SMA_WRITE_GOLDEN_STATES=1 cargo test --test fmi_golden_state` writes the
//! files of this build's format (only when the format version goes up).

mod fmi_support;

use fmi2_importer::{Instance, Status};
use fmi_support::*;
use sma_actuator::fmi2::fmu_state::{fnv1a, HEADER};
use sma_actuator::fmi2::snapshot::FORMAT;
use sma_actuator::fmi2::variables::{vr, NUMBER_OF_EVENT_INDICATORS, STATES};
use std::path::PathBuf;

fn golden(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

fn writing() -> bool {
    std::env::var_os("SMA_WRITE_GOLDEN_STATES").is_some()
}

/// The format version a state's header carries.
fn format_of(bytes: &[u8]) -> u32 {
    u32::from_le_bytes(bytes[8..12].try_into().unwrap())
}

/// The bytes with the GUID hash of this build in the header: the payload
/// (what the format version covers) as this interface would have written it.
fn restamped(bytes: &[u8]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    out[12..20].copy_from_slice(&fnv1a(GUID.as_bytes()).to_le_bytes());
    out
}

fn hex_rows(rows: &[Vec<u64>]) -> String {
    rows.iter()
        .map(|r| {
            let cells: Vec<String> = r.iter().map(|b| format!("{b:016x}")).collect();
            cells.join(" ") + "\n"
        })
        .collect()
}

/// Restores `bytes` into a fresh instance; refused only for the documented
/// reason (another interface), in which case the re-stamped bytes are used.
fn restore(i: &mut Instance, bytes: &[u8]) {
    let state = match i.deserialize_fmu_state(bytes) {
        Ok(state) => state,
        Err(_) => {
            assert_last(i, Status::Error, &["another interface"]);
            i.deserialize_fmu_state(&restamped(bytes))
                .unwrap_or_else(|_| panic!("{:?}", i.messages()))
        }
    };
    assert_eq!(i.set_fmu_state(&state), Status::Ok, "{:?}", i.messages());
    i.free_fmu_state(state);
}

/// Co-Simulation, 3 s into the first heating (a transformation under way),
/// then 4 s on at 7 V and 4 s off.
fn cs_continuation(i: &mut Instance) -> Vec<Vec<u64>> {
    let mut rows = run(i, 3.0, 0.1, 40, 7.0);
    rows.extend(run(i, 7.0, 0.1, 40, 0.0));
    rows
}

/// Model Exchange in Continuous-Time Mode during the heating: the states,
/// derivatives, indicators and outputs at a few later times.
fn me_continuation(i: &mut Instance) -> Vec<Vec<u64>> {
    let x0 = i.get_continuous_states(STATES.len()).unwrap();
    let dx = i.get_derivatives(STATES.len()).unwrap();
    let mut rows = Vec::new();
    for k in 0..5 {
        let h = 0.01 * f64::from(k);
        let x: Vec<f64> = x0.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
        assert_eq!(i.set_time(2.0 + h), Status::Ok);
        assert_eq!(i.set_continuous_states(&x), Status::Ok);
        let mut row = i.get_derivatives(STATES.len()).unwrap();
        row.extend(i.get_event_indicators(NUMBER_OF_EVENT_INDICATORS).unwrap());
        row.extend(i.get_real(&OUTPUTS).unwrap());
        rows.push(row.iter().map(|v| v.to_bits()).collect());
    }
    rows
}

fn me_at_two_seconds(name: &str) -> Instance<'static> {
    let mut i = me_continuous(name);
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    i.new_discrete_states().expect("voltage event");
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    // Forward Euler to 2 s in 1 ms steps: the wire heats, no switch yet.
    for k in 0..2000 {
        let x = i.get_continuous_states(STATES.len()).unwrap();
        let dx = i.get_derivatives(STATES.len()).unwrap();
        let x: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + 1e-3 * d).collect();
        assert_eq!(i.set_time(f64::from(k + 1) * 1e-3), Status::Ok);
        assert_eq!(i.set_continuous_states(&x), Status::Ok);
        let (enter, _) = i.completed_integrator_step(true).unwrap();
        assert!(!enter, "no event in the first 2 s");
    }
    i
}

fn check(
    name: &str,
    save: impl Fn() -> Instance<'static>,
    go_on: fn(&mut Instance) -> Vec<Vec<u64>>,
) {
    let (state, expected) = (
        golden(&format!("{name}.state")),
        golden(&format!("{name}.expected")),
    );
    if writing() {
        let mut i = save();
        let saved = i.get_fmu_state().unwrap();
        let bytes = i.serialize_fmu_state(&saved).unwrap();
        std::fs::write(&state, &bytes).unwrap();
        std::fs::write(&expected, hex_rows(&go_on(&mut i))).unwrap();
        return;
    }
    let bytes = std::fs::read(&state).unwrap();
    assert!(bytes.len() > HEADER);
    let mut i = if name.starts_with("me") {
        me_instance(name)
    } else {
        ready(name)
    };
    restore(&mut i, &bytes);
    let got = hex_rows(&go_on(&mut i));
    assert_eq!(
        got,
        std::fs::read_to_string(&expected).unwrap(),
        "{name}: format {}",
        format_of(&bytes)
    );
}

#[test]
fn a_co_simulation_state_of_format_5_continues_bit_identically() {
    check(
        "cs-format5",
        || {
            let mut i = ready("golden-cs");
            run(&mut i, 0.0, 0.25, 12, 7.0);
            i
        },
        cs_continuation,
    );
}

#[test]
fn a_model_exchange_state_of_format_5_continues_bit_identically() {
    check(
        "me-format5",
        || me_at_two_seconds("golden-me"),
        me_continuation,
    );
}

/// The field names of a JSON value, depth first in their order, with their
/// paths (array elements share their array's path).
fn schema(v: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                let p = format!("{path}/{k}");
                out.push(p.clone());
                schema(v, &p, out);
            }
        }
        serde_json::Value::Array(items) => {
            let mut seen = Vec::new();
            for item in items {
                let mut fields = Vec::new();
                schema(item, path, &mut fields);
                if !seen.contains(&fields) {
                    seen.push(fields);
                }
            }
            out.extend(seen.into_iter().flatten());
        }
        _ => {}
    }
}

fn fields_of(bytes: &[u8]) -> Vec<String> {
    let json: serde_json::Value = serde_json::from_slice(&bytes[HEADER..]).unwrap();
    let mut out = Vec::new();
    schema(&json, "", &mut out);
    out
}

/// The format version is the snapshot's, not the solver's or the model's:
/// the state this build writes at the golden state's instant has exactly the
/// fields (names, nesting, order) of the golden state of its format. A field
/// a layer keeps for itself is not written; a field added to a checkpoint
/// fails here until the format version goes up (and new golden states are
/// written).
#[test]
fn this_build_writes_the_fields_of_its_format() {
    for (name, mut i) in [
        ("cs-format5", {
            let mut i = ready("fields-cs");
            run(&mut i, 0.0, 0.25, 12, 7.0);
            i
        }),
        ("me-format5", me_at_two_seconds("fields-me")),
    ] {
        let golden = std::fs::read(golden(&format!("{name}.state"))).unwrap();
        let saved = i.get_fmu_state().unwrap();
        let bytes = i.serialize_fmu_state(&saved).unwrap();
        assert_eq!(format_of(&bytes), FORMAT);
        if format_of(&golden) == FORMAT {
            assert_eq!(
                fields_of(&bytes),
                fields_of(&golden),
                "{name}: the snapshot's fields changed: raise snapshot::FORMAT"
            );
        }
        i.free_fmu_state(saved);
    }
}
