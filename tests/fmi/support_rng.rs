//! The fuzzers' SplitMix64 (tests/support/rng.rs: `rand_xoshiro`'s, seeded
//! with the seed as its state) gives the reference C implementation's
//! stream at the fuzzers' seeds: the recorded sequence numbers of the
//! fuzzers depend on it. (The studies' sampling draws the same generator,
//! `sma_actuator_tools::studies::sampling`, whose own tests pin seed 0 too
//! and the sweep's seed.)

use crate::support::rng::{seeded, Rng as _};

fn first(seed: u64) -> [u64; 3] {
    let mut r = seeded(seed);
    [r.next_u64(), r.next_u64(), r.next_u64()]
}

#[test]
fn the_fuzzers_draw_the_studies_stream() {
    assert_eq!(
        first(0),
        [
            0xE220_A839_7B1D_CDAF,
            0x6E78_9E6A_A1B9_65F4,
            0x06C4_5D18_8009_454F
        ]
    );
    // The seeds of tests/hardening_sequences/ and tests/hardening/state.rs.
    assert_eq!(
        first(0x5eed),
        [
            0x09F1_FD9D_03F0_A9B4,
            0x5532_7416_1BBF_8475,
            0x5D5B_CA46_96B3_43B3
        ]
    );
    assert_eq!(
        first(0x5eed_0005),
        [
            0x7060_FF71_0DF8_D712,
            0x0BBF_5CB9_7CC9_09B5,
            0xFE0E_E17C_9A99_BEA6
        ]
    );
}
