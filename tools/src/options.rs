//! Checks of the command line's numeric options, so that a bad value is
//! refused with the option, the rule and the value it broke, before any
//! model code sees it (the model's own checks know no option names).

use radau5::float::positive_finite;
use std::fmt::Display;

/// `value` must be finite.
pub fn finite(option: &str, value: f64) -> Result<(), String> {
    check(option, value.is_finite(), "must be finite", value)
}

/// `value` must be > 0 and finite.
pub fn positive(option: &str, value: f64) -> Result<(), String> {
    check(
        option,
        positive_finite(value),
        "must be > 0 and finite",
        value,
    )
}

/// `value` must be ≥ 0 and finite.
pub fn non_negative(option: &str, value: f64) -> Result<(), String> {
    let ok = value >= 0.0 && value.is_finite();
    check(option, ok, "must be >= 0 and finite", value)
}

/// A count that must be at least `min`.
pub fn at_least<T: PartialOrd + Display>(option: &str, value: T, min: T) -> Result<(), String> {
    let rule = format!("must be >= {min}");
    check(option, value >= min, &rule, value)
}

/// `value` must lie strictly between `lo` and `hi` (a fraction, say).
pub fn between(option: &str, value: f64, lo: f64, hi: f64) -> Result<(), String> {
    let ok = value > lo && value < hi;
    check(
        option,
        ok,
        &format!("must lie strictly between {lo} and {hi}"),
        value,
    )
}

/// `value` must lie in [`lo`, `hi`] (a fraction, say).
pub fn within(option: &str, value: f64, lo: f64, hi: f64) -> Result<(), String> {
    let ok = (lo..=hi).contains(&value);
    check(option, ok, &format!("must lie in [{lo}, {hi}]"), value)
}

/// `value` must be > 0 and at most `max` (in `unit`).
pub fn positive_at_most(option: &str, value: f64, max: f64, unit: &str) -> Result<(), String> {
    let ok = value > 0.0 && value <= max;
    check(option, ok, &format!("must lie in (0, {max}] {unit}"), value)
}

/// An angle in degrees strictly between 0 and 90 (a pennation angle).
pub fn acute_deg(option: &str, value: f64) -> Result<(), String> {
    let ok = value > 0.0 && value < 90.0;
    check(
        option,
        ok,
        "must lie strictly between 0 and 90 (degrees)",
        value,
    )
}

/// A relative tolerance within the FMU's `relative_tolerance` range
/// ([`sma_actuator::fmi2::TOLERANCE_RANGE`]).
pub fn tolerance(option: &str, value: f64) -> Result<(), String> {
    let (lo, hi) = sma_actuator::fmi2::TOLERANCE_RANGE;
    let ok = (lo..=hi).contains(&value);
    check(option, ok, &format!("must lie in [{lo:e}, {hi:e}]"), value)
}

/// `value` must not exceed `limit`, the value of option `other`.
pub fn at_most(option: &str, value: f64, other: &str, limit: f64) -> Result<(), String> {
    let rule = format!("must be at most {other} ({limit})");
    check(option, value <= limit, &rule, value)
}

fn check(option: &str, ok: bool, rule: &str, value: impl Display) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(format!("{option} {rule}, got {value}"))
    }
}

/// A group of options with the defaults its clap declarations give (an
/// empty command line), so a `Default` needs no second copy of them.
pub fn declared_defaults<T: clap::Args + clap::FromArgMatches>() -> T {
    let command = T::augment_args(clap::Command::new("defaults"));
    let matches = command.get_matches_from(["defaults"]);
    T::from_arg_matches(&matches).expect("the declared defaults parse")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_option_rule_and_value() {
        assert_eq!(
            positive("--output-step", 0.0).unwrap_err(),
            "--output-step must be > 0 and finite, got 0"
        );
        assert_eq!(
            at_least("--cycles", 0, 1).unwrap_err(),
            "--cycles must be >= 1, got 0"
        );
        assert!(positive("--x", f64::NAN).is_err());
        assert!(non_negative("--x", 0.0).is_ok());
        assert!(acute_deg("--a", 90.0).is_err());
        assert!(at_most("--a", 2.0, "--b", 1.0)
            .unwrap_err()
            .contains("--b (1)"));
        assert!(finite("--v", -7.0).is_ok());
        assert_eq!(
            at_least("--samples", 1usize, 2).unwrap_err(),
            "--samples must be >= 2, got 1"
        );
        assert_eq!(
            between("--duty-cycles", 1.0, 0.0, 1.0).unwrap_err(),
            "--duty-cycles must lie strictly between 0 and 1, got 1"
        );
        assert!(between("--d", 0.5, 0.0, 1.0).is_ok());
        assert_eq!(
            positive_at_most("--output-step", 2.0, 1.0, "s").unwrap_err(),
            "--output-step must lie in (0, 1] s, got 2"
        );
        assert!(positive_at_most("--s", 1.0, 1.0, "s").is_ok());
        assert!(positive_at_most("--s", f64::NAN, 1.0, "s").is_err());
    }
}
