//! The Model Exchange part of the model: the continuous state handed to
//! and from the importer, its derivatives and event indicators, and the
//! relations of the last event. The importer never says which indicator
//! crossed: the relations z > 0 seen at the last event are kept (frozen in
//! Continuous-Time Mode, FMI 2.0, section 3.1) and compared with the
//! current signs at fmi2EnterEventMode; fmi2NewDiscreteStates then makes
//! the branch switch exactly as the Co-Simulation solver does at an event.
//!
//! The reported indicators carry a hysteresis (FMI 2.0.5 section 3.1: "a
//! hysteresis should be added for the event indicators"): while a relation
//! is frozen false an indicator reports z − ε, while true z + ε, with ε per
//! component ([`HYSTERESIS`]). So when a reported indicator crosses zero the
//! raw relation has really flipped: an integrator that lands exactly on a
//! switching value (a reported 0.0) is past it, never before it, and the
//! crossing is not lost. The events themselves are decided on the raw
//! values, as the Co-Simulation solver decides them.
//!
//! The validity limits of the state (yield, temperature, slack wire) are
//! indicators too (after the two kinetic ones), so the importer stops at a
//! limit as exactly as at a branch switch. Their crossings never touch the
//! branch: at every fmi2NewDiscreteStates the guard (`physics::limits`) is
//! applied to the state, whatever made the event, and a state limit passed
//! since the last event is reported there, once per crossing: with
//! `limit_action` = warn as fmi2Warning, with discard as
//! terminateSimulation = true. Nothing is reported from
//! fmi2GetDerivatives or fmi2GetEventIndicators (an integrator's trial
//! states may lie anywhere). fmi2CompletedIntegratorStep is the safety net
//! for an importer that steps over a limit without an event: it asks for
//! one (enterEventMode = true), and the event reports the limit.
//!
//! A load step makes the stress jump (taken up elastically), a change of
//! the continuous state that only an event may make. Set in Event Mode it
//! acts at once; set in Continuous-Time Mode (allowed: `load_force` is a
//! continuous input, FMI 2.0.5 section 3.2.3) it is pending: the model
//! (derivatives, indicators, outputs) keeps the load of the last event,
//! fmi2GetReal(load_force) gives the value set,
//! fmi2CompletedIntegratorStep asks for an event, and
//! fmi2NewDiscreteStates takes the step up there
//! (valuesOfContinuousStatesChanged = true). The pending load is the
//! difference of the instance's and the model's `load_force`, so an FMU
//! state carries it without a new field.

use super::{Exchange, Simulation};
use crate::machine::Mode;
use crate::outcome::{Failure, Outcome};
use crate::settings::LimitAction;
use crate::variables::NUMBER_OF_EVENT_INDICATORS;
use sma_model::actuator::exchange::{
    Crossing, INDICATORS, KINETIC_INDICATORS, LIMIT_INDICATORS, NOMINALS, STATES,
};
use sma_model::kinetics::Switching;
use sma_model::limits::{self, LimitSet};
use sma_model::{Actuator, Branch, Inputs};

// numberOfEventIndicators in modelDescription.xml (from variables.toml) is
// the physics' count.
const _: () = assert!(INDICATORS == NUMBER_OF_EVENT_INDICATORS);

/// The hysteresis ε of the reported event indicators, each on its own
/// scale: the kinetic indicators are min(band, direction) of a phase angle
/// (rad) and its rate (rad/s), so each part is offset by its own ε (a
/// minimum of offset parts crosses zero only where every raw part has);
/// then the margins yield − σ (Pa), T_max − T (K) and σ (Pa). About 1e-9
/// of each part's scale (1e-9 rad is 1.7e-9 K of Table 1's austenite
/// band), far above rounding, far below anything the physics resolves.
pub struct Hysteresis {
    /// rad, rad/s.
    pub kinetic: (f64, f64),
    /// Pa, K, Pa.
    pub limits: [f64; LIMIT_INDICATORS.len()],
}

/// The FMU's hysteresis (see [`Hysteresis`]).
pub const HYSTERESIS: Hysteresis = Hysteresis {
    kinetic: (1e-9, 1e-9),
    limits: [0.1, 1e-9, 0.1],
};

/// The reported indicators for the frozen `relations`: raw z ± ε per part
/// (+ while the relation is true, − while false).
fn with_hysteresis(
    switching: &[Switching; KINETIC_INDICATORS],
    raw: &[f64; INDICATORS],
    relations: &[bool; INDICATORS],
) -> [f64; INDICATORS] {
    let side = |i: usize| if relations[i] { 1.0 } else { -1.0 };
    let mut z = *raw;
    for (i, s) in switching.iter().enumerate() {
        let (band, direction) = HYSTERESIS.kinetic;
        z[i] = s.offset(side(i) * band, side(i) * direction);
    }
    for (k, eps) in HYSTERESIS.limits.iter().enumerate() {
        let i = KINETIC_INDICATORS + k;
        z[i] = raw[i] + side(i) * eps;
    }
    z
}

/// The result of fmi2NewDiscreteStates.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteUpdate {
    /// The branch before and after.
    pub branches: (Branch, Branch),
    pub states_changed: bool,
    /// The message (fmi2Warning), if any: the state limits passed since the
    /// last event, a transformation start found only past its band.
    pub limit_message: Option<String>,
    /// terminateSimulation: a limit was passed with `limit_action` =
    /// discard (at this event or before).
    pub terminate: bool,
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
    /// A time at which the state has no equilibrium is an fmi2Error (FMI
    /// 2.0.5 section 2.1.3 defines no fmi2Discard for fmi2SetTime), the
    /// time unchanged. A load set in Continuous-Time Mode stays pending.
    pub fn set_time(&mut self, t: f64) -> Outcome {
        if !t.is_finite() {
            return Err(Failure::error(format!("time must be finite, got {t}")));
        }
        let start = self.start_time;
        self.live().set_time(t - start).map_err(|e| {
            Failure::error(format!(
                "fmi2SetTime({t}): {e}; the model cannot be evaluated there, the time stays \
                 at {} s",
                self.time
            ))
        })?;
        self.time = t;
        let load_force = self.inputs.load_force;
        self.inputs = Inputs {
            load_force,
            ..self.live().inputs()
        };
        Ok(())
    }

    /// A load step set in Continuous-Time Mode that the model has not taken
    /// up yet (it is, at the next event): the instance's `load_force`
    /// differs from the model's.
    pub fn load_pending(&self) -> bool {
        match (&self.exchange, &self.actuator) {
            (Some(_), Some(a)) => a.inputs().load_force != self.inputs.load_force,
            _ => false,
        }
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

    /// fmi2GetEventIndicators (also in Initialization Mode, where no
    /// relation is frozen yet: the raw values): with the hysteresis of the
    /// relations frozen at the last event.
    pub fn indicators(&self, ni: usize) -> Outcome<[f64; INDICATORS]> {
        count(ni, INDICATORS, "ni", "event indicators")?;
        let (raw, switching) = self
            .view()?
            .indicators_with_switching()
            .map_err(|e| Failure::discard(e.to_string()))?;
        match (&self.exchange, self.mode) {
            (Some(ex), mode) if mode != Mode::InitializationMode => {
                Ok(with_hysteresis(&switching, &raw, &ex.relations))
            }
            _ => Ok(raw),
        }
    }

    /// The indicators without hysteresis: what the events are decided on.
    fn raw_indicators(&self) -> Outcome<[f64; INDICATORS]> {
        let a = self.view()?;
        a.event_indicators()
            .map_err(|e| Failure::discard(e.to_string()))
    }

    /// The relations z > 0 now, kept as those of the current event.
    pub fn freeze_relations(&mut self) -> Outcome {
        let z = self.raw_indicators()?;
        let ex = self.exchange_mut();
        ex.relations = z.map(|v| v > 0.0);
        ex.pending = None;
        Ok(())
    }

    /// The first kinetic indicator whose raw relation differs from the
    /// frozen one, if any.
    fn kinetic_change(&self) -> Outcome<Option<usize>> {
        let z = self.raw_indicators()?;
        let ex = self.exchange.as_ref().expect("a Model Exchange instance");
        Ok((0..KINETIC_INDICATORS).find(|&i| (z[i] > 0.0) != ex.relations[i]))
    }

    /// fmi2EnterEventMode: finds the kinetic indicator whose relation
    /// changed since the last event (by the standard's rule on the raw
    /// value: z > 0 became z <= 0 or back; the reported value, with its
    /// hysteresis, has crossed zero only once the raw one is past it). A
    /// limit indicator that changed at the same instant does not hide it:
    /// limits are checked at every event anyway.
    pub fn enter_event_mode(&mut self) -> Outcome {
        let changed = self.kinetic_change().map_err(no_discard)?;
        let ex = self.exchange_mut();
        ex.pending = ex.pending.or(changed);
        self.mode = Mode::EventMode;
        Ok(())
    }

    /// fmi2NewDiscreteStates: a pending load step taken up (as if set
    /// now in Event Mode: the elastic jump, the branch re-selected, any
    /// located crossing handled by that), else the branch switch of a
    /// located crossing (the Co-Simulation event handling); then the new
    /// relations and the guard on the state (see the module
    /// documentation). If the load step or the switch finds no
    /// equilibrium, the model cannot go on past this instant: the state
    /// stays as it was, terminateSimulation = true with the reason (FMI
    /// 2.0.5 section 2.1.3 defines no fmi2Discard for this function).
    pub fn new_discrete_states(&mut self) -> Outcome<DiscreteUpdate> {
        let before = self.live().branch();
        let skipped = match self.discrete_change() {
            Ok(skipped) => skipped,
            Err(why) => return Ok(self.terminate_at_event(before, why)),
        };
        let after = self.live().branch();
        self.freeze_relations().map_err(no_discard)?;
        let limit_message = self.limits_at_event().map_err(no_discard)?;
        let states_changed = std::mem::take(&mut self.exchange_mut().states_changed);
        let messages: Vec<String> = [skipped, limit_message].into_iter().flatten().collect();
        Ok(DiscreteUpdate {
            branches: (before, after),
            states_changed,
            limit_message: (!messages.is_empty()).then(|| messages.join("; ")),
            terminate: self.terminated,
        })
    }

    /// The update of an event whose discrete change failed: the state as it
    /// was, terminateSimulation with the reason.
    fn terminate_at_event(&mut self, branch: Branch, why: String) -> DiscreteUpdate {
        self.terminated = true;
        let states_changed = std::mem::take(&mut self.exchange_mut().states_changed);
        DiscreteUpdate {
            branches: (branch, branch),
            states_changed,
            limit_message: Some(format!(
                "{why}; terminateSimulation = true, the state stays at t = {} s; call \
                 fmi2Terminate",
                self.time
            )),
            terminate: true,
        }
    }

    /// The discrete change of an event: the pending load step, else the
    /// pending crossing. On failure nothing has changed. A transformation
    /// start found only after the wire had passed its whole band (an
    /// importer that stepped over the event, caught late by
    /// fmi2CompletedIntegratorStep) is completed at once, the state jumping
    /// (valuesOfContinuousStatesChanged); the message (fmi2Warning) says so.
    fn discrete_change(&mut self) -> Result<Option<String>, String> {
        let t = self.time;
        if self.load_pending() {
            let (load, backup) = (self.inputs.load_force, self.actuator.clone());
            return self.apply_inputs().map(|()| None).map_err(|f| {
                self.actuator = backup;
                format!(
                    "the load step to {load} N set in Continuous-Time Mode, taken up at t = {t} \
                     s, failed: {}",
                    f.message
                )
            });
        }
        let Some(i) = self.exchange_mut().pending.take() else {
            return Ok(None);
        };
        let crossing = self
            .live()
            .cross(i)
            .map_err(|e| format!("the branch switch at t = {t} s failed: {e}"))?;
        let Crossing::CompletedLate {
            from: [temp, sigma, xi],
        } = crossing
        else {
            return Ok(None);
        };
        self.exchange_mut().states_changed = true;
        let after = self.live().outputs();
        let which = ["reverse (austenite)", "forward (martensite)"][i];
        Ok(Some(format!(
            "at t = {t} s the {which} transformation's start was found only past the end of \
             its band: the importer's step went over the event; the transformation is \
             completed at once, adiabatically (wire_temperature {:.3} -> {:.3} K, \
             martensite_fraction {:.4} -> {:.4}, stress {:.2} -> {:.2} MPa); locate the event \
             indicators' zero crossings or take smaller steps",
            temp,
            after.wire_temperature,
            xi,
            after.martensite_fraction,
            sigma / 1e6,
            after.stress / 1e6
        )))
    }

    /// The guard at an event: non-finite values are an Error; the state
    /// limits passed since the last event are reported (the message), with
    /// `limit_action` = discard also ending the run (`terminated`).
    fn limits_at_event(&mut self) -> Outcome<Option<String>> {
        let crossed = self.guard_state()?;
        let ex = self.exchange_mut();
        let newly = crossed.state_limits().newly(ex.reported);
        ex.reported = crossed.state_limits();
        if newly.is_empty() {
            return Ok(None);
        }
        let a = self.actuator.as_ref().expect("Event Mode has a model");
        let (y, voltage) = (a.outputs(), self.inputs.voltage);
        if self.settings.limit_action == LimitAction::Warn {
            return Ok(Some(self.limit_warning(newly, &y, voltage)));
        }
        self.terminated = true;
        let p = &self.settings.params;
        let why: Vec<String> = newly
            .iter()
            .map(|l| limits::describe(l, p, &y, voltage))
            .collect();
        Ok(Some(format!(
            "at t = {} s, {}; limit_action = discard: terminateSimulation = true, the state stays \
             at the crossing (limit_exceeded = {}); call fmi2Terminate",
            self.time,
            why.join("; "),
            self.limit_exceeded.0
        )))
    }

    /// Every value finite (else an Error naming the time), then the limits
    /// the current state and inputs cross, kept in `limit_exceeded`. A
    /// state limit counts from its indicator's zero on (z <= 0, the
    /// standard's relation): an importer that stops exactly at the root,
    /// as CVode does, has reached the limit there.
    fn guard_state(&mut self) -> Outcome<LimitSet> {
        let a = self.actuator.as_ref().expect("the model exists");
        let (y, energy) = a.outputs_and_energy();
        self.check_finite(&y, &energy, self.time)?;
        let z = self.raw_indicators()?;
        let at_zero = LIMIT_INDICATORS
            .iter()
            .zip(&z[KINETIC_INDICATORS..])
            .filter(|(_, v)| !(**v > 0.0))
            .fold(LimitSet::NONE, |set, (l, _)| set.with(*l));
        let crossed = limits::check(&self.settings.params, &y, self.inputs.voltage);
        self.limit_exceeded = crossed.union(at_zero);
        Ok(self.limit_exceeded)
    }

    /// fmi2CompletedIntegratorStep: the guard on the accepted state, with
    /// nothing reported here (the indicators locate the limits, the event
    /// reports them). An event is asked for (the safety net for an importer
    /// that misses a root, or does not look for them) when a state limit was
    /// passed without one, when a kinetic relation at the step's end differs
    /// from the frozen one (a transformation started, ended or reversed
    /// within the step), and for a load step set in Continuous-Time Mode
    /// (taken up at that event). A limit the state is back within is
    /// re-armed. Returns (enterEventMode, terminateSimulation).
    pub fn completed_step(&mut self) -> Outcome<(bool, bool)> {
        let crossed = self.guard_state().map_err(no_discard)?.state_limits();
        let kinetic = self.kinetic_change().map_err(no_discard)?.is_some();
        let ex = self.exchange_mut();
        ex.reported = LimitSet(ex.reported.0 & crossed.0);
        let missed = !crossed.newly(ex.reported).is_empty();
        Ok((missed || kinetic || self.load_pending(), self.terminated))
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

/// A failure of a function for which FMI 2.0.5 section 2.1.3 defines no
/// fmi2Discard (fmi2EnterEventMode, fmi2NewDiscreteStates,
/// fmi2CompletedIntegratorStep) as an fmi2Error with the same message.
fn no_discard(f: Failure) -> Failure {
    Failure::error(f.message)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::Interface;

    /// A Model Exchange simulation after fmi2ExitInitializationMode (Table 1).
    fn event_mode() -> Simulation {
        let mut sim = Simulation::start_as(Interface::ModelExchange);
        sim.setup(None, 0.0, None).unwrap();
        sim.mode = Mode::InitializationMode;
        sim.exit_initialization().unwrap();
        sim.mode = Mode::EventMode;
        sim
    }

    /// The model's load ramped at 1e12 N/s from t = 0 (its own input track,
    /// which no ME call sets): from t = 1 s on it has no equilibrium.
    fn ramp_beyond_equilibrium(sim: &mut Simulation) {
        let a = sim.live();
        let rate = Inputs {
            voltage: 0.0,
            ambient_temperature: 0.0,
            load_force: 1e12,
            air_velocity: 0.0,
        };
        a.set_input_track(a.inputs(), rate).unwrap();
    }

    #[test]
    fn set_time_without_equilibrium_is_an_error_not_a_discard() {
        let mut sim = event_mode();
        ramp_beyond_equilibrium(&mut sim);
        let f = sim.set_time(1.0).unwrap_err();
        assert_eq!(f.status, crate::types::ERROR, "{}", f.message);
        assert!(f.message.contains("fmi2SetTime(1)"), "{}", f.message);
        assert_eq!(sim.time, 0.0);
    }

    #[test]
    fn a_failed_branch_switch_terminates_without_discard() {
        let mut sim = event_mode();
        ramp_beyond_equilibrium(&mut sim);
        // The model moved to t = 1 s unchecked, as if it had got there.
        let snapshot = crate::snapshot::Snapshot::of(&sim);
        let mut v = serde_json::to_value(&snapshot).unwrap();
        v["actuator"]["time"] = 1.0.into();
        v["time"] = 1.0.into();
        let snapshot: crate::snapshot::Snapshot = serde_json::from_value(v).unwrap();
        let mut sim = snapshot.restore().unwrap();
        sim.inputs = sim.live().inputs();
        sim.exchange_mut().pending = Some(0);
        let branch = sim.live().branch();
        let update = sim.new_discrete_states().expect("no Discard, no Error");
        assert!(update.terminate && sim.terminated);
        assert_eq!(update.branches, (branch, branch));
        let why = update
            .limit_message
            .expect("the reason, logged as fmi2Warning");
        assert!(why.contains("branch switch at t = 1 s failed"), "{why}");
        assert!(why.contains("terminateSimulation = true"), "{why}");
    }
}
