//! The tools around the `sma-actuator` FMU (the workspace's root package):
//! [`package`] (the `.fmu` archive and its documentation page),
//! [`options`] (checks of numeric options that name the option) and
//! [`studies`] (the hierarchy study and the sensitivity sweep, with their
//! plots), used by the `sma-actuator` command line (src/bin/sma-actuator).
//! They run the model through the FMU package's Rust API, or through its
//! `.so` with `fmi2-importer` (`simulate --fmu`).

// `!(x > 0.0)` is written on purpose throughout: NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod binary_check;
pub mod options;
pub mod package;
pub mod sizing;
pub mod studies;
