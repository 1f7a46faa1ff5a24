//! The SMA actuator FMU's instance, one for both FMI versions: the FMI 2.0
//! package (`sma-actuator`, the crate at the workspace root) and the FMI 3.0
//! one (`sma-actuator-fmi3`, `fmi3/`) are thin C layers over it. It exports
//! no C function, so each cdylib exports exactly its version's.
//!
//! Inside, imports go one way: types, small -> machine, outcome, registry
//! -> settings -> variables -> simulation -> fmu_state, logger -> instance
//! (-> its children cosim, model_exchange). [`machine`] has the states and
//! the [`Function`] trait each version's table of functions implements;
//! [`logger`] sends to either version's logger callback; [`Flavour`] is what
//! else differs (the token an importer must give, the FMU state's magic).

// `!(x > 0.0)` is written on purpose throughout: NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod fmu_state;
pub mod glue;
pub mod instance;
pub mod logger;
pub mod machine;
pub mod outcome;
mod pin;
mod registry;
mod settings;
mod simulation;
mod small;
pub mod snapshot;
pub mod types;
pub mod variables;

pub use machine::{Flavour, Function, Interface, Mode};
pub use settings::TOLERANCE_RANGE;
pub use simulation::{Handles, EARLY_RETURN_TOLERANCE};
pub use variables::{GUID, INSTANTIATION_TOKEN, MODEL_IDENTIFIER};
