//! Argument pickers: value references, values, counts, NULL or not.

use super::*;

impl Harness<'_> {
    /// A value reference: mostly of the function's type, else any, unknown or huge.
    pub(crate) fn vr(&mut self, rng: &mut Rng, ty: &str, plausible: bool) -> u32 {
        let typed: Vec<u32> = VARIABLES
            .iter()
            .filter(|v| v.type_name == ty)
            .map(|v| v.value_reference)
            .collect();
        if plausible || rng.chance(0.7) {
            if let Some(&v) = typed.get(rng.index(typed.len().max(1))) {
                return v;
            }
        }
        match rng.below(10) {
            0..=4 => VARIABLES[rng.index(VARIABLES.len())].value_reference,
            5..=7 => loop {
                let v = rng.below(1000) as u32;
                if spec_of(v).is_none() {
                    break v;
                }
            },
            _ => rng.pick(&[u32::MAX, u32::MAX - 1, 0x8000_0000, 0x7fff_ffff]),
        }
    }

    pub(crate) fn tag_vrs(&mut self, vrs: &[u32], ty: &str) {
        for &v in vrs {
            match spec_of(v) {
                None if v >= 0x7fff_ffff => self.bad("huge value reference"),
                None => self.bad("unknown value reference"),
                Some(s) if access_type(s.type_name) != ty => {
                    self.bad("value reference of another type")
                }
                _ => {}
            }
        }
    }

    /// A Real: plausible for the variable, or one of the special values.
    pub(crate) fn real(&mut self, rng: &mut Rng, vr: u32, plausible: bool) -> f64 {
        if plausible || rng.chance(0.5) {
            return match vr {
                vr::VOLTAGE => rng.range(0.0, 10.0),
                vr::AMBIENT_TEMPERATURE => rng.range(273.0, 330.0),
                vr::LOAD_FORCE => rng.range(0.0, 20.0),
                vr::RELATIVE_TOLERANCE => 10f64.powf(rng.range(-10.0, -4.0)),
                vr::MAX_WIRE_TEMPERATURE => rng.range(300.0, 500.0),
                _ => {
                    let start = spec_of(vr)
                        .and_then(|s| s.start)
                        .and_then(|s| s.parse::<f64>().ok())
                        .unwrap_or(1.0);
                    start
                        * if plausible {
                            rng.range(0.97, 1.03)
                        } else {
                            rng.range(0.8, 1.25)
                        }
                }
            };
        }
        let random = rng.range(-1e6, 1e6);
        let v = rng.pick(&[
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001), // signalling NaN
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            5e-324,
            -5e-324,
            f64::from_bits(0x000f_ffff_ffff_ffff), // the largest denormal
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN,
            1e-300,
            random,
        ]);
        self.tag_value(v);
        v
    }

    pub(crate) fn tag_value(&mut self, v: f64) {
        if !v.is_finite() {
            self.bad("non-finite Real (NaN, ±inf)");
        } else if v != 0.0 && !v.is_normal() {
            self.bad("denormal Real");
        } else if v.abs() >= 1e300 {
            self.bad("huge Real (|x| ≥ 1e300)");
        }
    }

    pub(crate) fn integer(&mut self, rng: &mut Rng, plausible: bool) -> i32 {
        if plausible || rng.chance(0.5) {
            return 1 + rng.below(24) as i32;
        }
        let v = rng.pick(&[0, -1, i32::MIN, i32::MAX, 1_000_000, 65_536]);
        self.bad("Integer out of range");
        v
    }

    /// A list length and how the count relates to it.
    pub(crate) fn lengths(&mut self, rng: &mut Rng, plausible: bool) -> (usize, Count) {
        let len = if plausible {
            1 + rng.index(6)
        } else {
            rng.index(9)
        };
        if plausible {
            return (len, Count::Exact);
        }
        let count = match rng.below(20) {
            0..=12 => Count::Exact,
            13..=14 if len > 0 => Count::Shorter(rng.index(len)),
            15 => Count::NullFirst,
            16 => Count::NullSecond,
            17 => Count::AllNullHuge,
            18 => Count::ZeroNull,
            _ => Count::Exact,
        };
        // An array beside a NULL one is never empty: the FMU may read it
        // before it sees the NULL.
        let len = match count {
            Count::Exact | Count::ZeroNull => len,
            _ => len.max(1),
        };
        (len, count)
    }

    pub(crate) fn tag_count(&mut self, count: Count) {
        match count {
            Count::Shorter(_) => self.bad("count shorter than the arrays"),
            Count::NullFirst | Count::NullSecond => self.bad("NULL array, count > 0"),
            Count::AllNullHuge => self.bad("NULL arrays, huge count"),
            _ => {}
        }
    }
}

pub(crate) fn cp<T>(null: bool, p: *const T) -> *const T {
    if null {
        ptr::null()
    } else {
        p
    }
}

pub(crate) fn mp<T>(null: bool, p: *mut T) -> *mut T {
    if null {
        ptr::null_mut()
    } else {
        p
    }
}

pub(crate) const CANARY_F64: u64 = 0x7ff4_dead_beef_0001;
pub(crate) const CANARY_I32: i32 = 0x5a5a_5a5a;

/// How a call's count relates to its arrays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Count {
    Exact,
    /// A count below the arrays' length (legal: the rest is ignored).
    Shorter(usize),
    /// The first array NULL, count > 0.
    NullFirst,
    /// The second array NULL, count > 0.
    NullSecond,
    /// Every array NULL and a huge count.
    AllNullHuge,
    /// Count 0 and NULL arrays (legal).
    ZeroNull,
}

impl Count {
    /// The count to pass and whether the first / second array is NULL.
    pub(crate) fn apply(self, n: usize) -> (usize, bool, bool) {
        match self {
            Count::Exact => (n, false, false),
            Count::Shorter(k) => (k, false, false),
            Count::NullFirst => (n, true, false),
            Count::NullSecond => (n, false, true),
            Count::AllNullHuge => (usize::MAX, true, true),
            Count::ZeroNull => (0, true, true),
        }
    }

    pub(crate) fn describe(self) -> &'static str {
        match self {
            Count::Exact => "",
            Count::Shorter(_) => " (shorter than the arrays)",
            Count::NullFirst => " (vr NULL)",
            Count::NullSecond => " (values NULL)",
            Count::AllNullHuge => " (all NULL, huge n)",
            Count::ZeroNull => " (all NULL, n 0)",
        }
    }
}

pub(crate) fn check_reals(out: &[f64], n: usize, effect: &mut Effect, what: &str) {
    if let Some(k) = out[..n].iter().position(|v| !v.is_finite()) {
        *effect = Effect::Always(format!("{what}[{k}] = {} returned as fmi2OK", out[k]));
    }
    if out[n..].iter().any(|v| v.to_bits() != CANARY_F64) {
        *effect = Effect::Always("wrote past nvr".into());
    }
}
