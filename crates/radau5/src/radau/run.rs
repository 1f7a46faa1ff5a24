//! The state of one `integrate` call's step loop, and what one attempt did.

use super::control::Failures;
use super::dense::Collocation;
use crate::system::MAX_EVENTS;
use nalgebra::SVector;

/// What one step attempt did.
pub(super) enum Attempt {
    /// Newton or the error test failed: `(t, y)` unchanged, `h_cand` shrunk.
    Rejected,
    /// `(t, y)` unchanged, the step is redone: onto an event found inside it,
    /// or again onto a polished event time.
    Restep,
    /// `(t, y)` moved to the step's end; `reached`: that end is `t_end`.
    Accepted { reached: bool },
    /// Event function `index` changed sign; `(t, y)` is where the new sign holds.
    Event(usize),
}

/// A step being redone from its start onto an event bracket's right end.
pub(super) struct Restep<const N: usize> {
    /// The event function whose sign change is being landed on.
    pub(super) index: usize,
    /// The step's start `(t, y, f(t, y), g(t, y))`, to redo it again when
    /// polishing the event time.
    pub(super) t0: f64,
    pub(super) y0: SVector<f64, N>,
    pub(super) f0: SVector<f64, N>,
    pub(super) g0: [f64; MAX_EVENTS],
    /// Re-steps done to bring the event time within `event_tol` of the root.
    pub(super) polish: u32,
    /// The end of the step in which the sign change was seen, a step result
    /// where the new sign holds: the bracket's right end on step results.
    pub(super) right: Right<N>,
    /// The bracket `[t0, right.t]` is searched on step results: the target
    /// is `t0 + reach` (doubled at every landing before the root) or the
    /// middle, whichever is nearer.
    pub(super) bisect: bool,
    pub(super) reach: f64,
}

/// A step result where an event function has its new sign.
#[derive(Clone, Copy)]
pub(super) struct Right<const N: usize> {
    pub(super) t: f64,
    pub(super) y: SVector<f64, N>,
    /// The polynomial of the step that ended there.
    pub(super) poly: Collocation<N>,
}

/// Loop state of one `integrate` call.
pub(super) struct Run<const N: usize> {
    /// The requested end.
    pub(super) t_end: f64,
    /// Where the current steps head: `t_end`, or an event being stepped onto.
    pub(super) target: f64,
    /// `f(t, y)` at the current step's start.
    pub(super) f0: SVector<f64, N>,
    /// Event functions the system declares.
    pub(super) n_events: usize,
    /// Event functions watched in the current step (0 while re-stepping).
    pub(super) n_ev: usize,
    /// Event values at the current step's start.
    pub(super) g_old: [f64; MAX_EVENTS],
    /// Event values at the start of the previous accepted step of this call
    /// and that step's size (`h_prev = 0`: none yet), for the event horizon.
    pub(super) g_prev: [f64; MAX_EVENTS],
    pub(super) h_prev: f64,
    /// Set while re-stepping onto a located event.
    pub(super) restep: Option<Restep<N>>,
    /// The event function whose located root a re-step found still ahead,
    /// until a step ends without a sign change.
    pub(super) carried: Option<usize>,
    /// Step attempts so far (bounded by `max_steps`).
    pub(super) attempts: u32,
    /// The Jacobian was evaluated at the current step's start (RADAU5's
    /// `CALJAC`): a failure then shrinks `h` without a new one.
    pub(super) fresh_jac: bool,
    /// Consecutive failed attempts since the last converged Newton iteration.
    pub(super) fails: Failures,
}
