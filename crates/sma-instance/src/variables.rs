//! The variable table generated from `modelDescription/variables.toml`
//! (by build.rs) and what each variable means in the model.
//!
//! `binding` (generated from the declarations, `binding.rs`) matches every
//! [`Var`]: outputs, locals and parameters by their names and fields, the
//! FMU's own variables through `own`, so a variable whose binding cannot be
//! derived does not compile until it has one.

use super::settings::Settings;
use sma_model::{InputSensitivities, Inputs, OutputRates, Outputs};

/// One row of the interface, as in modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VariableSpec {
    /// The variable's name, e.g. `wire_temperature`.
    pub name: &'static str,
    /// Its value reference (unique over all types).
    pub value_reference: u32,
    /// `Real` or `Integer`.
    pub type_name: &'static str,
    /// `independent`, `input`, `output`, `local` or `parameter`.
    pub causality: &'static str,
    /// `constant`, `fixed`, `tunable`, `discrete` or `continuous`.
    pub variability: &'static str,
    /// `exact`, `approx` or `calculated`, where FMI allows the attribute.
    pub initial: Option<&'static str>,
    /// The start value as written in the XML, where there is one.
    pub start: Option<&'static str>,
    /// The unit (Real only), e.g. `K`.
    pub unit: Option<&'static str>,
    /// The preferred display unit, e.g. `degC`.
    pub display_unit: Option<&'static str>,
    /// What it is, with the paper's symbol.
    pub description: &'static str,
}

include!(concat!(env!("OUT_DIR"), "/variables.rs"));
include!(concat!(env!("OUT_DIR"), "/token.rs"));

/// One of the inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Input {
    Voltage,
    AmbientTemperature,
    LoadForce,
    AirVelocity,
}

impl Input {
    /// This input's field of an [`Inputs`].
    pub(crate) fn slot(self, inputs: &mut Inputs) -> &mut f64 {
        match self {
            Input::Voltage => &mut inputs.voltage,
            Input::AmbientTemperature => &mut inputs.ambient_temperature,
            Input::LoadForce => &mut inputs.load_force,
            Input::AirVelocity => &mut inputs.air_velocity,
        }
    }
}

/// The direct dependence of an output on an input (its partial derivative).
#[derive(Clone, Copy)]
pub(crate) enum Feedthrough {
    None,
    Voltage(fn(&InputSensitivities) -> f64),
    Load(fn(&InputSensitivities) -> f64),
}

impl Feedthrough {
    /// ∂output/∂input at the point the sensitivities were taken.
    pub(crate) fn partial(self, input: Input, s: &InputSensitivities) -> f64 {
        match (self, input) {
            (Feedthrough::Voltage(f), Input::Voltage)
            | (Feedthrough::Load(f), Input::LoadForce) => f(s),
            _ => 0.0,
        }
    }
}

/// What a variable is in the model.
#[derive(Clone, Copy)]
pub(crate) enum Binding {
    /// The independent variable.
    Time,
    Input(Input),
    /// A Real output: its value, its time derivative, its feedthrough.
    Output {
        value: fn(&Outputs) -> f64,
        rate: fn(&OutputRates) -> f64,
        feedthrough: Feedthrough,
    },
    /// The Integer output `transformation_branch`.
    Branch,
    /// The Integer output `limit_exceeded` (a bit set of limits).
    LimitExceeded,
    /// The Integer parameter `limit_action` (1 warn, 2 discard).
    LimitAction,
    /// A Real local, from the outputs or the energy account.
    Local(fn(&Outputs, &sma_model::EnergyBalance) -> f64),
    /// A Real parameter.
    Parameter(fn(&mut Settings) -> &mut f64),
    /// A state derivative: its row of the state vector (Model Exchange).
    Derivative(usize),
    /// An Integer parameter (a count: `branches`, `hierarchy_levels`,
    /// `level[k].branches`); negative values are rejected when set, the
    /// rest is checked at fmi2ExitInitializationMode.
    Count(fn(&mut Settings) -> &mut u32),
}

include!(concat!(env!("OUT_DIR"), "/binding.rs"));

/// The bindings `binding.rs` cannot derive from a declaration: the FMU's
/// own variables (a new one does not compile until it has its function).
mod own {
    use super::Binding;

    pub(super) fn transformation_branch() -> Binding {
        Binding::Branch
    }

    pub(super) fn limit_exceeded() -> Binding {
        Binding::LimitExceeded
    }

    pub(super) fn limit_action() -> Binding {
        Binding::LimitAction
    }

    pub(super) fn relative_tolerance() -> Binding {
        Binding::Parameter(|s| &mut s.relative_tolerance)
    }
}

impl Var {
    /// Whether the variable is an fmi2Real.
    pub fn is_real(self) -> bool {
        self.spec().type_name == "Real"
    }

    /// The start value parsed, for variables that have one.
    pub fn start_value(self) -> Option<f64> {
        let text = self.spec().start?;
        Some(
            text.parse()
                .expect("build.rs writes parseable start values"),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sma_model::params::LEVEL_NAMES;
    use sma_model::Parameters;

    #[test]
    fn table_and_enum_agree() {
        assert_eq!(Var::ALL.len(), VARIABLES.len());
        for (i, var) in Var::ALL.iter().enumerate() {
            assert_eq!(*var as usize, i);
            assert_eq!(Var::from_vr(var.spec().value_reference), Some(*var));
        }
        assert_eq!(Var::from_vr(9999), None);
    }

    #[test]
    fn parameter_starts_are_table_1_exactly() {
        let table1 = Parameters::table1();
        for (name, value) in table1.reals() {
            let var = Var::ALL.iter().find(|v| v.spec().name == name);
            match var {
                Some(v) => assert_eq!(v.start_value(), Some(value), "{name}"),
                // T∞ is the start of the input, not a parameter.
                None => assert_eq!(name, "ambient_temperature"),
            }
        }
        assert_eq!(
            Var::AmbientTemperature.start_value(),
            Some(table1.ambient_temperature)
        );
        assert_eq!(
            Var::Branches.start_value(),
            Some(f64::from(table1.branches))
        );
        assert_eq!(
            Var::HierarchyLevels.start_value(),
            Some(f64::from(table1.hierarchy_levels))
        );
        for (level, names) in table1.levels.iter().zip(LEVEL_NAMES) {
            let start = |name: &str| {
                let var = Var::ALL.iter().find(|v| v.spec().name == name);
                var.and_then(|v| v.start_value())
            };
            assert_eq!(start(names[0]), Some(f64::from(level.branches)));
            assert_eq!(start(names[1]), Some(level.pennation_angle));
            assert_eq!(start(names[2]), Some(level.branch_length));
        }
    }

    /// Every parameter's binding writes the field that `Parameters::set`
    /// writes under the same name (so `level[3].branch_length` is levels[1]).
    #[test]
    fn parameter_bindings_are_those_of_parameters_set() {
        let own = ["relative_tolerance"];
        let mut seen = 0;
        for var in Var::ALL {
            let name = var.spec().name;
            let mut settings = Settings::unset(Parameters::table1());
            let mut expected = settings.params;
            let value = 7.0;
            match binding(var) {
                Binding::Parameter(slot) => *slot(&mut settings) = value,
                Binding::Count(slot) => *slot(&mut settings) = value as u32,
                Binding::LimitAction => {
                    seen += 1;
                    continue;
                }
                _ => continue,
            }
            seen += 1;
            if own.contains(&name) {
                assert_eq!(settings.params, expected, "{name} is the FMU's own");
                continue;
            }
            expected.set(name, value).unwrap();
            assert_eq!(settings.params, expected, "{name}");
        }
        let parameters = VARIABLES.iter().filter(|v| v.causality == "parameter");
        assert_eq!(seen, parameters.count());
    }
}
