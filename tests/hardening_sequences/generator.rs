//! The generator: the fuzzer's RNG and the seeded sequences of ops (which
//! function, which slot, which component, the seed of the arguments).

use crate::model::{Func, Interface, CO_SIMULATION, MODEL_EXCHANGE};
use crate::support::rng::{seeded, Rng as _, SplitMix64};

/// SplitMix64 (`rand_xoshiro`'s, the same on every machine), with the
/// helpers the fuzzer draws from. `below` is a plain modulo: the recorded
/// sequence numbers depend on this exact stream.
#[derive(Clone)]
pub(crate) struct Rng(SplitMix64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Self {
        Rng(seeded(seed))
    }
    pub(crate) fn next(&mut self) -> u64 {
        self.0.next_u64()
    }
    pub(crate) fn below(&mut self, n: u64) -> u64 {
        self.next() % n.max(1)
    }
    pub(crate) fn index(&mut self, n: usize) -> usize {
        self.below(n as u64) as usize
    }
    /// True with probability `p`.
    pub(crate) fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub(crate) fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.index(items.len())]
    }
}

/// Which component a call gets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Comp {
    /// The slot's instance (NULL if the slot is empty).
    Slot,
    Null,
    /// A zeroed heap block larger than an instance.
    ForeignZero,
    /// A heap block of random bytes larger than an instance.
    ForeignRandom,
}

/// What an op calls: one function, or the call an ordinary importer would
/// make next in the instance's state (so that sequences get deep).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum What {
    /// Any arguments, often wrong.
    Any(Func),
    /// Arguments an ordinary importer would pass.
    Plain(Func),
    Natural,
}

/// One generated call; its arguments are drawn from `seed` when it runs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Op {
    pub(crate) what: What,
    pub(crate) slot: usize,
    pub(crate) comp: Comp,
    pub(crate) seed: u64,
}

pub(crate) const SLOTS: usize = 2;
pub(crate) const MAX_STATES: usize = 6;
pub(crate) const MAX_BYTES: usize = 4;
pub(crate) const FOREIGN_WORDS: usize = 8192;

pub(crate) fn generate(interface: &Interface, rng: &mut Rng, max_len: usize) -> Vec<Op> {
    let n = 1 + rng.index(max_len);
    let mut ops = vec![Op {
        what: What::Any(Func::Instantiate),
        slot: 0,
        comp: Comp::Slot,
        seed: rng.next() | 0xf, // valid arguments (see instantiate)
    }];
    // Most sequences start as an importer would, to get deep quickly.
    if rng.chance(0.6) {
        for &f in interface.prologue {
            ops.push(Op {
                what: What::Plain(f),
                slot: 0,
                comp: Comp::Slot,
                seed: rng.next(),
            });
        }
    }
    for _ in ops.len()..n.max(ops.len()) {
        let what = if rng.chance(0.7) {
            What::Natural
        } else {
            What::Any(rng.pick(interface.funcs))
        };
        let slot = if rng.chance(0.8) { 0 } else { 1 };
        let comp = match rng.below(100) {
            0..=91 => Comp::Slot,
            92..=95 => Comp::Null,
            96..=97 => Comp::ForeignZero,
            _ => Comp::ForeignRandom,
        };
        ops.push(Op {
            what,
            slot,
            comp,
            seed: rng.next(),
        });
    }
    ops
}

/// Which interfaces the sequences drive (`SMA_FUZZ_INTERFACE`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Split {
    /// Even sequences Co-Simulation, odd ones Model Exchange (the default).
    Alternate,
    /// Co-Simulation only: sequence k is the one of the fuzzer before it
    /// learnt Model Exchange (the numbers recorded in bugs.rs).
    CoSimulation,
    ModelExchange,
}

impl Split {
    pub(crate) fn from_env() -> Self {
        match std::env::var("SMA_FUZZ_INTERFACE").as_deref() {
            Ok("cs" | "CS") => Split::CoSimulation,
            Ok("me" | "ME") => Split::ModelExchange,
            _ => Split::Alternate,
        }
    }

    /// The interface of sequence `k`.
    pub(crate) fn of(self, k: u64) -> &'static Interface {
        match self {
            Split::CoSimulation => &CO_SIMULATION,
            Split::ModelExchange => &MODEL_EXCHANGE,
            Split::Alternate if k.is_multiple_of(2) => &CO_SIMULATION,
            Split::Alternate => &MODEL_EXCHANGE,
        }
    }
}

/// Sequence `k` of the seed `base` for `interface` (the same ops stream
/// whatever the split: a CS sequence k is the same under every split).
pub(crate) fn sequence(
    interface: &'static Interface,
    base: u64,
    k: u64,
    max_len: usize,
) -> Vec<Op> {
    let mut seed = Rng::new(base ^ k.wrapping_mul(0xd1b5_4a32_d192_ed03));
    let mut rng = Rng::new(seed.next());
    generate(interface, &mut rng, max_len)
}
