//! The paper's cycle-2 figures under the measured-resistance reading
//! (150 N, 94 °C, 106 MPa, 270 µm, ξ_min 0.91): the gap of the landed model
//! (integrated law: 143.0 N, 94.0 °C, 102.7 MPa, 258.2 µm, 0.914; eq 2 as
//! printed: 142.7 N, 94.0 °C, 102.5 MPa, 256.5 µm, 0.911) lies within the
//! rounding of the paper's printed temperatures (89 and 94 °C, to 1 °C),
//! under either form of the constitutive law.
//!
//! The peak force is steep in the peak temperature near A_s' (≈ 18 N/°C),
//! so a cycle 2 that peaks 0.4 °C hotter, still "94 °C" in print, gives the
//! paper's force. The test finds that heat balance itself: it lowers h_T
//! from Table 1's 70 W/m²K in steps of 0.05 until the cycle-2 force reaches
//! 150 N, then checks that both peak temperatures still round to the
//! paper's and what the other three figures do. No default is changed.

use sma_actuator_tools::studies::evaluate::solver_config;
use sma_model::params::ConstitutiveLaw;
use sma_model::protocol::{self, CycleFigures, Protocol, Summary};
use sma_model::{Actuator, Parameters, KELVIN_OFFSET};

fn cycles(p: &Parameters) -> Vec<CycleFigures> {
    let protocol = Protocol::default();
    let mut summary = Summary::new(protocol);
    let mut a = Actuator::new(*p, solver_config(1e-8)).unwrap();
    protocol::run(&mut a, &protocol, p.ambient_temperature, 0.0, |s| {
        summary.add(s)
    })
    .unwrap();
    summary.cycles().to_vec()
}

fn measured(h_t: f64, law: ConstitutiveLaw) -> Parameters {
    let mut p = Parameters::preset("paper-measured-resistance").unwrap();
    p.convection_coefficient = h_t;
    p.constitutive_law = law.code();
    p
}

fn rounds_to(value: f64, printed: f64, unit: f64) -> bool {
    (value / unit).round() * unit == printed
}

#[test]
fn the_cycle_2_gap_lies_within_the_rounding_of_the_papers_temperatures() {
    // (law, landed cycle-2 force [N], the paper's 106 MPa to within [MPa]):
    // eq (2) as printed then prints the paper's stress; the integrated law
    // gives 106.6 MPa, within one unit of the printed digit.
    for (law, force, stress_within) in [
        (ConstitutiveLaw::Integrated, 143.0, 1.0),
        (ConstitutiveLaw::PaperRate, 142.7, 0.5),
    ] {
        gap_within_rounding(law, force, stress_within);
    }
}

fn gap_within_rounding(law: ConstitutiveLaw, landed_force: f64, stress_within: f64) {
    let landed = cycles(&measured(70.0, law));
    assert!(
        (landed[1].peak_force - landed_force).abs() < 0.05,
        "{law:?}"
    );
    let mut h_t = 70.0;
    let mut c = landed;
    while c[1].peak_force < 150.0 {
        h_t -= 0.05;
        assert!(h_t > 65.0, "no h_T near Table 1's reaches 150 N");
        c = cycles(&measured(h_t, law));
    }
    let t = |c: &CycleFigures| c.peak_temperature - KELVIN_OFFSET;
    // The heat balance is within 1 % of Table 1's, and both cycles still
    // peak at the paper's printed 89 and 94 °C.
    assert!(h_t > 69.2, "h_T = {h_t}");
    assert!(rounds_to(t(&c[0]), 89.0, 1.0), "{}", t(&c[0]));
    assert!(rounds_to(t(&c[1]), 94.0, 1.0), "{}", t(&c[1]));
    println!(
        "{law:?}: h_T {h_t:.2}, cycle 2 {:.1} N, {:.2} MPa, {:.1} µm, ξ_min {:.4}",
        c[1].peak_force,
        c[1].peak_stress / 1e6,
        c[1].peak_stroke * 1e6,
        c[1].min_martensite_fraction
    );
    // Stress and ξ_min then print as the paper's; the stroke is within 1.5 %.
    let stress = c[1].peak_stress / 1e6;
    assert!((stress - 106.0).abs() < stress_within, "{stress}");
    assert!(rounds_to(c[1].min_martensite_fraction, 0.91, 0.01));
    let stroke = c[1].peak_stroke * 1e6;
    assert!((stroke - 270.0).abs() < 0.015 * 270.0, "{stroke}");
}

#[test]
fn eq_12_differs_from_the_exact_strain_rate_by_under_half_a_percent() {
    // dε/dΔx of eq (11) exactly, and in eq (12)'s small-stroke form, at
    // the largest cycle-2 stroke of the measured-resistance reading.
    let p = measured(70.0, ConstitutiveLaw::Integrated);
    let (l0, ca) = (p.wire_length, p.pennation_angle.cos());
    let dx = cycles(&p)[1].peak_stroke;
    let l = (l0 * l0 + dx * dx - 2.0 * l0 * dx * ca).sqrt();
    let exact = (l0 * ca - dx) / (l0 * l);
    let eq12 = ca / (l0 * l0 - 2.0 * l0 * dx * ca).sqrt();
    let ratio = eq12 / exact;
    assert!(ratio > 1.0 && ratio < 1.005, "{ratio}");
}
