//! Step-size control: the first step, the plan towards a target, RADAU5's
//! proposal with Gustafsson's predictive controller after an accepted step,
//! and the shrinking after a rejected or failed one.
//!
//! The bound `h ≤ h_max` (none by default) enters only in `plan`,
//! `initial_step` and `accept_step`; the event horizon (`horizon`) only in
//! `plan_within_horizon`.

use super::newton::{NewtonFail, JAC_REUSE_THETA, MAX_NEWTON_ITERS};
use super::radau5::Radau5;
use super::tolerances::UNIT_ROUNDOFF;
use crate::system::SolverError;
use nalgebra::SVector;

/// Safety factor of the proposal (RADAU5's `SAFE`).
const SAFETY: f64 = 0.9;
/// The safety factor falls as `SAFETY_ITERS / (iters + 2·MAX_NEWTON_ITERS)`
/// once Newton needed more than one iteration (RADAU5's `CFAC`).
const SAFETY_ITERS: f64 = SAFETY * (1 + 2 * MAX_NEWTON_ITERS) as f64;
/// `h_new = h / quot` with `quot` in `[QUOT_MIN, QUOT_MAX]`: growth by at most
/// 8, shrinking by at most 5 (RADAU5's `FACR` = 1/8 and `FACL` = 5).
const QUOT_MIN: f64 = 0.125;
const QUOT_MAX: f64 = 5.0;
/// Keep `h` (and so the LU) when the controller asks for a growth
/// `h_new / h` in this band (RADAU5's `QUOT1`, `QUOT2`).
const KEEP_H_LO: f64 = 1.0;
const KEEP_H_HI: f64 = 1.2;
/// The factors are reused while `|h − h_lu| ≤ LU_REUSE_RTOL · h_lu`: simplified
/// Newton only needs an approximate iteration matrix (the residual always uses
/// the true `h`), and this absorbs the last-ulp differences of `t_end − t`
/// between otherwise equal co-simulation intervals.
pub(super) const LU_REUSE_RTOL: f64 = 1e-5;
/// A step reaching within this factor of the end is stretched to land on it.
pub(super) const LAND_SLACK: f64 = 1.000_000_1;
/// Consecutive failed Newton attempts (at shrinking h) before giving up.
const MAX_NEWTON_FAILS: u32 = 30;
/// Consecutive attempts with non-finite stage derivatives before giving up.
const MAX_NONFINITE_FAILS: u32 = 10;
/// Error estimates are floored here (RADAU5), bounding the step growth.
pub(super) const ERR_FLOOR: f64 = 1e-10;
/// Floor of the error remembered for Gustafsson's controller (RADAU5's `ERRACC` floor).
const ERR_ACC_FLOOR: f64 = 1e-2;
/// Absolute floor of the step size (keeps `1/h` far from overflow).
const H_ABS_MIN: f64 = 1e-150;

/// The next step towards a target.
pub(super) struct Plan {
    /// Its size.
    pub(super) h: f64,
    /// It ends exactly on the target.
    pub(super) lands: bool,
    /// The candidate it was planned from (`h_cand`, capped by `h_max`).
    pub(super) candidate: f64,
}

/// RADAU5's step-size proposal from one error estimate: `h_new = h / quot`.
pub(super) struct Proposal {
    /// `err^(1/4) / safety`, before the clamp.
    raw: f64,
    quot: f64,
    pub(super) h_new: f64,
}

impl Proposal {
    /// Fewer Newton iterations, bolder step.
    // inline (as the other non-generic helpers of the generic step): the
    // step is instantiated in the caller's crate, which inlines only these.
    #[inline]
    pub(super) fn new(err: f64, newton_iters: u32, h: f64) -> Self {
        let fac = SAFETY.min(SAFETY_ITERS / f64::from(newton_iters + 2 * MAX_NEWTON_ITERS));
        let raw = err.sqrt().sqrt() / fac;
        let quot = raw.clamp(QUOT_MIN, QUOT_MAX);
        Self {
            raw,
            quot,
            h_new: h / quot,
        }
    }
}

/// Consecutive failed attempts, by kind.
#[derive(Default)]
pub(super) struct Failures {
    pub(super) newton: u32,
    pub(super) nonfinite: u32,
}

/// Smallest step the controller may shrink to at time `t` (RADAU5's test).
#[inline]
pub(super) fn h_min(t: f64) -> f64 {
    (10.0 * UNIT_ROUNDOFF * t.abs()).max(H_ABS_MIN)
}

impl<const N: usize> Radau5<N> {
    /// Size of the next step towards a target `remaining` away.
    ///
    /// Short of the target the remaining distance is split into equal steps
    /// no larger than the candidate: the number of steps is the same as with
    /// "full steps then a stub", but the sizes repeat from one co-simulation
    /// interval to the next, so the LU factors stay valid.
    pub(super) fn plan(&self, remaining: f64, t: f64) -> Plan {
        plan_with(remaining, self.h_cand.min(self.derived.h_max), t)
    }

    /// First stage of Hairer's `hinit`: `0.01·|y|/|y'|` in the tolerance-scaled
    /// norm, or RADAU5's default 1e-6 when either is negligible.
    pub(super) fn initial_step(&self, y: &SVector<f64, N>, f0: &SVector<f64, N>) -> f64 {
        let d = &self.derived;
        let mut d0 = 0.0;
        let mut d1 = 0.0;
        for i in 0..N {
            let sc = (d.atol_user + d.rtol_user * y[i].abs()).max(f64::MIN_POSITIVE);
            d0 += (y[i] / sc).powi(2);
            d1 += (f0[i] / sc).powi(2);
        }
        let n = N.max(1) as f64;
        let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
        let h0 = if d0 < 1e-5 || d1 < 1e-5 || !(d0 / d1).is_finite() {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0.min(d.h_max)
    }

    /// Bookkeeping for a step of `t` that failed the error test.
    /// `fresh_jac`: the Jacobian is already the one at `t`.
    pub(super) fn reject_step(
        &mut self,
        p: &Proposal,
        h: f64,
        t: f64,
        fresh_jac: bool,
    ) -> Result<(), SolverError> {
        self.reject = true;
        self.h_cand = if self.first { 0.1 * h } else { p.h_new };
        self.stats.rejected += 1;
        if !fresh_jac {
            self.jac_ok = false;
        }
        if self.h_cand < h_min(t) {
            return Err(SolverError::StepTooSmall { t });
        }
        Ok(())
    }

    /// The next candidate after an accepted step of `plan` with error `err`
    /// (proposal `p`) whose Newton iteration contracted at rate `theta`.
    pub(super) fn accept_step(&mut self, p: &Proposal, err: f64, plan: &Plan, theta: f64) {
        let h = plan.h;
        let mut quot = p.quot;
        let mut h_new = p.h_new;
        if self.h_acc > 0.0 {
            // Gustafsson's predictive controller.
            let facgus = (self.h_acc / h) * (err * err / self.err_acc).sqrt().sqrt() / SAFETY;
            quot = quot.max(facgus.clamp(QUOT_MIN, QUOT_MAX));
            h_new = h / quot;
        }
        self.h_acc = h;
        self.err_acc = err.max(ERR_ACC_FLOOR);

        h_new = h_new.min(self.derived.h_max);
        if self.reject {
            h_new = h_new.min(h);
        }
        self.reject = false;
        self.jac_ok = theta <= JAC_REUSE_THETA;
        let qt = h_new / h;
        let mut next = if self.jac_ok && (KEEP_H_LO..=KEEP_H_HI).contains(&qt) {
            h // unchanged h keeps the LU valid
        } else {
            h_new
        };
        if plan.lands && h < plan.candidate {
            // A landing step cut short says little about the step the
            // problem allows; keep the earlier candidate unless the pure
            // error estimate asks for less (at its 1e-10 floor it says
            // nothing, as after the tiny re-step onto an event).
            let by_error = if err > ERR_FLOOR {
                h / p.raw
            } else {
                f64::INFINITY
            };
            next = next.max(plan.candidate.min(by_error));
        }
        self.h_cand = next;
    }

    /// Bookkeeping after a failed Newton attempt (or singular matrix) of a
    /// step of size `h` from `t`.
    pub(super) fn after_failure(
        &mut self,
        t: f64,
        h: f64,
        fail: NewtonFail,
        fresh_jac: bool,
        fails: &mut Failures,
    ) -> Result<(), SolverError> {
        self.stats.rejected += 1;
        self.reject = true;
        self.h_cand = h * fail.factor;
        if !fresh_jac {
            // Retry with a Jacobian at the current point first.
            self.jac_ok = false;
        }
        let too_small = self.h_cand < h_min(t);
        if fail.nonfinite {
            fails.nonfinite += 1;
            if too_small || fails.nonfinite >= MAX_NONFINITE_FAILS {
                return Err(SolverError::NonFinite { t });
            }
        } else {
            fails.newton += 1;
            if too_small {
                return Err(SolverError::StepTooSmall { t });
            }
            if fails.newton >= MAX_NEWTON_FAILS {
                return Err(SolverError::NoConvergence { t });
            }
        }
        Ok(())
    }
}

/// The plan for `remaining` from `t` with candidate `hc` (see [`Radau5::plan`]).
#[inline]
pub(super) fn plan_with(remaining: f64, hc: f64, t: f64) -> Plan {
    let (h, lands) = split(remaining, hc, t);
    Plan {
        h,
        lands,
        candidate: hc,
    }
}

/// `remaining` in steps of at most about `hc` (see [`Radau5::plan`]): the
/// first step's size and whether it lands.
#[inline]
fn split(remaining: f64, hc: f64, t: f64) -> (f64, bool) {
    if remaining <= hc * LAND_SLACK {
        return (remaining, true);
    }
    let r = remaining / hc;
    let h = if r < 1e6 {
        let fl = r.floor();
        // Just above an integer is rounding, not a reason for another step.
        let n = if r - fl <= (LAND_SLACK - 1.0) * r {
            fl
        } else {
            fl + 1.0
        };
        remaining / n.max(2.0)
    } else {
        hc
    };
    let h = h.max(h_min(t));
    if h >= remaining {
        (remaining, true)
    } else {
        (h, false)
    }
}
