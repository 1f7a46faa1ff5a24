//! `sma-actuator`: run the paper's experiment on the SMA bipennate actuator
//! model (natively or through its FMU), package the FMU, and rerun the
//! paper's two studies (their commands live in `sma_actuator_tools::studies`).

mod check_binary;
mod csv_out;
mod envelope;
mod fmu_plant;
mod guard;
mod inputs;
mod package_cmd;
mod panels;
mod params;
mod plant;
mod plot;
mod simulate;
mod table;

use clap::{Parser, Subcommand};
use sma_actuator_tools::studies;
use std::process::ExitCode;

/// SMA bipennate actuator: simulate the paper's protocol, package the FMU.
#[derive(Parser, Debug)]
#[command(name = "sma-actuator", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a pulsed-voltage protocol (default: the paper's 7 V, two cycles,
    /// Table 1), print the per-cycle table beside the paper's figures, and
    /// write a CSV time series and a PNG plot.
    Simulate(simulate::SimulateArgs),
    /// Build an archive (Co-Simulation and Model Exchange): FMI 2.0
    /// SmaBipennateActuator.fmu, or with --fmi-version 3 the FMI 3.0
    /// SmaBipennateActuator-fmi3.fmu.
    Package(package_cmd::PackageArgs),
    /// Check an FMU binary (.so, .dll, universal .dylib): format and machine,
    /// exactly the fmi2* (or fmi3*) functions exported, glibc ceiling, NEEDED/imported
    /// libraries, NODELETE, the Mac slices; exit 1 if a check fails, 2 if
    /// the file cannot be read or is no ELF, PE or Mach-O file.
    CheckBinary(check_binary::CheckBinaryArgs),
    /// Run the sensitivity sweep of the paper's Fig. 6: Spearman's rho of each
    /// design factor with the peak force, samples as CSV, tornado plot and
    /// design maps as PNG.
    Sweep(studies::SweepArgs),
    /// Run the N-level hierarchy study of the paper's Fig. 7: peak force
    /// and stroke for N = 1..5 beside the paper's figures, CSV and PNG.
    Hierarchy(studies::HierarchyArgs),
    /// The validity envelope: peak and final stress and temperature for
    /// steady voltages, duty cycles or a building schedule, over any
    /// duration (a day, a year), under one or both constitutive laws, and
    /// which limit each run crosses when (the tables of docs/limits.md).
    Envelope(envelope::EnvelopeArgs),
    /// Size an SMA pack for a damper: search wire diameter, length,
    /// branches, pennation angle, levels, modules and their wiring, and the
    /// lever; screen analytically, co-simulate the survivors open-hold-close
    /// against the damper, print the Pareto set (or which limit makes the
    /// request impossible), and write CSV, JSON and PNG.
    Size(sma_actuator_tools::sizing::command::SizeArgs),
}

fn main() -> ExitCode {
    // Die quietly on a closed pipe (`sma-actuator simulate | head`), as
    // command-line tools do, instead of panicking in println!.
    // SAFETY: restores the default disposition before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match &cli.command {
        // Its own exit status: 1 a check failed, 2 the file is unreadable.
        Command::CheckBinary(args) => return check_binary::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Package(args) => package_cmd::run(args),
        Command::Sweep(args) => studies::run_sweep_command(args).map_err(Into::into),
        Command::Hierarchy(args) => studies::run_hierarchy_command(args).map_err(Into::into),
        Command::Envelope(args) => envelope::run(args),
        Command::Size(args) => {
            sma_actuator_tools::sizing::command::run_size_command(args).map_err(Into::into)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("sma-actuator: error: {e}");
            ExitCode::FAILURE
        }
    }
}
