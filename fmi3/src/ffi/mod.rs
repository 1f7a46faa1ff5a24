//! The FMI 3.0 functions, with the exact names and signatures of
//! fmi3Functions.h (all 75: an importer may look every one up). Pure glue,
//! as the 2.0 layer: each runs through [`guard`](sma_instance::glue::guard)
//! (`catch_unwind`, the registry lookup of its `fmi3Instance`, a panic as
//! fmi3Fatal), checks its array and out pointers for NULL and its counts,
//! and delegates to one instance operation, whose state check is the
//! instance's `run` over the 3.0 table ([`crate::machine`]).
//!
//! - [`common`]: version, logging, instantiation, initialization, FMU
//!   states, directional and adjoint derivatives;
//! - [`values`]: fmi3Get/Set of every type;
//! - [`cosim`], [`model_exchange`]: the functions of one interface;
//! - [`unsupported`]: clocks, configuration, per-element dependencies and
//!   Scheduled Execution, which this FMU has not: checked, and refused
//!   with a message.

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)] // the safety contract is the FMI standard's
#![allow(clippy::too_many_arguments)] // the signatures are the standard's

pub mod common;
pub mod cosim;
pub mod model_exchange;
pub mod unsupported;
pub mod values;

pub use common::*;
pub use cosim::*;
pub use model_exchange::*;
pub use unsupported::*;
pub use values::*;

/// A C `bool` argument: anything but 0 is true (never UB for a foreign byte).
fn flag(b: crate::types::fmi3Boolean) -> bool {
    b != crate::types::fmi3False
}
