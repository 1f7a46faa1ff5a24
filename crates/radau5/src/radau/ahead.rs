//! Integrating ahead: the solver steps at its own step size past the
//! requested time and serves it from the collocation polynomial of the step
//! that covers it.
//!
//! Why: a co-simulation master asks for points far closer together than the
//! accuracy needs (1 ms against a step size of ~0.8 s in the steady state of
//! the actuator); landing exactly on each costs one implicit step per call,
//! where the polynomial of one step serves hundreds of calls at the cost of
//! its evaluation. The polynomial is of order 3 inside the step (order 5 at
//! its end, which is served as it is), the order of the embedded error
//! estimate: steps taken ahead hold that estimate to the user's tolerance
//! itself rather than to RADAU5's transformed one (see
//! `Derived::for_dense_output`), so a served point is about as accurate as
//! a landed one, at a somewhat smaller step size.
//!
//! A served point lies inside the last step `[t0, end_t]`; the caller comes
//! back from exactly there (bit for bit), else the segment is forgotten and
//! the call starts afresh from wherever the caller is. A step never spans an
//! event: it ends on it (see `events`), and the event is reported when a
//! request reaches or passes that end. Whatever fails ahead (an error of the
//! solver, an event step that does not cover the request) falls back to
//! [`Radau5::integrate`], which lands exactly on the request from the
//! caller's point; the segment and the step size history are what they were
//! before the call.

use super::radau5::Radau5;
use super::run::Attempt;
use super::segment::Ahead;
use super::tolerances::Derived;
use crate::system::{OdeSystem, Outcome, SolverError};
use nalgebra::SVector;

/// What one ahead stretch ended with.
enum Stop {
    /// An accepted step ended at or past the request.
    Covered,
    /// The last step ended on a sign change of this event function.
    Event(usize),
}

impl<const N: usize> Radau5<N> {
    /// Like [`integrate`](Self::integrate) towards `t_end` (> `*t`), but the
    /// solver may step past `t_end` at its own step size and return
    /// `y(t_end)` from the collocation polynomial of the step covering it.
    /// The next call from the returned `(t_end, y)` continues that step
    /// (without a new step while it covers the request). `Event { index }`
    /// comes, as from `integrate`, with `(*t, *y)` the step's end where
    /// `g_index` has its new sign, when the request reaches or passes it.
    ///
    /// On an error ahead the call falls back to `integrate` from `(*t, *y)`:
    /// a request that `integrate` meets is met.
    pub fn integrate_ahead<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut SVector<f64, N>,
        t_end: f64,
    ) -> Result<Outcome, SolverError> {
        if !(t_end > *t && t_end.is_finite()) {
            return self.integrate(sys, t, y, t_end);
        }
        if let Some(a) = self.ahead.take() {
            if a.is_at(*t, y) {
                return self.continue_segment(sys, a, t, y, t_end);
            }
        }
        self.step_ahead(sys, t, y, t_end)
    }

    /// The start of the step that served `(t, y)`, if `(t, y)` is a point
    /// served from inside a step: a caller that changes the system at `t`
    /// may redo that step from there exactly to `t` with
    /// [`integrate`](Self::integrate), for a step-end result.
    pub fn served_from(&self, t: f64, y: &SVector<f64, N>) -> Option<(f64, SVector<f64, N>)> {
        self.ahead
            .as_ref()
            .filter(|a| a.is_at(t, y))
            .map(|a| (a.t0, a.y0))
    }

    /// The caller is at a point served by the segment `a`: serve `t_end`
    /// from it, or move to its end and go on from there.
    fn continue_segment<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        a: Ahead<N>,
        t: &mut f64,
        y: &mut SVector<f64, N>,
        t_end: f64,
    ) -> Result<Outcome, SolverError> {
        if t_end < self.end_t {
            self.serve(a.t0, a.y0, a.event, (t, y), t_end);
            return Ok(Outcome::Reached);
        }
        // At or past the step's end: the caller moves there (the end memo
        // and the predictor are valid there).
        *t = self.end_t;
        *y = self.end_y;
        match a.event {
            Some(index) => Ok(Outcome::Event { index }),
            None if t_end == self.end_t => Ok(Outcome::Reached),
            None => self.step_ahead(sys, t, y, t_end),
        }
    }

    /// `(t, y) = (t_end, p(t_end))` on the last step's polynomial, which
    /// started at `(t0, y0)`; remembered as the served point.
    fn serve(
        &mut self,
        t0: f64,
        y0: SVector<f64, N>,
        event: Option<usize>,
        (t, y): (&mut f64, &mut SVector<f64, N>),
        t_end: f64,
    ) {
        *t = t_end;
        *y = if t_end == t0 {
            y0
        } else {
            self.poly.eval(t_end)
        };
        self.ahead = Some(Ahead {
            served_t: t_end,
            served_y: *y,
            t0,
            y0,
            event,
        });
    }

    /// New steps from `(*t, *y)` until one covers `t_end`, then serve it;
    /// the fallback to `integrate` on any failure.
    fn step_ahead<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut SVector<f64, N>,
        t_end: f64,
    ) -> Result<Outcome, SolverError> {
        let backup = *self;
        let (t_start, y_start) = (*t, *y);
        let mut t0 = *t;
        let mut y0 = *y;
        let landing = self.derived;
        self.derived = Derived::for_dense_output(&self.config);
        let stop = self.prepare(t_start, &y_start);
        let stop = stop.and_then(|()| self.steps_past(sys, (t, y), (&mut t0, &mut y0), t_end));
        self.derived = landing;
        let covered = t0 <= t_end && *t >= t_end && y.iter().all(|v| v.is_finite());
        match stop {
            Ok(Stop::Event(index)) if *t <= t_end => {
                self.end_at(*t, y);
                Ok(Outcome::Event { index })
            }
            Ok(stop) if covered => {
                self.end_at(*t, y);
                let event = match stop {
                    Stop::Event(index) => Some(index),
                    Stop::Covered => None,
                };
                if *t == t_end {
                    return Ok(event.map_or(Outcome::Reached, |index| Outcome::Event { index }));
                }
                self.serve(t0, y0, event, (t, y), t_end);
                Ok(Outcome::Reached)
            }
            _ => {
                *self = backup;
                (*t, *y) = (t_start, y_start);
                self.integrate(sys, t, y, t_end)
            }
        }
    }

    /// What `integrate` checks and drops before its first step from `(t, y)`.
    fn prepare(&mut self, t: f64, y: &SVector<f64, N>) -> Result<(), SolverError> {
        if !(t.is_finite() && y.iter().all(|v| v.is_finite())) {
            return Err(SolverError::NonFinite { t });
        }
        self.keep_predictor_only_at(t, y);
        Ok(())
    }

    /// Accepted steps of the controller's own size from `(*t, *y)` until
    /// one that is not part of a re-step ends at or past `t_end`, or an
    /// event ends one; `(t0, y0)` is then that last step's start. The end
    /// memo holds `f` and `g` at the end of a covering step.
    fn steps_past<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        (t, y): (&mut f64, &mut SVector<f64, N>),
        (t0, y0): (&mut f64, &mut SVector<f64, N>),
        t_end: f64,
    ) -> Result<Stop, SolverError> {
        let mut run = self.start_run(sys, *t, y, f64::INFINITY)?;
        loop {
            run.attempts += 1;
            if run.attempts > self.config.max_steps {
                return Err(SolverError::TooManySteps { t: *t });
            }
            (*t0, *y0) = (*t, *y);
            match self.try_step(sys, &mut run, t, y)? {
                Attempt::Rejected | Attempt::Restep => {}
                Attempt::Accepted { .. } if run.restep.is_none() && *t >= t_end => {
                    self.memo.store(*t, y, &run.f0, &run.g_old);
                    return Ok(Stop::Covered);
                }
                Attempt::Accepted { .. } => {}
                Attempt::Event(index) => {
                    self.memo.forget();
                    return Ok(Stop::Event(index));
                }
            }
        }
    }
}
