//! The states of an instance, the interfaces, and what a version's table
//! of functions gives the instance ([`Function`]): each FMI version has its
//! own table (the 2.0 one in `sma_actuator::fmi2::machine`, the 3.0 one in
//! `sma_actuator_fmi3::machine`), one bit-mask of allowed states per
//! function, checked in one place ([`Instance::run`](crate::instance::Instance::run)).

use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// The state of an instance: FMI 2.0's states (Co-Simulation, section
/// 4.2.4, and Model Exchange, 3.2.3). FMI 3.0's are the same where they
/// exist: its Step Mode is `StepComplete` (the 3.0 table names it so in
/// messages). `StepInProgress` and `StepCanceled` exist in the 2.0 standard
/// but are never entered: this FMU runs synchronously, so fmi2DoStep never
/// returns fmi2Pending.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepInProgress = 1 << 3,
    StepFailed = 1 << 4,
    StepCanceled = 1 << 5,
    Terminated = 1 << 6,
    Error = 1 << 7,
    Fatal = 1 << 8,
    /// Model Exchange: discrete equations active (FMI 2.0, section 3.2.3).
    EventMode = 1 << 9,
    /// Model Exchange: the importer integrates, relations are frozen.
    ContinuousTimeMode = 1 << 10,
}

impl Mode {
    /// Every state, in bit order.
    pub const ALL: [Mode; 11] = [
        Mode::Instantiated,
        Mode::InitializationMode,
        Mode::StepComplete,
        Mode::StepInProgress,
        Mode::StepFailed,
        Mode::StepCanceled,
        Mode::Terminated,
        Mode::Error,
        Mode::Fatal,
        Mode::EventMode,
        Mode::ContinuousTimeMode,
    ];

    /// The state's name in the FMI 2.0 standard (the variant's).
    pub const fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::InitializationMode => "InitializationMode",
            Mode::StepComplete => "StepComplete",
            Mode::StepInProgress => "StepInProgress",
            Mode::StepFailed => "StepFailed",
            Mode::StepCanceled => "StepCanceled",
            Mode::Terminated => "Terminated",
            Mode::Error => "Error",
            Mode::Fatal => "Fatal",
            Mode::EventMode => "EventMode",
            Mode::ContinuousTimeMode => "ContinuousTimeMode",
        }
    }

    /// This state's bit in a [`Function::allowed`] mask.
    pub const fn bit(self) -> u16 {
        self as u16
    }
}

/// Which interface a function belongs to: a function of the other one
/// is refused whatever the state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

/// One row of a version's table of FMI functions.
pub trait Function: Copy + PartialEq {
    /// The C function's name, e.g. `fmi2DoStep`.
    fn name(self) -> &'static str;
    /// The states in which the standard allows this call.
    fn allowed(self) -> u16;
    /// The interface the function belongs to; `None`: both.
    fn interface(self) -> Option<Interface>;
    /// The state a Discard of this call leaves the instance in (`None`:
    /// the state does not change): fmi2DoStep's is StepFailed.
    fn after_discard(self) -> Option<Mode>;
    /// The standard's name of a state, for messages.
    fn state_name(mode: Mode) -> &'static str;

    /// Whether the call is allowed in `mode`.
    fn allowed_in(self, mode: Mode) -> bool {
        self.allowed() & mode.bit() != 0
    }
}

/// The names of the states in a mask, for messages.
pub fn mode_names<F: Function>(mask: u16) -> String {
    let names: Vec<&str> = Mode::ALL
        .iter()
        .filter(|m| mask & m.bit() != 0)
        .map(|&m| F::state_name(m))
        .collect();
    names.join(", ")
}

/// What else differs between the versions, for one instance.
pub struct Flavour {
    /// The name of the token an importer must pass (`fmuGUID`, `instantiationToken`).
    pub token_name: &'static str,
    /// Its value: the GUID or instantiationToken of the modelDescription.xml.
    pub token: &'static str,
    /// The first 8 bytes of a serialized FMU state of this version.
    pub state_magic: [u8; 8],
    /// Rewrites a message of the instance in the version's words (the
    /// instance's texts name the 2.0 functions).
    pub wording: fn(&str) -> Cow<'_, str>,
}

/// A version's one table of FMI functions: every exported function with its
/// interface (`Both`, `CoSimulation`, `ModelExchange`) and, for those that
/// take an instance, the states the standard allows it in. It generates the
/// version's `Call` (its `ALL`, masks, interfaces, C names, `allowed_in`),
/// `FUNCTIONS` (what the binary exports, checked by `sma-actuator
/// check-binary` and the packaging) and `Call`'s [`Function`] impl, with the
/// version's `after_discard` (fn(Call) -> Option<Mode>) and `state_name`
/// (fn(Mode) -> &'static str). Used by `sma_actuator::fmi2::machine` and
/// `sma_actuator_fmi3::machine`, each in scope of `Interface` and `Mode`.
#[macro_export]
macro_rules! function_table {
    (
        prefix: $prefix:literal;
        after_discard: $after:path;
        state_name: $names:path;
        without an instance: $($free:ident),* ;
        $($call:ident : $iface:ident, $mask:expr ;)*
    ) => {
        /// The FMI functions that take an instance.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Call {
            $($call,)*
        }

        impl Call {
            /// Every call, in the table's order.
            pub const ALL: &'static [Call] = &[$(Call::$call,)*];

            /// The states in which the standard allows this call.
            pub const fn allowed(self) -> u16 {
                match self {
                    $(Call::$call => $mask,)*
                }
            }

            /// The interface the function belongs to; `None`: both.
            pub const fn interface(self) -> Option<Interface> {
                match self {
                    $(Call::$call => $crate::function_table!(@iface $iface),)*
                }
            }

            /// The C function's name, e.g. `fmi2DoStep`.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Call::$call => concat!($prefix, stringify!($call)),)*
                }
            }

            /// Whether the call is allowed in `mode`.
            pub const fn allowed_in(self, mode: Mode) -> bool {
                self.allowed() & mode.bit() != 0
            }
        }

        impl $crate::machine::Function for Call {
            fn name(self) -> &'static str {
                Call::name(self)
            }

            fn allowed(self) -> u16 {
                Call::allowed(self)
            }

            fn interface(self) -> Option<Interface> {
                Call::interface(self)
            }

            fn after_discard(self) -> Option<Mode> {
                $after(self)
            }

            fn state_name(mode: Mode) -> &'static str {
                $names(mode)
            }
        }

        /// Every function the FMU binary exports (and nothing else), with
        /// its interface (`None`: both).
        pub const FUNCTIONS: &[(&str, Option<Interface>)] = &[
            $((concat!($prefix, stringify!($free)), None),)*
            $((concat!($prefix, stringify!($call)), $crate::function_table!(@iface $iface)),)*
        ];
    };
    (@iface Both) => { None };
    (@iface CoSimulation) => { Some(Interface::CoSimulation) };
    (@iface ModelExchange) => { Some(Interface::ModelExchange) };
}
