//! Event Mode in Co-Simulation (eventModeUsed, with earlyReturnAllowed):
//! the paper's protocol returns at every branch switch of the kinetics
//! with eventHandlingNeeded; the importer enters Event Mode, updates the
//! discrete states (nothing left to do) and steps on. The trajectory is
//! the 2.0 one to the solver's tolerance (its steps now end at the
//! switches, so not the same bits).

use crate::support::Fmu;
use sma_actuator_fmi3::ffi::*;
use sma_actuator_fmi3::types::*;
use sma_instance::variables::vr;

fn voltage(t: f64) -> f64 {
    if (0.0..10.0).contains(&t) || (25.0..35.0).contains(&t) {
        7.0
    } else {
        0.0
    }
}

fn branch(f: &Fmu) -> i32 {
    let mut b = 0;
    assert_eq!(
        unsafe { fmi3GetInt32(f.handle, &vr::TRANSFORMATION_BRANCH, 1, &mut b, 1) },
        fmi3OK
    );
    b
}

/// The event iteration an importer runs after eventHandlingNeeded.
fn handle_event(f: &Fmu) {
    assert_eq!(unsafe { fmi3EnterEventMode(f.handle) }, fmi3OK);
    settle(f);
}

/// In Event Mode: the discrete states updated until none needs it, then
/// back to Step Mode.
fn settle(f: &Fmu) {
    let (mut again, mut stop, mut nominals, mut values, mut defined, mut next) =
        (1, 0, 0, 0, 0, 0.0);
    unsafe {
        while again != 0 {
            let s = fmi3UpdateDiscreteStates(
                f.handle,
                &mut again,
                &mut stop,
                &mut nominals,
                &mut values,
                &mut defined,
                &mut next,
            );
            assert_eq!(s, fmi3OK);
        }
        assert_eq!((stop, values, defined), (0, 0, 0));
        assert_eq!(fmi3EnterStepMode(f.handle), fmi3OK);
    }
}

/// The times (to `h`) where the branch output of a plain run on a grid of
/// `h` changes within a step, not where the voltage is switched (the
/// branch is then re-selected as the input is set, at the communication
/// point: the importer's own event).
fn branch_changes(h: f64, stop: f64) -> Vec<f64> {
    let plain = Fmu::co_simulation("events-grid").initialized();
    let (mut changes, mut last) = (Vec::new(), branch(&plain));
    for k in 0..(stop / h).round() as usize {
        let t = k as f64 * h;
        assert_eq!(plain.set(vr::VOLTAGE, voltage(t)), fmi3OK);
        assert_eq!(plain.step(t, h).0, fmi3OK);
        let now = branch(&plain);
        let switched_on = k > 0 && voltage(t) != voltage(t - h);
        if now != last && !switched_on {
            changes.push(t + h);
        }
        last = now;
    }
    changes
}

#[test]
fn the_protocol_returns_at_every_branch_switch() {
    let events = Fmu::co_simulation_handling("events", true, true).initialized();
    settle(&events); // initialized: in Event Mode
    let plain = Fmu::co_simulation("events-plain").initialized();
    let h = 0.5;
    let mut switches = Vec::new();
    for k in 0..100 {
        let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
        assert_eq!(plain.set(vr::VOLTAGE, voltage(t0)), fmi3OK);
        assert_eq!(plain.step(t0, h).0, fmi3OK);
        assert_eq!(events.set(vr::VOLTAGE, voltage(t0)), fmi3OK);
        let mut t = t0;
        while t < t1 {
            let before = branch(&events);
            let step = events.step_full(t, t1 - t);
            assert_eq!(step.status, fmi3OK, "{:?}", events.last_message());
            t = step.last_successful_time;
            if step.early_return {
                assert!(step.event_handling_needed && t < t1);
                assert_ne!(branch(&events), before, "a switch at t = {t}");
                switches.push(t);
                handle_event(&events);
            } else {
                assert_eq!(t, t1);
            }
        }
        // The same trajectory as the plain 2.0 steps, to the solver's tolerance.
        let (a, b) = (
            plain.get(&[10, 11, 12, 13]).unwrap(),
            events.get(&[10, 11, 12, 13]).unwrap(),
        );
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x - y).abs() <= 1e-5 * x.abs().max(1e-3),
                "t = {t1}: {a:?} vs {b:?}"
            );
        }
    }
    // Every switch a 0.01 s grid sees, and no other, each within that step.
    let seen = branch_changes(0.01, 50.0);
    assert_eq!(switches.len(), seen.len(), "{switches:?} vs {seen:?}");
    for (t, grid) in switches.iter().zip(&seen) {
        assert!(
            grid - 0.01 - 1e-9 <= *t && *t <= grid + 1e-9,
            "{t} vs {grid}"
        );
    }
    println!("{} switches: {switches:?}", switches.len());
}

#[test]
fn without_early_return_a_switch_in_the_step_is_reported_at_its_end() {
    let f = Fmu::co_simulation_handling("events-late", false, true).initialized();
    settle(&f); // initialized: in Event Mode
    assert_eq!(f.set(vr::VOLTAGE, 7.0), fmi3OK);
    let step = f.step_full(0.0, 10.0);
    assert_eq!(step.status, fmi3OK);
    assert!(!step.early_return && step.event_handling_needed);
    assert_eq!(step.last_successful_time, 10.0);
    handle_event(&f);
    let quiet = f.step_full(10.0, 0.001);
    assert!(!quiet.event_handling_needed);
}
