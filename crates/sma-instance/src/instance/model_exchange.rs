//! The Model Exchange operations of an instance (FMI 2.0, chapter 3): time
//! and continuous states from the importer, derivatives and event
//! indicators to it, and the mode changes of the ME state machine. A child
//! of [`instance`](super) beside `cosim`; the model part is
//! [`Simulation`](crate::simulation::Simulation)'s.

use super::Instance;
use crate::machine::Mode;
use crate::outcome::{Failure, Outcome};

/// The fields of fmi2EventInfo this FMU fills (the rest are false / 0).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time_defined: bool,
    pub next_event_time: f64,
}

impl Instance {
    /// fmi2SetTime.
    pub fn set_time(&mut self, t: f64) -> Outcome {
        self.sim.set_time(t)
    }

    /// fmi2SetContinuousStates.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        self.sim.set_states(x)
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&self, out: &mut [f64]) -> Outcome {
        let x = self.sim.states(out.len())?;
        out.copy_from_slice(&x);
        Ok(())
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&self, out: &mut [f64]) -> Outcome {
        let x = self.sim.nominals(out.len())?;
        out.copy_from_slice(&x);
        Ok(())
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&self, out: &mut [f64]) -> Outcome {
        let dx = self.sim.derivatives(out.len())?;
        finite_all(&dx, "a derivative")?;
        out.copy_from_slice(&dx);
        Ok(())
    }

    /// fmi2GetEventIndicators.
    pub fn get_event_indicators(&self, out: &mut [f64]) -> Outcome {
        let z = self.sim.indicators(out.len())?;
        finite_all(&z, "an event indicator")?;
        out.copy_from_slice(&z);
        Ok(())
    }

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> Outcome {
        self.sim.enter_event_mode()
    }

    /// fmi2NewDiscreteStates: one pass settles everything (the branch
    /// switch is the only discrete change; no time events). A state limit
    /// passed since the last event makes it return fmi2Warning with the
    /// logged reason (once per crossing); with `limit_action` = discard it
    /// also sets terminateSimulation. Not fmi2Discard: FMI 2.0 defines no
    /// Discard for this function, and after fmi2Error fmi2Terminate would
    /// no longer be allowed. The standard then has the importer call
    /// fmi2Terminate and expects the reason in the log (section 3.2.2).
    pub fn new_discrete_states(&mut self) -> Outcome<EventInfo> {
        let update = self.sim.new_discrete_states()?;
        let (before, after) = update.branches;
        if before != after {
            let now = self.sim.time;
            self.event(&format!(
                "fmi2NewDiscreteStates: transformation branch {before:?} -> {after:?} at t = {now} s"
            ));
        }
        self.warn(update.limit_message);
        Ok(EventInfo {
            values_of_continuous_states_changed: update.states_changed,
            terminate_simulation: update.terminate,
            ..EventInfo::default()
        })
    }

    /// fmi2EnterContinuousTimeMode: the relations stay those of the last
    /// fmi2NewDiscreteStates.
    pub fn enter_continuous_time_mode(&mut self) -> Outcome {
        self.sim.mode = Mode::ContinuousTimeMode;
        Ok(())
    }

    /// fmi2CompletedIntegratorStep: non-finite values are an Error; no
    /// limit is reported here. enterEventMode = true only as the safety
    /// net for a state limit passed without an event (the event reports
    /// it); terminateSimulation = true after a limit ended the run.
    /// Returns (enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&mut self) -> Outcome<(bool, bool)> {
        self.sim.completed_step()
    }
}

fn finite_all(values: &[f64], what: &str) -> Outcome {
    match values.iter().find(|v| !v.is_finite()) {
        None => Ok(()),
        Some(v) => Err(Failure::error(format!(
            "{what} would be {v}: the model gives no finite value here; nothing is returned"
        ))),
    }
}
