//! The step a served point came from (see `ahead`): what the solver keeps,
//! and serialises, to serve the next request from the same step or to redo
//! it exactly. Its own file so that `radau5` (which holds it) and `ahead`
//! (which fills it) both import it and not each other.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// The step past the caller's point that served it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Ahead<const N: usize> {
    /// The point served last: the caller continues from exactly there.
    pub(super) served_t: f64,
    pub(super) served_y: SVector<f64, N>,
    /// The start of the step whose polynomial served it (its end is
    /// `Radau5::end_t`, `end_y`).
    pub(super) t0: f64,
    pub(super) y0: SVector<f64, N>,
    /// The step ends on a sign change of this event function.
    pub(super) event: Option<usize>,
}

impl<const N: usize> Ahead<N> {
    /// `(t, y)` is, bit for bit, the point served last.
    pub(super) fn is_at(&self, t: f64, y: &SVector<f64, N>) -> bool {
        t.to_bits() == self.served_t.to_bits() && bits_equal(y, &self.served_y)
    }
}

/// `a` and `b` are equal bit for bit.
pub(super) fn bits_equal<const N: usize>(a: &SVector<f64, N>, b: &SVector<f64, N>) -> bool {
    a.iter()
        .zip(b.iter())
        .all(|(x, y)| x.to_bits() == y.to_bits())
}
