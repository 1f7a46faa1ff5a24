//! Directional derivatives beyond outputs by inputs: the state derivatives
//! (∂ẋ/∂x, ∂ẋ/∂u, for implicit integrators in Model Exchange importers)
//! and the outputs by the states. Central differences of the model at
//! fixed branch (the relations frozen, as between events) and fixed
//! states; the outputs by the inputs keep their exact values (those of
//! `Simulation::directional`).

use super::Simulation;
use crate::outcome::{Failure, Outcome};
use crate::variables::{binding, Binding, Input, Var, STATES};
use sma_model::actuator::exchange::NOMINALS;
use sma_model::{Inputs, Outputs};

/// A known: a continuous state (its row) or an input.
#[derive(Clone, Copy)]
enum Known {
    State(usize),
    Input(Input),
}

/// Relative step of the central differences (about the cube root of the
/// machine epsilon), times max(|value|, nominal).
const STEP: f64 = 6e-6;

impl Simulation {
    /// Σ_j ∂unknown_i/∂known_j · dv_j with states among the knowns or state
    /// derivatives among the unknowns.
    pub(super) fn partials(
        &self,
        unknowns: &[Var],
        knowns: &[Var],
        dv: &[f64],
    ) -> Outcome<Vec<f64>> {
        let known: Vec<Known> = knowns
            .iter()
            .map(|&k| known_of(k))
            .collect::<Outcome<_>>()?;
        for &u in unknowns {
            check_unknown(u)?;
        }
        if let Some(bad) = dv.iter().find(|d| !d.is_finite()) {
            return Err(Failure::error(format!("dvKnown must be finite, got {bad}")));
        }
        let a = self.view()?;
        let x = a.continuous_states();
        let s = a.input_sensitivities();
        let mut out = vec![0.0; unknowns.len()];
        for (&k, &d) in known.iter().zip(dv) {
            if d == 0.0 {
                continue;
            }
            let (up, down, h) = self.perturb(&a, x, k)?;
            for (o, &u) in out.iter_mut().zip(unknowns) {
                let exact = match (binding(u), k) {
                    (Binding::Output { feedthrough, .. }, Known::Input(i)) => {
                        Some(feedthrough.partial(i, &s))
                    }
                    _ => None,
                };
                let slope = exact.unwrap_or_else(|| (value(u, &up) - value(u, &down)) / (2.0 * h));
                *o += slope * d;
            }
        }
        Ok(out)
    }

    /// The model at the known moved by ±h; returns both and h.
    fn perturb(
        &self,
        a: &sma_model::Actuator,
        x: [f64; 4],
        k: Known,
    ) -> Outcome<(Evaluated, Evaluated, f64)> {
        let u = a.inputs();
        let eval = |sign: f64, h: f64| {
            let (mut x, mut u) = (x, u);
            match k {
                Known::State(row) => x[row] += sign * h,
                Known::Input(i) => *i.slot(&mut u) += sign * h,
            }
            a.evaluate_at(&x, u)
                .map_err(|e| Failure::discard(format!("no directional derivative here: {e}")))
        };
        let h = match k {
            Known::State(row) => STEP * x[row].abs().max(NOMINALS[row]),
            Known::Input(i) => STEP * input_value(i, &u).abs().max(1.0),
        };
        Ok((eval(1.0, h)?, eval(-1.0, h)?, h))
    }
}

type Evaluated = ([f64; 4], Outputs);

fn input_value(i: Input, u: &Inputs) -> f64 {
    let mut u = *u;
    *i.slot(&mut u)
}

fn known_of(k: Var) -> Outcome<Known> {
    if let Binding::Input(i) = binding(k) {
        return Ok(Known::Input(i));
    }
    match STATES.iter().position(|s| s.0 == k) {
        Some(row) => Ok(Known::State(row)),
        None => Err(Failure::error(format!(
            "known `{}` is neither an input nor a continuous state",
            k.spec().name
        ))),
    }
}

fn check_unknown(u: Var) -> Outcome {
    match binding(u) {
        Binding::Output { .. } | Binding::Derivative(_) => Ok(()),
        _ => Err(Failure::error(format!(
            "unknown `{}` is not a Real output or a state derivative",
            u.spec().name
        ))),
    }
}

/// The unknown's value in an evaluation.
fn value(u: Var, (dx, outputs): &Evaluated) -> f64 {
    match binding(u) {
        Binding::Output { value, .. } => value(outputs),
        Binding::Derivative(row) => dx[row],
        _ => unreachable!("checked by check_unknown"),
    }
}
