//! RADAU5's embedded local error estimate.

use super::control::ERR_FLOOR;
use super::lu;
use super::newton::Stages;
use super::radau5::Radau5;
use super::tableau::{DD1, DD2, DD3};
use crate::system::OdeSystem;
use nalgebra::SVector;

impl<const N: usize> Radau5<N> {
    /// The embedded error estimate, filtered by `(I − hγ0 J)⁻¹` so it stays
    /// bounded for stiff components; RMS norm with scale
    /// `atol' + rtol'·max(|y_n|, |y_n+1|)`. NaN comes back as infinity.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn error_estimate<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: f64,
        y: &SVector<f64, N>,
        y_new: &SVector<f64, N>,
        f0: &SVector<f64, N>,
        h: f64,
        st: &Stages<N>,
    ) -> f64 {
        let d = self.derived;
        let mut inv_scal = SVector::<f64, N>::zeros();
        for i in 0..N {
            let m = y[i].abs().max(y_new[i].abs());
            inv_scal[i] = 1.0 / (d.atol + d.rtol * m).max(f64::MIN_POSITIVE);
        }
        let norm = |e: &SVector<f64, N>| {
            let mut s = 0.0;
            for i in 0..N {
                s += (e[i] * inv_scal[i]).powi(2);
            }
            (s / N.max(1) as f64).sqrt().max(ERR_FLOOR)
        };
        let inv_h = 1.0 / h;
        let [z1, z2, z3] = &st.z;
        let f2 = z1 * (DD1 * inv_h) + z2 * (DD2 * inv_h) + z3 * (DD3 * inv_h);
        let mut e = f2 + f0;
        lu::solve(&self.e1, &self.e1_piv, &mut e);
        let mut err = norm(&e);
        if err >= 1.0 && (self.first || self.reject) {
            // A second, better filtered estimate avoids needless rejections
            // of steps after a restart or a rejection (Hairer–Wanner IV.8).
            self.stats.rhs_evals += 1;
            let f = sys.rhs(t, &(y + e));
            if f.iter().all(|v| v.is_finite()) {
                let mut e2 = f + f2;
                lu::solve(&self.e1, &self.e1_piv, &mut e2);
                err = norm(&e2);
            }
        }
        if err.is_nan() {
            f64::INFINITY
        } else {
            err
        }
    }
}
