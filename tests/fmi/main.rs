//! The FMU's FMI suites, one test binary (cargo links each binary against
//! the whole crate, which is most of a test build's time): each module is a
//! suite that was a `tests/fmi_*.rs` binary of its own, run together in one
//! process, in parallel. The modules share the loaded FMU binary
//! (`support::fmu()`, loaded once per process) and nothing else: none reads
//! a process-wide figure (heap, RSS, live handles) or sets an environment
//! variable. Run one suite with a module filter, e.g.
//! `cargo test --test fmi lifecycle::`.
//!
//! Kept out of here on purpose, each in a binary of its own:
//! `tests/fmi_reload.rs` (unloads and reloads the library, which
//! `support::fmu()` holds loaded), `tests/hardening_load.rs` and
//! `tests/hardening_memory.rs` (process-wide RSS and C-heap figures that
//! other tests running beside them would move), `tests/hardening_sequences/`
//! (the seeded call-sequence fuzzer, run alone by scripts/fuzz.sh).

#[path = "../support/mod.rs"]
mod support;

mod bad_calls;
mod convection;
mod derivatives;
mod foreign_pointers;
mod getters;
mod golden_state;
mod guard_rails;
mod lifecycle;
mod me_calls;
mod me_limits;
mod me_load;
mod me_run;
mod pack;
mod readme_variables;
mod signatures;
mod state;
mod state_machine;
mod support_rng;
