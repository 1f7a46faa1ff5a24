//! `sma-actuator check-binary FILE`: every check of an FMU binary
//! (`sma_actuator_tools::binary_check`), one line each, as the binary of
//! its FMI version (`--fmi-version`, else what its exports say). Exit
//! status 0 if all pass, 1 if one fails, 2 if the file cannot be read or
//! is no object file (or the options are wrong).

use clap::builder::PossibleValuesParser;
use clap::Args;
use sma_actuator_tools::binary_check::{self, Fmi, Options, Platform, Report, Version, PLATFORMS};
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `check-binary`.
#[derive(Args, Debug)]
pub struct CheckBinaryArgs {
    /// The shared library: an FMU's binaries/<platform>/SmaBipennateActuator.{so,dll,dylib}
    /// or a build's libsma_actuator.so (libsma_actuator_fmi3.so).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The platform to check it for, by its FMI 2.0 folder (linux64,
    /// aarch64-linux, win64, darwin64, aarch64-darwin) or its FMI 3.0
    /// platform tuple (x86_64-linux, x86_64-windows, x86_64-darwin, ...)
    /// [default: the one its format and machine say; a universal dylib:
    /// darwin64, whose checks are those of aarch64-darwin].
    #[arg(long, value_name = "FOLDER", value_parser = PossibleValuesParser::new(binary_check::platform_names()))]
    pub platform: Option<String>,
    /// The FMI version the binary implements, 2 or 3: whose functions it
    /// must export (fmi2-exports, only-fmi2-exports or the fmi3 ones); every
    /// other check is the same [default: 3 if it exports fmi3GetVersion and
    /// not fmi2GetVersion, else 2].
    #[arg(long, value_name = "VERSION", value_parser = parse_fmi)]
    pub fmi_version: Option<Fmi>,
    /// Linux: the newest glibc symbol version allowed [default: the
    /// platform's, 2.17]; the native build passes this machine's glibc
    /// (`getconf GNU_LIBC_VERSION`).
    #[arg(long, value_name = "VERSION", value_parser = parse_version)]
    pub glibc_max: Option<Version>,
}

fn parse_version(s: &str) -> Result<Version, String> {
    s.parse()
}

fn parse_fmi(s: &str) -> Result<Fmi, String> {
    s.parse()
}

const UNREADABLE: u8 = 2;

/// The version a binary is checked as, and why (for the first line).
struct CheckedAs {
    fmi: Fmi,
    why: String,
}

/// `--fmi-version` if given, else what the exports say (the version of the
/// one `fmiXGetVersion` exported; neither or both: 2.0, the default).
fn fmi_version(
    args: &CheckBinaryArgs,
    bytes: &[u8],
) -> Result<CheckedAs, binary_check::Unreadable> {
    if let Some(fmi) = args.fmi_version {
        let why = format!("--fmi-version {}", fmi.option_value());
        return Ok(CheckedAs { fmi, why });
    }
    Ok(match binary_check::fmi_of(bytes)? {
        Some(fmi) => CheckedAs {
            fmi,
            why: format!("it exports {}", fmi.version_function()),
        },
        None => CheckedAs {
            fmi: Fmi::V2,
            why: "the default: it exports neither fmi2GetVersion nor fmi3GetVersion alone".into(),
        },
    })
}

/// Runs the command; the exit status is the outcome.
pub fn run(args: &CheckBinaryArgs) -> ExitCode {
    let file = args.file.display();
    let bytes = match std::fs::read(&args.file) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("sma-actuator check-binary: {file}: cannot read it: {e}");
            return ExitCode::from(UNREADABLE);
        }
    };
    let unreadable = |e: binary_check::Unreadable| {
        eprintln!("sma-actuator check-binary: {file}: {e}");
        ExitCode::from(UNREADABLE)
    };
    let version = match fmi_version(args, &bytes) {
        Ok(v) => v,
        Err(e) => return unreadable(e),
    };
    let platform: Platform = match args.platform.as_deref() {
        Some(name) => binary_check::platform(name).expect("clap checked the name"),
        None => match binary_check::infer_platforms(&bytes) {
            Ok(found) => match found.first() {
                Some(p) => *p,
                None => return no_platform(&file.to_string(), &bytes, version.fmi),
            },
            Err(e) => return unreadable(e),
        },
    };
    let opts = Options {
        glibc_max: args.glibc_max.clone(),
        fmi: version.fmi,
    };
    let mut report = match binary_check::check_binary(&platform, &bytes, &opts) {
        Ok(r) => r,
        Err(e) => return unreadable(e),
    };
    // A binary of the other version given: say which option checks it.
    if let Ok(Some(found)) = binary_check::fmi_of(&bytes) {
        if found != version.fmi {
            report.notes.push(format!(
                "it exports {}: an {found} binary; --fmi-version {} checks it as one",
                found.version_function(),
                found.option_value()
            ));
        }
    }
    let why = &version.why;
    print(&file.to_string(), &report, args.glibc_max.as_ref(), why);
    if report.passed() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// A binary of no platform's format and machine: one failed check.
fn no_platform(file: &str, bytes: &[u8], fmi: Fmi) -> ExitCode {
    let what = binary_check::what_is(bytes).unwrap_or_default();
    let all: Vec<String> = PLATFORMS
        .iter()
        .map(|p| format!("{} ({})", binary_check::describe(p), p.folder_for(fmi)))
        .collect();
    println!("check-binary: {file}");
    println!(
        "FAIL: platform: {what}: the binary of no FMU platform; expected {}",
        all.join(", ")
    );
    println!("check-binary: 1 of 1 checks failed: {file} (platform)");
    ExitCode::FAILURE
}

fn print(file: &str, r: &Report, glibc_max: Option<&Version>, why: &str) {
    let p = &r.platform;
    let limits = match (p.glibc_max, glibc_max) {
        (Some(_), Some(given)) => format!(", glibc <= {given} (--glibc-max)"),
        (Some(own), None) => format!(", glibc <= {own}"),
        (None, _) => String::new(),
    };
    println!(
        "check-binary: {file} as {} ({}{limits}), {} ({why})",
        r.folder(),
        binary_check::describe(p),
        r.fmi
    );
    if glibc_max.is_some() && p.glibc_max.is_none() {
        println!("        note: --glibc-max applies to Linux binaries only");
    }
    for c in &r.checks {
        let mark = if c.passed { "ok:  " } else { "FAIL:" };
        println!("{mark} {}: {}", c.name, c.detail);
    }
    for n in &r.notes {
        println!("        note: {n}");
    }
    let n = r.checks.len();
    let failed: Vec<&str> = r.failures().map(|c| c.name.as_str()).collect();
    if failed.is_empty() {
        println!("check-binary: {n} checks passed");
    } else {
        println!(
            "check-binary: {} of {n} checks failed: {file} ({})",
            failed.len(),
            failed.join(", ")
        );
    }
}
