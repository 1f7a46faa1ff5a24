//! What `simulate` drives: the native physics or an FMU, behind one trait,
//! stepped by one loop so that both see exactly the same calls.

use crate::guard::Guard;
use crate::inputs::Schedule;
use radau5::SolverConfig;
use sma_model::protocol::Sample;
use sma_model::{Actuator, Inputs, Outputs, Parameters};
use std::error::Error;

/// Result type of the plants.
pub type Res<T> = Result<T, Box<dyn Error>>;

/// A simulated actuator that can be stepped between communication points.
pub trait Plant {
    /// Sets the inputs from the current time on.
    fn set_inputs(&mut self, inputs: Inputs) -> Res<()>;
    /// Integrates to the communication point `t`, landing exactly on it.
    fn advance_to(&mut self, t: f64) -> Res<()>;
    /// The outputs at the current time.
    fn outputs(&mut self) -> Res<Outputs>;
    /// One line on what ran and what it cost (after the run).
    fn describe(&self) -> String;
}

/// Runs the schedule on its `grid` ([`Schedule::grid`]): at every point
/// (t = 0, each switch time and each input-file jump included) set the inputs the schedule applies from
/// there on, record the outputs, then advance to the next point. Each jump
/// falls exactly on a communication point. Every sample passes `guard`
/// (the validity limits); a sample it refuses ends the run before it.
pub fn run(
    plant: &mut dyn Plant,
    schedule: &Schedule,
    grid: &[f64],
    guard: &mut Guard,
) -> Res<Vec<Sample>> {
    let mut samples = Vec::with_capacity(grid.len());
    for (i, &t) in grid.iter().enumerate() {
        if i > 0 {
            plant.advance_to(t)?;
        }
        let inputs = schedule.at(t);
        plant.set_inputs(inputs)?;
        let sample = Sample {
            time: t,
            voltage: inputs.voltage,
            outputs: plant.outputs()?,
        };
        if !guard.accept(&sample) {
            break;
        }
        samples.push(sample);
    }
    Ok(samples)
}

/// The solver settings of a relative tolerance, as the FMU maps its
/// `relative_tolerance` (one implementation, the studies').
pub use sma_actuator_tools::studies::evaluate::solver_config;

/// The model itself, called directly.
pub struct Native {
    actuator: Actuator,
}

impl Native {
    /// A fresh actuator at t = 0.
    pub fn new(params: Parameters, config: SolverConfig) -> Res<Self> {
        Ok(Self {
            actuator: Actuator::new(params, config)?,
        })
    }
}

impl Plant for Native {
    fn set_inputs(&mut self, inputs: Inputs) -> Res<()> {
        // Unchanged inputs are a no-op inside set_inputs: the solver only
        // restarts at a real jump.
        self.actuator.set_inputs(inputs)?;
        Ok(())
    }

    fn advance_to(&mut self, t: f64) -> Res<()> {
        Ok(self.actuator.advance_to(t)?)
    }

    fn outputs(&mut self) -> Res<Outputs> {
        Ok(self.actuator.outputs())
    }

    fn describe(&self) -> String {
        let s = self.actuator.stats();
        format!(
            "native physics (advance_to on the output grid): {} steps, {} rejected, {} branch switches",
            s.steps,
            s.rejected,
            self.actuator.switches()
        )
    }
}
