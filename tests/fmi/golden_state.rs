//! Golden FMU states: serialized states written by an earlier build
//! (tests/golden/, with the outputs that build computed after them) are read
//! by this one and continue bit-identically, or are refused as
//! docs/versions.md says.
//!
//! `SMA_WRITE_GOLDEN_STATES=1 cargo test --test fmi golden_state::` writes
//! this version's files (`<case>-<version>.state`, `.expected`) for a release.

use crate::support::*;
use fmi2_importer::{Instance, Status};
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

fn hex_rows(rows: &[Vec<u64>]) -> String {
    rows.iter()
        .map(|r| {
            let cells: Vec<String> = r.iter().map(|b| format!("{b:016x}")).collect();
            cells.join(" ") + "\n"
        })
        .collect()
}

/// This build's GUID hash, as a state's header carries it.
fn guid_hash() -> [u8; 8] {
    fnv1a(GUID.as_bytes()).to_le_bytes()
}

/// Restores `bytes` into `i` if they are a state of this build's format and
/// interface, and returns true; otherwise checks that they are refused for
/// the reason docs/versions.md gives, and returns false.
fn restore(i: &mut Instance, bytes: &[u8]) -> bool {
    let ours = format_of(bytes) == FORMAT && bytes[12..20] == guid_hash();
    let state = i.deserialize_fmu_state(bytes);
    if !ours {
        assert!(
            state.is_err(),
            "a state of another format or interface is refused"
        );
        let why = if format_of(bytes) != FORMAT {
            "format version"
        } else {
            "another interface"
        };
        assert_last(i, Status::Error, &[why]);
        return false;
    }
    let state = state.unwrap_or_else(|_| panic!("{:?}", i.messages()));
    assert_eq!(i.set_fmu_state(&state), Status::Ok, "{:?}", i.messages());
    i.free_fmu_state(state);
    true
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

/// The golden states of one case (`cs`, `me`): every version's in
/// tests/golden, each `<case>-<version>.state` with its `.expected`.
fn goldens(case: &str) -> Vec<(String, Vec<u8>)> {
    let mut found: Vec<(String, Vec<u8>)> = std::fs::read_dir(golden(""))
        .unwrap()
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            let stem = name.strip_suffix(".state")?.to_string();
            stem.starts_with(&format!("{case}-")).then_some(stem)
        })
        .map(|stem| {
            let bytes = std::fs::read(golden(&format!("{stem}.state"))).unwrap();
            (stem, bytes)
        })
        .collect();
    found.sort();
    found
}

/// Writes this build's golden state of `case` (SMA_WRITE_GOLDEN_STATES), or
/// restores every version's and compares its continuation with what the
/// build that wrote it computed.
fn check(
    case: &str,
    save: impl Fn() -> Instance<'static>,
    go_on: fn(&mut Instance) -> Vec<Vec<u64>>,
) {
    if writing() {
        let stem = format!("{case}-{}", env!("CARGO_PKG_VERSION"));
        let mut i = save();
        let saved = i.get_fmu_state().unwrap();
        let bytes = i.serialize_fmu_state(&saved).unwrap();
        std::fs::write(golden(&format!("{stem}.state")), &bytes).unwrap();
        std::fs::write(
            golden(&format!("{stem}.expected")),
            hex_rows(&go_on(&mut i)),
        )
        .unwrap();
        return;
    }
    let all = goldens(case);
    assert!(
        !all.is_empty(),
        "no golden states of `{case}` in tests/golden"
    );
    for (stem, bytes) in all {
        assert!(bytes.len() > HEADER);
        let mut i = if case == "me" {
            me_instance(&stem)
        } else {
            ready(&stem)
        };
        if restore(&mut i, &bytes) {
            let expected = std::fs::read_to_string(golden(&format!("{stem}.expected"))).unwrap();
            assert_eq!(hex_rows(&go_on(&mut i)), expected, "{stem}");
        }
    }
}

/// Golden states of this format and interface continue bit-identically;
/// those of another are refused with the reason.
#[test]
fn a_co_simulation_state_continues_bit_identically() {
    check(
        "cs",
        || {
            let mut i = ready("golden-cs");
            run(&mut i, 0.0, 0.25, 12, 7.0);
            i
        },
        cs_continuation,
    );
}

#[test]
fn a_model_exchange_state_continues_bit_identically() {
    check("me", || me_at_two_seconds("golden-me"), me_continuation);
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

/// The snapshot's fields, less those of the outputs: their names are the
/// interface's (one per declared output), which the GUID covers.
fn fields_of(bytes: &[u8]) -> Vec<String> {
    let json: serde_json::Value = serde_json::from_slice(&bytes[HEADER..]).unwrap();
    let mut out = Vec::new();
    schema(&json, "", &mut out);
    out.retain(|path| !path.contains("/outputs/"));
    out
}

/// The format version is the snapshot's, not the solver's or the model's:
/// the state this build writes at the golden states' instant has exactly
/// the fields (names, nesting, order) of every golden state of its format.
/// A field a layer keeps for itself is not written; a field added to a
/// checkpoint fails here until the format version goes up.
#[test]
fn this_build_writes_the_fields_of_its_format() {
    for (case, mut i) in [
        ("cs", {
            let mut i = ready("fields-cs");
            run(&mut i, 0.0, 0.25, 12, 7.0);
            i
        }),
        ("me", me_at_two_seconds("fields-me")),
    ] {
        let saved = i.get_fmu_state().unwrap();
        let bytes = i.serialize_fmu_state(&saved).unwrap();
        assert_eq!(format_of(&bytes), FORMAT);
        let same_format = goldens(case)
            .into_iter()
            .filter(|(_, g)| format_of(g) == FORMAT);
        let mut compared = 0;
        for (stem, golden) in same_format {
            assert_eq!(
                fields_of(&bytes),
                fields_of(&golden),
                "{stem}: the snapshot's fields changed: raise snapshot::FORMAT"
            );
            compared += 1;
        }
        assert!(compared > 0, "no golden `{case}` state of format {FORMAT}");
        i.free_fmu_state(saved);
    }
}
