//! Simplified Newton iteration for the stage increments of one step, in the
//! eigenbasis of `A⁻¹`: one real and one complex N×N solve per iteration
//! instead of a 3N×3N one.

use super::lu;
use super::radau5::Radau5;
use super::tableau::{from_eigenbasis, to_eigenbasis, Triple, ALPH, BETA, C1, C2, U1};
use super::tolerances::UNIT_ROUNDOFF;
use crate::system::OdeSystem;
use nalgebra::{Complex, SVector};

/// Most Newton iterations per step (RADAU5's `NIT`).
pub(super) const MAX_NEWTON_ITERS: u32 = 7;
/// Reuse the Jacobian on the next step when Newton contracted at least this
/// fast (RADAU5's `THET`).
pub(super) const JAC_REUSE_THETA: f64 = 0.001;
/// A contraction rate from here on counts as divergence.
const THETA_DIVERGED: f64 = 0.99;

/// Why a Newton attempt failed, and by how much to shrink `h`.
pub(super) struct NewtonFail {
    pub(super) factor: f64,
    pub(super) nonfinite: bool,
}

impl NewtonFail {
    /// Diverged (or a singular iteration matrix): halve the step.
    pub(super) const DIVERGED: Self = Self {
        factor: 0.5,
        nonfinite: false,
    };
    /// A stage derivative was NaN or infinite: halve the step.
    const NONFINITE: Self = Self {
        factor: 0.5,
        nonfinite: true,
    };
}

/// A converged stage solution.
pub(super) struct Stages<const N: usize> {
    /// Stage increments `z_i = Y_i − y` (`z3` is the step's increment).
    pub(super) z: Triple<N>,
    /// Iterations used.
    pub(super) iters: u32,
    /// Last contraction rate θ.
    pub(super) theta: f64,
}

/// The iteration matrices' shifts for step size `h`: `U1/h` and `(ALPH ± i BETA)/h`
/// (RADAU5's `FAC1`, `ALPHN`, `BETAN`).
struct Shifts {
    real: f64,
    alpha: f64,
    beta: f64,
}

/// Convergence bookkeeping: RADAU5's `THETA`, `DYNOLD`, `THQOLD`.
struct Rate {
    theta: f64,
    norm_old: f64,
    ratio_old: f64,
}

/// One Newton correction in the eigenbasis: real part, complex pair.
type Correction<const N: usize> = (SVector<f64, N>, SVector<Complex<f64>, N>);

impl<const N: usize> Radau5<N> {
    /// Simplified Newton iteration for the stage increments of a step of size
    /// `h` from `(t, y)`; the last stage is evaluated at `t_new`.
    pub(super) fn newton<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: f64,
        y: &SVector<f64, N>,
        h: f64,
        t_new: f64,
    ) -> Result<Stages<N>, NewtonFail> {
        let inv_h = 1.0 / h;
        let shifts = Shifts {
            real: U1 * inv_h,
            alpha: ALPH * inv_h,
            beta: BETA * inv_h,
        };
        let mut inv_scal = SVector::<f64, N>::zeros();
        for i in 0..N {
            inv_scal[i] =
                1.0 / (self.derived.atol + self.derived.rtol * y[i].abs()).max(f64::MIN_POSITIVE);
        }
        // Starting values: the previous collocation polynomial extrapolated
        // (or, for an event re-step, the current step's one interpolated).
        let mut z = if self.poly_ok {
            self.poly.predict(t, y, h)
        } else {
            [SVector::zeros(); 3]
        };
        let mut w = to_eigenbasis(&z[0], &z[1], &z[2]);
        // Relax the carried contraction estimate towards 1 (a fixed point:
        // skip the pow once there, the steady state of short equal steps).
        if self.contraction != 1.0 {
            self.contraction = libm::pow(self.contraction.max(UNIT_ROUNDOFF), 0.8);
        }
        let mut rate = Rate {
            theta: JAC_REUSE_THETA,
            norm_old: 0.0,
            ratio_old: 0.0,
        };
        let mut iters: u32 = 0;
        loop {
            if iters >= MAX_NEWTON_ITERS {
                return Err(NewtonFail::DIVERGED);
            }
            let (dw1, dwc) = self.correction(sys, t, y, h, t_new, &z, &w, &shifts)?;
            iters += 1;
            let norm = scaled_rms(&dw1, &dwc, &inv_scal);
            if !norm.is_finite() {
                return Err(NewtonFail::DIVERGED);
            }
            if iters > 1 && iters < MAX_NEWTON_ITERS {
                self.check_rate(&mut rate, norm, iters)?;
            }
            rate.norm_old = norm.max(UNIT_ROUNDOFF);
            for i in 0..N {
                w[0][i] += dw1[i];
                w[1][i] += dwc[i].re;
                w[2][i] += dwc[i].im;
            }
            z = from_eigenbasis(&w);
            if self.contraction * norm <= self.derived.newton_tol {
                return Ok(Stages {
                    z,
                    iters,
                    theta: rate.theta,
                });
            }
        }
    }

    /// The stage derivatives at `y + z`, the residual in the eigenbasis, and
    /// the two decoupled solves.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn correction<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: f64,
        y: &SVector<f64, N>,
        h: f64,
        t_new: f64,
        z: &Triple<N>,
        w: &Triple<N>,
        s: &Shifts,
    ) -> Result<Correction<N>, NewtonFail> {
        self.stats.rhs_evals += 3;
        let k1 = sys.rhs(t + C1 * h, &(y + z[0]));
        let k2 = sys.rhs(t + C2 * h, &(y + z[1]));
        let k3 = sys.rhs(t_new, &(y + z[2]));
        if !(k1
            .iter()
            .chain(k2.iter())
            .chain(k3.iter())
            .all(|v| v.is_finite()))
        {
            return Err(NewtonFail::NONFINITE);
        }
        let [q1, q2, q3] = to_eigenbasis(&k1, &k2, &k3);
        let [w1, w2, w3] = w;
        let mut r1 = q1 - w1 * s.real;
        let r2 = q2 - w2 * s.alpha + w3 * s.beta;
        let r3 = q3 - w3 * s.alpha - w2 * s.beta;
        lu::solve(&self.e1, &self.e1_piv, &mut r1);
        let mut rc = SVector::<Complex<f64>, N>::from_fn(|i, _| Complex::new(r2[i], r3[i]));
        lu::solve(&self.e2, &self.e2_piv, &mut rc);
        Ok((r1, rc))
    }

    /// Updates the contraction rate θ after iteration `iters` (whose
    /// correction has scaled norm `norm`) and stops early, with a step-size
    /// factor, when the iterations left cannot converge.
    fn check_rate(&mut self, rate: &mut Rate, norm: f64, iters: u32) -> Result<(), NewtonFail> {
        let ratio = norm / rate.norm_old;
        rate.theta = if iters == 2 {
            ratio
        } else {
            (ratio * rate.ratio_old).sqrt()
        };
        rate.ratio_old = ratio;
        let theta = rate.theta;
        if theta >= THETA_DIVERGED || theta.is_nan() {
            return Err(NewtonFail::DIVERGED);
        }
        self.contraction = theta / (1.0 - theta);
        // Predicted distance to convergence after the iterations left
        // (RADAU5's `DYTH`).
        let left = MAX_NEWTON_ITERS - 1 - iters;
        let predicted = self.contraction * norm * theta.powi(left as i32) / self.derived.newton_tol;
        if predicted >= 1.0 {
            let q = predicted.clamp(1e-4, 20.0);
            let factor = 0.8 * libm::pow(q, -1.0 / (4.0 + f64::from(left)));
            return Err(NewtonFail {
                factor,
                nonfinite: false,
            });
        }
        Ok(())
    }
}

/// RMS of a correction over all 3N components, scaled by `inv_scal`.
#[inline]
fn scaled_rms<const N: usize>(
    r1: &SVector<f64, N>,
    rc: &SVector<Complex<f64>, N>,
    inv_scal: &SVector<f64, N>,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let s = inv_scal[i];
        sum += (r1[i] * s).powi(2) + (rc[i].re * s).powi(2) + (rc[i].im * s).powi(2);
    }
    (sum / (3 * N.max(1)) as f64).sqrt()
}
