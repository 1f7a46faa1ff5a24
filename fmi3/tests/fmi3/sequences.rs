//! Random call sequences over the FMI 3.0 functions of the state-machine
//! table, on instances of every kind: no call ever returns fmi3Fatal (a
//! panic), a call the standard does not allow in the state the sequence
//! has reached returns fmi3Error naming that state, and the state follows
//! from each call's status (the standard's transitions; any fmi3Error:
//! Terminated). `SMA_FUZZ3_CASES` sequences of up to 40 calls (default
//! 300), `SMA_FUZZ3_SEED` the first seed; scripts/fuzz.sh runs more.

use crate::state_machine::{in_state, table, Kind, CTM, E, EM, I, INIT, SM, T};
use crate::support::{messages, Fmu};
use rand_xoshiro::rand_core::{Rng, SeedableRng};
use rand_xoshiro::SplitMix64;
use sma_actuator_fmi3::types::*;

fn env(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The state after `function` returned `status` in `state` (`events`: a
/// Co-Simulation instance with Event Mode).
fn next(state: &'static str, function: &str, status: fmi3Status, kind: Kind) -> &'static str {
    if status == fmi3Error {
        return E;
    }
    match (function, state) {
        ("EnterInitializationMode", _) => INIT,
        ("ExitInitializationMode", _) if matches!(kind, Kind::Cs) => SM,
        ("ExitInitializationMode", _) => EM,
        ("Terminate", _) => T,
        ("Reset", _) => I,
        ("EnterContinuousTimeMode", _) => CTM,
        ("EnterEventMode", _) => EM,
        ("EnterStepMode", _) => SM,
        _ => state,
    }
}

#[test]
fn random_call_sequences_follow_the_3_0_state_machine() {
    let cases = env("SMA_FUZZ3_CASES", 300);
    let seed = env("SMA_FUZZ3_SEED", 3);
    let calls = table();
    let kinds = [Kind::Cs, Kind::CsEvents, Kind::Me];
    let mut total = 0;
    for case in 0..cases {
        let mut rng = SplitMix64::seed_from_u64(seed.wrapping_add(case));
        let kind = kinds[(rng.next_u64() % 3) as usize];
        let name = format!("seq-{seed}-{case}");
        let f: Fmu = in_state(kind, I, &name).expect("every kind starts Instantiated");
        let mut state = I;
        let mut log = Vec::new();
        for _ in 0..rng.next_u64() % 40 {
            let (function, of, allowed, call) =
                calls[(rng.next_u64() % calls.len() as u64) as usize];
            let applies =
                of == Kind::Both || of == kind || (of == Kind::Cs && kind == Kind::CsEvents);
            let before = messages(&name).len();
            let status = call(&f);
            log.push(format!("{function} in {state}: {status}"));
            assert_ne!(status, fmi3Fatal, "case {case}: {log:?}");
            if applies && !allowed.contains(&state) {
                assert_eq!(status, fmi3Error, "case {case}: {log:?}");
                let refusal = format!("fmi3{function}: not allowed in state {state} ");
                let said = messages(&name)[before..]
                    .iter()
                    .any(|(_, m)| m.starts_with(&refusal));
                assert!(said, "case {case}: no message naming {state}: {log:?}");
            }
            state = if applies {
                next(state, function, status, kind)
            } else {
                E
            };
            total += 1;
        }
    }
    println!("{cases} sequences, {total} calls (seed {seed})");
}
