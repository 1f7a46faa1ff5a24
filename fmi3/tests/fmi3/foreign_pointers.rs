//! NULL, foreign and freed handles passed to the FMI 3.0 functions that
//! take an instance or an FMU state: fmi3Error (fmi3FreeInstance: the no-op
//! the standard requires), nothing changed, and no dereference (what
//! valgrind checks when scripts/memcheck.sh runs this binary).

use crate::support::Fmu;
use sma_actuator_fmi3::ffi::*;
use sma_actuator_fmi3::types::*;
use std::ptr;

/// Live memory that is not ours (never written: the FMU must not touch it).
static WORDS: [u64; 16] = [0x5AC7_0000_0000_0010; 16];

/// Handles that are not a live instance of this FMU.
fn bad_handles() -> Vec<fmi3Instance> {
    let freed = Fmu::co_simulation("fp-freed");
    let handle = freed.handle;
    drop(freed);
    let freed_heap = Box::into_raw(Box::new([0u64; 8])).cast::<libc::c_void>();
    // SAFETY: freed at once: only its address is used, never dereferenced.
    unsafe { drop(Box::from_raw(freed_heap.cast::<[u64; 8]>())) };
    let live_memory = ptr::addr_of!(WORDS).cast_mut().cast();
    vec![
        ptr::null_mut(),
        handle,
        freed_heap,
        live_memory,
        16 as fmi3Instance,
    ]
}

#[test]
fn every_call_refuses_a_handle_that_is_not_a_live_instance() {
    for h in bad_handles() {
        let mut v = 0.0;
        let mut s = ptr::null_mut();
        let (mut a, mut b, mut c, mut d) = (0u8, 0u8, 0u8, 0.0);
        unsafe {
            assert_eq!(fmi3GetFloat64(h, &10, 1, &mut v, 1), fmi3Error);
            assert_eq!(fmi3SetFloat64(h, &1, 1, &7.0, 1), fmi3Error);
            assert_eq!(
                fmi3EnterInitializationMode(h, 0, 0.0, 0.0, 0, 0.0),
                fmi3Error
            );
            assert_eq!(
                fmi3DoStep(h, 0.0, 0.1, 0, &mut a, &mut b, &mut c, &mut d),
                fmi3Error
            );
            assert_eq!(fmi3GetFMUState(h, &mut s), fmi3Error);
            assert_eq!(fmi3SetTime(h, 0.0), fmi3Error);
            assert_eq!(fmi3Terminate(h), fmi3Error);
            assert_eq!(fmi3Reset(h), fmi3Error);
            assert_eq!(fmi3SetDebugLogging(h, 1, 0, ptr::null()), fmi3Error);
            assert_eq!(fmi3ActivateModelPartition(h, 0, 0.0), fmi3Error);
            fmi3FreeInstance(h);
        }
    }
}

#[test]
fn a_state_handle_that_is_not_a_live_state_is_refused() {
    let f = Fmu::co_simulation("fp-state").initialized();
    for bad in bad_handles() {
        let mut size = 0;
        let mut slot = bad;
        unsafe {
            assert_eq!(fmi3SetFMUState(f.handle, bad), fmi3Error);
            assert_eq!(
                fmi3SerializedFMUStateSize(f.handle, bad, &mut size),
                fmi3Error
            );
            fmi3Reset(f.handle);
            if !bad.is_null() {
                assert_eq!(fmi3FreeFMUState(f.handle, &mut slot), fmi3Error);
                assert_eq!(slot, bad, "left alone");
            }
            fmi3Reset(f.handle);
        }
    }
    // A live instance's handle is no FMU state, nor the reverse.
    let mut state = ptr::null_mut();
    unsafe {
        assert_eq!(fmi3GetFMUState(f.handle, &mut state), fmi3OK);
        assert_eq!(fmi3SetFMUState(f.handle, f.handle), fmi3Error);
        assert_eq!(fmi3Terminate(state), fmi3Error);
        fmi3Reset(f.handle);
        assert_eq!(fmi3FreeFMUState(f.handle, &mut state), fmi3OK);
        assert!(state.is_null());
    }
}
