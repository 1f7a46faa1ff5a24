//! The `sma-actuator size` command: options, the printed answer (the
//! screens, the Pareto set, or why nothing fits), and its files
//! (candidates.csv, pareto.csv, designs.json, pareto.png).

use super::damper::Damper;
use super::report;
use super::request::Request;
use super::search::{self, Outcome};
use super::space::{Space, FLEXINOL_DIAMETERS};
use crate::options;
use indicatif::{ProgressBar, ProgressStyle};
use sma_model::params::{ParameterSpec, MAX_LEVELS};
use sma_model::KELVIN_OFFSET;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// Options of `size`; the defaults are a 2 N·m, 90° building damper that
/// must open and close within 150 s on 24 V and 100 VA (NEC Class 2).
#[derive(clap::Args, Debug, Clone)]
pub struct SizeArgs {
    /// Torque the damper needs fully open (N·m): its return spring's pull there.
    #[arg(
        long,
        default_value_t = 2.0,
        value_name = "NM",
        allow_negative_numbers = true
    )]
    pub torque: f64,
    /// Torque that holds it closed, the return spring's preload (N·m).
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "NM",
        allow_negative_numbers = true
    )]
    pub torque_closed: f64,
    /// Coulomb friction of the damper and linkage (N·m).
    #[arg(
        long,
        default_value_t = 0.1,
        value_name = "NM",
        allow_negative_numbers = true
    )]
    pub friction: f64,
    /// Rotation from closed to open (degrees).
    #[arg(
        long,
        default_value_t = 90.0,
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub rotation: f64,
    /// Longest time to open (s).
    #[arg(
        long,
        default_value_t = 150.0,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub open_time: f64,
    /// Longest time to close at 0 V, the fail-safe (s).
    #[arg(
        long,
        default_value_t = 150.0,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub close_time: f64,
    /// Supply voltage across the pack (V, DC or AC rms).
    #[arg(
        long,
        default_value_t = 24.0,
        value_name = "V",
        allow_negative_numbers = true
    )]
    pub supply_voltage: f64,
    /// Most power the supply delivers (W, or VA for AC; NEC Class 2: 100).
    #[arg(
        long,
        default_value_t = 100.0,
        value_name = "W",
        allow_negative_numbers = true
    )]
    pub power_budget: f64,
    /// Coldest ambient, where it opens slowest (degC).
    #[arg(
        long,
        default_value_t = 15.0,
        value_name = "DEGC",
        allow_negative_numbers = true
    )]
    pub ambient_min: f64,
    /// Hottest ambient, where it closes slowest (degC).
    #[arg(
        long,
        default_value_t = 35.0,
        value_name = "DEGC",
        allow_negative_numbers = true
    )]
    pub ambient_max: f64,
    /// Air speed across the wires (m/s): 0 is natural convection.
    #[arg(
        long,
        default_value_t = 0.0,
        value_name = "M_PER_S",
        allow_negative_numbers = true
    )]
    pub air_velocity: f64,
    /// The fraction of the air speed that reaches the wires (1: bare wires
    /// in the stream; less in a housing: an estimate).
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "X",
        allow_negative_numbers = true
    )]
    pub shielding_factor: f64,
    /// Highest wire stress in service, for cycle life (MPa; Dynalloy's
    /// figure for Flexinol, 25 ksi).
    #[arg(
        long,
        default_value_t = 172.0,
        value_name = "MPA",
        allow_negative_numbers = true
    )]
    pub design_stress: f64,
    /// Highest wire temperature the controller allows (degC).
    #[arg(
        long,
        default_value_t = 120.0,
        value_name = "DEGC",
        allow_negative_numbers = true
    )]
    pub max_wire_temperature: f64,
    /// Wire diameters to try (mm, comma-separated; default: Flexinol 0.25-0.51 mm).
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "MM",
        allow_negative_numbers = true
    )]
    pub diameters: Option<Vec<f64>>,
    /// Wire lengths of one branch to try (mm).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "83,150,250,400",
        value_name = "MM",
        allow_negative_numbers = true
    )]
    pub lengths: Vec<f64>,
    /// Branch counts to try.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "4,8,12,16",
        value_name = "N"
    )]
    pub branches: Vec<u32>,
    /// Pennation angles to try (degrees).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "10,20,30,40",
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub pennation_angles: Vec<f64>,
    /// Hierarchy levels to try.
    #[arg(long, value_delimiter = ',', default_value = "1,2", value_name = "N")]
    pub levels: Vec<u32>,
    /// Most modules in a pack.
    #[arg(long, default_value_t = 48, value_name = "N")]
    pub max_modules: u32,
    /// Where in each pack's lever window to try the ratio (0 least force, 1 most).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.25,0.6",
        value_name = "X",
        allow_negative_numbers = true
    )]
    pub lever_positions: Vec<f64>,
    /// Use this lever ratio (rad of blade per m of arm travel) instead of
    /// searching the window: checks a given design.
    #[arg(long, value_name = "RAD_PER_M", allow_negative_numbers = true)]
    pub lever_ratio: Option<f64>,
    /// If no design fits: find the largest damper torque (τ closed, τ open
    /// and friction scaled together) a pack of the space drives.
    #[arg(long)]
    pub largest_torque: bool,
    /// Time the blade is held open, where the holding power is measured (s).
    #[arg(
        long,
        default_value_t = 60.0,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub hold_time: f64,
    /// Hours a day the damper is held open (for the day's energy).
    #[arg(
        long,
        default_value_t = 12.0,
        value_name = "H",
        allow_negative_numbers = true
    )]
    pub open_hours: f64,
    /// Communication step of the co-simulation (s).
    #[arg(
        long,
        default_value_t = 0.5,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub step: f64,
    /// Designs written with their time series to designs.json.
    #[arg(long, default_value_t = 5, value_name = "N")]
    pub designs: usize,
    /// Worker threads (0: one per core). The results do not depend on it.
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub threads: usize,
    /// Folder for candidates.csv, pareto.csv, designs.json and pareto.png
    /// (created if missing).
    #[arg(long, default_value = "out/size", value_name = "DIR")]
    pub out_dir: PathBuf,
}

impl SizeArgs {
    /// The request these options describe, each option checked by name.
    pub fn request(&self) -> Result<Request, String> {
        options::positive("--torque", self.torque)?;
        options::non_negative("--torque-closed", self.torque_closed)?;
        options::non_negative("--friction", self.friction)?;
        options::positive_at_most("--rotation", self.rotation, 180.0, "degrees")?;
        for (name, v) in [
            ("--open-time", self.open_time),
            ("--close-time", self.close_time),
            ("--supply-voltage", self.supply_voltage),
            ("--power-budget", self.power_budget),
            ("--design-stress", self.design_stress),
            ("--hold-time", self.hold_time),
        ] {
            options::positive(name, v)?;
        }
        options::positive_at_most("--step", self.step, 10.0, "s")?;
        options::non_negative("--air-velocity", self.air_velocity)?;
        options::within("--shielding-factor", self.shielding_factor, 0.0, 1.0)?;
        options::finite("--max-wire-temperature", self.max_wire_temperature)?;
        options::positive_at_most("--open-hours", self.open_hours, 24.0, "h")?;
        options::finite("--ambient-min", self.ambient_min)?;
        options::at_most(
            "--ambient-min",
            self.ambient_min,
            "--ambient-max",
            self.ambient_max,
        )?;
        options::at_most(
            "--ambient-max",
            self.ambient_max,
            "--max-wire-temperature less 20 K",
            self.max_wire_temperature - 20.0,
        )?;
        Ok(Request {
            damper: Damper {
                rotation: self.rotation.to_radians(),
                torque_closed: self.torque_closed,
                torque_open: self.torque,
                friction: self.friction,
            },
            open_time: self.open_time,
            close_time: self.close_time,
            supply_voltage: self.supply_voltage,
            power_budget: self.power_budget,
            ambient_range: (
                self.ambient_min + KELVIN_OFFSET,
                self.ambient_max + KELVIN_OFFSET,
            ),
            air_velocity: self.air_velocity,
            shielding_factor: self.shielding_factor,
            design_stress: self.design_stress * 1e6,
            max_wire_temperature: self.max_wire_temperature + KELVIN_OFFSET,
            hold_time: self.hold_time,
            step: self.step,
            open_hours: self.open_hours,
        })
    }

    /// The design space these options describe.
    pub fn space(&self) -> Result<Space, String> {
        let diameters = self
            .diameters
            .clone()
            .map(|d| d.iter().map(|mm| mm * 1e-3).collect())
            .unwrap_or_else(|| FLEXINOL_DIAMETERS.to_vec());
        for &d in &diameters {
            options::positive_at_most("--diameters", d * 1e3, 5.0, "mm")?;
        }
        for &l in &self.lengths {
            options::positive_at_most("--lengths", l, 5000.0, "mm")?;
        }
        for &n in &self.branches {
            options::at_least("--branches", n, 1)?;
        }
        for &a in &self.pennation_angles {
            options::acute_deg("--pennation-angles", a)?;
        }
        for &n in &self.levels {
            options::at_least("--levels", n, 1)?;
            options::at_most(
                "--levels",
                f64::from(n),
                "the model's levels",
                MAX_LEVELS as f64,
            )?;
        }
        options::at_least("--max-modules", self.max_modules, 1)?;
        let (_, most) = ParameterSpec::named("modules")
            .expect("a model parameter")
            .range;
        options::at_most(
            "--max-modules",
            f64::from(self.max_modules),
            "the model's modules",
            most,
        )?;
        for &x in &self.lever_positions {
            options::within("--lever-positions", x, 0.0, 1.0)?;
        }
        if let Some(g) = self.lever_ratio {
            options::positive("--lever-ratio", g)?;
        }
        Ok(Space {
            diameters,
            lengths: self.lengths.iter().map(|mm| mm * 1e-3).collect(),
            branches: self.branches.clone(),
            pennation_angles: self
                .pennation_angles
                .iter()
                .map(|d| d.to_radians())
                .collect(),
            levels: self.levels.clone(),
            max_modules: self.max_modules,
            lever_positions: self.lever_positions.clone(),
            lever_ratio: self.lever_ratio,
        })
    }
}

/// Runs the command.
pub fn run_size_command(args: &SizeArgs) -> Result<(), String> {
    let request = args.request()?;
    let space = args.space()?;
    report::print_request(&request, &space);
    let started = Instant::now();
    let outcome = in_pool(args.threads, || run_with_progress(&space, &request))?;
    let wall = started.elapsed().as_secs_f64();
    report::print_outcome(&request, &outcome, Some(wall));
    if outcome.feasible().is_empty() && args.largest_torque {
        return largest(args, &space, &request);
    }
    report::write_files(&args.out_dir, &request, &outcome, args.designs)
}

/// `--largest-torque`: the largest damper of the request's shape a pack
/// drives, its Pareto set and files.
fn largest(args: &SizeArgs, space: &Space, request: &Request) -> Result<(), String> {
    println!("\nSearching the largest damper torque a pack of this space drives (halving, then bisection to 5 %)...");
    let found = in_pool(args.threads, || {
        search::largest_scale(space, request, 1e-3, 4)
    })?;
    let Some((scale, outcome)) = found else {
        println!("Not even 1/1000 of the torque: no pack of this space drives a damper under these limits.");
        return report::write_files(&args.out_dir, request, &Outcome::default(), 0);
    };
    let mut scaled = *request;
    scaled.damper.torque_closed *= scale;
    scaled.damper.torque_open *= scale;
    scaled.damper.friction *= scale;
    println!(
        "The largest: {:.3} N.m open, {:.3} N.m closed, {:.3} N.m friction ({:.1} % of the request).",
        scaled.damper.torque_open,
        scaled.damper.torque_closed,
        scaled.damper.friction,
        100.0 * scale
    );
    report::print_outcome(&scaled, &outcome, None);
    report::write_files(&args.out_dir, &scaled, &outcome, args.designs)
}

/// Runs `f` on a pool of `threads` workers (0: one per core).
fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> Result<T, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start {threads} worker threads: {e}"))?;
    Ok(pool.install(f))
}

/// The search with a progress bar over the co-simulations on a terminal.
fn run_with_progress(space: &Space, request: &Request) -> Outcome {
    let bar = ProgressBar::hidden();
    let terminal = std::io::stderr().is_terminal();
    search::search(
        space,
        request,
        |n| {
            if terminal {
                bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
                bar.set_length(n as u64);
                bar.set_style(
                    ProgressStyle::with_template("co-simulating {pos}/{len} {wide_bar} {eta}")
                        .expect("a valid template"),
                );
            }
        },
        || bar.inc(1),
    )
}
