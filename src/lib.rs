//! SMA bipennate actuator: the model of "Design and development of
//! non-magnetic hierarchical actuator powered by shape memory alloy based
//! bipennate muscle" (Joule-heated NiTi wires in a bipennate arrangement) as
//! pure Rust, a stiff integrator for it, and an FMI 2.0 unit (Co-Simulation
//! and Model Exchange).
//! This package is the FMU and nothing else (its `.so` is the FMU binary).
//!
//! Layers, each knowing nothing of the one above: [`float`] (float
//! predicates), [`solver`] (generic ODE
//! integration), [`physics`] (the paper's equations and their time
//! integration), [`protocol`] (the paper's pulsed-voltage experiment),
//! [`fmi2`] (the FMI 2.0 instance and its C functions). Beside it in the
//! workspace: `importer/` (`fmi2-importer`, a small FMI 2.0 importer the
//! tests and the CLI load the `.so` with) and `tools/`
//! (`sma-actuator-tools`: the `sma-actuator` CLI, the `.fmu` packaging, the
//! hierarchy and sensitivity studies, plots), which depend on this one.

// `!(x > 0.0)` is written on purpose throughout: NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod float;
pub mod fmi2;
pub mod physics;
pub mod protocol;
pub mod solver;
