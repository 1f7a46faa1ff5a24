//! What the solver integrates and what it returns: the system trait, the
//! settings, the outcome of a call, the counters and the errors. The
//! integrators import these from here (not from `solver`, which re-exports
//! them), so the imports run one way.

use crate::float::Readable;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Most event functions a system may declare.
pub const MAX_EVENTS: usize = 8;

/// A first-order system `dy/dt = f(t, y)` with optional event functions.
pub trait OdeSystem<const N: usize> {
    /// The right-hand side `f(t, y)`.
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// An analytic Jacobian `df/dy`, if the system has one; `None` lets the
    /// solver use forward differences.
    fn jacobian(&self, _t: f64, _y: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        None
    }

    /// How many trailing components of `y` are quadratures: neither `f` nor
    /// the event functions read them. Their columns of `df/dy` are zero, so
    /// a difference Jacobian skips them (the result is the same, bit for
    /// bit, for fewer evaluations of `f`). 0 unless the system says so.
    fn quadratures(&self) -> usize {
        0
    }

    /// How many event functions [`OdeSystem::events`] fills (at most [`MAX_EVENTS`]).
    fn event_count(&self) -> usize {
        0
    }

    /// Event functions `g_i(t, y)`; an event is a sign change of any of them
    /// inside a step. Only the first `event_count()` entries are read.
    fn events(&self, _t: f64, _y: &SVector<f64, N>, _g: &mut [f64; MAX_EVENTS]) {}

    /// `f(t, y)` and the event functions at the same point, bit for bit what
    /// [`rhs`](OdeSystem::rhs) and [`events`](OdeSystem::events) give. The
    /// solver calls it where it needs both; a system whose two share most of
    /// their work overrides it to do that work once.
    fn rhs_and_events(
        &self,
        t: f64,
        y: &SVector<f64, N>,
        g: &mut [f64; MAX_EVENTS],
    ) -> SVector<f64, N> {
        self.events(t, y, g);
        self.rhs(t, y)
    }
}

/// Settings a user may change.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverConfig {
    /// Relative tolerance of the local error test.
    pub rtol: f64,
    /// Absolute tolerance, per component.
    pub atol: f64,
    /// Largest internal step (s); 0 (the default) or any value that is not
    /// positive: none, the step-size control and the event horizon (see
    /// `Radau5::integrate`) decide.
    pub h_max: f64,
    /// Width to which an event time is bracketed (s).
    pub event_tol: f64,
    /// Step attempts allowed in one `integrate` call before giving up. The
    /// count starts again at every call, and the callers make one call per
    /// event-free stretch (an event ends the call), so it scales with the
    /// events; without a fixed `h_max` a long stretch at rest takes a few
    /// dozen steps, whatever its length.
    pub max_steps: u32,
}

impl Default for SolverConfig {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_max: 0.0,
            event_tol: 1e-10,
            max_steps: 100_000,
        }
    }
}

/// Why an `integrate` call returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// `t == t_end` exactly.
    Reached,
    /// Event function `index` changed sign; `t` is the end of the bracket
    /// (within `event_tol` after the root), where the new sign holds.
    Event { index: usize },
}

/// Counters since the solver was created (or the counters reset).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    pub steps: u64,
    pub rejected: u64,
    /// Values of `f` used: an evaluation of `f` with the event functions
    /// counts once, so does a value served from the end-point cache.
    pub rhs_evals: u64,
    pub jacobian_evals: u64,
    pub lu_decompositions: u64,
}

/// The integration could not continue.
#[derive(Clone, Debug, PartialEq)]
pub enum SolverError {
    /// The step size fell below what floating point resolves at time `t`.
    StepTooSmall { t: f64 },
    /// `max_steps` internal steps without reaching the end.
    TooManySteps { t: f64 },
    /// The right-hand side produced NaN or infinity at time `t`.
    NonFinite { t: f64 },
    /// Newton iteration kept failing at time `t`.
    NoConvergence { t: f64 },
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::StepTooSmall { t } => write!(f, "step size underflow at t = {} s", Readable(*t)),
            Self::TooManySteps { t } => {
                write!(
                    f,
                    "too many internal steps, stopped at t = {} s",
                    Readable(*t)
                )
            }
            Self::NonFinite { t } => write!(f, "non-finite derivative at t = {} s", Readable(*t)),
            Self::NoConvergence { t } => {
                write!(f, "Newton iteration failed at t = {} s", Readable(*t))
            }
        }
    }
}

impl std::error::Error for SolverError {}
