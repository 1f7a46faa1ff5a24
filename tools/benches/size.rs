//! Throughput of `sma-actuator size` (`cargo bench -p sma-actuator-tools
//! --bench size`): candidates per minute through the whole search (module
//! characterisation, screens, closed-loop co-simulation of the survivors)
//! on the default 2 N·m request and on the largest damper a pack drives at
//! 100 VA (0.22 N·m, where a thousand candidates reach the co-simulation),
//! and co-simulations per minute; each on one thread and on every core in
//! the same run, the one-thread figure as the reference. The target is
//! 10⁴ candidates per minute on 2 cores.

use clap::Parser;
use sma_actuator_tools::sizing::command::SizeArgs;
use sma_actuator_tools::sizing::search;
use std::time::Instant;

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    size: SizeArgs,
}

fn measure(name: &str, extra: &[&str], threads: usize) {
    let mut argv = vec!["size"];
    argv.extend_from_slice(extra);
    let args = Cli::parse_from(argv).size;
    let (request, space) = (args.request().unwrap(), args.space().unwrap());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let started = Instant::now();
    let outcome = pool.install(|| search::search(&space, &request, |_| {}, || {}));
    let wall = started.elapsed().as_secs_f64();
    println!(
        "{name:<28} {threads} thread(s): {:>7} candidates, {:>5} co-simulated, {:>4} feasible in {wall:6.2} s: \
         {:>9.0} candidates/min, {:>7.0} co-simulations/min",
        outcome.candidates,
        outcome.simulated.len(),
        outcome.feasible().len(),
        outcome.candidates as f64 / wall * 60.0,
        outcome.simulated.len() as f64 / wall * 60.0,
    );
}

fn main() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cases: [(&str, &[&str]); 2] = [
        ("2 N.m, 24 V, 100 VA", &[]),
        (
            "0.22 N.m, 24 V, 100 VA",
            &[
                "--torque",
                "0.22",
                "--torque-closed",
                "0.11",
                "--friction",
                "0.011",
            ],
        ),
    ];
    for (name, extra) in cases {
        measure(name, extra, 1);
        measure(name, extra, cores);
    }
}
