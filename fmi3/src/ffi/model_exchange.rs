//! The Model Exchange functions (FMI 3.0, chapter 3), and those of Event
//! Mode, which Co-Simulation has too (eventModeUsed). The same states,
//! indicators (with their hysteresis) and events as the 2.0 Model Exchange.

use crate::machine::Call;
use crate::types::*;
use libc::size_t;
use sma_instance::glue::{guard, out, slice, slice_mut};
use sma_instance::machine::Interface;
use sma_instance::variables::{NUMBER_OF_EVENT_INDICATORS, STATES};

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    guard(instance, Call::EnterEventMode, |i| match i.interface() {
        Interface::ModelExchange => i.enter_event_mode(),
        Interface::CoSimulation => i.enter_event_mode_cs(),
    })
}

/// No clocks: there is nothing to evaluate.
#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    guard(instance, Call::EvaluateDiscreteStates, |_| Ok(()))
}

/// fmi3UpdateDiscreteStates: fmi2NewDiscreteStates's event iteration (one
/// pass settles it: the branch switch is the only discrete change).
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    guard(instance, Call::UpdateDiscreteStates, |i| {
        let again = out(discreteStatesNeedUpdate, "discreteStatesNeedUpdate")?;
        let terminate = out(terminateSimulation, "terminateSimulation")?;
        let nominals = out(
            nominalsOfContinuousStatesChanged,
            "nominalsOfContinuousStatesChanged",
        )?;
        let values = out(
            valuesOfContinuousStatesChanged,
            "valuesOfContinuousStatesChanged",
        )?;
        let time_defined = out(nextEventTimeDefined, "nextEventTimeDefined")?;
        let time = out(nextEventTime, "nextEventTime")?;
        let e = match i.interface() {
            Interface::ModelExchange => i.new_discrete_states()?,
            Interface::CoSimulation => i.update_discrete_states_cs()?,
        };
        *again = e.new_discrete_states_needed.into();
        *terminate = e.terminate_simulation.into();
        *nominals = e.nominals_changed.into();
        *values = e.values_of_continuous_states_changed.into();
        *time_defined = e.next_event_time_defined.into();
        *time = e.next_event_time;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    guard(instance, Call::EnterContinuousTimeMode, |i| {
        i.enter_continuous_time_mode()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    guard(instance, Call::CompletedIntegratorStep, |i| {
        let enter = out(enterEventMode, "enterEventMode")?;
        let terminate = out(terminateSimulation, "terminateSimulation")?;
        let (e, t) = i.completed_integrator_step()?;
        *enter = e.into();
        *terminate = t.into();
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    guard(instance, Call::SetTime, |i| i.set_time(time))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    guard(instance, Call::SetContinuousStates, |i| {
        i.set_continuous_states(slice(
            continuousStates,
            nContinuousStates,
            "continuousStates[]",
        )?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    guard(instance, Call::GetContinuousStateDerivatives, |i| {
        i.get_derivatives(slice_mut(derivatives, nContinuousStates, "derivatives[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: size_t,
) -> fmi3Status {
    guard(instance, Call::GetEventIndicators, |i| {
        i.get_event_indicators(slice_mut(
            eventIndicators,
            nEventIndicators,
            "eventIndicators[]",
        )?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    guard(instance, Call::GetContinuousStates, |i| {
        i.get_continuous_states(slice_mut(
            continuousStates,
            nContinuousStates,
            "continuousStates[]",
        )?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    guard(instance, Call::GetNominalsOfContinuousStates, |i| {
        i.get_nominals(slice_mut(nominals, nContinuousStates, "nominals[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut size_t,
) -> fmi3Status {
    guard(instance, Call::GetNumberOfEventIndicators, |_| {
        *out(nEventIndicators, "nEventIndicators")? = NUMBER_OF_EVENT_INDICATORS;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut size_t,
) -> fmi3Status {
    guard(instance, Call::GetNumberOfContinuousStates, |_| {
        *out(nContinuousStates, "nContinuousStates")? = STATES.len();
        Ok(())
    })
}
