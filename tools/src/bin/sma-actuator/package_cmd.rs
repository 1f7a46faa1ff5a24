//! `sma-actuator package`: gathers the parts of the `.fmu` (one archive
//! with both FMI 2.0 interfaces, Co-Simulation and Model Exchange, served
//! by the same binary of each platform) and zips them.

use clap::Args;
use sma_actuator::fmi2::{variables::VARIABLES, GUID, MODEL_DESCRIPTION_XML, MODEL_IDENTIFIER};
use sma_actuator_tools::binary_check::{self, Options, Platform, Version, PLATFORMS};
use sma_actuator_tools::package::{self, Contents};
use std::error::Error;
use std::path::{Path, PathBuf};

/// The cdylib cargo builds for the crate.
const CDYLIB: &str = "libsma_actuator.so";

/// Options of `package`.
#[derive(Args, Debug)]
pub struct PackageArgs {
    /// Where to write the archive (one .fmu for Co-Simulation and Model
    /// Exchange).
    #[arg(
        long,
        value_name = "PATH",
        default_value = "target/fmu/SmaBipennateActuator.fmu"
    )]
    pub out: PathBuf,
    /// A folder laid out as the archive's binaries/: every
    /// <platform>/SmaBipennateActuator.{so,dll,dylib} in it goes in
    /// (scripts/cross/build-fmu-binaries.sh writes one).
    #[arg(long, value_name = "DIR")]
    pub binaries: Option<PathBuf>,
    /// A Linux FMU library: x86_64 goes to linux64, aarch64 to
    /// aarch64-linux [default, when no binary is given: libsma_actuator.so
    /// next to this executable, i.e. in the same target/release].
    #[arg(long, value_name = "PATH")]
    pub so: Vec<PathBuf>,
    /// The Windows x64 FMU library (win64).
    #[arg(long, value_name = "PATH")]
    pub dll: Vec<PathBuf>,
    /// The Mac FMU library: one universal x86_64 + arm64 dylib, which goes
    /// to darwin64 and aarch64-darwin (fmpy loads darwin64 on both kinds of Mac).
    #[arg(long, value_name = "PATH")]
    pub dylib: Vec<PathBuf>,
    /// Linux binaries: the newest glibc symbol version allowed [default:
    /// the platform's, 2.17]. Every binary gets the checks of
    /// `sma-actuator check-binary`; a native build needs this machine's
    /// glibc here (`getconf GNU_LIBC_VERSION`), and the .fmu then runs
    /// only where glibc is as new as the binary needs, which
    /// documentation/index.html states (read from the binary).
    #[arg(long, value_name = "VERSION", value_parser = parse_version)]
    pub glibc_max: Option<Version>,
    /// Modelling notes for documentation/index.html (which also lists the
    /// packaged platforms, what each binary needs, and both interfaces): an
    /// HTML fragment, or Markdown if the name ends in .md [default:
    /// docs/modelling.html, else docs/modelling.md; a placeholder pointing
    /// to the README if neither].
    #[arg(long, value_name = "PATH")]
    pub modelling: Option<PathBuf>,
}

fn parse_version(s: &str) -> Result<Version, String> {
    s.parse()
}

/// One binary that goes in: its platform, where it came from, its bytes.
struct Binary {
    platform: Platform,
    from: String,
    bytes: Vec<u8>,
}

/// Runs the command.
pub fn run(args: &PackageArgs) -> Result<(), Box<dyn Error>> {
    let binaries = gather(args)?;
    let modelling = read_modelling(args.modelling.as_deref())?;
    let platforms: Vec<Platform> = binaries.iter().map(|b| b.platform).collect();
    let parts: Vec<(Platform, &[u8])> = binaries
        .iter()
        .map(|b| (b.platform, b.bytes.as_slice()))
        .collect();
    // The page describes the very bytes that go in: their platforms and
    // what each needs, and the interfaces of the description zipped beside.
    let documentation = package::documentation_html(
        VARIABLES,
        GUID,
        &package::interfaces(MODEL_DESCRIPTION_XML),
        &package::packaged(&parts)?,
        modelling.as_deref(),
    );
    package::write_fmu(
        &args.out,
        &Contents {
            model_description: MODEL_DESCRIPTION_XML,
            binaries: &parts,
            documentation: &documentation,
            licenses: &package::LICENSES,
        },
    )?;
    println!(
        "wrote {} (FMI 2.0 {}; {} variables, GUID {GUID}) with",
        args.out.display(),
        package::interfaces(MODEL_DESCRIPTION_XML).join(" + "),
        VARIABLES.len()
    );
    for b in &binaries {
        println!("  {} from {}", package::platform_entry(&b.platform), b.from);
    }
    let absent: Vec<&str> = PLATFORMS
        .iter()
        .filter(|p| !platforms.contains(p))
        .map(|p| p.folder)
        .collect();
    if !absent.is_empty() {
        println!(
            "  not in it: {} (scripts/cross/build-fmu-binaries.sh builds them; \
             scripts/cross/install-toolchains.sh installs the toolchains)",
            absent.join(", ")
        );
    }
    Ok(())
}

/// Every binary the options name, checked, each platform once.
fn gather(args: &PackageArgs) -> Result<Vec<Binary>, Box<dyn Error>> {
    let opts = Options {
        glibc_max: args.glibc_max.clone(),
    };
    let mut found = Vec::new();
    if let Some(dir) = &args.binaries {
        found.extend(from_folder(dir, &opts)?);
    }
    let given = args.so.iter().map(|p| ("--so", p));
    let given = given.chain(args.dll.iter().map(|p| ("--dll", p)));
    for (option, path) in given.chain(args.dylib.iter().map(|p| ("--dylib", p))) {
        found.extend(from_option(option, path, &opts)?);
    }
    if found.is_empty() {
        if args.binaries.is_some() {
            let dir = args.binaries.as_deref().unwrap_or(Path::new("")).display();
            return Err(format!(
                "--binaries {dir}: must hold <platform>/{MODEL_IDENTIFIER}.<ext> for at least one of {}; it holds none",
                folders()
            )
            .into());
        }
        found.extend(from_option("--so", &beside_executable()?, &opts)?);
    }
    for (i, b) in found.iter().enumerate() {
        if let Some(a) = found[..i].iter().find(|a| a.platform == b.platform) {
            return Err(format!(
                "{} and {} are both the {} binary: give one",
                a.from, b.from, b.platform.folder
            )
            .into());
        }
    }
    found.sort_by_key(|b| PLATFORMS.iter().position(|p| *p == b.platform));
    Ok(found)
}

fn folders() -> String {
    PLATFORMS.map(|p| p.folder).join(", ")
}

/// Every check of `binary_check` on the binary of `p`; the error names
/// the file (`from`), each failed check and what it found.
fn full_check(p: &Platform, from: &str, bytes: &[u8], opts: &Options) -> Result<(), String> {
    match binary_check::check_binary(p, bytes, opts) {
        Ok(report) if report.passed() => {
            if let (Some(given), Some(own)) = (&opts.glibc_max, p.glibc_max) {
                if own.parse::<Version>().is_ok_and(|own| *given > own) {
                    let needs = binary_check::glibc_needed(bytes)
                        .ok()
                        .flatten()
                        .map_or("no versioned glibc".into(), |v| format!("glibc {v}"));
                    eprintln!(
                        "note: {from}: checked against glibc {given} (--glibc-max), not {own}: \
                         the {} binary needs {needs}, which documentation/index.html states",
                        p.folder
                    );
                }
            }
            Ok(())
        }
        Ok(report) => {
            let hint = if report.get("glibc").is_some_and(|c| !c.passed) {
                " (a build for this machine: give --glibc-max with its glibc, \
                 `getconf GNU_LIBC_VERSION`; the portable one: scripts/cross/build-fmu-binaries.sh)"
            } else {
                ""
            };
            Err(format!(
                "{from} is no valid {} binary ({} of {} checks failed; `sma-actuator check-binary` lists them all): {}{hint}",
                p.folder,
                report.failures().count(),
                report.checks.len(),
                report.failure_summary()
            ))
        }
        Err(e) => Err(format!(
            "{from}: must be {} exporting the fmi2 functions; it is {e}",
            binary_check::describe(p)
        )),
    }
}

/// The binaries under `dir`/<platform>/, each checked for its platform.
fn from_folder(dir: &Path, opts: &Options) -> Result<Vec<Binary>, Box<dyn Error>> {
    let mut out = Vec::new();
    for p in PLATFORMS {
        let path = dir
            .join(p.folder)
            .join(format!("{MODEL_IDENTIFIER}.{}", p.ext));
        if !path.exists() {
            continue;
        }
        let bytes = std::fs::read(&path)
            .map_err(|e| format!("--binaries {}: {}: {e}", dir.display(), path.display()))?;
        let from = format!("--binaries {}", path.display());
        full_check(&p, &from, &bytes, opts)?;
        out.push(Binary {
            platform: p,
            from,
            bytes,
        });
    }
    Ok(out)
}

/// The binary of one `--so`/`--dll`/`--dylib` option: for every platform of
/// that kind its format and machine say (a universal dylib: two), checked.
fn from_option(option: &str, path: &Path, opts: &Options) -> Result<Vec<Binary>, Box<dyn Error>> {
    let ext = option.trim_start_matches('-');
    let bytes = std::fs::read(path).map_err(|e| {
        format!(
            "{option} {}: cannot read it: {e} (run `cargo build --release` first)",
            path.display()
        )
    })?;
    let kinds: Vec<Platform> = PLATFORMS.into_iter().filter(|p| p.ext == ext).collect();
    let wanted = || {
        let w: Vec<String> = kinds
            .iter()
            .map(|p| format!("{} ({})", binary_check::describe(p), p.folder))
            .collect();
        w.join(" or ")
    };
    let from = format!("{option} {}", path.display());
    let fits: Vec<Platform> = binary_check::infer_platforms(&bytes)
        .map_err(|e| {
            format!(
                "{from}: must be {} exporting the fmi2 functions; it is {e}",
                wanted()
            )
        })?
        .into_iter()
        .filter(|p| p.ext == ext)
        .collect();
    if fits.is_empty() {
        let what = binary_check::what_is(&bytes).unwrap_or_else(|e| e.0);
        return Err(format!(
            "{from}: must be {} exporting the fmi2 functions; it is {what}",
            wanted()
        )
        .into());
    }
    let mut out = Vec::new();
    for p in fits {
        full_check(&p, &from, &bytes, opts)?;
        out.push(Binary {
            platform: p,
            from: from.clone(),
            bytes: bytes.clone(),
        });
    }
    Ok(out)
}

/// `libsma_actuator.so` in the folder of the running executable: cargo puts
/// the bin and the cdylib of one profile side by side.
fn beside_executable() -> Result<PathBuf, Box<dyn Error>> {
    let exe = std::env::current_exe()?;
    let dir = exe.parent().ok_or("the executable has no folder")?;
    Ok(dir.join(CDYLIB))
}

/// Where the modelling notes are looked for when `--modelling` is not given.
const MODELLING: [&str; 2] = ["docs/modelling.html", "docs/modelling.md"];

/// The modelling notes as HTML, or `None` (with a note) when there are none.
/// A path given explicitly must exist.
fn read_modelling(given: Option<&Path>) -> Result<Option<String>, Box<dyn Error>> {
    let path = match given {
        Some(p) => p.to_path_buf(),
        None => match MODELLING.iter().map(PathBuf::from).find(|p| p.exists()) {
            Some(p) => p,
            None => {
                eprintln!(
                    "note: neither {} found; documentation/index.html gets a placeholder",
                    MODELLING.join(" nor ")
                );
                return Ok(None);
            }
        },
    };
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read the modelling notes {}: {e}", path.display()))?;
    let markdown = path.extension().is_some_and(|e| e == "md");
    Ok(Some(if markdown {
        package::markdown_fragment(&text)
    } else {
        text
    }))
}
