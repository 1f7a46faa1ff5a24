//! The FMI 3.0 functions called as this crate's Rust items (the same code
//! the cdylib exports), so valgrind sees everything in the test binary:
//! the 3.0 state machine, bad calls, foreign pointers, and the paper's
//! protocol against the 2.0 FMU's.

mod bad_calls;
mod early_return;
mod events;
mod foreign_pointers;
mod runs;
mod sequences;
mod state_machine;
mod support;
