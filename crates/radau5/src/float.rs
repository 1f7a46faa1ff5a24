//! Float predicates shared by every layer (it imports nothing).

/// `x > 0` and finite (so not NaN), as one integer comparison of the bits:
/// the positive finite non-zero doubles are exactly the bit patterns
/// `1 ..= f64::MAX.to_bits()`. LLVM lowers `x > 0.0 && x.is_finite()` to an
/// integer classification of some 25 instructions; in `Bipennate::close`'s
/// Newton loop that was a third of the model's cost.
#[inline(always)]
pub fn positive_finite(x: f64) -> bool {
    x.to_bits().wrapping_sub(1) < f64::MAX.to_bits()
}

#[cfg(test)]
mod tests {
    use super::positive_finite;

    #[test]
    fn positive_finite_is_greater_than_zero_and_finite() {
        let cases = [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 4.0, // subnormal
            5e-324,
            -5e-324,
            1.0,
            -1.0,
            f64::MAX,
            f64::MIN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001), // signalling NaN
        ];
        for x in cases {
            assert_eq!(
                positive_finite(x),
                x > 0.0 && x.is_finite(),
                "{x:e} ({:#x})",
                x.to_bits()
            );
        }
    }
}

/// A number as messages print it: Rust's shortest form, but in scientific
/// notation when it is huge or tiny (1e300, not 301 digits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Readable(pub f64);

impl std::fmt::Display for Readable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x != 0.0 && x.is_finite() && !(1e-6..1e9).contains(&x.abs()) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}
