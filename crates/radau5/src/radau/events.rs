//! Event location on the collocation polynomial, and the re-step onto an
//! event: the step is redone from its start to the bracket's right end, so
//! the returned state is a full step result, then (if the slope of `g` says
//! the end lies more than `event_tol` past the root) redone again to a
//! corrected time.

use super::radau5::{finite, Radau5};
use super::run::{Attempt, Restep, Right, Run};
use crate::float::positive_finite;
use crate::system::{OdeSystem, SolverError, MAX_EVENTS};
use nalgebra::SVector;

/// Most extra re-steps to bring an event time within `event_tol` of the root.
const MAX_POLISH: u32 = 4;
/// Cap on root-finder iterations (Illinois with bisection safeguard).
const MAX_ROOT_ITERS: u32 = 200;

/// `g` went from `old` to `new` across zero. A start value of exactly 0
/// means the function just switched and does not trigger.
#[inline]
pub(super) fn crossed(old: f64, new: f64) -> bool {
    old != 0.0 && (new == 0.0 || (new > 0.0) != (old > 0.0))
}

impl<const N: usize> Radau5<N> {
    /// The earliest sign change inside an accepted step from `t0` to `t1`,
    /// where the watched event values are `g_new`: the right end of its
    /// bracket and the function's index.
    pub(super) fn event_in_step<S: OdeSystem<N>>(
        &self,
        sys: &S,
        run: &Run<N>,
        t0: f64,
        t1: f64,
        g_new: &[f64; MAX_EVENTS],
    ) -> Result<Option<(f64, usize)>, SolverError> {
        if !g_new[..run.n_ev].iter().all(|g| g.is_finite()) {
            return Err(SolverError::NonFinite { t: t1 });
        }
        self.locate_event(sys, run.n_ev, &run.g_old, g_new, t0, t1)
    }

    /// Sets up the redo of the step of size `h` from `(t, y)` to exactly
    /// `t_right`; `right` is that step's own end. If the redo fails, the
    /// ordinary control subdivides (with events off: the bracket is known).
    pub(super) fn restep_onto(
        &mut self,
        run: &mut Run<N>,
        (t, y): (f64, &SVector<f64, N>),
        (t_right, index): (f64, usize),
        (right, h): (Right<N>, f64),
    ) {
        run.target = t_right;
        run.restep = Some(Restep {
            index,
            t0: t,
            y0: *y,
            f0: run.f0,
            g0: run.g_old,
            polish: 0,
            right,
            bisect: false,
            reach: 0.0,
        });
        run.n_ev = 0;
        self.h_cand = h;
    }

    /// A re-step `re` has landed on its target `(t1, y1)`: commit it, then
    /// report the event, polish its time, or carry on if the root lies
    /// just ahead.
    pub(super) fn land_on_event<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        run: &mut Run<N>,
        (t, y): (&mut f64, &mut SVector<f64, N>),
        (t1, y1): (f64, SVector<f64, N>),
        mut re: Restep<N>,
    ) -> Result<Attempt, SolverError> {
        // The bracket came from the collocation polynomial, which is only
        // O(h⁴) accurate inside the step; check the sign on the accurate state.
        let index = re.index;
        let mut g_r = [0.0; MAX_EVENTS];
        let f1 = sys.rhs_and_events(t1, &y1, &mut g_r);
        self.stats.rhs_evals += 1;
        if !g_r[..run.n_events].iter().all(|g| g.is_finite()) {
            return Err(SolverError::NonFinite { t: t1 });
        }
        *t = t1;
        *y = y1;
        if crossed(run.g_old[index], g_r[index]) {
            if re.bisect {
                re.right = Right {
                    t: t1,
                    y: y1,
                    poly: self.poly,
                };
                return Ok(self.bisect(run, (t, y), re));
            }
            if let Some(t_next) = self.polished_time(sys, &re, t1, g_r[index]) {
                re.polish += 1;
                (*t, *y, run.f0, run.g_old) = (re.t0, re.y0, re.f0, re.g0);
                run.target = t_next;
                self.h_cand = t_next - *t;
                run.restep = Some(re);
                return Ok(Attempt::Restep);
            }
            return Ok(Attempt::Event(index));
        }
        if let Some(j) = (0..run.n_events).find(|&j| crossed(run.g_old[j], g_r[j])) {
            return Ok(Attempt::Event(j));
        }
        let f1 = finite(f1, t1)?;
        if re.bisect || run.carried == Some(index) {
            // The polynomial put the root before its place twice: near the
            // root, g on the step results differs from g on the polynomial by
            // more than g changes over the step (Newton's tolerance), and
            // carrying on would creep towards the root by an ulp at a time.
            // Search [t1, right] on step results instead, from t1 outwards
            // (the root is likely close) and by bisection.
            (re.t0, re.y0, re.f0, re.g0) = (t1, y1, f1, g_r);
            (run.f0, run.g_old) = (f1, g_r);
            re.reach = if re.bisect {
                2.0 * re.reach
            } else {
                self.config.event_tol
            };
            re.bisect = true;
            return Ok(self.bisect(run, (t, y), re));
        }
        // The root lies just ahead: carry on from here with events on. The
        // next step finds it close to its start, where its polynomial is far
        // more accurate.
        run.carried = Some(index);
        run.g_old = g_r;
        run.h_prev = 0.0;
        run.target = run.t_end;
        run.n_ev = run.n_events;
        run.f0 = f1;
        Ok(Attempt::Accepted { reached: false })
    }

    /// The next search step in `[re.t0, re.right.t]` (old sign at the
    /// left, new sign at the right, both step results), or, once it is no
    /// wider than `event_tol`, the event at its right end. `(t, y)` and
    /// `run.f0`, `run.g_old` hold the last landing.
    fn bisect(
        &mut self,
        run: &mut Run<N>,
        (t, y): (&mut f64, &mut SVector<f64, N>),
        re: Restep<N>,
    ) -> Attempt {
        let (a, b) = (re.t0, re.right.t);
        let next = (0.5 * (a + b)).min(a + re.reach);
        if b - a <= self.config.event_tol || !(next > a && next < b) {
            (*t, *y, self.poly) = (b, re.right.y, re.right.poly);
            return Attempt::Event(re.index);
        }
        (*t, *y, run.f0, run.g_old) = (re.t0, re.y0, re.f0, re.g0);
        run.target = next;
        self.h_cand = next - a;
        run.restep = Some(re);
        Attempt::Restep
    }

    /// The new sign of `g_index` holds at `t1` (value `g1`), but maybe well
    /// past the root. The step's own polynomial gives the slope near its end
    /// (collocation at c3 = 1 makes it accurate there), hence the distance
    /// past the root; if that exceeds `event_tol`, the time to redo the step
    /// to.
    fn polished_time<S: OdeSystem<N>>(
        &self,
        sys: &S,
        re: &Restep<N>,
        t1: f64,
        g1: f64,
    ) -> Option<f64> {
        let past = self.distance_past_root(sys, re.index, re.t0, t1, g1);
        let tol = self.config.event_tol;
        if past > tol && re.polish < MAX_POLISH {
            let t_next = t1 - past + 0.5 * tol;
            if t_next > re.t0 && t_next < t1 {
                return Some(t_next);
            }
        }
        None
    }

    /// How far past the root of `g_index` the point `t1` (end of the step
    /// from `t0` just taken, where the event value is `g1`) lies, estimated as
    /// `g1 / ġ` with the slope from the step's polynomial near its end.
    /// Returns 0 if the slope is useless (then `t1` is taken as it is).
    fn distance_past_root<S: OdeSystem<N>>(
        &self,
        sys: &S,
        index: usize,
        t0: f64,
        t1: f64,
        g1: f64,
    ) -> f64 {
        let dt = 1e-3 * (t1 - t0);
        let ta = t1 - dt;
        let mut g = [0.0; MAX_EVENTS];
        sys.events(ta, &self.poly.eval(ta), &mut g);
        let slope = (g1 - g[index]) / (t1 - ta);
        let past = g1 / slope;
        if positive_finite(past) {
            past
        } else {
            0.0
        }
    }

    /// The earliest root among the event functions that changed sign over
    /// the step `[t0, t1]`, bracketed on the step's collocation polynomial.
    /// Returns the right end of the bracket (where the new sign holds) and
    /// the function's index; ties go to the lower index.
    fn locate_event<S: OdeSystem<N>>(
        &self,
        sys: &S,
        n_ev: usize,
        g_old: &[f64; MAX_EVENTS],
        g_new: &[f64; MAX_EVENTS],
        t0: f64,
        t1: f64,
    ) -> Result<Option<(f64, usize)>, SolverError> {
        let mut best: Option<(f64, usize)> = None;
        let mut t_best = t1;
        let mut g_best = *g_new;
        for i in 0..n_ev {
            if !crossed(g_old[i], g_best[i]) {
                // No change up to the current earliest candidate.
                continue;
            }
            let (tr, g_tr) = self.illinois(sys, i, (t0, g_old[i]), t_best, &g_best)?;
            if best.is_none() || tr < t_best {
                best = Some((tr, i));
                t_best = tr;
                g_best = g_tr;
            }
        }
        Ok(best)
    }

    /// Illinois (modified regula falsi) on `g_i` over `[a, b]` (`fa = g_i(a)`,
    /// `g_b` all event values at `b`), with a bisection step whenever three
    /// iterations failed to halve the bracket. Returns the final right end
    /// and all event values there.
    fn illinois<S: OdeSystem<N>>(
        &self,
        sys: &S,
        i: usize,
        (mut a, mut fa): (f64, f64),
        mut b: f64,
        g_b: &[f64; MAX_EVENTS],
    ) -> Result<(f64, [f64; MAX_EVENTS]), SolverError> {
        let tol = self.config.event_tol;
        let mut g_right = *g_b;
        let mut fb = g_right[i];
        let old_positive = fa > 0.0;
        let mut side = 0i8;
        let mut width_ref = b - a;
        let mut buf = [0.0; MAX_EVENTS];
        for k in 0..MAX_ROOT_ITERS {
            let wider = b - a > tol; // a NaN tolerance stops at once
            if fb == 0.0 || !wider {
                break;
            }
            let bisect = k % 3 == 0 && k > 0 && b - a > 0.5 * width_ref;
            if k % 3 == 0 {
                width_ref = b - a;
            }
            let mut c = if bisect {
                0.5 * (a + b)
            } else {
                b - fb * (b - a) / (fb - fa)
            };
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
                if !(c > a && c < b) {
                    break; // a and b are adjacent floats
                }
            }
            sys.events(c, &self.poly.eval(c), &mut buf);
            let fc = buf[i];
            if !fc.is_finite() {
                return Err(SolverError::NonFinite { t: c });
            }
            if fc == 0.0 || (fc > 0.0) != old_positive {
                b = c;
                fb = fc;
                g_right = buf;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            } else {
                a = c;
                fa = fc;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            }
        }
        Ok((b, g_right))
    }
}
