//! `hierarchy --fit-paper`: the search over branch tables is deterministic,
//! stays within its bounds, and its ranking follows the stated distance;
//! both parameter sets run under the chosen constitutive law; and the
//! headline of docs/validation.md (Π n_k = 48 at 40° under the measured resistance gives
//! both of the paper's ratios within their printed precision) holds under
//! either law, with each law's figures pinned.

use sma_actuator_tools::studies::hierarchy_fit::{
    candidate, candidates, distance, fit, force_ratio_uncertainty, stroke_ratio_uncertainty,
    tables, FitSpace, PAPER_FORCE_RATIO, PAPER_STROKE_RATIO,
};
use sma_actuator_tools::studies::hierarchy_fit_command::{fit_sets, FitArgs};
use sma_actuator_tools::studies::{evaluate, HierarchyStudy, LawOption};
use sma_model::params::ConstitutiveLaw;
use sma_model::protocol::Protocol;
use sma_model::Parameters;

const RTOL: f64 = 1e-6;
const DEG: f64 = std::f64::consts::PI / 180.0;

fn protocol() -> Protocol {
    Protocol {
        output_step: 0.1,
        ..Protocol::default()
    }
}

fn small_space() -> FitSpace {
    FitSpace {
        branches: (2, 3),
        angles: vec![30.0 * DEG, 40.0 * DEG],
        min_wire_length: 1e-3,
    }
}

#[test]
fn the_tables_are_every_non_increasing_one_once() {
    let t = tables(2, 6);
    // Multisets of 4 from 5 values: C(8, 4).
    assert_eq!(t.len(), 70);
    assert!(t.iter().all(|t| t.windows(2).all(|w| w[0] >= w[1])));
    let mut sorted = t.clone();
    sorted.dedup();
    assert_eq!(sorted.len(), t.len());
    assert_eq!(t[0], [6, 6, 6, 6]);
    assert_eq!(t[69], [2, 2, 2, 2]);
}

#[test]
fn the_distance_weighs_each_ratio_by_its_printed_precision() {
    assert_eq!(distance(PAPER_FORCE_RATIO, PAPER_STROKE_RATIO), 0.0);
    let (uf, ux) = (force_ratio_uncertainty(), stroke_ratio_uncertainty());
    // 2.58 kN / 150 N and 2 µm / 277 µm, half a unit of the last digit.
    assert!((uf - 0.00386).abs() < 1e-5, "{uf}");
    assert!((ux - 0.25).abs() < 1e-4, "{ux}");
    // One uncertainty off in either ratio is a distance of 1.
    let force_off = distance(PAPER_FORCE_RATIO * uf.exp(), PAPER_STROKE_RATIO);
    let stroke_off = distance(PAPER_FORCE_RATIO, PAPER_STROKE_RATIO / ux.exp());
    assert!((force_off - 1.0).abs() < 1e-12 && (stroke_off - 1.0).abs() < 1e-12);
}

#[test]
fn a_permuted_table_gives_the_same_figures() {
    let study = HierarchyStudy::default();
    let n1 = evaluate(&study.parameters(1), &protocol(), RTOL);
    let a = 40.0 * DEG;
    let c = |t: [u32; 4]| candidate(&study, t.map(|n| (n, a)), &n1, &protocol(), RTOL);
    let (x, y) = (c([3, 2, 2, 2]), c([2, 2, 3, 2]));
    let close = |p: f64, q: f64| (p - q).abs() <= 1e-6 * q.abs();
    assert!(close(x.n5.peaks.force, y.n5.peaks.force));
    assert!(close(x.n5.peaks.stroke, y.n5.peaks.stroke));
}

#[test]
fn the_search_is_deterministic_and_ranked_by_the_stated_distance() {
    let study = HierarchyStudy::default();
    let space = small_space();
    let (n1, ranked) = fit(&study, &space, &protocol(), RTOL);
    let (_, again) = fit(&study, &space, &protocol(), RTOL);
    assert_eq!(ranked, again, "the same ranking, bit for bit");
    // Every candidate within the bounds ran, and none is listed twice.
    assert_eq!(ranked.len(), candidates(&study, &space).len());
    assert_eq!(ranked.len(), 2 * tables(2, 3).len());
    for pair in ranked.windows(2) {
        assert!(pair[0].distance <= pair[1].distance);
    }
    for c in &ranked {
        assert_eq!(c.distance, distance(c.force_ratio, c.stroke_ratio));
        assert_eq!(c.force_ratio, c.n5.peaks.force / n1.peaks.force);
        assert_eq!(c.stroke_ratio, c.n5.peaks.stroke / n1.peaks.stroke);
    }
    // Ranking the same candidates again, from the reverse order, gives
    // the same sequence of distances: the order is the distance's alone.
    let mut reranked: Vec<_> = ranked.iter().rev().cloned().collect();
    reranked.sort_by(|a, b| a.distance.total_cmp(&b.distance));
    let d = |v: &[sma_actuator_tools::studies::hierarchy_fit::Candidate]| {
        v.iter().map(|c| c.distance).collect::<Vec<_>>()
    };
    assert_eq!(d(&reranked), d(&ranked));
}

#[test]
fn the_shortest_wire_bounds_the_tables() {
    let study = HierarchyStudy::default();
    let loose = FitSpace {
        branches: (2, 6),
        angles: vec![40.0 * DEG],
        min_wire_length: 0.0,
    };
    let bounded = FitSpace {
        min_wire_length: 2e-3,
        ..loose.clone()
    };
    let all = candidates(&study, &loose);
    let kept = candidates(&study, &bounded);
    assert_eq!(all.len(), 70);
    assert!(!kept.is_empty() && kept.len() < all.len());
    for upper in &all {
        let p =
            sma_actuator_tools::studies::hierarchy_fit::with_upper(&study, *upper).parameters(5);
        assert_eq!(kept.contains(upper), p.wire_length >= 2e-3);
    }
}

#[test]
fn bad_fit_options_are_named() {
    let bad = |f: FitArgs| f.space().unwrap_err();
    let d = FitArgs::default();
    assert!(bad(FitArgs {
        fit_branches: vec![3],
        ..d.clone()
    })
    .contains("--fit-branches"));
    assert!(bad(FitArgs {
        fit_branches: vec![4, 2],
        ..d.clone()
    })
    .contains("--fit-branches"));
    assert!(bad(FitArgs {
        fit_angles_deg: vec![90.0],
        ..d.clone()
    })
    .contains("--fit-angles-deg"));
    assert!(bad(FitArgs {
        fit_min_wire_mm: f64::NAN,
        ..d.clone()
    })
    .contains("--fit-min-wire-mm"));
    assert_eq!(d.space().unwrap(), FitSpace::default());
}

#[test]
fn the_fit_command_writes_every_ranked_table() {
    use sma_actuator_tools::studies::{run_hierarchy_command, HierarchyArgs};
    let dir = std::env::temp_dir().join(format!("studies-fit-{}", std::process::id()));
    let args = HierarchyArgs {
        max_levels: 5,
        total_wire_length: 1.0,
        level1_branches: 12,
        level1_angle_deg: 40.0,
        upper_branches: vec![2],
        upper_angle_deg: vec![40.0],
        voltage: 7.0,
        output_step: 0.1,
        relative_tolerance: RTOL,
        constitutive_law: LawOption::PaperRate,
        csv: dir.join("unused.csv"),
        plot: dir.join("unused.png"),
        fit: FitArgs {
            fit_paper: true,
            fit_branches: vec![2, 3],
            fit_preset: "paper-measured-resistance".into(),
            fit_csv: dir.join("fit.csv"),
            ..FitArgs::default()
        },
    };
    run_hierarchy_command(&args).unwrap();
    let csv = std::fs::read_to_string(dir.join("fit.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), tables(2, 3).len());
    assert!(rows.windows(2).all(|w| w[0][11] <= w[1][11]), "by distance");
    // The rows are those of the fit under the chosen law (eq (2) as printed).
    let study = args.study().unwrap();
    assert_eq!(study.base.law(), ConstitutiveLaw::PaperRate);
    let (study, _) = fit_sets(&study, "paper-measured-resistance").unwrap();
    let space = FitSpace {
        branches: (2, 3),
        ..FitSpace::default()
    };
    let protocol = Protocol {
        output_step: 0.1,
        ..Protocol::default()
    };
    let (_, ranked) = fit(&study, &space, &protocol, RTOL);
    for (row, c) in rows.iter().zip(&ranked) {
        assert_eq!(row[7], c.n5.peaks.force);
        assert_eq!(row[11], c.distance);
    }
    // ... and not those of the default law.
    let mut integrated = study.clone();
    integrated.base.constitutive_law = ConstitutiveLaw::Integrated.code();
    let (_, other) = fit(&integrated, &space, &protocol, RTOL);
    assert_ne!(rows[0][7], other[0].n5.peaks.force);
    assert!(
        !dir.join("unused.csv").exists(),
        "the fit runs instead of the table"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn both_sets_of_the_fit_run_under_the_chosen_law() {
    for law in [ConstitutiveLaw::Integrated, ConstitutiveLaw::PaperRate] {
        let mut study = HierarchyStudy::default();
        study.base.constitutive_law = law.code();
        for (ranked_under, beside) in [
            ("table1", "paper-measured-resistance"),
            ("paper-measured-resistance", "table1"),
        ] {
            let (ranked, (other, other_study)) = fit_sets(&study, ranked_under).unwrap();
            assert_eq!(other, beside);
            for (name, s) in [(ranked_under, &ranked), (beside, &other_study)] {
                let mut expected = Parameters::preset(name).unwrap();
                expected.constitutive_law = law.code();
                assert_eq!(s.base, expected, "{name} under {law:?}");
                assert_eq!((s.level1, s.upper), (study.level1, study.upper));
                assert_eq!(s.parameters(5).law(), law);
            }
        }
    }
    assert!(fit_sets(&HierarchyStudy::default(), "nonesuch")
        .unwrap_err()
        .contains("--fit-preset"));
}

/// One law's headline figures at the CLI's defaults (rtol 1e-8, a 0.01 s
/// grid), as `scripts/headlines.sh` prints them.
struct Headline {
    law: ConstitutiveLaw,
    /// N = 1 peak force [N] and stroke [µm] under the measured resistance and Table 1.
    n1_measured: (f64, f64),
    n1_table1: (f64, f64),
    /// The nearest 40° table under the measured resistance (Π n_k = 48):
    /// N = 5 force [N], stroke [µm], both ratios, distance.
    best_measured: (f64, f64, f64, f64, f64),
    /// The nearest 40° table under Table 1 (5,2,2,2) and its distance.
    best_table1_distance: f64,
}

const HEADLINES: [Headline; 2] = [
    // Eq (2) as printed: the figures of version 0.1 (docs/validation.md, paper_rate).
    Headline {
        law: ConstitutiveLaw::PaperRate,
        n1_measured: (133.1, 242.7),
        n1_table1: (214.2, 360.6),
        best_measured: (2286.9, 1.952, 17.19, 0.00804, 0.48),
        best_table1_distance: 22.59,
    },
    // The default, integrated law.
    Headline {
        law: ConstitutiveLaw::Integrated,
        n1_measured: (133.3, 244.1),
        n1_table1: (216.8, 367.3),
        best_measured: (2291.5, 1.962, 17.19, 0.00804, 0.48),
        best_table1_distance: 22.43,
    },
];

#[test]
fn the_papers_ratios_need_the_measured_resistance_under_either_law() {
    // Each figure to half a unit of its printed last digit.
    let near = |value: f64, printed: f64, unit: f64| (value - printed).abs() <= 0.5 * unit;
    let cli = Protocol::default();
    for h in &HEADLINES {
        let mut study = HierarchyStudy::default();
        study.base.constitutive_law = h.law.code();
        let run = |preset: &str| {
            let (ranked, _) = fit_sets(&study, preset).unwrap();
            fit(&ranked, &FitSpace::default(), &cli, 1e-8)
        };
        let (n1, ranked) = run("paper-measured-resistance");
        let law = h.law;
        assert!(
            near(n1.peaks.force, h.n1_measured.0, 0.1),
            "{law:?}: {n1:?}"
        );
        assert!(near(n1.peaks.stroke * 1e6, h.n1_measured.1, 0.1), "{law:?}");
        let best = &ranked[0];
        let product: u32 = best.upper.iter().map(|u| u.0).product();
        assert_eq!(product, 48, "{law:?}: {:?}", best.upper);
        let (f5, x5, rf, rx, d) = h.best_measured;
        assert!(near(best.n5.peaks.force, f5, 0.1), "{law:?}: {best:?}");
        assert!(near(best.n5.peaks.stroke * 1e6, x5, 0.001), "{law:?}");
        assert!(near(best.force_ratio, rf, 0.01), "{law:?}");
        assert!(near(best.stroke_ratio, rx, 0.00001), "{law:?}");
        assert!(near(best.distance, d, 0.01), "{law:?}");
        // Both ratios within their printed precision, whatever the law.
        assert!(best.distance < 1.0, "{law:?}: {}", best.distance);

        let (n1, ranked) = run("table1");
        assert!(near(n1.peaks.force, h.n1_table1.0, 0.1), "{law:?}: {n1:?}");
        assert!(near(n1.peaks.stroke * 1e6, h.n1_table1.1, 0.1), "{law:?}");
        let best = &ranked[0];
        assert_eq!(best.upper.map(|u| u.0), [5, 2, 2, 2], "{law:?}");
        assert!(near(best.distance, h.best_table1_distance, 0.01), "{law:?}");
        // Under Table 1 no 40° table comes near, whatever the law.
        assert!(best.distance > 20.0, "{law:?}: {}", best.distance);
    }
}
