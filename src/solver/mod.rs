//! A stiff ODE integrator over nalgebra static vectors.
//!
//! Knows nothing of SMA wires: it integrates any [`OdeSystem`] of fixed size `N`,
//! lands exactly on a requested end time, and stops on sign changes of the
//! system's event functions so the caller can switch its discrete state.

mod radau;
mod system;

pub use radau::Radau5;
pub use system::{OdeSystem, Outcome, SolverConfig, SolverError, Stats, MAX_EVENTS};
