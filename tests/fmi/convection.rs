//! The heat transfer to the air through the FMU: `convection_model = 1`
//! (the paper's fixed h_T, the default) ignores `air_velocity`;
//! `convection_model = 2` (cross-flow) gives, in the steady state of a
//! heated wire read from the FMU's outputs, Nusselt numbers within the
//! correlations' ±20 % of published measurements: Morgan's recommended
//! natural convection at 0 m/s, Hilpert's measured cross-flow at 1–6 m/s.
//! The air properties of the reduction are Incropera's Table A.4, not the
//! model's.

use crate::support::{ready, run, OUTPUTS};
use fmi2_importer::{Instance, Status};
use sma_actuator::fmi2::variables::vr;
use sma_model::{Parameters, KELVIN_OFFSET};
use std::f64::consts::PI;

#[path = "../../crates/sma-model/tests/reference/convection.rs"]
mod reference;
use reference::{hilpert, morgan, table_conductivity, table_kinematic_viscosity, table_prandtl};

/// The correlations' stated accuracy (Incropera et al., §7.4 and §9.6).
const CLAIMED: f64 = 0.20;

/// A Co-Simulation instance with `convection_model` set, in Step Complete.
fn with_model(name: &str, model: i32) -> Instance<'static> {
    let mut i = crate::support::initializing(name);
    assert_eq!(i.set_integer(&[vr::CONVECTION_MODEL], &[model]), Status::Ok);
    assert_eq!(
        i.exit_initialization_mode(),
        Status::Ok,
        "{:?}",
        i.messages()
    );
    i
}

/// The wire's steady state at `volts` in air at `speed`: (T, P), after
/// 300 s in steps of 1 s (the thermal time constant is about 16 s in still
/// air); checked steady to 1e-6 K over the last 10 s and in balance.
fn steady(i: &mut Instance, volts: f64, speed: f64) -> (f64, f64) {
    assert_eq!(i.set_real(&[vr::AIR_VELOCITY], &[speed]), Status::Ok);
    let rows = run(i, 0.0, 1.0, 300, volts);
    let column = |vr: u32| OUTPUTS.iter().position(|&o| o == vr).unwrap();
    let at = |row: &Vec<u64>, vr: u32| f64::from_bits(row[column(vr)]);
    let (last, before) = (&rows[299], &rows[289]);
    let t = at(last, vr::WIRE_TEMPERATURE);
    assert!(
        (t - at(before, vr::WIRE_TEMPERATURE)).abs() < 1e-6,
        "not steady"
    );
    let power = at(last, vr::POWER);
    // Steady: what the air takes is what the current brings.
    let loss = i.get_real(&[vr::DER_CONVECTIVE_ENERGY]).unwrap()[0];
    assert!(
        (loss / power - 1.0).abs() < 1e-6,
        "{loss} W lost, {power} W in"
    );
    (t, power)
}

/// Nu_D = P / (π d L ΔT) · d / k(T_f), and Re_D and Ra_D, from a steady
/// state, with Table A.4's air at the film temperature.
fn reduce(t_wire: f64, power: f64, speed: f64) -> (f64, f64, f64) {
    let p = Parameters::table1();
    let t_inf = p.ambient_temperature;
    let (d, length) = (p.wire_diameter, p.total_wire_length());
    let film = 0.5 * (t_wire + t_inf);
    let k = table_conductivity(film);
    let nu = table_kinematic_viscosity(film);
    let alpha = nu / table_prandtl(film);
    let h = power / (PI * d * length * (t_wire - t_inf));
    let rayleigh = 9.80665 / film * (t_wire - t_inf) * d.powi(3) / (nu * alpha);
    (h * d / k, speed * d / nu, rayleigh)
}

#[test]
fn the_default_fixed_coefficient_ignores_air_velocity_bit_for_bit() {
    let mut still = ready("still");
    let mut windy = ready("windy");
    assert_eq!(windy.set_real(&[vr::AIR_VELOCITY], &[6.0]), Status::Ok);
    assert_eq!(
        run(&mut still, 0.0, 0.05, 200, 7.0),
        run(&mut windy, 0.0, 0.05, 200, 7.0)
    );
}

#[test]
fn still_air_is_natural_convection_within_20_percent_of_morgan() {
    let mut i = with_model("natural", 2);
    let (t, power) = steady(&mut i, 3.0, 0.0);
    let (nusselt, _, rayleigh) = reduce(t, power, 0.0);
    let reference = morgan(rayleigh);
    println!(
        "0 m/s: T = {:.2} degC, P = {power:.4} W, Ra = {rayleigh:.4}, Nu = {nusselt:.4}, \
         Morgan {reference:.4}",
        t - KELVIN_OFFSET
    );
    assert!((nusselt / reference - 1.0).abs() <= CLAIMED);
}

#[test]
fn a_cross_flow_of_1_to_6_m_per_s_is_within_20_percent_of_hilpert() {
    let mut last = f64::INFINITY;
    for speed in [1.0, 2.0, 4.0, 6.0] {
        let mut i = with_model("forced", 2);
        let (t, power) = steady(&mut i, 3.0, speed);
        let (nusselt, reynolds, _) = reduce(t, power, speed);
        let reference = hilpert(reynolds, table_prandtl(0.5 * (t + 298.15)));
        println!(
            "{speed} m/s: T = {:.3} degC, Re = {reynolds:.2}, Nu = {nusselt:.4}, Hilpert \
             {reference:.4}",
            t - KELVIN_OFFSET
        );
        assert!((nusselt / reference - 1.0).abs() <= CLAIMED, "{speed} m/s");
        assert!(t < last, "a faster stream cools the wire more");
        last = t;
    }
}

#[test]
fn the_sign_of_air_velocity_does_not_matter() {
    let mut a = with_model("upstream", 2);
    let mut b = with_model("downstream", 2);
    assert_eq!(a.set_real(&[vr::AIR_VELOCITY], &[3.0]), Status::Ok);
    assert_eq!(b.set_real(&[vr::AIR_VELOCITY], &[-3.0]), Status::Ok);
    assert_eq!(
        run(&mut a, 0.0, 0.05, 100, 7.0),
        run(&mut b, 0.0, 0.05, 100, 7.0)
    );
}

#[test]
fn a_convection_model_other_than_1_or_2_is_refused_with_the_rule() {
    let mut i = crate::support::initializing("bad model");
    let _ = i.set_integer(&[vr::CONVECTION_MODEL], &[3]);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    let text = i.last_message().unwrap_or_default();
    assert!(
        text.contains("`convection_model`: must be 1 (fixed_coefficient) or 2 (cross_flow), got 3"),
        "{text}"
    );
}
