//! What this FMU has not: clocks, structural parameters, per-element
//! dependencies (providesPerElementDependencies = "false": the dependencies
//! are those of <ModelStructure>) and Scheduled Execution. Each function
//! is checked as any other (handle, state, pointers) and then refuses with
//! a message naming what is missing; clock functions accept an empty list.

use crate::machine::{Call, FLAVOUR};
use crate::types::*;
use libc::size_t;
use sma_instance::glue::{c_str, guard, slice};
use sma_instance::logger::{Category, Logger, Sink};
use sma_instance::outcome::{Failure, Outcome};
use sma_instance::types::ERROR;
use std::ptr;

fn no_clocks(i: &sma_instance::instance::Instance, vrs: &[fmi3ValueReference]) -> Outcome {
    i.no_variables_of("Clock", vrs)
}

fn refuse(why: &str) -> Outcome {
    Err(Failure::error(why))
}

const NO_STRUCTURAL_PARAMETERS: &str =
    "this FMU has no structural parameters: there is nothing to configure";
const NO_PER_ELEMENT_DEPENDENCIES: &str = "this FMU declares providesPerElementDependencies = \
     \"false\" (all its variables are scalars): the dependencies are those of <ModelStructure>";

/// The clock functions: the value references are checked (none is a clock);
/// the arrays are not read.
macro_rules! clock_functions {
    ($($name:ident, $call:ident, ($($arg:ident: $t:ty),*);)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: size_t,
            $($arg: $t),*
        ) -> fmi3Status {
            guard(instance, Call::$call, |i| {
                no_clocks(i, slice(valueReferences, nValueReferences, "valueReferences[]")?)
            })
        }
    )*};
}

clock_functions! {
    fmi3GetClock, GetClock, (_values: *mut fmi3Clock);
    fmi3SetClock, SetClock, (_values: *const fmi3Clock);
    fmi3GetIntervalDecimal, GetIntervalDecimal,
        (_intervals: *mut fmi3Float64, _qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetIntervalFraction, GetIntervalFraction,
        (_counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64,
         _qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetShiftDecimal, GetShiftDecimal, (_shifts: *mut fmi3Float64);
    fmi3GetShiftFraction, GetShiftFraction,
        (_counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64);
    fmi3SetIntervalDecimal, SetIntervalDecimal, (_intervals: *const fmi3Float64);
    fmi3SetIntervalFraction, SetIntervalFraction,
        (_counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64);
    fmi3SetShiftDecimal, SetShiftDecimal, (_shifts: *const fmi3Float64);
    fmi3SetShiftFraction, SetShiftFraction,
        (_counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64);
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    guard(instance, Call::EnterConfigurationMode, |_| {
        refuse(NO_STRUCTURAL_PARAMETERS)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    guard(instance, Call::ExitConfigurationMode, |_| {
        refuse("the FMU is never in Configuration Mode: it has no structural parameters")
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    _valueReference: fmi3ValueReference,
    _nDependencies: *mut size_t,
) -> fmi3Status {
    guard(instance, Call::GetNumberOfVariableDependencies, |_| {
        refuse(NO_PER_ELEMENT_DEPENDENCIES)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    _dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut size_t,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut size_t,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: size_t,
) -> fmi3Status {
    guard(instance, Call::GetVariableDependencies, |_| {
        refuse(NO_PER_ELEMENT_DEPENDENCIES)
    })
}

/// No instance of this FMU is ever a Scheduled Execution one.
#[no_mangle]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clockReference: fmi3ValueReference,
    _activationTime: fmi3Float64,
) -> fmi3Status {
    guard(instance, Call::ActivateModelPartition, |_| {
        refuse("this FMU has no Scheduled Execution interface")
    })
}

/// Exported because older importers look every function up; this FMU has
/// no <ScheduledExecution> element, so it refuses (logged where there is a
/// logger) and returns NULL.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let log = || {
        let Some(callback) = logMessage else { return };
        let name = c_str(instanceName).map(|n| n.to_string_lossy().into_owned());
        let logger = Logger::new(
            Sink::Fmi3(callback),
            instanceEnvironment,
            &name.unwrap_or_default(),
            true,
            FLAVOUR.wording,
        );
        let message = "fmi3InstantiateScheduledExecution: this FMU has no Scheduled Execution \
                       interface (Model Exchange and Co-Simulation only)";
        logger.log(ERROR, Category::StatusError, message);
    };
    let _ = std::panic::catch_unwind(log);
    ptr::null_mut()
}
