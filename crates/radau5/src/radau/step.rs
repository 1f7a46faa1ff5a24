//! `integrate` and its step loop: `advance` repeats `try_step` until the end
//! or an event; `try_step` plans a step, solves its stages, tests its error,
//! and commits it or sets up a re-step onto an event inside it.

use super::control::{Failures, Plan, Proposal, LU_REUSE_RTOL};
use super::dense::Collocation;
use super::events::crossed;
use super::newton::NewtonFail;
use super::radau5::{finite, Radau5};
use super::run::{Attempt, Right, Run};
use crate::float::positive_finite;
use crate::system::{OdeSystem, Outcome, SolverError, MAX_EVENTS};
use nalgebra::SVector;

/// Intervals at most this long, relative to max(1, |t|), are taken as one
/// explicit step (see `Radau5::sliver`).
const SLIVER: f64 = 1e-12;

impl<const N: usize> Radau5<N> {
    /// Integrate from (*t, *y) towards t_end (> *t). Returns Reached with
    /// *t == t_end EXACTLY (bitwise; the last step is shortened to land on
    /// t_end), or Event{index} at the first sign change of an event function.
    ///
    /// On `Event`, `*y` is a full step result (not interpolated) at which
    /// `g_index` has its new sign (or is 0), and `*t` lies after the root by
    /// about `event_tol` at most (estimated from the slope of `g`; the event
    /// time may be `t_end` itself). Of several events in one step the
    /// earliest is reported. An event function that is exactly 0 at the start
    /// of a step does not trigger in that step.
    ///
    /// `t_end == *t` returns `Reached` and changes nothing; `t_end < *t` (or a
    /// NaN time) is `StepTooSmall`. On error, `(*t, *y)` is the last accepted
    /// point. Never allocates, never panics, and stops after
    /// `config.max_steps` step attempts.
    pub fn integrate<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut SVector<f64, N>,
        t_end: f64,
    ) -> Result<Outcome, SolverError> {
        self.ahead = None;
        let t0 = *t;
        if t_end == t0 {
            return Ok(Outcome::Reached);
        }
        let forward = t_end > t0 && t0.is_finite(); // false for NaN too
        if !forward {
            return Err(SolverError::StepTooSmall { t: t0 });
        }
        if !y.iter().all(|v| v.is_finite()) {
            return Err(SolverError::NonFinite { t: t0 });
        }
        self.keep_predictor_only_at(t0, y);
        let result = if t_end - t0 <= SLIVER * t0.abs().max(1.0) {
            self.sliver(sys, t, y, t_end)
        } else {
            self.advance(sys, t, y, t_end)
        };
        if result.is_err() {
            // The polynomial may belong to a step that was not committed.
            self.poly_ok = false;
        }
        if result != Ok(Outcome::Reached) {
            // The caller switches the system on an event.
            self.memo.forget();
        }
        self.end_at(*t, y);
        result
    }

    /// An interval too short for an implicit step (a master that adds step
    /// sizes in floating point leaves slivers of a few ulps): one explicit
    /// Euler step, exact to rounding at this length. It leaves the step-size
    /// history alone and drops the predictor, whose extrapolation from a
    /// sliver to the next real step would be meaningless.
    fn sliver<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut SVector<f64, N>,
        t_end: f64,
    ) -> Result<Outcome, SolverError> {
        let n_events = sys.event_count().min(MAX_EVENTS);
        let mut g_old = [0.0; MAX_EVENTS];
        sys.events(*t, y, &mut g_old);
        let f0 = self.eval(sys, *t, y)?;
        let y_new = *y + f0 * (t_end - *t);
        if !y_new.iter().all(|v| v.is_finite()) {
            return Err(SolverError::NonFinite { t: *t });
        }
        let mut g_new = [0.0; MAX_EVENTS];
        sys.events(t_end, &y_new, &mut g_new);
        *t = t_end;
        *y = y_new;
        self.poly_ok = false;
        match (0..n_events).find(|&j| crossed(g_old[j], g_new[j])) {
            Some(index) => Ok(Outcome::Event { index }),
            None => Ok(Outcome::Reached),
        }
    }

    /// The step loop of [`integrate`](Self::integrate); arguments validated.
    fn advance<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut SVector<f64, N>,
        t_end: f64,
    ) -> Result<Outcome, SolverError> {
        let mut run = self.start_run(sys, *t, y, t_end)?;
        loop {
            run.attempts += 1;
            if run.attempts > self.config.max_steps {
                return Err(SolverError::TooManySteps { t: *t });
            }
            match self.try_step(sys, &mut run, t, y)? {
                Attempt::Rejected | Attempt::Restep | Attempt::Accepted { reached: false } => {}
                Attempt::Accepted { reached: true } => return Ok(Outcome::Reached),
                Attempt::Event(index) => return Ok(Outcome::Event { index }),
            }
        }
    }

    /// The loop state at the start of an `integrate` call from `(t, y)`.
    pub(super) fn start_run<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: f64,
        y: &SVector<f64, N>,
        t_end: f64,
    ) -> Result<Run<N>, SolverError> {
        // f(t, y) is recomputed unless the previous call landed exactly
        // here and the system has not changed since (no restart, no event).
        let n_events = sys.event_count().min(MAX_EVENTS);
        let mut g_old = [0.0; MAX_EVENTS];
        let f0 = match self.memo.at(t, y) {
            Some((f, g)) => {
                // Counted as evaluated: the counters do not depend on the
                // cache (an FMU state restores without it).
                self.stats.rhs_evals += 1;
                g_old = g;
                finite(f, t)?
            }
            None if n_events > 0 => self.eval_with_events(sys, t, y, &mut g_old)?,
            None => self.eval(sys, t, y)?,
        };
        if n_events > 0 && !g_old[..n_events].iter().all(|g| g.is_finite()) {
            return Err(SolverError::NonFinite { t });
        }
        if !positive_finite(self.h_cand) {
            self.h_cand = self.initial_step(y, &f0);
        }
        Ok(Run {
            t_end,
            target: t_end,
            f0,
            n_events,
            n_ev: n_events,
            g_old,
            g_prev: [0.0; MAX_EVENTS],
            h_prev: 0.0,
            restep: None,
            carried: None,
            attempts: 0,
            fresh_jac: false,
            fails: Failures::default(),
        })
    }

    /// One step attempt from `(*t, *y)` towards `run.target`.
    pub(super) fn try_step<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        run: &mut Run<N>,
        t: &mut f64,
        y: &mut SVector<f64, N>,
    ) -> Result<Attempt, SolverError> {
        let plan = self.plan_within_horizon(sys, run, *t)?;
        let t_new = if plan.lands { run.target } else { *t + plan.h };
        if !self.refresh_matrices(sys, run, (*t, &*y), plan.h)? {
            return Ok(Attempt::Rejected);
        }
        let st = match self.newton(sys, *t, y, plan.h, t_new) {
            Ok(st) => st,
            Err(fail) => {
                self.after_failure(*t, plan.h, fail, run.fresh_jac, &mut run.fails)?;
                return Ok(Attempt::Rejected);
            }
        };
        run.fails = Failures::default();
        let y_new = *y + st.z[2];
        let err = self.error_estimate(sys, *t, y, &y_new, &run.f0, plan.h, &st);
        let proposal = Proposal::new(err, st.iters, plan.h);
        let accepted = err < 1.0; // a NaN estimate rejects
        if !accepted {
            self.reject_step(&proposal, plan.h, *t, run.fresh_jac)?;
            return Ok(Attempt::Rejected);
        }
        self.stats.steps += 1;
        if self.first {
            // What this restart's first step says the problem allows: the
            // guess for the next restart (whose transient is often alike).
            self.h_restart = proposal.h_new.min(self.derived.h_max);
        }
        self.first = false;
        run.fresh_jac = false;
        self.accept_step(&proposal, err, &plan, st.theta);
        self.poly = Collocation::from_stages(t_new, plan.h, y_new, &st.z);
        self.poly_ok = true;
        self.finish_step(sys, run, (t, y), (t_new, y_new), &plan)
    }

    /// The Jacobian at `(t, y)` and the LU factors for step size `h`, each
    /// refreshed if it does not serve; false if a factorisation failed (the
    /// failure is booked, the step is to be retried smaller).
    fn refresh_matrices<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        run: &mut Run<N>,
        (t, y): (f64, &SVector<f64, N>),
        h: f64,
    ) -> Result<bool, SolverError> {
        if !self.jac_ok {
            self.jac = self.jacobian(sys, t, y, &run.f0)?;
            self.jac_ok = true;
            self.lu_ok = false;
            run.fresh_jac = true;
        }
        if !self.lu_ok || (h - self.lu_h).abs() > LU_REUSE_RTOL * self.lu_h {
            self.stats.lu_decompositions += 1;
            if !self.factor(h) {
                // Singular: treated as a diverged iteration.
                self.after_failure(t, h, NewtonFail::DIVERGED, run.fresh_jac, &mut run.fails)?;
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// An accepted step to `(t_new, y_new)`: land a re-step on its event,
    /// set up a re-step onto an event inside it, or commit it.
    fn finish_step<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        run: &mut Run<N>,
        (t, y): (&mut f64, &mut SVector<f64, N>),
        (t_new, y_new): (f64, SVector<f64, N>),
        plan: &Plan,
    ) -> Result<Attempt, SolverError> {
        // (`is_some` first: `take` would move the whole option every step.)
        if plan.lands && run.restep.is_some() {
            if let Some(re) = run.restep.take() {
                return self.land_on_event(sys, run, (t, y), (t_new, y_new), re);
            }
        }
        // f and the event values at the step's end from one evaluation: the
        // next step (or the next call, through the memo) starts there.
        let mut g_new = [0.0; MAX_EVENTS];
        let mut f_new = None;
        if run.n_ev > 0 {
            let f = sys.rhs_and_events(t_new, &y_new, &mut g_new);
            self.stats.rhs_evals += 1;
            f_new = Some(f);
            if let Some((t_right, index)) = self.event_in_step(sys, run, *t, t_new, &g_new)? {
                if t_right == t_new {
                    *t = t_new;
                    *y = y_new;
                    return Ok(Attempt::Event(index));
                }
                let right = Right {
                    t: t_new,
                    y: y_new,
                    poly: self.poly,
                };
                self.restep_onto(run, (*t, &*y), (t_right, index), (right, plan.h));
                return Ok(Attempt::Restep);
            }
        }
        *t = t_new;
        *y = y_new;
        if run.n_ev > 0 {
            run.carried = None;
        }
        if plan.lands {
            if let Some(f) = f_new {
                self.memo.store(t_new, &y_new, &f, &g_new);
            }
            return Ok(Attempt::Accepted { reached: true });
        }
        run.f0 = match f_new {
            Some(f) => finite(f, t_new)?,
            None => self.eval(sys, t_new, y)?,
        };
        if run.n_ev > 0 {
            run.g_prev = run.g_old;
            run.h_prev = plan.h;
            run.g_old = g_new;
        }
        Ok(Attempt::Accepted { reached: false })
    }
}
