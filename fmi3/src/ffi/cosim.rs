//! The Co-Simulation functions: stepping (with early return and events, if
//! the importer handles them), output derivatives, back to Step Mode.

use crate::machine::Call;
use crate::types::*;
use crate::values::scalars;
use libc::size_t;
use sma_instance::glue::{guard, out, slice, slice_mut};
use sma_instance::instance::Instance;
use sma_instance::Handles;

/// From Event Mode (eventModeUsed) back to stepping.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    guard(instance, Call::EnterStepMode, |i| i.enter_step_mode())
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    guard(instance, Call::GetOutputDerivatives, |i| {
        scalars(nValueReferences, nValues)?;
        let vrs = slice(valueReferences, nValueReferences, "valueReferences[]")?;
        let orders = slice(orders, nValueReferences, "orders[]")?;
        i.get_output_derivatives(vrs, orders, slice_mut(values, nValues, "values[]")?)
    })
}

/// fmi3DoStep: the 2.0 step (exactly to t + h; a validity limit as the
/// `limit_action` parameter says). With `earlyReturnAllowed`, a step that
/// would cross a state limit returns at the crossing (earlyReturn = true;
/// with `limit_action` = discard just before it, terminateSimulation =
/// true); with `eventModeUsed` too, at a branch switch, and
/// eventHandlingNeeded says there is an event at the step's end (without
/// early return: that one happened in the step). `lastSuccessfulTime`
/// is the instance time: where the step ended, or t after a discarded step
/// (which leaves the FMU as before the call).
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    guard(instance, Call::DoStep, |i| {
        let event = out(eventHandlingNeeded, "eventHandlingNeeded")?;
        let terminate = out(terminateSimulation, "terminateSimulation")?;
        let early = out(earlyReturn, "earlyReturn")?;
        let last = out(lastSuccessfulTime, "lastSuccessfulTime")?;
        let (t, h) = (currentCommunicationPoint, communicationStepSize);
        let step = if i.handles() == Handles::default() {
            i.do_step(t, h).map(|()| (false, false, false))
        } else {
            i.do_step_handling(t, h)
        };
        let (returned_early, stop, events) = *step.as_ref().unwrap_or(&(false, false, false));
        *event = events.into();
        *early = returned_early.into();
        *terminate = (stop || Instance::terminated(i)).into();
        *last = i.time();
        step.map(|_| ())
    })
}
