//! fmi2GetReal evaluates the model once per call and shares the result
//! among the variables it reads (outputs, energies, der(...)): values read
//! together are bit-identical to the same values read one by one.

use crate::support::*;
use fmi2_importer::Instance;
use sma_actuator::fmi2::variables::vr;

const DERIVATIVES: [u32; 4] = [
    vr::DER_WIRE_TEMPERATURE,
    vr::DER_STRESS,
    vr::DER_ELECTRICAL_ENERGY,
    vr::DER_CONVECTIVE_ENERGY,
];

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// `vrs` read in one call, and each in a call of its own, as bits.
fn together_and_alone(i: &Instance, vrs: &[u32]) -> (Vec<u64>, Vec<u64>) {
    let together = i.get_real(vrs).expect("read together");
    let alone: Vec<f64> = vrs
        .iter()
        .map(|&v| i.get_real(&[v]).expect("read alone")[0])
        .collect();
    (bits(&together), bits(&alone))
}

#[test]
fn derivatives_read_together_equal_those_read_one_by_one() {
    let mut i = ready("derivatives");
    run(&mut i, 0.0, 0.5, 6, 7.0);
    let (together, alone) = together_and_alone(&i, &DERIVATIVES);
    assert_eq!(together, alone);
    // Heating at 7 V: every derivative is a real figure, none is zero.
    assert!(i.get_real(&DERIVATIVES).unwrap().iter().all(|d| *d != 0.0));
    // Mixed with outputs, repeated and in another order: the same bits.
    let mixed = [
        vr::DER_CONVECTIVE_ENERGY,
        vr::WIRE_TEMPERATURE,
        vr::DER_WIRE_TEMPERATURE,
        vr::DER_CONVECTIVE_ENERGY,
        vr::STRESS,
        vr::DER_STRESS,
    ];
    let (together, alone) = together_and_alone(&i, &mixed);
    assert_eq!(together, alone);
}

#[test]
fn derivatives_read_in_initialization_mode_agree_too() {
    let i = initializing("derivatives-init");
    let (together, alone) = together_and_alone(&i, &DERIVATIVES);
    assert_eq!(together, alone);
}
