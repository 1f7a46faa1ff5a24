//! The wire as a thermal and electrical body: eq (6) and the phase-dependent
//! resistance over the whole series wire (n branches of l0), for the whole
//! pack: m modules heat and cool alike, so the pack is one thermal body m
//! times a module's, and across the supply its resistance is s²/m times a
//! module's (s in series, m/s strings in parallel). Then V²/R is the pack's
//! power and the heat balance per module is the module's at V/s.

use super::convection;
use super::model::Inputs;
use super::params::{ConvectionModel, Parameters};
use serde::{Deserialize, Serialize};

/// Lumped thermal and electrical constants of the whole wire.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wire {
    /// m c_p of the pack's wire (J/K).
    pub heat_capacity: f64,
    /// h_T A_c over the curved surface (W/K): the fixed-coefficient model's.
    pub conductance: f64,
    /// How the wire loses heat to the air.
    pub cooling: Cooling,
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
        let m = p.module_count();
        let mass = m * p.wire_mass();
        let pack = p.pack_resistance_factor();
        let surface = m * p.wire_surface();
        Self {
            heat_capacity: mass * p.specific_heat,
            conductance: p.convection_coefficient * surface,
            cooling: Cooling::new(p, surface),
            latent: mass * p.latent_heat,
            resistance_martensite: l_over_a * p.martensite_resistivity * pack,
            resistance_austenite: l_over_a * p.austenite_resistivity * pack,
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

    /// Heat lost to the air at wire temperature `t` (W): h_T A_c (T − T∞)
    /// with the paper's fixed h_T, or h(T, T∞, v) A_c (T − T∞) in
    /// cross-flow.
    #[inline]
    pub fn convective_loss(&self, t: f64, inputs: &Inputs) -> f64 {
        self.conductance_at(t, inputs) * (t - inputs.ambient_temperature)
    }

    /// The wire temperature (K) at which the air takes `power` (W) away:
    /// the steady state of eq (6) off a transformation. Fixed-point
    /// iteration on h(T), which varies slowly with T.
    pub fn steady_temperature(&self, power: f64, inputs: &Inputs) -> f64 {
        let ambient = inputs.ambient_temperature;
        let mut t = ambient + power / self.conductance_at(ambient, inputs);
        if let Cooling::CrossFlow(_) = self.cooling {
            for _ in 0..50 {
                t = ambient + power / self.conductance_at(t, inputs);
            }
        }
        t
    }

    /// The thermal conductance h A_c (W/K) at wire temperature `t`.
    pub fn conductance_at(&self, t: f64, inputs: &Inputs) -> f64 {
        match &self.cooling {
            Cooling::Fixed => self.conductance,
            Cooling::CrossFlow(c) => c.conductance(t, inputs),
        }
    }
}

/// The heat transfer to the air (`convection_model`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Cooling {
    /// 1: the paper's fixed h_T ([`Wire::conductance`]).
    Fixed,
    /// 2: forced and natural convection of a wire in cross-flow.
    CrossFlow(CrossFlow),
}

impl Cooling {
    /// `surface`: A_c of the pack's wire (m²).
    fn new(p: &Parameters, surface: f64) -> Self {
        match p.convection() {
            ConvectionModel::FixedCoefficient => Self::Fixed,
            ConvectionModel::CrossFlow => Self::CrossFlow(CrossFlow {
                diameter: p.wire_diameter,
                surface,
                yaw_factor: convection::yaw_factor(p.flow_yaw_angle, AXIAL_COOLING_RATIO),
                shielding_factor: p.shielding_factor,
                emissivity: p.emissivity,
            }),
        }
    }
}

/// The cross-flow model's constants ([`convection`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CrossFlow {
    /// d (m).
    pub diameter: f64,
    /// A_c = π d L of the pack's wire (m²).
    pub surface: f64,
    /// The effective share of the stream's speed for a wire at
    /// `flow_yaw_angle` ([`convection::yaw_factor`]); 1 straight across.
    pub yaw_factor: f64,
    /// The fraction of `air_velocity` that reaches the wires.
    pub shielding_factor: f64,
    /// ε of the radiation to surroundings at T∞; 0 = none.
    pub emissivity: f64,
}

/// Champagne, Sleicher & Wehrmann's (1967) k for a yawed wire of
/// length/diameter about 200 (the actuator's wires: 83 mm / 0.51 mm = 163).
pub const AXIAL_COOLING_RATIO: f64 = 0.2;

impl CrossFlow {
    /// (h_conv + h_rad) A_c (W/K) at wire temperature `t`.
    #[inline]
    pub fn conductance(&self, t: f64, inputs: &Inputs) -> f64 {
        let ambient = inputs.ambient_temperature;
        let velocity = (self.shielding_factor * inputs.air_velocity).abs() * self.yaw_factor;
        let mut h = convection::coefficient(self.diameter, t, ambient, velocity);
        if self.emissivity != 0.0 {
            h += convection::radiation_coefficient(self.emissivity, t, ambient);
        }
        h * self.surface
    }
}

/// Joule heating V²/R (W).
pub fn joule_power(voltage: f64, resistance: f64) -> f64 {
    voltage * voltage / resistance
}
