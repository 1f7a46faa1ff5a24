//! A pack of m identical modules on one arm, s of them in series in each of
//! m/s strings across the supply: at a supply voltage of s V and a load of
//! m F_L every module does what one muscle does at V and F_L (the pack is
//! the same ODE, scaled), and the pack's force, current and power are those
//! of its modules summed the way they are wired.

use crate::common::{config, rel};
use sma_model::limits::{self, Limit};
use sma_model::{Actuator, Inputs, Outputs, Parameters};

/// Runs a heat (10 s at `volts`) and cool (15 s) cycle under `load` (N)
/// and returns the outputs every 0.5 s.
fn cycle(p: Parameters, volts: f64, load: f64) -> Vec<Outputs> {
    let mut a = Actuator::new(p, config(1e-10)).unwrap();
    let mut out = Vec::new();
    for k in 1..=50 {
        let t = 0.5 * f64::from(k);
        let voltage = if t <= 10.0 { volts } else { 0.0 };
        a.set_inputs(Inputs {
            voltage,
            ambient_temperature: p.ambient_temperature,
            load_force: load,
            air_velocity: 0.0,
        })
        .unwrap();
        a.advance_to(t).unwrap();
        out.push(a.outputs());
    }
    out
}

fn pack(modules: u32, in_series: u32) -> Parameters {
    Parameters {
        modules,
        modules_in_series: in_series,
        ..Parameters::table1()
    }
}

#[test]
fn each_module_of_a_pack_does_what_one_muscle_does() {
    let one = cycle(Parameters::table1(), 7.0, 5.0);
    for (m, s) in [(2, 1), (4, 2), (6, 3), (3, 3)] {
        let many = cycle(pack(m, s), 7.0 * f64::from(s), 5.0 * f64::from(m));
        let (mf, sf) = (f64::from(m), f64::from(s));
        for (k, (a, b)) in one.iter().zip(&many).enumerate() {
            // The solver's steps differ by rounding between the two runs
            // (tolerance 1e-10); the muscle force is a difference of two
            // forces of about 50 N.
            let same = |x: f64, y: f64, what: &str| {
                assert!(
                    rel(y, x) < 1e-7 || (x - y).abs() < 1e-9,
                    "m = {m}, s = {s}, sample {k}: {what} {y} vs one module's {x}"
                );
            };
            same(a.wire_temperature, b.wire_temperature, "T");
            same(a.stress, b.stress, "stress");
            same(a.stroke, b.stroke, "stroke");
            same(a.martensite_fraction, b.martensite_fraction, "xi");
            same(mf * a.muscle_force, b.muscle_force, "muscle force");
            same(mf * a.power, b.power, "pack power");
            same(a.power, b.module_power, "module power");
            same(mf / sf * a.current, b.current, "supply current");
            same(a.current, b.module_current, "module current");
            same(sf * sf / mf * a.resistance, b.resistance, "pack resistance");
        }
    }
}

/// The descriptions' "equals current (power) when modules = 1": the
/// module's figures are the pack's to the bit (the paper actuator's own
/// figures are held by tests/golden and tests/model/paper.rs).
#[test]
fn one_module_reports_the_packs_current_and_power_to_the_bit() {
    let p = Parameters::table1();
    assert_eq!((p.modules, p.modules_in_series), (1, 1));
    let rows = cycle(p, 7.0, 0.0);
    for y in rows {
        assert_eq!(y.module_current.to_bits(), y.current.to_bits());
        assert_eq!(y.module_power.to_bits(), y.power.to_bits());
    }
}

#[test]
fn max_voltage_applies_to_each_module() {
    // 24 V across two modules in series is 12 V each: within 15 V.
    let p = pack(2, 2);
    assert!(!limits::voltage_exceeded(&p, 24.0));
    assert!(limits::voltage_exceeded(&Parameters::table1(), 24.0));
    let a = Actuator::new(p, config(1e-8)).unwrap();
    let crossed = limits::check(&p, &a.outputs(), 32.0);
    assert!(crossed.contains(Limit::Voltage));
    let text = limits::describe(Limit::Voltage, &p, &a.outputs(), 32.0);
    assert!(
        text.contains("|voltage| = 32 V across 2 modules in series, 16 V per module,"),
        "{text}"
    );
}

#[test]
fn pack_wiring_that_does_not_divide_is_refused_with_the_rule() {
    for (m, s, name, rule) in [
        (0, 1, "modules", "must be at least 1"),
        (4, 3, "modules_in_series", "must divide modules = 4"),
        (4, 0, "modules_in_series", "got 0"),
        (2, 4, "modules_in_series", "got 4"),
    ] {
        let e = pack(m, s).validated().unwrap_err();
        assert_eq!(e.name, name, "m = {m}, s = {s}");
        assert!(e.rule.contains(rule), "{}", e.rule);
    }
}

#[test]
fn a_packs_energy_account_closes() {
    let p = pack(4, 2);
    let mut a = Actuator::new(p, config(1e-10)).unwrap();
    a.set_inputs(Inputs {
        voltage: 14.0,
        ambient_temperature: p.ambient_temperature,
        load_force: 0.0,
        air_velocity: 0.0,
    })
    .unwrap();
    a.advance_to(10.0).unwrap();
    let e = a.energy();
    let stored = e.sensible + e.latent;
    assert!(rel(e.electrical - e.convective, stored) < 1e-6, "{e:?}");
    // Four modules take four times one module's energy.
    let mut one = Actuator::new(Parameters::table1(), config(1e-10)).unwrap();
    one.set_inputs(Inputs {
        voltage: 7.0,
        ..a.inputs()
    })
    .unwrap();
    one.advance_to(10.0).unwrap();
    assert!(rel(e.electrical, 4.0 * one.energy().electrical) < 1e-8);
}
