//! `sma-actuator sweep`: the sensitivity sweep of Fig. 6 — the sample
//! count and how each one ended, Spearman's ρ of each factor with the peak
//! force beside the paper's findings, all samples as CSV, the tornado plot
//! and the four design maps as PNG.

use super::files::{number, write_csv};
use super::law::{describe, LawOption};
use super::maps::{DesignMap, PAIRS};
use super::plots::{heat_map, tornado, Bar};
use super::sampling::Design;
use super::sweep::{
    correlations_over, run_sweep, Sample, SweepConfig, SweepSample, FACTORS, FACTOR_COUNT,
};
use crate::options;
use indicatif::{ProgressBar, ProgressStyle};
use sma_model::KELVIN_OFFSET;
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What the paper's Fig. 6a says of each factor, in [`FACTORS`] order.
const PAPER_FINDINGS: [&str; FACTOR_COUNT] = [
    "+ the sole positive",
    "- the most inverse",
    "- inverse",
    "- inverse",
    "- strong inverse",
    "- inverse",
];

/// Options of `sweep`; the defaults are the paper's 2500 samples.
#[derive(clap::Args, Debug, Clone)]
pub struct SweepArgs {
    /// Number of samples.
    #[arg(
        long,
        default_value_t = SweepConfig::default().samples,
        value_name = "N",
        allow_negative_numbers = true
    )]
    pub samples: usize,
    /// Seed of the sampling: the same seed gives the same samples and results.
    #[arg(long, default_value_t = SweepConfig::default().seed, value_name = "U64")]
    pub seed: u64,
    /// Latin hypercube (lhs) or independent uniform sampling.
    #[arg(long, value_enum, default_value_t = Design::Lhs)]
    pub design: Design,
    /// Relative (and absolute) tolerance of the integrator.
    #[arg(
        long,
        default_value_t = SweepConfig::default().rtol,
        value_name = "R",
        allow_negative_numbers = true
    )]
    pub relative_tolerance: f64,
    /// Output step the peaks are sampled on (s).
    #[arg(
        long,
        default_value_t = SweepConfig::default().output_step,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub output_step: f64,
    /// Worker threads (0: one per core). The results do not depend on it.
    #[arg(
        long,
        default_value_t = 0,
        value_name = "N",
        allow_negative_numbers = true
    )]
    pub threads: usize,
    /// Hold the spring preload K_x x0 (49.64 N) instead of x0 (85 mm) as K_x varies.
    #[arg(long)]
    pub hold_preload: bool,
    /// The form of the constitutive law every sample runs.
    #[arg(long, value_enum, default_value_t = LawOption::Integrated, value_name = "LAW")]
    pub constitutive_law: LawOption,
    /// Folder for sweep.csv, sweep_tornado.png and sweep_map_*.png.
    #[arg(long, default_value = "out", value_name = "DIR")]
    pub out_dir: PathBuf,
}

impl SweepArgs {
    /// The sweep these options describe; a bad option is refused by name,
    /// rule and value (`--seed` and `--threads` take any value: 0 threads
    /// is one per core).
    pub fn config(&self) -> Result<SweepConfig, String> {
        // Spearman's rho needs two samples at least.
        options::at_least("--samples", self.samples, 2)?;
        options::tolerance("--relative-tolerance", self.relative_tolerance)?;
        options::positive_at_most("--output-step", self.output_step, 1.0, "s")?;
        Ok(SweepConfig {
            samples: self.samples,
            seed: self.seed,
            design: self.design,
            rtol: self.relative_tolerance,
            output_step: self.output_step,
            hold_preload: self.hold_preload,
            law: self.constitutive_law.into(),
        })
    }
}

/// Runs the command.
pub fn run_sweep_command(args: &SweepArgs) -> Result<(), String> {
    let config = args.config()?;
    let started = Instant::now();
    let samples = run_in_pool(&config, args.threads)?;
    let wall = started.elapsed().as_secs_f64();
    print_header(&config, &samples, wall);
    let all = correlations_over(&samples, Sample::finished);
    let valid = correlations_over(&samples, Sample::valid);
    let count = |keep: fn(&SweepSample) -> bool| samples.iter().filter(|s| keep(s)).count();
    print_correlations(
        (&all, count(Sample::finished)),
        (&valid, count(Sample::valid)),
    );
    write_outputs(&args.out_dir, &config, &samples, &all)
}

/// Runs the sweep on a pool of `threads` workers (0: rayon's default, one
/// per core), with a progress bar only when stderr is a terminal.
fn run_in_pool(config: &SweepConfig, threads: usize) -> Result<Vec<SweepSample>, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start the worker threads: {e}"))?;
    let bar = progress_bar(config.samples as u64);
    let samples = pool.install(|| run_sweep(config, || bar.inc(1)));
    bar.finish_and_clear();
    Ok(samples)
}

fn progress_bar(len: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    let style = ProgressStyle::with_template("sweep {bar:40} {pos}/{len} samples, eta {eta}")
        .expect("the template is valid");
    bar.set_style(style);
    bar
}

fn print_header(config: &SweepConfig, samples: &[SweepSample], wall: f64) {
    println!(
        "sensitivity sweep: {} {} samples, seed {}, rtol {:e}, peaks over the paper's \
         two-cycle protocol sampled on a {} s grid; {:.2} s wall time on {} threads",
        samples.len(),
        match config.design {
            Design::Lhs => "Latin-hypercube",
            Design::Uniform => "uniform",
        },
        config.seed,
        config.rtol,
        config.output_step,
        wall,
        rayon::current_num_threads(),
    );
    let x0 = if config.hold_preload {
        "K_x x0 = 49.64 N held"
    } else {
        "x0 = 85 mm"
    };
    println!("constitutive law: {}", describe(config.law));
    println!("ranges (all else Table 1, {x0}):");
    for f in &FACTORS {
        // Rounded to 1e-9: 60° comes back from radians as 59.99999999999999.
        let show = |v: f64| (f.show(v) * 1e9).round() / 1e9;
        println!(
            "  {:<6} {} .. {} {}",
            f.symbol,
            show(f.lo),
            show(f.hi),
            f.unit
        );
    }
    let mut tally: BTreeMap<&str, usize> = BTreeMap::new();
    for s in samples {
        *tally.entry(s.evaluation.status.kind()).or_default() += 1;
    }
    let counts: Vec<String> = tally.iter().map(|(k, n)| format!("{k}: {n}")).collect();
    println!(
        "outcomes: {} (the validity limits of physics::limits at Table 1's values: overheating \
         = wire above {} °C, beyond yield = stress above {} MPa; failed samples are left out of \
         the correlations)",
        counts.join(", "),
        super::OVERHEAT_LIMIT - KELVIN_OFFSET,
        sma_model::Parameters::table1().yield_stress / 1e6
    );
}

/// Spearman's ρ over all finished samples (the paper's way: every sample
/// with a peak force) and over the valid ones (within every limit), each
/// with its number of samples; a ρ within its 95 % interval of zero has
/// no sign to agree with ("≈ 0").
fn print_correlations(
    (all, n_all): (&[Option<f64>; FACTOR_COUNT], usize),
    (valid, n_valid): (&[Option<f64>; FACTOR_COUNT], usize),
) {
    println!();
    println!(
        "{:<8} {:>10} {:>10}  {:<22} sign agrees (all, valid)",
        "factor", "rho all", "rho valid", "paper (Fig. 6a)"
    );
    let show = |r: &Option<f64>| r.map_or("undefined".into(), |r| format!("{r:+.3}"));
    for (((f, a), v), paper) in FACTORS.iter().zip(all).zip(valid).zip(PAPER_FINDINGS) {
        println!(
            "{:<8} {:>10} {:>10}  {:<22} {}, {}",
            f.symbol,
            show(a),
            show(v),
            paper,
            sign_agrees(*a, n_all, f.paper_sign),
            sign_agrees(*v, n_valid, f.paper_sign)
        );
    }
    println!("(≈ 0: |rho| below 1.96/sqrt(n - 1), zero within its 95 % interval)");
    println!();
}

/// "yes"/"no" for the sign of `rho` over `n` samples against the paper's,
/// "≈ 0" when |ρ| < 1.96/√(n − 1) (Spearman's ρ of independent samples has
/// a standard error of about 1/√(n − 1)), "-" when undefined.
pub fn sign_agrees(rho: Option<f64>, n: usize, paper_sign: f64) -> &'static str {
    match rho {
        None => "-",
        Some(r) if n < 3 || r.abs() < 1.96 / ((n - 1) as f64).sqrt() => "≈ 0",
        Some(r) => yes_no(r.signum() == paper_sign),
    }
}

fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

fn write_outputs(
    dir: &Path,
    config: &SweepConfig,
    samples: &[SweepSample],
    rho: &[Option<f64>; FACTOR_COUNT],
) -> Result<(), String> {
    let csv = dir.join("sweep.csv");
    let rows: Vec<Vec<String>> = samples.iter().enumerate().map(csv_row).collect();
    write_csv(&csv, &HEADER, &rows)?;
    println!("wrote {}", csv.display());
    write_failures(&dir.join("sweep_failures.txt"), samples)?;
    let bars: Vec<Bar> = FACTORS
        .iter()
        .zip(rho)
        .filter_map(|(f, r)| {
            r.map(|value| Bar {
                label: format!("{} ({})", f.symbol, f.unit),
                value,
            })
        })
        .collect();
    let path = dir.join("sweep_tornado.png");
    let title = format!(
        "Peak force sensitivity ({} finished samples, {} law)",
        samples.iter().filter(|s| Sample::finished(s)).count(),
        config.law.name()
    );
    tornado(&path, &title, &bars)?;
    println!("wrote {}", path.display());
    for (x, y, stem) in PAIRS {
        let path = dir.join(format!("sweep_map_{stem}.png"));
        let title = format!(
            "Mean peak force over {} x {} ({} law)",
            FACTORS[x].symbol,
            FACTORS[y].symbol,
            config.law.name()
        );
        heat_map(&path, &title, &DesignMap::of(samples, x, y))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The CSV columns: the factors in display units, then the run's figures.
const HEADER: [&str; 12] = [
    "sample",
    "voltage_V",
    "wire_length_mm",
    "pennation_angle_deg",
    "spring_stiffness_N_per_m",
    "branches",
    "convection_coefficient_W_per_m2K",
    "peak_force_N",
    "peak_stroke_um",
    "peak_temperature_degC",
    "status_code",
    "peak_stress_MPa",
];

fn csv_row((i, s): (usize, &SweepSample)) -> Vec<String> {
    let k = &s.evaluation.peaks;
    let mut row = vec![i.to_string()];
    row.extend(
        FACTORS
            .iter()
            .zip(&s.values)
            .map(|(f, &v)| number(f.show(v))),
    );
    row.extend([
        number(k.force),
        number(k.stroke * 1e6),
        number(k.temperature - KELVIN_OFFSET),
        s.evaluation.status.code().to_string(),
        number(k.stress / 1e6),
    ]);
    row
}

/// The reason of every sample that did not finish ok, one line each: the CSV
/// carries only the numeric `status_code` (0 ok, 1 overheating, 2 failed,
/// 3 beyond yield).
fn write_failures(path: &Path, samples: &[SweepSample]) -> Result<(), String> {
    let header = "# samples that are not ok: failed (the run stopped) or finished outside the \
                  validity limits (overheating, beyond yield); sample index: status\n";
    let text: String = std::iter::once(header.to_string())
        .chain(
            samples
                .iter()
                .enumerate()
                .filter(|(_, s)| !s.evaluation.status.is_ok())
                .map(|(i, s)| format!("{i}: {}\n", s.evaluation.status)),
        )
        .collect();
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}
