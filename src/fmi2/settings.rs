//! The values a master may set before initialization: the paper's
//! parameters and the FMU's own (tolerance, validity limits). Plain data,
//! below the variable table that binds each parameter to a field here.

use crate::physics::Parameters;
use serde::{Deserialize, Serialize};

/// The values a master may set before initialization.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Table 1; its `ambient_temperature` is replaced by the input's value
    /// at fmi2ExitInitializationMode.
    pub params: Parameters,
    pub relative_tolerance: f64,
    pub max_wire_temperature: f64,
    /// Validity limit of |voltage| (V): beyond it a warning, once per crossing.
    pub max_voltage: f64,
    /// Yield strength of the wire (Pa): a step ending above it is discarded.
    pub yield_stress: f64,
    /// `relative_tolerance` was set explicitly: it then wins over the
    /// tolerance of fmi2SetupExperiment.
    pub tolerance_set: bool,
}

impl Settings {
    /// `params` with the FMU's own settings at zero (not yet their start
    /// values, which come from the variable table).
    pub fn unset(params: Parameters) -> Self {
        Self {
            params,
            relative_tolerance: 0.0,
            max_wire_temperature: 0.0,
            max_voltage: 0.0,
            yield_stress: 0.0,
            tolerance_set: false,
        }
    }
}
