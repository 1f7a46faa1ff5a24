//! The FMU binary driven as an importer would: the full life cycle, start
//! values, logging, reset, several instances side by side.

use crate::support::*;
use fmi2_importer::{Options, Status};
use sma_actuator::fmi2::types::fmi2LastSuccessfulTime;
use sma_actuator::fmi2::variables::{vr, Var, VARIABLES};
use sma_actuator::fmi2::MODEL_DESCRIPTION_XML;

#[test]
fn version_platform_and_guid() {
    assert_eq!(fmu().version(), "2.0");
    assert_eq!(fmu().types_platform(), "default");
    assert!(MODEL_DESCRIPTION_XML.contains(&format!("guid=\"{GUID}\"")));
    assert!(MODEL_DESCRIPTION_XML.contains("modelIdentifier=\"SmaBipennateActuator\""));
    for v in VARIABLES {
        assert!(
            MODEL_DESCRIPTION_XML.contains(&format!("name=\"{}\"", v.name)),
            "{}",
            v.name
        );
    }
}

#[test]
fn full_life_cycle_heats_contracts_and_pulls() {
    let mut i = instance("life");
    assert_eq!(i.setup_experiment(Some(1e-8), 0.0, Some(50.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::AMBIENT_TEMPERATURE], &[300.0]), Status::Ok);
    let t0 = i.get_real(&[vr::WIRE_TEMPERATURE]).unwrap()[0];
    assert_eq!(t0, 300.0, "the wire starts at the ambient input");
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let start = i.get_real(&OUTPUTS).unwrap();
    assert_eq!(
        i.get_integer(&[vr::TRANSFORMATION_BRANCH]).unwrap(),
        vec![0]
    );
    assert_eq!(start[5], 1.0, "fully martensite at the start");
    run(&mut i, 0.0, 0.1, 100, 7.0);
    let hot = i.get_real(&OUTPUTS).unwrap();
    assert!(hot[2] > t0 + 50.0, "10 s at 7 V heats the wire: {hot:?}");
    assert!(
        hot[5] < 0.95,
        "and transforms it towards austenite: {hot:?}"
    );
    assert!(hot[0] > start[0] + 10.0, "the muscle pulls: {hot:?}");
    assert!(hot[6] > 0.0 && (hot[7] - 7.0 * hot[6]).abs() < 1e-9 * hot[7]);
    let t = i.get_real(&[vr::TIME]).unwrap()[0];
    assert!((t - 10.0).abs() < 1e-9);
    assert_eq!(i.get_real_status(fmi2LastSuccessfulTime), Ok(t));
    let energy = i
        .get_real(&[vr::ELECTRICAL_ENERGY, vr::CONVECTIVE_ENERGY])
        .unwrap();
    assert!(energy[0] > energy[1] && energy[1] > 0.0, "{energy:?}");
    assert_eq!(i.terminate(), Status::Ok);
    assert_eq!(
        i.get_real(&OUTPUTS).unwrap(),
        hot,
        "values stay readable after terminate"
    );
}

#[test]
fn start_values_are_those_of_the_model_description() {
    let i = initializing("starts");
    for v in VARIABLES.iter().filter(|v| v.start.is_some()) {
        let start: f64 = v.start.unwrap().parse().unwrap();
        let got = if v.type_name == "Real" {
            i.get_real(&[v.value_reference]).unwrap()[0]
        } else {
            f64::from(i.get_integer(&[v.value_reference]).unwrap()[0])
        };
        assert_eq!(got, start, "{}", v.name);
    }
}

#[test]
fn reset_reruns_identically() {
    let mut i = ready("reset");
    let first = run(&mut i, 0.0, 0.05, 60, 7.0);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(
        i.get_real(&[vr::VOLTAGE]),
        Err(Status::Error),
        "Instantiated again"
    );
    let mut i = instance("reset-2");
    let _ = i.reset();
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(run(&mut i, 0.0, 0.05, 60, 7.0), first);
}

#[test]
fn reset_restores_parameters_and_inputs() {
    let mut i = initializing("reset-values");
    assert_eq!(
        i.set_real(&[vr::WIRE_LENGTH, vr::VOLTAGE], &[0.05, 3.0]),
        Status::Ok
    );
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    let got = i.get_real(&[vr::WIRE_LENGTH, vr::VOLTAGE]).unwrap();
    assert_eq!(got, vec![Var::WireLength.start_value().unwrap(), 0.0]);
}

#[test]
fn two_instances_side_by_side_do_not_interfere() {
    let mut a = ready("a");
    let mut b = initializing("b");
    assert_eq!(
        b.set_real(&[vr::CONVECTION_COEFFICIENT], &[140.0]),
        Status::Ok
    );
    assert_eq!(b.exit_initialization_mode(), Status::Ok);
    let mut c = ready("c");
    let (mut ya, mut yb, mut yc) = (vec![], vec![], vec![]);
    for k in 0..40 {
        let t = f64::from(k) * 0.1;
        ya.extend(run(&mut a, t, 0.1, 1, 7.0));
        yb.extend(run(&mut b, t, 0.1, 1, 7.0));
        yc.extend(run(&mut c, t, 0.1, 1, 7.0));
    }
    assert_eq!(ya, yc, "same parameters, same results, interleaved");
    assert_ne!(ya, yb, "other parameters, other results");
}

#[test]
fn instances_in_threads() {
    let reference = run(&mut ready("main"), 0.0, 0.1, 30, 7.0);
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..3)
            .map(|k| s.spawn(move || run(&mut ready(&format!("thread-{k}")), 0.0, 0.1, 30, 7.0)))
            .collect();
        for h in handles {
            assert_eq!(h.join().unwrap(), reference);
        }
    });
}

#[test]
fn variable_step_sizes_land_exactly() {
    let mut i = ready("steps");
    let mut t = 0.0;
    for h in [0.001, 0.5, 0.013, 2.0, 1e-6, 0.25] {
        assert_eq!(i.do_step(t, h, false), Status::Ok);
        t += h;
        assert_eq!(i.get_real(&[vr::TIME]).unwrap()[0], t);
    }
}

#[test]
fn free_instance_null_is_a_no_op() {
    unsafe { (fmu().raw().fmi2FreeInstance)(std::ptr::null_mut()) };
}

#[test]
fn logging_on_reports_events_and_categories_filter() {
    let mut options = Options::co_simulation("log", GUID);
    options.logging_on = true;
    let mut i = fmu().instantiate_with(&options).unwrap();
    assert_last(&i, Status::Ok, &["fmi2Instantiate", "log"]);
    assert_eq!(i.messages()[0].category, "logEvents");
    assert_eq!(i.messages()[0].instance_name, "log");
    // logAll passes everything: both must go for logEvents to be silent.
    assert_eq!(
        i.set_debug_logging(false, &["logEvents", "logAll"]),
        Status::Ok
    );
    let before = i.messages().len();
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.messages().len(), before, "logEvents is off");
    assert_eq!(i.set_debug_logging(true, &["logEvents"]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_last(&i, Status::Ok, &["fmi2ExitInitializationMode", "ready"]);
}

#[test]
fn logging_off_still_reports_errors_unless_switched_off() {
    let mut i = ready("quiet");
    assert!(
        i.messages().is_empty(),
        "no debug messages: {:?}",
        i.messages()
    );
    assert_eq!(i.set_debug_logging(false, &[]), Status::Ok);
    assert_eq!(i.do_step(1.0, 0.1, false), Status::Error);
    assert!(i.messages().is_empty(), "every category off");
}

#[test]
fn unknown_log_category_is_an_error_and_messages_are_escaped() {
    let mut i = ready("escape");
    assert_eq!(i.set_debug_logging(true, &["log%s#r1#"]), Status::Error);
    let m = i.messages().pop().unwrap();
    assert_eq!(m.category, "logStatusError");
    assert!(
        m.raw.contains("`log%%s##r1##`"),
        "printf and # escapes: {}",
        m.raw
    );
    assert!(
        m.text().contains("unknown log category `log%s#r1#`"),
        "{}",
        m.text()
    );
}

#[test]
fn hierarchy_parameters_are_in_the_interface() {
    let xml = MODEL_DESCRIPTION_XML;
    assert!(xml.contains("variableNamingConvention=\"structured\""));
    for (name, vr) in [
        ("hierarchy_levels", vr::HIERARCHY_LEVELS),
        ("level[2].branches", vr::LEVEL_2_BRANCHES),
        ("level[3].pennation_angle", vr::LEVEL_3_PENNATION_ANGLE),
        ("level[5].branch_length", vr::LEVEL_5_BRANCH_LENGTH),
    ] {
        let attrs = format!("name=\"{name}\" valueReference=\"{vr}\"");
        assert!(xml.contains(&attrs), "{attrs}");
    }
    let i = initializing("levels");
    assert_eq!(
        i.get_integer(&[
            vr::HIERARCHY_LEVELS,
            vr::LEVEL_2_BRANCHES,
            vr::LEVEL_5_BRANCHES
        ]),
        Ok(vec![1, 2, 2])
    );
    // l_k = l_(k-1) cos 40°, from l_1 = 83 mm.
    let lengths = i
        .get_real(&[
            vr::LEVEL_2_BRANCH_LENGTH,
            vr::LEVEL_3_BRANCH_LENGTH,
            vr::LEVEL_4_BRANCH_LENGTH,
            vr::LEVEL_5_BRANCH_LENGTH,
        ])
        .unwrap();
    let cos = (40f64).to_radians().cos();
    for (k, l) in lengths.iter().enumerate() {
        let expected = 83e-3 * cos.powi(k as i32 + 1);
        assert!((l - expected).abs() < 1e-15, "level {}: {l}", k + 2);
    }
}

#[test]
fn hierarchy_parameters_reach_the_model() {
    let resistance = |levels: i32, branches: i32| {
        let mut i = initializing("tree");
        assert_eq!(
            i.set_integer(
                &[vr::HIERARCHY_LEVELS, vr::LEVEL_2_BRANCHES],
                &[levels, branches]
            ),
            Status::Ok
        );
        assert_eq!(
            i.exit_initialization_mode(),
            Status::Ok,
            "{:?}",
            i.messages()
        );
        run(&mut i, 0.0, 0.1, 5, 7.0);
        i.get_real(&[vr::RESISTANCE, vr::CURRENT]).unwrap()
    };
    let one = resistance(1, 3);
    assert_eq!(resistance(1, 5), one, "level 2 unused at N = 1");
    let two = resistance(2, 3);
    // Three level-1 actuators in series: three times the wire, a third of
    // the current (the wire stays cold enough for xi = 1 in 0.5 s).
    assert!((two[0] / one[0] - 3.0).abs() < 1e-12, "{one:?} {two:?}");
    assert!(
        (two[1] * 3.0 / one[1] - 1.0).abs() < 1e-12,
        "{one:?} {two:?}"
    );
}

#[test]
fn invalid_hierarchy_parameters_are_named_at_initialization() {
    let exit = |sets: &[(u32, i32)]| {
        let mut i = initializing("bad-tree");
        for &(vr, value) in sets {
            assert_eq!(i.set_integer(&[vr], &[value]), Status::Ok);
        }
        (i.exit_initialization_mode(), i.last_message())
    };
    let (status, m) = exit(&[(vr::HIERARCHY_LEVELS, 6)]);
    assert_eq!(status, Status::Error);
    assert!(m
        .unwrap()
        .contains("parameter `hierarchy_levels`: must lie in 1..=5"));
    let (status, _) = exit(&[(vr::LEVEL_3_BRANCHES, 0), (vr::HIERARCHY_LEVELS, 2)]);
    assert_eq!(status, Status::Ok, "level 3 is not used at N = 2");
    let (status, m) = exit(&[(vr::LEVEL_3_BRANCHES, 0), (vr::HIERARCHY_LEVELS, 3)]);
    assert_eq!(status, Status::Error);
    assert!(m.unwrap().contains("parameter `level[3].branches`"));
    let mut i = initializing("negative");
    assert_eq!(i.set_integer(&[vr::LEVEL_4_BRANCHES], &[-1]), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["`level[4].branches` must be at least 1, got -1"],
    );
    let mut i = initializing("angle");
    assert_eq!(i.set_integer(&[vr::HIERARCHY_LEVELS], &[2]), Status::Ok);
    assert_eq!(
        i.set_real(&[vr::LEVEL_2_PENNATION_ANGLE], &[2.0]),
        Status::Ok
    );
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert_last(&i, Status::Error, &["parameter `level[2].pennation_angle`"]);
}
