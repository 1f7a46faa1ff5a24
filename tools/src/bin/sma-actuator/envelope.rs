//! `sma-actuator envelope`: the validity envelope of a design. For steady
//! voltages and for pulsed duty cycles (or a building's daily switching),
//! the peak (and final) wire stress and temperature, and when each limit
//! of physics::limits (the FMU's guard) is first crossed, over a run of
//! 300 s to a year; one table per constitutive law. The envelope
//! tables are this output.

mod run;
mod schedule;

use crate::params;
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use run::Row;
use schedule::{check_daily, clock, human, parse_clock, parse_duration, when, Schedule};
use sma_actuator_tools::options;
use sma_model::limits::Limit;
use sma_model::params::ConstitutiveLaw;
use sma_model::{Parameters, KELVIN_OFFSET};
use std::error::Error;
use std::io::IsTerminal;

/// Options of `envelope`.
#[derive(Args, Debug)]
#[command(
    after_help = "Cost, in CPU time (the rows run in parallel, one per core): the 300 s \
    table takes 0.1 s per law. A row of a 25 s duty cycle takes 2.4 s (integrated) or 1.1 s \
    (paper_rate) per simulated day, so a year of one (1.26 million cycles) takes about \
    12 min or 6 min; a steady row, or a year of --schedule building, takes about a \
    second per row. Runs of an hour or more show a progress bar on a terminal; memory \
    does not grow with --duration."
)]
pub struct EnvelopeArgs {
    /// Voltages [V] (comma-separated): held steady (`--schedule duty`) or
    /// switched daily (`--schedule building`).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "3,4,5,6,7,8,10,12,15",
        allow_negative_numbers = true
    )]
    pub voltages: Vec<f64>,
    /// What the rows run. duty: each of --voltages steady, then each of
    /// --pulse-voltages at each of --duty-cycles of --period. building: each
    /// of --voltages on for --on-for from each --on-at time, every day from
    /// 00:00 (a damper driven open morning and evening).
    #[arg(long, value_enum, default_value_t = ScheduleKind::Duty)]
    pub schedule: ScheduleKind,
    /// Voltages of the pulsed runs [V] (comma-separated; --schedule duty).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "7,10",
        allow_negative_numbers = true
    )]
    pub pulse_voltages: Vec<f64>,
    /// Duty cycles of the pulsed runs, on-time over the period
    /// (comma-separated; --schedule duty).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.2,0.4,0.6,0.8",
        allow_negative_numbers = true
    )]
    pub duty_cycles: Vec<f64>,
    /// Period of the pulsed runs (--schedule duty): seconds or a number
    /// with a unit s, min, h, d, e.g. 25 or 1h.
    #[arg(long, default_value = "25", value_name = "TIME", value_parser = parse_duration, allow_hyphen_values = true)]
    pub period: f64,
    /// Times of day the voltage goes on (--schedule building), HH:MM,
    /// comma-separated, increasing.
    #[arg(long, value_delimiter = ',', default_value = "08:00,17:00", value_name = "HH:MM", value_parser = parse_clock)]
    pub on_at: Vec<f64>,
    /// How long the voltage stays on from each --on-at time (--schedule
    /// building), e.g. 15min or 900.
    #[arg(long, default_value = "15min", value_name = "TIME", value_parser = parse_duration, allow_hyphen_values = true)]
    pub on_for: f64,
    /// Length of every run: seconds or a number with a unit s, min, h, d
    /// or y (365 d), e.g. 300, 8h, 1d, 1y. 300 s settles a steady voltage
    /// (the wire's thermal time constant is about 10 s); a day or a year
    /// shows what many cycles do (paper_rate's cold stress creeps).
    #[arg(long, default_value = "300", value_name = "TIME", value_parser = parse_duration, allow_hyphen_values = true)]
    pub duration: f64,
    /// Constitutive laws to tabulate, one table each (comma-separated:
    /// integrated or 1, paper_rate or 2), e.g. --laws integrated,paper_rate.
    /// Default: the parameter set's constitutive_law (1, integrated).
    #[arg(long, value_delimiter = ',', value_name = "LAW", value_parser = parse_law)]
    pub laws: Vec<ConstitutiveLaw>,
    /// Named parameter set (table1 or paper-measured-resistance).
    #[arg(long, value_name = "NAME", default_value = "table1")]
    pub preset: String,
    /// Set one parameter in SI units, e.g. yield_stress=400e6 (repeatable).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub overrides: Vec<String>,
}

/// `--schedule`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScheduleKind {
    /// Steady voltages and duty cycles of --period.
    Duty,
    /// Each voltage on for --on-for at each --on-at time of day, daily.
    Building,
}

/// One row: a voltage on a schedule.
struct Case {
    voltage: f64,
    schedule: Schedule,
    label: String,
}

/// Runs shorter than this draw no progress bar (s).
const PROGRESS_FROM: f64 = 3600.0;

/// Runs the command.
pub fn run(args: &EnvelopeArgs) -> Result<(), Box<dyn Error>> {
    check(args)?;
    let set = params::load(&params::Source {
        preset: &args.preset,
        file: None,
        overrides: &args.overrides,
    })?;
    let laws = if args.laws.is_empty() {
        vec![set.params.law()]
    } else {
        args.laws.clone()
    };
    let cases = cases(args);
    let jobs: Vec<(Parameters, &Case)> = laws
        .iter()
        .flat_map(|law| {
            let mut p = set.params;
            p.constitutive_law = law.code();
            cases.iter().map(move |c| (p, c))
        })
        .collect();
    let bar = progress_bar(jobs.len(), args.duration);
    let rows: Vec<Row> = jobs
        .par_iter()
        .map(|(p, c)| {
            run::run(p, c.voltage, &c.schedule, args.duration, &|s| {
                bar.inc(s.round() as u64)
            })
            .map_err(|e| format!("{} V, {}: {e}", c.voltage, c.label))
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    for (k, law) in laws.iter().enumerate() {
        if k > 0 {
            println!();
        }
        print_header(&set.name, &set.params, *law, args);
        println!();
        println!("| voltage [V] | schedule | peak stress [MPa] | peak temperature [degC] | at the end: stress [MPa], temperature [degC] | first crossing |");
        println!("|---:|---:|---:|---:|---|---|");
        for (c, r) in cases.iter().zip(&rows[k * cases.len()..]) {
            print_row(c, r);
        }
    }
    Ok(())
}

/// Refuses a bad option by name, rule and value (each of a list alike).
fn check(args: &EnvelopeArgs) -> Result<(), String> {
    for &v in &args.voltages {
        options::finite("--voltages", v)?;
    }
    options::positive("--duration", args.duration)?;
    match args.schedule {
        ScheduleKind::Duty => {
            for &v in &args.pulse_voltages {
                options::finite("--pulse-voltages", v)?;
            }
            for &d in &args.duty_cycles {
                options::between("--duty-cycles", d, 0.0, 1.0)?;
            }
            options::positive("--period", args.period)?;
        }
        ScheduleKind::Building => {
            options::positive("--on-for", args.on_for)?;
            check_daily(&args.on_at, args.on_for)?;
        }
    }
    let law_param = args
        .overrides
        .iter()
        .any(|o| o.split('=').next().map(str::trim) == Some("constitutive_law"));
    if law_param && !args.laws.is_empty() {
        return Err(
            "--laws and --param constitutive_law both choose the constitutive law: give one".into(),
        );
    }
    Ok(())
}

/// `--laws`: a law by name or code.
fn parse_law(text: &str) -> Result<ConstitutiveLaw, String> {
    match text.trim() {
        "integrated" | "1" => Ok(ConstitutiveLaw::Integrated),
        "paper_rate" | "2" => Ok(ConstitutiveLaw::PaperRate),
        _ => Err("expected integrated (1) or paper_rate (2)".into()),
    }
}

/// The rows the options ask for, in print order.
fn cases(args: &EnvelopeArgs) -> Vec<Case> {
    match args.schedule {
        ScheduleKind::Duty => {
            let steady = args.voltages.iter().map(|&voltage| Case {
                voltage,
                schedule: Schedule::Steady,
                label: "steady".into(),
            });
            let pulsed = args.pulse_voltages.iter().flat_map(|&voltage| {
                args.duty_cycles.iter().map(move |&d| Case {
                    voltage,
                    schedule: Schedule::Duty {
                        on: d * args.period,
                        period: args.period,
                    },
                    label: format!("{d} of {}", human(args.period)),
                })
            });
            steady.chain(pulsed).collect()
        }
        ScheduleKind::Building => {
            let at: Vec<String> = args.on_at.iter().map(|&s| clock(s)).collect();
            let label = format!("{} at {} daily", human(args.on_for), at.join(", "));
            args.voltages
                .iter()
                .map(|&voltage| Case {
                    voltage,
                    schedule: Schedule::Daily {
                        starts: args.on_at.clone(),
                        on: args.on_for,
                    },
                    label: label.clone(),
                })
                .collect()
        }
    }
}

/// A bar on stderr over the simulated time of all runs, for runs of an
/// hour or more and only when stderr is a terminal.
fn progress_bar(runs: usize, duration: f64) -> ProgressBar {
    if duration < PROGRESS_FROM || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let total = (runs as f64 * duration).round() as u64;
    let bar = ProgressBar::new(total);
    let template = format!(
        "envelope {{bar:40}} {{percent:>3}}% of {runs} runs of {}, eta {{eta}}",
        human(duration)
    );
    let style = ProgressStyle::with_template(&template).expect("the template is valid");
    bar.set_style(style);
    bar
}

fn print_header(name: &str, p: &Parameters, law: ConstitutiveLaw, args: &EnvelopeArgs) {
    let duration = match args.duration < 3600.0 {
        true => format!("{} s", args.duration),
        false => format!("{} ({} s)", human(args.duration), args.duration),
    };
    println!(
        "validity envelope of `{name}`, constitutive law {} (constitutive_law = {}): yield_stress {} MPa, \
         max_wire_temperature {:.1} degC, max_voltage {} V; {duration} runs from {:.1} degC, \
         no load, sampled every {} s (up to {} s apart where stress and temperature rest)",
        law.name(),
        law.code(),
        p.yield_stress / 1e6,
        p.max_wire_temperature - KELVIN_OFFSET,
        p.max_voltage,
        p.ambient_temperature - KELVIN_OFFSET,
        run::STEP,
        run::MAX_GAP,
    );
}

fn print_row(c: &Case, r: &Row) {
    let crossings: Vec<String> = Limit::ALL
        .iter()
        .zip(r.first)
        .filter_map(|(l, t)| t.map(|t| format!("{} at {}", l.name(), when(t))))
        .collect();
    let crossings = if crossings.is_empty() {
        "none (within the envelope)".to_string()
    } else {
        crossings.join(", ")
    };
    println!(
        "| {} | {} | {:.1} | {:.1} | {:.1}, {:.1} | {crossings} |",
        c.voltage,
        c.label,
        r.peak_stress / 1e6,
        r.peak_temperature - KELVIN_OFFSET,
        r.last_stress / 1e6,
        r.last_temperature - KELVIN_OFFSET
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: EnvelopeArgs,
    }

    fn parsed(argv: &[&str]) -> Result<EnvelopeArgs, String> {
        let argv = std::iter::once("envelope").chain(argv.iter().copied());
        let cli = Cli::try_parse_from(argv).map_err(|e| e.to_string())?;
        check(&cli.args)?;
        Ok(cli.args)
    }

    #[test]
    fn bad_options_are_refused_by_name_rule_and_value() {
        let err = |argv: &[&str]| parsed(argv).expect_err("refused");
        let e = err(&["--duration", "-1d"]);
        assert!(
            e.contains("--duration must be > 0 and finite, got -86400"),
            "{e}"
        );
        let e = err(&["--duration", "ten"]);
        assert!(
            e.contains("'ten'") && e.contains("--duration") && e.contains("not a duration"),
            "{e}"
        );
        let e = err(&["--laws", "brinson"]);
        assert!(
            e.contains("'brinson'") && e.contains("--laws") && e.contains("paper_rate"),
            "{e}"
        );
        let e = err(&["--laws", "1", "--param", "constitutive_law=2"]);
        assert!(e.contains("--laws and --param constitutive_law"), "{e}");
        let e = err(&["--schedule", "building", "--on-at", "08:00,08:10"]);
        assert!(e.contains("--on-at") && e.contains("08:00 to 08:15"), "{e}");
        let e = err(&["--schedule", "building", "--on-at", "25:00"]);
        assert!(e.contains("'25:00'") && e.contains("HH:MM"), "{e}");
        let e = err(&["--schedule", "building", "--on-for", "0"]);
        assert!(e.contains("--on-for must be > 0"), "{e}");
        // The duty options are the duty schedule's only.
        assert!(parsed(&["--schedule", "building", "--period", "-1"]).is_ok());
    }

    #[test]
    fn rows_follow_the_schedule() {
        let a = parsed(&[
            "--voltages",
            "5",
            "--pulse-voltages",
            "7",
            "--duty-cycles",
            "0.4",
        ])
        .unwrap();
        let labels: Vec<String> = cases(&a).into_iter().map(|c| c.label).collect();
        assert_eq!(labels, ["steady", "0.4 of 25 s"]);
        let a = parsed(&[
            "--schedule",
            "building",
            "--voltages",
            "5,6",
            "--period",
            "1h",
        ])
        .unwrap();
        let c = cases(&a);
        assert_eq!(c.len(), 2);
        assert_eq!(c[1].label, "15 min at 08:00, 17:00 daily");
        let a = parsed(&["--laws", "integrated,2", "--duration", "1y"]).unwrap();
        assert_eq!(
            a.laws,
            [ConstitutiveLaw::Integrated, ConstitutiveLaw::PaperRate]
        );
        assert_eq!(a.duration, 31_536_000.0);
    }
}
