//! The fuzzers' random numbers: SplitMix64 (Steele, Lea & Flood 2014), the
//! rust-random project's (`rand_xoshiro`), the generator the studies'
//! sampling uses too (`sma-actuator-tools`, `studies::sampling`; the FMU's
//! tests cannot use the tools, which depend on the FMU). The recorded
//! fuzzing sequence numbers depend on this exact stream:
//! `tests/fmi/support_rng.rs` pins its first values.

#[allow(unused_imports)] // the trait of `next_u64`, for the suites that draw
pub use rand_xoshiro::rand_core::Rng;
use rand_xoshiro::rand_core::SeedableRng;
pub use rand_xoshiro::SplitMix64;

/// The generator whose stream is fixed by `seed` (its state is the seed, as
/// in the reference C implementation).
pub fn seeded(seed: u64) -> SplitMix64 {
    SplitMix64::seed_from_u64(seed)
}
