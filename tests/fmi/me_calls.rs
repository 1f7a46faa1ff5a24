//! Model Exchange rules of FMI 2.0 (chapter 3) this FMU relies on, one test
//! each, and the bad calls: wrong state, wrong nx or ni, NaN states, states
//! outside the model's domain. Every bad call gets fmi2Error or fmi2Discard
//! with a message, never a crash.

use crate::support::*;
use fmi2_importer::{Instance, Status};
use sma_actuator::fmi2::variables::vr;

const NX: usize = 4;
const NZ: usize = 5;

fn status_of<T>(a: Result<T, Status>) -> Status {
    a.err().unwrap_or(Status::Ok)
}

#[test]
fn the_state_machine_of_model_exchange() {
    let i = me_instance("machine");
    // Instantiated: nominals yes, derivatives and states no.
    assert_eq!(i.get_nominals(NX), Ok(vec![300.0, 1e8, 1e3, 1e3]));
    assert_eq!(status_of(i.get_derivatives(NX)), Status::Error);
    assert_last(&i, Status::Error, &["fmi2GetDerivatives", "Instantiated"]);
    let mut i = me_instance("machine");
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    // Initialization Mode: states and indicators readable, not settable.
    assert_eq!(i.get_continuous_states(NX).unwrap()[0], 298.15);
    assert!(i.get_event_indicators(NZ).is_ok());
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    // Exit initialization enters Event Mode.
    assert_eq!(
        i.set_continuous_states(&[300.0, 3e7, 0.0, 0.0]),
        Status::Error
    );
    assert_last(&i, Status::Error, &["fmi2SetContinuousStates", "EventMode"]);
}

#[test]
fn calls_of_the_wrong_state_or_interface_are_errors() {
    let mut i = me_continuous("wrong");
    assert_eq!(status_of(i.new_discrete_states()), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["fmi2NewDiscreteStates", "ContinuousTimeMode"],
    );
    let mut i = me_continuous("wrong");
    assert_eq!(i.do_step(0.0, 0.1, false), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["fmi2DoStep", "not a function of ModelExchange"],
    );
    let mut cs = ready("cs");
    assert_eq!(cs.set_time(1.0), Status::Error);
    assert_last(
        &cs,
        Status::Error,
        &["fmi2SetTime", "not a function of CoSimulation"],
    );
    let t = terminated("cs-terminated");
    // Allowed in Terminated by the mask, but not a CS function.
    assert_eq!(status_of(t.get_derivatives(NX)), Status::Error);
    assert_last(&t, Status::Error, &["fmi2GetDerivatives", "CoSimulation"]);
}

#[test]
fn wrong_nx_or_ni_is_an_error() {
    let i = me_continuous("n");
    assert_eq!(status_of(i.get_derivatives(3)), Status::Error);
    assert_last(&i, Status::Error, &["nx = 3", "4 continuous states"]);
    let i = me_continuous("n");
    assert_eq!(status_of(i.get_event_indicators(1)), Status::Error);
    assert_last(&i, Status::Error, &["ni = 1", "5 event indicators"]);
    let mut i = me_continuous("n");
    assert_eq!(i.set_continuous_states(&[300.0; 5]), Status::Error);
    assert_last(&i, Status::Error, &["nx = 5"]);
    let i = me_continuous("n");
    assert_eq!(status_of(i.get_continuous_states(0)), Status::Error);
}

#[test]
fn nan_states_are_an_error_and_states_outside_the_domain_a_discard() {
    let mut i = me_continuous("nan");
    let x = i.get_continuous_states(NX).unwrap();
    assert_eq!(
        i.set_continuous_states(&[f64::NAN, x[1], 0.0, 0.0]),
        Status::Error
    );
    assert_last(&i, Status::Error, &["must be finite"]);
    let mut i = me_continuous("domain");
    let x = i.get_continuous_states(NX).unwrap();
    assert_eq!(
        i.set_continuous_states(&[-5.0, x[1], 0.0, 0.0]),
        Status::Discard
    );
    assert_last(&i, Status::Discard, &["above 0 K"]);
    // A stress the bipennate geometry cannot carry.
    assert_eq!(
        i.set_continuous_states(&[300.0, 1e15, 0.0, 0.0]),
        Status::Discard
    );
    assert_last(
        &i,
        Status::Discard,
        &["no mechanical equilibrium", "not set"],
    );
    // Nothing was set: the instance goes on from the old state.
    assert_eq!(i.get_continuous_states(NX).unwrap(), x);
    assert!(i.get_derivatives(NX).is_ok());
    assert_eq!(i.set_time(f64::INFINITY), Status::Error);
    assert_last(&i, Status::Error, &["time must be finite"]);
}

/// A load step makes the stress jump at an event: set in Continuous-Time
/// Mode it waits (the state unchanged) for the event the integrator step
/// asks for (tests/fmi/me_load.rs runs it); set in Event Mode it acts in
/// fmi2NewDiscreteStates.
#[test]
fn a_load_step_jumps_the_stress_at_an_event() {
    let mut i = me_continuous("load");
    let x = i.get_continuous_states(NX).unwrap();
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[5.0]), Status::Ok);
    assert_eq!(i.get_continuous_states(NX).unwrap(), x);
    assert_eq!(i.completed_integrator_step(true), Ok((true, false)));
    let mut i = me_continuous("load");
    let before = i.get_continuous_states(NX).unwrap();
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[5.0]), Status::Ok);
    let info = i.new_discrete_states().unwrap();
    assert!(info.values_of_continuous_states_changed);
    let after = i.get_continuous_states(NX).unwrap();
    assert!(after[1] > before[1], "the stress jumps up with the load");
    // Voltage and ambient temperature may change in Continuous-Time Mode.
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    assert_eq!(
        i.set_real(&[vr::VOLTAGE, vr::AMBIENT_TEMPERATURE], &[3.0, 300.0]),
        Status::Ok
    );
}

/// The hysteresis of the kinetic indicators' band term while the relation
/// is false (rad): the reported z0 is min(phi, phi_dot) - 1e-9.
const HYSTERESIS: f64 = 1e-9;

/// A state where the raw reverse start indicator z0 = min(phi, phi_dot) is
/// exactly 0 while heating (phi = 0 at A_s' bit for bit, where CVode's
/// secant once landed): the reported z0 + 1e-9 is exactly 0 there. Bisects
/// T over floats to the crossing, then the stress over floats (phi falls
/// as sigma rises) at a few temperatures just above it.
fn exact_zero(i: &mut Instance, x: &[f64]) -> Option<[f64; NX]> {
    let mut z = |t: f64, sigma: f64| {
        assert_eq!(i.set_continuous_states(&[t, sigma, x[2], x[3]]), Status::Ok);
        i.get_event_indicators(NZ).unwrap()[0] + HYSTERESIS
    };
    let bisect = |f: &mut dyn FnMut(f64) -> f64, mut lo: f64, mut hi: f64| {
        // f(lo) < 0 < f(hi) or the reverse; stops at adjacent floats.
        let sign_lo = f(lo) < 0.0;
        loop {
            let mid = 0.5 * (lo + hi);
            if mid == lo || mid == hi {
                return None;
            }
            match f(mid) {
                0.0 => return Some(mid),
                v if (v < 0.0) == sign_lo => lo = mid,
                _ => hi = mid,
            }
        }
    };
    let sigma = x[1];
    let t_cross = match bisect(&mut |t| z(t, sigma), 300.0, 400.0) {
        Some(t) => return Some([t, sigma, x[2], x[3]]),
        None => {
            let mut t = 300.0;
            let mut hi = 400.0;
            while hi - t > 1e-9 {
                let mid = 0.5 * (t + hi);
                if z(mid, sigma) < 0.0 {
                    t = mid;
                } else {
                    hi = mid;
                }
            }
            hi
        }
    };
    let mut t = t_cross;
    for _ in 0..50 {
        t = f64::from_bits(t.to_bits() + 1);
        if let Some(s) = bisect(&mut |s| z(t, s), sigma, sigma + 1e3) {
            return Some([t, s, x[2], x[3]]);
        }
    }
    None
}

/// An instance heating at 7 V in Continuous-Time Mode, and the state where
/// its raw reverse start indicator is exactly 0 (T = A_s' bit for bit).
fn heating_at_austenite_start(name: &str) -> (Instance<'static>, [f64; NX]) {
    let mut i = me_continuous(name);
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    i.new_discrete_states().unwrap();
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    let x = i.get_continuous_states(NX).unwrap();
    let x0 = exact_zero(&mut i, &x).expect("a state where the raw z0 is exactly 0");
    (i, x0)
}

fn branch(i: &Instance) -> i32 {
    i.get_integer(&[vr::TRANSFORMATION_BRANCH]).unwrap()[0]
}

#[test]
fn an_exact_zero_at_the_switching_value_is_not_a_root_the_importer_can_land_on() {
    let (mut i, x0) = heating_at_austenite_start("zero");
    // At T = A_s' bit for bit the raw indicator is 0.0: still the domain
    // z <= 0 (FMI 2.0: not a crossing), and the reported one is -1e-9, so
    // an integrator's root finder cannot stop here and re-arm past it
    // with the crossing unreported.
    assert_eq!(i.set_continuous_states(&x0), Status::Ok);
    assert_eq!(i.get_event_indicators(NZ).unwrap()[0], -HYSTERESIS);
    assert_eq!(i.completed_integrator_step(true), Ok((false, false)));
    assert_eq!(i.enter_event_mode(), Status::Ok);
    i.new_discrete_states().unwrap();
    assert_eq!(branch(&i), 0, "z = 0 from below is not a crossing");
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    // Where the reported indicator is past zero the raw one is past 1e-9
    // rad: the crossing, the reverse transformation starts.
    let above = [x0[0] + 1e-6, x0[1], x0[2], x0[3]];
    assert_eq!(i.set_continuous_states(&above), Status::Ok);
    assert!(i.get_event_indicators(NZ).unwrap()[0] > 0.0);
    let xi = i.get_real(&[vr::MARTENSITE_FRACTION]).unwrap()[0];
    assert_eq!(i.enter_event_mode(), Status::Ok);
    i.new_discrete_states().unwrap();
    assert_eq!(branch(&i), 1);
    // The memory value keeps xi continuous across the switch.
    assert_eq!(i.get_real(&[vr::MARTENSITE_FRACTION]).unwrap()[0], xi);
    // The new relation is true, its reported value clear of zero by 1e-9.
    assert!(i.get_event_indicators(NZ).unwrap()[0] > HYSTERESIS);
}

#[test]
fn an_integrator_step_over_a_switching_value_asks_for_the_event() {
    // The safety net for importers that miss a root: a step that ends
    // past A_s' (the raw relation changed) asks for an event.
    let (mut i, x0) = heating_at_austenite_start("net");
    let past = [x0[0] + 0.5, x0[1], x0[2], x0[3]];
    assert_eq!(i.set_continuous_states(&past), Status::Ok);
    assert_eq!(i.completed_integrator_step(true), Ok((true, false)));
    assert_eq!(i.enter_event_mode(), Status::Ok);
    i.new_discrete_states().unwrap();
    assert_eq!(branch(&i), 1, "taken late, not lost");
}

#[test]
fn a_start_found_only_past_the_whole_band_is_completed_adiabatically() {
    // An importer that ignores the indicators and steps from below A_s' to
    // 10 K above it (past A_f' = A_s' + 4.6 K): the event is asked for, and
    // the transformation is completed at once: the latent heat absorbed
    // cools the wire (ΔH/c_p = 28.7 K for all of it) and the recovery stress
    // raises the band, until the wire is back inside it (measured: -2.82 K,
    // ξ 0.90); the reverse branch runs on. Said with fmi2Warning.
    let (mut i, x0) = heating_at_austenite_start("late");
    let beyond = [x0[0] + 10.0, x0[1], x0[2], x0[3]];
    assert_eq!(i.set_continuous_states(&beyond), Status::Ok);
    assert_eq!(i.completed_integrator_step(true), Ok((true, false)));
    assert_eq!(i.enter_event_mode(), Status::Ok);
    let (status, info) = i.new_discrete_states_status();
    assert_eq!(status, Status::Warning);
    let info = info.unwrap();
    assert!(
        info.values_of_continuous_states_changed && !info.terminate_simulation,
        "{:?} {:?}",
        info,
        i.messages().last()
    );
    assert_eq!(branch(&i), 1, "on the reverse branch, inside its band");
    let after = i.get_continuous_states(NX).unwrap();
    let xi = i.get_real(&[vr::MARTENSITE_FRACTION]).unwrap()[0];
    // The heat balance of the jump: m c_p ΔT = m ΔH Δξ (Table 1).
    let dt = after[0] - beyond[0];
    assert!(dt < -1.0 && xi > 0.0 && xi < 1.0, "ΔT {dt} K, ξ {xi}");
    assert!(
        (dt - 24000.0 / 836.8 * (xi - 1.0)).abs() < 1e-9,
        "ΔT {dt} K, ξ {xi}"
    );
    assert!(after[1] > beyond[1], "the recovery stress rises");
    // The new relations hold: no event at once again.
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    assert_eq!(i.completed_integrator_step(true), Ok((false, false)));
}

#[test]
fn relations_are_frozen_in_continuous_time_mode() {
    let mut i = me_continuous("frozen");
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    i.new_discrete_states().unwrap();
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    let x = i.get_continuous_states(NX).unwrap();
    // Far inside the reverse band, but no event yet: xi stays frozen at 1
    // and the branch at none, whatever the importer's trial states.
    assert_eq!(
        i.set_continuous_states(&[360.0, x[1], x[2], x[3]]),
        Status::Ok
    );
    assert!(i.get_event_indicators(NZ).unwrap()[0] > 0.0);
    assert_eq!(i.get_real(&[vr::MARTENSITE_FRACTION]).unwrap()[0], 1.0);
    assert_eq!(branch(&i), 0);
    // Back below A_s' before any event: no crossing is left over.
    assert_eq!(i.set_continuous_states(&x), Status::Ok);
    assert_eq!(i.enter_event_mode(), Status::Ok);
    i.new_discrete_states().unwrap();
    assert_eq!(branch(&i), 0);
}

#[test]
fn fmu_states_save_restore_and_serialize_in_model_exchange() {
    let mut i = me_continuous("state");
    let saved = i.get_fmu_state().unwrap();
    let x0 = i.get_continuous_states(NX).unwrap();
    assert_eq!(i.set_time(1.0), Status::Ok);
    assert_eq!(
        i.set_continuous_states(&[320.0, x0[1], 1.0, 0.5]),
        Status::Ok
    );
    let bytes = i.serialize_fmu_state(&saved).unwrap();
    let copy = i.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(i.set_fmu_state(&copy), Status::Ok);
    assert_eq!(i.get_continuous_states(NX).unwrap(), x0);
    assert_eq!(i.get_real(&[vr::TIME]).unwrap(), vec![0.0]);
    // Still in Continuous-Time Mode, as saved.
    assert_eq!(i.set_continuous_states(&x0), Status::Ok);
    // A Co-Simulation state does not fit a Model Exchange instance.
    let mut cs = ready("cs");
    let cs_state = cs.get_fmu_state().unwrap();
    assert_eq!(i.set_fmu_state(&cs_state), Status::Error);
    assert_last(&i, Status::Error, &["other interface"]);
    assert_eq!(cs.free_fmu_state(cs_state), Status::Ok);
}

#[test]
fn reset_keeps_the_interface() {
    let mut i = me_continuous("reset");
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.get_nominals(NX).unwrap().len(), NX);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert!(i.new_discrete_states().is_ok(), "back in Event Mode");
}

#[test]
fn directional_derivatives_of_the_derivatives_by_states_and_inputs() {
    let mut i = me_continuous("jacobian");
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    i.new_discrete_states().unwrap();
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    let x = i.get_continuous_states(NX).unwrap();
    let ders = [
        vr::DER_WIRE_TEMPERATURE,
        vr::DER_STRESS,
        vr::DER_ELECTRICAL_ENERGY,
        vr::DER_CONVECTIVE_ENERGY,
    ];
    // Column d(dx)/dT against the importer's own difference quotient.
    let column = i
        .directional_derivative(&ders, &[vr::WIRE_TEMPERATURE], &[1.0])
        .unwrap();
    let h = 1e-3;
    let mut at = |t: f64| {
        assert_eq!(i.set_continuous_states(&[t, x[1], x[2], x[3]]), Status::Ok);
        i.get_derivatives(NX).unwrap()
    };
    let (up, down) = (at(x[0] + h), at(x[0] - h));
    for j in 0..NX {
        let fd = (up[j] - down[j]) / (2.0 * h);
        assert!(
            (column[j] - fd).abs() <= 1e-5 * fd.abs().max(1e-12),
            "row {j}: {} vs {fd}",
            column[j]
        );
    }
    assert_eq!(i.set_continuous_states(&x), Status::Ok);
    // d(der(E_conv))/dT = h_T A_c > 0, d(der(E_conv))/dsigma = 0.
    assert!(column[3] > 0.0);
    let by_stress = i
        .directional_derivative(&ders, &[vr::STRESS], &[1.0])
        .unwrap();
    assert_eq!(by_stress[3], 0.0);
    // By the voltage: d(der(E_el))/dV = 2V/R, and d(power)/dV stays exact.
    let by_v = i
        .directional_derivative(
            &[vr::DER_ELECTRICAL_ENERGY, vr::POWER],
            &[vr::VOLTAGE],
            &[1.0],
        )
        .unwrap();
    let r = i.get_real(&[vr::RESISTANCE]).unwrap()[0];
    assert!((by_v[0] - 14.0 / r).abs() < 1e-6 * by_v[0]);
    assert_eq!(by_v[1], 14.0 / r);
    // A parameter is no known.
    assert!(i
        .directional_derivative(&ders, &[vr::WIRE_LENGTH], &[1.0])
        .is_err());
    assert_last(
        &i,
        Status::Error,
        &["neither an input nor a continuous state"],
    );
}
