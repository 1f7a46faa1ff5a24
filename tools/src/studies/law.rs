//! `--constitutive-law` of `sweep` and `hierarchy`: which form of the
//! constitutive law every parameter set of a study runs (the model's fixed
//! Integer parameter `constitutive_law`).

use sma_model::params::ConstitutiveLaw;

/// The option's values, as `sma-actuator simulate --param constitutive_law=1|2`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LawOption {
    /// constitutive_law = 1, the default: σ = E(ξ) ε_e + θ_T (T − T0),
    /// integrated in rate form; closed cycles close.
    #[default]
    #[value(name = "integrated")]
    Integrated,
    /// constitutive_law = 2: eq (2) as the paper prints it (the figures of
    /// version 0.1); the cold state creeps a little with every cycle.
    #[value(name = "paper_rate")]
    PaperRate,
}

impl From<LawOption> for ConstitutiveLaw {
    fn from(law: LawOption) -> Self {
        match law {
            LawOption::Integrated => ConstitutiveLaw::Integrated,
            LawOption::PaperRate => ConstitutiveLaw::PaperRate,
        }
    }
}

/// The law as the studies' headers print it: `integrated (constitutive_law = 1)`.
pub fn describe(law: ConstitutiveLaw) -> String {
    format!("{} (constitutive_law = {})", law.name(), law.code())
}
