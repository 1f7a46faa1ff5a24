//! The interface as read from `variables.toml`, and its checks against the
//! FMI 2.0 rules (causality/variability/initial table of section 2.2.7,
//! start values, units, ModelStructure references).
//!
//! Used only by build.rs: a violation stops the build with a message that
//! names the variable, so an illegal interface can never be shipped.

use serde::{Deserialize, Serialize};
use std::collections::HashSet;

/// The whole interface file.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Interface {
    pub model: Model,
    pub default_experiment: DefaultExperiment,
    #[serde(rename = "log_category")]
    pub log_categories: Vec<LogCategory>,
    #[serde(rename = "unit")]
    pub units: Vec<Unit>,
    /// Enumeration types (FMI 2.0 `TypeDefinitions/SimpleType`).
    #[serde(rename = "type_definition", default)]
    pub type_definitions: Vec<TypeDefinition>,
    #[serde(rename = "variable")]
    pub variables: Vec<Variable>,
    /// FMI 3.0 only: the event indicators as variables, in indicator order
    /// (FMI 2.0 has only their number, `model.event_indicators`). Not part
    /// of the FMI 2.0 interface, so not of its GUID.
    #[serde(rename = "fmi3_event_indicator", default, skip_serializing)]
    pub fmi3_event_indicators: Vec<EventIndicator>,
    /// FMI 3.0 only: the 2.0 names in the texts (descriptions, the
    /// instance's messages) and their 3.0 counterparts, applied in order.
    #[serde(rename = "fmi3_word", default, skip_serializing)]
    pub fmi3_words: Vec<Word>,
}

/// One 2.0 name and the 3.0 name that replaces it in 3.0 texts.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Word {
    pub fmi2: String,
    pub fmi3: String,
}

impl Interface {
    /// `text` in the FMI 3.0 words ([`Interface::fmi3_words`], in order).
    pub fn in_fmi3_words(&self, text: &str) -> String {
        let mut text = text.to_owned();
        for w in &self.fmi3_words {
            text = text.replace(&w.fmi2, &w.fmi3);
        }
        text
    }
}

/// One FMI 3.0 event indicator: an existing continuous Real variable
/// (`name` only), or a Float64 local of its own (`vr`, `unit`,
/// `description` too).
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EventIndicator {
    pub name: String,
    pub vr: Option<u32>,
    pub unit: Option<String>,
    pub description: Option<String>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    pub model_name: String,
    pub model_identifier: String,
    pub description: String,
    pub author: String,
    pub license: String,
    /// numberOfEventIndicators: the switching functions of the physics
    /// (Model Exchange; the Rust side checks it against the model); 0 if
    /// left out.
    #[serde(default)]
    pub event_indicators: u32,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LogCategory {
    pub name: String,
    pub description: String,
}

/// A unit: exponents of the SI base units and its display units.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Unit {
    pub name: String,
    #[serde(default)]
    pub base: BaseUnit,
    #[serde(default)]
    pub display: Vec<DisplayUnit>,
}

/// Exponents of the SI base units (FMI 2.0 `BaseUnit`); names as in FMI.
#[allow(non_snake_case)]
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub A: i32,
    pub K: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
}

impl BaseUnit {
    /// The non-zero exponents, in the order FMI lists them.
    pub fn exponents(&self) -> Vec<(&'static str, i32)> {
        let all = [
            ("kg", self.kg),
            ("m", self.m),
            ("s", self.s),
            ("A", self.A),
            ("K", self.K),
            ("mol", self.mol),
            ("cd", self.cd),
            ("rad", self.rad),
        ];
        all.into_iter().filter(|(_, e)| *e != 0).collect()
    }
}

/// value_display = factor * value_unit + offset (FMI 2.0 `DisplayUnit`).
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DisplayUnit {
    pub name: String,
    #[serde(default = "one")]
    pub factor: f64,
    #[serde(default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

/// An Enumeration type: its name and items (values from 1, unique).
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TypeDefinition {
    pub name: String,
    pub description: String,
    #[serde(rename = "item")]
    pub items: Vec<EnumItem>,
}

/// One item of an Enumeration type.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EnumItem {
    pub name: String,
    pub value: i32,
    pub description: String,
}

/// A start value as written in TOML (an integer or a float literal).
#[derive(Clone, Copy, Debug, Deserialize, Serialize)]
#[serde(untagged)]
pub enum Start {
    Int(i64),
    Float(f64),
}

/// One scalar variable.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    #[serde(rename = "type")]
    pub type_name: String,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    pub start: Option<Start>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub description: String,
    /// The Enumeration type of an `Enumeration` variable.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    pub depends_on: Option<Vec<String>>,
    pub initial_depends_on: Option<Vec<String>>,
    /// For a state derivative: the name of its continuous state (the XML
    /// `derivative` attribute is that variable's index).
    pub derivative: Option<String>,
    /// The state's nominal magnitude (FMI `nominal`).
    pub nominal: Option<f64>,
    /// The least and greatest value of an Integer or Enumeration (FMI
    /// `min`, `max`): the items of a mode switch.
    pub min: Option<i64>,
    pub max: Option<i64>,
    /// A Real output's or local's place in the model, `struct.field`
    /// (`energy.electrical`); left out: `outputs.<name>`. Not part of the
    /// FMI interface: neither in the XML nor in the GUID.
    #[serde(default, skip_serializing)]
    pub model: Option<String>,
    /// Set for a parameter of the model (`physics::Parameters`). Not part
    /// of the FMI interface: neither in the XML nor in the GUID.
    #[serde(default, skip_serializing)]
    pub physics: Option<Physics>,
}

/// What the model knows of one of its parameters besides the name, unit
/// and start (its Table 1 value) of the variable.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// The field of `Parameters` that holds it, e.g. `levels[0].branches`;
    /// left out: the variable's name.
    pub field: Option<String>,
    /// `[lo, hi]` (SI): validation rejects a value in use outside it.
    /// Required; an `Option` only so that a missing range gets our message.
    pub range: Option<[f64; 2]>,
}

impl Physics {
    /// The declared range (present once validated).
    pub fn range(&self) -> (f64, f64) {
        let [lo, hi] = self
            .range
            .expect("validated: every physics parameter has a range");
        (lo, hi)
    }
}

impl Variable {
    /// The field of `Parameters` holding this model parameter.
    pub fn field(&self) -> Option<&str> {
        let p = self.physics.as_ref()?;
        Some(p.field.as_deref().unwrap_or(&self.name))
    }
}

impl Variable {
    /// The start value as it appears in the XML and in the Rust table.
    pub fn start_text(&self) -> Option<String> {
        self.start.map(|s| match (self.type_name.as_str(), s) {
            ("Integer" | "Enumeration", Start::Int(i)) => i.to_string(),
            (_, Start::Int(i)) => format_real(i as f64),
            (_, Start::Float(f)) => format_real(f),
        })
    }
}

/// Shortest text that parses back to exactly `x` (Rust's `{}`/`{:e}` are
/// both shortest round-trip); exponent form for very large or small values.
pub fn format_real(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e7).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The cases of the FMI 2.0 causality/variability table (section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Case {
    A,
    B,
    C,
    D,
    E,
    Independent,
}

fn case_of(causality: &str, variability: &str) -> Result<Case, String> {
    let case = match (variability, causality) {
        ("constant", "output" | "local") => Case::E,
        ("fixed" | "tunable", "parameter") => Case::A,
        ("fixed" | "tunable", "calculatedParameter" | "local") => Case::B,
        ("discrete" | "continuous", "input") => Case::D,
        ("discrete" | "continuous", "output" | "local") => Case::C,
        ("continuous", "independent") => Case::Independent,
        _ => {
            return Err(format!(
                "causality `{causality}` with variability `{variability}` is not allowed"
            ))
        }
    };
    Ok(case)
}

/// The `initial` values a case allows; empty: the attribute must be absent.
fn allowed_initials(case: Case) -> &'static [&'static str] {
    match case {
        Case::A | Case::E => &["exact"],
        Case::B => &["approx", "calculated"],
        Case::C => &["exact", "approx", "calculated"],
        Case::D | Case::Independent => &[],
    }
}

impl Interface {
    /// Checks every rule; the error names the variable and the rule.
    pub fn validate(&self) -> Result<(), String> {
        self.check_units()?;
        let mut names = HashSet::new();
        let mut idents = HashSet::new();
        let mut vrs = HashSet::new();
        let mut fields = HashSet::new();
        for v in &self.variables {
            let fail = |e: String| format!("variable `{}`: {e}", v.name);
            if !names.insert(v.name.as_str()) {
                return Err(fail("name is not unique".into()));
            }
            self.check_variable(v).map_err(fail)?;
            // Two names must not map to one Rust identifier (`a[1]`, `a_1`).
            if !idents.insert(const_case(&v.name)) {
                return Err(fail(format!(
                    "its Rust name `{}` is that of another variable",
                    const_case(&v.name)
                )));
            }
            if !vrs.insert(v.vr) {
                return Err(fail(format!("value reference {} is not unique", v.vr)));
            }
            check_physics(v).map_err(fail)?;
            if let Some(field) = v.field() {
                if !fields.insert(field) {
                    return Err(fail(format!("field `{field}` is that of another variable")));
                }
            }
        }
        let independents = self
            .variables
            .iter()
            .filter(|v| v.causality == "independent");
        if independents.count() > 1 {
            return Err("more than one independent variable".into());
        }
        self.check_event_indicators(&names, &vrs)
    }

    /// The FMI 3.0 event indicators: one per indicator; a variable's name
    /// names a continuous Real; an own one has a new name and value
    /// reference, a description and a known unit (or none).
    fn check_event_indicators(
        &self,
        names: &HashSet<&str>,
        vrs: &HashSet<u32>,
    ) -> Result<(), String> {
        let declared = self.fmi3_event_indicators.len();
        if declared != 0 && declared != self.model.event_indicators as usize {
            return Err(format!(
                "{declared} fmi3_event_indicator entries for model.event_indicators = {}",
                self.model.event_indicators
            ));
        }
        let (mut listed, mut own_vrs) = (HashSet::new(), HashSet::new());
        for e in &self.fmi3_event_indicators {
            let fail = |why: &str| format!("fmi3_event_indicator `{}`: {why}", e.name);
            if !listed.insert(e.name.as_str()) {
                return Err(fail("listed twice"));
            }
            let Some(vr) = e.vr else {
                let v = self.find(&e.name).ok_or_else(|| fail("no such variable"))?;
                if v.type_name != "Real" || v.variability != "continuous" {
                    return Err(fail("an event indicator must be a continuous Real"));
                }
                continue;
            };
            check_name(&e.name).map_err(|why| fail(&why))?;
            if names.contains(e.name.as_str()) {
                return Err(fail("name is that of another variable"));
            }
            if vrs.contains(&vr) || !own_vrs.insert(vr) {
                return Err(fail("value reference is not unique"));
            }
            if e.description.is_none() {
                return Err(fail("an own variable needs a description"));
            }
            if let Some(u) = &e.unit {
                if !self.units.iter().any(|d| &d.name == u) {
                    return Err(fail("unit is not defined"));
                }
            }
        }
        Ok(())
    }

    fn check_units(&self) -> Result<(), String> {
        let mut names = HashSet::new();
        for u in &self.units {
            if !names.insert(u.name.as_str()) {
                return Err(format!("unit `{}` defined twice", u.name));
            }
            let mut display = HashSet::new();
            for d in &u.display {
                let usable = d.factor.is_finite() && d.factor != 0.0;
                if !(display.insert(d.name.as_str()) && usable) {
                    return Err(format!("unit `{}`: bad display unit `{}`", u.name, d.name));
                }
            }
        }
        Ok(())
    }

    fn check_variable(&self, v: &Variable) -> Result<(), String> {
        check_name(&v.name)?;
        if v.description.trim().is_empty() {
            return Err("needs a description".into());
        }
        let case = case_of(&v.causality, &v.variability)?;
        check_initial(v, case)?;
        check_start(v, case)?;
        self.check_type_and_unit(v)?;
        self.check_dependencies(v)
    }

    /// An Enumeration: a declared type that exists, no unit, not
    /// continuous, a start that is one of its items.
    fn check_enumeration(&self, v: &Variable) -> Result<(), String> {
        let name = v
            .declared_type
            .as_deref()
            .ok_or("an Enumeration needs a declared_type")?;
        let t = self
            .type_definitions
            .iter()
            .find(|t| t.name == name)
            .ok_or_else(|| format!("declared_type `{name}` is not a type_definition"))?;
        if v.variability == "continuous" || v.unit.is_some() || v.display_unit.is_some() {
            return Err("an Enumeration is neither continuous nor has a unit".into());
        }
        match v.start {
            Some(Start::Int(i)) if !t.items.iter().any(|it| i64::from(it.value) == i) => {
                Err(format!("start {i} is not an item of `{name}`"))
            }
            _ => Ok(()),
        }
    }

    fn check_type_and_unit(&self, v: &Variable) -> Result<(), String> {
        match v.type_name.as_str() {
            "Real" => {}
            "Integer" if v.variability == "continuous" => {
                return Err("an Integer cannot be continuous".into())
            }
            "Integer" if v.unit.is_some() || v.display_unit.is_some() => {
                return Err("an Integer has no unit in FMI 2.0".into())
            }
            "Integer" if v.declared_type.is_none() => return Ok(()),
            "Enumeration" => return self.check_enumeration(v),
            "Integer" => return Err("only an Enumeration has a declared_type".into()),
            other => {
                return Err(format!(
                    "type `{other}` is not supported (Real, Integer, Enumeration)"
                ))
            }
        }
        let Some(unit) = &v.unit else {
            return Err("a Real needs a unit".into());
        };
        let Some(def) = self.units.iter().find(|u| &u.name == unit) else {
            return Err(format!("unit `{unit}` is not defined"));
        };
        if let Some(d) = &v.display_unit {
            if !def.display.iter().any(|x| &x.name == d) {
                return Err(format!("display unit `{d}` is not defined for `{unit}`"));
            }
        }
        Ok(())
    }

    fn check_dependencies(&self, v: &Variable) -> Result<(), String> {
        let is_output = v.causality == "output" || v.derivative.is_some();
        match (&v.depends_on, is_output) {
            (None, true) => {
                return Err("an output or derivative needs `depends_on` (may be empty)".into())
            }
            (Some(_), false) => return Err("only outputs and derivatives have `depends_on`".into()),
            _ => {}
        }
        for name in v.depends_on.iter().flatten() {
            let input = self.find(name).map(|k| k.causality.as_str()) == Some("input");
            if !(input || self.is_state(name)) {
                return Err(format!(
                    "depends_on `{name}` is neither an input nor a state"
                ));
            }
        }
        self.check_state_of(v)?;
        if v.initial_depends_on.is_some() && !self.is_initial_unknown(v) {
            return Err("`initial_depends_on` is only for initial unknowns".into());
        }
        for name in v.initial_depends_on.iter().flatten() {
            let known = self.find(name).is_some_and(is_initial_known);
            if !known {
                return Err(format!(
                    "initial_depends_on `{name}` is no known of initialization"
                ));
            }
        }
        Ok(())
    }

    /// A derivative's state: a continuous Real, before it in the file
    /// (the order of the derivatives is that of the state vector).
    fn check_state_of(&self, v: &Variable) -> Result<(), String> {
        let Some(state) = &v.derivative else {
            return match v.nominal {
                Some(_) if !self.is_state(&v.name) => Err("only states have a `nominal`".into()),
                Some(n) if !(n > 0.0 && n.is_finite()) => Err("`nominal` must be > 0".into()),
                _ => Ok(()),
            };
        };
        let Some(s) = self.find(state) else {
            return Err(format!("derivative of `{state}`, which is not a variable"));
        };
        if s.type_name != "Real" || s.variability != "continuous" {
            return Err(format!(
                "derivative of `{state}`, which is not a continuous Real"
            ));
        }
        if self.index_of(state) >= self.index_of(&v.name) {
            return Err(format!(
                "derivative of `{state}`, which must come before it"
            ));
        }
        if s.nominal.is_none() {
            return Err(format!("state `{state}` needs a `nominal`"));
        }
        Ok(())
    }

    /// Whether `name` is a continuous state (some variable is its derivative).
    pub fn is_state(&self, name: &str) -> bool {
        self.variables
            .iter()
            .any(|v| v.derivative.as_deref() == Some(name))
    }

    /// The state derivatives, in file order (= the state vector's order).
    pub fn derivatives(&self) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(|v| v.derivative.is_some())
    }

    /// FMI 2.0.5 InitialUnknowns (section 2.2.8): outputs with initial
    /// approx or calculated, calculated parameters, and the continuous
    /// states and state derivatives with initial approx or calculated.
    pub fn is_initial_unknown(&self, v: &Variable) -> bool {
        let calculated = matches!(v.initial.as_deref(), Some("approx" | "calculated"));
        let state_or_derivative = v.derivative.is_some() || self.is_state(&v.name);
        (calculated && (v.causality == "output" || state_or_derivative))
            || v.causality == "calculatedParameter"
    }

    /// The variable named `name`.
    pub fn find(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// ScalarVariable index (from 1) of the variable named `name`.
    pub fn index_of(&self, name: &str) -> usize {
        1 + self
            .variables
            .iter()
            .position(|v| v.name == name)
            .expect("validated name")
    }
}

/// Knowns in Initialization Mode: inputs and variables with initial exact.
fn is_initial_known(v: &Variable) -> bool {
    v.causality == "input" || v.initial.as_deref() == Some("exact")
}

/// A legal name under `variableNamingConvention="structured"` (FMI 2.0,
/// section 2.2.9), in this project's subset of that grammar:
///
/// ```text
/// name         = part { "." part }
/// part         = b-name [ arrayIndices ]
/// b-name       = snake_case identifier ("a".."z" | "_") { "a".."z" | "0".."9" | "_" }
/// arrayIndices = "[" unsignedInteger { "," unsignedInteger } "]"
/// ```
///
/// e.g. `wire_temperature`, `level[2].branches`, and `der(` name `)` for a
/// state derivative. (The standard also allows upper case and quoted
/// names; this interface uses neither.)
fn check_name(name: &str) -> Result<(), String> {
    // A state derivative: `der(` name `)`, as the standard's grammar has it.
    let name = match name.strip_prefix("der(") {
        Some(inner) => inner.strip_suffix(')').unwrap_or("("),
        None => name,
    };
    let legal = name.split('.').all(|part| {
        let (base, indices) = match part.split_once('[') {
            Some((base, rest)) => (base, Some(rest)),
            None => (part, None),
        };
        is_snake_case(base) && indices.is_none_or(is_array_indices)
    });
    if legal {
        Ok(())
    } else {
        Err(
            "name must be a structured name of snake_case identifiers with optional \
             array indices, e.g. `level[2].branches` (FMI 2.0, section 2.2.9)"
                .into(),
        )
    }
}

fn is_snake_case(s: &str) -> bool {
    let mut chars = s.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_lowercase() || c == '_');
    first_ok && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// `2]` or `1,3]`: the indices after `[`, with the closing bracket.
fn is_array_indices(rest: &str) -> bool {
    rest.strip_suffix(']').is_some_and(|inside| {
        inside
            .split(',')
            .all(|i| !i.is_empty() && i.bytes().all(|b| b.is_ascii_digit()))
    })
}

/// The words of a name for Rust identifiers: `level[2].branch_length` ->
/// `level`, `2`, `branch`, `length`.
fn words(name: &str) -> impl Iterator<Item = &str> {
    name.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
}

/// The `Var` variant of a name: `level[2].branch_length` -> `Level2BranchLength`.
pub fn camel_case(name: &str) -> String {
    words(name)
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

/// The `vr` constant of a name: `level[2].branch_length` -> `LEVEL_2_BRANCH_LENGTH`.
pub fn const_case(name: &str) -> String {
    words(name)
        .map(str::to_ascii_uppercase)
        .collect::<Vec<_>>()
        .join("_")
}

fn check_initial(v: &Variable, case: Case) -> Result<(), String> {
    let allowed = allowed_initials(case);
    match (&v.initial, allowed.is_empty()) {
        (Some(i), true) => Err(format!("`initial = {i}` is not allowed for {case:?}")),
        (None, false) => Err(format!("needs `initial`, one of {allowed:?}")),
        (Some(i), false) if !allowed.contains(&i.as_str()) => Err(format!(
            "`initial = {i}` is not allowed here; one of {allowed:?}"
        )),
        _ => Ok(()),
    }
}

fn check_start(v: &Variable, case: Case) -> Result<(), String> {
    let needs_start = case == Case::D || matches!(v.initial.as_deref(), Some("exact" | "approx"));
    match (&v.start, needs_start) {
        (None, true) => return Err("needs a start value".into()),
        (Some(_), false) => return Err("must not have a start value".into()),
        _ => {}
    }
    match (v.type_name.as_str(), v.start) {
        ("Integer" | "Enumeration", Some(Start::Float(_))) => {
            Err("an Integer start must be an integer".into())
        }
        ("Integer", Some(Start::Int(i))) if i32::try_from(i).is_err() => {
            Err("start out of the fmi2Integer range".into())
        }
        (_, Some(Start::Float(f))) if !f.is_finite() => Err("start must be finite".into()),
        _ => check_bounds(v),
    }
}

/// `min`/`max`: an Integer's or Enumeration's only, with min <= start <= max.
fn check_bounds(v: &Variable) -> Result<(), String> {
    if v.min.is_none() && v.max.is_none() {
        return Ok(());
    }
    if !matches!(v.type_name.as_str(), "Integer" | "Enumeration") {
        return Err("`min`/`max` are written for an Integer or Enumeration only".into());
    }
    let lo = v.min.unwrap_or(i64::from(i32::MIN));
    let hi = v.max.unwrap_or(i64::from(i32::MAX));
    let start = match v.start {
        Some(Start::Int(i)) => Some(i),
        _ => None,
    };
    if lo > hi || start.is_some_and(|s| !(lo..=hi).contains(&s)) {
        return Err(format!(
            "needs min <= start <= max, got {lo}, {start:?}, {hi}"
        ));
    }
    Ok(())
}

/// A model parameter: an input or parameter, Real or a count (Integer),
/// stored in a field `name` or `name[index].name`, with a finite range
/// `[lo, hi]` that holds its start (integral for a count).
fn check_physics(v: &Variable) -> Result<(), String> {
    let Some(p) = &v.physics else {
        return Ok(());
    };
    if !matches!(v.causality.as_str(), "parameter" | "input") {
        return Err("only a parameter or an input can be a model parameter (`physics`)".into());
    }
    let field = v.field().expect("has physics");
    if split_field(field).is_none() {
        return Err(format!(
            "`physics.field = \"{field}\"` is not `name` or `name[index].name` (snake_case)"
        ));
    }
    let Some([lo, hi]) = p.range else {
        return Err(
            "a model parameter needs its plausible range: `physics = { range = [lo, hi] }` (SI)"
                .into(),
        );
    };
    let count = v.type_name == "Integer";
    let integral = |x: f64| x.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&x);
    if !(lo.is_finite() && hi.is_finite() && lo <= hi) || (count && !(integral(lo) && integral(hi)))
    {
        return Err(format!(
            "`physics.range = [{lo}, {hi}]` must be finite with lo <= hi (integers for an Integer)"
        ));
    }
    let start =
        start_value(v).ok_or("a model parameter needs a start value (its Table 1 value)")?;
    if !(lo..=hi).contains(&start) {
        return Err(format!(
            "start {start} is outside `physics.range = [{lo}, {hi}]`"
        ));
    }
    Ok(())
}

/// The start value as a number.
pub fn start_value(v: &Variable) -> Option<f64> {
    v.start.map(|s| match s {
        Start::Int(i) => i as f64,
        Start::Float(f) => f,
    })
}

/// `levels[0].branches` -> (`levels`, Some((0, `branches`))); `density` ->
/// (`density`, None); None if neither form.
pub fn split_field(field: &str) -> Option<(&str, Option<(usize, &str)>)> {
    let Some((array, rest)) = field.split_once('[') else {
        return is_snake_case(field).then_some((field, None));
    };
    let (index, member) = rest.split_once("].")?;
    let index: usize = index
        .parse()
        .ok()
        .filter(|_| index.bytes().all(|b| b.is_ascii_digit()))?;
    (is_snake_case(array) && is_snake_case(member)).then_some((array, Some((index, member))))
}
