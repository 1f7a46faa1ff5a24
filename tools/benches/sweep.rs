//! Wall time of the default 2500-sample sensitivity sweep (`cargo bench
//! --bench sweep`), and the accuracy its speed settings cost: the peak
//! force at the sweep's output step and tolerance against a 0.01 s grid
//! (same tolerance) and against rtol 1e-8 (same grid), on every 10th sample.

use rayon::prelude::*;
use sma_actuator_tools::studies::evaluate;
use sma_actuator_tools::studies::sweep::{
    design_points, run_sweep, setup, SweepConfig, FACTOR_COUNT,
};
use std::time::Instant;

/// Every how many samples the accuracy check takes one.
const STRIDE: usize = 10;

/// A relative change counted as large.
const LARGE: f64 = 5e-3;

fn main() {
    let config = SweepConfig::default();
    // One untimed warm-up sweep: page in the code, start rayon's pool.
    run_sweep(
        &SweepConfig {
            samples: 64,
            ..config
        },
        || {},
    );
    let started = Instant::now();
    let samples = run_sweep(&config, || {});
    let wall = started.elapsed().as_secs_f64();
    let ok = samples
        .iter()
        .filter(|s| s.evaluation.status.is_ok())
        .count();
    println!(
        "sweep: {} samples ({ok} ok) in {wall:.3} s wall time on {} threads \
         (rtol {:e}, output step {} s)",
        samples.len(),
        rayon::current_num_threads(),
        config.rtol,
        config.output_step
    );
    let points: Vec<_> = design_points(&config).into_iter().step_by(STRIDE).collect();
    let fine_grid = SweepConfig {
        output_step: 0.01,
        ..config
    };
    let fine_tol = SweepConfig {
        rtol: 1e-8,
        ..config
    };
    report("a 0.01 s grid", &changes(&points, &config, &fine_grid));
    report("rtol 1e-8", &changes(&points, &config, &fine_tol));
}

/// The peak force of one sample, if the run is ok.
fn peak(values: &[f64; FACTOR_COUNT], c: &SweepConfig) -> Option<f64> {
    let (params, protocol) = setup(values, c.output_step);
    let e = evaluate(&params, &protocol, c.rtol);
    e.status.is_ok().then_some(e.peaks.force)
}

/// |F(fast) − F(reference)| / F(reference) over the samples ok in both,
/// sorted, and how many samples were ok in exactly one of the two.
fn changes(
    points: &[[f64; FACTOR_COUNT]],
    fast: &SweepConfig,
    reference: &SweepConfig,
) -> (Vec<f64>, usize) {
    let pairs: Vec<_> = points
        .par_iter()
        .map(|v| (peak(v, fast), peak(v, reference)))
        .collect();
    let mut rel: Vec<f64> = pairs
        .iter()
        .filter_map(|p| match p {
            (Some(a), Some(b)) => Some(((a - b) / b).abs()),
            _ => None,
        })
        .collect();
    rel.sort_by(f64::total_cmp);
    let flips = pairs
        .iter()
        .filter(|(a, b)| a.is_some() != b.is_some())
        .count();
    (rel, flips)
}

fn report(what: &str, (rel, flips): &(Vec<f64>, usize)) {
    if rel.is_empty() {
        println!("peak force against {what}: no sample ok in both");
        return;
    }
    let large = rel.iter().filter(|&&r| r > LARGE).count();
    println!(
        "peak force against {what}, {} samples: median change {:.1e}, 99th percentile {:.1e}, \
         {large} above {} %, {flips} ok in only one of the two",
        rel.len(),
        rel[rel.len() / 2],
        rel[rel.len() * 99 / 100],
        LARGE * 100.0
    );
}
