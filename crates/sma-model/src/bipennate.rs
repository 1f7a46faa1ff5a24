//! Bipennate kinematics and force: eqs (8), (10), (11) and (12).
//!
//! Eq (10) gives the stroke from the wire stress; eq (11) gives the wire's
//! contraction strain from the stroke. Together they close the mechanics:
//! for a stress σ, modulus E and load F_L, the stroke Δx and the strain ε
//! solve both at once. That strain feeds the constitutive law (eq 2), so
//! the wire works against the compliance of its own arrangement and the
//! recovery stress is about half of the fully blocked value.
//!
//! Sign: as printed, eq (10)'s denominator is negative for every realistic
//! stress (σ sin²α ≪ E cos²α), which would make the stroke negative for a
//! pulling wire, while the paper reports positive strokes in contraction
//! and eq (11) shortens the wire for Δx > 0. We use the stroke positive in
//! contraction: Δx = l0(1−ε)(nσA cosα − K_x x0 − F_L) / (nA[E(1−ε)cos²α − σ sin²α]).
//! An external load F_L opposing the stroke adds to the spring preload.

use super::params::Parameters;
use radau5::float::positive_finite;
use serde::{Deserialize, Serialize};

/// Geometric and spring constants of the arrangement, for N hierarchy
/// levels (N = 1 is the paper's bipennate actuator; eqs 7, 9, 13 otherwise).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bipennate {
    /// l0 = l_1 of the level-1 wire (m).
    length: f64,
    /// cos α_1 and sin² α_1.
    cos: f64,
    sin2: f64,
    /// Π_{k≥2} cos α_k: how a stroke of the top arm reaches the level-1 arm
    /// (Δx_1 = Δx_N Π_{k≥2} cos α_k, the reading of eq 13); 1 for N = 1.
    upper_cos: f64,
    /// l_1 Σ_{k≥2} sin² α_k Π_{j<k} cos α_j / l_k: the upper levels'
    /// geometric-stiffness terms of eq (9), relative to level 1; 0 for N = 1.
    upper_geometric: f64,
    /// m A Π n_i (m²): the load-carrying cross-section of all wire branches
    /// of all modules.
    total_area: f64,
    spring_stiffness: f64,
    spring_preload: f64,
}

/// The closed mechanics at one point, with the sensitivities the rate form needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closure {
    /// Δx, positive in contraction (m).
    pub stroke: f64,
    /// ε of eq (11), positive in contraction (1).
    pub strain: f64,
    /// ∂ε/∂σ (1/Pa).
    pub d_strain_d_stress: f64,
    /// ∂ε/∂E (1/Pa).
    pub d_strain_d_modulus: f64,
    /// ∂ε/∂F_L (1/N).
    pub d_strain_d_load: f64,
    /// ∂Δx/∂σ, ∂Δx/∂E, ∂Δx/∂F_L at fixed nothing else (total derivatives
    /// including the strain's change).
    pub d_stroke: [f64; 3],
}

/// The closure has no solution: the stress is beyond what the geometry can carry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoEquilibrium;

impl Bipennate {
    /// The arrangement's constants for a parameter set. A pack of m modules
    /// on one arm, each with its own spring, is one arrangement with m times
    /// the wire cross-section and the spring (each module carries F_L/m).
    pub fn new(p: &Parameters) -> Self {
        let m = p.module_count();
        let (s, c) = p.pennation_angle.sin_cos();
        let mut upper_cos = 1.0;
        let mut upper_geometric = 0.0;
        let mut chain = c; // Π_{j<k} cos α_j
        for level in p.upper_levels() {
            let (sk, ck) = level.pennation_angle.sin_cos();
            upper_geometric += p.wire_length * sk * sk * chain / level.branch_length;
            chain *= ck;
            upper_cos *= ck;
        }
        Self {
            length: p.wire_length,
            cos: c,
            sin2: s * s,
            upper_cos,
            upper_geometric,
            total_area: m * (p.wire_count() * p.wire_area()),
            spring_stiffness: m * p.spring_stiffness,
            spring_preload: m * (p.spring_stiffness * p.spring_predisplacement),
        }
    }

    /// Muscle force, eqs (7)/(8): F_m = F_f Π(n_i cos α_i) − K_x (Δx + x0),
    /// F_f = σ A (N). As printed, eq (7) puts F_f inside the product, which
    /// would raise the fibre force to the N-th power; one fibre force times
    /// the geometric factor is the dimensionally right reading.
    pub fn muscle_force(&self, sigma: f64, stroke: f64) -> f64 {
        self.total_area * sigma * self.cos * self.upper_cos
            - self.spring_stiffness * stroke
            - self.spring_preload
    }

    /// ∂F_m/∂σ and ∂F_m/∂Δx.
    pub fn muscle_force_slopes(&self) -> (f64, f64) {
        (
            self.total_area * self.cos * self.upper_cos,
            -self.spring_stiffness,
        )
    }

    /// Solves eqs (10) and (11) together (eq 9 and the level-1 kinematics for
    /// N levels) for (Δx, ε) by Newton's method on q = l/l0 = 1 − ε, from
    /// q = 1; returns the point and its sensitivities.
    #[inline(always)]
    pub fn close(&self, sigma: f64, modulus: f64, load: f64) -> Result<Closure, NoEquilibrium> {
        let net = self.net(sigma, load);
        let mut q = 1.0;
        for _ in 0..50 {
            let w = self.stiffness(q, sigma, modulus);
            if !positive_finite(w) {
                return Err(NoEquilibrium);
            }
            let z = q * net / w;
            let z1 = z * self.upper_cos;
            let dz_dq = -net * sigma * self.sin2 / (w * w);
            let h = q * q - 1.0 - z1 * z1 + 2.0 * z1 * self.cos;
            let h_q = 2.0 * q + 2.0 * (self.cos - z1) * self.upper_cos * dz_dq;
            let dq = h / h_q;
            q -= dq;
            if !positive_finite(q) {
                return Err(NoEquilibrium);
            }
            if dq.abs() <= 1e-15 {
                return Ok(self.sensitivities(q, sigma, modulus, net));
            }
        }
        Err(NoEquilibrium)
    }

    /// Net pulling force per unit wire area,
    /// N' = σ cos α_1 Π_{k≥2} cos α_k − (K_x x0 + F_L)/(A Π n_i) (Pa).
    fn net(&self, sigma: f64, load: f64) -> f64 {
        sigma * self.cos * self.upper_cos - (self.spring_preload + load) / self.total_area
    }

    /// W = E q cos²α_1 − σ sin²α_1 − σ q S: eq (9)'s bracket times l_1 q
    /// (sign turned so that W > 0 for a pulling wire); then
    /// Δx / l0 = z = q N' / W, and eq (11) reads
    /// H(q) = q² − 1 − z_1² + 2 z_1 cos α_1 = 0 with z_1 = z Π_{k≥2} cos α_k.
    fn stiffness(&self, q: f64, sigma: f64, modulus: f64) -> f64 {
        modulus * q * self.cos * self.cos - sigma * self.sin2 - sigma * q * self.upper_geometric
    }

    #[inline(always)]
    fn sensitivities(&self, q: f64, sigma: f64, modulus: f64, net: f64) -> Closure {
        let c = self.cos;
        let s2 = self.sin2;
        let cu = self.upper_cos;
        let w = self.stiffness(q, sigma, modulus);
        let z = q * net / w;
        let z1 = z * cu;
        let w2 = w * w;
        // Partial derivatives of z at fixed q.
        let dz_dq = -net * sigma * s2 / w2;
        let dz_ds = q * (c * cu * w + net * (s2 + q * self.upper_geometric)) / w2;
        let dz_de = -q * q * net * c * c / w2;
        let dz_df = -q / (self.total_area * w);
        // Implicit function theorem on H(q; x) = 0: dq/dx = −H_x / H_q.
        let h_q = 2.0 * q + 2.0 * (c - z1) * cu * dz_dq;
        let k = 2.0 * (c - z1) * cu / h_q; // ε = 1 − q, so dε/dx = k ∂z/∂x
        let de = [k * dz_ds, k * dz_de, k * dz_df];
        // Total dz/dx = ∂z/∂x + ∂z/∂q dq/dx, dq/dx = −dε/dx.
        let d_stroke = [0, 1, 2].map(|i| {
            let partial = [dz_ds, dz_de, dz_df][i];
            self.length * (partial - dz_dq * de[i])
        });
        Closure {
            stroke: self.length * z,
            strain: 1.0 - q,
            d_strain_d_stress: de[0],
            d_strain_d_modulus: de[1],
            d_strain_d_load: de[2],
            d_stroke,
        }
    }

    /// Strain rate of eqs (12)/(13) for a top-arm stroke rate at stroke Δx:
    /// the exact time derivative of eq (11) with Δx_1 = Δx Π_{k≥2} cos α_k.
    /// (Eqs 12–13 as printed are its form for small strokes.) The closure
    /// must agree with it; the tests check that.
    pub fn strain_rate(&self, stroke: f64, stroke_rate: f64) -> f64 {
        let l0 = self.length;
        let x1 = stroke * self.upper_cos;
        let l = (l0 * l0 + x1 * x1 - 2.0 * l0 * x1 * self.cos).sqrt();
        stroke_rate * self.upper_cos * (l0 * self.cos - x1) / (l0 * l)
    }
}
