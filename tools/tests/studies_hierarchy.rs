//! The N-level hierarchy study: N = 1 is the single-level model, under
//! the study's constraints force grows and stroke shrinks with N (under
//! either form of the constitutive law), and `--constitutive-law` reaches
//! every level.

use sma_actuator_tools::studies::hierarchy::run_study;
use sma_actuator_tools::studies::hierarchy_command::check_constraints;
use sma_actuator_tools::studies::{
    evaluate, run_hierarchy_command, HierarchyArgs, HierarchyStudy, LawOption,
};
use sma_model::params::ConstitutiveLaw;
use sma_model::protocol::Protocol;
use sma_model::Parameters;

const RTOL: f64 = 1e-8;

fn protocol() -> Protocol {
    Protocol {
        output_step: 0.05,
        ..Protocol::default()
    }
}

#[test]
fn n1_of_the_study_is_the_single_level_model() {
    let study = HierarchyStudy::default();
    let built = study.parameters(1);
    // The same actuator set up by hand: Table 1 with 1 m of wire in 12 branches.
    let direct = Parameters {
        wire_length: 1.0 / 12.0,
        hierarchy_levels: 1,
        ..Parameters::table1()
    };
    assert_eq!(built.spring_predisplacement, direct.spring_predisplacement);
    let (a, b) = (
        evaluate(&built, &protocol(), RTOL),
        evaluate(&direct, &protocol(), RTOL),
    );
    assert!(a.status.is_ok());
    assert_eq!(a, b, "identical numbers, bit for bit");
}

#[test]
fn force_grows_and_stroke_shrinks_with_the_level() {
    for law in [ConstitutiveLaw::Integrated, ConstitutiveLaw::PaperRate] {
        let mut study = HierarchyStudy::default();
        study.base.constitutive_law = law.code();
        grows_and_shrinks(&run_study(&study, &protocol(), 5, RTOL));
    }
}

fn grows_and_shrinks(rows: &[sma_actuator_tools::studies::HierarchyRow]) {
    for pair in rows.windows(2) {
        let (lo, hi) = (&pair[0].evaluation, &pair[1].evaluation);
        assert!(hi.status.is_ok(), "N = {}: {}", pair[1].levels, hi.status);
        assert!(
            hi.peaks.force > lo.peaks.force,
            "force at N = {}",
            pair[1].levels
        );
        assert!(
            hi.peaks.stroke < lo.peaks.stroke,
            "stroke at N = {}",
            pair[1].levels
        );
    }
}

#[test]
fn wire_length_current_and_prestress_are_what_the_study_fixes() {
    let rows = run_study(&HierarchyStudy::default(), &protocol(), 5, RTOL);
    check_constraints(&rows).unwrap();
    let base = Parameters::table1();
    // 1 m in series, fully martensite at t = 0: I = V A / (r_M · 1 m).
    let current = 7.0 * base.wire_area() / base.martensite_resistivity;
    for r in &rows {
        let p = &r.params;
        assert!(
            (p.total_wire_length() - 1.0).abs() < 1e-14,
            "N = {}",
            r.levels
        );
        let i = r.evaluation.peaks.current;
        assert!(
            (i - current).abs() < 1e-12 * current,
            "N = {}: {i} A",
            r.levels
        );
        let sigma0 = base.initial_stress();
        assert!(
            (p.initial_stress() - sigma0).abs() < 1e-12 * sigma0,
            "N = {}",
            r.levels
        );
        assert_eq!(p.wire_count(), 12.0 * 2f64.powi(r.levels as i32 - 1));
    }
}

#[test]
fn upper_levels_are_settable_per_level() {
    let args = HierarchyArgs {
        max_levels: 3,
        level1_branches: 6,
        level1_angle_deg: 30.0,
        upper_branches: vec![3, 2, 2, 2],
        upper_angle_deg: vec![20.0],
        output_step: 0.05,
        relative_tolerance: RTOL,
        csv: "unused.csv".into(),
        plot: "unused.png".into(),
        ..HierarchyArgs::default()
    };
    let p = args.study().unwrap().parameters(3);
    assert_eq!(p.wire_count(), 6.0 * 3.0 * 2.0);
    assert!((p.levels[0].pennation_angle - 20f64.to_radians()).abs() < 1e-15);
    assert!((p.levels[0].branch_length - p.wire_length * 30f64.to_radians().cos()).abs() < 1e-15);
    let bad = HierarchyArgs {
        upper_branches: vec![2, 2],
        ..args
    };
    assert!(bad.study().is_err());
}

#[test]
fn the_command_writes_the_table_and_the_plot() {
    let dir = std::env::temp_dir().join(format!("studies-hierarchy-{}", std::process::id()));
    let args = HierarchyArgs {
        max_levels: 2,
        output_step: 0.1,
        relative_tolerance: 1e-6,
        csv: dir.join("h.csv"),
        plot: dir.join("h.png"),
        ..HierarchyArgs::default()
    };
    run_hierarchy_command(&args).unwrap();
    let csv = std::fs::read_to_string(dir.join("h.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    assert!(csv.starts_with("levels,wires,total_wire_length_m,"));
    assert!(std::fs::read(dir.join("h.png"))
        .unwrap()
        .starts_with(b"\x89PNG"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_chosen_law_reaches_every_level() {
    let args = |law| HierarchyArgs {
        max_levels: 5,
        output_step: 0.1,
        relative_tolerance: 1e-6,
        constitutive_law: law,
        csv: "unused.csv".into(),
        plot: "unused.png".into(),
        ..HierarchyArgs::default()
    };
    let p = protocol();
    let paper = run_study(&args(LawOption::PaperRate).study().unwrap(), &p, 2, 1e-6);
    let integrated = run_study(&args(LawOption::Integrated).study().unwrap(), &p, 2, 1e-6);
    for (a, b) in paper.iter().zip(&integrated) {
        assert_eq!(a.params.law(), ConstitutiveLaw::PaperRate);
        assert_eq!(b.params.law(), ConstitutiveLaw::Integrated);
        // Otherwise the same actuator, and the law is what the run used.
        let same = Parameters {
            constitutive_law: a.params.constitutive_law,
            ..b.params
        };
        assert_eq!(same, a.params);
        assert_eq!(a.evaluation, evaluate(&a.params, &p, 1e-6));
        assert_ne!(a.evaluation.peaks.force, b.evaluation.peaks.force);
    }
}
