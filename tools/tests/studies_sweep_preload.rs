//! `sweep --hold-preload`: the same samples, with x0 derived from K_x so that
//! the spring preload K_x x0 stays at Table 1's 49.64 N; and the README's
//! headline on ρ(K_x), with each constitutive law's figures pinned.

use sma_actuator_tools::studies::evaluate;
use sma_actuator_tools::studies::sweep::{
    correlations_over, design_points, run_sweep, setup, Sample, SweepConfig, FACTORS,
};
use sma_model::params::ConstitutiveLaw;
use sma_model::Parameters;

const LAWS: [ConstitutiveLaw; 2] = [ConstitutiveLaw::Integrated, ConstitutiveLaw::PaperRate];

fn config(hold_preload: bool, law: ConstitutiveLaw) -> SweepConfig {
    SweepConfig {
        samples: 16,
        seed: 5,
        hold_preload,
        law,
        ..SweepConfig::default()
    }
}

fn k_x() -> usize {
    FACTORS
        .iter()
        .position(|f| f.key == "spring_stiffness")
        .unwrap()
}

#[test]
fn holding_the_preload_keeps_k_x_x0_and_changes_only_x0() {
    let t1 = Parameters::table1();
    let preload = t1.spring_stiffness * t1.spring_predisplacement;
    let k = k_x();
    for law in LAWS {
        let (held_config, free_config) = (config(true, law), config(false, law));
        let held = run_sweep(&held_config, || {});
        let free = run_sweep(&free_config, || {});
        let points = design_points(&held_config);
        assert_eq!(points, design_points(&free_config), "the same samples");
        for ((values, h), f) in points.iter().zip(&held).zip(&free) {
            assert_eq!(&h.values, values);
            let (p, protocol) = held_config.sample(values);
            let (free_p, _) = free_config.sample(values);
            assert!(
                (p.spring_stiffness * p.spring_predisplacement - preload).abs() < 1e-12 * preload
            );
            assert_eq!(p.spring_stiffness, values[k]);
            assert_eq!(free_p.spring_predisplacement, t1.spring_predisplacement);
            // Only x0 differs from the free sample, and both run the sweep's law.
            let (base, _) = setup(values, held_config.output_step);
            assert_eq!(
                Parameters {
                    spring_predisplacement: p.spring_predisplacement,
                    constitutive_law: law.code(),
                    ..base
                },
                p
            );
            assert_eq!((p.law(), free_p.law()), (law, law));
            // The held run is exactly this parameter set's run.
            assert_eq!(h.evaluation, evaluate(&p, &protocol, held_config.rtol));
            if values[k] != t1.spring_stiffness && h.evaluation.status.is_ok() {
                assert_ne!(h.evaluation.peaks, f.evaluation.peaks);
            }
        }
    }
}

/// Cycle-2 (overall) peak force [N] of Table 1 at K_x = 400 / 584 / 800 N/m,
/// with x0 held and with K_x x0 held (docs/validation.md, "The paper's headlines").
const ONE_FACTOR: [(ConstitutiveLaw, [f64; 3], [f64; 3]); 2] = [
    (
        ConstitutiveLaw::PaperRate,
        [234.1, 222.6, 209.2],
        [222.7, 222.6, 222.5],
    ),
    (
        ConstitutiveLaw::Integrated,
        [236.7, 225.4, 212.2],
        [225.5, 225.4, 225.3],
    ),
];

#[test]
fn with_the_preload_held_the_spring_stiffness_barely_moves_the_force() {
    // One factor at Table 1, K_x over the sweep's 400–800 N/m: with x0 held
    // a stiffer spring raises the pre-stress and the peak force falls (the
    // paper's sign); with K_x x0 held only −K_x Δx is left, a fraction of a
    // newton. Either way the sweep's ρ(K_x) is at its noise level (docs/validation.md).
    for (law, x0_figures, preload_figures) in ONE_FACTOR {
        let force = |k: f64, hold: bool| {
            let mut p = Parameters::table1();
            p.constitutive_law = law.code();
            p.spring_stiffness = k;
            if hold {
                sma_actuator_tools::studies::sweep::hold_preload(&mut p);
            }
            let protocol = sma_model::protocol::Protocol {
                output_step: 0.1,
                ..Default::default()
            };
            evaluate(&p, &protocol, 1e-8).peaks.force
        };
        for (hold, figures) in [(false, x0_figures), (true, preload_figures)] {
            for (k, printed) in [400.0, 584.0, 800.0].into_iter().zip(figures) {
                let f = force(k, hold);
                assert!((f - printed).abs() <= 0.05, "{law:?} {hold} {k}: {f} N");
            }
        }
        let x0_held = force(400.0, false) - force(800.0, false);
        let preload_held = force(400.0, true) - force(800.0, true);
        assert!(x0_held > 20.0, "{law:?}: {x0_held} N");
        assert!(
            preload_held > 0.0 && preload_held < 1.0,
            "{law:?}: {preload_held} N"
        );
    }
}

/// ρ(K_x) over all finished samples, over the valid ones, and the valid count.
type Rho = (f64, f64, usize);

/// The default 2500-sample sweep's [`Rho`] with x0 held and with the preload
/// held (docs/validation.md, "The paper's headlines").
const RHO_K_X: [(ConstitutiveLaw, [Rho; 2]); 2] = [
    (
        ConstitutiveLaw::PaperRate,
        [(-0.004, -0.015, 1358), (-0.001, -0.009, 1358)],
    ),
    (
        ConstitutiveLaw::Integrated,
        [(-0.002, -0.012, 1351), (-0.000, -0.003, 1349)],
    ),
];

#[test]
fn holding_the_preload_does_not_make_rho_k_x_more_inverse() {
    let k = k_x();
    for (law, figures) in RHO_K_X {
        let mut rho = Vec::new();
        for (hold, (all, valid, count)) in [false, true].into_iter().zip(figures) {
            let samples = run_sweep(
                &SweepConfig {
                    hold_preload: hold,
                    law,
                    ..SweepConfig::default()
                },
                || {},
            );
            let n_valid = samples.iter().filter(|s| Sample::valid(s)).count();
            let n_all = samples.iter().filter(|s| Sample::finished(s)).count();
            let r_all = correlations_over(&samples, Sample::finished)[k].unwrap();
            let r_valid = correlations_over(&samples, Sample::valid)[k].unwrap();
            let what = format!("{law:?}, preload held {hold}");
            // The printed figures, to half a unit of their last digit.
            assert_eq!(n_valid, count, "{what}");
            assert!((r_all - all).abs() <= 5e-4, "{what}: {r_all}");
            assert!((r_valid - valid).abs() <= 5e-4, "{what}: {r_valid}");
            // Whatever the law: both within the noise of a rank correlation.
            assert!(r_all.abs() < 1.0 / (n_all as f64).sqrt(), "{what}");
            assert!(r_valid.abs() < 1.0 / (n_valid as f64).sqrt(), "{what}");
            rho.push((r_all, r_valid));
        }
        // Holding the preload moves ρ(K_x) towards zero, not more inverse.
        assert!(
            rho[1].0 >= rho[0].0 && rho[1].1 >= rho[0].1,
            "{law:?}: {rho:?}"
        );
    }
}
