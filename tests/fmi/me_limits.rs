//! The validity limits in Model Exchange (issue 10): yield − σ,
//! T_max − T and σ are event indicators 2, 3, 4 (after the two kinetic
//! ones), so an importer locates a limit as it locates a branch switch;
//! fmi2NewDiscreteStates reports it (warn: fmi2Warning, once per crossing;
//! discard: terminateSimulation), never fmi2GetDerivatives. Driven by the
//! test importer's fixed-step RK4 master with bisection on the indicators
//! (`Instance::integrate_rk4`), against the Co-Simulation side, whose own
//! solver puts the crossing where a bisection of the step length finds it.

use crate::support::*;
use fmi2_importer::{Instance, MeEvent, MeRun, Rk4, Status};
use sma_actuator::fmi2::variables::{vr, NUMBER_OF_EVENT_INDICATORS};

const NX: usize = 4;
const NZ: usize = NUMBER_OF_EVENT_INDICATORS;
/// Bits of `limit_exceeded`.
const BEYOND_YIELD: i32 = 1;
const OVERHEATED: i32 = 2;
const SLACK: i32 = 4;
/// The importer's event location: the crossing bracketed to 1e-9 s.
const EVENT_TOLERANCE: f64 = 1e-9;
const RK4: Rk4 = Rk4 {
    nx: NX,
    nz: NZ,
    h: 1e-3,
    event_tolerance: EVENT_TOLERANCE,
};
/// Where the two sides may put a crossing apart (s): the Co-Simulation
/// solver's relative tolerance 1e-8 on 345 MPa is 3.45 Pa, which a stress
/// rising at a few MPa/s passes in ~1e-6 s; the RK4 master at h = 1e-3 s
/// and both bisections (1e-9 s) are finer. Measured: 3.4e-8 s (printed).
const AGREEMENT: f64 = 1e-6;

/// `limit_action` values.
const WARN: i32 = 1;
const DISCARD: i32 = 2;

/// An ME instance in Event Mode after initialization with `limit_action`,
/// `params` (vr, value) and `load_force`; 7 V set in the initial event.
fn me_event_mode(name: &str, action: i32, params: &[(u32, f64)], load: f64) -> Instance<'static> {
    let mut i = me_instance(name);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.set_integer(&[vr::LIMIT_ACTION], &[action]), Status::Ok);
    for &(r, v) in params {
        assert_eq!(i.set_real(&[r], &[v]), Status::Ok);
    }
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[load]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    i
}

/// [`me_event_mode`] through the initial event (nothing to report) into
/// Continuous-Time Mode.
fn me_at_7v(name: &str, action: i32, params: &[(u32, f64)]) -> Instance<'static> {
    let mut i = me_event_mode(name, action, params, 0.0);
    let (status, info) = i.new_discrete_states_status();
    assert_eq!(status, Status::Ok);
    assert!(!info.unwrap().terminate_simulation);
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    i
}

fn exceeded(i: &Instance) -> i32 {
    i.get_integer(&[vr::LIMIT_EXCEEDED]).unwrap()[0]
}

fn warnings(i: &Instance) -> Vec<String> {
    let w = i.messages().into_iter().filter(|m| m.status != Status::Ok);
    w.map(|m| m.text()).collect()
}

/// Runs the RK4 master from 0 to `stop`, recording limit_exceeded on the
/// grid; any call that is neither OK nor Warning fails the test.
fn integrate(i: &mut Instance, stop: f64) -> (MeRun, Vec<(f64, i32)>) {
    let mut seen = Vec::new();
    let run = i
        .integrate_rk4(0.0, stop, RK4, |i, t| seen.push((t, exceeded(i))))
        .unwrap_or_else(|f| panic!("{f:?}: {:?}", i.last_message()));
    (run, seen)
}

/// The events that reported a limit (fmi2Warning).
fn reports(run: &MeRun) -> Vec<MeEvent> {
    let r = run.events.iter().filter(|e| e.status == Status::Warning);
    r.copied().collect()
}

/// Where the Co-Simulation side crosses the limit `bit` at a steady 7 V:
/// 0.1 s steps until `limit_exceeded` has it, then the last step's length
/// bisected to 1e-9 s, each trial one fmi2DoStep from the saved state (the
/// FMU's solver lands exactly on its end, tolerance 1e-8).
fn cs_crossing(name: &str, params: &[(u32, f64)], bit: i32) -> f64 {
    let mut i = initializing(name);
    for &(r, v) in params {
        assert_eq!(i.set_real(&[r], &[v]), Status::Ok);
    }
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    let crossed = |i: &mut Instance, t: f64, h: f64| {
        assert!(matches!(
            i.do_step(t, h, false),
            Status::Ok | Status::Warning
        ));
        exceeded(i) & bit != 0
    };
    for k in 0..600 {
        let t = k as f64 * 0.1;
        let saved = i.get_fmu_state().unwrap();
        if crossed(&mut i, t, 0.1) {
            let (mut lo, mut hi) = (0.0, 0.1);
            while hi - lo > 1e-9 {
                let mid = 0.5 * (lo + hi);
                assert_eq!(i.set_fmu_state(&saved), Status::Ok);
                if crossed(&mut i, t, mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return t + hi;
        }
        assert_eq!(i.free_fmu_state(saved), Status::Ok);
    }
    panic!("the Co-Simulation run never crossed limit {bit} in 60 s");
}

#[test]
fn warn_at_yield_is_one_warning_from_new_discrete_states_and_the_run_goes_on() {
    let mut i = me_at_7v("warn", WARN, &[]);
    let (run, seen) = integrate(&mut i, 40.0);
    assert!(!run.terminated);
    assert!((run.time - 40.0).abs() < 1e-9, "the run completes");
    let reported = reports(&run);
    assert_eq!(reported.len(), 1, "one warning per crossing: {reported:?}");
    let event = reported[0];
    assert!(!event.asked_by_step, "located on the yield indicator");
    let cs = cs_crossing("warn-cs", &[], BEYOND_YIELD);
    println!(
        "yield at 7 V: ME {:.9} s, CS {cs:.9} s, |ME - CS| = {:.2e} s",
        event.time,
        (event.time - cs).abs()
    );
    assert!((event.time - cs).abs() < AGREEMENT);
    assert!((24.0..25.0).contains(&cs), "README: 24.5 s, got {cs}");
    // The only warning is NewDiscreteStates' at the crossing.
    let w = warnings(&i);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("fmi2NewDiscreteStates"), "{}", w[0]);
    assert!(w[0].contains("beyond yield_stress") && w[0].contains("limit_action = warn"));
    // limit_exceeded shows it from the crossing on, and the run goes on.
    for &(t, bits) in &seen {
        assert_eq!(bits & BEYOND_YIELD != 0, t >= event.time, "t = {t}");
    }
    let stress = i.get_real(&[vr::STRESS]).unwrap()[0];
    assert!(stress > 400e6, "settles near 418 MPa, got {stress}");
    assert_eq!(i.terminate(), Status::Ok);
}

#[test]
fn discard_at_yield_terminates_the_simulation_at_the_crossing() {
    let mut i = me_at_7v("discard", DISCARD, &[]);
    let (run, _) = integrate(&mut i, 40.0);
    assert!(run.terminated);
    let last = *run.events.last().unwrap();
    assert!(last.info.terminate_simulation);
    assert_eq!(last.status, Status::Warning, "the reason is logged");
    let cs = cs_crossing("discard-cs", &[], BEYOND_YIELD);
    println!(
        "discard at 7 V: ME ends at {:.9} s, CS crosses at {cs:.9} s",
        run.time
    );
    assert!((run.time - cs).abs() < AGREEMENT);
    assert_eq!(last.time, run.time);
    assert_last(
        &i,
        Status::Warning,
        &[
            "fmi2NewDiscreteStates",
            &format!("at t = {} s", run.time),
            "beyond yield_stress",
            "terminateSimulation = true",
        ],
    );
    assert_eq!(exceeded(&i), BEYOND_YIELD);
    // The state stays at the crossing, the standard's way out is open.
    let stress = i.get_real(&[vr::STRESS]).unwrap()[0];
    assert!((stress - 345e6).abs() < 1e3, "{stress}");
    assert_eq!(i.terminate(), Status::Ok);
    assert_eq!(i.get_real(&[vr::STRESS]).unwrap()[0], stress);
    assert!(i.get_fmu_state().is_ok());
}

#[test]
fn overheating_is_located_like_yield() {
    // 380 K (106.85 degC), reached at 7 V before yield.
    let limit = [(vr::MAX_WIRE_TEMPERATURE, 380.0)];
    let mut i = me_at_7v("overheat", WARN, &limit);
    let (run, _) = integrate(&mut i, 30.0);
    let reported = reports(&run);
    assert_eq!(reported.len(), 2, "overheating, then yield: {reported:?}");
    let cs = cs_crossing("overheat-cs", &limit, OVERHEATED);
    let me = reported[0].time;
    println!(
        "380 K at 7 V: ME {me:.9} s, CS {cs:.9} s, |ME - CS| = {:.2e} s",
        (me - cs).abs()
    );
    assert!((me - cs).abs() < AGREEMENT);
    let w = warnings(&i);
    assert!(w[0].contains("above max_wire_temperature"), "{}", w[0]);
    assert!(w[1].contains("beyond yield_stress"), "{}", w[1]);
    assert_eq!(exceeded(&i), BEYOND_YIELD | OVERHEATED);
}

#[test]
fn a_slack_wire_is_reported_at_the_event_of_the_load_step() {
    for (action, name) in [(WARN, "slack-warn"), (DISCARD, "slack-discard")] {
        let mut i = me_at_7v(name, action, &[]);
        let run = i.integrate_rk4(0.0, 1.0, RK4, |_, _| {}).unwrap();
        assert!(run.events.is_empty());
        assert_eq!(i.enter_event_mode(), Status::Ok);
        assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[-300.0]), Status::Warning);
        assert_last(
            &i,
            Status::Warning,
            &["below zero", "fmi2NewDiscreteStates"],
        );
        let (status, info) = i.new_discrete_states_status();
        let info = info.unwrap();
        assert_eq!(status, Status::Warning);
        assert_last(&i, Status::Warning, &["at t = 1 s", "is below zero"]);
        assert_eq!(exceeded(&i), SLACK);
        assert!(info.values_of_continuous_states_changed);
        assert_eq!(info.terminate_simulation, action == DISCARD);
        if action == DISCARD {
            assert_eq!(i.terminate(), Status::Ok);
            continue;
        }
        // warn: the run goes on, quiet while the wire stays slack.
        assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
        let before = warnings(&i).len();
        let run = i.integrate_rk4(1.0, 3.0, RK4, |_, _| {}).unwrap();
        assert!(reports(&run).is_empty(), "{:?}", run.events);
        assert_eq!(warnings(&i).len(), before);
        assert_eq!(exceeded(&i) & SLACK, SLACK);
    }
}

#[test]
fn a_slack_wire_from_the_start_is_reported_at_the_initial_event() {
    let mut i = me_event_mode("slack-start", DISCARD, &[], -300.0);
    let (status, info) = i.new_discrete_states_status();
    assert_eq!(status, Status::Warning);
    assert!(info.unwrap().terminate_simulation);
    assert_last(&i, Status::Warning, &["at t = 0 s", "below zero"]);
    assert_eq!(i.terminate(), Status::Ok);
}

#[test]
fn get_derivatives_and_indicators_never_report_a_limit() {
    for action in [WARN, DISCARD] {
        let mut i = me_at_7v("quiet", action, &[]);
        let x = i.get_continuous_states(NX).unwrap();
        // Trial states beyond yield and 200 degC, then a pushing wire.
        for state in [[480.0, 4e8, x[2], x[3]], [300.0, -5e7, x[2], x[3]]] {
            assert_eq!(i.set_continuous_states(&state), Status::Ok);
            assert!(i.get_derivatives(NX).is_ok());
            let z = i.get_event_indicators(NZ).unwrap();
            assert!(z[2] < 0.0 || z[4] < 0.0, "{z:?}");
            // The margins, with the hysteresis of relations frozen true
            // (within the limits at the last event): + 0.1 Pa, 1e-9 K.
            assert_eq!(z[2], 345e6 - state[1] + 0.1);
            assert_eq!(z[3], 473.15 - state[0] + 1e-9);
            assert_eq!(z[4], state[1] + 0.1);
        }
        assert!(warnings(&i).is_empty(), "{:?}", warnings(&i));
        assert_eq!(exceeded(&i), 0, "nothing accepted yet");
    }
}

#[test]
fn a_limit_stepped_over_without_an_event_is_asked_for_by_completed_integrator_step() {
    for action in [WARN, DISCARD] {
        let mut i = me_at_7v("missed", action, &[]);
        let x = i.get_continuous_states(NX).unwrap();
        assert_eq!(
            i.set_continuous_states(&[x[0], 3.5e8, x[2], x[3]]),
            Status::Ok
        );
        // No report here: an event is asked for, the event reports.
        assert_eq!(i.completed_integrator_step(true), Ok((true, false)));
        assert!(warnings(&i).is_empty());
        assert_eq!(exceeded(&i), BEYOND_YIELD);
        assert_eq!(i.enter_event_mode(), Status::Ok);
        let (status, info) = i.new_discrete_states_status();
        assert_eq!(status, Status::Warning);
        assert_eq!(info.unwrap().terminate_simulation, action == DISCARD);
        if action == DISCARD {
            // An importer that goes on anyway is told again.
            assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
            assert_eq!(i.completed_integrator_step(true), Ok((false, true)));
            assert_eq!(i.enter_event_mode(), Status::Ok);
            let again = i.new_discrete_states().unwrap();
            assert!(again.terminate_simulation);
            assert_eq!(i.terminate(), Status::Ok);
            continue;
        }
        // Reported once: the next accepted steps beyond yield ask nothing.
        assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
        assert_eq!(i.completed_integrator_step(true), Ok((false, false)));
        // Back within, then beyond again: a new crossing, asked for again.
        assert_eq!(i.set_continuous_states(&x), Status::Ok);
        assert_eq!(i.completed_integrator_step(true), Ok((false, false)));
        assert_eq!(exceeded(&i), 0);
        assert_eq!(
            i.set_continuous_states(&[x[0], 3.5e8, x[2], x[3]]),
            Status::Ok
        );
        assert_eq!(i.completed_integrator_step(true), Ok((true, false)));
    }
}

#[test]
fn a_kinetic_and_a_limit_crossing_at_one_event_are_both_handled() {
    let branch = |i: &Instance| i.get_integer(&[vr::TRANSFORMATION_BRANCH]).unwrap()[0];
    // A limit alone: reported, the branch stays.
    let mut i = me_at_7v("limit-only", WARN, &[]);
    let x = i.get_continuous_states(NX).unwrap();
    let beyond = [x[0], 3.5e8, x[2], x[3]];
    assert_eq!(i.set_continuous_states(&beyond), Status::Ok);
    let z = i.get_event_indicators(NZ).unwrap();
    assert!(z[0] < 0.0 && z[1] < 0.0 && z[2] < 0.0, "{z:?}");
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.new_discrete_states_status().0, Status::Warning);
    assert_eq!(branch(&i), 0);
    // The reverse start (z0 > 0) and yield at once: both. (With a lower
    // yield_stress: at 7 V no state heats up beyond 345 MPa.)
    let mut i = me_at_7v("both", WARN, &[(vr::YIELD_STRESS, 1e8)]);
    let hot = [370.0, 1.2e8, x[2], x[3]];
    assert_eq!(i.set_continuous_states(&hot), Status::Ok);
    let z = i.get_event_indicators(NZ).unwrap();
    assert!(z[0] > 0.0 && z[2] < 0.0, "{z:?}");
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.new_discrete_states_status().0, Status::Warning);
    assert_eq!(branch(&i), 1, "the reverse transformation starts");
}

#[test]
fn fmu_states_restore_the_limit_relations_bit_identically() {
    let mut i = me_at_7v("state", WARN, &[]);
    i.integrate_rk4(0.0, 20.0, RK4, |_, _| {}).unwrap();
    let saved = i.get_fmu_state().unwrap();
    let bytes = i.serialize_fmu_state(&saved).unwrap();
    let rest = |i: &mut Instance| {
        let mut rows = Vec::new();
        let run = i
            .integrate_rk4(20.0, 30.0, RK4, |i, _| {
                let y = i.get_real(&OUTPUTS).unwrap();
                rows.push((
                    y.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    exceeded(i),
                ));
            })
            .unwrap();
        (rows, run)
    };
    let first = rest(&mut i);
    assert_eq!(reports(&first.1).len(), 1, "yield crossed after 20 s");
    let copy = i.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(i.set_fmu_state(&copy), Status::Ok);
    assert_eq!(exceeded(&i), 0);
    let again = rest(&mut i);
    assert!(
        first == again,
        "the same run, bit for bit, the same one warning"
    );
}
