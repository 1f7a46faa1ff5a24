//! The sensitivity sweep of the paper's Fig. 6: six design and input
//! parameters sampled over the paper's ranges, each sample run through the
//! paper's two-cycle protocol, and the peak muscle force ranked against
//! each parameter (Spearman).

use super::correlation::spearman;
use super::evaluate::{evaluate, Evaluation};
use super::sampling::{unit_points, Design};
use rayon::prelude::*;
use sma_model::params::ConstitutiveLaw;
use sma_model::protocol::Protocol;
use sma_model::Parameters;
use std::f64::consts::PI;

/// How many parameters the sweep varies.
pub const FACTOR_COUNT: usize = 6;

/// One swept parameter: its range in SI units and how it is shown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Factor {
    /// The `Parameters::set` name, or `voltage` for the protocol's V_in.
    pub key: &'static str,
    /// Symbol in tables and plots.
    pub symbol: &'static str,
    /// Display unit, and the factor from SI to it.
    pub unit: &'static str,
    pub scale: f64,
    /// Range (SI), inclusive.
    pub lo: f64,
    pub hi: f64,
    /// Only integers (n): sampled evenly over lo..=hi.
    pub integer: bool,
    /// The sign of its correlation with the peak force in the paper's Fig. 6a.
    pub paper_sign: f64,
}

impl Factor {
    /// The value at unit coordinate u ∈ [0, 1).
    pub fn at(&self, u: f64) -> f64 {
        if self.integer {
            // lo + floor(u · count) gives each integer the same share.
            let count = self.hi - self.lo + 1.0;
            (self.lo + (u * count).floor()).min(self.hi)
        } else {
            self.lo + u * (self.hi - self.lo)
        }
    }

    /// The range binned by the design maps (integers get whole cells).
    pub fn bin_range(&self) -> (f64, f64) {
        if self.integer {
            (self.lo - 0.5, self.hi + 0.5)
        } else {
            (self.lo, self.hi)
        }
    }

    /// The value in display units.
    pub fn show(&self, si: f64) -> f64 {
        si * self.scale
    }
}

const DEG: f64 = PI / 180.0;

/// The paper's ranges (Fig. 6 caption). The range of h_T is not given
/// there; 40–100 W/(m²·K) is chosen here: Table 1's 70 ± 30, a spread of
/// about ±40 %, like that of the other continuous ranges around Table 1.
pub const FACTORS: [Factor; FACTOR_COUNT] = [
    factor("voltage", "V_in", "V", 1.0, (4.0, 10.0), 1.0),
    factor("wire_length", "l0", "mm", 1e3, (40e-3, 100e-3), -1.0),
    factor(
        "pennation_angle",
        "alpha",
        "deg",
        1.0 / DEG,
        (20.0 * DEG, 60.0 * DEG),
        -1.0,
    ),
    factor("spring_stiffness", "K_x", "N/m", 1.0, (400.0, 800.0), -1.0),
    Factor {
        integer: true,
        ..factor("branches", "n", "1", 1.0, (4.0, 24.0), -1.0)
    },
    factor(
        "convection_coefficient",
        "h_T",
        "W/m2K",
        1.0,
        (40.0, 100.0),
        -1.0,
    ),
];

const fn factor(
    key: &'static str,
    symbol: &'static str,
    unit: &'static str,
    scale: f64,
    (lo, hi): (f64, f64),
    paper_sign: f64,
) -> Factor {
    Factor {
        key,
        symbol,
        unit,
        scale,
        lo,
        hi,
        integer: false,
        paper_sign,
    }
}

/// What a sweep runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepConfig {
    pub samples: usize,
    pub seed: u64,
    pub design: Design,
    /// Integrator tolerance (relative, used as absolute too).
    pub rtol: f64,
    /// The protocol's output step (s): the grid the peaks are sampled on.
    pub output_step: f64,
    /// Hold the spring preload K_x x0 at Table 1's (584 N/m × 85 mm) instead
    /// of x0, so that a stiffer spring does not also raise the pre-stress.
    pub hold_preload: bool,
    /// The form of the constitutive law every sample runs.
    pub law: ConstitutiveLaw,
}

impl Default for SweepConfig {
    /// 2500 Latin-hypercube samples (as the paper's Fig. 6), rtol 1e-6 and a
    /// 0.1 s grid. The force, stroke and temperature peak at the end of a
    /// pulse, a switch time and so always on the grid; against a 0.01 s grid
    /// the peak force moves by about 1e-12 (median) and under 5e-7 (99th
    /// percentile), as little as rtol 1e-8 instead of 1e-6 moves it, and no
    /// sample by 0.5 % (`cargo bench --bench sweep` measures both). A run's cost is mostly per grid point, so the
    /// coarse grid is what makes the sweep fast.
    fn default() -> Self {
        Self {
            samples: 2500,
            seed: 2022,
            design: Design::Lhs,
            rtol: 1e-6,
            output_step: 0.1,
            hold_preload: false,
            law: ConstitutiveLaw::Integrated,
        }
    }
}

impl SweepConfig {
    /// The parameter set and protocol one sample runs: [`setup`] under this
    /// sweep's law, with the preload held if it says so.
    pub fn sample(&self, values: &[f64; FACTOR_COUNT]) -> (Parameters, Protocol) {
        let (mut params, protocol) = setup(values, self.output_step);
        params.constitutive_law = self.law.code();
        if self.hold_preload {
            hold_preload(&mut params);
        }
        (params, protocol)
    }
}

/// One sample: the factor values (SI, in [`FACTORS`] order) and its run.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSample {
    pub values: [f64; FACTOR_COUNT],
    pub evaluation: Evaluation,
}

/// The parameter set and protocol of one sample: Table 1 (its law, the
/// default integrated one) and the paper's protocol with the six factors
/// replaced. [`SweepConfig::sample`] adds the sweep's law and preload.
pub fn setup(values: &[f64; FACTOR_COUNT], output_step: f64) -> (Parameters, Protocol) {
    let mut params = Parameters::table1();
    let mut protocol = Protocol {
        output_step,
        ..Protocol::default()
    };
    for (f, &v) in FACTORS.iter().zip(values) {
        if f.key == "voltage" {
            protocol.voltage = v;
        } else {
            params
                .set(f.key, v)
                .expect("every factor key names a parameter");
        }
    }
    (params, protocol)
}

/// x0 = K_x,T1 x0,T1 / K_x: the spring preload of Table 1 at this K_x.
pub fn hold_preload(params: &mut Parameters) {
    let t1 = Parameters::table1();
    params.spring_predisplacement =
        t1.spring_stiffness * t1.spring_predisplacement / params.spring_stiffness;
}

/// The factor values of every sample, a pure function of the config.
pub fn design_points(config: &SweepConfig) -> Vec<[f64; FACTOR_COUNT]> {
    unit_points::<FACTOR_COUNT>(config.design, config.samples, config.seed)
        .iter()
        .map(|u| std::array::from_fn(|d| FACTORS[d].at(u[d])))
        .collect()
}

/// Runs every sample on rayon's pool; `on_done` is called once per
/// finished sample (from any thread, for a progress bar). Results are in
/// sample order and do not depend on the thread count: each sample is an
/// independent, deterministic run.
pub fn run_sweep(config: &SweepConfig, on_done: impl Fn() + Sync) -> Vec<SweepSample> {
    design_points(config)
        .into_par_iter()
        .map(|values| {
            let (params, protocol) = config.sample(&values);
            let evaluation = evaluate(&params, &protocol, config.rtol);
            on_done();
            SweepSample { values, evaluation }
        })
        .collect()
}

/// Spearman's ρ of each factor with the peak force over the samples
/// `which` selects (see [`Sample::valid`], [`Sample::finished`]), in
/// [`FACTORS`] order (`None` where undefined, e.g. fewer than two samples).
pub fn correlations_over(
    samples: &[SweepSample],
    which: fn(&SweepSample) -> bool,
) -> [Option<f64>; FACTOR_COUNT] {
    let chosen: Vec<&SweepSample> = samples.iter().filter(|s| which(s)).collect();
    let force: Vec<f64> = chosen.iter().map(|s| s.evaluation.peaks.force).collect();
    std::array::from_fn(|d| {
        let x: Vec<f64> = chosen.iter().map(|s| s.values[d]).collect();
        spearman(&x, &force)
    })
}

/// Spearman's ρ over the valid samples (finished within every limit).
pub fn correlations(samples: &[SweepSample]) -> [Option<f64>; FACTOR_COUNT] {
    correlations_over(samples, Sample::valid)
}

/// Which samples a correlation takes.
pub struct Sample;

impl Sample {
    /// Finished within every validity limit (status ok).
    pub fn valid(s: &SweepSample) -> bool {
        s.evaluation.status.is_ok()
    }

    /// Finished, whatever limit it crossed: all samples with a peak force,
    /// as the paper correlates them.
    pub fn finished(s: &SweepSample) -> bool {
        s.evaluation.status.finished()
    }
}
