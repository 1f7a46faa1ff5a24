//! The solver's specification: its behaviour on test problems (`basics`)
//! and event location under rounding (`event_rounding`). Allocation counts
//! are `solver_alloc`, a binary of its own (a counting global allocator).

mod basics;
mod event_rounding;
