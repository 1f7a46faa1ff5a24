//! The physical guard rails of the FMU: inputs and states outside the
//! model's validity give a logged warning or fmi2Discard as documented in
//! modelDescription.xml, and never a Fatal or a non-finite value.
//!
//! - |voltage| above `max_voltage` (15 V): applied, fmi2Warning once per
//!   crossing (its sign does not matter: Joule heating is V²/R);
//! - wire temperature above `max_wire_temperature` (200 °C) at a step's end:
//!   with `limit_action` = discard fmi2Discard, the instance stays at the
//!   step's start and fmi2Terminated is true; with warn (the default)
//!   fmi2Warning once per crossing and `limit_exceeded` shows it;
//! - stress above `yield_stress` (345 MPa) or below zero: the same.

use crate::support::*;
use fmi2_importer::{Instance, Status};
use sma_actuator::fmi2::types::{fmi2LastSuccessfulTime, fmi2Terminated};
use sma_actuator::fmi2::variables::{vr, VARIABLES};

/// Every Real variable's value reference.
fn all_reals() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.type_name == "Real")
        .map(|v| v.value_reference)
        .collect()
}

/// The text of the last message in logStatusWarning.
fn last_warning(i: &Instance) -> String {
    let messages = i.messages();
    let m = messages
        .iter()
        .rev()
        .find(|m| m.status == Status::Warning)
        .unwrap_or_else(|| panic!("no warning in {messages:?}"));
    assert_eq!(m.category, "logStatusWarning");
    m.text()
}

fn warnings(i: &Instance) -> usize {
    let messages = i.messages();
    messages
        .iter()
        .filter(|m| m.status == Status::Warning)
        .count()
}

#[test]
fn defaults_are_documented_in_the_model_description() {
    let spec = |name: &str| VARIABLES.iter().find(|v| v.name == name).unwrap();
    let v = spec("max_voltage");
    assert_eq!((v.start, v.unit), (Some("15"), Some("V")));
    assert!(v.description.contains("once per crossing"));
    let y = spec("yield_stress");
    assert_eq!((y.start, y.unit), (Some("3.45e8"), Some("Pa")));
    assert!(y.description.contains("345 MPa"));
    assert!(spec("max_wire_temperature")
        .description
        .contains("200 degC"));
}

#[test]
fn over_voltage_warns_once_per_crossing_and_is_applied() {
    let mut i = ready("volts");
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[20.0]), Status::Warning);
    let w = last_warning(&i);
    for part in [
        "fmi2SetReal",
        "|voltage| = 20 V",
        "max_voltage = 15 V",
        "102.6 W",
        "applied",
    ] {
        assert!(w.contains(part), "`{w}` lacks `{part}`");
    }
    assert_eq!(i.get_real(&[vr::VOLTAGE]).unwrap(), vec![20.0]);
    // Still above: no new warning, neither on setting nor on stepping.
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[25.0]), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.01, false), Status::Ok);
    let p = i.get_real(&[vr::POWER, vr::RESISTANCE]).unwrap();
    assert!((p[0] - 625.0 / p[1]).abs() < 1e-9 * p[0], "applied: {p:?}");
    assert_eq!(warnings(&i), 1);
    // Back within, then beyond again, now negative: a second warning.
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[5.0]), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[-16.0]), Status::Warning);
    assert!(last_warning(&i).contains("|voltage| = 16 V"));
    assert_eq!(warnings(&i), 2);
    assert_eq!(i.do_step(0.01, 0.01, false), Status::Ok, "still stepping");
}

#[test]
fn negative_voltage_heats_as_the_positive_one() {
    let mut plus = ready("plus");
    let mut minus = ready("minus");
    run(&mut plus, 0.0, 0.1, 30, 7.0);
    run(&mut minus, 0.0, 0.1, 30, -7.0);
    let (p, m) = (
        plus.get_real(&OUTPUTS).unwrap(),
        minus.get_real(&OUTPUTS).unwrap(),
    );
    let currents = [vr::CURRENT, vr::MODULE_CURRENT];
    for (k, (a, b)) in p.iter().zip(&m).enumerate() {
        // The currents, V/R, change sign with V.
        let b = if currents.contains(&OUTPUTS[k]) {
            -b
        } else {
            *b
        };
        assert_eq!(a.to_bits(), b.to_bits(), "output {k}: {p:?} vs {m:?}");
    }
}

#[test]
fn a_ramp_crossing_the_limit_warns_at_the_step_end() {
    let mut i = ready("ramp");
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[14.0]), Status::Ok);
    assert_eq!(
        i.set_real_input_derivatives(&[vr::VOLTAGE], &[1], &[1.0]),
        Status::Ok
    );
    assert_eq!(i.do_step(0.0, 0.5, false), Status::Ok, "14.5 V");
    assert_eq!(i.do_step(0.5, 1.0, false), Status::Warning, "15.5 V");
    assert!(last_warning(&i).contains("fmi2DoStep: |voltage| = 15.5 V"));
    assert_eq!(i.do_step(1.5, 0.5, false), Status::Ok, "16 V: still above");
    assert_eq!(i.get_real(&[vr::TIME]).unwrap(), vec![2.0]);
}

#[test]
fn max_voltage_is_a_parameter_and_must_be_positive() {
    let mut i = initializing("limit");
    assert_eq!(i.set_real(&[vr::MAX_VOLTAGE], &[30.0]), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[20.0]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    // Lowered in Initialization Mode below a voltage already set: the
    // warning comes when the limit is set, or at the latest on leaving it.
    let mut i = initializing("lowered");
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[12.0]), Status::Ok);
    assert_eq!(i.set_real(&[vr::MAX_VOLTAGE], &[10.0]), Status::Warning);
    assert_eq!(i.exit_initialization_mode(), Status::Ok, "warned already");
    let mut i = initializing("zero");
    assert_eq!(i.set_real(&[vr::MAX_VOLTAGE], &[0.0]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert_last(&i, Status::Error, &["parameter `max_voltage`: must be > 0"]);
}

#[test]
fn over_temperature_discard_names_the_temperature_and_the_limit() {
    let mut i = initializing("hot");
    assert_eq!(i.set_integer(&[vr::LIMIT_ACTION], &[2]), Status::Ok);
    assert_eq!(
        i.set_real(&[vr::MAX_WIRE_TEMPERATURE], &[330.0]),
        Status::Ok
    );
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[10.0]), Status::Ok);
    assert_eq!(i.do_step(0.0, 1.0, false), Status::Ok);
    let before = i.get_real(&all_reals()).unwrap();
    assert_eq!(i.do_step(1.0, 5.0, false), Status::Discard);
    let m = i.last_message().unwrap();
    for part in [
        "at t = 6 s, the wire temperature ",
        " K (",
        "degC) is above max_wire_temperature = 330 K (56.85 degC)",
        "limit_action = discard: the instance stays at t = 1 s",
    ] {
        assert!(m.contains(part), "`{m}` lacks `{part}`");
    }
    assert_eq!(i.get_real(&all_reals()).unwrap(), before, "at the start");
    assert_eq!(i.get_real_status(fmi2LastSuccessfulTime), Ok(1.0));
    assert_eq!(i.get_boolean_status(fmi2Terminated), Ok(true));
    assert_eq!(i.get_integer(&[vr::LIMIT_EXCEEDED]), Ok(vec![2]));
}

#[test]
fn stress_beyond_yield_is_discarded_and_the_instance_stays() {
    // 7 V pulls the stress from 26 MPa to about 100 MPa: a 60 MPa yield
    // strength is crossed on the way.
    let mut i = initializing("yield");
    assert_eq!(i.set_integer(&[vr::LIMIT_ACTION], &[2]), Status::Ok);
    assert_eq!(i.set_real(&[vr::YIELD_STRESS], &[60e6]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    let mut t = 0.0;
    let mut before = i.get_real(&all_reals()).unwrap();
    let status = loop {
        let s = i.do_step(t, 0.5, false);
        if s != Status::Ok {
            break s;
        }
        t += 0.5;
        before = i.get_real(&all_reals()).unwrap();
        assert!(t < 60.0, "the stress never reached 60 MPa");
    };
    assert_eq!(status, Status::Discard);
    let m = i.last_message().unwrap();
    for part in [
        "the wire stress ",
        " MPa is beyond yield_stress = 60 MPa",
        "the instance stays at t = ",
    ] {
        assert!(m.contains(part), "`{m}` lacks `{part}`");
    }
    assert_eq!(i.messages().last().unwrap().category, "logStatusDiscard");
    assert_eq!(i.get_real(&all_reals()).unwrap(), before, "at the start");
    assert!(i.get_real(&[vr::STRESS]).unwrap()[0] <= 60e6);
    assert_eq!(i.get_real_status(fmi2LastSuccessfulTime), Ok(t));
    // A master can go back to a saved state and retry, as for overheating.
    let state = i.get_fmu_state().unwrap();
    assert_eq!(i.set_fmu_state(&state), Status::Ok);
    assert_eq!(i.free_fmu_state(state), Status::Ok);
    assert_eq!(
        i.terminate(),
        Status::Ok,
        "Terminate is allowed in StepFailed"
    );
}

#[test]
fn a_load_beyond_yield_warns_at_once_and_the_next_step_is_discarded() {
    // The wire takes a load step up elastically at once: 100 N adds about
    // 27 MPa to the 26 MPa preload, 3 kN gives about 840 MPa.
    let mut i = initializing("load");
    assert_eq!(i.set_integer(&[vr::LIMIT_ACTION], &[2]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[100.0]), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.1, false), Status::Ok);
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[3000.0]), Status::Warning);
    let w = last_warning(&i);
    assert!(
        w.contains("load_force = 3000 N") && w.contains("beyond yield_stress = 345 MPa"),
        "{w}"
    );
    assert!(i.get_real(&[vr::STRESS]).unwrap()[0] > 345e6);
    assert_eq!(i.do_step(0.1, 0.1, false), Status::Discard);
    assert_last(&i, Status::Discard, &["beyond yield_stress = 345 MPa"]);
}

#[test]
fn warn_is_the_default_the_run_goes_on_and_limit_exceeded_shows_it() {
    // Table 1 at a steady 15 V crosses 345 MPa after about 2.3 s.
    let mut i = ready("warn");
    assert_eq!(i.get_integer(&[vr::LIMIT_ACTION]), Ok(vec![1]));
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[14.0]), Status::Ok);
    let mut statuses = Vec::new();
    let mut exceeded = Vec::new();
    for k in 0..40 {
        statuses.push(i.do_step(f64::from(k) * 0.25, 0.25, false));
        exceeded.push(i.get_integer(&[vr::LIMIT_EXCEEDED]).unwrap()[0]);
    }
    let first = exceeded
        .iter()
        .position(|&e| e & 1 != 0)
        .expect("yield crossed");
    assert!(exceeded[..first].iter().all(|&e| e == 0), "{exceeded:?}");
    assert_eq!(statuses[first], Status::Warning, "the crossing warns");
    assert!(statuses[..first].iter().all(|&s| s == Status::Ok));
    // Once per crossing: later steps beyond the same limit are quiet
    // unless another limit is crossed.
    let more = statuses[first + 1..]
        .iter()
        .filter(|&&s| s == Status::Warning);
    assert!(more.count() <= 1, "{statuses:?}");
    assert!(i.get_real(&[vr::STRESS]).unwrap()[0] > 345e6);
    let w = last_warning(&i);
    assert!(w.contains("limit_action = warn"), "{w}");
    assert_eq!(i.get_boolean_status(fmi2Terminated), Ok(false));
    assert_eq!(i.get_real_status(fmi2LastSuccessfulTime), Ok(10.0));
}

#[test]
fn a_pushing_load_is_the_slack_limit() {
    // -300 N pushes the arm: the wire stress would be about -53 MPa.
    let mut i = ready("slack");
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[-300.0]), Status::Warning);
    assert!(last_warning(&i).contains("a wire cannot push"));
    assert_eq!(i.do_step(0.0, 0.1, false), Status::Warning);
    assert_eq!(i.get_integer(&[vr::LIMIT_EXCEEDED]), Ok(vec![4]));
    assert_eq!(i.do_step(0.1, 0.1, false), Status::Ok, "warned once");
    assert_eq!(i.get_integer(&[vr::LIMIT_EXCEEDED]), Ok(vec![4]));
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[0.0]), Status::Ok);
    assert_eq!(i.do_step(0.2, 0.1, false), Status::Ok);
    assert_eq!(i.get_integer(&[vr::LIMIT_EXCEEDED]), Ok(vec![0]));
}

#[test]
fn limit_action_takes_only_its_items() {
    let mut i = initializing("action");
    assert_eq!(i.set_integer(&[vr::LIMIT_ACTION], &[3]), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["`limit_action` must be 1 (warn) or 2 (discard), got 3"],
    );
}

#[test]
fn yield_stress_must_be_above_the_initial_stress() {
    let mut i = initializing("weak");
    assert_eq!(i.set_real(&[vr::YIELD_STRESS], &[1e6]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["parameter `yield_stress`: must be above the initial wire stress"],
    );
}

/// What a call may answer to any input, however far outside the model.
fn allowed(status: Status, what: &str) -> Status {
    assert!(
        matches!(
            status,
            Status::Ok | Status::Warning | Status::Discard | Status::Error
        ),
        "{what}: {status:?}"
    );
    status
}

/// Every Real is readable and finite. Where `model_may_fail` (in
/// Initialization Mode, where the outputs come from a model built from the
/// values set so far), fmi2Error with a message is the other right answer:
/// inputs it cannot be built for give no numbers at all.
fn finite(i: &Instance, what: &str, model_may_fail: bool) {
    let values = match i.get_real(&all_reals()) {
        Ok(values) => values,
        Err(Status::Error) if model_may_fail => {
            let m = i.last_message().unwrap_or_default();
            assert!(m.starts_with("fmi2GetReal: "), "{what}: {m}");
            return;
        }
        Err(s) => panic!("{what}: fmi2GetReal gave {s:?}: {:?}", i.last_message()),
    };
    for (v, spec) in values
        .iter()
        .zip(VARIABLES.iter().filter(|v| v.type_name == "Real"))
    {
        assert!(v.is_finite(), "{what}: {} = {v}", spec.name);
    }
}

/// Sets `input` to `value` in Initialization Mode or after the start (then
/// with 7 V on), steps with growing sizes while the instance lets it, and
/// checks every status and every value on the way.
fn drive(input: u32, value: f64, before_start: bool) -> Vec<Status> {
    let what = format!("vr {input} = {value} (before start: {before_start})");
    let mut i = initializing(&what);
    let mut statuses = Vec::new();
    if before_start {
        statuses.push(allowed(i.set_real(&[input], &[value]), &what));
        finite(&i, &what, true);
        statuses.push(allowed(i.exit_initialization_mode(), &what));
    } else {
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
        assert_eq!(i.do_step(0.0, 1.0, false), Status::Ok);
        statuses.push(allowed(i.set_real(&[input], &[value]), &what));
    }
    if *statuses.last().unwrap() == Status::Error {
        finite(&i, &what, before_start);
        return statuses;
    }
    let mut t = i.get_real(&[vr::TIME]).unwrap()[0];
    for h in [1e-6, 1e-3, 0.1, 1.0, 10.0, 100.0] {
        let s = allowed(i.do_step(t, h, false), &what);
        statuses.push(s);
        finite(&i, &what, false);
        if !matches!(s, Status::Ok | Status::Warning) {
            break;
        }
        t += h;
    }
    let state = i.get_fmu_state().unwrap();
    let bytes = i.serialize_fmu_state(&state).unwrap();
    assert_eq!(i.free_fmu_state(state), Status::Ok);
    assert!(!bytes.is_empty());
    statuses
}

#[test]
fn extreme_inputs_never_give_fatal_nor_non_finite_values() {
    let cases = [
        (vr::VOLTAGE, 1e6),
        (vr::VOLTAGE, -1e6),
        (vr::LOAD_FORCE, 1e9),
        (vr::LOAD_FORCE, -1e9),
        (vr::AMBIENT_TEMPERATURE, 1.0),
        (vr::AMBIENT_TEMPERATURE, 1e4),
    ];
    for (input, value) in cases {
        for before_start in [true, false] {
            let statuses = drive(input, value, before_start);
            println!("vr {input} = {value:e}, before start {before_start}: {statuses:?}");
        }
    }
}

#[test]
fn a_megavolt_warns_then_discards_the_step() {
    let mut i = ready("megavolt");
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[1e6]), Status::Warning);
    assert_eq!(i.do_step(0.0, 0.01, false), Status::Discard);
    let m = i.last_message().unwrap();
    assert!(m.contains("stays at t = 0 s"), "{m}");
    finite(&i, "1 MV", false);
    assert_eq!(i.get_real(&[vr::WIRE_TEMPERATURE]).unwrap(), vec![298.15]);
}
