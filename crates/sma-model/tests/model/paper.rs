//! The paper's 7 V two-cycle experiment (Figs. 2–5, Table 1).
//!
//! Tolerances: the paper prints temperatures to 1 °C and the peak force is
//! steep in the peak temperature near A_s' (15–20 N per °C), so the force and
//! its companions (stress, stroke) are held to the band that ±1 °C opens
//! (about ±10 %); ξ_min is printed to two digits (±0.01).

use crate::common::{celsius, run_paper};
use sma_model::Parameters;

fn measured() -> Parameters {
    Parameters::preset("paper-measured-resistance").unwrap()
}

#[test]
fn measured_resistance_reproduces_the_papers_temperatures() {
    let (_, cycles, _) = run_paper(measured(), 1e-8);
    // Text: 89 °C (cycle 1) and 94 °C (cycle 2) in simulation; ~40 °C at the
    // start of cycle 2 (Fig. 2b).
    assert!((celsius(cycles[0].peak_temperature) - 89.0).abs() < 1.0);
    assert!((celsius(cycles[1].peak_temperature) - 94.0).abs() < 1.0);
    assert!((celsius(cycles[1].start_temperature) - 40.0).abs() < 1.5);
}

#[test]
fn measured_resistance_reproduces_the_papers_cycle_2_figures() {
    let (_, cycles, _) = run_paper(measured(), 1e-8);
    let c2 = cycles[1];
    // Fig. 4 caption: 150 N, 106 MPa, 270 µm, ξ_min 0.91.
    assert!(
        crate::common::rel(c2.peak_force, 150.0) < 0.10,
        "F = {}",
        c2.peak_force
    );
    assert!(
        crate::common::rel(c2.peak_stress, 106e6) < 0.10,
        "σ = {}",
        c2.peak_stress
    );
    assert!(
        crate::common::rel(c2.peak_stroke, 270e-6) < 0.10,
        "Δx = {}",
        c2.peak_stroke
    );
    assert!((c2.min_martensite_fraction - 0.91).abs() < 0.01);
}

#[test]
fn cycle_1_force_stays_below_the_papers_78_n_because_eq_3_forbids_it() {
    let p = measured();
    let (_, cycles, _) = run_paper(p, 1e-8);
    // At the stress that 78 N implies (eq 8 with Δx ≈ 0), A_s' = A_s + σ/C_A
    // lies above the 89 °C the wire reaches, so the reverse transformation
    // could not have produced it: the model gives less.
    let n_a_cos = f64::from(p.branches) * p.wire_area() * p.pennation_angle.cos();
    let sigma_78 = (78.0 + p.spring_stiffness * p.spring_predisplacement) / n_a_cos;
    let a_s_78 = p.austenite_start + sigma_78 / p.austenite_stress_slope;
    assert!(a_s_78 > cycles[0].peak_temperature);
    assert!(cycles[0].peak_force < 78.0);
    assert!(cycles[0].peak_force > 0.0);
}

#[test]
fn table1_runs_hotter_and_stronger_than_the_measured_wire() {
    // Table 1's resistivities give 3.9 Ω (1.79 A), not the measured 4.375 Ω:
    // more power, so higher peaks in both cycles.
    let (_, table1, _) = run_paper(Parameters::table1(), 1e-8);
    let (_, meas, _) = run_paper(measured(), 1e-8);
    for k in 0..2 {
        assert!(table1[k].peak_temperature > meas[k].peak_temperature + 3.0);
        assert!(table1[k].peak_force > meas[k].peak_force);
    }
    // Transformation happens in both cycles and stays partial (ξ_min < 1 and
    // far from 0), the stress stays below the 345 MPa yield strength.
    for c in &table1 {
        assert!(c.min_martensite_fraction < 0.99 && c.min_martensite_fraction > 0.5);
        assert!(c.peak_stress < 345e6);
    }
}

#[test]
fn the_actuator_starts_at_rest_with_the_spring_preload() {
    let (samples, _, _) = run_paper(Parameters::table1(), 1e-8);
    let o = samples[0].outputs;
    assert_eq!(o.stroke, 0.0);
    assert!(o.muscle_force.abs() < 1e-9, "F_m(0) = {}", o.muscle_force);
    assert_eq!(o.martensite_fraction, 1.0);
    let p = Parameters::table1();
    assert_eq!(o.stress, p.initial_stress());
    assert_eq!(o.wire_temperature, p.ambient_temperature);
}

/// The main job's table (README, "The paper's experiment"; docs/validation.md),
/// both forms of the constitutive law, to its printed digits:
/// per cycle, peak force [N], peak stress [MPa], peak stroke [µm], ξ_min.
#[test]
fn the_main_jobs_table_under_both_laws() {
    use sma_model::params::ConstitutiveLaw::{Integrated, PaperRate};
    type Cycle = [f64; 4];
    let rows: [(&str, _, [Cycle; 2]); 4] = [
        (
            "table1",
            Integrated,
            [[146.7, 104.6, 263.9, 0.9110], [225.4, 146.6, 377.6, 0.8599]],
        ),
        (
            "table1",
            PaperRate,
            [[145.1, 103.8, 260.1, 0.9085], [222.6, 145.1, 370.5, 0.8552]],
        ),
        (
            "paper-measured-resistance",
            Integrated,
            [[56.9, 56.8, 113.6, 0.9788], [143.0, 102.7, 258.2, 0.9136]],
        ),
        (
            "paper-measured-resistance",
            PaperRate,
            [[56.9, 56.8, 113.4, 0.9784], [142.7, 102.5, 256.5, 0.9106]],
        ),
    ];
    for (preset, law, want) in rows {
        let mut p = Parameters::preset(preset).unwrap();
        p.constitutive_law = law.code();
        let (_, cycles, _) = run_paper(p, 1e-8);
        for (c, w) in cycles.iter().zip(want) {
            let got = [c.peak_force, c.peak_stress / 1e6, c.peak_stroke * 1e6];
            for (g, w) in got.into_iter().zip(w) {
                assert!(
                    (g - w).abs() <= 0.05,
                    "{preset} {law:?}: {g} printed as {w}"
                );
            }
            let xi = c.min_martensite_fraction;
            assert!(
                (xi - w[3]).abs() <= 0.00005,
                "{preset} {law:?}: ξ_min {xi} vs {}",
                w[3]
            );
        }
    }
}
