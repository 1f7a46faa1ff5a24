//! The Co-Simulation functions: stepping and output derivatives. Without
//! Event Mode (hasEventMode = "false") fmi3EnterStepMode is never allowed.

use crate::machine::Call;
use crate::types::*;
use crate::values::scalars;
use libc::size_t;
use sma_instance::glue::{guard, out, slice, slice_mut};
use sma_instance::instance::Instance;

/// Allowed only in Event Mode, which a Co-Simulation instance of this FMU
/// never enters: always the wrong-state error.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    guard(instance, Call::EnterStepMode, |_| Ok(()))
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
/// true). No event handling (hasEventMode = "false"). `lastSuccessfulTime`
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
        let step = if i.early_return_allowed() {
            i.do_step_early(t, h)
        } else {
            i.do_step(t, h).map(|()| (false, false))
        };
        let (returned_early, stop) = *step.as_ref().unwrap_or(&(false, false));
        *event = fmi3False;
        *early = returned_early.into();
        *terminate = (stop || Instance::terminated(i)).into();
        *last = i.time();
        step.map(|_| ())
    })
}
