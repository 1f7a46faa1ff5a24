//! `sma-actuator hierarchy`: peak force and stroke of the N-level actuator
//! for N = 1…5 under the study's constraints (see [`super::hierarchy`]),
//! printed beside the paper's figures and written as CSV and PNG.

use super::files::{number, write_csv};
use super::hierarchy::{run_study, HierarchyRow, HierarchyStudy, PAPER_N1, PAPER_N5};
use super::hierarchy_fit_command::{run_fit_command, FitArgs};
use super::law::{describe, LawOption};
use super::plots::{levels_plot, LevelCurve};
use crate::options;
use plotters::chart::SeriesLabelPosition;
use sma_model::params::{ConstitutiveLaw, MAX_LEVELS};
use sma_model::protocol::Protocol;
use sma_model::KELVIN_OFFSET;
use std::path::PathBuf;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Options of `hierarchy`; the defaults are the documented study.
#[derive(clap::Args, Debug, Clone)]
pub struct HierarchyArgs {
    /// Highest hierarchy level N to run (the table has N = 1..=this).
    #[arg(long, default_value_t = MAX_LEVELS as u32, value_name = "N")]
    pub max_levels: u32,
    /// Active wire in series, the same at every N (m).
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "M",
        allow_negative_numbers = true
    )]
    pub total_wire_length: f64,
    /// n_1: wire branches of each level-1 actuator.
    #[arg(long, default_value_t = 12, value_name = "N")]
    pub level1_branches: u32,
    /// α_1: pennation angle of the wires (deg).
    #[arg(
        long,
        default_value_t = 40.0,
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub level1_angle_deg: f64,
    /// n_k of levels 2..=5: one value for all, or four comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "2",
        value_name = "N[,N..]"
    )]
    pub upper_branches: Vec<u32>,
    /// α_k of levels 2..=5 (deg): one value for all, or four comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "40",
        value_name = "DEG[,DEG..]",
        allow_negative_numbers = true
    )]
    pub upper_angle_deg: Vec<f64>,
    /// Supply voltage while a pulse is on, in V (the rest is the paper's protocol).
    #[arg(
        long,
        default_value_t = 7.0,
        value_name = "V",
        allow_negative_numbers = true
    )]
    pub voltage: f64,
    /// Output step the peaks are sampled on (s).
    #[arg(
        long,
        default_value_t = 0.01,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub output_step: f64,
    /// Relative (and absolute) tolerance of the integrator.
    #[arg(
        long,
        default_value_t = 1e-8,
        value_name = "R",
        allow_negative_numbers = true
    )]
    pub relative_tolerance: f64,
    /// The form of the constitutive law every actuator runs (with
    /// `--fit-paper`: under both parameter sets).
    #[arg(long, value_enum, default_value_t = LawOption::Integrated, value_name = "LAW")]
    pub constitutive_law: LawOption,
    /// Where to write the table.
    #[arg(long, default_value = "out/hierarchy.csv", value_name = "PATH")]
    pub csv: PathBuf,
    /// Where to write the force and stroke plot.
    #[arg(long, default_value = "out/hierarchy.png", value_name = "PATH")]
    pub plot: PathBuf,
    /// `--fit-paper` and its options: search the branch table instead.
    #[command(flatten)]
    pub fit: FitArgs,
}

impl Default for HierarchyArgs {
    /// The command line's defaults (the documented study), from the
    /// declarations above.
    fn default() -> Self {
        options::declared_defaults()
    }
}

impl HierarchyArgs {
    /// The study these options describe.
    pub fn study(&self) -> Result<HierarchyStudy, String> {
        if !(1..=MAX_LEVELS as u32).contains(&self.max_levels) {
            return Err(format!(
                "--max-levels must lie in 1..={MAX_LEVELS}, got {}",
                self.max_levels
            ));
        }
        self.check()?;
        let branches = per_level("--upper-branches", &self.upper_branches)?;
        let angles = per_level("--upper-angle-deg", &self.upper_angle_deg)?;
        let mut study = HierarchyStudy {
            total_wire_length: self.total_wire_length,
            level1: (self.level1_branches, self.level1_angle_deg * DEG),
            ..HierarchyStudy::default()
        };
        study.base.constitutive_law = ConstitutiveLaw::from(self.constitutive_law).code();
        for (k, slot) in study.upper.iter_mut().enumerate() {
            *slot = (branches[k], angles[k] * DEG);
        }
        Ok(study)
    }

    /// Refuses a bad option by name, rule and value, before a bad value
    /// can reach the study as a NaN.
    fn check(&self) -> Result<(), String> {
        options::positive("--total-wire-length", self.total_wire_length)?;
        options::at_least("--level1-branches", self.level1_branches, 1)?;
        options::acute_deg("--level1-angle-deg", self.level1_angle_deg)?;
        for &n in &self.upper_branches {
            options::at_least("--upper-branches", n, 1)?;
        }
        for &a in &self.upper_angle_deg {
            options::acute_deg("--upper-angle-deg", a)?;
        }
        options::finite("--voltage", self.voltage)?;
        options::positive("--output-step", self.output_step)?;
        let stop = Protocol::default().stop_time;
        options::at_most("--output-step", self.output_step, "the run's end", stop)?;
        options::tolerance("--relative-tolerance", self.relative_tolerance)
    }

    fn protocol(&self) -> Protocol {
        Protocol {
            voltage: self.voltage,
            output_step: self.output_step,
            ..Protocol::default()
        }
    }
}

/// One value for every upper level, or exactly one per level.
fn per_level<T: Copy>(option: &str, values: &[T]) -> Result<[T; MAX_LEVELS - 1], String> {
    match values {
        [one] => Ok([*one; MAX_LEVELS - 1]),
        v if v.len() == MAX_LEVELS - 1 => Ok(std::array::from_fn(|k| v[k])),
        _ => Err(format!("{option} takes 1 or {} values", MAX_LEVELS - 1)),
    }
}

/// Runs the command: table on stdout, CSV and PNG to the given paths.
pub fn run_hierarchy_command(args: &HierarchyArgs) -> Result<(), String> {
    let study = args.study()?;
    let protocol = args.protocol();
    protocol.validate()?;
    if args.fit.fit_paper {
        return run_fit_command(&study, &args.fit, &protocol, args.relative_tolerance);
    }
    let rows = run_study(&study, &protocol, args.max_levels, args.relative_tolerance);
    check_constraints(&rows)?;
    print_table(&rows, &protocol);
    write_csv(
        &args.csv,
        &HEADER,
        &rows.iter().map(csv_row).collect::<Vec<_>>(),
    )?;
    println!("wrote {}", args.csv.display());
    write_plot(args, &rows)?;
    println!("wrote {}", args.plot.display());
    Ok(())
}

/// What the study fixes must come out the same at every N: total wire,
/// current and pre-stress (to rounding; a violation is a bug, not a result).
pub fn check_constraints(rows: &[HierarchyRow]) -> Result<(), String> {
    let first = rows.first().ok_or("no levels were run")?;
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    for r in rows {
        let (p, q) = (&r.params, &first.params);
        let checks = [
            (
                "total wire length",
                p.total_wire_length(),
                q.total_wire_length(),
            ),
            (
                "current",
                r.evaluation.peaks.current,
                first.evaluation.peaks.current,
            ),
            ("pre-stress", p.initial_stress(), q.initial_stress()),
        ];
        for (what, a, b) in checks {
            if !same(a, b) {
                return Err(format!(
                    "N = {}: {what} {a} differs from N = 1's {b}",
                    r.levels
                ));
            }
        }
    }
    Ok(())
}

fn paper(levels: u32) -> Option<(f64, f64)> {
    match levels {
        1 => Some(PAPER_N1),
        5 => Some(PAPER_N5),
        _ => None,
    }
}

fn print_table(rows: &[HierarchyRow], protocol: &Protocol) {
    let first = &rows[0].params;
    println!(
        "hierarchy study: {} m of wire in series at every N, {} V ({} s on / {} s off, {} cycles), \
         pre-stress {:.2} MPa in every wire; peaks are maxima over all cycles on a {} s grid; \
         constitutive law {}",
        first.total_wire_length(),
        protocol.voltage,
        protocol.on_time,
        protocol.off_time,
        protocol.cycles,
        first.initial_stress() / 1e6,
        protocol.output_step,
        describe(first.law()),
    );
    println!();
    println!(
        "{:>2} {:>6} {:>9} {:>9} {:>9} {:>11} {:>13} {:>11} {:>15} {:>16}  status",
        "N",
        "wires",
        "l1 [mm]",
        "x0 [mm]",
        "I [A]",
        "peak F [N]",
        "peak dx [um]",
        "peak T [C]",
        "paper F [N]",
        "paper dx [um]"
    );
    for r in rows {
        print_row(r);
    }
    println!();
}

fn print_row(r: &HierarchyRow) {
    let (p, k) = (&r.params, &r.evaluation.peaks);
    let (paper_f, paper_x) = match paper(r.levels) {
        Some((f, x)) => (format!("{f:.0}"), format!("{:.0}", x * 1e6)),
        None => ("-".into(), "-".into()),
    };
    println!(
        "{:>2} {:>6} {:>9.3} {:>9.2} {:>9.4} {:>11.1} {:>13.3} {:>11.1} {:>15} {:>16}  {}",
        r.levels,
        p.wire_count(),
        p.wire_length * 1e3,
        p.spring_predisplacement * 1e3,
        k.current,
        k.force,
        k.stroke * 1e6,
        k.temperature - KELVIN_OFFSET,
        paper_f,
        paper_x,
        r.evaluation.status,
    );
}

/// The CSV columns; units are in the names (plain identifiers, as the
/// CLI's other CSVs).
const HEADER: [&str; 13] = [
    "levels",
    "wires",
    "total_wire_length_m",
    "l1_mm",
    "x0_mm",
    "prestress_MPa",
    "current_A",
    "peak_force_N",
    "peak_stroke_um",
    "peak_temperature_degC",
    "paper_peak_force_N",
    "paper_peak_stroke_um",
    "status_code",
];

fn csv_row(r: &HierarchyRow) -> Vec<String> {
    let (p, k) = (&r.params, &r.evaluation.peaks);
    let (paper_f, paper_x) = paper(r.levels).unwrap_or((f64::NAN, f64::NAN));
    vec![
        r.levels.to_string(),
        p.wire_count().to_string(),
        number(p.total_wire_length()),
        number(p.wire_length * 1e3),
        number(p.spring_predisplacement * 1e3),
        number(p.initial_stress() / 1e6),
        number(k.current),
        number(k.force),
        number(k.stroke * 1e6),
        number(k.temperature - KELVIN_OFFSET),
        number(paper_f),
        number(paper_x * 1e6),
        r.evaluation.status.code().to_string(),
    ]
}

fn write_plot(args: &HierarchyArgs, rows: &[HierarchyRow]) -> Result<(), String> {
    super::files::create_parent(&args.plot)?;
    let series = |f: fn(&HierarchyRow) -> f64| -> Vec<(f64, f64)> {
        let ok = rows.iter().filter(|r| r.evaluation.status.is_ok());
        ok.map(|r| (f64::from(r.levels), f(r))).collect()
    };
    let paper_points = |f: fn((f64, f64)) -> f64| -> Vec<(f64, f64)> {
        [1, 5]
            .into_iter()
            .filter(|&n| n <= args.max_levels)
            .filter_map(|n| paper(n).map(|v| (f64::from(n), f(v))))
            .collect()
    };
    let curves = [
        LevelCurve {
            title: "Peak muscle force",
            y_label: "F_m [N]",
            model: series(|r| r.evaluation.peaks.force),
            paper: paper_points(|v| v.0),
            log: false,
            legend: SeriesLabelPosition::UpperLeft,
        },
        LevelCurve {
            title: "Peak stroke",
            y_label: "dx [um] (log)",
            model: series(|r| r.evaluation.peaks.stroke * 1e6),
            paper: paper_points(|v| v.1 * 1e6),
            log: true,
            legend: SeriesLabelPosition::UpperRight,
        },
    ];
    let title = format!(
        "N-level hierarchical actuator: {} m of wire, same current and pre-stress, {} law",
        args.total_wire_length,
        rows[0].params.law().name()
    );
    levels_plot(&args.plot, &title, &curves)
}
