//! The end point of the last call: `f` and the event values where it
//! landed, for the next call, which starts there and needs both.
//!
//! A cache, not state: it is a pure function of the system and the point,
//! so it is neither serialised nor compared, and it is dropped wherever the
//! system may change (a restart, an event the caller switches on, an error).
//! A call that starts anywhere else, bit for bit, evaluates afresh.

use crate::system::MAX_EVENTS;
use nalgebra::SVector;

#[derive(Clone, Copy, Debug)]
pub(super) struct EndMemo<const N: usize> {
    valid: bool,
    t: f64,
    y: SVector<f64, N>,
    f: SVector<f64, N>,
    g: [f64; MAX_EVENTS],
}

impl<const N: usize> Default for EndMemo<N> {
    fn default() -> Self {
        Self {
            valid: false,
            t: 0.0,
            y: SVector::zeros(),
            f: SVector::zeros(),
            g: [0.0; MAX_EVENTS],
        }
    }
}

/// Two solvers that differ only in their caches are equal.
impl<const N: usize> PartialEq for EndMemo<N> {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

impl<const N: usize> EndMemo<N> {
    /// Remembers `f` and `g` at `(t, y)`.
    pub(super) fn store(
        &mut self,
        t: f64,
        y: &SVector<f64, N>,
        f: &SVector<f64, N>,
        g: &[f64; MAX_EVENTS],
    ) {
        *self = Self {
            valid: true,
            t,
            y: *y,
            f: *f,
            g: *g,
        };
    }

    pub(super) fn forget(&mut self) {
        self.valid = false;
    }

    /// `f` and `g` if they were stored at exactly `(t, y)`.
    pub(super) fn at(
        &self,
        t: f64,
        y: &SVector<f64, N>,
    ) -> Option<(SVector<f64, N>, [f64; MAX_EVENTS])> {
        let same = self.valid
            && t.to_bits() == self.t.to_bits()
            && y.iter()
                .zip(self.y.iter())
                .all(|(a, b)| a.to_bits() == b.to_bits());
        same.then_some((self.f, self.g))
    }
}
