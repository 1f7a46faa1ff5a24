//! Directional derivatives against central differences, output derivatives
//! against finite differences in time, and interpolated (ramped) inputs.

use crate::support::*;
use fmi2_importer::{Instance, Status};
use sma_actuator::fmi2::variables::vr;

const INPUTS: [u32; 3] = [vr::VOLTAGE, vr::AMBIENT_TEMPERATURE, vr::LOAD_FORCE];

/// An instance heated at 7 V with a 5 N load for `seconds`, in `branch`.
fn heated(name: &str, seconds: usize, branch: i32) -> Instance<'static> {
    let mut i = ready(name);
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[5.0]), Status::Ok);
    run(&mut i, 0.0, 0.25, 4 * seconds, 7.0);
    assert_eq!(
        i.get_integer(&[vr::TRANSFORMATION_BRANCH]).unwrap(),
        vec![branch]
    );
    i
}

/// Hot, before the transformation (branch 0: xi frozen).
fn loaded(name: &str) -> Instance<'static> {
    heated(name, 6, 0)
}

/// In the reverse transformation (branch 1).
fn transforming(name: &str) -> Instance<'static> {
    heated(name, 12, 1)
}

/// The outputs after setting input `k` to `value`, on a copy of the state.
fn outputs_with(i: &mut Instance, k: u32, value: f64) -> Vec<f64> {
    let saved = i.get_fmu_state().unwrap();
    assert_eq!(i.set_real(&[k], &[value]), Status::Ok, "{:?}", i.messages());
    let y = i.get_real(&OUTPUTS).unwrap();
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    i.free_fmu_state(saved);
    y
}

fn check_against_central_differences(mut i: Instance) {
    let u = i.get_real(&INPUTS).unwrap();
    let y = i.get_real(&OUTPUTS).unwrap();
    for (k, &known) in INPUTS.iter().enumerate() {
        let d = 1e-4 * u[k].abs().max(1.0);
        let plus = outputs_with(&mut i, known, u[k] + d);
        let minus = outputs_with(&mut i, known, u[k] - d);
        let dv = i
            .directional_derivative(&OUTPUTS, &[known], &[1.0])
            .unwrap();
        for (j, &unknown) in OUTPUTS.iter().enumerate() {
            let fd = (plus[j] - minus[j]) / (2.0 * d);
            let scale = fd.abs().max(dv[j].abs());
            let tol = 1e-6 * scale + 1e-12 * y[j].abs() / d;
            assert!(
                (dv[j] - fd).abs() <= tol,
                "d{unknown}/d{known}: {} vs {fd}",
                dv[j]
            );
        }
    }
}

#[test]
fn directional_derivatives_match_central_differences() {
    check_against_central_differences(loaded("jacobian"));
}

/// During a transformation too: a load step is taken up elastically with xi
/// continuous (the branch's memory value is re-anchored), so the partials
/// hold xi, T and R fixed, on both sides of the point.
#[test]
fn directional_derivatives_match_central_differences_while_transforming() {
    check_against_central_differences(transforming("jacobian-transforming"));
}

#[test]
fn directional_derivatives_are_linear_in_the_seed() {
    let i = loaded("seed");
    let single = |k: u32| i.directional_derivative(&OUTPUTS, &[k], &[1.0]).unwrap();
    let (dv, dl) = (single(vr::VOLTAGE), single(vr::LOAD_FORCE));
    let both = i
        .directional_derivative(&OUTPUTS, &[vr::VOLTAGE, vr::LOAD_FORCE], &[2.0, -3.0])
        .unwrap();
    for j in 0..OUTPUTS.len() {
        let expected = 2.0 * dv[j] - 3.0 * dl[j];
        assert!(
            (both[j] - expected).abs() <= 1e-12 * expected.abs().max(1e-30),
            "{j}"
        );
    }
    let none = i
        .directional_derivative(&OUTPUTS, &[vr::AMBIENT_TEMPERATURE], &[1.0])
        .unwrap();
    assert!(
        none.iter().all(|&d| d == 0.0),
        "no output feels T_inf directly"
    );
}

#[test]
fn directional_derivatives_in_initialization_mode() {
    let mut i = initializing("init-jacobian");
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    let d = i
        .directional_derivative(&[vr::CURRENT, vr::POWER], &[vr::VOLTAGE], &[1.0])
        .unwrap();
    let r = i.get_real(&[vr::RESISTANCE]).unwrap()[0];
    assert!((d[0] - 1.0 / r).abs() < 1e-12 / r && (d[1] - 14.0 / r).abs() < 1e-12 * 14.0 / r);
}

#[test]
fn output_derivatives_match_finite_differences_in_time() {
    let mut i = transforming("rates");
    let t = i.get_real(&[vr::TIME]).unwrap()[0];
    let rates = i
        .get_real_output_derivatives(&OUTPUTS, &[1; OUTPUTS.len()])
        .unwrap();
    assert!(rates[5] < 0.0, "martensite is transforming: {rates:?}");
    let saved = i.get_fmu_state().unwrap();
    let h = 1e-5;
    assert_eq!(i.do_step(t, h, false), Status::Ok);
    let plus = i.get_real(&OUTPUTS).unwrap();
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    let before = i.get_real(&OUTPUTS).unwrap();
    i.free_fmu_state(saved);
    for j in 0..OUTPUTS.len() {
        let fd = (plus[j] - before[j]) / h;
        let tol = 1e-4 * rates[j].abs().max(fd.abs()) + 1e-12 * before[j].abs() / h;
        assert!(
            (rates[j] - fd).abs() <= tol,
            "output {}: {} vs {fd}",
            OUTPUTS[j],
            rates[j]
        );
    }
}

#[test]
fn a_ramped_input_equals_the_integral_of_small_held_steps() {
    // 0 -> 7 V over 2 s through the input derivative, one step ...
    let mut ramp = ready("ramp");
    assert_eq!(
        ramp.set_real_input_derivatives(&[vr::VOLTAGE], &[1], &[3.5]),
        Status::Ok
    );
    assert_eq!(ramp.do_step(0.0, 2.0, false), Status::Ok);
    assert_eq!(
        ramp.get_real(&[vr::VOLTAGE]).unwrap(),
        vec![7.0],
        "the input ramped"
    );
    let ramped = ramp.get_real(&OUTPUTS).unwrap();
    // ... against many small steps with the voltage held at the midpoints.
    let mut held = ready("held");
    let n = 400;
    let h = 2.0 / f64::from(n);
    for k in 0..n {
        let v = 3.5 * (f64::from(k) + 0.5) * h;
        assert_eq!(held.set_real(&[vr::VOLTAGE], &[v]), Status::Ok);
        assert_eq!(held.do_step(f64::from(k) * h, h, false), Status::Ok);
    }
    let stepped = held.get_real(&OUTPUTS).unwrap();
    let temperature_rise = (ramped[2] - 298.15, stepped[2] - 298.15);
    assert!(
        (temperature_rise.0 / temperature_rise.1 - 1.0).abs() < 1e-3,
        "{temperature_rise:?}"
    );
}

#[test]
fn setting_an_input_again_clears_its_derivative() {
    let mut i = ready("clear");
    assert_eq!(
        i.set_real_input_derivatives(&[vr::VOLTAGE], &[1], &[1.0]),
        Status::Ok
    );
    assert_eq!(i.do_step(0.0, 1.0, false), Status::Ok);
    assert_eq!(i.get_real(&[vr::VOLTAGE]).unwrap(), vec![1.0]);
    assert_eq!(i.do_step(1.0, 1.0, false), Status::Ok);
    assert_eq!(
        i.get_real(&[vr::VOLTAGE]).unwrap(),
        vec![2.0],
        "the ramp goes on"
    );
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[2.0]), Status::Ok);
    assert_eq!(i.do_step(2.0, 1.0, false), Status::Ok);
    assert_eq!(
        i.get_real(&[vr::VOLTAGE]).unwrap(),
        vec![2.0],
        "held after set"
    );
}
