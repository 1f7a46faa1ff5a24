//! Cost of the physics per communication step for the paper protocol.
//!
//! Prints, for communication steps of 1 ms, 10 ms and 0.1 s: wall time per
//! step, internal solver steps and rejections per communication step, and heap
//! allocations per step (counted by a global allocator); the same for a day
//! of 60 s steps and a month of 900 s steps of a building master (5 V in two
//! 900 s windows a day, the ambient set anew every step), and the month once
//! more at rtol 1e-6 (a building master's tolerance) with its largest
//! deviations from the rtol 1e-8 month; one step of 1e6 s and 1e7 s at 0 V;
//! then the cost of the FMU's C boundary ([`fmi_boundary`]). Never asserts
//! time.

mod fmi_boundary;

use radau5::SolverConfig;
use sma_model::protocol::Protocol;
use sma_model::{Actuator, Inputs, Parameters};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

struct Figures {
    wall_per_step: f64,
    steps: u64,
    internal: u64,
    rejected: u64,
    allocations: u64,
}

fn run(step: f64, params: Parameters) -> Figures {
    let protocol = Protocol {
        output_step: step,
        ..Protocol::default()
    };
    let grid = protocol.grid();
    let mut a = Actuator::new(params, config(1e-8)).expect("valid");
    let ambient = params.ambient_temperature;
    let mut sink = 0.0;
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let start = Instant::now();
    for (i, &t) in grid.iter().enumerate() {
        if i > 0 {
            a.advance_to(t).expect("runs");
        }
        let inputs = Inputs {
            voltage: protocol.voltage_at(t),
            ambient_temperature: ambient,
            load_force: 0.0,
            air_velocity: 0.0,
        };
        a.set_inputs(inputs).expect("finite");
        sink += a.outputs().muscle_force;
    }
    let wall = start.elapsed().as_secs_f64();
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert!(sink.is_finite());
    let stats = a.stats();
    let steps = grid.len() as u64 - 1;
    Figures {
        wall_per_step: wall / steps as f64,
        steps,
        internal: stats.steps,
        rejected: stats.rejected,
        allocations,
    }
}

/// Wire temperature (K), stroke (m) and muscle force (N) after a step.
type Sample = [f64; 3];

/// `step`-second steps for `days` (see the module doc) at tolerance `rtol`,
/// the outputs after each step into `trace` (reserved before the count).
fn building(
    step: f64,
    days: f64,
    params: Parameters,
    rtol: f64,
    trace: &mut Vec<Sample>,
) -> Figures {
    let mut a = Actuator::new(params, config(rtol)).expect("valid");
    let n = (days * 86400.0 / step).round() as u64;
    trace.clear();
    trace.reserve(n as usize);
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let start = Instant::now();
    for k in 0..n {
        let t = k as f64 * step;
        let day = t % 86400.0;
        let on = (21600.0..22500.0).contains(&day) || (64800.0..65700.0).contains(&day);
        let inputs = Inputs {
            voltage: if on { 5.0 } else { 0.0 },
            ambient_temperature: 293.15 + 5.0 * (2.0 * std::f64::consts::PI * t / 86400.0).sin(),
            load_force: 0.0,
            air_velocity: 0.0,
        };
        a.set_inputs(inputs).expect("finite");
        a.advance_to(t + step).expect("runs");
        let o = a.outputs();
        trace.push([o.wire_temperature, o.stroke, o.muscle_force]);
    }
    let wall = start.elapsed().as_secs_f64();
    let stats = a.stats();
    Figures {
        wall_per_step: wall / n as f64,
        steps: n,
        internal: stats.steps,
        rejected: stats.rejected,
        allocations: ALLOCATIONS.load(Ordering::Relaxed) - before,
    }
}

/// The FMU's setting: `relative_tolerance` is also the absolute one.
fn config(rtol: f64) -> SolverConfig {
    SolverConfig {
        rtol,
        atol: rtol,
        ..SolverConfig::default()
    }
}

/// Largest |a − b| of each output over two traces of the same steps.
fn largest_deviation(a: &[Sample], b: &[Sample]) -> Sample {
    let mut d = [0.0f64; 3];
    for (x, y) in a.iter().zip(b) {
        for i in 0..3 {
            d[i] = d[i].max((x[i] - y[i]).abs());
        }
    }
    d
}

fn print_row(label: &str, f: &Figures) {
    println!(
        "{:>10} {:>10} {:>12.3}µs {:>14} {:>12.3} {:>12} {:>14.4}",
        label,
        f.steps,
        f.wall_per_step * 1e6,
        f.internal,
        f.internal as f64 / f.steps as f64,
        f.rejected,
        f.allocations as f64 / f.steps as f64
    );
}

fn main() {
    let params = Parameters::table1();
    println!("paper protocol (7 V, 2 cycles, 50 s), Table 1, rtol 1e-8");
    println!(
        "{:>10} {:>10} {:>14} {:>14} {:>12} {:>12} {:>14}",
        "comm step", "steps", "wall/step", "internal", "int/step", "rejected", "allocs/step"
    );
    for step in [1e-3, 1e-2, 1e-1] {
        // Warm up once, then measure the best of three runs (noisy machines).
        let _ = run(step, params);
        let f = (0..3)
            .map(|_| run(step, params))
            .min_by(|a, b| a.wall_per_step.total_cmp(&b.wall_per_step))
            .expect("three runs");
        print_row(&format!("{step}s"), &f);
    }
    println!("building master, 5 V twice a day for 900 s, ambient 293.15 K ± 5 K set every step");
    let (mut tight, mut loose) = (Vec::new(), Vec::new());
    let _ = building(900.0, 1.0, params, 1e-8, &mut tight);
    print_row("60s day", &building(60.0, 1.0, params, 1e-8, &mut tight));
    print_row(
        "900s month",
        &building(900.0, 30.0, params, 1e-8, &mut tight),
    );
    print_row(
        "rtol 1e-6",
        &building(900.0, 30.0, params, 1e-6, &mut loose),
    );
    let [dt, dx, df] = largest_deviation(&tight, &loose);
    let peak = tight.iter().map(|s| s[2].abs()).fold(0.0, f64::max);
    println!(
        "  the month at rtol 1e-6 against rtol 1e-8, largest over its {} steps: \
         |ΔT| {dt:.2e} K, |Δstroke| {dx:.2e} m, |Δforce| {df:.2e} N (peak force {peak:.3} N)",
        tight.len()
    );
    for span in [1e6, 1e7] {
        let mut a = Actuator::new(params, config(1e-8)).expect("valid");
        let start = Instant::now();
        let r = a.advance_to(span);
        let wall = start.elapsed().as_secs_f64();
        println!(
            "one step of {span:e} s at 0 V: {r:?}, {:.3} ms, T = {} K, {} internal steps",
            wall * 1e3,
            a.outputs().wire_temperature,
            a.stats().steps
        );
    }
    fmi_boundary::print();
}
