//! The `sma-actuator` command line, run as a user runs it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

const BIN: &str = env!("CARGO_BIN_EXE_sma-actuator");

/// From the workspace root, where the README runs it (`package` finds
/// docs/modelling.md there).
fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("cli", name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn every_subcommand_has_help() {
    let subcommands: [&[&str]; 8] = [
        &["--help"],
        &["simulate", "--help"],
        &["package", "--help"],
        &["check-binary", "--help"],
        &["sweep", "--help"],
        &["hierarchy", "--help"],
        &["envelope", "--help"],
        &["size", "--help"],
    ];
    for sub in subcommands {
        let o = run(sub);
        assert!(o.status.success(), "{sub:?}");
        assert!(stdout(&o).contains("Usage: sma-actuator"), "{sub:?}");
    }
    let help = stdout(&run(&["simulate", "--help"]));
    for option in [
        "--voltage",
        "--on-time",
        "--param",
        "--params",
        "--fmu",
        "--csv",
    ] {
        assert!(help.contains(option), "{option}");
    }
}

/// The cells of the Markdown table rows whose first cell is `quantity`.
fn table_rows<'a>(out: &'a str, quantity: &str) -> Vec<Vec<&'a str>> {
    out.lines()
        .filter(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(str::trim)
                .collect::<Vec<_>>()
        })
        .filter(|cells| cells[0] == quantity)
        .collect()
}

#[test]
fn compare_laws_prints_a_column_per_law_beside_the_papers() {
    let dir = scratch("laws");
    let files = |name: &str| {
        let (csv, png) = (
            dir.join(format!("{name}.csv")),
            dir.join(format!("{name}.png")),
        );
        (csv, png)
    };
    let (csv, png) = files("both");
    let both = run(&[
        "simulate",
        "--compare-laws",
        "--csv",
        s(&csv),
        "--plot",
        s(&png),
    ]);
    assert!(
        both.status.success(),
        "{}",
        String::from_utf8_lossy(&both.stderr)
    );
    let out = stdout(&both);
    assert!(out.contains(
        "| quantity | cycle | model (integrated) | model (paper_rate) | paper (simulation) |"
    ));
    assert!(out.contains("run (integrated constitutive law)"));
    assert!(out.contains("run (paper_rate constitutive law)"));
    let (csv2, png2) = files("paper_rate");
    let alone = run(&[
        "simulate",
        "--param",
        "constitutive_law=2",
        "--csv",
        s(&csv2),
        "--plot",
        s(&png2),
    ]);
    assert!(alone.status.success());
    let (both, alone) = (stdout(&both), stdout(&alone));
    let force2 = |text| table_rows(text, "peak force [N]")[1].clone();
    // Cycle 2: integrated, paper_rate, then the paper's 150 N.
    let (b, a) = (force2(&both), force2(&alone));
    assert_eq!(b[3], a[2], "the paper_rate column is the paper_rate run");
    assert_eq!(b[4], "150");
    assert_ne!(b[2], b[3], "the laws differ");
}

#[test]
fn short_simulation_writes_csv_png_and_table() {
    let dir = scratch("short");
    let (csv, png) = (dir.join("a.csv"), dir.join("a.png"));
    let o = run(&[
        "simulate",
        "--stop-time",
        "2",
        "--output-step",
        "0.1",
        "--csv",
        s(&csv),
        "--plot",
        s(&png),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,voltage_V,wire_temperature_degC,martensite_fraction,stress_MPa,stroke_um,\
         muscle_force_N,current_A,power_W,resistance_Ohm"
    );
    assert_eq!(lines.count(), 21, "t = 0, 0.1, …, 2");
    let png_bytes = std::fs::read(&png).unwrap();
    assert!(png_bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
    let out = stdout(&o);
    assert!(out.contains("parameter set: table1"));
    let force = table_rows(&out, "peak force [N]");
    assert_eq!(force.len(), 1, "one cycle started within 2 s");
    assert!(force[0][2].parse::<f64>().is_ok());
    // A 2 s run is not the paper's protocol: no paper figures beside it.
    assert_eq!(force[0][3], "—");
}

#[test]
fn bad_parameter_is_an_error_naming_it() {
    let o = run(&[
        "simulate",
        "--stop-time",
        "1",
        "--param",
        "wire_diameter=-1",
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("wire_diameter"));
}

#[test]
fn parameter_file_toml_is_read() {
    let dir = scratch("toml");
    let file = dir.join("p.toml");
    std::fs::write(&file, "convection_coefficient = 90.0\n").unwrap();
    let o = run(&[
        "simulate",
        "--stop-time",
        "1",
        "--params",
        s(&file),
        "--csv",
        s(&dir.join("a.csv")),
        "--plot",
        s(&dir.join("a.png")),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(&file, "no_such_parameter = 1.0\n").unwrap();
    let o = run(&["simulate", "--stop-time", "1", "--params", s(&file)]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no_such_parameter"));
}

use common::{cdylib, host_glibc};

#[test]
fn package_then_simulate_through_the_fmu_equals_the_native_run() {
    let dir = scratch("fmu");
    let fmu = dir.join("SmaBipennateActuator.fmu");
    let glibc = host_glibc();
    let so = cdylib();
    let o = run(&[
        "package",
        "--so",
        s(&so),
        "--glibc-max",
        &glibc,
        "--out",
        s(&fmu),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Every input from a file too: an ambient ramp, a load ramp with a jump,
    // air (read only by cross_flow, which the last run sets).
    let input = dir.join("inputs.csv");
    std::fs::write(
        &input,
        "time,ambient_temperature,load_force,air_velocity\n\
         0,300,0,0\n4,305,20,1\n4,305,-10,3\n12,295,-10,0\n",
    )
    .unwrap();
    let short = ["--stop-time", "12", "--output-step", "0.05"];
    let with_file = ["--input", s(&input), "--param", "convection_model=2"];
    for drive in [&[][..], &with_file[..]] {
        let mut csvs = Vec::new();
        for (name, extra) in [("native", &[][..]), ("fmu", &["--fmu", s(&fmu)][..])] {
            let csv = dir.join(format!("{name}.csv"));
            let png = dir.join(format!("{name}.png"));
            let mut args = vec!["simulate", "--csv", s(&csv), "--plot", s(&png)];
            args.extend(short);
            args.extend(drive);
            args.extend(extra);
            let o = run(&args);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            csvs.push(std::fs::read_to_string(&csv).unwrap());
        }
        // Same calls into the same physics: bit-identical, not merely close.
        assert_eq!(csvs[0], csvs[1], "{drive:?}");
    }
}

/// The columns of a `simulate` CSV by name.
fn csv_columns(path: &Path) -> std::collections::HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, v) in line.split(',').enumerate() {
            columns[c].push(v.parse().unwrap());
        }
    }
    names.into_iter().zip(columns).collect()
}

#[test]
fn an_input_file_of_the_papers_pulses_is_the_default_run_bit_for_bit() {
    let dir = scratch("input-paper");
    let mut outs = Vec::new();
    for (name, extra) in [
        ("default", &[][..]),
        ("file", &["--input", "docs/paper-7v-input.csv"][..]),
    ] {
        let csv = dir.join(format!("{name}.csv"));
        let png = dir.join(format!("{name}.png"));
        let mut args = vec!["simulate", "--csv", s(&csv), "--plot", s(&png)];
        args.extend(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let table = stdout(&o)
            .lines()
            .filter(|l| l.starts_with("| "))
            .collect::<Vec<_>>()
            .join("\n");
        outs.push((std::fs::read_to_string(&csv).unwrap(), table));
    }
    assert_eq!(outs[0].0, outs[1].0, "the time series");
    // The same inputs at every point: the paper's figures stay beside.
    assert_eq!(outs[0].1, outs[1].1, "the table");
    assert!(
        outs[1]
            .1
            .contains("| peak force [N] | 2 | 225.4 | 150 | 105 |"),
        "{}",
        outs[1].1
    );
}

#[test]
fn load_force_is_the_native_actuator_under_that_load() {
    use sma_model::protocol::{self, Protocol};
    use sma_model::{Actuator, Parameters};
    let dir = scratch("load-force");
    let (csv, png) = (dir.join("load.csv"), dir.join("load.png"));
    let (stop, step) = ("12", "0.05");
    let o = run(&[
        "simulate",
        "--load-force",
        "30",
        "--stop-time",
        stop,
        "--output-step",
        step,
        "--csv",
        s(&csv),
        "--plot",
        s(&png),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout(&o).contains("no paper figures shown"),
        "{}",
        stdout(&o)
    );
    let cli = csv_columns(&csv);
    // The reference: the model's own protocol runner under a 30 N load.
    let config = radau5::SolverConfig {
        rtol: 1e-8,
        atol: 1e-8,
        ..Default::default()
    };
    let mut actuator = Actuator::new(Parameters::default(), config).unwrap();
    let p = Protocol {
        stop_time: 12.0,
        output_step: 0.05,
        ..Protocol::default()
    };
    let mut force = Vec::new();
    protocol::run(&mut actuator, &p, 298.15, 30.0, |s| {
        force.push(s.outputs.muscle_force)
    })
    .unwrap();
    assert_eq!(cli["muscle_force_N"], force);
    // A load column of 30 N is the same run.
    let file = dir.join("load-input.csv");
    std::fs::write(&file, "time,load_force\n0,30\n").unwrap();
    let csv2 = dir.join("load2.csv");
    let o = run(&[
        "simulate",
        "--input",
        s(&file),
        "--stop-time",
        stop,
        "--output-step",
        step,
        "--csv",
        s(&csv2),
        "--plot",
        s(&png),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap(),
        std::fs::read_to_string(&csv2).unwrap()
    );
}

#[test]
fn input_files_and_inputs_given_twice_are_refused_by_name_rule_and_value() {
    let dir = scratch("input-bad");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "time,voltage,speed\n0,7,1\n").unwrap();
    refused(
        &["simulate", "--input", s(&bad)],
        &[
            "--input",
            "bad.csv",
            "column `speed` is not an input of the FMU",
            "voltage, ambient_temperature, load_force, air_velocity",
        ],
    );
    let missing = dir.join("missing.csv");
    refused(
        &["simulate", "--input", s(&missing)],
        &["--input", "missing.csv", "cannot read it"],
    );
    refused(
        &[
            "simulate",
            "--input",
            "docs/paper-7v-input.csv",
            "--voltage",
            "5",
        ],
        &[
            "--voltage 5",
            "gives `voltage` too",
            "leave out --voltage or the column",
        ],
    );
    refused(
        &[
            "simulate",
            "--input",
            "docs/paper-7v-input.csv",
            "--load-force",
            "5",
        ],
        &["--load-force 5", "gives `load_force` too"],
    );
    refused(
        &["simulate", "--load-force", "inf"],
        &["--load-force", "finite"],
    );
}

#[test]
fn simulate_rejects_an_fmu_that_is_not_one() {
    let dir = scratch("notfmu");
    let fake = dir.join("fake.fmu");
    std::fs::write(&fake, b"not a zip").unwrap();
    let o = run(&["simulate", "--stop-time", "1", "--fmu", s(&fake)]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("zip"));
}

/// `package` checks each binary: a text file is refused with the option,
/// the rule and the value, and no archive is written.
#[test]
fn package_refuses_a_file_that_is_no_fmu_binary() {
    let dir = scratch("notbinary");
    let fmu = dir.join("x.fmu");
    for option in ["--so", "--dll", "--dylib"] {
        let o = run(&["package", option, "README.md", "--out", s(&fmu)]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{option}: {err}");
        assert!(
            err.contains(&format!("{option} README.md: must be")),
            "{err}"
        );
        assert!(err.contains("shared library"), "{err}");
        assert!(err.contains("exporting the fmi2 functions"), "{err}");
        assert!(!fmu.exists());
    }
    // The Linux library where the Windows one belongs.
    let o = run(&["package", "--dll", s(&cdylib()), "--out", s(&fmu)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("must be a PE x86_64 shared library (win64)"),
        "{err}"
    );
    assert!(err.contains("it is an ELF x86_64 shared library"), "{err}");
}

/// `package` runs every check of `check-binary`: the native cdylib needs
/// this machine's glibc, newer than linux64's 2.17, so without
/// `--glibc-max` it is refused, naming the check and the version found.
#[test]
fn package_runs_the_full_binary_check() {
    let dir = scratch("fullcheck");
    let fmu = dir.join("x.fmu");
    let so = cdylib();
    let bytes = std::fs::read(&so).unwrap();
    let linux64 = sma_actuator_tools::binary_check::platform("linux64").unwrap();
    let report =
        sma_actuator_tools::binary_check::check_binary(&linux64, &bytes, &Default::default())
            .unwrap();
    let o = run(&["package", "--so", s(&so), "--out", s(&fmu)]);
    let err = String::from_utf8_lossy(&o.stderr);
    if report.passed() {
        println!("skipped: this machine's glibc is no newer than 2.17");
        assert!(o.status.success(), "{err}");
        return;
    }
    assert!(!o.status.success());
    assert!(!fmu.exists());
    for part in [
        "is no valid linux64 binary (1 of 9 checks failed",
        "glibc: needs a newer glibc: newest GLIBC_",
        "ceiling 2.17 (the linux64 baseline)",
    ] {
        assert!(err.contains(part), "`{part}` not in: {err}");
    }
    let o = run(&[
        "package",
        "--so",
        s(&so),
        "--glibc-max",
        &host_glibc(),
        "--out",
        s(&fmu),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("not 2.17"), "{err}");
}

/// `--binaries DIR` takes every platform folder present and says which
/// are missing; an empty folder is an error naming it.
#[test]
fn package_takes_the_platforms_of_a_binaries_folder() {
    let dir = scratch("binaries");
    let linux = dir.join("bin/linux64");
    std::fs::create_dir_all(&linux).unwrap();
    let fmu = dir.join("x.fmu");
    let o = run(&[
        "package",
        "--binaries",
        s(&dir.join("bin")),
        "--out",
        s(&fmu),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("holds none"));
    std::fs::copy(cdylib(), linux.join("SmaBipennateActuator.so")).unwrap();
    let glibc = host_glibc();
    let o = run(&[
        "package",
        "--binaries",
        s(&dir.join("bin")),
        "--glibc-max",
        &glibc,
        "--out",
        s(&fmu),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = stdout(&o);
    assert!(
        out.contains("binaries/linux64/SmaBipennateActuator.so"),
        "{out}"
    );
    assert!(
        out.contains("not in it: aarch64-linux, win64, darwin64, aarch64-darwin"),
        "{out}"
    );
    // The same binary twice is refused.
    let o = run(&[
        "package",
        "--binaries",
        s(&dir.join("bin")),
        "--so",
        s(&cdylib()),
        "--glibc-max",
        &glibc,
        "--out",
        s(&fmu),
    ]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("both the linux64 binary"));
}

/// The version in modelDescription.xml is the root Cargo.toml's, the
/// workspace's package version (docs/versions.md).
#[test]
fn fmu_version_is_the_cargo_version() {
    let manifest = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../Cargo.toml"));
    let manifest: toml::Table = manifest.unwrap().parse().unwrap();
    let version = manifest["workspace"]["package"]["version"]
        .as_str()
        .unwrap();
    let xml = sma_actuator::fmi2::MODEL_DESCRIPTION_XML;
    assert!(
        xml.contains(&format!(" version=\"{version}\"")),
        "{version}"
    );
    assert!(
        xml.contains(&format!("sma-actuator {version} ")),
        "{version}"
    );
}

/// Runs a command that must be refused: non-zero exit, a message holding
/// every one of `needles`, and no Debug dump or NaN from deep inside.
fn refused(args: &[&str], needles: &[&str]) {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} was accepted");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
    for leak in ["Protocol {", "{ ", "NaN", "panicked"] {
        assert!(!err.contains(leak), "{args:?}: `{leak}` in: {err}");
    }
}

#[test]
fn unknown_parameter_is_named_with_the_valid_names() {
    refused(
        &["simulate", "--param", "wire_diam=0.5e-3"],
        &[
            "--param",
            "`wire_diam`",
            "wire_diameter",
            "spring_stiffness",
        ],
    );
}

#[test]
fn protocol_options_name_option_rule_and_value() {
    refused(
        &["simulate", "--output-step", "0"],
        &["--output-step", "must be > 0", "got 0"],
    );
    refused(
        &["simulate", "--cycles", "0"],
        &["--cycles", "must be >= 1", "got 0"],
    );
    refused(
        &["simulate", "--stop-time", "1", "--output-step", "2"],
        &["--output-step", "--stop-time", "got 2"],
    );
}

#[test]
fn hierarchy_options_name_option_rule_and_value() {
    refused(
        &["hierarchy", "--upper-branches", "0"],
        &["--upper-branches", "must be >= 1", "got 0"],
    );
    refused(
        &["hierarchy", "--total-wire-length=-1"],
        &["--total-wire-length", "must be > 0", "got -1"],
    );
    refused(
        &["hierarchy", "--total-wire-length", "-1"],
        &["--total-wire-length", "got -1"],
    );
    refused(
        &["hierarchy", "--upper-angle-deg", "90"],
        &["--upper-angle-deg", "between 0 and 90", "got 90"],
    );
}

#[test]
fn sweep_options_name_option_rule_and_value() {
    refused(
        &["sweep", "--samples", "1"],
        &["--samples", "must be >= 2", "got 1"],
    );
    // Not an unsigned count: clap names the option and the value.
    refused(&["sweep", "--samples", "-1"], &["--samples", "'-1'"]);
    refused(
        &["sweep", "--relative-tolerance", "-1"],
        &[
            "--relative-tolerance",
            "must lie in [1e-12, 1e-3]",
            "got -1",
        ],
    );
    // clap takes -1e-6 (no plain number) for a flag: `=` passes it.
    refused(
        &["sweep", "--relative-tolerance=-1e-6"],
        &[
            "--relative-tolerance",
            "must lie in [1e-12, 1e-3]",
            "got -0.000001",
        ],
    );
    refused(
        &["sweep", "--output-step", "0"],
        &["--output-step", "must lie in (0, 1] s", "got 0"],
    );
    refused(
        &["sweep", "--output-step", "2"],
        &["--output-step", "must lie in (0, 1] s", "got 2"],
    );
    refused(&["sweep", "--threads", "-2"], &["--threads", "'-2'"]);
}

#[test]
fn envelope_options_name_option_rule_and_value() {
    refused(
        &["envelope", "--voltages", "3,inf"],
        &["--voltages", "must be finite", "got inf"],
    );
    refused(
        &["envelope", "--pulse-voltages=-inf"],
        &["--pulse-voltages", "must be finite", "got -inf"],
    );
    refused(
        &["envelope", "--duty-cycles", "0.5,1"],
        &["--duty-cycles", "strictly between 0 and 1", "got 1"],
    );
    refused(
        &["envelope", "--period", "-25"],
        &["--period", "must be > 0", "got -25"],
    );
    refused(
        &["envelope", "--duration", "0"],
        &["--duration", "must be > 0", "got 0"],
    );
}

#[test]
fn negative_voltage_needs_no_equals_sign() {
    let dir = scratch("negative");
    let (csv, png) = (dir.join("a.csv"), dir.join("a.png"));
    let o = run(&[
        "simulate",
        "--voltage",
        "-7",
        "--stop-time",
        "1",
        "--csv",
        s(&csv),
        "--plot",
        s(&png),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout(&o).contains("at -7 V"), "{}", stdout(&o));
}

#[test]
fn cycles_set_the_end_and_a_stop_time_that_cuts_one_is_an_error() {
    let dir = scratch("cycles");
    let csv = dir.join("three.csv");
    let o = run(&[
        "simulate",
        "--cycles",
        "3",
        "--output-step",
        "0.5",
        "--csv",
        s(&csv),
        "--plot",
        s(&dir.join("three.png")),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let last = text.lines().last().unwrap();
    assert!(
        last.starts_with("75,"),
        "3 cycles of 25 s end at 75 s: {last}"
    );
    let o = run(&["simulate", "--cycles", "3", "--stop-time", "50"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--stop-time 50 s ends before the last of --cycles 3 pulses ends (at 60 s): give --stop-time 75 (the end of cycle 3) or more"),
        "{err}"
    );
}

#[test]
fn a_missing_output_folder_is_created_and_said() {
    let dir = scratch("folders").join("new").join("deeper");
    let o = run(&[
        "simulate",
        "--stop-time",
        "1",
        "--csv",
        s(&dir.join("x.csv")),
        "--plot",
        s(&dir.join("x.png")),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout(&o).contains(&format!("created {}", dir.display())),
        "{}",
        stdout(&o)
    );
    assert!(dir.join("x.csv").is_file());
}
