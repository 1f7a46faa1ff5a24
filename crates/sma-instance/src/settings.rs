//! The values a master may set before initialization: the paper's
//! parameters and the FMU's own (tolerance, validity limits). Plain data,
//! below the variable table that binds each parameter to a field here.

use serde::{Deserialize, Serialize};
use sma_model::Parameters;

/// The values a master may set before initialization.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Table 1; its `ambient_temperature` is replaced by the input's value
    /// at fmi2ExitInitializationMode.
    pub params: Parameters,
    pub relative_tolerance: f64,
    /// What a step that crosses a validity limit does (`limit_action`).
    pub limit_action: LimitAction,
    /// `relative_tolerance` was set explicitly: it then wins over the
    /// tolerance of fmi2SetupExperiment.
    pub tolerance_set: bool,
}

/// The range of `relative_tolerance`: tighter than 1e-12 the integrator
/// works at the rounding of its state; looser than 1e-3 the results drift
/// visibly (at 0.5 the paper's cycle-2 peak force is 227.2 N, not 222.6 N).
/// A tolerance given to fmi2SetupExperiment outside it is clamped to it
/// with a warning.
pub const TOLERANCE_RANGE: (f64, f64) = (1e-12, 1e-3);

impl Settings {
    /// `params` with the FMU's own settings at zero (not yet their start
    /// values, which come from the variable table).
    pub fn unset(params: Parameters) -> Self {
        Self {
            params,
            relative_tolerance: 0.0,
            limit_action: LimitAction::Warn,
            tolerance_set: false,
        }
    }
}

/// `limit_action`: what a step that ends beyond a validity limit (yield,
/// temperature, slack wire) does. Non-finite values are an fmi2Error in
/// either case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum LimitAction {
    /// 1: the step completes with fmi2Warning (logged once per crossing);
    /// `limit_exceeded` shows the limits passed.
    Warn = 1,
    /// 2: the step returns fmi2Discard, the instance stays at the step's
    /// start and fmi2GetBooleanStatus(fmi2Terminated) answers true.
    Discard = 2,
}

impl LimitAction {
    /// The action of the enumeration value `value`, if there is one.
    pub fn from_i32(value: i32) -> Option<Self> {
        match value {
            1 => Some(Self::Warn),
            2 => Some(Self::Discard),
            _ => None,
        }
    }
}
