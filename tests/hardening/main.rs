//! Hardening suites (issue 5) that can share a process, one test binary:
//! serialized-state fuzzing ([`state`]) and instances stepped in parallel
//! threads ([`threads`]), each once a `tests/hardening_*.rs` binary of its
//! own. Run one with a module filter, e.g. `cargo test --test hardening
//! threads::`.
//!
//! Kept out of here on purpose, each in a binary of its own:
//! `tests/hardening_load.rs` (asserts that the process's resident set stays
//! flat over its run: the allocations of any test beside it would show) and
//! `tests/hardening_memory.rs` (asserts on the process-wide C-heap figures of
//! `mallinfo2`, and is what scripts/memcheck.sh runs under valgrind);
//! `tests/hardening_sequences/` (the call-sequence fuzzer of
//! scripts/fuzz.sh).

#[path = "../support/mod.rs"]
mod support;

mod state;
mod threads;
