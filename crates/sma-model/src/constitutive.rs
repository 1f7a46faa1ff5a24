//! The Tanaka-type constitutive law (eqs 1–2), in one of two forms.
//!
//! Eq (2) is Tanaka's law, whose strain is an elongation. Eq (11) defines the
//! kinematic strain ε as a *contraction*, (l0 − l)/l0. The two are joined
//! with the sign the physics demands: the wire's own stiffness resists its
//! contraction, σ̇ = −E ε̇ − E ε_L ξ̇ + θ_T Ṫ with ε from eq (11). With the
//! other sign the closed system would have zero stiffness at the start
//! (the wire and the arm's compliance cancel exactly) and no solution.
//!
//! Eq (2) as printed, with a phase-dependent E(ξ), is not the time
//! derivative of any function of the state: a cycle back to the same (T, ξ)
//! does not come back to the same stress, and the cold actuator creeps with
//! every cycle. The default form integrates to the stress as a function of
//! the state, σ = E(ξ) ε_e + θ_T (T − T₀), with ε_e the elastic strain; its
//! rate is eq (2) plus the term eq (2) drops, (E_M − E_A) ξ̇ ε_e
//! (docs/modelling.md, "Over a life").

use super::params::{ConstitutiveLaw, Parameters};
use serde::{Deserialize, Serialize};

/// The constants of the constitutive law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Constitutive {
    martensite_modulus: f64,
    austenite_modulus: f64,
    /// ε_L (1).
    pub max_strain: f64,
    /// θ_T (Pa/K).
    pub theta: f64,
    /// The form integrated.
    pub form: ConstitutiveLaw,
    /// T₀: the temperature of the as-built reference state, the ambient at
    /// the start (K); the thermal stress is θ_T (T − T₀).
    pub reference_temperature: f64,
}

impl Constitutive {
    /// The law's constants for a validated parameter set.
    pub fn new(p: &Parameters) -> Self {
        Self {
            martensite_modulus: p.martensite_modulus,
            austenite_modulus: p.austenite_modulus,
            max_strain: p.max_recoverable_strain,
            theta: p.thermal_expansion_factor,
            form: p.law(),
            reference_temperature: p.ambient_temperature,
        }
    }

    /// E(ξ) = ξ E_M + (1 − ξ) E_A (Pa).
    pub fn modulus(&self, xi: f64) -> f64 {
        xi * self.martensite_modulus + (1.0 - xi) * self.austenite_modulus
    }

    /// dE/dξ = E_M − E_A (Pa).
    pub fn modulus_slope(&self) -> f64 {
        self.martensite_modulus - self.austenite_modulus
    }

    /// ε_e = (σ − θ_T (T − T₀)) / E(ξ): the elastic strain (an elongation)
    /// that carries the stress at (T, σ) with modulus `modulus` (1).
    pub fn elastic_strain(&self, modulus: f64, sigma: f64, temp: f64) -> f64 {
        (sigma - self.theta * (temp - self.reference_temperature)) / modulus
    }

    /// k, the coefficient of −E ξ̇ in the closed stress rate
    /// σ̇ = −E ∂ε/∂σ σ̇ − E k ξ̇ + θ_T Ṫ + …, where ∂ε/∂E (`d_strain_d_modulus`,
    /// from the kinematics) is the strain's response to the modulus change:
    /// eq (2) gives k = ε_L + ∂ε/∂E · dE/dξ; the integrated law adds
    /// (E_M − E_A) ξ̇ ε_e to σ̇, i.e. −dE/dξ · ε_e / E to k.
    #[inline(always)]
    pub fn xi_coefficient(
        &self,
        d_strain_d_modulus: f64,
        modulus: f64,
        sigma: f64,
        temp: f64,
    ) -> f64 {
        let k = self.max_strain + d_strain_d_modulus * self.modulus_slope();
        match self.form {
            ConstitutiveLaw::PaperRate => k,
            ConstitutiveLaw::Integrated => {
                k - self.modulus_slope() * self.elastic_strain(modulus, sigma, temp) / modulus
            }
        }
    }
}
