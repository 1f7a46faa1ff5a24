//! Load (issue 5): one instance stepped many times at 1 ms with periodic
//! heating (7 V for 10 s, 0 V for 15 s, repeating): memory stays flat and
//! the invariants do not drift:
//! - 0 ≤ martensite_fraction ≤ 1 and a finite wire temperature, never
//!   below ambient, at every step;
//! - the energy balance of eq (6) integrated: electrical_energy =
//!   convective_energy + m c_p (T − T0) + m ΔH (1 − ξ), with m c_p and m ΔH
//!   from the parameters (Table 1: density 6450 kg/m³, specific heat
//!   836.8 J/(kg K), 12 wires of 83 mm and 0.51 mm diameter, ΔH = 24 kJ/kg;
//!   ξ = 1 and T = T0 at the start); relative residual < 1e-6.
//!
//! `SMA_LOAD_STEPS` steps (default 10⁵ = 100 s, 4 heating cycles; the full
//! run is 10⁷ = 2.8 h: `SMA_LOAD_STEPS=10000000 cargo test --release
//! --test hardening_load -- --nocapture`).
//!
//! A test binary of its own on purpose, not a module of `tests/hardening/`:
//! the resident set it watches is the whole process's, which any test
//! running beside it (allocating, or starting threads with their own malloc
//! arenas) would grow.

#![cfg(unix)]

#[path = "support/mod.rs"]
mod support;

use fmi2_importer::Status;
use sma_actuator::fmi2::variables::vr;
use std::f64::consts::PI;
use std::time::Instant;
use support::*;

const H: f64 = 1e-3;
const ON: f64 = 10.0;
const PERIOD: f64 = 25.0;
const VOLTS: f64 = 7.0;

fn steps() -> u64 {
    env_number("SMA_LOAD_STEPS", 100_000)
}

/// Resident set size of this process (kB), from /proc/self/status.
fn rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS")
}

#[test]
fn ten_million_steps_keep_memory_flat_and_the_invariants() {
    let n = steps();
    let mut i = ready("load");
    // m c_p and m ΔH from the parameters the FMU reports (Table 1).
    let p = i
        .get_real(&[
            vr::DENSITY,
            vr::SPECIFIC_HEAT,
            vr::WIRE_DIAMETER,
            vr::WIRE_LENGTH,
            vr::LATENT_HEAT,
            vr::AMBIENT_TEMPERATURE,
        ])
        .unwrap();
    let branches = f64::from(i.get_integer(&[vr::BRANCHES]).unwrap()[0]);
    assert_eq!(
        (p[0], p[1], p[2], p[3], p[4], branches),
        (6450.0, 836.8, 0.51e-3, 83e-3, 24e3, 12.0),
        "Table 1"
    );
    let mass = p[0] * PI * p[2] * p[2] / 4.0 * branches * p[3];
    let heat_capacity = mass * p[1];
    let latent = mass * p[4];
    let t0 = p[5];
    let watched = [
        vr::ELECTRICAL_ENERGY,
        vr::CONVECTIVE_ENERGY,
        vr::WIRE_TEMPERATURE,
        vr::MARTENSITE_FRACTION,
    ];
    let residual = |v: &[f64]| {
        let (el, conv, temp, xi) = (v[0], v[1], v[2], v[3]);
        let stored = conv + heat_capacity * (temp - t0) + latent * (1.0 - xi);
        ((el - stored) / el.abs().max(1.0), el)
    };

    let started = Instant::now();
    let samples = 20;
    let every = (n / samples).max(1);
    let mut rss = Vec::new();
    let mut worst_residual: f64 = 0.0;
    let (mut xi_min, mut xi_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut temp_min, mut temp_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut switches = 0u64;
    let mut last_branch = i.get_integer(&[vr::TRANSFORMATION_BRANCH]).unwrap()[0];
    let mut t = 0.0;
    let mut on = false;
    for step in 0..n {
        let want = (t % PERIOD) < ON;
        if want != on {
            on = want;
            let v = if on { VOLTS } else { 0.0 };
            assert_eq!(i.set_real(&[vr::VOLTAGE], &[v]), Status::Ok);
        }
        let s = i.do_step(t, H, false);
        assert_eq!(
            s,
            Status::Ok,
            "step {step} at t = {t}: {:?}",
            i.last_message()
        );
        t += H;
        let y = i
            .get_real(&[vr::MARTENSITE_FRACTION, vr::WIRE_TEMPERATURE])
            .unwrap();
        let (xi, temp) = (y[0], y[1]);
        assert!((0.0..=1.0).contains(&xi), "step {step}: ξ = {xi}");
        assert!(
            temp.is_finite() && temp >= t0 - 1e-6,
            "step {step}: T = {temp}"
        );
        xi_min = xi_min.min(xi);
        xi_max = xi_max.max(xi);
        temp_min = temp_min.min(temp);
        temp_max = temp_max.max(temp);
        if step % 1000 == 0 {
            let b = i.get_integer(&[vr::TRANSFORMATION_BRANCH]).unwrap()[0];
            switches += u64::from(b != last_branch);
            last_branch = b;
            let (r, el) = residual(&i.get_real(&watched).unwrap());
            if el > 1.0 {
                worst_residual = worst_residual.max(r.abs());
            }
            i.take_messages();
        }
        if step % every == every - 1 {
            rss.push(rss_kb());
        }
    }
    let elapsed = started.elapsed();
    let end = i.get_real(&watched).unwrap();
    let (r_end, el_end) = residual(&end);
    worst_residual = worst_residual.max(r_end.abs());
    let time = i.get_real(&[vr::TIME]).unwrap()[0];
    // After the first 10 % (allocator warm-up), RSS stays within 4 MB.
    let warm = &rss[rss.len() / 10..];
    let (lo, hi) = (*warm.iter().min().unwrap(), *warm.iter().max().unwrap());
    eprintln!(
        "load: {n} steps of {H} s ({time} s simulated, {} full heating cycles) in {:.1} s ({:.2} µs/step)\n\
         RSS after warm-up {lo}..{hi} kB (growth {} kB), samples {rss:?}\n\
         ξ in [{xi_min}, {xi_max}], T in [{temp_min:.3}, {temp_max:.3}] K, branch changes seen (1 s sampling) {switches}\n\
         energy: electrical {el_end:.6e} J, convective {:.6e} J, m c_p = {heat_capacity:.6} J/K, m ΔH = {latent:.4} J; \
         relative residual at the end {r_end:.3e}, worst (sampled every 1 s) {worst_residual:.3e}",
        (time / PERIOD).floor(),
        elapsed.as_secs_f64(),
        elapsed.as_secs_f64() * 1e6 / n as f64,
        hi - lo,
        end[1],
    );
    assert_eq!(
        time.to_bits(),
        t.to_bits(),
        "the FMU's time is the master's"
    );
    assert!(hi - lo < 4096, "RSS grew by {} kB after warm-up", hi - lo);
    assert!(r_end.abs() < 1e-6, "energy residual at the end {r_end:e}");
    assert!(
        worst_residual < 1e-6,
        "worst energy residual {worst_residual:e}"
    );
    if n >= 25_000 {
        assert!(
            xi_min < 0.95 && xi_max > 0.99,
            "heating cycles transform: ξ in [{xi_min}, {xi_max}]"
        );
    }
}
