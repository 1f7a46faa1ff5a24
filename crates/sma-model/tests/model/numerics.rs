//! The integration as a reviewer checks it: convergence, energy, invariants,
//! exact landing, located events, reproducibility, and the load input.

use crate::common::run_paper;
use sma_model::{Actuator, Branch, Inputs, Parameters};

fn figures(c: &sma_model::protocol::CycleFigures) -> [f64; 6] {
    [
        c.peak_force,
        c.peak_temperature,
        c.peak_stress,
        c.peak_stroke,
        c.min_martensite_fraction,
        c.start_temperature,
    ]
}

#[test]
fn tightening_the_tolerance_100x_changes_no_figure_by_1e_5() {
    for params in [
        Parameters::table1(),
        Parameters::preset("paper-measured-resistance").unwrap(),
    ] {
        let (_, loose, _) = run_paper(params, 1e-8);
        let (_, tight, _) = run_paper(params, 1e-10);
        for (l, t) in loose.iter().zip(&tight) {
            for (a, b) in figures(l).iter().zip(figures(t)) {
                assert!(crate::common::rel(*a, b) < 1e-5, "{a} vs {b}");
            }
        }
    }
}

#[test]
fn energy_is_conserved_to_1e_6() {
    for params in [
        Parameters::table1(),
        Parameters::preset("paper-measured-resistance").unwrap(),
    ] {
        let (_, _, a) = run_paper(params, 1e-8);
        let e = a.energy();
        let out = e.convective + e.sensible + e.latent;
        assert!(e.electrical > 100.0);
        assert!(crate::common::rel(out, e.electrical) < 1e-6, "{e:?}");
    }
}

#[test]
fn latent_heat_is_taken_in_heating_and_given_back_in_cooling() {
    let p = Parameters::table1();
    let mut a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    let on = Inputs {
        voltage: 7.0,
        ambient_temperature: p.ambient_temperature,
        load_force: 0.0,
        air_velocity: 0.0,
    };
    a.set_inputs(on).unwrap();
    a.advance_to(10.0).unwrap();
    assert!(
        a.energy().latent > 0.0,
        "reverse transformation absorbs heat"
    );
    a.set_inputs(Inputs { voltage: 0.0, ..on }).unwrap();
    a.advance_to(25.0).unwrap();
    assert!(
        a.energy().latent.abs() < 1e-9,
        "back to ξ = 1, nothing stored"
    );
}

#[test]
fn the_fraction_stays_in_0_1_moves_continuously_and_only_when_transforming() {
    let (samples, _, _) = run_paper(Parameters::table1(), 1e-8);
    for w in samples.windows(2) {
        let (a, b) = (&w[0].outputs, &w[1].outputs);
        assert!((0.0..=1.0).contains(&b.martensite_fraction));
        // 10 ms apart: ξ cannot jump (its rate is bounded by the kinetics).
        assert!((a.martensite_fraction - b.martensite_fraction).abs() < 0.01);
    }
    // ξ moves only while T is inside a stress-modified band.
    for w in samples.windows(2) {
        let (a, b) = (&w[0].outputs, &w[1].outputs);
        if a.martensite_fraction != b.martensite_fraction {
            let in_reverse = b.wire_temperature >= b.austenite_start_effective - 1e-6;
            let in_forward = b.wire_temperature <= b.martensite_start_effective + 1e-6;
            assert!(
                in_reverse || in_forward,
                "ξ moved at T = {}",
                b.wire_temperature
            );
        }
    }
}

#[test]
fn every_requested_time_is_landed_on_exactly() {
    let p = Parameters::table1();
    let mut a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    a.set_inputs(Inputs {
        voltage: 7.0,
        ambient_temperature: p.ambient_temperature,
        load_force: 0.0,
        air_velocity: 0.0,
    })
    .unwrap();
    let mut t = 0.0;
    for h in [1e-3, 0.1 + 0.2, 1.0 / 3.0, 7.77, 1e-6] {
        t += h;
        a.advance_to(t).unwrap();
        assert_eq!(a.time().to_bits(), t.to_bits());
    }
}

#[test]
fn the_start_of_the_reverse_transformation_is_located_to_1e_9_s() {
    let p = Parameters::table1();
    let mut a = Actuator::new(p, crate::common::config(1e-10)).unwrap();
    a.set_inputs(Inputs {
        voltage: 7.0,
        ambient_temperature: p.ambient_temperature,
        load_force: 0.0,
        air_velocity: 0.0,
    })
    .unwrap();
    // One long call: the event must be found inside it, not at its end.
    a.advance_to(10.0).unwrap();
    let switch = a.last_switch().expect("transformation started");
    assert_eq!(switch.branch, Branch::Reverse);
    assert!(switch.time > 5.0 && switch.time < 10.0);
    // At the located instant T must equal A_s'(σ) within what 1e-9 s of
    // heating moves the gap (T rises at a few K/s, A_s' barely moves).
    let o = switch.outputs;
    let gap = o.wire_temperature - o.austenite_start_effective;
    assert!((0.0..10.0 * 1e-9).contains(&gap), "T − A_s' = {gap} K");
}

#[test]
fn a_rerun_is_bit_identical_and_a_clone_continues_identically() {
    let (s1, _, a1) = run_paper(Parameters::table1(), 1e-8);
    let (s2, _, _) = run_paper(Parameters::table1(), 1e-8);
    assert_eq!(s1, s2);
    // A serialized copy continues exactly as the original.
    let mut original = a1.clone();
    let json = serde_json::to_string(&a1.checkpoint()).unwrap();
    let mut restored = Actuator::restore(&serde_json::from_str(&json).unwrap()).unwrap();
    assert_eq!(restored, original);
    for a in [&mut original, &mut restored] {
        a.set_inputs(Inputs {
            voltage: 7.0,
            ambient_temperature: 300.0,
            load_force: 5.0,
            air_velocity: 0.0,
        })
        .unwrap();
        a.advance_to(60.0).unwrap();
    }
    assert_eq!(restored.outputs(), original.outputs());
}

#[test]
fn zero_load_is_the_papers_model_and_a_load_reduces_force_and_stroke() {
    let p = Parameters::table1();
    let ambient = p.ambient_temperature;
    let run = |load: f64| {
        let mut a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
        let mut peak = (f64::MIN, f64::MIN);
        for k in 0..1000 {
            a.set_inputs(Inputs {
                voltage: 7.0,
                ambient_temperature: ambient,
                load_force: load,
                air_velocity: 0.0,
            })
            .unwrap();
            a.advance_to(f64::from(k + 1) * 0.01).unwrap();
            let o = a.outputs();
            peak = (peak.0.max(o.stroke), peak.1.max(o.stress));
        }
        peak
    };
    let free = run(0.0);
    let loaded = run(20.0);
    assert!(loaded.0 < free.0, "a load opposing the stroke shortens it");
    // The load is carried by the wires: more stress.
    assert!(loaded.1 > free.1);
}

#[test]
fn a_load_step_is_taken_up_elastically_and_continuously_in_time() {
    let p = Parameters::table1();
    let mut a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    let before = a.outputs();
    a.set_inputs(Inputs {
        voltage: 0.0,
        ambient_temperature: p.ambient_temperature,
        load_force: 10.0,
        air_velocity: 0.0,
    })
    .unwrap();
    let after = a.outputs();
    // The arm gives way (negative stroke), the wires take some of the load.
    assert!(after.stroke < 0.0);
    assert!(after.stress > before.stress);
    assert_eq!(after.wire_temperature, before.wire_temperature);
    assert_eq!(after.martensite_fraction, before.martensite_fraction);
    // Direct feedthrough matches a finite difference of the same jump.
    let s = a.input_sensitivities();
    let mut b = a.clone();
    b.set_inputs(Inputs {
        load_force: 10.0 + 1e-3,
        ..a.inputs()
    })
    .unwrap();
    let fd = (b.outputs().stroke - after.stroke) / 1e-3;
    assert!(
        crate::common::rel(s.stroke_by_load, fd) < 1e-5,
        "{} vs {fd}",
        s.stroke_by_load
    );
}

#[test]
fn bad_inputs_are_errors_not_nan() {
    let p = Parameters::table1();
    let mut a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    let ok = a.inputs();
    for bad in [
        Inputs {
            voltage: f64::NAN,
            ..ok
        },
        Inputs {
            load_force: f64::INFINITY,
            ..ok
        },
        Inputs {
            ambient_temperature: -1.0,
            ..ok
        },
    ] {
        assert!(a.set_inputs(bad).is_err());
    }
    assert!(a.advance_to(0.0).is_err(), "time must move forward");
    assert!(a.advance_to(f64::NAN).is_err());
    assert_eq!(a.inputs(), ok);
}

#[test]
fn a_transformation_that_starts_exactly_on_a_located_event_is_not_lost() {
    // A short, hot wire crosses the 4.6 K reverse band in 0.2 s; the solver
    // lands exactly on T = A_s', where the switching function is 0. Found in
    // the sensitivity sweep (sample 1525): one ulp of l0 must not decide
    // whether cycle 2 transforms.
    let mut base = Parameters::table1();
    base.pennation_angle = 0.4100157391221584;
    base.spring_stiffness = 707.46053781601;
    base.branches = 7;
    base.convection_coefficient = 80.11746028484787;
    let protocol = sma_model::protocol::Protocol {
        voltage: 4.47899182484615,
        output_step: 0.1,
        ..Default::default()
    };
    let mut forces = Vec::new();
    let l0_sweep: f64 = 0.05603599157752414;
    for l0 in [l0_sweep.next_down(), l0_sweep, l0_sweep.next_up()] {
        let p = Parameters {
            wire_length: l0,
            ..base
        };
        let (_, cycles, _) = crate::common::run_protocol(p, 1e-6, protocol);
        assert!(
            cycles[1].min_martensite_fraction < 0.5,
            "cycle 2 must transform"
        );
        forces.push(cycles[1].peak_force);
    }
    for f in &forces {
        assert!(crate::common::rel(*f, forces[1]) < 1e-4, "{forces:?}");
    }
}

#[test]
fn a_sliver_interval_then_a_long_one_integrates_normally() {
    // A master adding step sizes in floating point leaves a one-ulp interval.
    let p = Parameters::table1();
    let on = Inputs {
        voltage: 7.0,
        ambient_temperature: p.ambient_temperature,
        load_force: 0.0,
        air_velocity: 0.0,
    };
    let mut a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    let mut b = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    a.set_inputs(on).unwrap();
    b.set_inputs(on).unwrap();
    a.advance_to(4.999).unwrap();
    a.advance_to(5.0f64.next_down()).unwrap();
    a.advance_to(5.0).unwrap();
    a.advance_to(5.25).unwrap();
    b.advance_to(5.25).unwrap();
    let (oa, ob) = (a.outputs(), b.outputs());
    assert!(crate::common::rel(oa.wire_temperature, ob.wire_temperature) < 1e-8);
    assert!(crate::common::rel(oa.stress, ob.stress) < 1e-7);
}

#[test]
fn one_long_step_does_not_jump_over_the_transformation_band() {
    // At 10 V the wire crosses the 4.6 K band in well under a second; one
    // advance_to of 5 s must transform like 100 steps of 50 ms.
    let p = Parameters::table1();
    let hot = Inputs {
        voltage: 10.0,
        ambient_temperature: p.ambient_temperature,
        load_force: 0.0,
        air_velocity: 0.0,
    };
    let mut one = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    one.set_inputs(hot).unwrap();
    one.advance_to(5.0).unwrap();
    let mut many = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    many.set_inputs(hot).unwrap();
    for k in 1..=100 {
        many.advance_to(0.05 * f64::from(k)).unwrap();
    }
    let (a, b) = (one.outputs(), many.outputs());
    assert!(a.martensite_fraction < 0.9, "ξ = {}", a.martensite_fraction);
    assert!(crate::common::rel(a.martensite_fraction, b.martensite_fraction) < 1e-6);
    assert!(crate::common::rel(a.wire_temperature, b.wire_temperature) < 1e-7);
}

#[test]
fn a_load_step_that_takes_the_wire_stress_through_zero_still_balances() {
    // A negative load pulls the arm in the stroke direction: the arm moves
    // in (positive stroke) and the wires unload, through ~0 Pa at −100 N.
    let p = Parameters::table1();
    for load in [-60.0, -100.0, -99.0, -101.0] {
        let mut a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
        a.set_inputs(Inputs {
            voltage: 0.0,
            ambient_temperature: p.ambient_temperature,
            load_force: load,
            air_velocity: 0.0,
        })
        .unwrap_or_else(|e| panic!("{load} N: {e}"));
        assert!(a.outputs().stroke > 0.0);
        assert!(a.outputs().stress < p.initial_stress());
    }
}

#[test]
fn one_step_of_1e6_s_and_of_1e7_s_at_rest_succeeds() {
    // No fixed largest step: a building master's long steps at 0 V.
    for span in [1e6, 1e7] {
        let mut a = Actuator::new(Parameters::table1(), crate::common::config(1e-6)).unwrap();
        a.advance_to(span).unwrap();
        assert_eq!(a.time(), span);
        let o = a.outputs();
        let ambient = Parameters::table1().ambient_temperature;
        assert!((o.wire_temperature - ambient).abs() < 1e-9, "{o:?}");
        assert_eq!(a.branch(), Branch::None);
        assert!(a.stats().steps < 500, "{span} s: {:?}", a.stats());
    }
}

#[test]
fn a_day_of_long_steps_heats_and_cools_like_short_ones() {
    // 900 s steps with a 7 V pulse and the ambient set anew every step: the
    // event horizon keeps the long steps from jumping the transformation.
    // Compared with 1 s steps at the end of every 900 s block. (The branch
    // switch counts may differ by the one where the transformation stalls at
    // the pulse's steady state, which 1 s steps happen to land on.)
    let p = Parameters::table1();
    let run = |dt: f64| {
        let mut a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
        let mut t = 0.0;
        let mut ends = Vec::new();
        for k in 0..8 {
            let voltage = if k == 2 { 7.0 } else { 0.0 };
            a.set_inputs(Inputs {
                voltage,
                ambient_temperature: p.ambient_temperature + f64::from(k),
                load_force: 0.0,
                air_velocity: 0.0,
            })
            .unwrap();
            for _ in 0..(900.0 / dt) as u32 {
                t += dt;
                a.advance_to(t).unwrap();
            }
            let o = a.outputs();
            ends.push((o.wire_temperature, o.martensite_fraction, o.stroke));
        }
        (ends, a.switches())
    };
    let (long, long_switches) = run(900.0);
    let (short, short_switches) = run(1.0);
    assert!(long_switches >= 3 && short_switches >= 3);
    assert!(long[2].1 < 0.9, "the pulse transforms: {:?}", long[2]);
    for (k, (l, s)) in long.iter().zip(&short).enumerate() {
        assert!(
            crate::common::rel(l.0, s.0) < 1e-7,
            "block {k}: {l:?} {s:?}"
        );
        assert!((l.1 - s.1).abs() < 1e-6, "block {k}: {l:?} {s:?}");
        assert!((l.2 - s.2).abs() < 1e-9, "block {k}: {l:?} {s:?}");
    }
}
