//! The FMI 2.0 functions (the 34 of Co-Simulation, the 10 of Model
//! Exchange), with the exact names and
//! signatures of fmi2Functions.h. Pure glue: each runs through
//! [`guard`] (`sma_instance::glue`: `catch_unwind`, the registry lookup of
//! its `fmi2Component`, a panic as fmi2Fatal), checks its array and out
//! pointers for NULL and delegates to one [`Instance`] method, whose state
//! check is [`Instance::run`].

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)] // the safety contract is the FMI standard's

use super::machine::{Call, FLAVOUR};
use super::status;
use super::types::*;
use libc::{c_char, size_t};
use sma_instance::glue::{c_str, guard, null, out, slice, slice_mut};
use sma_instance::instance::{Instance, Request};
use sma_instance::logger::Sink;
use sma_instance::machine::Interface;
use sma_instance::Handles;
use std::ffi::CStr;
use std::panic::catch_unwind;
use std::ptr;

static TYPES_PLATFORM: &CStr = c"default";
static VERSION: &CStr = c"2.0";

// ----------------------------------------------------------------- common

/// A constant string: nothing to check, nothing that can panic.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

/// A constant string: nothing to check, nothing that can panic.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: size_t,
    categories: *const fmi2String,
) -> fmi2Status {
    guard(c, Call::SetDebugLogging, |i| {
        let ptrs = slice(categories, nCategories, "categories[]")?;
        let names: Option<Vec<&CStr>> = ptrs.iter().map(|&p| c_str(p)).collect();
        i.set_debug_logging(
            loggingOn != fmi2False,
            &names.ok_or_else(|| null("a category"))?,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let functions = functions.as_ref();
    let request = Request {
        flavour: &FLAVOUR,
        name: c_str(instanceName),
        interface: interface_of(fmuType),
        token: c_str(fmuGUID),
        resource_location: c_str(fmuResourceLocation),
        sink: functions.and_then(|f| f.logger).map(Sink::Fmi2),
        environment: functions.map_or(ptr::null_mut(), |f| f.componentEnvironment),
        logging_on: loggingOn != fmi2False,
        handles: Handles::default(),
    };
    let instantiate = || Instance::instantiate(&request).map(Instance::register);
    match catch_unwind(instantiate) {
        Ok(Some(component)) => component,
        _ => ptr::null_mut(),
    }
}

/// The interface of an fmuType, or why it is none.
fn interface_of(fmu_type: fmi2Type) -> Result<Interface, String> {
    match fmu_type {
        fmi2ModelExchange => Ok(Interface::ModelExchange),
        fmi2CoSimulation => Ok(Interface::CoSimulation),
        _ => Err(format!(
            "fmuType {fmu_type} is not supported: fmi2ModelExchange = 0 or fmi2CoSimulation = 1"
        )),
    }
}

/// Frees the instance in any state (also Fatal: refusing would only leak);
/// NULL, a foreign or a freed component is a no-op.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let _ = catch_unwind(|| Instance::free(c));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let tol = (toleranceDefined != fmi2False).then_some(tolerance);
    let stop = (stopTimeDefined != fmi2False).then_some(stopTime);
    guard(c, Call::SetupExperiment, |i| {
        i.setup_experiment(tol, startTime, stop)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    guard(
        c,
        Call::EnterInitializationMode,
        Instance::enter_initialization_mode,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    guard(
        c,
        Call::ExitInitializationMode,
        Instance::exit_initialization_mode,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    guard(c, Call::Terminate, Instance::terminate)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    guard(c, Call::Reset, Instance::reset)
}

// --------------------------------------------------------- get and set

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Real,
) -> fmi2Status {
    guard(c, Call::GetReal, |i| {
        i.get_real(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Integer,
) -> fmi2Status {
    guard(c, Call::GetInteger, |i| {
        i.get_integer(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    guard(c, Call::GetBoolean, |i| {
        slice_mut(value, nvr, "value[]")?;
        i.no_variables_of("Boolean", slice(vr, nvr, "vr[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2String,
) -> fmi2Status {
    guard(c, Call::GetString, |i| {
        slice_mut(value, nvr, "value[]")?;
        i.no_variables_of("String", slice(vr, nvr, "vr[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Real,
) -> fmi2Status {
    guard(c, Call::SetReal, |i| {
        i.set_real(slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Integer,
) -> fmi2Status {
    guard(c, Call::SetInteger, |i| {
        i.set_integer(slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Boolean,
) -> fmi2Status {
    guard(c, Call::SetBoolean, |i| {
        slice(value, nvr, "value[]")?;
        i.no_variables_of("Boolean", slice(vr, nvr, "vr[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2String,
) -> fmi2Status {
    guard(c, Call::SetString, |i| {
        slice(value, nvr, "value[]")?;
        i.no_variables_of("String", slice(vr, nvr, "vr[]")?)
    })
}

// ---------------------------------------------------------- FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    guard(c, Call::GetFMUstate, |i| {
        let slot = out(FMUstate, "FMUstate")?;
        *slot = i.get_fmu_state(*slot)?;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    guard(c, Call::SetFMUstate, |i| i.set_fmu_state(FMUstate))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    guard(c, Call::FreeFMUstate, |i| {
        i.free_fmu_state(out(FMUstate, "FMUstate")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut size_t,
) -> fmi2Status {
    guard(c, Call::SerializedFMUstateSize, |i| {
        let size = out(size, "size")?;
        *size = i.serialized_size(FMUstate)?;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: size_t,
) -> fmi2Status {
    guard(c, Call::SerializeFMUstate, |i| {
        let buffer = slice_mut(serializedState.cast::<u8>(), size, "serializedState")?;
        i.serialize(FMUstate, buffer)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: size_t,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    guard(c, Call::DeSerializeFMUstate, |i| {
        let bytes = slice(serializedState.cast::<u8>(), size, "serializedState")?;
        let slot = out(FMUstate, "FMUstate")?;
        *slot = i.deserialize(bytes, *slot)?;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: size_t,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: size_t,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    guard(c, Call::GetDirectionalDerivative, |i| {
        let unknowns = slice(vUnknown_ref, nUnknown, "vUnknown_ref[]")?;
        let knowns = slice(vKnown_ref, nKnown, "vKnown_ref[]")?;
        let dv_known = slice(dvKnown, nKnown, "dvKnown[]")?;
        let dv_unknown = slice_mut(dvUnknown, nUnknown, "dvUnknown[]")?;
        i.directional_derivative(unknowns, knowns, dv_known, dv_unknown)
    })
}

// -------------------------------------------------------- co-simulation

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    guard(c, Call::SetRealInputDerivatives, |i| {
        let (vrs, orders) = (slice(vr, nvr, "vr[]")?, slice(order, nvr, "order[]")?);
        i.set_input_derivatives(vrs, orders, slice(value, nvr, "value[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    guard(c, Call::GetRealOutputDerivatives, |i| {
        let (vrs, orders) = (slice(vr, nvr, "vr[]")?, slice(order, nvr, "order[]")?);
        i.get_output_derivatives(vrs, orders, slice_mut(value, nvr, "value[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    guard(c, Call::DoStep, |i| {
        i.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// Allowed only in StepInProgress, which this synchronous FMU never enters:
/// always the wrong-state error.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    guard(c, Call::CancelStep, |_| Ok(()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    guard(c, Call::GetStatus, |i| {
        let value = out(value, "value")?;
        *value = status::status(i, s)?;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    guard(c, Call::GetRealStatus, |i| {
        let value = out(value, "value")?;
        *value = status::real_status(i, s)?;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    guard(c, Call::GetIntegerStatus, |i| {
        let value = out(value, "value")?;
        *value = status::integer_status(i, s)?;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    guard(c, Call::GetBooleanStatus, |i| {
        let value = out(value, "value")?;
        *value = fmi2Boolean::from(status::boolean_status(i, s)?);
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    guard(c, Call::GetStringStatus, |i| {
        out(value, "value")?;
        status::string_status(i, s)
    })
}

// ------------------------------------------------------- model exchange

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    guard(c, Call::SetTime, |i| i.set_time(time))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: size_t,
) -> fmi2Status {
    guard(c, Call::SetContinuousStates, |i| {
        i.set_continuous_states(slice(x, nx, "x[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: size_t,
) -> fmi2Status {
    guard(c, Call::GetDerivatives, |i| {
        i.get_derivatives(slice_mut(derivatives, nx, "derivatives[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: size_t,
) -> fmi2Status {
    guard(c, Call::GetEventIndicators, |i| {
        i.get_event_indicators(slice_mut(eventIndicators, ni, "eventIndicators[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: size_t,
) -> fmi2Status {
    guard(c, Call::GetContinuousStates, |i| {
        i.get_continuous_states(slice_mut(x, nx, "x[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: size_t,
) -> fmi2Status {
    guard(c, Call::GetNominalsOfContinuousStates, |i| {
        i.get_nominals(slice_mut(x_nominal, nx, "x_nominal[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    guard(c, Call::EnterEventMode, |i| i.enter_event_mode())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    guard(c, Call::NewDiscreteStates, |i| {
        let info = out(eventInfo, "fmi2eventInfo")?;
        let e = i.new_discrete_states()?;
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: e.new_discrete_states_needed.into(),
            terminateSimulation: e.terminate_simulation.into(),
            nominalsOfContinuousStatesChanged: e.nominals_changed.into(),
            valuesOfContinuousStatesChanged: e.values_of_continuous_states_changed.into(),
            nextEventTimeDefined: e.next_event_time_defined.into(),
            nextEventTime: e.next_event_time,
        };
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    guard(c, Call::EnterContinuousTimeMode, |i| {
        i.enter_continuous_time_mode()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    guard(c, Call::CompletedIntegratorStep, |i| {
        let enter = out(enterEventMode, "enterEventMode")?;
        let terminate = out(terminateSimulation, "terminateSimulation")?;
        let (e, t) = i.completed_integrator_step()?;
        *enter = e.into();
        *terminate = t.into();
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::variables::GUID;
    use std::sync::Mutex;

    static LOG: Mutex<Vec<(fmi2Status, String)>> = Mutex::new(Vec::new());

    unsafe extern "C" fn record(
        _: fmi2ComponentEnvironment,
        _: fmi2String,
        status: fmi2Status,
        _: fmi2String,
        message: fmi2String,
    ) {
        let text = CStr::from_ptr(message).to_string_lossy().into_owned();
        LOG.lock().unwrap().push((status, text));
    }

    #[test]
    fn a_panic_becomes_fatal_and_a_log_line() {
        // The test importer's cast of a fixed-argument logger (a dev-dependency).
        let functions = fmi2CallbackFunctions {
            logger: fmi2_importer::variadic_logger(record),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        };
        let guid = std::ffi::CString::new(GUID).unwrap();
        unsafe {
            let c = fmi2Instantiate(
                c"p".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &functions,
                0,
                0,
            );
            assert!(!c.is_null());
            let status = guard(c, Call::Reset, |_| panic!("boom"));
            assert_eq!(status, fmi2Fatal);
            let last = LOG.lock().unwrap().last().cloned().unwrap();
            assert_eq!(
                last,
                (fmi2Fatal, "fmi2Reset: internal error (panic): boom".into())
            );
            assert_eq!(fmi2Reset(c), fmi2Error, "nothing is allowed in Fatal");
            fmi2FreeInstance(c);
        }
    }
}
