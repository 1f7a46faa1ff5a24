//! The Co-Simulation operations of an instance: stepping, input and output
//! derivatives, directional derivatives, the time and whether a limit ended the run. A child of
//! [`instance`](super), so it uses the instance's private helpers; the
//! Model Exchange module (`model_exchange`) sits beside it the same way.

use super::model_exchange::EventInfo;
use super::{finite, resolve, Instance};
use crate::machine::Mode;
use crate::outcome::{Failure, Outcome};
use crate::simulation::Handles;
use crate::types::ValueReference;

impl Instance {
    /// fmi2DoStep. `noSetFMUStatePriorToCurrentPoint` needs no action: a
    /// state, once saved, is independent of the instance. fmi2Warning (the
    /// step is done) when a ramped voltage crosses max_voltage in the step,
    /// or a state limit is crossed with `limit_action` = warn.
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        let report = self.sim.do_step(t, h)?;
        let (before, after) = report.branches;
        let warning = self.sim.voltage_warning();
        self.warn(warning);
        self.warn(report.warning);
        if before != after {
            let now = self.sim.time;
            self.event(&format!(
                "fmi2DoStep: transformation branch {before:?} -> {after:?} in the step to t = {now} s"
            ));
        }
        Ok(())
    }

    /// fmi3DoStep: as [`Self::do_step`], for an importer that handles
    /// early returns and events (`simulation::early`). Returns (returned
    /// early, terminate, event handling needed).
    pub fn do_step_handling(&mut self, t: f64, h: f64) -> Outcome<(bool, bool, bool)> {
        let step = self.sim.do_step_handling(t, h, self.handles)?;
        let (before, after) = step.report.branches;
        let warning = self.sim.voltage_warning();
        self.warn(warning);
        self.warn(step.report.warning);
        let now = self.sim.time;
        if before != after {
            self.event(&format!(
                "fmi3DoStep: transformation branch {before:?} -> {after:?} in the step to t = {now} s"
            ));
        }
        if step.returned_early {
            self.event(&format!("fmi3DoStep: returned early at t = {now} s"));
        }
        Ok((step.returned_early, step.terminate, step.event))
    }

    /// What the importer handles (fmi3InstantiateCoSimulation).
    pub fn handles(&self) -> Handles {
        self.handles
    }

    /// fmi3EnterEventMode in Co-Simulation: only for an importer that
    /// said it uses Event Mode.
    pub fn enter_event_mode_cs(&mut self) -> Outcome {
        if !self.handles.events {
            return Err(Failure::error(
                "eventModeUsed = false at instantiation: this instance has no Event Mode",
            ));
        }
        self.sim.mode = Mode::EventMode;
        Ok(())
    }

    /// fmi3UpdateDiscreteStates in Co-Simulation: the step that returned
    /// at the event handled it (the branch switched as the solver located
    /// it, the limit as `limit_action` says), so nothing changes here.
    pub fn update_discrete_states_cs(&mut self) -> Outcome<EventInfo> {
        Ok(EventInfo {
            terminate_simulation: self.sim.terminated,
            ..EventInfo::default()
        })
    }

    /// fmi3EnterStepMode.
    pub fn enter_step_mode(&mut self) -> Outcome {
        self.sim.mode = Mode::StepComplete;
        Ok(())
    }

    /// fmi2SetRealInputDerivatives (first order only), all or nothing. The
    /// derivative of an input holds from the current time until the input's
    /// value is set again (fmi2SetReal), which clears it; in between the
    /// input ramps linearly, also over several steps.
    pub fn set_input_derivatives(
        &mut self,
        vrs: &[ValueReference],
        orders: &[i32],
        values: &[f64],
    ) -> Outcome {
        let vars = resolve(vrs)?;
        let mut next = self.sim.clone();
        for ((&var, &order), &value) in vars.iter().zip(orders).zip(values) {
            next.set_input_rate(var, order, value)?;
        }
        next.apply_inputs()?;
        self.sim = next;
        Ok(())
    }

    /// fmi2GetRealOutputDerivatives (first order only).
    pub fn get_output_derivatives(
        &mut self,
        vrs: &[ValueReference],
        orders: &[i32],
        out: &mut [f64],
    ) -> Outcome {
        let vars = resolve(vrs)?;
        let values = self.sim.output_rates(&vars, orders)?;
        finite(&vars, &values, "the derivative of ")?;
        out.copy_from_slice(&values);
        Ok(())
    }

    /// fmi2GetDirectionalDerivative: outputs (unknowns) by inputs (knowns).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Outcome {
        let (u, k) = (resolve(unknowns)?, resolve(knowns)?);
        let values = self.sim.directional(&u, &k, dv_known)?;
        finite(&u, &values, "the directional derivative of ")?;
        dv_unknown.copy_from_slice(&values);
        Ok(())
    }

    /// The instance time: fmi2LastSuccessfulTime, after a discarded step
    /// the start of that step.
    pub fn time(&self) -> f64 {
        self.sim.time
    }

    /// True once a step was discarded at a validity limit (`limit_action`
    /// = discard: no smaller step cures it); after any other Discard false
    /// (a smaller step may succeed).
    pub fn terminated(&self) -> bool {
        self.sim.terminated
    }
}
