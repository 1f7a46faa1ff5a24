//! What the designer asks for: the damper, how fast, from which supply, in
//! which air, within which limits of the wire.

use super::damper::Damper;
use sma_model::Inputs;

/// The sizing request, in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Request {
    pub damper: Damper,
    /// Longest time to open, from the command to within 2 % of the rotation (s).
    pub open_time: f64,
    /// Longest time to close, from power off to within 2 % of closed (s).
    pub close_time: f64,
    /// Supply voltage across the pack (V, DC or AC rms).
    pub supply_voltage: f64,
    /// Most power the supply may deliver (W; VA for an AC supply).
    pub power_budget: f64,
    /// Ambient temperatures the damper must work in (K): it opens at the
    /// coldest (slowest to heat) and closes at the hottest (slowest to cool).
    pub ambient_range: (f64, f64),
    /// Air speed at the pack (m/s; the cross-flow convection model).
    pub air_velocity: f64,
    /// The fraction of it that reaches the wires (the FMU's
    /// `shielding_factor`: 1 bare wires, less in a housing).
    pub shielding_factor: f64,
    /// Highest wire stress in service, for cycle life (Pa).
    pub design_stress: f64,
    /// Highest wire temperature the controller allows (K).
    pub max_wire_temperature: f64,
    /// Time the blade is held open between opening and closing, over which
    /// the holding power is measured (s).
    pub hold_time: f64,
    /// The co-simulation's communication step (s).
    pub step: f64,
    /// Hours a day the damper is held open, for the day's energy (h).
    pub open_hours: f64,
}

impl Request {
    /// The inputs of an unpowered, unloaded wire in the request's air at
    /// `ambient` (K): what the convection of a steady state is taken at.
    pub fn air(&self, ambient: f64) -> Inputs {
        Inputs {
            voltage: 0.0,
            ambient_temperature: ambient,
            load_force: 0.0,
            air_velocity: self.air_velocity,
        }
    }
}

/// How close to the stop counts as open or closed (fraction of the rotation).
pub const ARRIVAL: f64 = 0.02;
