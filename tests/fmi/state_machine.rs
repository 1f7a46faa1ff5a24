//! Every FMI function in every reachable state: where the FMI 2.0
//! Co-Simulation table (section 4.2.4) forbids it, fmi2Error and a log
//! line naming the function and the state; where it allows it, no such line.

use crate::support::*;
use fmi2_importer::{Instance, Status};
use sma_actuator::fmi2::variables::vr;

/// The states an instance of this (synchronous) FMU can be driven into.
const STATES: [&str; 6] = [
    "Instantiated",
    "InitializationMode",
    "StepComplete",
    "StepFailed",
    "Terminated",
    "Error",
];

fn in_state(state: &str) -> Instance<'static> {
    match state {
        "Instantiated" => instance("sm"),
        "InitializationMode" => initializing("sm"),
        "StepComplete" => ready("sm"),
        "StepFailed" => step_failed("sm"),
        "Terminated" => terminated("sm"),
        "Error" => errored("sm"),
        _ => unreachable!(),
    }
}

fn status<T>(a: Result<T, Status>) -> Status {
    a.map(|_| Status::Ok).unwrap_or_else(|s| s)
}

type Caller = fn(&mut Instance) -> Status;

const ALL: &[&str] = &STATES;
const READ: &[&str] = &[
    "InitializationMode",
    "StepComplete",
    "StepFailed",
    "Terminated",
    "Error",
];
const WRITE: &[&str] = &["Instantiated", "InitializationMode", "StepComplete"];
const STATUS: &[&str] = &["StepComplete", "StepFailed", "Terminated"];

/// (function, where the standard allows it, a call with valid arguments).
fn table() -> Vec<(&'static str, &'static [&'static str], Caller)> {
    vec![
        ("SetDebugLogging", ALL, |i| i.set_debug_logging(true, &[])),
        ("SetupExperiment", &["Instantiated"], |i| {
            i.setup_experiment(None, 0.0, None)
        }),
        ("EnterInitializationMode", &["Instantiated"], |i| {
            i.enter_initialization_mode()
        }),
        ("ExitInitializationMode", &["InitializationMode"], |i| {
            i.exit_initialization_mode()
        }),
        ("Terminate", &["StepComplete", "StepFailed"], |i| {
            i.terminate()
        }),
        ("Reset", ALL, |i| i.reset()),
        ("GetReal", READ, |i| status(i.get_real(&[vr::TIME]))),
        ("GetInteger", READ, |i| {
            status(i.get_integer(&[vr::BRANCHES]))
        }),
        ("GetBoolean", READ, |i| status(i.get_boolean(&[]))),
        ("GetString", READ, |i| status(i.get_string(&[]))),
        ("SetReal", WRITE, |i| i.set_real(&[vr::VOLTAGE], &[0.0])),
        ("SetInteger", WRITE, |i| i.set_integer(&[], &[])),
        ("SetBoolean", WRITE, |i| i.set_boolean(&[], &[])),
        ("SetString", WRITE, |i| i.set_string(&[], &[])),
        ("GetFMUstate", ALL, |i| match i.get_fmu_state() {
            Ok(s) => i.free_fmu_state(s),
            Err(e) => e,
        }),
        ("SerializedFMUstateSize", ALL, |i| match i.get_fmu_state() {
            Ok(s) => {
                let st = status(i.serialize_fmu_state(&s));
                i.free_fmu_state(s);
                st
            }
            Err(e) => e,
        }),
        ("GetDirectionalDerivative", READ, |i| {
            status(i.directional_derivative(&[vr::CURRENT], &[vr::VOLTAGE], &[1.0]))
        }),
        ("SetRealInputDerivatives", WRITE, |i| {
            i.set_real_input_derivatives(&[vr::VOLTAGE], &[1], &[0.0])
        }),
        (
            "GetRealOutputDerivatives",
            &["StepComplete", "StepFailed", "Terminated", "Error"],
            |i| status(i.get_real_output_derivatives(&[vr::STRESS], &[1])),
        ),
        ("DoStep", &["StepComplete"], |i| i.do_step(0.0, 0.01, false)),
        ("CancelStep", &[], |i| i.cancel_step()),
        ("GetStatus", STATUS, |i| status(i.get_status(0))),
        ("GetRealStatus", STATUS, |i| status(i.get_real_status(2))),
        ("GetIntegerStatus", STATUS, |i| {
            status(i.get_integer_status(0))
        }),
        ("GetBooleanStatus", STATUS, |i| {
            status(i.get_boolean_status(3))
        }),
        ("GetStringStatus", STATUS, |i| {
            status(i.get_string_status(1))
        }),
    ]
}

#[test]
fn every_function_in_every_state() {
    let mut forbidden = 0;
    for (function, allowed, call) in table() {
        for state in STATES {
            let mut i = in_state(state);
            let before = i.messages().len();
            let got = call(&mut i);
            let wrong = format!("fmi2{function}: not allowed in state {state}");
            let logged: Vec<String> = i.messages()[before..].iter().map(|m| m.text()).collect();
            if allowed.contains(&state) {
                assert!(
                    !logged.iter().any(|m| m.contains("not allowed")),
                    "{wrong}?? {logged:?}"
                );
            } else {
                forbidden += 1;
                assert_eq!(got, Status::Error, "{wrong}");
                assert_last(&i, Status::Error, &[&wrong]);
                assert_eq!(i.messages().last().unwrap().category, "logStatusError");
            }
        }
    }
    assert!(forbidden > 60, "{forbidden} forbidden pairs checked");
}

#[test]
fn a_rejected_call_enters_the_error_state_and_reset_recovers() {
    let mut i = ready("recover");
    assert_eq!(i.enter_initialization_mode(), Status::Error);
    assert_eq!(i.do_step(0.0, 0.1, false), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["fmi2DoStep: not allowed in state Error"],
    );
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.1, false), Status::Ok);
}

#[test]
fn set_fmu_state_recovers_from_the_error_state() {
    let mut i = ready("recover-state");
    let saved = i.get_fmu_state().unwrap();
    assert_eq!(i.do_step(5.0, 0.1, false), Status::Error);
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.1, false), Status::Ok);
    assert_eq!(i.free_fmu_state(saved), Status::Ok);
}

#[test]
fn cancel_step_is_never_allowed_in_a_synchronous_fmu() {
    let mut i = ready("cancel");
    assert_eq!(i.cancel_step(), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["fmi2CancelStep: not allowed in state StepComplete"],
    );
}
