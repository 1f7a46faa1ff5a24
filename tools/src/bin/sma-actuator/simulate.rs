//! `sma-actuator simulate`: run a pulsed-voltage protocol, print the
//! per-cycle table, write the CSV and the plot.

use crate::guard::{Guard, LimitAction};
use crate::inputs::{InputFile, Schedule};
use crate::plant::{self, Native, Plant};
use crate::{csv_out, fmu_plant, panels, params, plot, table};
use clap::Args;
use sma_actuator_tools::options;
use sma_model::params::ConstitutiveLaw;
use sma_model::protocol::{Protocol, Sample, Summary};
use sma_model::Parameters;
use std::error::Error;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Options of `simulate`; the defaults are the paper's 7 V two-cycle run.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Supply voltage while a pulse is on [V] [default: 7, the paper's].
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    pub voltage: Option<f64>,
    /// Length of each heating pulse [s].
    #[arg(
        long,
        default_value_t = 10.0,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub on_time: f64,
    /// Cooling time after each pulse [s].
    #[arg(
        long,
        default_value_t = 15.0,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub off_time: f64,
    /// Number of pulses [default: 2, the paper's].
    #[arg(long, value_name = "N")]
    pub cycles: Option<u32>,
    /// End of the run [s] [default: the end of the last cycle, cycles x
    /// (on-time + off-time): 50 s for the paper's]. With --cycles, it must
    /// not cut the last pulse.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub stop_time: Option<f64>,
    /// Constant external force on the arm, opposing the stroke [N] (the FMU's
    /// input load_force) [default: 0, the paper's].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub load_force: Option<f64>,
    /// Inputs from a CSV file in fmpy's format: a `time` column [s], then any
    /// of voltage [V], ambient_temperature [K], load_force [N], air_velocity
    /// [m/s]; linear between rows, a repeated time is a jump, the first and
    /// last rows held outside. Each input is held over a communication step
    /// at its value at the step's start, and every jump is a communication
    /// point (as fmpy's Co-Simulation applies an input file). A column
    /// given replaces --voltage's pulses or --load-force; ambient_temperature
    /// at t = 0 is also the initial wire temperature. --stop-time defaults
    /// to the last row's time (without --cycles). The states equal fmpy's
    /// run of the file (to the last bits of the interpolated inputs); a CSV row at t is after the inputs of t are set
    /// (fmpy's before), so current and power (and stress under a load change)
    /// lead fmpy's by a step where an input changes.
    #[arg(long, value_name = "FILE.csv")]
    pub input: Option<PathBuf>,
    /// Output (communication) step [s]; the switch times are always added.
    #[arg(
        long,
        default_value_t = 0.01,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub output_step: f64,
    /// Named parameter set: table1 (default) or paper-measured-resistance.
    #[arg(long, value_name = "NAME", conflicts_with = "params")]
    pub preset: Option<String>,
    /// Parameter file (.toml or .json; missing fields take Table 1 values).
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Set one parameter in SI units, e.g. wire_diameter=0.51e-3 (repeatable).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub overrides: Vec<String>,
    /// Relative tolerance of the integrator (also its absolute tolerance, as
    /// the FMU's relative_tolerance parameter).
    // The default is the FMU's start value, so that both runs agree.
    #[arg(
        long,
        value_name = "R",
        default_value = "1e-8",
        allow_negative_numbers = true
    )]
    pub relative_tolerance: f64,
    /// Where to write the time series.
    #[arg(long, value_name = "PATH", default_value = "out/simulate.csv")]
    pub csv: PathBuf,
    /// Where to write the PNG plot.
    #[arg(long, value_name = "PATH", default_value = "out/simulate.png")]
    pub plot: PathBuf,
    /// Run through this .fmu (fmi2DoStep on the output grid) instead of the
    /// native physics.
    #[arg(long, value_name = "PATH")]
    pub fmu: Option<PathBuf>,
    /// At a validity limit (yield_stress, max_wire_temperature, stress
    /// below zero; max_voltage only warns): warn names it once per crossing
    /// and goes on; discard stops at the last point within the limits,
    /// writes what ran and exits with an error. As the FMU's limit_action.
    #[arg(long, value_enum, default_value_t = LimitAction::Warn)]
    pub limit_action: LimitAction,
    /// Run the protocol a second time under the other form of the
    /// constitutive law (integrated / paper_rate, the parameter
    /// constitutive_law) and print its figures in a column beside; the CSV
    /// and the plot are of the first run.
    #[arg(long)]
    pub compare_laws: bool,
}

impl SimulateArgs {
    /// Refuses a bad option by name, rule and value (the protocol's own
    /// check below stays as the model's guard).
    fn check(&self, file: Option<&InputFile>) -> Result<(), String> {
        options::finite("--voltage", self.voltage())?;
        options::finite("--load-force", self.load_force.unwrap_or(0.0))?;
        self.check_input_overlap(file)?;
        options::positive("--on-time", self.on_time)?;
        options::non_negative("--off-time", self.off_time)?;
        options::at_least("--cycles", self.cycles(), 1)?;
        options::positive("--stop-time", self.stop_time(file))?;
        if let (Some(n), Some(stop)) = (self.cycles, self.stop_time) {
            let last_pulse_end = f64::from(n - 1) * (self.on_time + self.off_time) + self.on_time;
            if stop < last_pulse_end {
                return Err(format!(
                    "--stop-time {stop} s ends before the last of --cycles {n} pulses ends \
                     (at {last_pulse_end} s): give --stop-time {} (the end of cycle {n}) or \
                     more, or fewer --cycles",
                    f64::from(n) * (self.on_time + self.off_time)
                ));
            }
        }
        options::positive("--output-step", self.output_step)?;
        options::at_most(
            "--output-step",
            self.output_step,
            "--stop-time",
            self.stop_time(file),
        )?;
        options::tolerance("--relative-tolerance", self.relative_tolerance)
    }

    /// An input given twice (an option and a column of --input) is refused.
    fn check_input_overlap(&self, file: Option<&InputFile>) -> Result<(), String> {
        let Some(file) = file else { return Ok(()) };
        let path = self.input.as_deref().unwrap_or(Path::new("")).display();
        let given = [
            ("--voltage", "voltage", self.voltage),
            ("--load-force", "load_force", self.load_force),
        ];
        for (option, column, value) in given {
            if let (Some(v), true) = (value, file.gives(column)) {
                return Err(format!(
                    "{option} {v}: the --input file {path} gives `{column}` too; leave out \
                     {option} or the column"
                ));
            }
        }
        Ok(())
    }

    /// The pulse voltage: --voltage, or the paper's 7 V.
    fn voltage(&self) -> f64 {
        self.voltage.unwrap_or(Protocol::default().voltage)
    }

    /// The pulses: --cycles, or the paper's 2.
    fn cycles(&self) -> u32 {
        self.cycles.unwrap_or(Protocol::default().cycles)
    }

    /// The end: --stop-time, else the last row of --input (without
    /// --cycles), else the end of the last cycle.
    fn stop_time(&self, file: Option<&InputFile>) -> f64 {
        let cycles_end = || f64::from(self.cycles()) * (self.on_time + self.off_time);
        self.stop_time.unwrap_or_else(|| match (file, self.cycles) {
            (Some(f), None) if f.last_time() > 0.0 => f.last_time(),
            _ => cycles_end(),
        })
    }

    fn protocol(&self, file: Option<&InputFile>) -> Protocol {
        Protocol {
            voltage: self.voltage(),
            on_time: self.on_time,
            off_time: self.off_time,
            cycles: self.cycles(),
            stop_time: self.stop_time(file),
            output_step: self.output_step,
        }
    }
}

/// One run of the protocol: its samples and what the guard saw.
struct Run {
    law: ConstitutiveLaw,
    samples: Vec<Sample>,
    guard: Guard,
}

/// Runs the command.
pub fn run(args: &SimulateArgs) -> Result<(), Box<dyn Error>> {
    let file = args.input.as_deref().map(InputFile::read).transpose()?;
    args.check(file.as_ref())?;
    let protocol = args.protocol(file.as_ref());
    protocol.validate()?;
    let mut set = params::load(&params::Source {
        preset: args.preset.as_deref().unwrap_or("table1"),
        file: args.params.as_deref(),
        overrides: &args.overrides,
    })?;
    println!("parameter set: {}", set.name);
    let schedule = Schedule {
        protocol,
        ambient_temperature: set.params.ambient_temperature,
        load_force: args.load_force.unwrap_or(0.0),
        file,
    };
    // The ambient at t = 0 is the initial wire temperature (as in the FMU).
    set.params.ambient_temperature = schedule.at(0.0).ambient_temperature;
    let grid = schedule.grid();
    let first = run_once(args, (&schedule, &grid), set.params)?;
    print_operating_point(&first.samples);
    let mut runs = vec![first];
    if args.compare_laws {
        let mut other = set.params;
        other.constitutive_law = match set.params.law() {
            ConstitutiveLaw::Integrated => ConstitutiveLaw::PaperRate,
            ConstitutiveLaw::PaperRate => ConstitutiveLaw::Integrated,
        }
        .code();
        runs.push(run_once(args, (&schedule, &grid), other)?);
    }
    print_table(&schedule, &grid, &runs);
    let first = &runs[0];
    write_csv(&args.csv, &first.samples)?;
    write_plot(
        &args.plot,
        &title(args, &set.name, &protocol),
        &first.samples,
    )?;
    match &first.guard.stopped {
        Some(why) => Err(format!(
            "--limit-action discard: the run stopped {why}; the files hold the run up to the \
             last point within the limits."
        )
        .into()),
        None => Ok(()),
    }
}

/// Runs the protocol once, natively or through the .fmu, and says how.
fn run_once(
    args: &SimulateArgs,
    (schedule, grid): (&Schedule, &[f64]),
    params: Parameters,
) -> Result<Run, Box<dyn Error>> {
    let mut plant: Box<dyn Plant> = match &args.fmu {
        Some(path) => Box::new(fmu_plant::Fmu::load(
            path,
            &params,
            args.relative_tolerance,
            args.limit_action.fmi_value(),
        )?),
        None => Box::new(Native::new(
            params,
            plant::solver_config(args.relative_tolerance),
        )?),
    };
    let started = std::time::Instant::now();
    let mut guard = Guard::new(params, args.limit_action);
    let samples = plant::run(plant.as_mut(), schedule, grid, &mut guard)?;
    let law = params.law();
    println!(
        "run ({} constitutive law): {}; {} communication points, {:.3} s wall time",
        law.name(),
        plant.describe(),
        samples.len(),
        started.elapsed().as_secs_f64()
    );
    if let Some(line) = guard.summary() {
        println!("{line}");
    }
    Ok(Run {
        law,
        samples,
        guard,
    })
}

/// The electrical operating point at t = 0 (ξ = 1), at the largest
/// voltage the run applies.
fn print_operating_point(samples: &[Sample]) {
    let Some(first) = samples.first() else { return };
    let resistance = first.outputs.resistance;
    let voltage =
        samples
            .iter()
            .map(|s| s.voltage)
            .fold(0.0, |a: f64, v| if v.abs() > a.abs() { v } else { a });
    let current = voltage / resistance;
    println!(
        "resistance at t = 0 (martensite): {resistance:.3} Ohm; at {voltage} V: current \
         {current:.3} A, power {:.2} W",
        current * voltage
    );
}

fn print_table(schedule: &Schedule, grid: &[f64], runs: &[Run]) {
    let protocol = &schedule.protocol;
    let summaries: Vec<Summary> = runs
        .iter()
        .map(|r| {
            let mut summary = Summary::new(*protocol);
            r.samples.iter().for_each(|s| summary.add(s));
            summary
        })
        .collect();
    let cycles: Vec<_> = summaries.iter().map(|s| s.cycles()).collect();
    let names: Vec<String> = runs
        .iter()
        .map(|r| format!("model ({})", r.law.name()))
        .collect();
    let protocol_alone = schedule.is_protocol_alone(grid);
    let paper = table::is_paper_protocol(protocol) && protocol_alone;
    println!();
    print!("{}", table::render(&names, &table::rows(&cycles, paper)));
    if !protocol_alone {
        println!(
            "(inputs other than the paper's: cycles are the --on-time/--off-time windows; \
             no paper figures shown)"
        );
    } else if !paper {
        println!("(not the paper's 7 V, 10 s on / 15 s off protocol: no paper figures shown)");
    }
    println!();
}

/// Creates the parent folder of an output file.
fn create_parent(path: &Path) -> Result<(), Box<dyn Error>> {
    Ok(sma_actuator_tools::studies::files::create_parent(path)?)
}

fn write_csv(path: &Path, samples: &[Sample]) -> Result<(), Box<dyn Error>> {
    create_parent(path)?;
    let file = File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let mut out = BufWriter::new(file);
    csv_out::write(&mut out, samples)?;
    // Flush here: an error in BufWriter's drop would be lost.
    out.flush()?;
    println!("wrote {}", path.display());
    Ok(())
}

/// The plot's title: what drove the run and the parameter set.
fn title(args: &SimulateArgs, name: &str, p: &Protocol) -> String {
    let mut drive = match &args.input {
        Some(file) => format!("inputs from {}", file.display()),
        None => format!(
            "{} V, {} s on / {} s off, {} cycle(s)",
            p.voltage, p.on_time, p.off_time, p.cycles
        ),
    };
    if let Some(load) = args.load_force {
        drive.push_str(&format!(", load {load} N"));
    }
    format!("SMA bipennate actuator: {drive}; parameters: {name}")
}

fn write_plot(path: &Path, title: &str, samples: &[Sample]) -> Result<(), Box<dyn Error>> {
    create_parent(path)?;
    plot::draw(path, title, &panels::of(samples), (3, 2))
        .map_err(|e| format!("cannot draw {}: {e}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;
    use sma_actuator::fmi2::variables::VARIABLES;

    #[derive(Parser)]
    struct Wrapper {
        #[command(flatten)]
        args: SimulateArgs,
    }

    #[test]
    fn defaults_are_the_papers_protocol_and_the_fmus_tolerance() {
        let w = Wrapper::parse_from(["simulate"]);
        assert_eq!(w.args.protocol(None), Protocol::default());
        let start = VARIABLES
            .iter()
            .find(|v| v.name == "relative_tolerance")
            .and_then(|v| v.start)
            .unwrap();
        assert_eq!(w.args.relative_tolerance, start.parse::<f64>().unwrap());
    }
}
