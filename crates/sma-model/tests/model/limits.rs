//! The limits' messages say what crossed what with the digits that show it:
//! a value just above a limit never reads as equal to it or below it.

use sma_model::limits::{decimals, describe, Limit};
use sma_model::{Actuator, Parameters};

fn outputs_at(temperature: f64, stress: f64) -> sma_model::Outputs {
    let a = Actuator::new(Parameters::table1(), radau5::SolverConfig::default()).unwrap();
    sma_model::Outputs {
        wire_temperature: temperature,
        stress,
        ..a.outputs()
    }
}

#[test]
fn a_temperature_just_above_the_limit_shows_the_difference() {
    let p = Parameters::table1();
    let text = describe(Limit::Overheat, &p, &outputs_at(473.16, 1e8), 0.0);
    assert!(
        text.contains("the wire temperature 473.16 K (200.01 degC) is above max_wire_temperature = 473.15 K (200 degC)"),
        "{text}"
    );
}

#[test]
fn a_stress_just_beyond_yield_shows_the_difference() {
    let p = Parameters::table1();
    let text = describe(Limit::Yield, &p, &outputs_at(300.0, 345.04e6), 0.0);
    assert!(
        text.contains("the wire stress 345.04 MPa is beyond yield_stress = 345 MPa"),
        "{text}"
    );
}

#[test]
fn decimals_keep_the_side_of_the_limit() {
    assert_eq!(decimals(352.1, 345.0), 1);
    assert_eq!(decimals(473.16, 473.15), 2);
    // 473.1500001 is above 473.15: printed with 7 decimals, not as 473.15.
    assert_eq!(decimals(473.150_000_1, 473.15), 7);
    assert_eq!(decimals(344.96, 345.0), 2);
}
