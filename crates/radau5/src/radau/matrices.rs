//! The Newton iteration matrices: the Jacobian (the system's, or forward
//! differences) and the LU factors of `U1/h·I − J` (real) and
//! `(ALPH + i BETA)/h·I − J` (complex) that decouple the stage system.

use super::lu;
use super::radau5::Radau5;
use super::tableau::{ALPH, BETA, U1};
use crate::system::{OdeSystem, SolverError};
use nalgebra::{Complex, SMatrix, SVector};

impl<const N: usize> Radau5<N> {
    /// The system's Jacobian, or forward differences around `(t, y)`.
    pub(super) fn jacobian<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: f64,
        y: &SVector<f64, N>,
        f0: &SVector<f64, N>,
    ) -> Result<SMatrix<f64, N, N>, SolverError> {
        self.stats.jacobian_evals += 1;
        if let Some(j) = sys.jacobian(t, y) {
            return if j.iter().all(|v| v.is_finite()) {
                Ok(j)
            } else {
                Err(SolverError::NonFinite { t })
            };
        }
        let mut j = SMatrix::<f64, N, N>::zeros();
        let mut yp = *y;
        let sqrt_eps = f64::EPSILON.sqrt();
        // The quadratures' columns stay zero: f does not read them.
        for i in 0..N - sys.quadratures().min(N) {
            let yi = y[i];
            yp[i] = yi + sqrt_eps * yi.abs().max(1e-5);
            // The increment actually represented, for an exact quotient.
            let delta = yp[i] - yi;
            let f = self.eval(sys, t, &yp)?;
            j.set_column(i, &((f - f0) / delta));
            yp[i] = yi;
        }
        Ok(j)
    }

    /// Factors the real and complex iteration matrices for step size `h`;
    /// false if either is singular.
    pub(super) fn factor(&mut self, h: f64) -> bool {
        let inv_h = 1.0 / h;
        let fac1 = U1 * inv_h;
        let lambda = Complex::new(ALPH * inv_h, BETA * inv_h);
        let mut e1 = -self.jac;
        let mut e2 = self.jac.map(|v| Complex::new(-v, 0.0));
        for i in 0..N {
            e1[(i, i)] += fac1;
            e2[(i, i)] += lambda;
        }
        let ok = lu::factor(&mut e1, &mut self.e1_piv) && lu::factor(&mut e2, &mut self.e2_piv);
        self.e1 = e1;
        self.e2 = e2;
        self.lu_h = h;
        self.lu_ok = ok;
        ok
    }
}
