//! The paper's model, and only the paper: no FMI, no FFI, no I/O.
//!
//! `params` is Table 1; `wire` the heat balance (eq 6); `kinetics` the phase
//! laws (eqs 3–5); `constitutive` the stress law (eqs 1–2); `bipennate` the
//! kinematics and force (eqs 8, 10–12); `model` assembles them into one ODE
//! system; `actuator` runs it in time; `limits` is the validity envelope
//! (yield, temperature, slack wire, voltage) every user of the model checks;
//! `protocol` is the paper's pulsed-voltage experiment; `convection` the
//! correlations of natural, forced and mixed convection from the thin wire
//! to air (an h that depends on T and the air velocity, not yet used by eq
//! 6). The time integration is the `radau5` crate's; this crate knows
//! nothing of FMI.

// `!(x > 0.0)` is written on purpose throughout: NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod actuator;
pub mod bipennate;
pub mod constitutive;
pub mod convection;
pub mod kinetics;
pub mod limits;
pub mod model;
pub mod params;
pub mod protocol;
pub mod wire;

pub use actuator::{Actuator, EnergyBalance, InputSensitivities, ModelError, OutputRates, Outputs};
pub use kinetics::Branch;
pub use limits::{Indicators, Limit, LimitSet};
pub use model::Inputs;
pub use params::{ConvectionModel, ParameterError, Parameters, KELVIN_OFFSET};
