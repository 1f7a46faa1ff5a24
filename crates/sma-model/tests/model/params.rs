//! Non-physical parameter sets are rejected with the parameter's name.

use radau5::SolverConfig;
use sma_model::{Actuator, ModelError, Parameters};

fn rejected(edit: impl FnOnce(&mut Parameters), name: &str) {
    let mut p = Parameters::table1();
    edit(&mut p);
    let err = p.validated().expect_err("must be rejected");
    assert_eq!(err.name, name);
    assert!(err.to_string().contains(name), "{err}");
    match Actuator::new(p, SolverConfig::default()) {
        Err(ModelError::Parameter(e)) => assert_eq!(e.name, name),
        other => panic!("expected a parameter error, got {other:?}"),
    }
}

#[test]
fn table1_is_valid() {
    assert!(Parameters::table1().validated().is_ok());
    assert!(Parameters::preset("paper-measured-resistance")
        .unwrap()
        .validated()
        .is_ok());
    assert!(Parameters::preset("no-such-preset").is_none());
}

#[test]
fn geometry_rules() {
    rejected(|p| p.wire_diameter = 0.0, "wire_diameter");
    rejected(|p| p.wire_diameter = -1e-3, "wire_diameter");
    rejected(|p| p.wire_length = 0.0, "wire_length");
    rejected(|p| p.branches = 0, "branches");
    rejected(|p| p.pennation_angle = 0.0, "pennation_angle");
    rejected(
        |p| p.pennation_angle = std::f64::consts::FRAC_PI_2,
        "pennation_angle",
    );
    rejected(|p| p.spring_stiffness = -1.0, "spring_stiffness");
    rejected(
        |p| p.spring_predisplacement = -1.0,
        "spring_predisplacement",
    );
}

#[test]
fn transformation_rules() {
    rejected(
        |p| p.austenite_finish = p.austenite_start,
        "austenite_finish",
    );
    rejected(
        |p| p.martensite_start = p.martensite_finish - 1.0,
        "martensite_start",
    );
    rejected(|p| p.austenite_stress_slope = 0.0, "austenite_stress_slope");
    rejected(|p| p.max_recoverable_strain = 0.0, "max_recoverable_strain");
}

#[test]
fn material_rules() {
    rejected(|p| p.density = 0.0, "density");
    rejected(|p| p.specific_heat = -5.0, "specific_heat");
    rejected(|p| p.latent_heat = -1.0, "latent_heat");
    rejected(|p| p.martensite_resistivity = 0.0, "martensite_resistivity");
    rejected(|p| p.austenite_modulus = 0.0, "austenite_modulus");
}

#[test]
fn nan_and_infinity_anywhere_are_rejected() {
    rejected(
        |p| p.convection_coefficient = f64::NAN,
        "convection_coefficient",
    );
    rejected(
        |p| p.thermal_expansion_factor = f64::INFINITY,
        "thermal_expansion_factor",
    );
    rejected(
        |p| p.ambient_temperature = f64::NEG_INFINITY,
        "ambient_temperature",
    );
}

#[test]
fn unknown_names_are_named() {
    let mut p = Parameters::table1();
    let err = p.set("wire_lenght", 0.1).unwrap_err();
    assert!(err.to_string().contains("wire_lenght"));
    for bad in [-1.0, f64::NAN, f64::INFINITY, 5e9] {
        let err = p.set("branches", bad).unwrap_err();
        assert_eq!(err.name, "branches", "{bad}");
    }
    p.set("branches", 7.6).unwrap();
    assert_eq!(p.branches, 8);
    p.set("branches", 0.0).unwrap();
    assert_eq!(p.validated().unwrap_err().name, "branches");
}

#[test]
fn a_bad_tolerance_is_rejected() {
    let cfg = SolverConfig {
        rtol: 0.0,
        ..SolverConfig::default()
    };
    match Actuator::new(Parameters::table1(), cfg) {
        Err(ModelError::Parameter(e)) => assert_eq!(e.name, "relative_tolerance"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn extreme_finite_values_are_rejected_before_they_overflow() {
    rejected(|p| p.wire_length = 1.7e308, "wire_length");
    rejected(|p| p.wire_diameter = 1e300, "wire_diameter");
    rejected(
        |p| p.austenite_stress_slope = 5e-324,
        "austenite_stress_slope",
    );
    rejected(
        |p| p.austenite_resistivity = f64::MAX,
        "austenite_resistivity",
    );
    rejected(|p| p.spring_stiffness = 1e300, "spring_stiffness");
}

#[test]
fn a_restored_actuator_is_checked_against_its_parameters() {
    let a = Actuator::new(Parameters::table1(), SolverConfig::default()).unwrap();
    assert!(a.check().is_ok());
    let mut json: serde_json::Value = serde_json::to_value(a.checkpoint()).unwrap();
    json["model"]["law"]["martensite_modulus"] = 0.0.into();
    let forged = Actuator::restore(&serde_json::from_value(json.clone()).unwrap()).unwrap();
    assert!(forged.check().is_err());
    // The solver's part is checked by the solver: derived tolerances that
    // are not its settings' are refused.
    json["model"]["law"]["martensite_modulus"] = a.params().martensite_modulus.into();
    json["solver"]["derived"]["fnewt"] = 0.5.into();
    let checkpoint = serde_json::from_value(json).unwrap();
    assert!(Actuator::restore(&checkpoint).is_err());
}

// ---- parameters declared once (modelDescription/variables.toml)

use sma_model::params::{
    default_levels, Field, ParameterSpec, LEVEL_NAMES, MAX_LEVELS, PARAMETERS,
};
use sma_model::KELVIN_OFFSET;
use std::f64::consts::PI;

/// The declared starts are Table 1 of the paper as computed in f64.
#[test]
fn table1_is_table_1_of_the_paper() {
    let p = Parameters::table1();
    let degrees = |d: f64| d * PI / 180.0;
    let celsius = |c: f64| c + KELVIN_OFFSET;
    let expected = [
        ("pennation_angle", degrees(40.0)),
        ("max_recoverable_strain", 0.04),
        ("wire_diameter", 0.51e-3),
        ("wire_length", 83e-3),
        ("spring_predisplacement", 85e-3),
        ("spring_stiffness", 584.0),
        ("density", 6450.0),
        ("specific_heat", 836.8),
        ("convection_coefficient", 70.0),
        ("latent_heat", 24e3),
        ("ambient_temperature", celsius(25.0)),
        ("thermal_expansion_factor", 0.55e6),
        ("austenite_modulus", 75e9),
        ("martensite_modulus", 28e9),
        ("austenite_stress_slope", 10e6),
        ("martensite_stress_slope", 10e6),
        ("austenite_start", celsius(82.9)),
        ("austenite_finish", celsius(87.5)),
        ("martensite_start", celsius(57.9)),
        ("martensite_finish", celsius(47.5)),
        ("austenite_resistivity", 100e-8),
        ("martensite_resistivity", 80e-8),
        // The validity limits: the yield strength the paper quotes, and
        // the FMU's 200 degC and 15 V.
        ("yield_stress", 345e6),
        ("max_wire_temperature", 473.15),
        ("max_voltage", 15.0),
        // The cross-flow corrections, off: the correlation as published.
        ("flow_yaw_angle", 0.0),
        ("shielding_factor", 1.0),
        ("emissivity", 0.0),
    ];
    let mut reals = p.reals().to_vec();
    reals.sort_by_key(|(name, _)| *name);
    let mut expected = expected.to_vec();
    expected.sort_by_key(|(name, _)| *name);
    assert_eq!(reals, expected);
    assert_eq!((p.branches, p.hierarchy_levels), (12, 1));
    // The paper's fixed h_T and its integrated law.
    assert_eq!((p.convection_model, p.constitutive_law), (1, 1));
    // One muscle, not a pack.
    assert_eq!((p.modules, p.modules_in_series), (1, 1));
    // Each upper level: a bipennate pair at 40° as long as the level below
    // projects on its line of action.
    assert_eq!(p.levels, default_levels(p.wire_length, p.pennation_angle));
    assert_eq!(p, Parameters::default());
}

/// One entry per parameter, each with a finite range holding its Table 1
/// value, and the value is the field's.
#[test]
fn every_parameter_is_declared_once_with_a_range_and_its_default() {
    let p = Parameters::table1();
    let mut names: Vec<_> = PARAMETERS.iter().map(|s| s.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), PARAMETERS.len(), "a name declared twice");
    // 22 reals and 3 validity limits, branches, constitutive_law,
    // hierarchy_levels, convection_model and its 3 corrections, modules and
    // modules_in_series, 3 per upper level.
    assert_eq!(PARAMETERS.len(), 25 + 3 + 4 + 2 + 3 * (MAX_LEVELS - 1));
    for s in PARAMETERS {
        let (lo, hi) = s.range;
        assert!(lo.is_finite() && hi.is_finite() && lo <= hi, "{}", s.name);
        assert!((lo..=hi).contains(&s.default), "{}", s.name);
        assert_eq!(s.value(&p).to_bits(), s.default.to_bits(), "{}", s.name);
        assert!(!s.unit.is_empty(), "{}", s.name);
        if let Field::Count { .. } = s.field {
            assert_eq!(
                (lo.fract(), hi.fract(), s.unit),
                (0.0, 0.0, "1"),
                "{}",
                s.name
            );
        }
    }
    for (name, value) in p.reals() {
        let spec = ParameterSpec::named(name).expect("every real is declared");
        assert_eq!(spec.value(&p), value, "{name}");
    }
    let levels = ParameterSpec::named("hierarchy_levels").unwrap();
    assert_eq!(levels.range, (1.0, MAX_LEVELS as f64));
}

/// Setting a parameter by its name changes its own field and no other,
/// and reads back; the upper levels' names are those of their fields.
#[test]
fn the_table_round_trips_set_and_get() {
    let table1 = Parameters::table1();
    for s in PARAMETERS {
        let (lo, hi) = s.range;
        let value = match s.field {
            Field::Count { .. } => (s.default + 1.0).min(hi),
            Field::Real { .. } => lo + 0.375 * (hi - lo),
        };
        assert_ne!(value, s.default, "{}", s.name);
        let mut p = table1;
        p.set(s.name, value).unwrap();
        assert_eq!(s.value(&p), value, "{}", s.name);
        for other in PARAMETERS.iter().filter(|o| o.name != s.name) {
            assert_eq!(
                other.value(&p),
                other.value(&table1),
                "{} moved {}",
                s.name,
                other.name
            );
        }
    }
    for (i, names) in LEVEL_NAMES.iter().enumerate() {
        let mut p = Parameters::table1();
        p.set(names[0], 7.0).unwrap();
        p.set(names[1], 0.5).unwrap();
        p.set(names[2], 0.25).unwrap();
        assert_eq!(p.levels[i].branches, 7);
        assert_eq!(p.levels[i].pennation_angle, 0.5);
        assert_eq!(p.levels[i].branch_length, 0.25);
        for name in names {
            assert_eq!(
                ParameterSpec::named(name).unwrap().level,
                Some(i as u32 + 2)
            );
        }
    }
}

/// A value in use beyond its declared range is rejected by name; an upper
/// level's parameters only while that level is in use.
#[test]
fn a_value_beyond_its_range_is_rejected_by_name() {
    for s in PARAMETERS {
        let (lo, hi) = s.range;
        for outside in [hi + hi.abs() + 1.0, lo - lo.abs() - 1.0] {
            let mut p = Parameters::table1();
            p.hierarchy_levels = MAX_LEVELS as u32;
            match s.field {
                Field::Real { slot, .. } => *slot(&mut p) = outside,
                Field::Count { .. } if outside >= 0.0 => p.set(s.name, outside).unwrap(),
                Field::Count { .. } => continue,
            }
            let err = p.validated().expect_err(s.name);
            assert_eq!(err.name, s.name, "{outside}: {err}");
            if s.level.is_some() {
                p.hierarchy_levels = 1;
                assert!(p.validated().is_ok(), "{} is not in use", s.name);
            }
        }
    }
}
