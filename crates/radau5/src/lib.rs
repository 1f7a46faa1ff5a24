//! A stiff ODE integrator over nalgebra static vectors.
//!
//! Knows nothing of SMA wires: it integrates any [`OdeSystem`] of fixed size `N`,
//! lands exactly on a requested end time, and stops on sign changes of the
//! system's event functions so the caller can switch its discrete state.
//! The whole solver is `Clone`; [`Radau5::checkpoint`] gives what a copy
//! needs to continue bit-identically as plain, serializable data.

// `!(x > 0.0)` is written on purpose throughout: NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod float;

mod radau;
mod system;

pub use radau::{Checkpoint, InvalidCheckpoint, Radau5};
pub use system::{OdeSystem, Outcome, SolverConfig, SolverError, Stats, MAX_EVENTS};
