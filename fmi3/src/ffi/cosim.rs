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
/// `limit_action` parameter says). No early return and no event handling
/// (mightReturnEarlyFromDoStep and hasEventMode are "false"):
/// `lastSuccessfulTime` is the instance time, t + h after a completed step,
/// t after a discarded one (which leaves the FMU as before the call).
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
        let step = i.do_step(currentCommunicationPoint, communicationStepSize);
        (*event, *early) = (fmi3False, fmi3False);
        *terminate = fmi3Boolean::from(Instance::terminated(i));
        *last = i.time();
        step
    })
}
