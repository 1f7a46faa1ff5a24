//! `sma-actuator size`, as a specification: the linkage between pack and
//! damper, the Pareto set, the pack's parameters, the paper's one muscle
//! against the fmpy example's 100 mm branch damper (a search whose answer
//! is known: feasible, within its limits), a 2 N·m building damper on
//! 100 W (impossible, and the command says why), and bad options.

use clap::Parser;
use sma_actuator_tools::sizing::command::SizeArgs;
use sma_actuator_tools::sizing::damper::{Damper, Linkage};
use sma_actuator_tools::sizing::pareto;
use sma_actuator_tools::sizing::screen::Reject;
use sma_actuator_tools::sizing::search;
use sma_actuator_tools::sizing::space::{Candidate, Module};
use sma_model::Parameters;
use std::process::Command;

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    size: SizeArgs,
}

fn args(extra: &[&str]) -> SizeArgs {
    let mut all = vec!["size"];
    all.extend_from_slice(extra);
    Cli::parse_from(all).size
}

fn linkage() -> Linkage {
    Linkage {
        damper: Damper {
            rotation: std::f64::consts::FRAC_PI_2,
            torque_closed: 1.0,
            torque_open: 2.0,
            friction: 0.1,
        },
        ratio: 1000.0,
    }
}

#[test]
fn the_blade_settles_where_the_pull_balances_the_damper() {
    let l = linkage();
    let c = 1e-6; // m/N
                  // Free stroke 2 mm: opening balances τ + τ_f; the pull is G (τ(θ) + τ_f).
    let s = l.settle(2e-3, c, 0.0);
    assert!(s.angle > 0.5 && s.angle < 0.6, "{s:?}");
    let torque = l.damper.torque(s.angle) + l.damper.friction;
    assert!((s.force - 1000.0 * torque).abs() < 1e-9 * s.force, "{s:?}");
    assert!((s.angle / 1000.0 + c * s.force - 2e-3).abs() < 1e-15);
    // The same free stroke from further open: friction holds it (stick)...
    let held = l.settle(2e-3, c, s.angle + 1e-4);
    assert_eq!(held.angle, s.angle + 1e-4);
    // ...until the pull falls below τ − τ_f: then it closes to that balance.
    let closing = l.settle(1.5e-3, c, s.angle);
    let torque = l.damper.torque(closing.angle) - l.damper.friction;
    assert!((closing.force - 1000.0 * torque).abs() < 1e-9 * closing.force);
    assert!(closing.angle < s.angle);
}

#[test]
fn the_stops_hold_the_blade_and_the_cable_never_pushes() {
    let l = linkage();
    let open = l.settle(1.0, 1e-6, 0.0);
    assert_eq!(open.angle, l.damper.rotation);
    assert!((open.force - (1.0 - l.damper.rotation / 1000.0) / 1e-6).abs() < 1e-6);
    let slack = l.settle(-1e-4, 1e-6, 0.0);
    assert_eq!((slack.angle, slack.force), (0.0, 0.0));
}

#[test]
fn the_pareto_set_keeps_exactly_the_undominated_points() {
    let points = vec![
        vec![1.0, 5.0],
        vec![2.0, 2.0],
        vec![3.0, 3.0], // dominated by [2, 2]
        vec![5.0, 1.0],
        vec![2.0, 2.0], // equal to a point of the set: kept
    ];
    assert_eq!(pareto::front(&points), vec![0, 1, 3, 4]);
}

#[test]
fn a_module_of_table_1_geometry_has_table_1s_spring() {
    let request = args(&[]).request().unwrap();
    let table1 = Parameters::table1();
    let module = Module {
        diameter: table1.wire_diameter,
        length: table1.wire_length,
        branches: table1.branches,
        pennation_angle: table1.pennation_angle,
        levels: 1,
    };
    let p = module.parameters(&request, table1.ambient_temperature);
    assert!((p.spring_stiffness / table1.spring_stiffness - 1.0).abs() < 1e-12);
    assert_eq!(p.spring_predisplacement, table1.spring_predisplacement);
    assert_eq!(p.convection_model, 2, "the pack sits in air: cross flow");
    let pack = Candidate {
        module,
        modules: 6,
        modules_in_series: 2,
        lever_ratio: 1000.0,
        working_temperature: 370.0,
    };
    let p = pack.parameters(&request, 300.0);
    assert_eq!((p.modules, p.modules_in_series), (6, 2));
    assert!(p.validated().is_ok());
    let (length, mass) = pack.wire(&request);
    assert!((length - 6.0 * table1.total_wire_length()).abs() < 1e-12);
    assert!((mass - 6.0 * table1.wire_mass()).abs() < 1e-15);
}

/// The fmpy example's 100 mm branch damper (examples/hvac_damper: return
/// spring 8 mN·m + 6 mN·m/rad, friction 1.5 mN·m) and its limits (9 V, the
/// wire at most 120 °C; it runs the wire at 220-260 MPa, so the stress
/// limit is the yield, 345 MPa), driven by the paper's one muscle.
fn branch_damper() -> SizeArgs {
    args(&[
        "--torque",
        "0.0174",
        "--torque-closed",
        "0.008",
        "--friction",
        "0.0015",
        "--supply-voltage",
        "9",
        "--power-budget",
        "25",
        "--design-stress",
        "345",
        "--open-time",
        "30",
        "--close-time",
        "60",
        "--diameters",
        "0.51",
        "--lengths",
        "83",
        "--branches",
        "12",
        "--pennation-angles",
        "40",
        "--levels",
        "1",
        "--max-modules",
        "1",
    ])
}

#[test]
fn the_papers_muscle_drives_the_100_mm_branch_damper_within_its_limits() {
    let a = branch_damper();
    let (request, space) = (a.request().unwrap(), a.space().unwrap());
    let outcome = search::search(&space, &request, |_| {}, || {});
    let feasible = outcome.feasible();
    assert!(!feasible.is_empty(), "{outcome:?}");
    for e in feasible {
        let f = &e.figures;
        println!("{:?}\n{f:?}", e.candidate);
        assert_eq!(e.candidate.modules, 1);
        assert!(f.open_time > 0.0 && f.open_time <= 30.0);
        assert!(f.close_time > 0.0 && f.close_time <= 60.0);
        assert!(f.peak_stress <= 345e6 && f.peak_temperature <= 120.0 + 273.15);
        assert!(f.peak_power <= 25.0 * (1.0 + 1e-9));
        // Holding costs watts without a break (the example: 5-9 W).
        assert!(f.holding_power > 2.0 && f.holding_power < 12.0, "{f:?}");
    }
}

#[test]
fn a_2_nm_building_damper_on_100_w_is_impossible_and_the_reason_is_given() {
    // A slice of the default space: the thickest Flexinol, short to long wires.
    let a = args(&[
        "--diameters",
        "0.51",
        "--lengths",
        "83,400",
        "--branches",
        "4,12",
        "--pennation-angles",
        "40",
        "--levels",
        "1",
    ]);
    let (request, space) = (a.request().unwrap(), a.space().unwrap());
    let outcome = search::search(&space, &request, |_| {}, || {});
    assert!(outcome.feasible().is_empty());
    let work = outcome.rejected.get(&Reject::Work).copied().unwrap_or(0);
    assert!(work > outcome.candidates / 2, "{:?}", outcome.rejected);
    // What the strongest module design would need: far more wire than
    // 100 W can hold hot.
    let fewest = outcome
        .characterised
        .iter()
        .map(|(_, c)| search::fewest_modules(c, &request))
        .fold(f64::INFINITY, f64::min);
    assert!(fewest > 10.0, "{fewest}");
}

#[test]
fn size_refuses_bad_options_by_name_rule_and_value() {
    let bin = env!("CARGO_BIN_EXE_sma-actuator");
    for (option, value, rule) in [
        ("--torque", "-1", "--torque must be > 0 and finite, got -1"),
        (
            "--rotation",
            "270",
            "--rotation must lie in (0, 180] degrees, got 270",
        ),
        (
            "--pennation-angles",
            "95",
            "--pennation-angles must lie strictly between 0 and 90",
        ),
        (
            "--lever-positions",
            "2",
            "--lever-positions must lie in [0, 1], got 2",
        ),
        (
            "--ambient-min",
            "50",
            "--ambient-min must be at most --ambient-max (35), got 50",
        ),
        (
            "--max-wire-temperature",
            "inf",
            "--max-wire-temperature must be finite, got inf",
        ),
        (
            "--max-modules",
            "20000",
            "--max-modules must be at most the model's modules (10000), got 20000",
        ),
        (
            "--ambient-max",
            "110",
            "--ambient-max must be at most --max-wire-temperature less 20 K (100), got 110",
        ),
    ] {
        let o = Command::new(bin)
            .args(["size", option, value])
            .output()
            .unwrap();
        assert!(!o.status.success(), "{option} {value}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(rule), "{option} {value}: {err}");
    }
}
