//! Table 1 of the paper, in SI units, validated on construction.
//!
//! Each parameter is declared once, in modelDescription/variables.toml
//! (name, unit, Table 1 value, plausible range, field); build.rs generates
//! from it the table included below ([`PARAMETERS`], [`LEVEL_NAMES`],
//! [`Parameters::table1`]'s values, [`Parameters::reals`]), which is what
//! lookup by name, setting and range checks use. The rules between
//! parameters (A_f > A_s, …) are written here.

use radau5::float::positive_finite;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Offset between degrees Celsius and kelvin.
pub const KELVIN_OFFSET: f64 = 273.15;

/// Every entry of Table 1, in SI units (K, Pa, m, rad, J, W).
///
/// `Default` is Table 1. Build a checked set with [`Parameters::validated`];
/// the model only accepts validated sets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Parameters {
    /// α: angle between each wire and the arm's line of action (rad).
    pub pennation_angle: f64,
    /// ε_L: maximum recoverable (transformation) strain (1).
    pub max_recoverable_strain: f64,
    /// d: wire diameter (m).
    pub wire_diameter: f64,
    /// l0: initial wire length of one unipennate branch (m).
    pub wire_length: f64,
    /// n: number of unipennate branches, wired in series (1).
    pub branches: u32,
    /// x0: pre-displacement of the bias spring (m).
    pub spring_predisplacement: f64,
    /// K_x: bias spring stiffness (N/m).
    pub spring_stiffness: f64,
    /// ρ: wire density (kg/m³).
    pub density: f64,
    /// c_p: specific heat capacity (J/(kg·K)).
    pub specific_heat: f64,
    /// h_T: convective heat transfer coefficient (W/(m²·K)).
    pub convection_coefficient: f64,
    /// ΔH: latent heat of transformation (J/kg).
    pub latent_heat: f64,
    /// T∞: ambient temperature at the start (K); the FMU input may change it later.
    pub ambient_temperature: f64,
    /// θ_T: thermal expansion factor of the constitutive law (Pa/K).
    pub thermal_expansion_factor: f64,
    /// E_A: Young's modulus of austenite (Pa).
    pub austenite_modulus: f64,
    /// E_M: Young's modulus of martensite (Pa).
    pub martensite_modulus: f64,
    /// C_A: stress influence on the austenite temperatures (Pa/K).
    pub austenite_stress_slope: f64,
    /// C_M: stress influence on the martensite temperatures (Pa/K).
    pub martensite_stress_slope: f64,
    /// A_s: austenite start temperature at zero stress (K).
    pub austenite_start: f64,
    /// A_f: austenite finish temperature at zero stress (K).
    pub austenite_finish: f64,
    /// M_s: martensite start temperature at zero stress (K).
    pub martensite_start: f64,
    /// M_f: martensite finish temperature at zero stress (K).
    pub martensite_finish: f64,
    /// r_A: electrical resistivity of austenite (Ω·m).
    pub austenite_resistivity: f64,
    /// r_M: electrical resistivity of martensite (Ω·m).
    pub martensite_resistivity: f64,
    /// The form of the constitutive law: 1 integrated, 2 paper_rate (eq 2 as
    /// printed); see [`ConstitutiveLaw`].
    pub constitutive_law: u32,
    /// How the wire loses heat to the air: 1 the fixed h_T above, 2 cross
    /// flow at the input `air_velocity`; see [`ConvectionModel`].
    pub convection_model: u32,
    /// Cross flow only: the stream's angle to the wires' normal plane (rad);
    /// 0 = straight across (the correlation as published).
    pub flow_yaw_angle: f64,
    /// Cross flow only: the fraction of `air_velocity` that reaches the
    /// wires (1 = unshielded, as published; less inside a pack).
    pub shielding_factor: f64,
    /// Cross flow only: the wire's emissivity for radiation to surroundings
    /// at T∞ (0 = no radiation, as published).
    pub emissivity: f64,
    /// m: identical modules (each the whole muscle, every hierarchy level
    /// and its own bias spring) pulling one arm side by side.
    pub modules: u32,
    /// s: modules in series in each string; m/s strings in parallel across
    /// the supply, so each module sees `voltage`/s.
    pub modules_in_series: u32,
    /// N: number of hierarchy levels (1 = the paper's bipennate actuator).
    pub hierarchy_levels: u32,
    /// Levels 2..=N (index 0 is level 2): each holds level-(k−1) actuators
    /// in place of wires. Unused beyond `hierarchy_levels`.
    pub levels: [Level; MAX_LEVELS - 1],
    /// Validity limit: yield strength of the wire (Pa), see [`super::limits`].
    pub yield_stress: f64,
    /// Validity limit: highest wire temperature (K).
    pub max_wire_temperature: f64,
    /// Validity limit: highest |voltage| (V).
    pub max_voltage: f64,
}

/// Which form of the constitutive law the model integrates (the FMU's
/// Integer parameter `constitutive_law`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ConstitutiveLaw {
    /// 1: σ = E(ξ) ε_e + θ_T (T − T₀) as a function of the state, integrated
    /// in rate form; closed cycles close (the default).
    Integrated,
    /// 2: eq (2) as the paper prints it, σ̇ = E(ξ)(ε̇ − ε_L ξ̇) + θ_T Ṫ; the
    /// cold state drifts a little with every cycle.
    PaperRate,
}

impl ConstitutiveLaw {
    /// The law of an FMI code (1 integrated, 2 paper_rate), if it is one.
    pub fn from_code(code: u32) -> Option<Self> {
        match code {
            1 => Some(Self::Integrated),
            2 => Some(Self::PaperRate),
            _ => None,
        }
    }

    /// The law's FMI code (the value of `constitutive_law`).
    pub fn code(self) -> u32 {
        match self {
            Self::Integrated => 1,
            Self::PaperRate => 2,
        }
    }

    /// The law's name as users write it (`integrated`, `paper_rate`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Integrated => "integrated",
            Self::PaperRate => "paper_rate",
        }
    }
}

/// How the wire loses heat to the air (the FMU's Integer parameter
/// `convection_model`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ConvectionModel {
    /// 1: the paper's fixed coefficient h_T (`convection_coefficient`);
    /// `air_velocity` is not used (the default).
    FixedCoefficient,
    /// 2: h from the wire diameter, the film temperature and `air_velocity`:
    /// Churchill–Bernstein forced and Churchill–Chu natural convection
    /// combined ([`crate::convection`]); `convection_coefficient` is not used.
    CrossFlow,
}

impl ConvectionModel {
    /// The model of an FMI code (1 fixed_coefficient, 2 cross_flow), if it is one.
    pub fn from_code(code: u32) -> Option<Self> {
        match code {
            1 => Some(Self::FixedCoefficient),
            2 => Some(Self::CrossFlow),
            _ => None,
        }
    }
}

/// Most hierarchy levels the model supports.
pub const MAX_LEVELS: usize = 5;

/// One upper level k ≥ 2 of the hierarchical actuator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Level {
    /// n_k: branches at this level (1).
    pub branches: u32,
    /// α_k: angle of the branches with this level's arm (rad).
    pub pennation_angle: f64,
    /// l_k: length of one branch (a level-(k−1) actuator) (m).
    pub branch_length: f64,
}

impl Level {
    /// The default upper level: a bipennate pair (2 branches) at 40° whose
    /// branch is as long as the level below projects on its line of action.
    pub fn default_for(below_length: f64, below_angle: f64) -> Self {
        Self {
            branches: 2,
            pennation_angle: 40.0 * PI / 180.0,
            branch_length: below_length * libm::cos(below_angle),
        }
    }
}

/// The default upper levels for a level-1 wire of length `l1` at angle `a1`.
pub fn default_levels(l1: f64, a1: f64) -> [Level; MAX_LEVELS - 1] {
    let mut out = [Level::default_for(l1, a1); MAX_LEVELS - 1];
    for k in 1..out.len() {
        out[k] = Level::default_for(out[k - 1].branch_length, out[k - 1].pennation_angle);
    }
    out
}

impl Default for Parameters {
    fn default() -> Self {
        Self::table1()
    }
}

/// A parameter set that breaks a physical rule; names the parameter and the rule.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterError {
    /// The parameter's name, as in [`Parameters`] (and the FMU).
    pub name: &'static str,
    /// The rule it breaks.
    pub rule: String,
}

/// The one entry of the set that the FMU has as an input, not a parameter:
/// T∞ (its value at initialization is the initial wire temperature).
pub const INPUT_NAMES: [&str; 1] = ["ambient_temperature"];

impl std::fmt::Display for ParameterError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = if INPUT_NAMES.contains(&self.name) {
            "input"
        } else {
            "parameter"
        };
        write!(f, "{kind} `{}`: {}", self.name, self.rule)
    }
}

impl std::error::Error for ParameterError {}

/// Names of the presets [`Parameters::preset`] knows.
pub const PRESETS: [&str; 2] = ["table1", "paper-measured-resistance"];

/// The wire resistance the paper measured: 7 V / 1.6 A.
pub const MEASURED_RESISTANCE: f64 = 7.0 / 1.6;

impl Parameters {
    /// Table 1 of the paper, converted to SI (the start values of
    /// variables.toml: e.g. α = 40° is 0.6981317007977318 rad, A_s = 82.9 °C
    /// is 356.04999999999995 K, as computed in f64).
    pub fn table1() -> Self {
        TABLE1
    }

    /// A named preset: `table1`, or `paper-measured-resistance`, which is
    /// Table 1 with both resistivities set so that the whole wire has the
    /// measured 4.375 Ω (7 V / 1.6 A) and the latent heat left out — the
    /// reading under which the paper's Simulink figures are reproduced.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "table1" => Some(Self::table1()),
            "paper-measured-resistance" => {
                let mut p = Self::table1();
                let r = MEASURED_RESISTANCE * p.wire_area() / p.total_wire_length();
                p.austenite_resistivity = r;
                p.martensite_resistivity = r;
                p.latent_heat = 0.0;
                Some(p)
            }
            _ => None,
        }
    }

    /// Checks every physical rule; returns the set unchanged if it holds.
    pub fn validated(self) -> Result<Self, ParameterError> {
        self.check()?;
        Ok(self)
    }

    /// Wire cross-section A = π d²/4 (m²).
    pub fn wire_area(&self) -> f64 {
        PI * self.wire_diameter * self.wire_diameter / 4.0
    }

    /// The upper levels in use (levels 2..=N).
    pub fn upper_levels(&self) -> &[Level] {
        &self.levels[..(self.hierarchy_levels.clamp(1, MAX_LEVELS as u32) - 1) as usize]
    }

    /// Π n_i over all levels: how many wire branches there are.
    pub fn wire_count(&self) -> f64 {
        self.upper_levels()
            .iter()
            .fold(f64::from(self.branches), |acc, l| {
                acc * f64::from(l.branches)
            })
    }

    /// Π n_i cos α_i over all levels: the fibre-to-muscle force factor of
    /// eq (7), read as F_m = F_f Π(n_i cos α_i) − K_x (Δx + x0).
    pub fn force_factor(&self) -> f64 {
        self.upper_levels().iter().fold(
            f64::from(self.branches) * libm::cos(self.pennation_angle),
            |acc, l| acc * f64::from(l.branches) * libm::cos(l.pennation_angle),
        )
    }

    /// m as a number.
    pub fn module_count(&self) -> f64 {
        f64::from(self.modules)
    }

    /// The voltage across each module for a supply `voltage` across the
    /// pack: `voltage`/s (the modules are identical, so the series split is
    /// even).
    #[inline]
    pub fn module_voltage(&self, voltage: f64) -> f64 {
        voltage / f64::from(self.modules_in_series)
    }

    /// s²/m: the pack's resistance across the supply in units of one
    /// module's (s in series, m/s strings in parallel).
    pub fn pack_resistance_factor(&self) -> f64 {
        let s = f64::from(self.modules_in_series);
        s * s / self.module_count()
    }

    /// The whole series wire of one module: Π n_i branches of l0 each (m).
    pub fn total_wire_length(&self) -> f64 {
        self.wire_count() * self.wire_length
    }

    /// Mass of the whole wire of one module (kg).
    pub fn wire_mass(&self) -> f64 {
        self.density * self.wire_area() * self.total_wire_length()
    }

    /// Curved (convective) surface of the whole wire of one module, π d L (m²).
    pub fn wire_surface(&self) -> f64 {
        PI * self.wire_diameter * self.total_wire_length()
    }

    /// Initial wire stress from the spring preload K_x x0 shared by the n
    /// branches at angle α, so that the muscle force starts at zero (Pa).
    pub fn initial_stress(&self) -> f64 {
        self.spring_stiffness * self.spring_predisplacement
            / (self.wire_area() * self.force_factor())
    }

    /// The form of the constitutive law of a validated set.
    pub fn law(&self) -> ConstitutiveLaw {
        ConstitutiveLaw::from_code(self.constitutive_law).unwrap_or(ConstitutiveLaw::Integrated)
    }

    /// The convection model of a validated set.
    pub fn convection(&self) -> ConvectionModel {
        ConvectionModel::from_code(self.convection_model)
            .unwrap_or(ConvectionModel::FixedCoefficient)
    }

    /// m ≥ 1 modules in strings of s: 1 ≤ s ≤ m, s divides m.
    fn check_pack(&self) -> Result<(), ParameterError> {
        let (m, s) = (self.modules, self.modules_in_series);
        if m < 1 {
            return Err(err("modules", "must be at least 1".into()));
        }
        if s < 1 || m % s != 0 {
            return Err(err(
                "modules_in_series",
                format!(
                    "must divide modules = {m} (strings of modules_in_series modules, \
                     modules / modules_in_series strings in parallel), got {s}"
                ),
            ));
        }
        Ok(())
    }

    fn check(&self) -> Result<(), ParameterError> {
        for (name, value) in self.reals() {
            if !value.is_finite() {
                return Err(err(name, format!("must be a finite number, got {value}")));
            }
        }
        if ConstitutiveLaw::from_code(self.constitutive_law).is_none() {
            return Err(err(
                "constitutive_law",
                format!(
                    "must be 1 (integrated) or 2 (paper_rate), got {}",
                    self.constitutive_law
                ),
            ));
        }
        if ConvectionModel::from_code(self.convection_model).is_none() {
            return Err(err(
                "convection_model",
                format!(
                    "must be 1 (fixed_coefficient) or 2 (cross_flow), got {}",
                    self.convection_model
                ),
            ));
        }
        self.check_pack()?;
        positive("wire_diameter", self.wire_diameter)?;
        positive("wire_length", self.wire_length)?;
        if self.branches < 1 {
            return Err(err("branches", "must be at least 1".into()));
        }
        if !(self.pennation_angle > 0.0 && self.pennation_angle < PI / 2.0) {
            return Err(err(
                "pennation_angle",
                format!("must lie in (0, π/2) rad, got {}", self.pennation_angle),
            ));
        }
        let strictly_positive = [
            ("max_recoverable_strain", self.max_recoverable_strain),
            ("spring_stiffness", self.spring_stiffness),
            ("density", self.density),
            ("specific_heat", self.specific_heat),
            ("convection_coefficient", self.convection_coefficient),
            ("ambient_temperature", self.ambient_temperature),
            ("austenite_modulus", self.austenite_modulus),
            ("martensite_modulus", self.martensite_modulus),
            ("austenite_stress_slope", self.austenite_stress_slope),
            ("martensite_stress_slope", self.martensite_stress_slope),
            ("austenite_start", self.austenite_start),
            ("martensite_finish", self.martensite_finish),
            ("austenite_resistivity", self.austenite_resistivity),
            ("martensite_resistivity", self.martensite_resistivity),
            ("yield_stress", self.yield_stress),
            ("max_wire_temperature", self.max_wire_temperature),
            ("max_voltage", self.max_voltage),
        ];
        for (name, value) in strictly_positive {
            positive(name, value)?;
        }
        self.check_ranges(|s| s.level.is_none())?;
        if self.max_recoverable_strain >= 0.2 {
            return Err(err("max_recoverable_strain", "must be below 0.2".into()));
        }
        non_negative("latent_heat", self.latent_heat)?;
        non_negative("spring_predisplacement", self.spring_predisplacement)?;
        if self.austenite_finish <= self.austenite_start {
            return Err(err(
                "austenite_finish",
                "must be above austenite_start (A_f > A_s)".into(),
            ));
        }
        if self.martensite_start <= self.martensite_finish {
            return Err(err(
                "martensite_start",
                "must be above martensite_finish (M_s > M_f)".into(),
            ));
        }
        self.check_levels()
    }

    /// The upper levels in use (`hierarchy_levels` is in its range, 1..=5,
    /// by now): the rules of each, then the declared ranges.
    fn check_levels(&self) -> Result<(), ParameterError> {
        for (i, l) in self.upper_levels().iter().enumerate() {
            let k = i + 2;
            if l.branches < 1 {
                return Err(err(
                    LEVEL_NAMES[i][0],
                    format!("level {k} needs at least 1 branch"),
                ));
            }
            if !(l.pennation_angle > 0.0 && l.pennation_angle < PI / 2.0) {
                return Err(err(LEVEL_NAMES[i][1], "must lie in (0, π/2) rad".into()));
            }
            if !positive_finite(l.branch_length) {
                return Err(err(LEVEL_NAMES[i][2], "must be > 0 and finite".into()));
            }
        }
        self.check_ranges(|s| s.level.is_some())
    }

    /// Sets a parameter by its name (SI value); a count (`branches`,
    /// `hierarchy_levels`, `level[k].branches`) is rounded to the nearest
    /// integer, which must be ≥ 0. Unknown names are an error naming them.
    /// Like every value, the result is checked (its declared range, the
    /// rules between parameters) by [`Parameters::validated`].
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParameterError> {
        let Some(spec) = ParameterSpec::named(name) else {
            return Err(ParameterError {
                name: "(unknown)",
                rule: format!("no parameter is named `{name}`"),
            });
        };
        match spec.field {
            Field::Real { slot, .. } => *slot(self) = value,
            Field::Count { slot, .. } => {
                let n = value.round();
                if !(n >= 0.0 && n <= f64::from(u32::MAX)) {
                    return Err(err(
                        spec.name,
                        format!("must be a non-negative integer, got {value}"),
                    ));
                }
                *slot(self) = n as u32;
            }
        }
        Ok(())
    }

    /// Whether `spec` takes part in the model: an upper level's parameters
    /// only when the hierarchy has that level.
    pub fn uses(&self, spec: &ParameterSpec) -> bool {
        spec.level.is_none_or(|k| k <= self.hierarchy_levels)
    }

    /// The first parameter in use (of those `which` selects) outside its
    /// declared range.
    fn check_ranges(&self, which: fn(&ParameterSpec) -> bool) -> Result<(), ParameterError> {
        for spec in PARAMETERS.iter().filter(|s| which(s) && self.uses(s)) {
            let (lo, hi) = spec.range;
            let rule = match spec.field {
                Field::Real { get, .. } if !(lo..=hi).contains(&get(self)) => {
                    format!("must lie in [{lo:e}, {hi:e}] (SI), got {:e}", get(self))
                }
                Field::Count { get, .. } if !(lo..=hi).contains(&f64::from(get(self))) => {
                    format!("must lie in {lo}..={hi}, got {}", get(self))
                }
                _ => continue,
            };
            return Err(err(spec.name, rule));
        }
        Ok(())
    }
}

/// One declared parameter of the model. Generated from variables.toml
/// into [`PARAMETERS`]; physics facts only.
#[derive(Clone, Copy, Debug)]
pub struct ParameterSpec {
    /// Its name, as in [`Parameters::set`] and [`ParameterError`]
    /// (`level[k].…` for the upper levels).
    pub name: &'static str,
    /// Its SI unit (`1` for counts).
    pub unit: &'static str,
    /// Its Table 1 value ([`Parameters::table1`]).
    pub default: f64,
    /// `(lo, hi)`, SI: the range in which it keeps every derived quantity
    /// finite and the model meaningful (far wider than any real SMA
    /// actuator, narrow enough that no product of parameters overflows).
    /// [`Parameters::validated`] rejects a value in use outside it.
    pub range: (f64, f64),
    /// The hierarchy level (2..=[`MAX_LEVELS`]) whose parameter it is;
    /// `None`: a parameter of every actuator.
    pub level: Option<u32>,
    /// Where [`Parameters`] stores it.
    pub field: Field,
}

/// The field of [`Parameters`] holding a parameter.
#[derive(Clone, Copy, Debug)]
pub enum Field {
    /// A real number.
    Real {
        /// Reads it.
        get: fn(&Parameters) -> f64,
        /// The field itself.
        slot: fn(&mut Parameters) -> &mut f64,
    },
    /// A count (of branches or levels).
    Count {
        /// Reads it.
        get: fn(&Parameters) -> u32,
        /// The field itself.
        slot: fn(&mut Parameters) -> &mut u32,
    },
}

impl ParameterSpec {
    /// The declared parameter named `name`.
    pub fn named(name: &str) -> Option<&'static ParameterSpec> {
        PARAMETERS.iter().find(|s| s.name == name)
    }

    /// Its value in `p` (a count as a number).
    pub fn value(&self, p: &Parameters) -> f64 {
        match self.field {
            Field::Real { get, .. } => get(p),
            Field::Count { get, .. } => f64::from(get(p)),
        }
    }
}

include!(concat!(env!("OUT_DIR"), "/parameters.rs"));

fn err(name: &'static str, rule: String) -> ParameterError {
    ParameterError { name, rule }
}

fn positive(name: &'static str, value: f64) -> Result<(), ParameterError> {
    if value > 0.0 {
        Ok(())
    } else {
        Err(err(name, format!("must be > 0, got {value}")))
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), ParameterError> {
    if value >= 0.0 {
        Ok(())
    } else {
        Err(err(name, format!("must be ≥ 0, got {value}")))
    }
}
