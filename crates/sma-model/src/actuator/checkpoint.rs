//! The actuator's checkpoint: what a copy needs to continue bit-identically
//! (parameters, the model's memory, the solver's checkpoint, time, state,
//! the switch count and the last switch), declared once as plain data. The
//! FMU's state format is written from this, not from [`Actuator`]'s fields.

use super::{Actuator, ModelError, Switch};
use crate::model::{Model, PointMemo, State};
use crate::params::{ParameterError, Parameters};
use serde::{Deserialize, Serialize};

/// An [`Actuator`] as data: [`Actuator::checkpoint`] takes one,
/// [`Actuator::restore`] continues from it bit for bit. serde writes the
/// fields in this order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    params: Parameters,
    model: Model,
    solver: radau5::Checkpoint<4>,
    time: f64,
    state: State,
    initial: (f64, f64),
    switches: u64,
    last_switch: Option<Switch>,
    steady: bool,
}

impl Actuator {
    /// The actuator's state as a [`Checkpoint`].
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            params: self.params,
            model: self.model,
            solver: self.solver.checkpoint(),
            time: self.time,
            state: self.state,
            initial: self.initial,
            switches: self.switches,
            last_switch: self.last_switch,
            steady: self.steady,
        }
    }

    /// The actuator a [`Checkpoint`] was taken of. Only the solver's part is
    /// checked here; one read from bytes may be anything, so check the whole
    /// with [`Actuator::check`] before integrating it.
    pub fn restore(c: &Checkpoint) -> Result<Self, ModelError> {
        let solver = radau5::Radau5::restore(&c.solver).map_err(|e| {
            ModelError::Parameter(ParameterError {
                name: "(state)",
                rule: e.to_string(),
            })
        })?;
        Ok(Self {
            params: c.params,
            model: c.model,
            solver,
            time: c.time,
            state: c.state,
            initial: c.initial,
            switches: c.switches,
            last_switch: c.last_switch,
            steady: c.steady,
            served: PointMemo::default(),
        })
    }
}
