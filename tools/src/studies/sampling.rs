//! Seeded, reproducible sampling of a unit hypercube: Latin hypercube and
//! plain uniform designs over SplitMix64 (Steele, Lea & Flood 2014), the
//! rust-random project's (`rand_xoshiro`: a generator's stream changes only
//! in a new minor release, said in its changelog, which the `0.8`
//! requirement does not take; the tests below pin it to the reference C
//! values all the same). The FMU's fuzzers draw the same generator. Only
//! the 64-bit words come from the crate: the mappings to floats, bounded
//! integers and permutations are the small functions here, so the samples
//! (and the sweep's figures) are a pure function of the seed.

use rand_xoshiro::rand_core::{Rng, SeedableRng};
pub use rand_xoshiro::SplitMix64;

/// The generator whose stream is fixed by `seed` (its state is the seed, as
/// in the reference C implementation).
pub fn seeded(seed: u64) -> SplitMix64 {
    SplitMix64::seed_from_u64(seed)
}

/// A uniform number in [0, 1) with 53 random bits.
pub fn next_f64(rng: &mut SplitMix64) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniform integer in 0..n (n ≥ 1), without modulo bias (Lemire's
/// multiply-and-reject).
pub fn below(rng: &mut SplitMix64, n: u64) -> u64 {
    assert!(n > 0, "below(0) has no value to return");
    let threshold = n.wrapping_neg() % n;
    loop {
        let m = u128::from(rng.next_u64()) * u128::from(n);
        if (m as u64) >= threshold {
            return (m >> 64) as u64;
        }
    }
}

/// Shuffles a slice in place (Fisher–Yates).
pub fn shuffle<T>(rng: &mut SplitMix64, items: &mut [T]) {
    for i in (1..items.len()).rev() {
        let j = below(rng, i as u64 + 1) as usize;
        items.swap(i, j);
    }
}

/// How the unit cube is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Design {
    /// Latin hypercube: each coordinate's n strata hold exactly one point.
    Lhs,
    /// Independent uniform coordinates.
    Uniform,
}

/// `n` points of the unit cube [0, 1)^D, a pure function of the seed.
pub fn unit_points<const D: usize>(design: Design, n: usize, seed: u64) -> Vec<[f64; D]> {
    let mut rng = seeded(seed);
    match design {
        Design::Uniform => (0..n)
            .map(|_| std::array::from_fn(|_| next_f64(&mut rng)))
            .collect(),
        Design::Lhs => latin_hypercube(&mut rng, n),
    }
}

/// One random permutation of the strata per coordinate, and a uniform
/// position inside each stratum.
fn latin_hypercube<const D: usize>(rng: &mut SplitMix64, n: usize) -> Vec<[f64; D]> {
    let mut points = vec![[0.0; D]; n];
    let mut strata: Vec<usize> = (0..n).collect();
    for d in 0..D {
        shuffle(rng, &mut strata);
        for (point, &s) in points.iter_mut().zip(&strata) {
            point[d] = (s as f64 + next_f64(rng)) / n as f64;
        }
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_reference_stream() {
        // First outputs of the reference C implementation for seed 0.
        let mut rng = seeded(0);
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn splitmix_gives_the_sweep_its_stream() {
        // The sweep's default seed (the figures of docs/validation.md rest on it): the
        // reference C implementation's first outputs, and the first uniform
        // coordinate they map to. (The FMU's fuzzers pin their own seeds of
        // the same generator: tests/fmi/support_rng.rs at the workspace root.)
        let mut r = seeded(2022);
        let first = [r.next_u64(), r.next_u64(), r.next_u64()];
        assert_eq!(
            first,
            [
                0x1CA5_66F0_D3B5_2143,
                0x0E68_A22D_3A4C_BDF7,
                0xDA05_E9DF_1B89_9C73
            ]
        );
        let point: Vec<[f64; 1]> = unit_points(Design::Uniform, 1, 2022);
        assert_eq!(point[0][0].to_bits(), 0.11189883594098093_f64.to_bits());
    }

    #[test]
    fn latin_hypercube_fills_every_stratum_once() {
        let n = 50;
        let points: Vec<[f64; 3]> = unit_points(Design::Lhs, n, 7);
        for d in 0..3 {
            let mut seen = vec![false; n];
            for p in &points {
                let s = (p[d] * n as f64) as usize;
                assert!(!seen[s], "stratum {s} of coordinate {d} used twice");
                seen[s] = true;
            }
        }
    }

    #[test]
    fn below_stays_in_range() {
        let mut rng = seeded(3);
        assert!((0..1000).all(|_| below(&mut rng, 21) < 21));
    }
}
