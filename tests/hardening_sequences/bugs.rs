//! What the fuzzer found, as plain tests.

use crate::harness::spec_of;
use crate::support::{self, OUTPUTS};
use sma_actuator::fmi2::variables::{vr, VARIABLES};

/// Found by the fuzzer (sequence 47225 of the default seed, Co-Simulation only:
/// SMA_FUZZ_INTERFACE=cs; `wire_length`
/// = 1.8e308 in Initialization Mode, then fmi2GetReal(current) = NaN with
/// fmi2OK). Every Real parameter in turn set to extreme finite values:
/// an fmi2OK fmi2GetReal of the outputs and locals, in Initialization Mode
/// and after fmi2ExitInitializationMode, must be finite (else the set,
/// the get or the exit must fail with a message).
#[test]
fn extreme_finite_parameters_never_give_non_finite_outputs_with_ok() {
    use fmi2_importer::Status;
    use support::initializing;
    let observed: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.type_name == "Real" && matches!(v.causality, "output" | "local"))
        .map(|v| v.value_reference)
        .collect();
    let name = |vr: u32| spec_of(vr).map_or("?", |s| s.name);
    let mut bad = Vec::new();
    for p in VARIABLES
        .iter()
        .filter(|v| v.type_name == "Real" && v.causality == "parameter")
    {
        for value in [f64::MAX, -f64::MAX, 1e300, -1e300, 5e-324, 1e-300] {
            let mut i = initializing("extreme");
            if i.set_real(&[p.value_reference], &[value]) != Status::Ok {
                continue;
            }
            for (when, ok) in [("in Initialization Mode", true), ("after exit", false)] {
                if !ok && i.exit_initialization_mode() != Status::Ok {
                    break;
                }
                if let Ok(v) = i.get_real(&observed) {
                    let nonfinite: Vec<String> = v
                        .iter()
                        .zip(&observed)
                        .filter(|(x, _)| !x.is_finite())
                        .map(|(x, &vr)| format!("{} = {x}", name(vr)))
                        .collect();
                    if !nonfinite.is_empty() {
                        bad.push(format!(
                            "{} = {value:e} {when}: {}",
                            p.name,
                            nonfinite.join(", ")
                        ));
                    }
                }
            }
        }
    }
    assert!(bad.is_empty(), "{} cases:\n{}", bad.len(), bad.join("\n"));
}

/// Found by the fuzzer (sequence 94348 of the default seed, Co-Simulation only:
/// SMA_FUZZ_INTERFACE=cs): a finite but
/// huge seed in fmi2GetDirectionalDerivative overflows to -inf, returned
/// with fmi2OK.
#[test]
fn huge_directional_seed_never_gives_non_finite_with_ok() {
    use fmi2_importer::Status;
    let i = support::initializing("seed");
    match i.directional_derivative(&[vr::STRESS], &[vr::LOAD_FORCE], &[-f64::MAX]) {
        Ok(v) => assert!(v[0].is_finite(), "fmi2OK with dvUnknown = {}", v[0]),
        Err(s) => assert_ne!(s, Status::Fatal),
    }
}

/// Found by the fuzzer (sequence 72416 of the default seed, Co-Simulation only:
/// SMA_FUZZ_INTERFACE=cs): a finite but
/// huge input derivative is accepted, then fmi2GetRealOutputDerivatives
/// gives NaN with fmi2OK.
#[test]
fn huge_input_derivative_never_gives_non_finite_output_rates_with_ok() {
    use fmi2_importer::Status;
    let mut i = support::ready("rate");
    if i.set_real_input_derivatives(&[vr::LOAD_FORCE], &[1], &[f64::MAX]) != Status::Ok {
        return; // rejected: fine
    }
    match i.get_real_output_derivatives(&OUTPUTS, &[1; OUTPUTS.len()]) {
        Ok(v) => {
            let bad: Vec<String> = v
                .iter()
                .zip(OUTPUTS)
                .filter(|(x, _)| !x.is_finite())
                .map(|(x, vr)| format!("{} = {x}", spec_of(vr).map_or("?", |s| s.name)))
                .collect();
            assert!(bad.is_empty(), "fmi2OK with {}", bad.join(", "));
        }
        Err(s) => assert_ne!(s, Status::Fatal),
    }
}

/// Found for issue 12 (the fuzzer's fmi2Discard oracle, FMI 2.0.5 section
/// 2.1.3: fmi2Discard "is only possible if explicitly defined for the
/// corresponding function", and for Model Exchange those are the fmi2Set*
/// functions, fmi2SetContinuousStates, fmi2GetReal, fmi2GetDerivatives,
/// fmi2GetContinuousStates and fmi2GetEventIndicators): with
/// `limit_action` = discard, a state beyond a limit makes
/// fmi2CompletedIntegratorStep return fmi2Discard (and its message points
/// to fmi2GetBooleanStatus, a Co-Simulation function). Model Exchange has
/// terminateSimulation = fmi2True for that. Fixed by the ME limits:
/// fmi2CompletedIntegratorStep asks for an event (enterEventMode), whose
/// fmi2NewDiscreteStates reports the limit (fmi2Warning, terminateSimulation).
#[test]
fn completed_integrator_step_at_a_limit_never_discards() {
    use fmi2_importer::Status;
    let mut i = support::me_instance("limit");
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.set_integer(&[vr::LIMIT_ACTION], &[2]), Status::Ok);
    assert_eq!(
        i.set_real(&[vr::MAX_WIRE_TEMPERATURE], &[300.0]),
        Status::Ok
    );
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i.new_discrete_states().expect("initial event");
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    let nx = sma_actuator::fmi2::variables::STATES.len();
    let mut x = i.get_continuous_states(nx).unwrap();
    x[0] = 310.0; // above max_wire_temperature
    assert_eq!(i.set_continuous_states(&x), Status::Ok);
    let (enter, terminate) = match i.completed_integrator_step(true) {
        Ok(flags) => flags,
        Err(s) => panic!("{s:?}, not OK: {:?}", i.last_message()),
    };
    if terminate {
        return;
    }
    // Else the step asks for the event that reports the limit.
    assert!(
        enter,
        "a limit passed, limit_action = discard: no event asked for"
    );
    assert_eq!(i.enter_event_mode(), Status::Ok);
    let (status, info) = i.new_discrete_states_status();
    assert_eq!(status, Status::Warning, "{:?}", i.last_message());
    assert!(
        info.expect("fmi2Warning gives the event info")
            .terminate_simulation
    );
    assert_eq!(i.terminate(), Status::Ok);
}

/// Found for issue 12 (the standard's table, FMI 2.0.5 section 3.2.3,
/// footnote 5 of fmi2SetReal: in Continuous-Time Mode "for a variable with
/// causality = input and variability = continuous"): `load_force` is
/// declared such an input, but fmi2SetReal of it in Continuous-Time Mode is
/// an fmi2Error ("a load step belongs in Event Mode"). Fixed: the FMU
/// takes it there and has the step event take it up (tests/fmi/me_load.rs).
#[test]
fn a_continuous_input_is_settable_in_continuous_time_mode() {
    use fmi2_importer::Status;
    let spec = spec_of(vr::LOAD_FORCE).unwrap();
    let mut i = support::me_continuous("load");
    let s = i.set_real(&[vr::LOAD_FORCE], &[0.5]);
    assert!(
        s != Status::Error || spec.variability != "continuous",
        "load_force ({}, {}) refused in Continuous-Time Mode: {:?}",
        spec.causality,
        spec.variability,
        i.last_message()
    );
}
