//! The fuzzers' random numbers: SplitMix64 (Steele, Lea & Flood 2014), the
//! same stream as the studies' generator (`sma-actuator-tools`,
//! `studies::sampling`), kept here so that the FMU's tests need nothing
//! from the tools. The recorded fuzzing sequence numbers depend on this
//! exact stream: `tests/support_rng.rs` pins its first values.

/// SplitMix64: 64 bits per call, a stream fixed by the seed.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator whose stream is fixed by `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}
