//! Seeded, reproducible sampling of a unit hypercube: a SplitMix64 generator
//! (a dozen lines instead of a dependency whose stream could change between
//! versions), Latin hypercube and plain uniform designs.

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny 64-bit generator that
/// passes BigCrush; plenty for design-of-experiments sampling.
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

    /// A uniform number in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform integer in 0..n (n ≥ 1), without modulo bias (Lemire's
    /// multiply-and-reject).
    pub fn below(&mut self, n: u64) -> u64 {
        assert!(n > 0, "below(0) has no value to return");
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = u128::from(self.next_u64()) * u128::from(n);
            if (m as u64) >= threshold {
                return (m >> 64) as u64;
            }
        }
    }

    /// Shuffles a slice in place (Fisher–Yates).
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = self.below(i as u64 + 1) as usize;
            items.swap(i, j);
        }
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
    let mut rng = SplitMix64::new(seed);
    match design {
        Design::Uniform => (0..n)
            .map(|_| std::array::from_fn(|_| rng.next_f64()))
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
        rng.shuffle(&mut strata);
        for (point, &s) in points.iter_mut().zip(&strata) {
            point[d] = (s as f64 + rng.next_f64()) / n as f64;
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
        let mut rng = SplitMix64::new(0);
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn splitmix_gives_the_stream_the_fmu_fuzzers_copy() {
        // The same values are pinned for the FMU tests' copy of this
        // generator (tests/support_rng.rs at the workspace root).
        let first = |seed| {
            let mut r = SplitMix64::new(seed);
            [r.next_u64(), r.next_u64(), r.next_u64()]
        };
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
        let mut rng = SplitMix64::new(3);
        assert!((0..1000).all(|_| rng.below(21) < 21));
    }
}
