//! The model's validity envelope, checked in one place for the FMU, the
//! CLI and the studies: the wire must not yield, overheat or push, and the
//! voltage should stay within the range the lumped model was built for.
//!
//! The paper's model has no plasticity (eqs 1-2 are elastic), no radiation
//! or shape-setting (eq 6 is a lumped convective balance) and no slack wire
//! (eqs 10-11 assume the wire in tension). Beyond these limits its numbers
//! stay finite but mean nothing; [`check`] says which were crossed.
//!
//! The slack wire is not modelled: a stress below zero (a load that pushes
//! the arm, e.g. `load_force` = -300 N gives -53 MPa with Table 1) is
//! reported as the limit [`Limit::Slack`].

use super::actuator::Outputs;
use super::params::{Parameters, KELVIN_OFFSET};

/// One validity limit. Its bit in a [`LimitSet`] (and in the FMU's
/// `limit_exceeded` output) is `1 << (limit as u8)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// σ above `yield_stress`: the wire would deform plastically (bit 1).
    Yield = 0,
    /// T above `max_wire_temperature` (bit 2).
    Overheat = 1,
    /// σ below zero: a wire cannot push (bit 4).
    Slack = 2,
    /// |voltage|/s (per module) above `max_voltage` (bit 8).
    Voltage = 3,
}

impl Limit {
    /// Every limit, in bit order.
    pub const ALL: [Limit; 4] = [Limit::Yield, Limit::Overheat, Limit::Slack, Limit::Voltage];

    /// The limits of the model's state (the voltage is an input's), in the
    /// order of [`Indicators::state_margins`].
    pub const STATE: [Limit; 3] = [Limit::Yield, Limit::Overheat, Limit::Slack];

    /// Its bit in a [`LimitSet`].
    pub fn bit(self) -> u8 {
        1 << (self as u8)
    }

    /// A short name, as the CLI and the sweep print it.
    pub fn name(self) -> &'static str {
        match self {
            Limit::Yield => "beyond yield",
            Limit::Overheat => "overheated",
            Limit::Slack => "slack wire",
            Limit::Voltage => "over voltage",
        }
    }
}

/// A set of limits (a bit set, see [`Limit::bit`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct LimitSet(pub u8);

impl LimitSet {
    /// No limit.
    pub const NONE: LimitSet = LimitSet(0);

    /// Whether `limit` is in the set.
    pub fn contains(self, limit: Limit) -> bool {
        self.0 & limit.bit() != 0
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The set with `limit` added.
    pub fn with(self, limit: Limit) -> LimitSet {
        LimitSet(self.0 | limit.bit())
    }

    /// The union of both sets.
    pub fn union(self, other: LimitSet) -> LimitSet {
        LimitSet(self.0 | other.0)
    }

    /// The limits in `self` that are not in `before`.
    pub fn newly(self, before: LimitSet) -> LimitSet {
        LimitSet(self.0 & !before.0)
    }

    /// The limits of the set, in bit order.
    pub fn iter(self) -> impl Iterator<Item = Limit> {
        Limit::ALL.into_iter().filter(move |l| self.contains(*l))
    }

    /// The state limits (yield, overheat, slack): those of the model's
    /// state, not of an input.
    pub fn state_limits(self) -> LimitSet {
        LimitSet(self.0 & !Limit::Voltage.bit())
    }
}

/// The signed distances to each limit at one instant: each is positive
/// inside the envelope and crosses zero at its limit (what Model Exchange
/// uses as event indicators).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Indicators {
    /// `yield_stress` − σ (Pa).
    pub yield_margin: f64,
    /// `max_wire_temperature` − T (K).
    pub temperature_margin: f64,
    /// σ (Pa): below zero the wire would push.
    pub stress: f64,
    /// `max_voltage` − |voltage|/s, per module (V).
    pub voltage_margin: f64,
}

impl Indicators {
    /// The indicators of `y` at `voltage` for the limits in `p`.
    #[inline]
    pub fn of(p: &Parameters, y: &Outputs, voltage: f64) -> Self {
        Self::at(p, y.wire_temperature, y.stress, voltage)
    }

    /// The indicators at wire temperature `temperature` (K) and stress
    /// `stress` (Pa), the state limits' only arguments (what Model
    /// Exchange evaluates without the rest of the outputs).
    pub fn at(p: &Parameters, temperature: f64, stress: f64, voltage: f64) -> Self {
        Self {
            yield_margin: p.yield_stress - stress,
            temperature_margin: p.max_wire_temperature - temperature,
            stress,
            voltage_margin: p.max_voltage - p.module_voltage(voltage).abs(),
        }
    }

    /// The margins of the state limits, in the order of
    /// [`Limit::STATE`]: yield − σ, T_max − T, σ.
    pub fn state_margins(&self) -> [f64; 3] {
        [self.yield_margin, self.temperature_margin, self.stress]
    }

    /// The limits crossed (an indicator below zero). NaN counts as crossed,
    /// so a non-finite state is never inside the envelope.
    #[inline]
    pub fn crossed(&self) -> LimitSet {
        let pairs = [
            (Limit::Yield, self.yield_margin),
            (Limit::Overheat, self.temperature_margin),
            (Limit::Slack, self.stress),
            (Limit::Voltage, self.voltage_margin),
        ];
        pairs
            .iter()
            .filter(|(_, v)| !(*v >= 0.0))
            .fold(LimitSet::NONE, |s, (l, _)| s.with(*l))
    }
}

/// Whether |voltage| is above `max_voltage` (NaN counts as above).
pub fn voltage_exceeded(p: &Parameters, voltage: f64) -> bool {
    !(p.max_voltage - p.module_voltage(voltage).abs() >= 0.0)
}

/// The limits `y` (at `voltage`) crosses for the limits in `p`.
// inline (with Indicators::of, crossed): the FMU checks every step.
#[inline]
pub fn check(p: &Parameters, y: &Outputs, voltage: f64) -> LimitSet {
    Indicators::of(p, y, voltage).crossed()
}

/// What the crossing of `limit` means, with the value and the limit, e.g.
/// "the wire stress 352.1 MPa is beyond yield_stress = 345 MPa: ...". The
/// value gets the decimals that show how it differs from the limit
/// (473.2 K, not "473.1 K is above 473.15 K").
pub fn describe(limit: Limit, p: &Parameters, y: &Outputs, voltage: f64) -> String {
    match limit {
        Limit::Yield => {
            let (value, bound) = (y.stress / 1e6, p.yield_stress / 1e6);
            let d = decimals(value, bound);
            format!(
                "the wire stress {value:.d$} MPa is beyond yield_stress = {bound} MPa: the wire \
                 would deform plastically, which the model does not describe"
            )
        }
        Limit::Overheat => {
            let (value, bound) = (y.wire_temperature, p.max_wire_temperature);
            let d = decimals(value, bound);
            format!(
                "the wire temperature {value:.d$} K ({:.d$} degC) is above max_wire_temperature \
                 = {bound} K ({} degC)",
                value - KELVIN_OFFSET,
                round_to(bound - KELVIN_OFFSET, 9)
            )
        }
        Limit::Slack => format!(
            "the wire stress {:.1} MPa is below zero: a wire cannot push (the load pushes \
             the arm harder than the spring preload); the model has no slack wire",
            y.stress / 1e6
        ),
        Limit::Voltage => format!(
            "{} is above max_voltage = {} V, the limit of the model's validity",
            voltage_phrase(p, voltage),
            p.max_voltage
        ),
    }
}

/// "|voltage| = V V" and, for modules in series, the voltage per module.
pub fn voltage_phrase(p: &Parameters, voltage: f64) -> String {
    if p.modules_in_series == 1 {
        format!("|voltage| = {} V", voltage.abs())
    } else {
        format!(
            "|voltage| = {} V across {} modules in series, {} V per module,",
            voltage.abs(),
            p.modules_in_series,
            p.module_voltage(voltage).abs()
        )
    }
}

/// The decimals (1 to 9, at least as many as the limit has) at which
/// `value` prints differently from `limit` and on the same side of it
/// (rounding must not make a value above a limit read as equal to it or
/// below it).
pub fn decimals(value: f64, limit: f64) -> usize {
    let own = limit.to_string().split('.').nth(1).map_or(0, str::len);
    (own.clamp(1, 9)..=9)
        .find(|&d| {
            let shown: f64 = format!("{value:.d$}").parse().unwrap_or(value);
            (shown - limit).signum() == (value - limit).signum() && shown != limit
        })
        .unwrap_or(9)
}

/// `x` rounded to `d` decimals, trailing zeros dropped ("200" for
/// 473.15 − 273.15 = 199.99999999999997).
fn round_to(x: f64, d: usize) -> f64 {
    format!("{x:.d$}").parse().unwrap_or(x)
}
