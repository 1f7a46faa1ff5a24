//! `sma-actuator hierarchy --fit-paper`: the branch tables nearest the
//! paper's N = 5 ratios (see [`super::hierarchy_fit`]), ranked under one
//! parameter set and shown under both (Table 1 and the measured resistance),
//! both under the study's constitutive law.

use super::evaluate::evaluate;
use super::evaluate::Evaluation;
use super::files::{number, write_csv};
use super::hierarchy::HierarchyStudy;
use super::hierarchy_fit::with_upper;
use super::hierarchy_fit::{
    candidate, fit, force_ratio_uncertainty, stroke_ratio_uncertainty, Candidate, FitSpace,
    PAPER_FORCE_RATIO, PAPER_STROKE_RATIO,
};
use super::law::describe;
use sma_model::params::{ConstitutiveLaw, PRESETS};
use sma_model::protocol::Protocol;
use sma_model::Parameters;
use std::path::PathBuf;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Options of the fit (used with `--fit-paper`).
#[derive(clap::Args, Debug, Clone, PartialEq)]
pub struct FitArgs {
    /// Search the upper branch tables for the paper's N = 5 ratios instead
    /// of running one table.
    #[arg(long)]
    pub fit_paper: bool,
    /// Inclusive range LO,HI of every upper n_k searched.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "2,6",
        value_name = "LO,HI"
    )]
    pub fit_branches: Vec<u32>,
    /// Upper pennation angles searched (deg), one for all upper levels.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "40",
        value_name = "DEG[,DEG..]"
    )]
    pub fit_angles_deg: Vec<f64>,
    /// Shortest wire allowed (mm).
    #[arg(long, default_value_t = 1.0, value_name = "MM")]
    pub fit_min_wire_mm: f64,
    /// How many of the best tables to print.
    #[arg(long, default_value_t = 5, value_name = "K")]
    pub fit_show: usize,
    /// Parameter set the tables are ranked under (the other is shown beside).
    #[arg(long, default_value = "table1", value_name = "NAME")]
    pub fit_preset: String,
    /// Where to write every ranked table.
    #[arg(long, default_value = "out/hierarchy_fit.csv", value_name = "PATH")]
    pub fit_csv: PathBuf,
}

impl Default for FitArgs {
    /// The command line's defaults (fit off), from the declarations above.
    fn default() -> Self {
        crate::options::declared_defaults()
    }
}

impl FitArgs {
    /// The search space these options describe.
    pub fn space(&self) -> Result<FitSpace, String> {
        let (lo, hi) = match self.fit_branches[..] {
            [lo, hi] if 1 <= lo && lo <= hi && hi <= 12 => (lo, hi),
            _ => return Err("--fit-branches takes LO,HI with 1 <= LO <= HI <= 12".into()),
        };
        let ok = |a: &f64| *a > 0.0 && *a < 90.0;
        if self.fit_angles_deg.is_empty() || !self.fit_angles_deg.iter().all(ok) {
            return Err("--fit-angles-deg: every angle must lie in (0, 90) deg".into());
        }
        if !(self.fit_min_wire_mm >= 0.0) {
            return Err("--fit-min-wire-mm must be >= 0".into());
        }
        Ok(FitSpace {
            branches: (lo, hi),
            angles: self.fit_angles_deg.iter().map(|a| a * DEG).collect(),
            min_wire_length: self.fit_min_wire_mm * 1e-3,
        })
    }
}

/// The named preset under `law`.
fn preset(name: &str, law: ConstitutiveLaw) -> Result<Parameters, String> {
    let mut p = Parameters::preset(name).ok_or_else(|| {
        format!(
            "--fit-preset: unknown preset `{name}`; known presets: {}",
            PRESETS.join(", ")
        )
    })?;
    p.constitutive_law = law.code();
    Ok(p)
}

/// The same study on the other parameter set (materials, resistance),
/// under the same law.
fn other_set(
    study: &HierarchyStudy,
    ranked_under: &str,
) -> Result<(&'static str, HierarchyStudy), String> {
    let name = PRESETS
        .iter()
        .find(|&&p| p != ranked_under)
        .copied()
        .unwrap_or("table1");
    Ok((
        name,
        HierarchyStudy {
            base: preset(name, study.base.law())?,
            ..study.clone()
        },
    ))
}

/// The two studies of a fit: `study` on the preset `ranked_under`, and on
/// the other preset (with its name), shown beside. Both keep `study`'s
/// geometry and its law (`study.base.constitutive_law`); only the preset's
/// material and resistance data replace its base.
pub fn fit_sets(
    study: &HierarchyStudy,
    ranked_under: &str,
) -> Result<(HierarchyStudy, (&'static str, HierarchyStudy)), String> {
    let ranked = HierarchyStudy {
        base: preset(ranked_under, study.base.law())?,
        ..study.clone()
    };
    let other = other_set(&ranked, ranked_under)?;
    Ok((ranked, other))
}

/// Runs the fit, prints the best tables under both sets, writes the CSV.
/// Both sets run under `study`'s law (`study.base.constitutive_law`).
pub fn run_fit_command(
    study: &HierarchyStudy,
    fit_args: &FitArgs,
    protocol: &Protocol,
    rtol: f64,
) -> Result<(), String> {
    let space = fit_args.space()?;
    let (study, (other, other_study)) = fit_sets(study, &fit_args.fit_preset)?;
    let (n1, ranked) = fit(&study, &space, protocol, rtol);
    if !n1.status.is_ok() {
        return Err(format!("the N = 1 actuator did not run: {}", n1.status));
    }
    print_header(
        &space,
        study.total_wire_length,
        &fit_args.fit_preset,
        study.base.law(),
        &n1,
        ranked.len(),
    );
    let other_n1 = evaluate(&other_study.parameters(1), protocol, rtol);
    println!(
        "shown beside: {other} (N = 1: {:.1} N, {:.1} um)",
        other_n1.peaks.force,
        other_n1.peaks.stroke * 1e6
    );
    println!();
    let set = |name: &str| format!("{name}: F5 [N] / x5 [um] / F ratio / x ratio / distance");
    println!(
        "{:>4} {:>10} {:>6} {:>6} {:>8}  {:<58} {}",
        "rank",
        "n_2..n_5",
        "alpha",
        "wires",
        "l1 [mm]",
        set(&fit_args.fit_preset),
        set(other)
    );
    for (rank, c) in ranked.iter().take(fit_args.fit_show).enumerate() {
        let o = candidate(&other_study, c.upper, &other_n1, protocol, rtol);
        print_candidate(rank + 1, c, &o, &study);
    }
    println!();
    let rows: Vec<Vec<String>> = ranked.iter().enumerate().map(csv_row).collect();
    write_csv(&fit_args.fit_csv, &HEADER, &rows)?;
    println!("wrote {}", fit_args.fit_csv.display());
    Ok(())
}

fn print_header(
    space: &FitSpace,
    wire: f64,
    preset: &str,
    law: ConstitutiveLaw,
    n1: &Evaluation,
    count: usize,
) {
    println!(
        "hierarchy fit: upper n_k in {}..={} (non-increasing; only their product and the angles matter), \
         upper angles {:?} deg, wires >= {} mm, {wire} m of wire, same current and pre-stress",
        space.branches.0,
        space.branches.1,
        space.angles.iter().map(|a| (a / DEG * 1e9).round() / 1e9).collect::<Vec<_>>(),
        space.min_wire_length * 1e3,
    );
    println!(
        "target: N = 5 over N = 1, force x{PAPER_FORCE_RATIO:.1} (+-{:.2} %), stroke x{PAPER_STROKE_RATIO:.4} (+-{:.0} %); \
         distance = hypot(ln(rF/{PAPER_FORCE_RATIO:.1})/uF, ln(rx/{PAPER_STROKE_RATIO:.4})/ux)",
        force_ratio_uncertainty() * 100.0,
        stroke_ratio_uncertainty() * 100.0,
    );
    println!(
        "ranked under {preset} (N = 1: {:.1} N, {:.1} um); {count} candidates (table x angle) within the bounds ran ok",
        n1.peaks.force,
        n1.peaks.stroke * 1e6,
    );
    println!("constitutive law (both sets): {}", describe(law));
    println!();
}

fn print_candidate(rank: usize, c: &Candidate, o: &Candidate, study: &HierarchyStudy) {
    let p = with_upper(study, c.upper).parameters(5);
    println!(
        "{:>4} {:>10} {:>6.1} {:>6} {:>8.3}  {:<58} {}",
        rank,
        table(c),
        c.upper[0].1 / DEG,
        p.wire_count(),
        c.wire_length * 1e3,
        figures(c),
        figures(o),
    );
}

fn figures(c: &Candidate) -> String {
    format!(
        "{:.1} / {:.3} / {:.2} / {:.5} / {:.2}",
        c.n5.peaks.force,
        c.n5.peaks.stroke * 1e6,
        c.force_ratio,
        c.stroke_ratio,
        c.distance
    )
}

fn table(c: &Candidate) -> String {
    c.upper
        .iter()
        .map(|u| u.0.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

const HEADER: [&str; 12] = [
    "rank",
    "n2",
    "n3",
    "n4",
    "n5",
    "upper_angle_deg",
    "l1_mm",
    "peak_force_N5_N",
    "peak_stroke_N5_um",
    "force_ratio",
    "stroke_ratio",
    "distance",
];

fn csv_row((i, c): (usize, &Candidate)) -> Vec<String> {
    let mut row = vec![(i + 1).to_string()];
    row.extend(c.upper.iter().map(|u| u.0.to_string()));
    row.extend([
        number(c.upper[0].1 / DEG),
        number(c.wire_length * 1e3),
        number(c.n5.peaks.force),
        number(c.n5.peaks.stroke * 1e6),
        number(c.force_ratio),
        number(c.stroke_ratio),
        number(c.distance),
    ]);
    row
}
