//! Bad arguments to the FMI 3.0 functions: fmi3Error (NULL for an
//! instantiation) and a message saying which rule the call broke; nothing
//! changed by a refused call.

use crate::support::{environment, messages, record, Fmu};
use sma_actuator_fmi3::ffi::*;
use sma_actuator_fmi3::types::*;
use sma_actuator_fmi3::INSTANTIATION_TOKEN;
use sma_instance::variables::vr;
use std::ffi::CString;
use std::ptr;

/// fmi3InstantiateCoSimulation with the given token, name, event mode and
/// intermediate variables; the instance, if any, and the last message.
fn instantiate_cs(
    name: &str,
    token: &str,
    event_mode: bool,
    intermediate: usize,
) -> (fmi3Instance, String) {
    let (n, t) = (CString::new(name).unwrap(), CString::new(token).unwrap());
    let vrs = [1u32; 2];
    let handle = unsafe {
        fmi3InstantiateCoSimulation(
            n.as_ptr(),
            t.as_ptr(),
            ptr::null(),
            fmi3False,
            fmi3False,
            u8::from(event_mode),
            fmi3False,
            vrs.as_ptr(),
            intermediate,
            environment(name),
            Some(record),
            None,
        )
    };
    let last = messages(name).pop().map(|m| m.1).unwrap_or_default();
    (handle, last)
}

#[test]
fn instantiation_refuses_what_this_fmu_cannot_be() {
    let (h, m) = instantiate_cs("bad-token", "{not-ours}", false, 0);
    assert!(h.is_null());
    assert!(
        m.contains("instantiationToken {not-ours} is not this FMU's instantiationToken"),
        "{m}"
    );
    let (h, m) = instantiate_cs("bad-intermediate", INSTANTIATION_TOKEN, false, 2);
    assert!(h.is_null());
    assert!(m.contains("2 requiredIntermediateVariables"), "{m}");
    let (h, m) = instantiate_cs("", INSTANTIATION_TOKEN, false, 0);
    assert!(h.is_null());
    assert_eq!(m, "fmi3Instantiate: the instance name is NULL or empty");
    let token = CString::new(INSTANTIATION_TOKEN).unwrap();
    let se = unsafe {
        fmi3InstantiateScheduledExecution(
            c"bad-se".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            0,
            0,
            environment("bad-se"),
            Some(record),
            None,
            None,
            None,
        )
    };
    assert!(se.is_null());
    let (status, m) = messages("bad-se").pop().unwrap();
    assert_eq!(status, fmi3Error);
    assert!(m.contains("no Scheduled Execution"), "{m}");
}

#[test]
fn event_mode_only_where_the_importer_said_it_uses_it() {
    let f = Fmu::co_simulation("no-event-mode").initialized();
    assert_eq!(unsafe { fmi3EnterEventMode(f.handle) }, fmi3Error);
    let (_, m) = f.last_message().unwrap();
    assert!(m.contains("eventModeUsed = false at instantiation"), "{m}");
    let (h, _) = instantiate_cs("event-mode", INSTANTIATION_TOKEN, true, 0);
    assert!(!h.is_null(), "hasEventMode = true");
    unsafe { fmi3FreeInstance(h) };
}

#[test]
fn no_logger_is_allowed_in_3_0() {
    let token = CString::new(INSTANTIATION_TOKEN).unwrap();
    unsafe {
        let h = fmi3InstantiateModelExchange(
            c"silent".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            0,
            1,
            ptr::null_mut(),
            None,
        );
        assert!(!h.is_null(), "logMessage = NULL is allowed");
        assert_eq!(
            fmi3GetFloat64(h, &9999, 1, &mut 0.0, 1),
            fmi3Error,
            "refused, silently"
        );
        fmi3FreeInstance(h);
    }
}

#[test]
fn counts_and_null_arrays_are_checked() {
    let f = Fmu::co_simulation("bad-counts").initialized();
    let mut out = [0.0; 2];
    let s = unsafe { fmi3GetFloat64(f.handle, [10, 12].as_ptr(), 2, out.as_mut_ptr(), 1) };
    assert_eq!(s, fmi3Error);
    let (_, m) = f.last_message().unwrap();
    assert!(
        m.starts_with("fmi3GetFloat64: nValues = 1 for 2 value references"),
        "{m}"
    );
    let f = Fmu::co_simulation("bad-null").initialized();
    let s = unsafe { fmi3GetFloat64(f.handle, [10].as_ptr(), 1, ptr::null_mut(), 1) };
    assert_eq!(s, fmi3Error);
    assert_eq!(
        f.last_message().unwrap().1,
        "fmi3GetFloat64: values[] is NULL"
    );
    let f = Fmu::co_simulation("bad-step-out").initialized();
    let s = unsafe {
        fmi3DoStep(
            f.handle,
            0.0,
            0.1,
            0,
            ptr::null_mut(),
            &mut 0,
            &mut 0,
            &mut 0.0,
        )
    };
    assert_eq!(s, fmi3Error);
    assert_eq!(
        f.last_message().unwrap().1,
        "fmi3DoStep: eventHandlingNeeded is NULL"
    );
    let f = Fmu::co_simulation("bad-seed").initialized();
    let s = unsafe { fmi3GetDirectionalDerivative(f.handle, &10, 1, &1, 1, &1.0, 2, &mut 0.0, 1) };
    assert_eq!(s, fmi3Error);
    assert!(f
        .last_message()
        .unwrap()
        .1
        .contains("nSeed = 2 (needed: 1)"));
}

#[test]
fn types_without_variables_name_the_type_in_3_0_words() {
    let f = Fmu::co_simulation("bad-type").initialized();
    let mut b = 0u8;
    assert_eq!(
        unsafe { fmi3GetBoolean(f.handle, &10, 1, &mut b, 1) },
        fmi3Error
    );
    let (_, m) = f.last_message().unwrap();
    assert!(m.contains("is a Float64, not a Boolean"), "{m}");
    let f = Fmu::co_simulation("bad-int").initialized();
    assert_eq!(
        unsafe { fmi3GetInt8(f.handle, &127, 1, &mut 0, 1) },
        fmi3Error
    );
    let (_, m) = f.last_message().unwrap();
    assert!(m.contains("is an Int32, not a Int8"), "{m}");
    let f = Fmu::co_simulation("bad-clock").initialized();
    assert_eq!(
        unsafe { fmi3GetClock(f.handle, ptr::null(), 0, ptr::null_mut()) },
        fmi3OK,
        "an empty list"
    );
    assert_eq!(unsafe { fmi3EnterConfigurationMode(f.handle) }, fmi3Error);
    assert!(f
        .last_message()
        .unwrap()
        .1
        .contains("no structural parameters"));
}

#[test]
fn an_error_leaves_the_instance_in_terminated_where_reset_recovers() {
    let f = Fmu::co_simulation("bad-recover").initialized();
    assert_eq!(f.get(&[9999]), Err(fmi3Error));
    assert_eq!(f.step(0.0, 0.1).0, fmi3Error, "no step after an error");
    assert!(f.get(&[12]).is_ok(), "values may be read in Terminated");
    assert_eq!(unsafe { fmi3Reset(f.handle) }, fmi3OK);
    let f = f.initialized();
    assert_eq!(f.step(0.0, 0.1).0, fmi3OK);
}

#[test]
fn the_adjoint_is_the_transposed_directional_derivative() {
    let f = Fmu::co_simulation("adjoint").initialized();
    assert_eq!(f.set(1, 7.0), fmi3OK);
    assert_eq!(f.step(0.0, 1.0).0, fmi3OK);
    let (unknowns, knowns) = (
        [vr::MUSCLE_FORCE, vr::CURRENT],
        [vr::VOLTAGE, vr::LOAD_FORCE],
    );
    let mut jacobian = [[0.0; 2]; 2];
    for (j, known) in knowns.iter().enumerate() {
        let mut column = [0.0; 2];
        let s = unsafe {
            fmi3GetDirectionalDerivative(
                f.handle,
                unknowns.as_ptr(),
                2,
                known,
                1,
                &1.0,
                1,
                column.as_mut_ptr(),
                2,
            )
        };
        assert_eq!(s, fmi3OK, "{:?}", f.last_message());
        (jacobian[0][j], jacobian[1][j]) = (column[0], column[1]);
    }
    let (seed, mut adjoint) = ([0.25, -2.0], [0.0; 2]);
    let s = unsafe {
        fmi3GetAdjointDerivative(
            f.handle,
            unknowns.as_ptr(),
            2,
            knowns.as_ptr(),
            2,
            seed.as_ptr(),
            2,
            adjoint.as_mut_ptr(),
            2,
        )
    };
    assert_eq!(s, fmi3OK, "{:?}", f.last_message());
    for j in 0..2 {
        let expected = seed[0] * jacobian[0][j] + seed[1] * jacobian[1][j];
        assert_eq!(adjoint[j], expected);
    }
    assert!(jacobian.iter().flatten().any(|v| *v != 0.0), "{jacobian:?}");
}

#[test]
fn a_2_0_fmu_state_is_not_a_3_0_one() {
    let f = Fmu::co_simulation("state-versions").initialized();
    let mut state = ptr::null_mut();
    let mut size = 0;
    let bytes = unsafe {
        assert_eq!(fmi3GetFMUState(f.handle, &mut state), fmi3OK);
        assert_eq!(
            fmi3SerializedFMUStateSize(f.handle, state, &mut size),
            fmi3OK
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3SerializeFMUState(f.handle, state, bytes.as_mut_ptr(), size),
            fmi3OK
        );
        assert_eq!(fmi3FreeFMUState(f.handle, &mut state), fmi3OK);
        bytes
    };
    assert_eq!(&bytes[..8], b"SMAFMU3\0");
    let mut relabelled = bytes.clone();
    relabelled[..8].copy_from_slice(&sma_instance::fmu_state::MAGIC);
    let mut out = ptr::null_mut();
    let s = unsafe {
        fmi3DeserializeFMUState(f.handle, relabelled.as_ptr(), relabelled.len(), &mut out)
    };
    assert_eq!(s, fmi3Error);
    assert!(f.last_message().unwrap().1.contains("bad magic"));
}
