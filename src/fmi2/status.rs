//! The FMI 2.0 Co-Simulation status queries (fmi2GetStatus and the typed
//! ones): what the instance can answer of them, and the Discard ("status
//! not available", as the standard prescribes) for the rest.

use super::types::*;
use sma_instance::instance::Instance;
use sma_instance::outcome::{Failure, Outcome};

/// fmi2GetStatus: no kind applies to a synchronous FMU, so fmi2Discard.
pub fn status(_: &Instance, kind: fmi2StatusKind) -> Outcome<fmi2Status> {
    Err(unavailable(kind, "fmi2Status")?)
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime, the instance time (after a
/// discarded step: the start of that step).
pub fn real_status(i: &Instance, kind: fmi2StatusKind) -> Outcome<f64> {
    match kind {
        fmi2LastSuccessfulTime => Ok(i.time()),
        _ => Err(unavailable(kind, "fmi2Real")?),
    }
}

/// fmi2GetIntegerStatus: no Integer status is defined.
pub fn integer_status(_: &Instance, kind: fmi2StatusKind) -> Outcome<fmi2Integer> {
    Err(unavailable(kind, "fmi2Integer")?)
}

/// fmi2GetBooleanStatus: fmi2Terminated is true once a step was discarded
/// at a validity limit (`limit_action` = discard: no smaller step cures
/// it); after any other Discard false (a smaller step may succeed).
pub fn boolean_status(i: &Instance, kind: fmi2StatusKind) -> Outcome<bool> {
    match kind {
        fmi2Terminated => Ok(i.terminated()),
        _ => Err(unavailable(kind, "fmi2Boolean")?),
    }
}

/// fmi2GetStringStatus: fmi2PendingStatus only exists while a step is pending.
pub fn string_status(_: &Instance, kind: fmi2StatusKind) -> Outcome {
    Err(unavailable(kind, "fmi2String")?)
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
