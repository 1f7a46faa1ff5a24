//! The model of the standard the fuzzer draws from: the functions of an
//! interface, the calls an ordinary importer makes next in each state
//! (so that sequences get deep), and the state an OK call leads to. Which
//! calls a state allows is the crate's own table (`machine::Call`), which
//! src/fmi2/machine.rs tests against the standard.

use sma_actuator::fmi2::machine::Call;
use sma_actuator::fmi2::Mode;

/// The 34 functions, in the order of fmi2Functions.h.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Func {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

/// The Co-Simulation functions, in the order the generator draws from:
/// the recorded sequence numbers depend on it (append, never reorder).
const CS_FUNCS: [Func; 34] = {
    use Func::*;
    [
        GetTypesPlatform,
        GetVersion,
        SetDebugLogging,
        Instantiate,
        FreeInstance,
        SetupExperiment,
        EnterInitializationMode,
        ExitInitializationMode,
        Terminate,
        Reset,
        GetReal,
        GetInteger,
        GetBoolean,
        GetString,
        SetReal,
        SetInteger,
        SetBoolean,
        SetString,
        GetFMUstate,
        SetFMUstate,
        FreeFMUstate,
        SerializedFMUstateSize,
        SerializeFMUstate,
        DeSerializeFMUstate,
        GetDirectionalDerivative,
        SetRealInputDerivatives,
        GetRealOutputDerivatives,
        DoStep,
        CancelStep,
        GetStatus,
        GetRealStatus,
        GetIntegerStatus,
        GetBooleanStatus,
        GetStringStatus,
    ]
};

impl Func {
    pub(crate) fn name(self) -> String {
        format!("fmi2{self:?}")
    }

    /// The state-machine row of a function that takes an instance.
    pub(crate) fn call(self) -> Option<Call> {
        use Func::*;
        Some(match self {
            GetTypesPlatform | GetVersion | Instantiate | FreeInstance => return None,
            SetDebugLogging => Call::SetDebugLogging,
            SetupExperiment => Call::SetupExperiment,
            EnterInitializationMode => Call::EnterInitializationMode,
            ExitInitializationMode => Call::ExitInitializationMode,
            Terminate => Call::Terminate,
            Reset => Call::Reset,
            GetReal => Call::GetReal,
            GetInteger => Call::GetInteger,
            GetBoolean => Call::GetBoolean,
            GetString => Call::GetString,
            SetReal => Call::SetReal,
            SetInteger => Call::SetInteger,
            SetBoolean => Call::SetBoolean,
            SetString => Call::SetString,
            GetFMUstate => Call::GetFMUstate,
            SetFMUstate => Call::SetFMUstate,
            FreeFMUstate => Call::FreeFMUstate,
            SerializedFMUstateSize => Call::SerializedFMUstateSize,
            SerializeFMUstate => Call::SerializeFMUstate,
            DeSerializeFMUstate => Call::DeSerializeFMUstate,
            GetDirectionalDerivative => Call::GetDirectionalDerivative,
            SetRealInputDerivatives => Call::SetRealInputDerivatives,
            GetRealOutputDerivatives => Call::GetRealOutputDerivatives,
            DoStep => Call::DoStep,
            CancelStep => Call::CancelStep,
            GetStatus => Call::GetStatus,
            GetRealStatus => Call::GetRealStatus,
            GetIntegerStatus => Call::GetIntegerStatus,
            GetBooleanStatus => Call::GetBooleanStatus,
            GetStringStatus => Call::GetStringStatus,
        })
    }
}

/// One interface type as the fuzzer models it. Another interface (Model
/// Exchange) is another value of this type: its functions (the common
/// ones and its own, as new [`Func`] variants), its rows of natural next
/// calls and the states its calls lead to; the harness and the generator
/// read only this table.
pub(crate) struct Interface {
    /// The functions a sequence draws from (order matters, see [`CS_FUNCS`]).
    pub(crate) funcs: &'static [Func],
    /// By state, the calls an ordinary importer makes next (a repeat weighs
    /// more); an unknown state counts as Instantiated.
    natural: &'static [(Mode, &'static [Func])],
    /// The natural calls in a state without a row (Error, ...).
    otherwise: &'static [Func],
    /// The state an OK or Warning call leads to, where it changes it.
    leads_to: &'static [(Func, Mode)],
}

impl Interface {
    /// The calls an ordinary importer makes next in `mode`.
    pub(crate) fn natural_in(&self, mode: Option<Mode>) -> &'static [Func] {
        let mode = mode.unwrap_or(Mode::Instantiated);
        self.natural
            .iter()
            .find(|(m, _)| *m == mode)
            .map_or(self.otherwise, |(_, calls)| calls)
    }

    /// The state an OK or Warning `func` leads to, if it changes it.
    pub(crate) fn leads_to(&self, func: Func) -> Option<Mode> {
        self.leads_to
            .iter()
            .find(|(f, _)| *f == func)
            .map(|(_, m)| *m)
    }
}

/// FMI 2.0 Co-Simulation, the interface the FMU exports today.
pub(crate) const CO_SIMULATION: Interface = {
    use Func::*;
    Interface {
        funcs: &CS_FUNCS,
        natural: &[
            (
                Mode::Instantiated,
                &[
                    SetupExperiment,
                    EnterInitializationMode,
                    EnterInitializationMode,
                    SetReal,
                ],
            ),
            (
                Mode::InitializationMode,
                &[
                    ExitInitializationMode,
                    ExitInitializationMode,
                    SetReal,
                    SetInteger,
                    GetReal,
                ],
            ),
            (
                Mode::StepComplete,
                &[
                    DoStep,
                    DoStep,
                    DoStep,
                    DoStep,
                    SetReal,
                    GetReal,
                    GetReal,
                    GetFMUstate,
                    SetFMUstate,
                    SerializeFMUstate,
                    DeSerializeFMUstate,
                    SetRealInputDerivatives,
                    GetRealOutputDerivatives,
                    GetDirectionalDerivative,
                    GetRealStatus,
                    Terminate,
                ],
            ),
            (
                Mode::StepFailed,
                &[GetReal, GetRealStatus, SetFMUstate, Terminate, Reset],
            ),
            (
                Mode::Terminated,
                &[Reset, GetReal, FreeInstance, Instantiate],
            ),
        ],
        otherwise: &[Reset, Reset, Reset, SetFMUstate, GetReal, FreeInstance],
        leads_to: &[
            (EnterInitializationMode, Mode::InitializationMode),
            (ExitInitializationMode, Mode::StepComplete),
            (Terminate, Mode::Terminated),
            (Reset, Mode::Instantiated),
        ],
    }
};
