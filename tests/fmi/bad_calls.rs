//! Calls an importer should not make: each gets its status and a message
//! that says what was wrong, and never a crash.

use crate::support::*;
use fmi2_importer::{Options, Status};
use sma_actuator::fmi2::types::*;
use sma_actuator::fmi2::variables::vr;
use std::ptr;

fn rejected(options: Options) -> Vec<String> {
    match fmu().instantiate_with(&options) {
        Ok(_) => panic!("instantiated with {options:?}"),
        Err(messages) => messages.iter().map(|m| m.text()).collect(),
    }
}

#[test]
fn instantiate_rejects_wrong_guid_type_and_name() {
    let wrong = Options::co_simulation("x", "{00000000-0000-0000-0000-000000000000}");
    let m = rejected(wrong);
    assert!(
        m[0].contains("fmi2Instantiate: fmuGUID {00000000-0000-0000-0000-000000000000} is not"),
        "{m:?}"
    );
    let mut other = Options::co_simulation("x", GUID);
    other.fmu_type = 2;
    assert!(rejected(other)[0].contains("fmuType 2 is not supported"));
    let mut empty = Options::co_simulation("", GUID);
    assert!(rejected(empty.clone())[0].contains("instance name is NULL or empty"));
    empty.name = None;
    assert!(rejected(empty)[0].contains("instance name is NULL or empty"));
    let mut no_guid = Options::co_simulation("x", GUID);
    no_guid.guid = None;
    assert!(rejected(no_guid)[0].contains("fmuGUID is NULL"));
}

#[test]
fn instantiate_without_logger_or_callbacks_is_null() {
    let mut no_logger = Options::co_simulation("x", GUID);
    no_logger.logger = false;
    assert!(rejected(no_logger).is_empty(), "nobody to tell");
    let mut no_callbacks = Options::co_simulation("x", GUID);
    no_callbacks.callbacks = false;
    assert!(rejected(no_callbacks).is_empty());
    let mut no_resources = Options::co_simulation("x", GUID);
    no_resources.resource_location = None;
    assert!(
        fmu().instantiate_with(&no_resources).is_ok(),
        "resources are optional"
    );
}

#[test]
fn null_component_is_an_error() {
    let f = fmu().raw();
    let c = ptr::null_mut();
    unsafe {
        assert_eq!((f.fmi2DoStep)(c, 0.0, 0.1, 0), fmi2Error);
        assert_eq!((f.fmi2Reset)(c), fmi2Error);
        assert_eq!(
            (f.fmi2GetReal)(c, ptr::null(), 0, ptr::null_mut()),
            fmi2Error
        );
    }
}

#[test]
fn null_arrays_are_errors_that_name_them() {
    let i = ready("nulls");
    let (f, c) = (i.raw(), i.component());
    let vrs = [vr::TIME];
    let mut v = [0.0];
    unsafe {
        assert_eq!(
            (f.fmi2GetReal)(c, ptr::null(), 1, v.as_mut_ptr()),
            fmi2Error
        );
    }
    assert_last(&i, Status::Error, &["fmi2GetReal: vr[] is NULL"]);
    let i = ready("nulls");
    let (f, c) = (i.raw(), i.component());
    unsafe {
        assert_eq!(
            (f.fmi2GetReal)(c, vrs.as_ptr(), 1, ptr::null_mut()),
            fmi2Error
        );
    }
    assert_last(&i, Status::Error, &["fmi2GetReal: value[] is NULL"]);
    let i = ready("nulls");
    let (f, c) = (i.raw(), i.component());
    unsafe {
        assert_eq!(
            (f.fmi2GetReal)(c, ptr::null(), 0, ptr::null_mut()),
            fmi2OK,
            "n = 0"
        );
        assert_eq!((f.fmi2GetFMUstate)(c, ptr::null_mut()), fmi2Error);
    }
    assert_last(&i, Status::Error, &["fmi2GetFMUstate: FMUstate is NULL"]);
    let i = ready("nulls");
    let (f, c) = (i.raw(), i.component());
    unsafe {
        assert_eq!(
            (f.fmi2GetRealStatus)(c, fmi2LastSuccessfulTime, ptr::null_mut()),
            fmi2Error
        );
    }
    assert_last(&i, Status::Error, &["fmi2GetRealStatus: value is NULL"]);
    let i = ready("nulls");
    let (f, c) = (i.raw(), i.component());
    unsafe {
        assert_eq!((f.fmi2SetFMUstate)(c, ptr::null_mut()), fmi2Error);
    }
    assert_last(
        &i,
        Status::Error,
        &["fmi2SetFMUstate: the FMU state is NULL"],
    );
    let i = ready("nulls");
    let (f, c) = (i.raw(), i.component());
    let mut null_state: fmi2FMUstate = ptr::null_mut();
    unsafe {
        assert_eq!(
            (f.fmi2FreeFMUstate)(c, &mut null_state),
            fmi2OK,
            "freeing NULL is a no-op"
        );
        assert_eq!((f.fmi2SetDebugLogging)(c, 1, 1, ptr::null()), fmi2Error);
    }
    assert_last(
        &i,
        Status::Error,
        &["fmi2SetDebugLogging: categories[] is NULL"],
    );
}

#[test]
fn unknown_value_references() {
    let i = ready("vr");
    assert_eq!(i.get_real(&[vr::TIME, 4242]), Err(Status::Error));
    assert_last(
        &i,
        Status::Error,
        &["fmi2GetReal: unknown value reference 4242"],
    );
    let mut i = initializing("vr");
    assert_eq!(i.set_real(&[4242], &[1.0]), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["fmi2SetReal: unknown value reference 4242"],
    );
    let i = ready("vr");
    assert_eq!(i.get_boolean(&[4242]), Err(Status::Error));
    assert_last(
        &i,
        Status::Error,
        &["fmi2GetBoolean: unknown value reference 4242"],
    );
}

#[test]
fn wrong_types() {
    let i = ready("types");
    assert_eq!(i.get_real(&[vr::BRANCHES]), Err(Status::Error));
    assert_last(
        &i,
        Status::Error,
        &["`branches` (vr 104) is an Integer: use fmi2GetInteger"],
    );
    let i = ready("types");
    assert_eq!(i.get_integer(&[vr::STRESS]), Err(Status::Error));
    assert_last(
        &i,
        Status::Error,
        &["`stress` (vr 13) is a Real: use fmi2GetReal"],
    );
    let i = ready("types");
    assert_eq!(i.get_string(&[vr::STRESS]), Err(Status::Error));
    assert_last(&i, Status::Error, &["this FMU has no String variables"]);
}

#[test]
fn non_finite_inputs_are_rejected_and_change_nothing() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut i = ready("nan");
        assert_eq!(
            i.set_real(&[vr::VOLTAGE, vr::LOAD_FORCE], &[5.0, bad]),
            Status::Error
        );
        assert_last(
            &i,
            Status::Error,
            &["fmi2SetReal: `load_force` must be finite"],
        );
        let mut i = ready("nan");
        assert_eq!(
            i.set_real_input_derivatives(&[vr::VOLTAGE], &[1], &[bad]),
            Status::Error
        );
        assert_last(
            &i,
            Status::Error,
            &["derivative of `voltage` must be finite"],
        );
    }
    let mut i = ready("nan");
    let saved = i.get_fmu_state().unwrap();
    assert_eq!(
        i.set_real(&[vr::VOLTAGE, vr::LOAD_FORCE], &[5.0, f64::NAN]),
        Status::Error
    );
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(
        i.get_real(&[vr::VOLTAGE]).unwrap(),
        vec![0.0],
        "all or nothing"
    );
    i.free_fmu_state(saved);
}

#[test]
fn outputs_locals_and_time_cannot_be_set() {
    for (vr, what) in [
        (vr::STRESS, "`stress` has causality output"),
        (vr::YOUNGS_MODULUS, "`youngs_modulus` has causality local"),
        (vr::TIME, "`time` has causality independent"),
    ] {
        let mut i = initializing("set-output");
        assert_eq!(i.set_real(&[vr], &[1.0]), Status::Error);
        assert_last(&i, Status::Error, &[what, "cannot be set"]);
    }
}

#[test]
fn fixed_parameter_after_initialization() {
    let mut i = ready("fixed");
    assert_eq!(i.set_real(&[vr::WIRE_LENGTH], &[0.05]), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &[
            "fmi2SetReal: `wire_length` is a fixed parameter",
            "after initialization",
        ],
    );
    let mut i = ready("fixed");
    assert_eq!(i.set_integer(&[vr::BRANCHES], &[6]), Status::Error);
    assert_last(&i, Status::Error, &["`branches` is a fixed parameter"]);
}

#[test]
fn out_of_range_parameters_fail_exit_initialization_naming_them() {
    let cases: [(u32, f64, &str); 5] = [
        (vr::WIRE_DIAMETER, -1e-3, "parameter `wire_diameter`"),
        (vr::PENNATION_ANGLE, 2.0, "parameter `pennation_angle`"),
        (vr::AUSTENITE_FINISH, 300.0, "parameter `austenite_finish`"),
        (
            vr::RELATIVE_TOLERANCE,
            0.0,
            "parameter `relative_tolerance`",
        ),
        (
            vr::MAX_WIRE_TEMPERATURE,
            250.0,
            "parameter `max_wire_temperature`",
        ),
    ];
    for (vr, value, name) in cases {
        let mut i = initializing("range");
        assert_eq!(
            i.set_real(&[vr], &[value]),
            Status::Ok,
            "stored, checked at exit"
        );
        assert_eq!(i.exit_initialization_mode(), Status::Error, "{name}");
        assert_last(&i, Status::Error, &["fmi2ExitInitializationMode", name]);
    }
    let mut i = initializing("range");
    assert_eq!(i.set_integer(&[vr::BRANCHES], &[0]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert_last(&i, Status::Error, &["parameter `branches`"]);
    let mut i = initializing("range");
    assert_eq!(i.set_integer(&[vr::BRANCHES], &[-3]), Status::Error);
    assert_last(&i, Status::Error, &["`branches` must be at least 1"]);
}

#[test]
fn zero_negative_and_non_finite_steps() {
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let mut i = ready("h");
        assert_eq!(i.do_step(0.0, h, false), Status::Error, "h = {h}");
        assert_last(
            &i,
            Status::Error,
            &["fmi2DoStep: communication step size must be > 0"],
        );
    }
}

#[test]
fn mismatched_communication_point() {
    let mut i = ready("t");
    assert_eq!(i.do_step(0.0, 0.5, false), Status::Ok);
    assert_eq!(
        i.do_step(0.5 + 1e-14, 0.5, false),
        Status::Ok,
        "within the 1e-12 tolerance"
    );
    assert_eq!(
        i.get_real(&[vr::TIME]).unwrap(),
        vec![1.0],
        "and the instance time is used"
    );
    assert_eq!(i.do_step(0.9, 0.1, false), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["currentCommunicationPoint = 0.9 s is not the instance time 1 s"],
    );
}

#[test]
fn steps_past_the_stop_time() {
    let mut i = instance("stop");
    assert_eq!(i.setup_experiment(None, 0.0, Some(1.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, 1.0, false), Status::Ok);
    assert_eq!(i.do_step(1.0, 0.1, false), Status::Error);
    assert_last(&i, Status::Error, &["goes past stopTime = 1 s"]);
}

#[test]
fn relative_tolerance_outside_its_range_is_refused_at_initialization() {
    for bad in [0.5, 1e-2, 1e-13] {
        let mut i = initializing("tolerance");
        assert_eq!(i.set_real(&[vr::RELATIVE_TOLERANCE], &[bad]), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Error, "{bad}");
        assert_last(
            &i,
            Status::Error,
            &["parameter `relative_tolerance`: must lie in [1e-12, 1e-3], got"],
        );
    }
}

#[test]
fn setup_experiment_arguments() {
    // A master's tolerance outside the integrator's range is clamped to
    // it, with a warning; a non-finite one is refused.
    let mut i = instance("setup");
    assert_eq!(i.setup_experiment(Some(0.5), 0.0, None), Status::Warning);
    assert_last(
        &i,
        Status::Warning,
        &["tolerance 5e-1 is outside the integrator's range [1e-12, 1e-3]; it runs at 1e-3"],
    );
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.get_real(&[vr::RELATIVE_TOLERANCE]).unwrap(), vec![1e-3]);
    // A relative_tolerance the importer set wins: the master's is not used,
    // so there is nothing to warn about.
    let mut i = instance("setup");
    assert_eq!(i.set_real(&[vr::RELATIVE_TOLERANCE], &[1e-6]), Status::Ok);
    assert_eq!(i.setup_experiment(Some(0.5), 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.get_real(&[vr::RELATIVE_TOLERANCE]).unwrap(), vec![1e-6]);
    let mut i = instance("setup");
    assert_eq!(i.setup_experiment(Some(0.0), 0.0, None), Status::Warning);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.get_real(&[vr::RELATIVE_TOLERANCE]).unwrap(), vec![1e-12]);
    let mut i = instance("setup");
    assert_eq!(i.setup_experiment(Some(f64::NAN), 0.0, None), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["tolerance must be a finite number, got NaN"],
    );
    let mut i = instance("setup");
    assert_eq!(i.setup_experiment(None, 1.0, Some(0.5)), Status::Error);
    assert_last(
        &i,
        Status::Error,
        &["stopTime 0.5 is not a time after startTime 1"],
    );
    let mut i = instance("setup");
    assert_eq!(i.setup_experiment(Some(1e-6), 3.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(
        i.get_real(&[vr::TIME, vr::RELATIVE_TOLERANCE]).unwrap(),
        vec![3.0, 1e-6]
    );
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(
        i.do_step(3.0, 0.5, false),
        Status::Ok,
        "a start time other than 0"
    );
}

#[test]
fn over_temperature_discards_and_keeps_the_last_successful_time() {
    let mut i = initializing("hot");
    assert_eq!(i.set_integer(&[vr::LIMIT_ACTION], &[2]), Status::Ok);
    assert_eq!(
        i.set_real(&[vr::MAX_WIRE_TEMPERATURE], &[320.0]),
        Status::Ok
    );
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    let mut t = 0.0;
    let status = loop {
        let s = i.do_step(t, 0.5, false);
        if s != Status::Ok {
            break s;
        }
        t += 0.5;
    };
    assert_eq!(status, Status::Discard);
    assert_last(
        &i,
        Status::Discard,
        &["above max_wire_temperature = 320 K", "stays at t ="],
    );
    assert_eq!(i.messages().last().unwrap().category, "logStatusDiscard");
    assert_eq!(i.get_real_status(fmi2LastSuccessfulTime), Ok(t));
    // limit_action = discard: no smaller step cures a limit.
    assert_eq!(i.get_boolean_status(fmi2Terminated), Ok(true));
    assert!(i.get_real(&[vr::WIRE_TEMPERATURE]).unwrap()[0] <= 320.0);
    assert_eq!(
        i.do_step(t, 0.5, false),
        Status::Error,
        "StepFailed: no more steps"
    );
    assert_eq!(i.terminate(), Status::Error, "now in Error");
}

#[test]
fn status_queries() {
    let i = ready("status");
    assert_eq!(i.get_status(fmi2DoStepStatus), Err(Status::Discard));
    assert_last(
        &i,
        Status::Discard,
        &[
            "fmi2GetStatus: fmi2DoStepStatus is not available",
            "synchronously",
        ],
    );
    assert_eq!(i.get_status(fmi2PendingStatus), Err(Status::Discard));
    assert_eq!(
        i.get_integer_status(fmi2LastSuccessfulTime),
        Err(Status::Discard)
    );
    assert_eq!(i.get_string_status(fmi2PendingStatus), Err(Status::Discard));
    assert_eq!(i.get_real_status(fmi2Terminated), Err(Status::Discard));
    assert_eq!(i.get_boolean_status(fmi2Terminated), Ok(false));
    assert_eq!(i.get_real_status(fmi2LastSuccessfulTime), Ok(0.0));
    assert_eq!(i.get_status(17), Err(Status::Error));
    assert_last(&i, Status::Error, &["unknown fmi2StatusKind 17"]);
}

#[test]
fn derivative_orders_and_references() {
    let mut i = ready("orders");
    assert_eq!(
        i.set_real_input_derivatives(&[vr::VOLTAGE], &[2], &[1.0]),
        Status::Error
    );
    assert_last(
        &i,
        Status::Error,
        &["derivative order 2 of `voltage` is not supported"],
    );
    let mut i = ready("orders");
    assert_eq!(
        i.set_real_input_derivatives(&[vr::STRESS], &[1], &[1.0]),
        Status::Error
    );
    assert_last(&i, Status::Error, &["`stress` is not an input"]);
    let i = ready("orders");
    assert_eq!(
        i.get_real_output_derivatives(&[vr::STRESS], &[2]),
        Err(Status::Error)
    );
    assert_last(&i, Status::Error, &["maxOutputDerivativeOrder = 1"]);
    let i = ready("orders");
    assert_eq!(
        i.get_real_output_derivatives(&[vr::VOLTAGE], &[1]),
        Err(Status::Error)
    );
    assert_last(&i, Status::Error, &["`voltage` is not a Real output"]);
    let i = ready("orders");
    assert_eq!(
        i.directional_derivative(&[vr::WIRE_LENGTH], &[vr::VOLTAGE], &[1.0]),
        Err(Status::Error)
    );
    assert_last(
        &i,
        Status::Error,
        &["unknown `wire_length` is not a Real output"],
    );
    let i = ready("orders");
    assert_eq!(
        i.directional_derivative(&[vr::STRESS], &[vr::MUSCLE_FORCE], &[1.0]),
        Err(Status::Error)
    );
    assert_last(&i, Status::Error, &["known `muscle_force` is not an input"]);
}

#[test]
fn a_refused_set_real_changes_nothing() {
    // All or nothing: a bad value anywhere in the list, or a load step with
    // no mechanical equilibrium (±1 MN on 12 wires of 0.51 mm), leaves every
    // variable as it was (read in the Error state, where fmi2GetReal is
    // allowed): the voltage set before it in the same call too.
    let watched = [
        vr::VOLTAGE,
        vr::LOAD_FORCE,
        vr::STRESS,
        vr::WIRE_TEMPERATURE,
    ];
    for (load, message) in [
        (f64::NAN, "`load_force` must be finite"),
        (-1e6, "no mechanical equilibrium"),
        (1e6, "no mechanical equilibrium"),
    ] {
        let mut i = ready("atomic");
        run(&mut i, 0.0, 0.1, 20, 7.0);
        let before = i.get_real(&watched).unwrap();
        let status = i.set_real(&[vr::VOLTAGE, vr::LOAD_FORCE], &[5.0, load]);
        assert_eq!(status, Status::Error, "load {load}");
        assert_last(&i, Status::Error, &[message]);
        let after = i.get_real(&watched).unwrap();
        assert_eq!(bits(&after), bits(&before), "load {load}");
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn huge_numbers_in_messages_are_in_scientific_notation() {
    let mut i = ready("huge");
    assert_eq!(i.do_step(0.0, 1e300, false), Status::Discard);
    assert_last(
        &i,
        Status::Discard,
        &["the step from t = 0 s to 1e300 s failed", "stopped at t = "],
    );
    let text = i.last_message().unwrap_or_default();
    assert!(!text.contains("0000000000"), "{text}");
}

#[test]
fn an_unphysical_ambient_at_initialization_is_called_an_input() {
    let mut i = initializing("cold");
    assert_eq!(i.set_real(&[vr::AMBIENT_TEMPERATURE], &[-5.0]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    let text = i.last_message().unwrap_or_default();
    assert!(text.contains("input `ambient_temperature`"), "{text}");
    assert!(!text.contains("parameter `ambient_temperature`"), "{text}");
}
