//! The FMU state's content, declared once: what `fmi2SerializeFMUstate`
//! writes and `fmi2DeSerializeFMUstate` reads, as a struct of its own with
//! its own format version. It is written from the instance's model part
//! ([`Simulation`]) and the model's and solver's checkpoints, never from
//! their fields, so a field either adds for itself changes no format; a
//! field added here (or to a checkpoint) does, and [`FORMAT`] goes up with
//! it (`tests/golden/format<N>.schema` pins the fields of each format).

use super::machine::Mode;
use super::settings::Settings;
use super::simulation::{Exchange, Simulation};
use serde::{Deserialize, Serialize};
use sma_model::actuator::Checkpoint;
use sma_model::limits::LimitSet;
use sma_model::Inputs;

/// The format version of [`Snapshot`]: what a serialized state's header
/// carries, and the only one this build reads (docs/versions.md).
pub const FORMAT: u32 = 6;

/// Everything needed to continue a simulation bit-identically, in the order
/// serde writes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    mode: Mode,
    settings: Settings,
    inputs: Inputs,
    rates: Inputs,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    actuator: Option<Checkpoint>,
    over_voltage: bool,
    limit_exceeded: LimitSet,
    terminated: bool,
    /// Model Exchange instances only (left out of a Co-Simulation state).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    exchange: Option<Exchange>,
}

impl Snapshot {
    /// The snapshot of an instance's model part.
    pub fn of(sim: &Simulation) -> Self {
        Self {
            mode: sim.mode,
            settings: sim.settings,
            inputs: sim.inputs,
            rates: sim.rates,
            start_time: sim.start_time,
            stop_time: sim.stop_time,
            time: sim.time,
            actuator: sim.actuator.as_ref().map(|a| a.checkpoint()),
            over_voltage: sim.over_voltage,
            limit_exceeded: sim.limit_exceeded,
            terminated: sim.terminated,
            exchange: sim.exchange.clone(),
        }
    }

    /// The model part it was taken of; not yet checked as a whole
    /// ([`Simulation::check_restored`] does that).
    pub fn restore(&self) -> Result<Simulation, String> {
        let actuator = match &self.actuator {
            Some(c) => Some(sma_model::Actuator::restore(c).map_err(|e| e.to_string())?),
            None => None,
        };
        Ok(Simulation {
            mode: self.mode,
            settings: self.settings,
            inputs: self.inputs,
            rates: self.rates,
            start_time: self.start_time,
            stop_time: self.stop_time,
            time: self.time,
            actuator,
            over_voltage: self.over_voltage,
            limit_exceeded: self.limit_exceeded,
            terminated: self.terminated,
            exchange: self.exchange.clone(),
        })
    }
}
