//! The common functions: version, logging, instantiation, initialization,
//! termination, FMU states, directional and adjoint derivatives.

use super::flag;
use crate::machine::{Call, FLAVOUR};
use crate::types::*;
use crate::values::adjoint;
use libc::{c_char, size_t};
use sma_instance::glue::{c_str, guard, null, out, slice, slice_mut};
use sma_instance::instance::{Instance, Request};
use sma_instance::logger::Sink;
use sma_instance::machine::Interface;
use sma_instance::outcome::{Failure, Outcome};
use sma_instance::Handles;
use std::ffi::CStr;
use std::panic::catch_unwind;
use std::ptr;

static VERSION: &CStr = c"3.0";

/// A constant string: nothing to check, nothing that can panic.
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: size_t,
    categories: *const fmi3String,
) -> fmi3Status {
    guard(instance, Call::SetDebugLogging, |i| {
        let ptrs = slice(categories, nCategories, "categories[]")?;
        let names: Option<Vec<&CStr>> = ptrs.iter().map(|&p| c_str(p)).collect();
        i.set_debug_logging(flag(loggingOn), &names.ok_or_else(|| null("a category"))?)
    })
}

/// The arguments both instantiation functions share.
struct Common {
    name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    handles: Handles,
}

/// Instantiates for `interface` (or logs why not); NULL if it fails.
unsafe fn instantiate(c: &Common, interface: Result<Interface, String>) -> fmi3Instance {
    let request = Request {
        flavour: &FLAVOUR,
        name: c_str(c.name),
        interface,
        token: c_str(c.token),
        resource_location: c_str(c.resource_path),
        sink: Some(c.log_message.map_or(Sink::Silent, Sink::Fmi3)),
        environment: c.environment,
        logging_on: flag(c.logging_on),
        handles: c.handles,
    };
    let instantiate = || Instance::instantiate(&request).map(Instance::register);
    match catch_unwind(instantiate) {
        Ok(Some(instance)) => instance,
        _ => ptr::null_mut(),
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let common = Common {
        name: instanceName,
        token: instantiationToken,
        resource_path: resourcePath,
        logging_on: loggingOn,
        environment: instanceEnvironment,
        log_message: logMessage,
        handles: Handles::default(),
    };
    instantiate(&common, Ok(Interface::ModelExchange))
}

/// With `earlyReturnAllowed`, fmi3DoStep returns early at a state limit
/// (mightReturnEarlyFromDoStep = "true"); with `eventModeUsed` too, at a
/// branch switch, and both are events (hasEventMode = "true"). Intermediate
/// variables are refused (no variable has intermediateUpdate = "true").
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: size_t,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let common = Common {
        name: instanceName,
        token: instantiationToken,
        resource_path: resourcePath,
        logging_on: loggingOn,
        environment: instanceEnvironment,
        log_message: logMessage,
        handles: Handles {
            early_return: flag(earlyReturnAllowed),
            events: flag(eventModeUsed),
        },
    };
    let interface = if nRequiredIntermediateVariables > 0 {
        Err(format!(
            "{nRequiredIntermediateVariables} requiredIntermediateVariables, but no variable of \
             this FMU has intermediateUpdate = \"true\""
        ))
    } else {
        Ok(Interface::CoSimulation)
    };
    instantiate(&common, interface)
}

/// Frees the instance in any state (also Fatal: refusing would only leak);
/// NULL, a foreign or a freed instance is a no-op.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    let _ = catch_unwind(|| Instance::free(instance));
}

/// fmi3EnterInitializationMode: the experiment (fmi2SetupExperiment's
/// arguments) and the mode change in one call.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    let tol = flag(toleranceDefined).then_some(tolerance);
    let stop = flag(stopTimeDefined).then_some(stopTime);
    guard(instance, Call::EnterInitializationMode, |i| {
        i.setup_experiment(tol, startTime, stop)?;
        i.enter_initialization_mode()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    guard(
        instance,
        Call::ExitInitializationMode,
        Instance::exit_initialization_mode,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    guard(instance, Call::Terminate, Instance::terminate)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    guard(instance, Call::Reset, Instance::reset)
}

// ---------------------------------------------------------- FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    guard(instance, Call::GetFMUState, |i| {
        let slot = out(FMUState, "FMUState")?;
        *slot = i.get_fmu_state(*slot)?;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    guard(instance, Call::SetFMUState, |i| i.set_fmu_state(FMUState))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    guard(instance, Call::FreeFMUState, |i| {
        i.free_fmu_state(out(FMUState, "FMUState")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut size_t,
) -> fmi3Status {
    guard(instance, Call::SerializedFMUStateSize, |i| {
        let size = out(size, "size")?;
        *size = i.serialized_size(FMUState)?;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: size_t,
) -> fmi3Status {
    guard(instance, Call::SerializeFMUState, |i| {
        let buffer = slice_mut(serializedState, size, "serializedState")?;
        i.serialize(FMUState, buffer)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: size_t,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    guard(instance, Call::DeserializeFMUState, |i| {
        let bytes = slice(serializedState, size, "serializedState")?;
        let slot = out(FMUState, "FMUState")?;
        *slot = i.deserialize(bytes, *slot)?;
        Ok(())
    })
}

// ---------------------------------------------------------- derivatives

/// (unknowns, knowns, seed, sensitivity) of a derivative call.
type JacobianArguments<'a> = (&'a [u32], &'a [u32], &'a [f64], &'a mut [f64]);

/// The arguments of fmi3GetDirectionalDerivative and
/// fmi3GetAdjointDerivative as slices: (unknowns, knowns, seed,
/// sensitivity). The seed and the sensitivity have one element per scalar
/// they run over, `seed_over` and `sensitivity_over` of them.
unsafe fn jacobian_arguments<'a>(
    (unknowns, n_unknowns): (*const fmi3ValueReference, size_t),
    (knowns, n_knowns): (*const fmi3ValueReference, size_t),
    (seed, n_seed, seed_over): (*const fmi3Float64, size_t, size_t),
    (sensitivity, n_sensitivity, sensitivity_over): (*mut fmi3Float64, size_t, size_t),
) -> Outcome<JacobianArguments<'a>> {
    if n_seed != seed_over || n_sensitivity != sensitivity_over {
        return Err(Failure::error(format!(
            "nSeed = {n_seed} (needed: {seed_over}) and nSensitivity = {n_sensitivity} (needed: \
             {sensitivity_over}): every variable of this FMU is a scalar, one element each"
        )));
    }
    Ok((
        slice(unknowns, n_unknowns, "unknowns[]")?,
        slice(knowns, n_knowns, "knowns[]")?,
        slice(seed, n_seed, "seed[]")?,
        slice_mut(sensitivity, n_sensitivity, "sensitivity[]")?,
    ))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: size_t,
    knowns: *const fmi3ValueReference,
    nKnowns: size_t,
    seed: *const fmi3Float64,
    nSeed: size_t,
    sensitivity: *mut fmi3Float64,
    nSensitivity: size_t,
) -> fmi3Status {
    guard(instance, Call::GetDirectionalDerivative, |i| {
        let (u, k, seed, out) = jacobian_arguments(
            (unknowns, nUnknowns),
            (knowns, nKnowns),
            (seed, nSeed, nKnowns),
            (sensitivity, nSensitivity, nUnknowns),
        )?;
        i.directional_derivative(u, k, seed, out)
    })
}

/// The seed is over the unknowns, the sensitivity over the knowns.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: size_t,
    knowns: *const fmi3ValueReference,
    nKnowns: size_t,
    seed: *const fmi3Float64,
    nSeed: size_t,
    sensitivity: *mut fmi3Float64,
    nSensitivity: size_t,
) -> fmi3Status {
    guard(instance, Call::GetAdjointDerivative, |i| {
        let (u, k, seed, out) = jacobian_arguments(
            (unknowns, nUnknowns),
            (knowns, nKnowns),
            (seed, nSeed, nUnknowns),
            (sensitivity, nSensitivity, nKnowns),
        )?;
        adjoint(i, u, k, seed, out)
    })
}
