//! Call-sequence fuzzing of the C API (issues 5 and 12): seeded random
//! sequences of all 44 `fmi2*` functions on Co-Simulation and Model
//! Exchange instances (even sequences CS, odd ones ME; `SMA_FUZZ_INTERFACE`
//! = cs or me for one only), driven through the importer's raw function
//! pointers into the built cdylib, with random value references (valid,
//! unknown, huge), random values (NaN, ±inf, denormals, ±1e300, 0), random
//! step sizes and communication points, NULL pointers wherever the API takes
//! one, foreign pointers where an FMU state or a component is expected, and
//! counts shorter than the arrays passed (never longer: that would be the
//! importer's undefined behaviour, not the FMU's).
//!
//! Properties checked on every call:
//! - no crash, no panic across the boundary: a status is one of OK,
//!   Warning, Discard, Error (fmi2Fatal, the panic status, is a failure);
//! - a call on an instance that returns anything but OK has logged at least
//!   one message with that status naming the function (unless the importer
//!   switched that log category off), and an OK call logs no error;
//! - a call the state machine does not allow in the instance's state is an
//!   fmi2Error (for Model Exchange by the standard's table in [`model`],
//!   for Co-Simulation by the crate's), and so is a function of the other
//!   interface; a call the table allows is never refused as "not allowed";
//!   NULL and foreign components get fmi2Error;
//! - fmi2Discard only from the functions FMI 2.0 (section 2.1.3) defines it
//!   for, per interface;
//! - Model Exchange: nx or ni other than the FMU's numbers (read from its
//!   generated table) is an fmi2Error; NaN states, a temperature <= 0 K, a
//!   non-finite time or a NULL array are never fmi2OK; vectors returned
//!   with fmi2OK are finite, the nominals the declared ones, the
//!   fmi2EventInfo and fmi2CompletedIntegratorStep flags 0 or 1, the
//!   states unchanged by an fmi2NewDiscreteStates that says so;
//! - a set of a variable the standard does not let an importer set in the
//!   state (an output, a fixed parameter after initialization, an input
//!   that is not continuous in Continuous-Time Mode) is never fmi2OK;
//! - fmi2GetReal (and every other call returning Reals) gives finite values
//!   whenever it returns OK, and an OK get or set only names variables of
//!   that type; nothing is written past the count passed;
//! - fmi2Instantiate returns an instance exactly for valid arguments;
//! - at the end of each sequence, fmi2Reset then a fixed reference run
//!   (CS: 7 V, fmi2DoStep 0.1 s × 50; ME: 7 V, 50 explicit Euler steps of
//!   2 ms with the event iteration where an indicator changes sign) gives
//!   outputs bit-identical to a fresh instance's of that interface.
//!
//! Deterministic: sequence `k` is generated from SplitMix64 seeded with
//! (`SMA_FUZZ_SEED`, k), its interface from k (a CS sequence k is the same
//! whatever the split, so `SMA_FUZZ_INTERFACE=cs` replays the numbers of
//! the fuzzer before Model Exchange). `SMA_FUZZ_CASES` sequences (default 1000) of up to
//! `SMA_FUZZ_LEN` calls (default 40) run on `SMA_FUZZ_THREADS` threads
//! (default: the cores). A failing sequence is shrunk (calls removed while
//! it still fails) and printed; `SMA_FUZZ_ONLY=k` replays sequence k alone,
//! `SMA_FUZZ_VERBOSE=1` prints every call before it is made (for a crash).
//! `scripts/fuzz.sh N` runs N sequences in release and prints the figures.

//!
//! The parts: [`model`] (the interface's functions, the calls an ordinary
//! importer makes next in each state, the state each call leads to; the
//! allowed calls come from the crate's `machine` table), [`generator`]
//! (seeded sequences of ops), [`harness`] (runs an op with its arguments
//! and checks the properties), [`shrinker`] (replay and shrink a failing
//! sequence), [`runner`] (the parallel run with its watchdog), [`bugs`]
//! (what the fuzzer found, as plain tests).
//!
//! A test binary of its own on purpose, not a module of `tests/hardening/`:
//! scripts/fuzz.sh builds and runs it by name (`--test hardening_sequences`,
//! sized by `SMA_FUZZ_*`), its runner takes every core with workers of its
//! own, and its watchdog aborts the whole process when a sequence runs past
//! `SMA_FUZZ_TIMEOUT`: a hang it finds must not take other suites down with
//! it, nor their load make a slow sequence look like a hang.

// The C names of the FMI headers (fmi2OK, ...) are kept.
#![allow(non_upper_case_globals)]

#[path = "../support/mod.rs"]
mod support;

mod bugs;
mod figures;
mod generator;
mod harness;
mod logger;
mod model;
mod runner;
mod shrinker;

use fmi2_importer::types::*;
use harness::{fresh_reference, reference_run, Harness};
use sma_actuator::fmi2::variables::vr;
use std::sync::{Arc, Mutex};

#[test]
fn random_call_sequences_never_crash_and_always_answer() {
    runner::run();
}

#[test]
fn reset_after_a_run_is_bit_identical_to_a_fresh_instance() {
    // The last property on its own: a long heated run, then fmi2Reset.
    let mut h = Harness::new(
        &model::CO_SIMULATION,
        Arc::new(Mutex::new(String::new())),
        false,
    );
    let c = h.instantiate_valid(0, true);
    let first = unsafe { reference_run(h.f, c) }.expect("first run");
    assert_eq!(first, fresh_reference());
    unsafe {
        assert_eq!((h.f.fmi2SetReal)(c, &vr::LOAD_FORCE, 1, &3.0), fmi2OK);
        for k in 50..80 {
            assert_eq!((h.f.fmi2DoStep)(c, k as f64 * 0.1, 0.1, 0), fmi2OK);
        }
        assert_eq!((h.f.fmi2Terminate)(c), fmi2OK);
        assert_eq!((h.f.fmi2Reset)(c), fmi2OK);
    }
    let again = unsafe { reference_run(h.f, c) }.expect("run after reset");
    assert_eq!(again, fresh_reference());
    h.retire(0).unwrap();
}
