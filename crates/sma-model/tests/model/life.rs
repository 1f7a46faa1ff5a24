//! Over a life, not one experiment: the constitutive law's closed cycles.
//!
//! The integrated law (the default) is σ = E(ξ) ε_e + θ_T (T − T₀) with the
//! elastic strain ε_e of the kinematics, ε_e = σ₀/E_M + ε_L (1 − ξ) − ε (ε
//! the contraction of eq 11, σ₀ the preload of the as-built state ξ = 1,
//! Δx = 0 at T₀). So a cycle back to the same (T, ξ) comes back to the same
//! stress and stroke, over thousands of cycles. Eq (2) as printed (`paper_rate`)
//! is not the derivative of any such function: its cold state creeps with
//! every cycle, pinned here so that nobody "fixes" the paper's law by accident.
//! No shortcut: E_A and E_M stay at Table 1, and σ is never reset at events.

use radau5::SolverConfig;
use sma_model::params::ConstitutiveLaw;
use sma_model::protocol::{self, Protocol, Sample};
use sma_model::{Actuator, Inputs, Outputs, Parameters};

/// The FMU's and the CLI's default: rtol = atol = 1e-8.
fn config() -> SolverConfig {
    SolverConfig {
        rtol: 1e-8,
        atol: 1e-8,
        ..SolverConfig::default()
    }
}

fn params(law: ConstitutiveLaw) -> Parameters {
    let mut p = Parameters::table1();
    p.constitutive_law = law.code();
    p
}

/// σ − θ_T (T − T₀) − E(ξ) ε_e(kinematics) (Pa): zero for the integrated law.
fn invariant(p: &Parameters, o: &Outputs) -> f64 {
    let elastic = p.initial_stress() / p.martensite_modulus
        + p.max_recoverable_strain * (1.0 - o.martensite_fraction)
        - o.strain;
    o.stress
        - p.thermal_expansion_factor * (o.wire_temperature - p.ambient_temperature)
        - o.youngs_modulus * elastic
}

/// The end of each paper cycle (7 V for 10 s, 0 V for 15 s): (stroke [m],
/// stress [Pa]) at t = 25 k s, and the largest |invariant| on the way.
fn paper_cycles(law: ConstitutiveLaw, cycles: u32) -> (Vec<(f64, f64)>, f64) {
    let p = params(law);
    let protocol = Protocol {
        cycles,
        stop_time: 25.0 * f64::from(cycles),
        output_step: 0.05,
        ..Protocol::default()
    };
    let mut a = Actuator::new(p, config()).unwrap();
    let (mut ends, mut worst) = (Vec::new(), 0.0_f64);
    protocol::run(
        &mut a,
        &protocol,
        p.ambient_temperature,
        0.0,
        |s: &Sample| {
            worst = worst.max(invariant(&p, &s.outputs).abs());
            let k = s.time / 25.0;
            if k >= 1.0 && (k - k.round()).abs() < 1e-9 {
                ends.push((s.outputs.stroke, s.outputs.stress));
            }
        },
    )
    .unwrap();
    (ends, worst)
}

#[test]
fn two_hundred_paper_cycles_end_where_cycle_10_ended() {
    let (ends, worst) = paper_cycles(ConstitutiveLaw::Integrated, 200);
    assert_eq!(ends.len(), 200);
    let (x10, s10) = ends[9];
    let (x200, s200) = ends[199];
    println!(
        "integrated: end of cycle 10 {:.4} µm {:.4} MPa, cycle 200 {:.4} µm {:.4} MPa, \
         max |invariant| {worst:.3e} Pa",
        x10 * 1e6,
        s10 / 1e6,
        x200 * 1e6,
        s200 / 1e6
    );
    // The bound (1 µm, 0.5 MPa) and far inside it.
    assert!((x200 - x10).abs() < 1e-9, "stroke {x10} -> {x200}");
    assert!((s200 - s10).abs() < 1e3, "stress {s10} -> {s200}");
    // The invariant at integration accuracy (rtol 1e-8 of ~100 MPa).
    assert!(worst < 100.0, "|invariant| up to {worst} Pa");
}

#[test]
fn eq_2_as_printed_drifts_with_every_cycle_as_measured() {
    let (ends, worst) = paper_cycles(ConstitutiveLaw::PaperRate, 200);
    let stroke_um = |k: usize| ends[k - 1].0 * 1e6;
    let stress_mpa = |k: usize| ends[k - 1].1 / 1e6;
    println!(
        "paper_rate: cycle 1 {:.3} µm, 10 {:.3} µm {:.3} MPa, 200 {:.3} µm {:.3} MPa",
        stroke_um(1),
        stroke_um(10),
        stress_mpa(10),
        stroke_um(200),
        stress_mpa(200)
    );
    // The figures of the law as printed (measured with this code and an
    // independent implementation): they are what eq (2) gives, not a bug.
    assert!((stroke_um(1) - 19.645).abs() < 0.01);
    assert!((stroke_um(10) - 53.515).abs() < 0.01);
    assert!((stress_mpa(10) - 40.250).abs() < 0.005);
    assert!((stroke_um(200) - 443.03).abs() < 0.1);
    assert!((stress_mpa(200) - 140.52).abs() < 0.05);
    // The stress is no function of the state: the invariant is gone.
    assert!(worst > 1e7, "{worst}");
}

/// A building year at 60 s steps: 6 V for 15 min at 08:00 and at 17:00,
/// 0 V otherwise; at each midnight (cold, unpowered) the stroke, and the
/// largest |invariant| over every step.
fn building_year(law: ConstitutiveLaw, days: u32) -> (Vec<f64>, f64) {
    building_days(law, days, config())
}

fn building_days(law: ConstitutiveLaw, days: u32, config: SolverConfig) -> (Vec<f64>, f64) {
    let p = params(law);
    let mut a = Actuator::new(p, config).unwrap();
    let on = |minute: u32| (480..495).contains(&minute) || (1020..1035).contains(&minute);
    let (mut midnights, mut worst) = (Vec::new(), 0.0_f64);
    for step in 0..days * 1440 {
        let voltage = if on(step % 1440) { 6.0 } else { 0.0 };
        a.set_inputs(Inputs {
            voltage,
            ambient_temperature: p.ambient_temperature,
            load_force: 0.0,
            air_velocity: 0.0,
        })
        .unwrap();
        a.advance_to(f64::from(step + 1) * 60.0).unwrap();
        let o = a.outputs();
        worst = worst.max(invariant(&p, &o).abs());
        if (step + 1) % 1440 == 0 {
            midnights.push(o.stroke);
        }
    }
    (midnights, worst)
}

#[test]
fn a_building_year_comes_back_to_the_same_cold_stroke_every_midnight() {
    let (midnights, worst) = building_year(ConstitutiveLaw::Integrated, 365);
    let (day2, day365) = (midnights[1], midnights[364]);
    println!(
        "integrated year: midnight stroke day 2 {:.6} µm, day 365 {:.6} µm, \
         max |invariant| {worst:.3e} Pa",
        day2 * 1e6,
        day365 * 1e6
    );
    assert!((day365 - day2).abs() < 1e-6, "{day2} -> {day365}");
    // Cold and unpowered, the as-built state: no stroke but the integration
    // error (measured 0.013 µm after 730 transformations).
    assert!(day365.abs() < 0.1e-6, "{day365}");
    // Measured 9.1 kPa at rtol 1e-8 after a year, of ~200 MPa peaks.
    assert!(worst < 20e3, "|invariant| up to {worst} Pa over the year");
}

#[test]
fn the_invariant_drifts_only_by_the_integration_error() {
    // 20 days at rtol 1e-7 and 1e-9: the drift shrinks with the tolerance
    // (measured over 60 days: 25.5 kPa, 1.15 kPa, 208 Pa, 6.8 Pa at rtol
    // 1e-7 … 1e-10), so it is the integrator's, not the law's.
    let at = |rtol: f64| {
        let config = SolverConfig {
            rtol,
            atol: rtol,
            ..SolverConfig::default()
        };
        building_days(ConstitutiveLaw::Integrated, 20, config).1
    };
    let (coarse, fine) = (at(1e-7), at(1e-9));
    println!("20 days: max |invariant| {coarse:.3e} Pa at rtol 1e-7, {fine:.3e} Pa at 1e-9");
    assert!(fine * 10.0 < coarse, "{coarse} -> {fine}");
}

#[test]
fn a_building_month_under_eq_2_as_printed_creeps_contracted() {
    let (midnights, _) = building_year(ConstitutiveLaw::PaperRate, 30);
    println!(
        "paper_rate month: midnight stroke day 1 {:.3} µm, day 30 {:.3} µm",
        midnights[0] * 1e6,
        midnights[29] * 1e6
    );
    assert!(midnights[29] > midnights[0] + 50e-6);
}

#[test]
fn a_load_taken_up_elastically_keeps_the_invariant() {
    let p = params(ConstitutiveLaw::Integrated);
    let mut a = Actuator::new(p, config()).unwrap();
    let mut worst = 0.0_f64;
    for (k, (voltage, load)) in [
        (0.0, 20.0),
        (7.0, 20.0),
        (7.0, -10.0),
        (0.0, -10.0),
        (0.0, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        a.set_inputs(Inputs {
            voltage,
            ambient_temperature: p.ambient_temperature,
            load_force: load,
            air_velocity: 0.0,
        })
        .unwrap();
        worst = worst.max(invariant(&p, &a.outputs()).abs());
        a.advance_to(20.0 * (k + 1) as f64).unwrap();
        worst = worst.max(invariant(&p, &a.outputs()).abs());
    }
    assert!(worst < 100.0, "|invariant| up to {worst} Pa");
}
