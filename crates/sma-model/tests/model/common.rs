//! Shared helpers for the model tests.
#![allow(dead_code)]

use radau5::SolverConfig;
use sma_model::protocol::{self, CycleFigures, Protocol, Sample, Summary};
use sma_model::{Actuator, Parameters};

/// Solver settings with relative (and absolute) tolerance `rtol`.
pub fn config(rtol: f64) -> SolverConfig {
    SolverConfig {
        rtol,
        atol: rtol,
        ..SolverConfig::default()
    }
}

/// Runs the paper's protocol; returns every sample and the per-cycle figures.
pub fn run_paper(params: Parameters, rtol: f64) -> (Vec<Sample>, Vec<CycleFigures>, Actuator) {
    run_protocol(params, rtol, Protocol::default())
}

/// Runs a protocol from the initial state.
pub fn run_protocol(
    params: Parameters,
    rtol: f64,
    protocol: Protocol,
) -> (Vec<Sample>, Vec<CycleFigures>, Actuator) {
    let mut a = Actuator::new(params, config(rtol)).expect("valid parameters");
    let mut samples = Vec::new();
    let mut summary = Summary::new(protocol);
    protocol::run(&mut a, &protocol, params.ambient_temperature, 0.0, |s| {
        summary.add(s);
        samples.push(*s);
    })
    .expect("the protocol runs");
    (samples, summary.cycles().to_vec(), a)
}

/// |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Degrees Celsius of a temperature in kelvin.
pub fn celsius(k: f64) -> f64 {
    k - sma_model::KELVIN_OFFSET
}
