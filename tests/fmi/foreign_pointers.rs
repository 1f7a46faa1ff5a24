//! NULL, foreign and freed pointers passed to every exported function that
//! takes a component or an FMU state: fmi2Error (fmi2FreeInstance: the
//! no-op the standard requires), nothing logged where there is no instance,
//! nothing changed, and no dereference. The last is what valgrind sees:
//! `scripts/memcheck.sh` runs this file under memcheck, where a read of the
//! freed heap block below is an "invalid read" error.
//!
//! The functions are called as this crate's Rust items (the same code the
//! cdylib exports), so the test binary alone holds everything valgrind
//! needs to see.

use sma_actuator::fmi2::ffi::*;
use sma_actuator::fmi2::machine::Call as FmiCall;
use sma_actuator::fmi2::types::*;
use sma_actuator::fmi2::variables::{vr, GUID};
use std::collections::BTreeSet;
use std::ffi::{CStr, CString};
use std::ptr;
use std::sync::Mutex;

/// Log lines by instance name (the tests run in parallel).
static LOG: Mutex<Vec<(String, fmi2Status, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn record(
    _: fmi2ComponentEnvironment,
    name: fmi2String,
    status: fmi2Status,
    _: fmi2String,
    message: fmi2String,
) {
    let text = |p| CStr::from_ptr(p).to_string_lossy().into_owned();
    LOG.lock()
        .unwrap()
        .push((text(name), status, text(message)));
}

fn lines_of(name: &str) -> usize {
    LOG.lock().unwrap().iter().filter(|l| l.0 == name).count()
}

fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: fmi2_importer::variadic_logger(record),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    }
}

/// An instance named `name` in StepComplete.
fn ready(name: &str, functions: &fmi2CallbackFunctions) -> fmi2Component {
    let (name, guid) = (CString::new(name).unwrap(), CString::new(GUID).unwrap());
    unsafe {
        let c = fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            functions,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        c
    }
}

/// Pointers that are not a live component or state of this FMU.
struct Bad {
    /// A heap block that has been freed: valgrind reports any read of it.
    freed_heap: *mut libc::c_void,
    /// Live memory that is not ours: zeros, and words of every bit pattern.
    zeros: Vec<u64>,
    words: Vec<u64>,
    /// A component and an FMU state that were freed.
    freed_component: fmi2Component,
    freed_state: fmi2FMUstate,
}

impl Bad {
    fn new(functions: &fmi2CallbackFunctions) -> Self {
        let block = Box::into_raw(Box::new([0x5a5a_5a5a_5a5a_5a5a_u64; 64]));
        // SAFETY: freed right away on purpose; only its address is kept.
        unsafe { drop(Box::from_raw(block)) };
        let c = ready("bad-source", functions);
        let mut state = ptr::null_mut();
        unsafe {
            assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2OK);
            let mut gone = state;
            assert_eq!(fmi2FreeFMUstate(c, &mut gone), fmi2OK);
            fmi2FreeInstance(c);
        }
        let words = (0..64u64)
            .map(|k| k.wrapping_mul(0x9e37_79b9_7f4a_7c15))
            .collect();
        Self {
            freed_heap: block.cast(),
            zeros: vec![0; 64],
            words,
            freed_component: c,
            freed_state: state,
        }
    }

    /// Every bad pointer, named; `live_other` is a live handle of the
    /// other kind (a state passed as a component or the reverse).
    fn all(&mut self, live_other: *mut libc::c_void) -> Vec<(&'static str, *mut libc::c_void)> {
        vec![
            ("freed heap block", self.freed_heap),
            ("foreign zeroed memory", self.zeros.as_mut_ptr().cast()),
            ("foreign patterned memory", self.words.as_mut_ptr().cast()),
            ("freed component", self.freed_component),
            ("freed FMU state", self.freed_state),
            ("the other kind of handle", live_other),
            (
                "misaligned",
                (self.freed_component as usize + 1) as *mut libc::c_void,
            ),
        ]
    }
}

/// Every exported function that takes a component (both interfaces), called on `c` with
/// otherwise valid arguments; the status of each (fmi2FreeInstance: OK).
unsafe fn every_function(c: fmi2Component, state: fmi2FMUstate) -> Vec<(&'static str, fmi2Status)> {
    let vrs = [vr::WIRE_TEMPERATURE];
    let (mut real, mut int, mut boolean, mut string) = ([0.0], [0], [0], [ptr::null()]);
    let (order, one, cat) = ([1], [1.0], [c"logAll".as_ptr()]);
    let (mut slot, mut size, mut bytes) = (state, 0usize, [0 as fmi2Byte; 16]);
    let mut out_state: fmi2FMUstate = ptr::null_mut();
    let (mut status, mut t) = (fmi2OK, 0.0);
    let mut flag = 0;
    let mut info: fmi2EventInfo = std::mem::zeroed();
    let bytes_in = bytes.as_ptr();
    let r = vrs.as_ptr();
    let mut out = vec![
        (
            "fmi2SetDebugLogging",
            fmi2SetDebugLogging(c, 1, 1, cat.as_ptr()),
        ),
        (
            "fmi2SetupExperiment",
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
        ),
        (
            "fmi2EnterInitializationMode",
            fmi2EnterInitializationMode(c),
        ),
        ("fmi2ExitInitializationMode", fmi2ExitInitializationMode(c)),
        ("fmi2Terminate", fmi2Terminate(c)),
        ("fmi2Reset", fmi2Reset(c)),
        ("fmi2GetReal", fmi2GetReal(c, r, 1, real.as_mut_ptr())),
        ("fmi2GetInteger", fmi2GetInteger(c, r, 1, int.as_mut_ptr())),
        (
            "fmi2GetBoolean",
            fmi2GetBoolean(c, r, 1, boolean.as_mut_ptr()),
        ),
        ("fmi2GetString", fmi2GetString(c, r, 1, string.as_mut_ptr())),
        ("fmi2SetReal", fmi2SetReal(c, r, 1, one.as_ptr())),
        ("fmi2SetInteger", fmi2SetInteger(c, r, 1, int.as_ptr())),
        ("fmi2SetBoolean", fmi2SetBoolean(c, r, 1, boolean.as_ptr())),
        ("fmi2SetString", fmi2SetString(c, r, 1, string.as_ptr())),
        ("fmi2GetFMUstate", fmi2GetFMUstate(c, &mut out_state)),
        ("fmi2SetFMUstate", fmi2SetFMUstate(c, state)),
        (
            "fmi2SerializedFMUstateSize",
            fmi2SerializedFMUstateSize(c, state, &mut size),
        ),
        (
            "fmi2SerializeFMUstate",
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), 16),
        ),
        (
            "fmi2DeSerializeFMUstate",
            fmi2DeSerializeFMUstate(c, bytes_in, 16, &mut out_state),
        ),
        ("fmi2FreeFMUstate", fmi2FreeFMUstate(c, &mut slot)),
        (
            "fmi2GetDirectionalDerivative",
            fmi2GetDirectionalDerivative(c, r, 1, r, 1, one.as_ptr(), real.as_mut_ptr()),
        ),
        (
            "fmi2SetRealInputDerivatives",
            fmi2SetRealInputDerivatives(c, r, 1, order.as_ptr(), one.as_ptr()),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            fmi2GetRealOutputDerivatives(c, r, 1, order.as_ptr(), real.as_mut_ptr()),
        ),
        ("fmi2DoStep", fmi2DoStep(c, 0.0, 0.01, 0)),
        ("fmi2CancelStep", fmi2CancelStep(c)),
        (
            "fmi2GetStatus",
            fmi2GetStatus(c, fmi2DoStepStatus, &mut status),
        ),
        (
            "fmi2GetRealStatus",
            fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut t),
        ),
        (
            "fmi2GetIntegerStatus",
            fmi2GetIntegerStatus(c, fmi2DoStepStatus, &mut int[0]),
        ),
        (
            "fmi2GetBooleanStatus",
            fmi2GetBooleanStatus(c, fmi2Terminated, &mut boolean[0]),
        ),
        (
            "fmi2GetStringStatus",
            fmi2GetStringStatus(c, fmi2PendingStatus, &mut string[0]),
        ),
        ("fmi2SetTime", fmi2SetTime(c, 0.0)),
        (
            "fmi2SetContinuousStates",
            fmi2SetContinuousStates(c, one.as_ptr(), 1),
        ),
        (
            "fmi2GetDerivatives",
            fmi2GetDerivatives(c, real.as_mut_ptr(), 1),
        ),
        (
            "fmi2GetEventIndicators",
            fmi2GetEventIndicators(c, real.as_mut_ptr(), 1),
        ),
        (
            "fmi2GetContinuousStates",
            fmi2GetContinuousStates(c, real.as_mut_ptr(), 1),
        ),
        (
            "fmi2GetNominalsOfContinuousStates",
            fmi2GetNominalsOfContinuousStates(c, real.as_mut_ptr(), 1),
        ),
        ("fmi2EnterEventMode", fmi2EnterEventMode(c)),
        ("fmi2NewDiscreteStates", fmi2NewDiscreteStates(c, &mut info)),
        (
            "fmi2EnterContinuousTimeMode",
            fmi2EnterContinuousTimeMode(c),
        ),
        (
            "fmi2CompletedIntegratorStep",
            fmi2CompletedIntegratorStep(c, 1, &mut boolean[0], &mut flag),
        ),
    ];
    assert!(out_state.is_null(), "no state made for a bad component");
    assert_eq!(slot, state, "the slot is left alone");
    fmi2FreeInstance(c);
    out.push(("fmi2FreeInstance", fmi2OK));
    out
}

#[test]
fn every_function_taking_a_component_rejects_null_foreign_and_freed_ones() {
    let functions = callbacks();
    let mut bad = Bad::new(&functions);
    let live = ready("bystander", &functions);
    let mut live_state = ptr::null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(live, &mut live_state), fmi2OK) };
    let lines = lines_of("bystander");
    let mut pointers = bad.all(live_state);
    pointers.push(("NULL", ptr::null_mut()));
    for (what, c) in pointers {
        let statuses = unsafe { every_function(c, live_state) };
        let names: BTreeSet<&str> = statuses.iter().map(|s| s.0).collect();
        let table: BTreeSet<&str> = FmiCall::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(
            names, table,
            "every function of the table that takes a component"
        );
        for (name, status) in statuses {
            assert_eq!(
                status,
                if name == "fmi2FreeInstance" {
                    fmi2OK
                } else {
                    fmi2Error
                },
                "{name} with a {what} component"
            );
        }
    }
    // The live instance and its state are untouched by all of it.
    assert_eq!(
        lines_of("bystander"),
        lines,
        "nothing logged to a bystander"
    );
    unsafe {
        assert_eq!(fmi2SetFMUstate(live, live_state), fmi2OK);
        assert_eq!(fmi2DoStep(live, 0.0, 0.01, 0), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(live, &mut live_state), fmi2OK);
        fmi2FreeInstance(live);
    }
}

/// Runs `call` with a fresh instance in StepComplete and the bad state `s`;
/// the status, and the instance's last log line.
fn with_bad_state(
    functions: &fmi2CallbackFunctions,
    name: &str,
    call: impl FnOnce(fmi2Component) -> fmi2Status,
) -> (fmi2Status, String) {
    let c = ready(name, functions);
    let status = call(c);
    unsafe { fmi2FreeInstance(c) };
    let log = LOG.lock().unwrap();
    let last = log.iter().rev().find(|l| l.0 == name && l.1 != fmi2OK);
    (status, last.map(|l| l.2.clone()).unwrap_or_default())
}

/// A call on a component, with the bad state captured.
type Call<'a> = Box<dyn FnOnce(fmi2Component) -> fmi2Status + 'a>;
/// A call on a component with a state slot.
type SlotCall = Box<dyn FnOnce(fmi2Component, &mut fmi2FMUstate) -> fmi2Status>;

#[test]
fn every_function_taking_an_fmu_state_rejects_null_foreign_and_freed_ones() {
    let functions = callbacks();
    let mut bad = Bad::new(&functions);
    let live = ready("state-source", &functions);
    let mut bytes = Vec::new();
    unsafe {
        let mut s = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(live, &mut s), fmi2OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(live, s, &mut size), fmi2OK);
        bytes.resize(size, 0);
        assert_eq!(
            fmi2SerializeFMUstate(live, s, bytes.as_mut_ptr(), size),
            fmi2OK
        );
        assert_eq!(fmi2FreeFMUstate(live, &mut s), fmi2OK);
    }
    let mut pointers = bad.all(live);
    pointers.push(("NULL", ptr::null_mut()));
    for (k, (what, s)) in pointers.into_iter().enumerate() {
        let null = s.is_null();
        let name = |f: &str| format!("{f}-{k}");
        let mut buffer = vec![0 as fmi2Byte; bytes.len()];
        let (b, n) = (bytes.as_ptr().cast::<fmi2Byte>(), bytes.len());
        let mut size = 0;
        let cases: Vec<(&str, Call<'_>)> = vec![
            (
                "fmi2SetFMUstate",
                Box::new(|c| unsafe { fmi2SetFMUstate(c, s) }),
            ),
            (
                "fmi2SerializedFMUstateSize",
                Box::new(|c| unsafe { fmi2SerializedFMUstateSize(c, s, &mut size) }),
            ),
            (
                "fmi2SerializeFMUstate",
                Box::new(|c| unsafe { fmi2SerializeFMUstate(c, s, buffer.as_mut_ptr(), n) }),
            ),
        ];
        for (f, call) in cases {
            let (status, message) = with_bad_state(&functions, &name(f), call);
            assert_eq!(status, fmi2Error, "{f} with a {what} state");
            let expected = if null {
                "the FMU state is NULL"
            } else {
                "not a live FMU state of this FMU"
            };
            assert!(
                message.contains(expected),
                "{f} with a {what} state: {message}"
            );
        }
        // The three that take a slot: NULL there means "make a new one"
        // (fmi2GetFMUstate, fmi2DeSerializeFMUstate) or "nothing to free".
        let reuse: Vec<(&str, SlotCall)> = vec![
            (
                "fmi2GetFMUstate",
                Box::new(|c, slot| unsafe { fmi2GetFMUstate(c, slot) }),
            ),
            (
                "fmi2DeSerializeFMUstate",
                Box::new(move |c, slot| unsafe { fmi2DeSerializeFMUstate(c, b, n, slot) }),
            ),
            (
                "fmi2FreeFMUstate",
                Box::new(|c, slot| unsafe { fmi2FreeFMUstate(c, slot) }),
            ),
        ];
        for (f, call) in reuse {
            let mut slot = s;
            let (status, message) = with_bad_state(&functions, &name(f), |c| call(c, &mut slot));
            if null {
                assert_eq!(status, fmi2OK, "{f} with a NULL slot");
            } else {
                assert_eq!(status, fmi2Error, "{f} with a {what} state to reuse");
                assert!(
                    message.contains("not a live FMU state of this FMU"),
                    "{f}: {message}"
                );
                assert_eq!(slot, s, "{f} left the slot alone");
            }
        }
    }
    unsafe { fmi2FreeInstance(live) };
}

#[test]
fn a_freed_instance_is_told_apart_from_one_at_the_same_address() {
    let functions = callbacks();
    let old = ready("old", &functions);
    unsafe { fmi2FreeInstance(old) };
    // Many instances, so the allocator hands the old memory out again.
    let new: Vec<fmi2Component> = (0..32).map(|_| ready("new", &functions)).collect();
    assert!(
        !new.contains(&old),
        "a freed handle is never handed out again"
    );
    unsafe {
        assert_eq!(fmi2DoStep(old, 0.0, 0.01, 0), fmi2Error);
        for c in new {
            assert_eq!(
                fmi2DoStep(c, 0.0, 0.01, 0),
                fmi2OK,
                "the new ones are unaffected"
            );
            fmi2FreeInstance(c);
        }
        fmi2FreeInstance(old);
    }
}
