//! Every FMI 3.0 function that takes an instance, in every state an
//! instance of either interface can be driven into: where the standard
//! (FMI 3.0.2: section 2.3, 3.2 for Model Exchange, 4.2 for Co-Simulation)
//! does not allow it, fmi3Error and a message naming the function and the
//! state; where it does, no such message. The table below is written from
//! the standard's text, not from fmi3/src/machine.rs, which it checks.

use crate::support::Fmu;
use sma_actuator_fmi3::ffi::*;
use sma_actuator_fmi3::types::*;
use std::ptr;

pub const I: &str = "Instantiated";
pub const INIT: &str = "InitializationMode";
pub const SM: &str = "StepMode";
pub const EM: &str = "EventMode";
pub const CTM: &str = "ContinuousTimeMode";
pub const T: &str = "Terminated";
/// After a call returned fmi3Error: Terminated, says the standard.
pub const E: &str = "Terminated (after an error)";

const ALL: &[&str] = &[I, INIT, SM, EM, CTM, T, E];
const EVALUABLE: &[&str] = &[INIT, EM, CTM, T, E];

#[derive(Clone, Copy, PartialEq)]
pub enum Kind {
    Both,
    Cs,
    /// Co-Simulation with eventModeUsed (and earlyReturnAllowed).
    CsEvents,
    Me,
}

pub type Caller = fn(&Fmu) -> fmi3Status;

/// (function, its interface, where the standard allows it, a valid call).
pub fn table() -> Vec<(&'static str, Kind, &'static [&'static str], Caller)> {
    use Kind::*;
    vec![
        ("SetDebugLogging", Both, ALL, |f| unsafe {
            fmi3SetDebugLogging(f.handle, fmi3True, 0, ptr::null())
        }),
        ("EnterInitializationMode", Both, &[I], |f| {
            f.enter_initialization()
        }),
        ("ExitInitializationMode", Both, &[INIT], |f| {
            f.exit_initialization()
        }),
        ("Terminate", Both, &[SM, EM, CTM], |f| unsafe {
            fmi3Terminate(f.handle)
        }),
        ("Reset", Both, ALL, |f| unsafe { fmi3Reset(f.handle) }),
        ("GetFloat64", Both, ALL, |f| {
            f.get(&[106]).err().unwrap_or(fmi3OK)
        }),
        ("GetInt32", Both, ALL, |f| unsafe {
            let mut v = 0;
            fmi3GetInt32(f.handle, &127, 1, &mut v, 1)
        }),
        ("SetFloat64", Both, &[I, INIT, SM, EM, CTM], |f| {
            f.set(1, 1.0)
        }),
        ("SetInt32", Both, &[I, INIT, SM, EM], |f| unsafe {
            fmi3SetInt32(f.handle, &127, 1, &1, 1)
        }),
        ("GetBoolean", Both, ALL, |f| unsafe {
            fmi3GetBoolean(f.handle, ptr::null(), 0, ptr::null_mut(), 0)
        }),
        ("GetFMUState", Both, ALL, |f| unsafe {
            let mut s = ptr::null_mut();
            let status = fmi3GetFMUState(f.handle, &mut s);
            fmi3FreeFMUState(f.handle, &mut s);
            status
        }),
        (
            "GetDirectionalDerivative",
            Both,
            &[INIT, SM, EM, CTM, T, E],
            |f| unsafe {
                let mut out = 0.0;
                fmi3GetDirectionalDerivative(f.handle, &10, 1, &1, 1, &1.0, 1, &mut out, 1)
            },
        ),
        (
            "GetAdjointDerivative",
            Both,
            &[INIT, SM, EM, CTM, T, E],
            |f| unsafe {
                let mut out = 0.0;
                fmi3GetAdjointDerivative(f.handle, &10, 1, &1, 1, &1.0, 1, &mut out, 1)
            },
        ),
        ("EvaluateDiscreteStates", Both, &[EM], |f| unsafe {
            fmi3EvaluateDiscreteStates(f.handle)
        }),
        ("UpdateDiscreteStates", Both, &[EM], update_discrete_states),
        ("DoStep", Cs, &[SM], |f| f.step(0.0, 0.1).0),
        ("GetOutputDerivatives", Cs, &[SM, T, E], |f| unsafe {
            let mut out = 0.0;
            fmi3GetOutputDerivatives(f.handle, &10, 1, &1, &mut out, 1)
        }),
        // Event Mode only, which a Co-Simulation instance without event mode never enters.
        ("EnterStepMode", Cs, &[EM], |f| unsafe {
            fmi3EnterStepMode(f.handle)
        }),
        ("SetTime", Me, &[EM, CTM], |f| unsafe {
            fmi3SetTime(f.handle, 0.0)
        }),
        ("SetContinuousStates", Me, &[CTM], |f| unsafe {
            // The nominals: readable in every state of Model Exchange, so
            // the one call that can be refused is the one under test.
            let mut x = [0.0; 4];
            fmi3GetNominalsOfContinuousStates(f.handle, x.as_mut_ptr(), 4);
            fmi3SetContinuousStates(f.handle, x.as_ptr(), 4)
        }),
        ("GetContinuousStateDerivatives", Me, EVALUABLE, |f| unsafe {
            let mut dx = [0.0; 4];
            fmi3GetContinuousStateDerivatives(f.handle, dx.as_mut_ptr(), 4)
        }),
        ("GetEventIndicators", Me, EVALUABLE, |f| unsafe {
            let mut z = [0.0; 5];
            fmi3GetEventIndicators(f.handle, z.as_mut_ptr(), 5)
        }),
        ("GetContinuousStates", Me, EVALUABLE, |f| unsafe {
            let mut x = [0.0; 4];
            fmi3GetContinuousStates(f.handle, x.as_mut_ptr(), 4)
        }),
        ("EnterContinuousTimeMode", Me, &[EM], |f| unsafe {
            fmi3EnterContinuousTimeMode(f.handle)
        }),
        ("CompletedIntegratorStep", Me, &[CTM], |f| unsafe {
            let (mut enter, mut terminate) = (0, 0);
            fmi3CompletedIntegratorStep(f.handle, fmi3True, &mut enter, &mut terminate)
        }),
        ("EnterEventMode", Both, &[SM, CTM], |f| unsafe {
            fmi3EnterEventMode(f.handle)
        }),
        ("GetNumberOfContinuousStates", Me, ALL, |f| unsafe {
            let mut n = 0;
            fmi3GetNumberOfContinuousStates(f.handle, &mut n)
        }),
    ]
}

fn update_discrete_states(f: &Fmu) -> fmi3Status {
    let (mut a, mut b, mut c, mut d, mut e, mut t) = (0, 0, 0, 0, 0, 0.0);
    unsafe { fmi3UpdateDiscreteStates(f.handle, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t) }
}

/// A fresh instance of `kind` in `state`, or `None` if that interface has
/// no such state.
pub fn in_state(kind: Kind, state: &str, name: &str) -> Option<Fmu> {
    let fresh = || match kind {
        Kind::Me => Fmu::model_exchange(name),
        Kind::CsEvents => Fmu::co_simulation_handling(name, true, true),
        _ => Fmu::co_simulation(name),
    };
    let f = match (state, kind) {
        (I, _) => fresh(),
        (EM, Kind::CsEvents) => fresh().initialized(),
        (SM, Kind::CsEvents) => {
            let f = fresh().initialized();
            assert_eq!(unsafe { fmi3EnterStepMode(f.handle) }, fmi3OK);
            f
        }
        (INIT, _) => {
            let f = fresh();
            assert_eq!(f.enter_initialization(), fmi3OK);
            f
        }
        (SM, Kind::Cs) | (EM, Kind::Me) => fresh().initialized(),
        (CTM, Kind::Me) => {
            let f = fresh().initialized();
            assert_eq!(unsafe { fmi3EnterContinuousTimeMode(f.handle) }, fmi3OK);
            f
        }
        (T, _) => {
            let f = fresh().initialized();
            assert_eq!(unsafe { fmi3Terminate(f.handle) }, fmi3OK);
            f
        }
        (E, _) => {
            let f = fresh();
            assert_eq!(f.get(&[9999]), Err(fmi3Error), "an unknown value reference");
            f
        }
        _ => return None,
    };
    Some(f)
}

fn check(kind: Kind, label: &str) {
    let mut checked = 0;
    for (function, of, allowed, call) in table() {
        let cs = matches!(kind, Kind::Cs | Kind::CsEvents);
        if of != Kind::Both && of != kind && !(of == Kind::Cs && cs) {
            continue;
        }
        for state in ALL {
            let name = format!("sm-{label}-{function}-{state}");
            let Some(f) = in_state(kind, state, &name) else {
                continue;
            };
            let status = call(&f);
            let refusal = format!("fmi3{function}: not allowed in state {state} ");
            let refused = crate::support::messages(&name)
                .iter()
                .any(|(s, m)| *s == fmi3Error && m.starts_with(&refusal));
            if allowed.contains(state) {
                assert!(!refused, "{function} in {state} ({label}) was refused");
            } else {
                assert_eq!(status, fmi3Error, "{function} in {state} ({label})");
                assert!(
                    refused,
                    "{function} in {state} ({label}): no message naming the state"
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 80, "{checked} calls checked");
}

#[test]
fn co_simulation_follows_the_3_0_state_machine() {
    check(Kind::Cs, "cs");
}

#[test]
fn co_simulation_with_event_mode_follows_the_3_0_state_machine() {
    check(Kind::CsEvents, "cse");
}

#[test]
fn model_exchange_follows_the_3_0_state_machine() {
    check(Kind::Me, "me");
}

#[test]
fn a_function_of_the_other_interface_is_refused() {
    let cs = Fmu::co_simulation("other-cs").initialized();
    assert_eq!(unsafe { fmi3SetTime(cs.handle, 0.0) }, fmi3Error);
    let (_, m) = cs.last_message().unwrap();
    assert!(m.contains("not a function of CoSimulation"), "{m}");
    let me = Fmu::model_exchange("other-me").initialized();
    assert_eq!(me.step(0.0, 0.1).0, fmi3Error);
    let (_, m) = me.last_message().unwrap();
    assert!(m.contains("not a function of ModelExchange"), "{m}");
}
