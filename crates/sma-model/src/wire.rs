//! The wire as a thermal and electrical body: eq (6) and the phase-dependent
//! resistance over the whole series wire (n branches of l0).

use super::params::Parameters;
use serde::{Deserialize, Serialize};

/// Lumped thermal and electrical constants of the whole wire.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wire {
    /// m c_p (J/K).
    pub heat_capacity: f64,
    /// h_T A_c over the curved surface (W/K).
    pub conductance: f64,
    /// m ΔH (J): latent heat of a full transformation of the whole wire.
    pub latent: f64,
    /// (L/A) r_M (Ω).
    resistance_martensite: f64,
    /// (L/A) r_A (Ω).
    resistance_austenite: f64,
}

impl Wire {
    /// The constants of eq (6) for a parameter set.
    pub fn new(p: &Parameters) -> Self {
        let l_over_a = p.total_wire_length() / p.wire_area();
        let mass = p.wire_mass();
        Self {
            heat_capacity: mass * p.specific_heat,
            conductance: p.convection_coefficient * p.wire_surface(),
            latent: mass * p.latent_heat,
            resistance_martensite: l_over_a * p.martensite_resistivity,
            resistance_austenite: l_over_a * p.austenite_resistivity,
        }
    }

    /// R = (L/A)[ξ r_M + (1 − ξ) r_A] (Ω).
    pub fn resistance(&self, xi: f64) -> f64 {
        xi * self.resistance_martensite + (1.0 - xi) * self.resistance_austenite
    }

    /// dR/dξ (Ω).
    pub fn resistance_slope(&self) -> f64 {
        self.resistance_martensite - self.resistance_austenite
    }

    /// Convective loss h_T A_c (T − T∞) (W).
    pub fn convective_loss(&self, t: f64, ambient: f64) -> f64 {
        self.conductance * (t - ambient)
    }

    /// Thermal time constant m c_p / (h_T A_c) (s).
    pub fn time_constant(&self) -> f64 {
        self.heat_capacity / self.conductance
    }
}

/// Joule heating V²/R (W).
pub fn joule_power(voltage: f64, resistance: f64) -> f64 {
    voltage * voltage / resistance
}
