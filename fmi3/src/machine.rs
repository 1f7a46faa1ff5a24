//! The FMI 3.0 state machine (FMI 3.0.2, section 2.3 and the state machines
//! of Model Exchange, 3.2, and Co-Simulation, 4.2): for every function that
//! takes an instance, the states it may be called in, over the instance's
//! states ([`Mode`]). Named as the 3.0 standard names them:
//! - Step Mode is the instance's `StepComplete`;
//! - after an fmi3Error the instance is in Terminated, says the standard
//!   ("If any function ... returns fmi3Error, the FMU enters state
//!   Terminated"): the instance's `Error` state, allowed what Terminated
//!   is, and named "Terminated" in messages;
//! - a discarded fmi3DoStep leaves the FMU in Step Mode, "in the same state
//!   as before the call" (no StepFailed, which stays unused, as do
//!   StepInProgress and StepCanceled).
//!
//! This FMU has no structural parameters, clocks or Scheduled Execution:
//! the functions of those are exported, checked as any other, and refuse
//! with a message. Co-Simulation has Event Mode when the importer uses it
//! (eventModeUsed): fmi3EnterEventMode from Step Mode, fmi3EnterStepMode back.

use sma_instance::machine::{Flavour, Interface, Mode};
use std::borrow::Cow;

const I: u16 = Mode::Instantiated.bit();
const INIT: u16 = Mode::InitializationMode.bit();
const SM: u16 = Mode::StepComplete.bit();
const T: u16 = Mode::Terminated.bit();
const E: u16 = Mode::Error.bit();
const EM: u16 = Mode::EventMode.bit();
const CTM: u16 = Mode::ContinuousTimeMode.bit();

/// Every state but Fatal (FMU State Settable, the standard's super state).
const SETTABLE: u16 = I | INIT | SM | T | E | EM | CTM;
/// Where values may be read (Instantiated: the start values).
const READABLE: u16 = SETTABLE;
/// Where values may be written (Float64 inputs also in Continuous-Time Mode).
const WRITABLE: u16 = I | INIT | SM | EM;
/// The Initialized super state.
const INITIALIZED: u16 = SM | EM | CTM;
/// Where the model equations may be evaluated (ME).
const EVALUABLE: u16 = INIT | EM | CTM | T | E;

// The one table of the FMI 3.0 functions (`sma_instance::function_table`):
// every exported function, its interface and, for those that take an
// instance, its allowed states.
sma_instance::function_table! {
    prefix: "fmi3";
    after_discard: after_discard;
    state_name: state_name;
    without an instance: GetVersion, InstantiateModelExchange, InstantiateCoSimulation,
        InstantiateScheduledExecution, FreeInstance;
    SetDebugLogging: Both, SETTABLE;
    EnterInitializationMode: Both, I;
    ExitInitializationMode: Both, INIT;
    EnterEventMode: Both, CTM | SM;
    Terminate: Both, INITIALIZED;
    Reset: Both, SETTABLE;
    GetFloat32: Both, READABLE;
    GetFloat64: Both, READABLE;
    GetInt8: Both, READABLE;
    GetUInt8: Both, READABLE;
    GetInt16: Both, READABLE;
    GetUInt16: Both, READABLE;
    GetInt32: Both, READABLE;
    GetUInt32: Both, READABLE;
    GetInt64: Both, READABLE;
    GetUInt64: Both, READABLE;
    GetBoolean: Both, READABLE;
    GetString: Both, READABLE;
    GetBinary: Both, READABLE;
    GetClock: Both, READABLE;
    SetFloat32: Both, WRITABLE | CTM;
    SetFloat64: Both, WRITABLE | CTM;
    SetInt8: Both, WRITABLE;
    SetUInt8: Both, WRITABLE;
    SetInt16: Both, WRITABLE;
    SetUInt16: Both, WRITABLE;
    SetInt32: Both, WRITABLE;
    SetUInt32: Both, WRITABLE;
    SetInt64: Both, WRITABLE;
    SetUInt64: Both, WRITABLE;
    SetBoolean: Both, WRITABLE;
    SetString: Both, WRITABLE;
    SetBinary: Both, WRITABLE;
    SetClock: Both, EM;
    GetNumberOfVariableDependencies: Both, READABLE;
    GetVariableDependencies: Both, READABLE;
    GetFMUState: Both, SETTABLE;
    SetFMUState: Both, SETTABLE;
    FreeFMUState: Both, SETTABLE;
    SerializedFMUStateSize: Both, SETTABLE;
    SerializeFMUState: Both, SETTABLE;
    DeserializeFMUState: Both, SETTABLE;
    GetDirectionalDerivative: Both, INIT | SM | EM | CTM | T | E;
    GetAdjointDerivative: Both, INIT | SM | EM | CTM | T | E;
    EnterConfigurationMode: Both, I | SM | EM;
    ExitConfigurationMode: Both, SETTABLE;
    GetIntervalDecimal: Both, INIT | EM;
    GetIntervalFraction: Both, INIT | EM;
    GetShiftDecimal: Both, INIT | EM;
    GetShiftFraction: Both, INIT | EM;
    SetIntervalDecimal: Both, INIT | EM;
    SetIntervalFraction: Both, INIT | EM;
    SetShiftDecimal: Both, INIT | EM;
    SetShiftFraction: Both, INIT | EM;
    EvaluateDiscreteStates: Both, EM;
    UpdateDiscreteStates: Both, EM;
    EnterContinuousTimeMode: ModelExchange, EM;
    CompletedIntegratorStep: ModelExchange, CTM;
    SetTime: ModelExchange, EM | CTM;
    SetContinuousStates: ModelExchange, CTM;
    GetContinuousStateDerivatives: ModelExchange, EVALUABLE;
    GetEventIndicators: ModelExchange, EVALUABLE;
    GetContinuousStates: ModelExchange, EVALUABLE;
    GetNominalsOfContinuousStates: ModelExchange, I | EVALUABLE;
    GetNumberOfEventIndicators: ModelExchange, SETTABLE;
    GetNumberOfContinuousStates: ModelExchange, SETTABLE;
    EnterStepMode: CoSimulation, EM;
    GetOutputDerivatives: CoSimulation, SM | T | E;
    DoStep: CoSimulation, SM;
    ActivateModelPartition: Both, SETTABLE;
}

/// A discarded step leaves the FMU where it was (Step Mode).
fn after_discard(_: Call) -> Option<Mode> {
    None
}

/// The 3.0 standard's names of the states.
fn state_name(mode: Mode) -> &'static str {
    match mode {
        Mode::StepComplete => "StepMode",
        Mode::Error => "Terminated (after an error)",
        other => other.name(),
    }
}

/// The FMI 3.0 instance: the instantiationToken, its FMU states' magic,
/// the messages in 3.0 words.
pub static FLAVOUR: Flavour = Flavour {
    token_name: "instantiationToken",
    token: sma_instance::INSTANTIATION_TOKEN,
    state_magic: *b"SMAFMU3\0",
    wording,
};

include!(concat!(env!("OUT_DIR"), "/words.rs"));

/// A message of the instance in the 3.0 words (the instance's texts name
/// the 2.0 functions and types).
fn wording(message: &str) -> Cow<'_, str> {
    if !WORDS.iter().any(|(two, _)| message.contains(two)) {
        return Cow::Borrowed(message);
    }
    let mut text = message.to_owned();
    for (two, three) in WORDS {
        text = text.replace(two, three);
    }
    Cow::Owned(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_rows_match_the_standard() {
        assert!(Call::DoStep.allowed_in(Mode::StepComplete));
        assert!(!Call::DoStep.allowed_in(Mode::EventMode));
        assert!(Call::GetFloat64.allowed_in(Mode::Instantiated));
        assert!(
            Call::GetFloat64.allowed_in(Mode::Error),
            "Terminated after an error"
        );
        assert!(!Call::SetFloat64.allowed_in(Mode::Terminated));
        assert!(Call::SetFloat64.allowed_in(Mode::ContinuousTimeMode));
        assert!(!Call::SetInt32.allowed_in(Mode::ContinuousTimeMode));
        assert!(Call::Terminate.allowed_in(Mode::EventMode));
        assert!(!Call::Terminate.allowed_in(Mode::Instantiated));
        assert!(!Call::Reset.allowed_in(Mode::Fatal));
        assert!(Call::UpdateDiscreteStates.allowed_in(Mode::EventMode));
        assert!(!Call::UpdateDiscreteStates.allowed_in(Mode::ContinuousTimeMode));
        assert_eq!(Call::DoStep.interface(), Some(Interface::CoSimulation));
        assert_eq!(Call::SetTime.interface(), Some(Interface::ModelExchange));
        assert_eq!(Call::GetFloat64.interface(), None);
        assert_eq!(Call::DoStep.name(), "fmi3DoStep");
        assert_eq!(
            sma_instance::machine::mode_names::<Call>(Call::Terminate.allowed()),
            "StepMode, EventMode, ContinuousTimeMode"
        );
    }

    #[test]
    fn the_table_has_the_75_functions_of_the_header_once() {
        let names: std::collections::BTreeSet<&str> = FUNCTIONS.iter().map(|f| f.0).collect();
        assert_eq!((FUNCTIONS.len(), names.len()), (75, 75));
    }

    #[test]
    fn messages_are_in_the_3_0_words() {
        assert_eq!(
            wording("fmi2GetReal: `x` (vr 3) is a Real, not a Boolean"),
            "fmi3GetFloat64: `x` (vr 3) is a Float64, not a Boolean"
        );
        assert_eq!(
            wording("fmi2GetRealOutputDerivatives: order 2"),
            "fmi3GetOutputDerivatives: order 2"
        );
        assert!(matches!(wording("plain"), Cow::Borrowed(_)));
    }
}
