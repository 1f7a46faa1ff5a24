//! The Co-Simulation operations of an instance: stepping, input and output
//! derivatives, directional derivatives and the status queries. A child of
//! [`instance`](super), so it uses the instance's private helpers; the
//! Model Exchange module (`model_exchange`) sits beside it the same way.

use super::{finite, resolve, Instance};
use crate::fmi2::outcome::{Failure, Outcome};
use crate::fmi2::types::*;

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

    /// fmi2SetRealInputDerivatives (first order only), all or nothing. The
    /// derivative of an input holds from the current time until the input's
    /// value is set again (fmi2SetReal), which clears it; in between the
    /// input ramps linearly, also over several steps.
    pub fn set_input_derivatives(
        &mut self,
        vrs: &[fmi2ValueReference],
        orders: &[fmi2Integer],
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
        vrs: &[fmi2ValueReference],
        orders: &[fmi2Integer],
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
        unknowns: &[fmi2ValueReference],
        knowns: &[fmi2ValueReference],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Outcome {
        let (u, k) = (resolve(unknowns)?, resolve(knowns)?);
        let values = self.sim.directional(&u, &k, dv_known)?;
        finite(&u, &values, "the directional derivative of ")?;
        dv_unknown.copy_from_slice(&values);
        Ok(())
    }

    /// fmi2GetStatus: no kind applies to a synchronous FMU, so fmi2Discard
    /// ("status not available", as the standard prescribes).
    pub fn status(&mut self, kind: fmi2StatusKind) -> Outcome<fmi2Status> {
        Err(unavailable(kind, "fmi2Status")?)
    }

    /// fmi2GetRealStatus: fmi2LastSuccessfulTime, the instance time (after
    /// a discarded step: the start of that step).
    pub fn real_status(&mut self, kind: fmi2StatusKind) -> Outcome<f64> {
        match kind {
            fmi2LastSuccessfulTime => Ok(self.sim.time),
            _ => Err(unavailable(kind, "fmi2Real")?),
        }
    }

    /// fmi2GetIntegerStatus: no Integer status is defined.
    pub fn integer_status(&mut self, kind: fmi2StatusKind) -> Outcome<fmi2Integer> {
        Err(unavailable(kind, "fmi2Integer")?)
    }

    /// fmi2GetBooleanStatus: fmi2Terminated is true once a step was
    /// discarded at a validity limit (`limit_action` = discard: no smaller
    /// step cures it); after any other Discard false (a smaller step may
    /// succeed).
    pub fn boolean_status(&mut self, kind: fmi2StatusKind) -> Outcome<bool> {
        match kind {
            fmi2Terminated => Ok(self.sim.terminated),
            _ => Err(unavailable(kind, "fmi2Boolean")?),
        }
    }

    /// fmi2GetStringStatus: fmi2PendingStatus only exists while a step is pending.
    pub fn string_status(&mut self, kind: fmi2StatusKind) -> Outcome {
        Err(unavailable(kind, "fmi2String")?)
    }
}

/// The Discard for a status this FMU cannot give; an unknown kind is an error.
fn unavailable(kind: fmi2StatusKind, type_name: &str) -> Outcome<Failure> {
    let why = match kind {
        fmi2DoStepStatus | fmi2PendingStatus => {
            "this FMU runs synchronously: fmi2DoStep never returns fmi2Pending"
        }
        fmi2LastSuccessfulTime | fmi2Terminated => "it is of another type",
        _ => return Err(Failure::error(format!("unknown fmi2StatusKind {kind}"))),
    };
    let name = kind_name(kind);
    Ok(Failure::discard(format!(
        "{name} is not available as {type_name}: {why}"
    )))
}

fn kind_name(kind: fmi2StatusKind) -> &'static str {
    match kind {
        fmi2DoStepStatus => "fmi2DoStepStatus",
        fmi2PendingStatus => "fmi2PendingStatus",
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime",
        _ => "fmi2Terminated",
    }
}
