//! SMA bipennate actuator: the model of "Design and development of
//! non-magnetic hierarchical actuator powered by shape memory alloy based
//! bipennate muscle" as an FMI 2.0 unit (Co-Simulation and Model Exchange).
//! This package is the FMU and nothing else (its `.so` is the FMU binary).
//!
//! The layers below it are crates of their own, so the compiler keeps the
//! direction: `radau5` (the stiff integrator, nothing of SMA or FMI) ←
//! `sma-model` (the paper's equations, their time integration and the
//! pulsed-voltage protocol, nothing of FMI) ← this package ([`fmi2`]: the
//! instance, its state machine and its C functions). Beside it in the
//! workspace: `importer/` (`fmi2-importer`, the small FMI 2.0 importer the
//! tests and the CLI load the `.so` with) and `tools/` (`sma-actuator-tools`:
//! the `sma-actuator` CLI, the `.fmu` packaging, the studies, plots).

// `!(x > 0.0)` is written on purpose throughout: NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod fmi2;
