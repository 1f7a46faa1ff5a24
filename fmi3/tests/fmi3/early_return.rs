//! Early return at a state limit (mightReturnEarlyFromDoStep = "true"): a
//! step that would take the wire past max_wire_temperature ends at the
//! crossing, to EARLY_RETURN_TOLERANCE; the importer can go on or stop.
//! Without earlyReturnAllowed, the 2.0 behaviour.

use crate::support::{Fmu, Step};
use sma_actuator_fmi3::types::*;
use sma_instance::variables::vr;
use sma_instance::EARLY_RETURN_TOLERANCE;

/// The limit the runs cross (K): the 7 V pulse passes it within 5 s.
const LIMIT: f64 = 330.0;

/// A CS instance with max_wire_temperature = LIMIT and `limit_action`
/// (1 warn, 2 discard), heating at 7 V.
fn heating(name: &str, early_return: bool, limit_action: i32) -> Fmu {
    let f = Fmu::co_simulation_with(name, early_return);
    assert_eq!(f.set(vr::MAX_WIRE_TEMPERATURE, LIMIT), fmi3OK);
    assert_eq!(f.set_int(vr::LIMIT_ACTION, limit_action), fmi3OK);
    let f = f.initialized();
    assert_eq!(f.set(vr::VOLTAGE, 7.0), fmi3OK);
    f
}

fn temperature(f: &Fmu) -> f64 {
    f.get(&[vr::WIRE_TEMPERATURE]).unwrap()[0]
}

/// The wire temperature after one plain step from 0 to `t`.
fn plain_step_to(t: f64) -> f64 {
    let f = heating("early-plain", false, 1);
    let status = f.step(0.0, t).0;
    assert!(status == fmi3OK || status == fmi3Warning, "{status}");
    temperature(&f)
}

#[test]
fn a_step_returns_at_the_crossing_and_the_run_can_go_on() {
    let f = heating("early-warn", true, 1);
    let step = f.step_full(0.0, 5.0);
    let t = step.last_successful_time;
    assert_eq!(step.status, fmi3Warning, "{:?}", f.last_message());
    assert!(step.early_return && !step.terminate_simulation && !step.event_handling_needed);
    assert!(t > 0.0 && t < 5.0, "{t}");
    assert!(f.last_message().unwrap().1.contains("wire temperature"));
    // Just past the crossing: the limit reached, by no more than the wire
    // heats in twice the tolerance.
    let rate = 10.0 * LIMIT; // K/s, far above the 7 V heating rate
    let over = temperature(&f) - LIMIT;
    println!("returned at t = {t} s, {over:e} K past the limit");
    assert!(
        over >= 0.0 && over < rate * 2.0 * EARLY_RETURN_TOLERANCE * t.max(1.0),
        "{over}"
    );
    // The crossing by plain steps from 0: within before, beyond after, to
    // what the solver's own tolerance lets one-step runs tell apart.
    let slack = 1e-6;
    assert!(plain_step_to(t - slack) < LIMIT);
    assert!(plain_step_to(t + slack) > LIMIT);
    // Going on: the rest of the step, no new warning (warned once).
    let rest = f.step_full(t, 5.0 - t);
    assert_eq!((rest.status, rest.early_return), (fmi3OK, false));
    assert_eq!(rest.last_successful_time, 5.0);
}

#[test]
fn with_discard_it_stops_just_before_the_limit_and_asks_to_terminate() {
    let f = heating("early-discard", true, 2);
    let step = f.step_full(0.0, 5.0);
    let t = step.last_successful_time;
    assert_eq!(step.status, fmi3OK, "{:?}", f.last_message());
    assert!(step.early_return && step.terminate_simulation, "{step:?}");
    let under = LIMIT - temperature(&f);
    assert!(
        under > 0.0 && under < 10.0 * LIMIT * 2.0 * EARLY_RETURN_TOLERANCE * t.max(1.0),
        "{under}"
    );
    // It cannot go on: the next step returns at once, asking again.
    let next = f.step_full(t, 0.5);
    assert_eq!(next.status, fmi3OK);
    assert!(next.early_return && next.terminate_simulation, "{next:?}");
    assert!(next.last_successful_time - t <= EARLY_RETURN_TOLERANCE * t.max(1.0));
    assert!(temperature(&f) < LIMIT);
    // Without early return the same step is the 2.0 Discard.
    let plain = heating("early-discard-plain", false, 2);
    let refused = plain.step_full(0.0, 5.0);
    assert_eq!(
        (refused.status, refused.last_successful_time),
        (fmi3Discard, 0.0)
    );
    assert_eq!(
        unsafe { sma_actuator_fmi3::ffi::fmi3Terminate(f.handle) },
        fmi3OK
    );
}

#[test]
fn without_early_return_allowed_the_step_goes_to_its_end() {
    let f = heating("early-off", false, 1);
    let step: Step = f.step_full(0.0, 5.0);
    assert_eq!(step.status, fmi3Warning);
    assert!(!step.early_return);
    assert_eq!(step.last_successful_time, 5.0);
    assert!(temperature(&f) > LIMIT);
}

#[test]
fn a_step_crossing_no_limit_is_the_plain_step_bit_for_bit() {
    let (a, b) = (
        heating("early-none-a", true, 1),
        heating("early-none-b", false, 1),
    );
    for f in [&a, &b] {
        assert_eq!(f.set(vr::VOLTAGE, 2.0), fmi3OK);
        assert_eq!(f.step(0.0, 3.0), (fmi3OK, false, 3.0));
    }
    assert_eq!(a.get(&[10, 11, 12, 13]), b.get(&[10, 11, 12, 13]));
}
