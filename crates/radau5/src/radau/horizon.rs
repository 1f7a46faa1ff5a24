//! The event horizon: how far a step may grow before it could step over a
//! switching function that crosses zero twice inside it.
//!
//! Events are found by sign changes at the step's ends, so a step that
//! carries an event function across zero and back is blind to both
//! crossings. Without a fixed `h_max`, the step size is bounded instead by
//! the switching functions themselves: for each function heading towards
//! zero, the linear time to zero `τ = |g| / |ġ|` (the slope `ġ` from the
//! secant over the previous step). A step that grows may not exceed `2τ`:
//! where `g` is a concave parabola that reaches above zero, `2τ` ends before
//! its apex, so the step cannot jump over both roots; it ends before the first
//! (the next step is shorter) or between the first and the apex (a sign change
//! the step sees). With the secant's slope (the tangent at the previous step's
//! midpoint, steeper than at its end for such a parabola) the bound is tighter
//! still. A landing step no longer than the previous accepted one is not cut:
//! equal co-simulation intervals keep their single step and their results.

use super::control::{plan_with, Plan, LAND_SLACK};
use super::radau5::Radau5;
use super::run::Run;
use crate::system::{OdeSystem, SolverError, MAX_EVENTS};

/// A step may reach this multiple of the linear time to zero (see the module doc).
const HORIZON_REACH: f64 = 2.0;

impl<const N: usize> Radau5<N> {
    /// The plan towards `run.target` from `t`, cut to the event horizon;
    /// except a step that lands on the target and is no longer than the
    /// previous accepted one (equal co-simulation intervals: their landing
    /// steps, and so their results, stay as they were).
    pub(super) fn plan_within_horizon<S: OdeSystem<N>>(
        &self,
        sys: &S,
        run: &Run<N>,
        t: f64,
    ) -> Result<Plan, SolverError> {
        let remaining = run.target - t;
        let plan = self.plan(remaining, t);
        let repeats = plan.lands && plan.h <= self.h_acc * LAND_SLACK;
        if run.n_ev == 0 || repeats {
            return Ok(plan);
        }
        let cap = self.horizon(sys, run, t)?;
        Ok(if cap < plan.h {
            plan_with(remaining, cap, t)
        } else {
            plan
        })
    }

    /// The longest step from `t` the switching functions allow: `2τ` of the
    /// one nearest to zero in time (infinite if none heads there). Without a
    /// slope (the first step after a restart, an event or a move of the
    /// state by the caller) no bound: that step is the controller's guess
    /// from where the last step ended, and the next one has a slope.
    fn horizon<S: OdeSystem<N>>(&self, sys: &S, run: &Run<N>, t: f64) -> Result<f64, SolverError> {
        let mut before = [0.0; MAX_EVENTS];
        let dt = if run.h_prev > 0.0 {
            before = run.g_prev;
            run.h_prev
        } else if self.poly_ok && self.end_t == t {
            // The previous call's last step, on its polynomial.
            let ta = t - self.h_acc;
            sys.events(ta, &self.poly.eval(ta), &mut before);
            if !before[..run.n_ev].iter().all(|g| g.is_finite()) {
                return Ok(f64::INFINITY);
            }
            self.h_acc
        } else {
            return Ok(f64::INFINITY);
        };
        let mut cap = f64::INFINITY;
        for (&g0, &g1) in before.iter().zip(&run.g_old).take(run.n_ev) {
            let (a0, a1) = (g0.abs(), g1.abs());
            let towards = g1 != 0.0 && (g0 > 0.0) == (g1 > 0.0) && a1 < a0;
            if towards {
                cap = cap.min(HORIZON_REACH * dt * a1 / (a0 - a1));
            }
        }
        Ok(cap)
    }
}
