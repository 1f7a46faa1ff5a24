//! A load step in Model Exchange set in Continuous-Time Mode (FMI 2.0.5
//! section 3.2.3: fmi2SetReal of a continuous input is allowed there).
//! The stress takes a load step up by an elastic jump, a change of the
//! continuous state, which only an event may make: until then the model
//! (derivatives, indicators, outputs) keeps the load in force at the last
//! event, fmi2CompletedIntegratorStep asks for an event (enterEventMode),
//! and fmi2NewDiscreteStates takes the step up there, with
//! valuesOfContinuousStatesChanged = true. So the load acts one integrator
//! step late; through the test importer's RK4 master the run ends where
//! the same step set in Event Mode leads.

use crate::support::*;
use fmi2_importer::{Instance, MeEvent, Rk4, Status};
use sma_actuator::fmi2::variables::vr;

const NX: usize = 4;
const NZ: usize = 5;
const H: f64 = 1e-3;
const LOAD: f64 = 5.0;
/// The load step during heating at 7 V, and the end of the run.
const STEP: f64 = 5.0;
const STOP: f64 = 10.0;
const CFG: Rk4 = Rk4 {
    nx: NX,
    nz: NZ,
    h: H,
    event_tolerance: 1e-10,
};

/// Continuous-Time Mode at t = 0 with 7 V set in an event, run to STEP.
fn heated_to_step(name: &str) -> Instance<'static> {
    let mut i = me_continuous(name);
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    i.new_discrete_states().unwrap();
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    let run = i.integrate_rk4(0.0, STEP, CFG, |_, _| {}).unwrap();
    assert!(!run.terminated);
    i
}

/// The outputs on every 0.01 s from STEP to STOP, and the run's events.
fn sampled(i: &mut Instance) -> (Vec<Vec<f64>>, Vec<MeEvent>) {
    let mut samples = Vec::new();
    let mut k = 0;
    let run = i
        .integrate_rk4(STEP, STOP, CFG, |i, _| {
            k += 1;
            if k % 10 == 0 {
                samples.push(i.get_real(&ME_OUTPUTS).unwrap());
            }
        })
        .unwrap();
    assert!(!run.terminated);
    (samples, run.events)
}

/// The samples after no load step at all.
fn no_load_step() -> Vec<Vec<f64>> {
    sampled(&mut heated_to_step("no-load")).0
}

/// The samples after the load step set in an event at STEP.
fn load_set_in_event_mode() -> Vec<Vec<f64>> {
    let mut i = heated_to_step("event-mode");
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[LOAD]), Status::Ok);
    let info = i.new_discrete_states().unwrap();
    assert!(info.values_of_continuous_states_changed);
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    let (samples, events) = sampled(&mut i);
    assert!(events.iter().all(|e| !e.asked_by_step));
    samples
}

/// The same with the step set in Continuous-Time Mode at STEP: the event
/// the integrator step asks for takes it up.
fn load_set_in_continuous_time_mode() -> Vec<Vec<f64>> {
    let mut i = heated_to_step("ct-mode");
    let dx = i.get_derivatives(NX).unwrap();
    let y = i.get_real(&ME_OUTPUTS).unwrap();
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[LOAD]), Status::Ok);
    assert_eq!(i.get_real(&[vr::LOAD_FORCE]).unwrap(), [LOAD]);
    // Until the event: the load in force at the last event, bit for bit.
    assert_eq!(i.get_derivatives(NX).unwrap(), dx);
    assert_eq!(i.get_real(&ME_OUTPUTS).unwrap(), y);
    let (samples, events) = sampled(&mut i);
    let first = events.first().expect("the event the step asks for");
    assert!(first.asked_by_step, "{first:?}");
    assert!((first.time - (STEP + H)).abs() < 1e-9, "{first:?}");
    assert!(first.info.values_of_continuous_states_changed);
    assert_eq!(first.status, Status::Ok);
    assert_eq!(events.iter().filter(|e| e.asked_by_step).count(), 1);
    samples
}

/// The largest difference of each output over the samples, relative to
/// its largest magnitude there.
fn largest_differences(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<f64> {
    assert_eq!(a.len(), b.len());
    (0..ME_OUTPUTS.len())
        .map(|k| {
            let scale = a.iter().map(|y| y[k].abs()).fold(0.0, f64::max);
            let diff = a.iter().zip(b).map(|(x, y)| (x[k] - y[k]).abs());
            diff.fold(0.0, f64::max) / scale
        })
        .collect()
}

/// The load acts one step (H = 1 ms) late: over the 5 s after it, every
/// output stays within TOLERANCE of the run with the step set in Event
/// Mode, while the step itself moves them by far more.
#[test]
fn a_load_step_set_in_continuous_time_mode_is_taken_up_at_the_next_step_event() {
    const TOLERANCE: f64 = 1e-9;
    let event = load_set_in_event_mode();
    let late = largest_differences(&event, &load_set_in_continuous_time_mode());
    let effect = largest_differences(&event, &no_load_step());
    let names = ["force", "temperature", "stress", "stroke", "xi"];
    for ((name, d), e) in names.iter().zip(&late).zip(&effect) {
        println!("{name}: continuous-time vs event mode {d:.1e}; the load step's effect {e:.1e}");
    }
    assert!(late.iter().all(|d| *d < TOLERANCE), "{late:?}");
    assert!(effect.iter().any(|e| *e > 1e-2), "{effect:?}");
}

#[test]
fn a_load_set_back_before_the_step_ends_asks_for_no_event() {
    let mut i = heated_to_step("set-back");
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[LOAD]), Status::Ok);
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[0.0]), Status::Ok);
    assert_eq!(i.completed_integrator_step(true), Ok((false, false)));
}
