//! The Model Exchange functions (FMI 2.0, chapter 3) and their safe
//! wrappers on [`Instance`]. Resolved apart from the Co-Simulation table,
//! so a Co-Simulation-only binary still loads.

use crate::types::*;
use crate::{answer, Answer, Fmu, Instance, Status};
use libc::size_t;
use libloading::Library;

functions! {
    /// The 10 Model Exchange functions of a loaded binary, as raw pointers.
    ModelExchangeFunctions {
    fmi2SetTime: fn(fmi2Component, f64) -> fmi2Status;
    fmi2SetContinuousStates: fn(fmi2Component, *const f64, size_t) -> fmi2Status;
    fmi2GetDerivatives: fn(fmi2Component, *mut f64, size_t) -> fmi2Status;
    fmi2GetEventIndicators: fn(fmi2Component, *mut f64, size_t) -> fmi2Status;
    fmi2GetContinuousStates: fn(fmi2Component, *mut f64, size_t) -> fmi2Status;
    fmi2GetNominalsOfContinuousStates: fn(fmi2Component, *mut f64, size_t) -> fmi2Status;
    fmi2EnterEventMode: fn(fmi2Component) -> fmi2Status;
    fmi2NewDiscreteStates: fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
    fmi2EnterContinuousTimeMode: fn(fmi2Component) -> fmi2Status;
    fmi2CompletedIntegratorStep: fn(fmi2Component, fmi2Boolean, *mut fmi2Boolean,
        *mut fmi2Boolean) -> fmi2Status;
    }
}

/// fmi2EventInfo as Rust values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time: Option<f64>,
}

impl Fmu {
    /// The raw Model Exchange functions, if the binary has them.
    pub fn raw_me(&self) -> Option<&ModelExchangeFunctions> {
        self.me.as_ref()
    }
}

/// `$f(component, args...)` of the Model Exchange table; fmi2Error if the
/// binary lacks Model Exchange.
macro_rules! me_call {
    ($self:ident, $f:ident, $($arg:expr),*) => {
        match &$self.fmu.me {
            Some(me) => unsafe { (me.$f)($self.component, $($arg),*) },
            None => fmi2Error,
        }
    };
}

impl Instance<'_> {
    /// fmi2SetTime.
    pub fn set_time(&mut self, t: f64) -> Status {
        me_call!(self, fmi2SetTime, t).into()
    }

    /// fmi2SetContinuousStates.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        me_call!(self, fmi2SetContinuousStates, x.as_ptr(), x.len()).into()
    }

    /// fmi2GetDerivatives for `nx` states.
    pub fn get_derivatives(&self, nx: usize) -> Answer<Vec<f64>> {
        let mut v = vec![0.0; nx];
        answer(me_call!(self, fmi2GetDerivatives, v.as_mut_ptr(), nx), || v)
    }

    /// fmi2GetEventIndicators for `ni` indicators.
    pub fn get_event_indicators(&self, ni: usize) -> Answer<Vec<f64>> {
        let mut v = vec![0.0; ni];
        answer(
            me_call!(self, fmi2GetEventIndicators, v.as_mut_ptr(), ni),
            || v,
        )
    }

    /// fmi2GetContinuousStates for `nx` states.
    pub fn get_continuous_states(&self, nx: usize) -> Answer<Vec<f64>> {
        let mut v = vec![0.0; nx];
        answer(
            me_call!(self, fmi2GetContinuousStates, v.as_mut_ptr(), nx),
            || v,
        )
    }

    /// fmi2GetNominalsOfContinuousStates for `nx` states.
    pub fn get_nominals(&self, nx: usize) -> Answer<Vec<f64>> {
        let mut v = vec![0.0; nx];
        let s = me_call!(self, fmi2GetNominalsOfContinuousStates, v.as_mut_ptr(), nx);
        answer(s, || v)
    }

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> Status {
        me_call!(self, fmi2EnterEventMode,).into()
    }

    /// fmi2NewDiscreteStates.
    pub fn new_discrete_states(&mut self) -> Answer<EventInfo> {
        let mut e = fmi2EventInfo::default();
        answer(me_call!(self, fmi2NewDiscreteStates, &mut e), || {
            EventInfo {
                new_discrete_states_needed: e.newDiscreteStatesNeeded != fmi2False,
                terminate_simulation: e.terminateSimulation != fmi2False,
                nominals_changed: e.nominalsOfContinuousStatesChanged != fmi2False,
                values_of_continuous_states_changed: e.valuesOfContinuousStatesChanged != fmi2False,
                next_event_time: (e.nextEventTimeDefined != fmi2False).then_some(e.nextEventTime),
            }
        })
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> Status {
        me_call!(self, fmi2EnterContinuousTimeMode,).into()
    }

    /// fmi2CompletedIntegratorStep: (enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&mut self, no_set_prior: bool) -> Answer<(bool, bool)> {
        let (mut enter, mut terminate) = (fmi2False, fmi2False);
        let s = me_call!(
            self,
            fmi2CompletedIntegratorStep,
            no_set_prior.into(),
            &mut enter,
            &mut terminate
        );
        answer(s, || (enter != fmi2False, terminate != fmi2False))
    }
}
