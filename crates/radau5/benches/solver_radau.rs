//! Cost of `Radau5::integrate` per co-simulation interval.
//!
//! Run with `cargo bench --bench solver_radau`: a plain `main` timed with
//! `Instant` (stable Rust has no `#[bench]`), printing figures, asserting none.

use nalgebra::{Matrix4, Vector4};
use radau5::{OdeSystem, Radau5, SolverConfig, MAX_EVENTS};
use std::hint::black_box;
use std::time::Instant;

/// Mildly stiff 4-state linear chain (time constants 1 ms … 1 s) with a
/// constant input, like a lumped thermal/mechanical actuator model.
struct Chain4 {
    with_events: bool,
}

fn a() -> Matrix4<f64> {
    Matrix4::new(
        -1000.0, 10.0, 0.0, 0.0, //
        50.0, -100.0, 5.0, 0.0, //
        0.0, 20.0, -10.0, 1.0, //
        0.0, 0.0, 2.0, -1.0,
    )
}

impl OdeSystem<4> for Chain4 {
    fn rhs(&self, _t: f64, y: &Vector4<f64>) -> Vector4<f64> {
        a() * y + Vector4::new(1000.0, 0.0, 0.0, 0.0)
    }
    fn event_count(&self) -> usize {
        if self.with_events {
            2
        } else {
            0
        }
    }
    fn events(&self, _t: f64, y: &Vector4<f64>, g: &mut [f64; MAX_EVENTS]) {
        // Thresholds never reached: the cost of watching, not of locating.
        g[0] = 1e6 - y[0];
        g[1] = y[3] + 1e6;
    }
}

fn per_interval(sys: &Chain4, config: SolverConfig, dt: f64, warmup: u32, n: u32) -> (f64, f64) {
    let mut solver = Radau5::<4>::new(config);
    let (mut t, mut y) = (0.0, Vector4::zeros());
    let mut k = 0u32;
    for _ in 0..warmup {
        k += 1;
        solver
            .integrate(sys, &mut t, &mut y, f64::from(k) * dt)
            .unwrap();
    }
    let before = solver.stats();
    let start = Instant::now();
    for _ in 0..n {
        k += 1;
        solver
            .integrate(black_box(sys), &mut t, &mut y, black_box(f64::from(k) * dt))
            .unwrap();
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / f64::from(n);
    let after = solver.stats();
    let rhs = (after.rhs_evals - before.rhs_evals) as f64 / f64::from(n);
    println!(
        "  steps/interval {:.3}, rhs/interval {rhs:.2}, LU in timed part {}, J in timed part {}",
        (after.steps - before.steps) as f64 / f64::from(n),
        after.lu_decompositions - before.lu_decompositions,
        after.jacobian_evals - before.jacobian_evals,
    );
    black_box(y);
    (ns, rhs)
}

fn main() {
    let n = if cfg!(debug_assertions) {
        2_000
    } else {
        200_000
    };
    for (name, sys) in [
        ("no events", Chain4 { with_events: false }),
        ("2 events", Chain4 { with_events: true }),
    ] {
        for rtol in [1e-6, 1e-8] {
            let config = SolverConfig {
                rtol,
                atol: rtol * 1e-2,
                ..SolverConfig::default()
            };
            println!("chain4, 1 ms intervals, {name}, rtol {rtol:e}:");
            let (ns, _) = per_interval(&sys, config, 1e-3, 1_000, n);
            println!("  {ns:.0} ns per integrate call");
        }
    }
}
