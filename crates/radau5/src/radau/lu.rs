//! Dense LU with partial pivoting for the small N×N iteration matrices.
//!
//! Hand-written rather than nalgebra's `LU` so the factors are plain
//! serialisable matrices (an FMU snapshot must restore them bit for bit), a
//! singular pivot is reported instead of silently producing inf/NaN, and the
//! same code serves the real and the complex matrix.

use crate::float::positive_finite;
use nalgebra::{Complex, SMatrix, SVector};
use std::ops::{Add, Mul, Sub};

/// The scalar operations the factorisation needs (implemented for `f64` and
/// `Complex<f64>`).
pub trait LuScalar:
    nalgebra::Scalar + Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self>
{
    /// Size used to choose the pivot (|x| for reals, |re|+|im| for complex,
    /// as LINPACK does: cheaper than the modulus and as good for pivoting).
    fn magnitude(self) -> f64;
    /// `1/self`; only called on a non-zero finite pivot.
    fn recip(self) -> Self;
}

impl LuScalar for f64 {
    #[inline(always)]
    fn magnitude(self) -> f64 {
        self.abs()
    }
    #[inline(always)]
    fn recip(self) -> Self {
        1.0 / self
    }
}

impl LuScalar for Complex<f64> {
    #[inline(always)]
    fn magnitude(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
    #[inline(always)]
    fn recip(self) -> Self {
        self.inv()
    }
}

/// Factors `a` in place into `P·a = L·U` (unit lower L below the diagonal,
/// U on and above it, with the diagonal stored as reciprocals so solving
/// multiplies instead of divides). `piv[k]` is the row swapped with row `k`.
/// Returns `false` if a pivot is zero or not finite (the matrix is then
/// unusable).
///
/// Works on the column-major array behind the matrix (`m[column][row]`):
/// nalgebra's `(row, column)` indexing kept a bounds check on every access.
pub fn factor<T: LuScalar, const N: usize>(
    a: &mut SMatrix<T, N, N>,
    piv: &mut SVector<usize, N>,
) -> bool {
    let m = &mut a.data.0;
    for k in 0..N {
        let mut p = k;
        let mut best = m[k][k].magnitude();
        for (i, v) in m[k].iter().enumerate().skip(k + 1) {
            let v = v.magnitude();
            if v > best {
                best = v;
                p = i;
            }
        }
        piv[k] = p;
        if !positive_finite(best) {
            return false;
        }
        if p != k {
            for column in m.iter_mut() {
                column.swap(p, k);
            }
        }
        let inv = m[k][k].recip();
        m[k][k] = inv;
        for v in &mut m[k][k + 1..] {
            *v = *v * inv;
        }
        let (left, right) = m.split_at_mut(k + 1);
        let lower = &left[k][k + 1..];
        for column in right {
            let akj = column[k];
            for (v, &l) in column[k + 1..].iter_mut().zip(lower) {
                *v = *v - l * akj;
            }
        }
    }
    true
}

/// Solves `a·x = b` in place with factors from [`factor`].
#[inline]
pub fn solve<T: LuScalar, const N: usize>(
    a: &SMatrix<T, N, N>,
    piv: &SVector<usize, N>,
    b: &mut SVector<T, N>,
) {
    let m = &a.data.0;
    let x = &mut b.data.0[0];
    for k in 0..N {
        let p = piv[k];
        if p != k {
            x.swap(p, k);
        }
    }
    for j in 0..N {
        let (head, tail) = x.split_at_mut(j + 1);
        let xj = head[j];
        for (xi, &l) in tail.iter_mut().zip(&m[j][j + 1..]) {
            *xi = *xi - l * xj;
        }
    }
    for j in (0..N).rev() {
        let xj = x[j] * m[j][j];
        x[j] = xj;
        for (xi, &u) in x[..j].iter_mut().zip(&m[j][..j]) {
            *xi = *xi - u * xj;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn real_solve_matches_product() {
        let m = Matrix3::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let x = Vector3::new(1.0, -2.0, 0.5);
        let mut b = m * x;
        let mut lu = m;
        let mut piv = SVector::<usize, 3>::zeros();
        assert!(factor(&mut lu, &mut piv));
        solve(&lu, &piv, &mut b);
        assert!((b - x).norm() < 1e-14);
    }

    #[test]
    fn complex_solve_matches_product() {
        let c = |re, im| Complex::new(re, im);
        let m =
            SMatrix::<Complex<f64>, 2, 2>::new(c(1.0, 2.0), c(0.0, -1.0), c(3.0, 0.0), c(1.0, 1.0));
        let x = SVector::<Complex<f64>, 2>::new(c(1.0, -1.0), c(0.25, 2.0));
        let mut b = m * x;
        let mut lu = m;
        let mut piv = SVector::<usize, 2>::zeros();
        assert!(factor(&mut lu, &mut piv));
        solve(&lu, &piv, &mut b);
        assert!((b - x).norm() < 1e-14);
    }

    #[test]
    fn singular_is_reported() {
        let mut m = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0);
        let mut piv = SVector::<usize, 3>::zeros();
        assert!(!factor(&mut m, &mut piv));
    }
}
