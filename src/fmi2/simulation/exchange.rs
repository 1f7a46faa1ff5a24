//! The Model Exchange part of the model: the continuous state handed to
//! and from the importer, its derivatives and event indicators, and the
//! relations of the last event. The importer never says which indicator
//! crossed: the relations z > 0 seen at the last event are kept (frozen in
//! Continuous-Time Mode, FMI 2.0, section 3.1) and compared with the
//! current signs at fmi2EnterEventMode; fmi2NewDiscreteStates then makes
//! the branch switch exactly as the Co-Simulation solver does at an event.

use super::{Exchange, Simulation};
use crate::fmi2::machine::Mode;
use crate::fmi2::outcome::{Failure, Outcome};
use crate::physics::actuator::exchange::{INDICATORS, NOMINALS, STATES};
use crate::physics::{Actuator, Branch};

/// The result of fmi2NewDiscreteStates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteUpdate {
    /// The branch before and after.
    pub branches: (Branch, Branch),
    pub states_changed: bool,
}

impl Simulation {
    /// A Model Exchange instance (fmi2Instantiate with fmi2ModelExchange).
    pub fn is_model_exchange(&self) -> bool {
        self.exchange.is_some()
    }

    fn exchange_mut(&mut self) -> &mut Exchange {
        self.exchange
            .as_mut()
            .expect("Model Exchange calls run on Model Exchange instances")
    }

    /// The model in Event or Continuous-Time Mode (after initialization).
    fn live(&mut self) -> &mut Actuator {
        self.actuator
            .as_mut()
            .expect("Event and Continuous-Time Mode have a model")
    }

    /// fmi2SetTime: a finite time; the model time is relative to the start.
    pub fn set_time(&mut self, t: f64) -> Outcome {
        if !t.is_finite() {
            return Err(Failure::error(format!("time must be finite, got {t}")));
        }
        let start = self.start_time;
        self.live().set_time(t - start).map_err(Failure::discard)?;
        self.time = t;
        self.inputs = self.live().inputs();
        Ok(())
    }

    /// fmi2SetContinuousStates: `x` of length nx; NaN or infinite values
    /// are an error, a state outside the model's domain (T <= 0, a stress
    /// the geometry cannot carry) a Discard; either way nothing is set.
    pub fn set_states(&mut self, x: &[f64]) -> Outcome {
        let x = states_of(x, "nx")?;
        if let Some(v) = x.iter().find(|v| !v.is_finite()) {
            return Err(Failure::error(format!(
                "the continuous states must be finite, got {v} (x = {x:?})"
            )));
        }
        self.live()
            .set_continuous_states(&x)
            .map_err(Failure::discard)
    }

    /// fmi2GetContinuousStates (also in Initialization Mode: the start state).
    pub fn states(&self, nx: usize) -> Outcome<[f64; STATES]> {
        count(nx, STATES, "nx", "continuous states")?;
        Ok(self.view()?.continuous_states())
    }

    /// fmi2GetNominalsOfContinuousStates: fixed.
    pub fn nominals(&self, nx: usize) -> Outcome<[f64; STATES]> {
        count(nx, STATES, "nx", "continuous states")?;
        Ok(NOMINALS)
    }

    /// fmi2GetDerivatives.
    pub fn derivatives(&self, nx: usize) -> Outcome<[f64; STATES]> {
        count(nx, STATES, "nx", "continuous states")?;
        let a = self.view()?;
        a.derivatives().map_err(|e| Failure::discard(e.to_string()))
    }

    /// fmi2GetEventIndicators (also in Initialization Mode).
    pub fn indicators(&self, ni: usize) -> Outcome<[f64; INDICATORS]> {
        count(ni, INDICATORS, "ni", "event indicators")?;
        let a = self.view()?;
        a.event_indicators()
            .map_err(|e| Failure::discard(e.to_string()))
    }

    /// The relations z > 0 now, kept as those of the current event.
    pub fn freeze_relations(&mut self) -> Outcome {
        let z = self.indicators(INDICATORS)?;
        let ex = self.exchange_mut();
        ex.relations = z.map(|v| v > 0.0);
        ex.pending = None;
        Ok(())
    }

    /// fmi2EnterEventMode: finds the indicator whose relation changed since
    /// the last event (by the standard's rule: z > 0 became z <= 0 or back;
    /// an importer stopping at z = 0 coming from below has not crossed yet).
    pub fn enter_event_mode(&mut self) -> Outcome {
        let z = self.indicators(INDICATORS)?;
        let ex = self.exchange_mut();
        let changed = (0..INDICATORS).find(|&i| (z[i] > 0.0) != ex.relations[i]);
        ex.pending = ex.pending.or(changed);
        self.mode = Mode::EventMode;
        Ok(())
    }

    /// fmi2NewDiscreteStates: the branch switch of a located crossing (the
    /// Co-Simulation event handling), then the new relations.
    pub fn new_discrete_states(&mut self) -> Outcome<DiscreteUpdate> {
        let pending = self.exchange_mut().pending.take();
        let before = self.live().branch();
        if let Some(i) = pending {
            let t = self.time;
            self.live().cross(i).map_err(|e| {
                Failure::discard(format!("the branch switch at t = {t} s failed: {e}"))
            })?;
        }
        let after = self.live().branch();
        self.freeze_relations()?;
        let states_changed = std::mem::take(&mut self.exchange_mut().states_changed);
        Ok(DiscreteUpdate {
            branches: (before, after),
            states_changed,
        })
    }

    /// fmi2CompletedIntegratorStep: the guard rails of fmi2DoStep on the
    /// accepted state. With `limit_action` = discard a state limit is a
    /// Discard naming it; with warn it returns the warning for the limits
    /// crossed anew (once per crossing) and the integration goes on.
    pub fn completed_step(&mut self) -> Outcome<Option<String>> {
        let a = self
            .actuator
            .as_ref()
            .expect("Continuous-Time Mode has a model");
        let (y, energy) = a.outputs_and_energy();
        let voltage = self.inputs.voltage;
        let newly = self.check_limits(&y, &energy, voltage, self.time)?;
        Ok((!newly.is_empty()).then(|| self.limit_warning(newly, &y, voltage)))
    }

    /// After inputs changed in Event Mode (the branch re-selected from the
    /// signs, as at a Co-Simulation communication point): no crossing is
    /// pending any more; a load step moved the stress state.
    pub(super) fn inputs_changed_at_event(&mut self, load_changed: bool) {
        if let Some(ex) = &mut self.exchange {
            ex.pending = None;
            ex.states_changed |= load_changed;
        }
    }
}

/// The `n` values of a state vector of length [`STATES`].
fn states_of(x: &[f64], what: &str) -> Outcome<[f64; STATES]> {
    count(x.len(), STATES, what, "continuous states")?;
    Ok([x[0], x[1], x[2], x[3]])
}

fn count(n: usize, expected: usize, what: &str, kind: &str) -> Outcome {
    if n == expected {
        Ok(())
    } else {
        Err(Failure::error(format!(
            "{what} = {n}, but this FMU has {expected} {kind}"
        )))
    }
}
