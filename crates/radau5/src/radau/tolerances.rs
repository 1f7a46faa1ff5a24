//! Tolerances and limits derived once from a [`SolverConfig`].

use crate::system::SolverConfig;
use serde::{Deserialize, Serialize};

/// Unit roundoff as RADAU5 uses it (`UROUND`).
pub(super) const UNIT_ROUNDOFF: f64 = 1e-16;

/// What the step needs of a [`SolverConfig`], sanitised and transformed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Derived {
    /// RADAU5's transformed tolerances `rtol' = 0.1·rtol^(2/3)`,
    /// `atol' = rtol'·atol/rtol`: the embedded estimate is of lower order than
    /// the method, and this makes the achieved global error track `rtol`.
    pub(super) rtol: f64,
    pub(super) atol: f64,
    /// Newton stopping tolerance (RADAU5's `FNEWT`; the serialised name).
    #[serde(rename = "fnewt")]
    pub(super) newton_tol: f64,
    /// The user's tolerances, sanitised (for the initial step guess).
    pub(super) rtol_user: f64,
    pub(super) atol_user: f64,
    /// `config.h_max`, or `f64::MAX` (none) if that is not a positive number.
    pub(super) h_max: f64,
}

impl Derived {
    /// For steps that land on the requested times.
    pub(super) fn new(c: &SolverConfig) -> Self {
        Self::with(c, |rtol_user| 0.1 * libm::pow(rtol_user, 2.0 / 3.0))
    }

    /// For steps whose collocation polynomial serves requested times inside
    /// them (`ahead`): the polynomial is of order 3 inside the step, the
    /// order of the embedded estimate, not of the step's end (order 5), so
    /// the estimate is held to the user's tolerance itself, untransformed;
    /// a served point is then about as accurate as a landed one.
    pub(super) fn for_dense_output(c: &SolverConfig) -> Self {
        Self::with(c, |rtol_user| rtol_user)
    }

    /// The tolerances with the estimate's relative tolerance `transform(rtol)`.
    fn with(c: &SolverConfig, transform: impl Fn(f64) -> f64) -> Self {
        // Below ~10 ulp the method cannot deliver; NaN falls to the tight end.
        let rtol_user = if c.rtol >= 1e-14 {
            c.rtol.min(1.0)
        } else {
            1e-14
        };
        let atol_user = if c.atol > 0.0 { c.atol } else { 0.0 };
        let rtol = transform(rtol_user);
        let atol = rtol * (atol_user / rtol_user);
        let newton_tol = (10.0 * UNIT_ROUNDOFF / rtol).max(0.03f64.min(rtol.sqrt()));
        // f64::MAX, not infinity: the state serialises to JSON, which has none.
        let h_max = if c.h_max > 0.0 { c.h_max } else { f64::MAX };
        Self {
            rtol,
            atol,
            newton_tol,
            rtol_user,
            atol_user,
            h_max,
        }
    }
}
