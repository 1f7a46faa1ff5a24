//! The Radau IIA (order 5) tableau in the form RADAU5 uses it: nodes,
//! the eigen-decomposition of `A⁻¹` that decouples the stage system, and the
//! weights of the embedded error estimate. Every value is the f64 nearest to
//! the exact one; the names are RADAU5's (Hairer & Wanner, *Solving ODEs II*,
//! IV.8).

use nalgebra::SVector;

/// Nodes c1, c2 (c3 = 1).
pub(super) const C1: f64 = 0.155_051_025_721_682_2;
pub(super) const C2: f64 = 0.644_948_974_278_317_8;
/// `c1 − 1`, `c2 − 1`, `c1 − c2`: the node differences of the collocation
/// polynomial's Newton form.
pub(super) const C1M1: f64 = -0.844_948_974_278_317_8;
pub(super) const C2M1: f64 = -0.355_051_025_721_682_2;
pub(super) const C1MC2: f64 = -0.489_897_948_556_635_6;
/// Embedded error estimator weights (times 1/h).
pub(super) const DD1: f64 = -10.048_809_399_827_416;
pub(super) const DD2: f64 = 1.382_142_733_160_749;
pub(super) const DD3: f64 = -1.0 / 3.0;
/// Eigenvalues of A⁻¹: real `U1`, complex pair `ALPH ± i BETA`.
pub(super) const U1: f64 = 3.637_834_252_744_496;
pub(super) const ALPH: f64 = 2.681_082_873_627_752;
pub(super) const BETA: f64 = 3.050_430_199_247_410_6;
/// T (T32 = 1, T33 = 0) and T⁻¹ with T⁻¹ A⁻¹ T block diagonal: RADAU5's
/// 20-digit values, written in their shortest form for the same f64.
pub(super) const T11: f64 = 0.09123239487089295;
pub(super) const T12: f64 = -0.1412552950209542;
pub(super) const T13: f64 = -0.030029194105147424;
pub(super) const T21: f64 = 0.241717932707107;
pub(super) const T22: f64 = 0.20412935229379994;
pub(super) const T23: f64 = 0.3829421127572619;
pub(super) const T31: f64 = 0.966048182615093;
pub(super) const TI11: f64 = 4.325579890063155;
pub(super) const TI12: f64 = 0.33919925181580984;
pub(super) const TI13: f64 = 0.5417705399358749;
pub(super) const TI21: f64 = -4.178718591551905;
pub(super) const TI22: f64 = -0.32768282076106237;
pub(super) const TI23: f64 = 0.47662355450055044;
pub(super) const TI31: f64 = -0.5028726349457868;
pub(super) const TI32: f64 = 2.571926949855605;
pub(super) const TI33: f64 = -0.5960392048282249;

/// Three stage vectors (`z` in the stage basis, `w` in the eigenbasis).
pub(super) type Triple<const N: usize> = [SVector<f64, N>; 3];

/// `(T⁻¹ ⊗ I) v`: stage basis to eigenbasis.
#[inline(always)]
pub(super) fn to_eigenbasis<const N: usize>(
    v1: &SVector<f64, N>,
    v2: &SVector<f64, N>,
    v3: &SVector<f64, N>,
) -> Triple<N> {
    [
        v1 * TI11 + v2 * TI12 + v3 * TI13,
        v1 * TI21 + v2 * TI22 + v3 * TI23,
        v1 * TI31 + v2 * TI32 + v3 * TI33,
    ]
}

/// `(T ⊗ I) w`: eigenbasis to stage basis (T32 = 1 and T33 = 0 folded in).
#[inline(always)]
pub(super) fn from_eigenbasis<const N: usize>(w: &Triple<N>) -> Triple<N> {
    let [w1, w2, w3] = w;
    [
        w1 * T11 + w2 * T12 + w3 * T13,
        w1 * T21 + w2 * T22 + w3 * T23,
        w1 * T31 + w2,
    ]
}
