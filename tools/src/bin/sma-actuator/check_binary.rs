//! `sma-actuator check-binary FILE`: every check of an FMU binary
//! (`sma_actuator_tools::binary_check`), one line each. Exit status 0 if
//! all pass, 1 if one fails, 2 if the file cannot be read or is no object
//! file (or the options are wrong).

use clap::Args;
use sma_actuator_tools::binary_check::{self, Options, Platform, Report, Version, PLATFORMS};
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `check-binary`.
#[derive(Args, Debug)]
pub struct CheckBinaryArgs {
    /// The shared library: an FMU's binaries/<platform>/SmaBipennateActuator.{so,dll,dylib}
    /// or a build's libsma_actuator.so.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The platform folder to check it for [default: the one its format and
    /// machine say; a universal dylib: darwin64, whose checks are those of
    /// aarch64-darwin].
    #[arg(long, value_name = "FOLDER", value_parser = PLATFORMS.map(|p| p.folder))]
    pub platform: Option<String>,
    /// Linux: the newest glibc symbol version allowed [default: the
    /// platform's, 2.17]; the native build passes this machine's glibc
    /// (`getconf GNU_LIBC_VERSION`).
    #[arg(long, value_name = "VERSION", value_parser = parse_version)]
    pub glibc_max: Option<Version>,
}

fn parse_version(s: &str) -> Result<Version, String> {
    s.parse()
}

const UNREADABLE: u8 = 2;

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
    let platform: Platform = match args.platform.as_deref() {
        Some(folder) => binary_check::platform(folder).expect("clap checked the folder"),
        None => match binary_check::infer_platforms(&bytes) {
            Ok(found) => match found.first() {
                Some(p) => *p,
                None => {
                    let what = binary_check::what_is(&bytes).unwrap_or_default();
                    let all: Vec<String> = PLATFORMS
                        .iter()
                        .map(|p| format!("{} ({})", binary_check::describe(p), p.folder))
                        .collect();
                    println!("check-binary: {file}");
                    println!(
                        "FAIL: platform: {what}: the binary of no FMU platform; expected {}",
                        all.join(", ")
                    );
                    println!("check-binary: 1 of 1 checks failed: {file} (platform)");
                    return ExitCode::FAILURE;
                }
            },
            Err(e) => return unreadable(e),
        },
    };
    let opts = Options {
        glibc_max: args.glibc_max.clone(),
    };
    let report = match binary_check::check_binary(&platform, &bytes, &opts) {
        Ok(r) => r,
        Err(e) => return unreadable(e),
    };
    print(&file.to_string(), &report, args.glibc_max.as_ref());
    if report.passed() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn print(file: &str, r: &Report, glibc_max: Option<&Version>) {
    let p = &r.platform;
    let limits = match (p.glibc_max, glibc_max) {
        (Some(_), Some(given)) => format!(", glibc <= {given} (--glibc-max)"),
        (Some(own), None) => format!(", glibc <= {own}"),
        (None, _) => String::new(),
    };
    println!(
        "check-binary: {file} as {} ({}{limits})",
        p.folder,
        binary_check::describe(p)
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
