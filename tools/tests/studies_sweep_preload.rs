//! `sweep --hold-preload`: the same samples, with x0 derived from K_x so that
//! the spring preload K_x x0 stays at Table 1's 49.64 N.

use sma_actuator::physics::Parameters;
use sma_actuator_tools::studies::evaluate;
use sma_actuator_tools::studies::sweep::{design_points, run_sweep, setup, SweepConfig, FACTORS};

fn config(hold_preload: bool) -> SweepConfig {
    SweepConfig {
        samples: 16,
        seed: 5,
        hold_preload,
        ..SweepConfig::default()
    }
}

#[test]
fn holding_the_preload_keeps_k_x_x0_and_changes_only_x0() {
    let t1 = Parameters::table1();
    let preload = t1.spring_stiffness * t1.spring_predisplacement;
    let k = FACTORS
        .iter()
        .position(|f| f.key == "spring_stiffness")
        .unwrap();
    let held = run_sweep(&config(true), || {});
    let free = run_sweep(&config(false), || {});
    let points = design_points(&config(true));
    assert_eq!(points, design_points(&config(false)), "the same samples");
    for ((values, h), f) in points.iter().zip(&held).zip(&free) {
        assert_eq!(&h.values, values);
        let (mut p, protocol) = setup(values, config(true).output_step);
        let free_x0 = p.spring_predisplacement;
        sma_actuator_tools::studies::sweep::hold_preload(&mut p);
        assert!((p.spring_stiffness * p.spring_predisplacement - preload).abs() < 1e-12 * preload);
        assert_eq!(p.spring_stiffness, values[k]);
        assert_eq!(free_x0, t1.spring_predisplacement);
        // The held run is exactly this parameter set's run.
        assert_eq!(h.evaluation, evaluate(&p, &protocol, config(true).rtol));
        if values[k] != t1.spring_stiffness && h.evaluation.status.is_ok() {
            assert_ne!(h.evaluation.peaks, f.evaluation.peaks);
        }
    }
}

#[test]
fn with_the_preload_held_the_spring_stiffness_barely_moves_the_force() {
    // One factor at Table 1, K_x over the sweep's 400–800 N/m: with x0 held
    // a stiffer spring raises the pre-stress and the peak force falls (the
    // paper's sign); with K_x x0 held only −K_x Δx is left, a fraction of a
    // newton. Either way the sweep's ρ(K_x) is at its noise level (README).
    let force = |k: f64, hold: bool| {
        let mut p = Parameters::table1();
        p.spring_stiffness = k;
        if hold {
            sma_actuator_tools::studies::sweep::hold_preload(&mut p);
        }
        let protocol = sma_actuator::protocol::Protocol {
            output_step: 0.1,
            ..Default::default()
        };
        evaluate(&p, &protocol, 1e-8).peaks.force
    };
    let x0_held = force(400.0, false) - force(800.0, false);
    let preload_held = force(400.0, true) - force(800.0, true);
    assert!(x0_held > 20.0, "{x0_held} N");
    assert!(preload_held > 0.0 && preload_held < 1.0, "{preload_held} N");
}
