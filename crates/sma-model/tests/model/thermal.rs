//! The thermal part on its own: with the transformation out of reach the
//! heat balance (6) is linear with a constant resistance, and its closed form
//! T(t) = T∞ + (P / h A_c)(1 − e^(−t/τ)), τ = m c_p / (h A_c), must hold.

use sma_model::{Actuator, Inputs, Parameters};

fn no_transformation() -> Parameters {
    let mut p = Parameters::table1();
    // Austenite far above reach: ξ stays 1, R stays (L/A) r_M.
    p.austenite_start = 2000.0;
    p.austenite_finish = 2010.0;
    p
}

#[test]
fn heating_and_cooling_follow_the_closed_form_to_1e_9() {
    let p = no_transformation();
    let mut a = Actuator::new(p, crate::common::config(1e-12)).unwrap();
    let t_inf = p.ambient_temperature;
    let volts = 7.0;
    a.set_inputs(Inputs {
        voltage: volts,
        ambient_temperature: t_inf,
        load_force: 0.0,
        air_velocity: 0.0,
    })
    .unwrap();
    let area = p.wire_area();
    let r = p.total_wire_length() / area * p.martensite_resistivity;
    let g = p.convection_coefficient * p.wire_surface();
    let tau = p.wire_mass() * p.specific_heat / g;
    let rise = volts * volts / r / g;
    for k in 1..=40 {
        let t = 0.5 * f64::from(k);
        a.advance_to(t).unwrap();
        let expected = rise * (1.0 - (-t / tau).exp());
        let got = a.outputs().wire_temperature - t_inf;
        assert!(
            crate::common::rel(got, expected) < 1e-9,
            "t = {t}: rise {got} vs closed form {expected}"
        );
        assert_eq!(a.outputs().martensite_fraction, 1.0);
    }
    // Cooling from T1: T − T∞ = (T1 − T∞) e^(−(t − t1)/τ).
    let t1 = a.time();
    let start = a.outputs().wire_temperature - t_inf;
    a.set_inputs(Inputs {
        voltage: 0.0,
        ambient_temperature: t_inf,
        load_force: 0.0,
        air_velocity: 0.0,
    })
    .unwrap();
    for k in 1..=20 {
        let t = t1 + f64::from(k);
        a.advance_to(t).unwrap();
        let expected = start * (-(t - t1) / tau).exp();
        let got = a.outputs().wire_temperature - t_inf;
        assert!(
            crate::common::rel(got, expected) < 1e-9,
            "t = {t}: {got} vs {expected}"
        );
    }
}

#[test]
fn table1_wire_has_3_9_ohm_and_draws_1_79_a_at_7_v() {
    let p = Parameters::table1();
    let a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    let mut a = a;
    a.set_inputs(Inputs {
        voltage: 7.0,
        ambient_temperature: p.ambient_temperature,
        load_force: 0.0,
        air_velocity: 0.0,
    })
    .unwrap();
    let o = a.outputs();
    // 12 × 83 mm of 0.51 mm wire at 80 µΩ·cm: R = 0.996 m / 2.043e-7 m² × 8e-7 Ω·m.
    assert!((o.resistance - 3.900).abs() < 0.005, "R = {}", o.resistance);
    assert!((o.current - 1.795).abs() < 0.005, "I = {}", o.current);
    assert!((o.power - 12.56).abs() < 0.02, "P = {}", o.power);
}

#[test]
fn measured_resistance_preset_draws_the_measured_1_6_a_and_11_2_w() {
    let p = Parameters::preset("paper-measured-resistance").unwrap();
    let mut a = Actuator::new(p, crate::common::config(1e-8)).unwrap();
    a.set_inputs(Inputs {
        voltage: 7.0,
        ambient_temperature: p.ambient_temperature,
        load_force: 0.0,
        air_velocity: 0.0,
    })
    .unwrap();
    let o = a.outputs();
    assert!((o.resistance - 4.375).abs() < 1e-12);
    assert!((o.current - 1.6).abs() < 1e-12);
    assert!((o.power - 11.2).abs() < 1e-12);
    assert_eq!(p.latent_heat, 0.0);
}

/// The state at initialization is martensite (ξ = 1) whatever the ambient:
/// an ambient above A_f' is not "already austenite". Such a wire stays at
/// ξ = 1 while it stays warm, heated or not (the reverse transformation
/// needs heating through A_s'..A_f'), keeps ξ = 1 when cooled below M_f'
/// (forward is complete already), and transforms when heated from there.
#[test]
fn a_wire_initialised_above_austenite_finish_is_martensite_until_cooled_and_reheated() {
    let p = Parameters::table1();
    let hot = p.austenite_finish + 20.0;
    let mut q = p;
    q.ambient_temperature = hot;
    let mut a = Actuator::new(q, crate::common::config(1e-8)).unwrap();
    let o = a.outputs();
    assert_eq!(o.martensite_fraction, 1.0);
    assert!(
        hot > o.austenite_finish_effective,
        "{hot} vs A_f' {}",
        o.austenite_finish_effective
    );
    let inputs = |voltage, ambient| Inputs {
        voltage,
        ambient_temperature: ambient,
        load_force: 0.0,
        air_velocity: 0.0,
    };
    a.set_inputs(inputs(0.0, hot)).unwrap();
    a.advance_to(100.0).unwrap();
    assert_eq!(a.outputs().martensite_fraction, 1.0, "warm, unheated");
    let mut b = Actuator::new(q, crate::common::config(1e-8)).unwrap();
    b.set_inputs(inputs(7.0, hot)).unwrap();
    b.advance_to(10.0).unwrap();
    assert_eq!(b.outputs().martensite_fraction, 1.0, "warm, heated further");
    a.set_inputs(inputs(0.0, p.ambient_temperature)).unwrap();
    a.advance_to(300.0).unwrap();
    let cold = a.outputs();
    assert!(cold.wire_temperature < cold.martensite_finish_effective);
    assert_eq!(cold.martensite_fraction, 1.0, "cooled");
    a.set_inputs(inputs(7.0, p.ambient_temperature)).unwrap();
    a.advance_to(310.0).unwrap();
    assert!(
        a.outputs().martensite_fraction < 0.95,
        "reheated: {:?}",
        a.outputs().martensite_fraction
    );
}
