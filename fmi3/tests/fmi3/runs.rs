//! The 3.0 FMU computes what the 2.0 one does: the paper's 7 V protocol in
//! Co-Simulation, every Real output bit for bit at every communication
//! point; Model Exchange's states, derivatives and event indicators bit
//! for bit at the same point.

use crate::support::Fmu;
use sma_actuator::fmi2::ffi as two;
use sma_actuator::fmi2::types::*;
use sma_actuator_fmi3::ffi::*;
use sma_actuator_fmi3::types::*;
use sma_instance::variables::{vr, GUID, REAL_OUTPUTS};
use std::ffi::CString;
use std::ptr;

unsafe extern "C" fn quiet(
    _: fmi2ComponentEnvironment,
    _: fmi2String,
    _: fmi2Status,
    _: fmi2String,
    _: fmi2String,
) {
}

/// An initialized 2.0 instance of `fmu_type`.
fn fmi2(fmu_type: fmi2Type) -> fmi2Component {
    let functions = fmi2CallbackFunctions {
        logger: fmi2_importer::variadic_logger(quiet),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    let guid = CString::new(GUID).unwrap();
    unsafe {
        let c = two::fmi2Instantiate(
            c"two".as_ptr(),
            fmu_type,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(two::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(two::fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(two::fmi2ExitInitializationMode(c), fmi2OK);
        c
    }
}

/// The paper's pulses: 7 V from 0 to 10 s and from 25 to 35 s.
fn voltage(t: f64) -> f64 {
    if (0.0..10.0).contains(&t) || (25.0..35.0).contains(&t) {
        7.0
    } else {
        0.0
    }
}

#[test]
fn the_paper_protocol_in_co_simulation_is_the_2_0_run_bit_for_bit() {
    let three = Fmu::co_simulation("runs-cs").initialized();
    let c = fmi2(fmi2CoSimulation);
    let h = 0.05;
    let mut compared = 0;
    for k in 0..1000 {
        let t = k as f64 * h;
        let u = voltage(t);
        assert_eq!(three.set(vr::VOLTAGE, u), fmi3OK);
        let (status, early, last) = three.step(t, h);
        assert_eq!((status, early), (fmi3OK, false), "t = {t}");
        let mut a = [0.0; REAL_OUTPUTS.len()];
        unsafe {
            assert_eq!(two::fmi2SetReal(c, &vr::VOLTAGE, 1, &u), fmi2OK);
            assert_eq!(two::fmi2DoStep(c, t, h, 1), fmi2OK);
            assert_eq!(
                two::fmi2GetReal(c, REAL_OUTPUTS.as_ptr(), a.len(), a.as_mut_ptr()),
                fmi2OK
            );
        }
        let b = three.get(&REAL_OUTPUTS).unwrap();
        let mut time = 0.0;
        unsafe { two::fmi2GetReal(c, &vr::TIME, 1, &mut time) };
        assert_eq!(
            last.to_bits(),
            time.to_bits(),
            "lastSuccessfulTime is the 2.0 time"
        );
        assert_eq!(
            a.map(f64::to_bits).to_vec(),
            b.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            "t = {}",
            t + h
        );
        compared += a.len();
    }
    let peak = three.get(&[vr::WIRE_TEMPERATURE]).unwrap()[0];
    assert!(peak > 298.0, "the run did heat");
    assert_eq!(compared, 12_000);
    unsafe { two::fmi2FreeInstance(c) };
}

#[test]
fn model_exchange_sees_the_2_0_states_derivatives_and_indicators() {
    let three = Fmu::model_exchange("runs-me").initialized();
    let c = fmi2(fmi2ModelExchange);
    assert_eq!(three.set(vr::VOLTAGE, 7.0), fmi3OK);
    let (mut x2, mut dx2, mut z2) = ([0.0; 4], [0.0; 4], [0.0; 5]);
    let (mut x3, mut dx3, mut z3) = ([0.0; 4], [0.0; 4], [0.0; 5]);
    unsafe {
        assert_eq!(two::fmi2SetReal(c, &vr::VOLTAGE, 1, &7.0), fmi2OK);
        assert_eq!(two::fmi2GetContinuousStates(c, x2.as_mut_ptr(), 4), fmi2OK);
        assert_eq!(two::fmi2GetDerivatives(c, dx2.as_mut_ptr(), 4), fmi2OK);
        assert_eq!(two::fmi2GetEventIndicators(c, z2.as_mut_ptr(), 5), fmi2OK);
        assert_eq!(
            fmi3GetContinuousStates(three.handle, x3.as_mut_ptr(), 4),
            fmi3OK
        );
        assert_eq!(
            fmi3GetContinuousStateDerivatives(three.handle, dx3.as_mut_ptr(), 4),
            fmi3OK
        );
        assert_eq!(
            fmi3GetEventIndicators(three.handle, z3.as_mut_ptr(), 5),
            fmi3OK
        );
        two::fmi2FreeInstance(c);
    }
    assert_eq!((x2, dx2, z2), (x3, dx3, z3));
    assert!(dx3[0] > 0.0, "heating at 7 V");
    // The indicators that are 3.0 variables read the same values.
    let own = three.get(&[60, 61, 62]).unwrap();
    assert_eq!(own, [z3[0], z3[1], z3[3]]);
    // Mixed with other variables in one call: each in its place.
    let force = three.get(&[vr::MUSCLE_FORCE]).unwrap()[0];
    let mixed = three.get(&[vr::MUSCLE_FORCE, 62, vr::TIME, 60]).unwrap();
    assert_eq!(mixed, [force, z3[3], 0.0, z3[0]]);
}
