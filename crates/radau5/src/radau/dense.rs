//! Dense output: the collocation polynomial of the last accepted step.
//!
//! It serves event location (on the step just taken) and, extrapolated, the
//! Newton starting guess of the next step; `ahead` serves requests inside
//! the step from it through [`Collocation::eval`].

use super::tableau::{Triple, C1, C1M1, C1MC2, C2, C2M1};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// `y(t1 + s·h) = y1 + s·(a1 + (s − c2 + 1)·(a2 + (s − c1 + 1)·a3))`, s ∈ [−1, 0].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Collocation<const N: usize> {
    t1: f64,
    h: f64,
    y1: SVector<f64, N>,
    a1: SVector<f64, N>,
    a2: SVector<f64, N>,
    a3: SVector<f64, N>,
}

impl<const N: usize> Collocation<N> {
    pub(super) fn zeros() -> Self {
        Self {
            t1: 0.0,
            h: 0.0,
            y1: SVector::zeros(),
            a1: SVector::zeros(),
            a2: SVector::zeros(),
            a3: SVector::zeros(),
        }
    }

    /// The polynomial of a step of size `h` ending at `(t1, y1)` with stage
    /// increments `z`: its Newton form through `(0, z1, z2, z3)` at
    /// `s + 1 = (0, c1, c2, 1)`.
    pub(super) fn from_stages(t1: f64, h: f64, y1: SVector<f64, N>, z: &Triple<N>) -> Self {
        let [z1, z2, z3] = z;
        let a1 = (z2 - z3) * (1.0 / C2M1);
        let ak = (z1 - z2) * (1.0 / C1MC2);
        let acont3 = (ak - z1 * (1.0 / C1)) * (1.0 / C2);
        let a2 = (ak - a1) * (1.0 / C1M1);
        Self {
            t1,
            h,
            y1,
            a1,
            a2,
            a3: a2 - acont3,
        }
    }

    /// `y1 + p(s)` without the `y1`, at normalised time `s`.
    #[inline]
    pub(super) fn offset(&self, s: f64) -> SVector<f64, N> {
        (self.a1 + (self.a2 + self.a3 * (s - C1M1)) * (s - C2M1)) * s
    }

    /// The polynomial at time `t`.
    pub(super) fn eval(&self, t: f64) -> SVector<f64, N> {
        self.y1 + self.offset((t - self.t1) / self.h)
    }

    /// Newton starting values for a step of size `h` from `(t, y)`: the stage
    /// increments this polynomial predicts at `t + c_i·h`.
    #[inline]
    pub(super) fn predict(&self, t: f64, y: &SVector<f64, N>, h: f64) -> Triple<N> {
        let dt = t - self.t1;
        let dy = self.y1 - y;
        let inv_hp = 1.0 / self.h;
        [
            dy + self.offset((dt + C1 * h) * inv_hp),
            dy + self.offset((dt + C2 * h) * inv_hp),
            dy + self.offset((dt + h) * inv_hp),
        ]
    }
}
