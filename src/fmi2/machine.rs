//! The FMI 2.0 Co-Simulation state machine: the states of an instance and,
//! for every function that takes one, the states it may be called in
//! (FMI 2.0.4, section 4.2.4, the table of allowed calls): one bit-mask per
//! function, checked in one place ([`Instance::run`](super::instance::Instance::run)).
//!
//! Model Exchange (FMI 2.0, section 3.2.3) adds its states (EventMode,
//! ContinuousTimeMode) as further bits of [`Mode`] and its functions as
//! further [`Call`]s; a function both interfaces have keeps one mask that
//! covers the states of both, as in the Reference FMUs, so instances of
//! either kind are checked by the same table. A function of one interface
//! only ([`Call::interface`]) is refused on an instance of the other.

use sma_instance::machine::Flavour;
pub use sma_instance::machine::{Interface, Mode};
use std::borrow::Cow;

const I: u16 = Mode::Instantiated.bit();
const INIT: u16 = Mode::InitializationMode.bit();
const SC: u16 = Mode::StepComplete.bit();
const SIP: u16 = Mode::StepInProgress.bit();
const SF: u16 = Mode::StepFailed.bit();
const SCAN: u16 = Mode::StepCanceled.bit();
const T: u16 = Mode::Terminated.bit();
const E: u16 = Mode::Error.bit();
const EM: u16 = Mode::EventMode.bit();
const CTM: u16 = Mode::ContinuousTimeMode.bit();

/// Every state with an instance except the two where nothing may be done.
const ANY_BUT_BUSY: u16 = I | INIT | SC | SF | SCAN | T | E | EM | CTM;
/// Where values may be read (in StepCanceled, StepFailed and Error only for
/// debugging, says the standard).
const READABLE: u16 = INIT | SC | SF | SCAN | T | E | EM | CTM;
/// Where values may be written (Real inputs also in Continuous-Time Mode).
const WRITABLE: u16 = I | INIT | SC | EM;

// The one table of the FMI 2.0 functions (`sma_instance::function_table`):
// every exported function with its interface and, for those that take an
// instance, the states the standard allows it in (FMI 2.0.4 section 4.2.4
// for Co-Simulation, 3.2.3 for Model Exchange). The `extern "C"` glue in
// `ffi` is one function per row; the fuzzer keeps its own copy of the
// masks on purpose (it checks these).
sma_instance::function_table! {
    prefix: "fmi2";
    after_discard: after_discard;
    state_name: Mode::name;
    without an instance: GetTypesPlatform, GetVersion, Instantiate;
    SetDebugLogging: Both, ANY_BUT_BUSY | SIP;
    FreeInstance: Both, ANY_BUT_BUSY;
    SetupExperiment: Both, I;
    EnterInitializationMode: Both, I;
    ExitInitializationMode: Both, INIT;
    Terminate: Both, SC | SF | EM | CTM;
    Reset: Both, ANY_BUT_BUSY;
    GetReal: Both, READABLE;
    GetInteger: Both, READABLE;
    GetBoolean: Both, READABLE;
    GetString: Both, READABLE;
    SetReal: Both, WRITABLE | CTM;
    SetInteger: Both, WRITABLE;
    SetBoolean: Both, WRITABLE;
    SetString: Both, WRITABLE;
    GetFMUstate: Both, ANY_BUT_BUSY;
    SetFMUstate: Both, ANY_BUT_BUSY;
    FreeFMUstate: Both, ANY_BUT_BUSY;
    SerializedFMUstateSize: Both, ANY_BUT_BUSY;
    SerializeFMUstate: Both, ANY_BUT_BUSY;
    DeSerializeFMUstate: Both, ANY_BUT_BUSY;
    GetDirectionalDerivative: Both, READABLE;
    SetRealInputDerivatives: CoSimulation, WRITABLE;
    GetRealOutputDerivatives: CoSimulation, SC | SF | SCAN | T | E;
    DoStep: CoSimulation, SC;
    CancelStep: CoSimulation, SIP;
    GetStatus: CoSimulation, SC | SIP | SF | T;
    GetRealStatus: CoSimulation, SC | SIP | SF | T;
    GetIntegerStatus: CoSimulation, SC | SIP | SF | T;
    GetBooleanStatus: CoSimulation, SC | SIP | SF | T;
    GetStringStatus: CoSimulation, SC | SIP | SF | T;
    SetTime: ModelExchange, EM | CTM;
    SetContinuousStates: ModelExchange, CTM;
    GetDerivatives: ModelExchange, EM | CTM | T | E;
    GetEventIndicators: ModelExchange, INIT | EM | CTM | T | E;
    GetContinuousStates: ModelExchange, INIT | EM | CTM | T | E;
    GetNominalsOfContinuousStates: ModelExchange, I | EM | CTM | T | E;
    EnterEventMode: ModelExchange, EM | CTM;
    NewDiscreteStates: ModelExchange, EM;
    EnterContinuousTimeMode: ModelExchange, EM;
    CompletedIntegratorStep: ModelExchange, CTM;
}

/// A discarded fmi2DoStep leaves the instance in StepFailed.
fn after_discard(call: Call) -> Option<Mode> {
    (call == Call::DoStep).then_some(Mode::StepFailed)
}

/// The names of the states in a mask, for messages.
pub fn mode_names(mask: u16) -> String {
    sma_instance::machine::mode_names::<Call>(mask)
}

/// The FMI 2.0 instance: the GUID, its FMU states' magic, the messages as written.
pub static FLAVOUR: Flavour = Flavour {
    token_name: "fmuGUID",
    token: sma_instance::GUID,
    state_magic: *b"SMAFMUS\0",
    wording: as_written,
};

/// The instance's messages are written in the 2.0 words.
fn as_written(message: &str) -> Cow<'_, str> {
    Cow::Borrowed(message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_rows_match_the_standard() {
        assert!(Call::DoStep.allowed_in(Mode::StepComplete));
        assert!(!Call::DoStep.allowed_in(Mode::StepFailed));
        assert!(!Call::CancelStep.allowed_in(Mode::StepComplete));
        assert!(Call::GetReal.allowed_in(Mode::Error));
        assert!(!Call::GetReal.allowed_in(Mode::Instantiated));
        assert!(!Call::SetReal.allowed_in(Mode::Terminated));
        assert!(Call::Terminate.allowed_in(Mode::StepFailed));
        assert!(!Call::Terminate.allowed_in(Mode::Instantiated));
        assert!(!Call::Reset.allowed_in(Mode::Fatal));
        assert_eq!(Call::DoStep.name(), "fmi2DoStep");
        assert!(Call::SetContinuousStates.allowed_in(Mode::ContinuousTimeMode));
        assert!(!Call::SetContinuousStates.allowed_in(Mode::EventMode));
        assert!(Call::NewDiscreteStates.allowed_in(Mode::EventMode));
        assert!(!Call::NewDiscreteStates.allowed_in(Mode::ContinuousTimeMode));
        assert!(Call::SetReal.allowed_in(Mode::ContinuousTimeMode));
        assert!(!Call::SetInteger.allowed_in(Mode::ContinuousTimeMode));
        assert!(Call::GetNominalsOfContinuousStates.allowed_in(Mode::Instantiated));
        assert!(!Call::GetDerivatives.allowed_in(Mode::InitializationMode));
        assert_eq!(Call::DoStep.interface(), Some(Interface::CoSimulation));
        assert_eq!(Call::SetTime.interface(), Some(Interface::ModelExchange));
        assert_eq!(Call::GetReal.interface(), None);
        assert_eq!(
            mode_names(Call::Terminate.allowed()),
            "StepComplete, StepFailed, EventMode, ContinuousTimeMode"
        );
    }

    #[test]
    fn the_table_has_the_44_functions_of_both_interfaces_once() {
        let names: std::collections::BTreeSet<&str> = FUNCTIONS.iter().map(|f| f.0).collect();
        assert_eq!((FUNCTIONS.len(), names.len()), (44, 44));
        let of = |i| FUNCTIONS.iter().filter(|f| f.1 == i).count();
        assert_eq!(of(None) + of(Some(Interface::CoSimulation)), 34);
        assert_eq!(of(Some(Interface::ModelExchange)), 10);
        assert_eq!(Call::ALL.len(), 41, "all but the three without an instance");
    }
}
