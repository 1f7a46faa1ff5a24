//! What FMI 3.0 reads and writes beyond the instance's 2.0 table: the
//! count of values beside the count of value references (all variables
//! are scalars, so the two must agree), the event indicators that are
//! variables of their own (value references only the 3.0 description
//! has), and the adjoint derivatives.

use sma_instance::instance::Instance;
use sma_instance::outcome::{Failure, Outcome};
use sma_instance::types::ValueReference;
use sma_instance::variables::{vr, NUMBER_OF_EVENT_INDICATORS};

include!(concat!(env!("OUT_DIR"), "/indicators.rs"));

/// Every variable is a scalar: `nValues` must equal `nValueReferences`.
pub fn scalars(n_value_references: usize, n_values: usize) -> Outcome {
    if n_value_references == n_values {
        return Ok(());
    }
    Err(Failure::error(format!(
        "nValues = {n_values} for {n_value_references} value references: every variable of this \
         FMU is a scalar, so nValues must equal nValueReferences"
    )))
}

/// fmi3GetFloat64: the instance's Real variables and the event indicators
/// of their own (`OWN_INDICATORS`), in one call, all or nothing, the model
/// evaluated once: the indicators' places are read as `time` (always
/// readable) and then overwritten.
pub fn get_float64(i: &Instance, vrs: &[ValueReference], out: &mut [f64]) -> Outcome {
    let own = |vr: ValueReference| OWN_INDICATORS.iter().find(|(v, _)| *v == vr);
    if !vrs.iter().any(|&vr| own(vr).is_some()) {
        return i.get_real(vrs, out);
    }
    let mut indicators = [0.0; NUMBER_OF_EVENT_INDICATORS];
    i.get_event_indicators(&mut indicators)?;
    let reals: Vec<ValueReference> = vrs
        .iter()
        .map(|&vr| if own(vr).is_some() { vr::TIME } else { vr })
        .collect();
    i.get_real(&reals, out)?;
    for (value, &vr) in out.iter_mut().zip(vrs) {
        if let Some(&(_, index)) = own(vr) {
            *value = indicators[index];
        }
    }
    Ok(())
}

/// fmi3GetAdjointDerivative: sensitivity_j = Σ_i seed_i ∂unknown_i/∂known_j,
/// one directional derivative per known (a column of the Jacobian).
pub fn adjoint(
    i: &mut Instance,
    unknowns: &[ValueReference],
    knowns: &[ValueReference],
    seed: &[f64],
    sensitivity: &mut [f64],
) -> Outcome {
    let mut column = vec![0.0; unknowns.len()];
    let mut result = vec![0.0; knowns.len()];
    for (j, &known) in knowns.iter().enumerate() {
        i.directional_derivative(unknowns, &[known], &[1.0], &mut column)?;
        result[j] = seed.iter().zip(&column).map(|(s, c)| s * c).sum();
    }
    sensitivity.copy_from_slice(&result);
    Ok(())
}
