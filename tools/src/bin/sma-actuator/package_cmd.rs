//! `sma-actuator package`: gathers the parts of the `.fmu` of one FMI
//! version (2.0 by default, 3.0 with `--fmi-version 3`; either archive has
//! both interfaces, Co-Simulation and Model Exchange, served by the same
//! binary of each platform) and zips them.

use clap::Args;
use sma_actuator::fmi2::{variables::VARIABLES, GUID, MODEL_IDENTIFIER};
use sma_actuator_tools::binary_check::{self, Fmi, Options, Platform, Version, PLATFORMS};
use sma_actuator_tools::package::{self, Contents, Page, Variable};
use std::error::Error;
use std::path::{Path, PathBuf};

/// Options of `package`.
#[derive(Args, Debug)]
pub struct PackageArgs {
    /// The FMI version of the archive: 2 (an FMI 2.0 modelDescription.xml,
    /// binaries/linux64, win64, darwin64, ...: the sma-actuator binaries) or
    /// 3 (FMI 3.0, binaries/x86_64-linux, x86_64-windows, x86_64-darwin,
    /// ...: the sma-actuator-fmi3 binaries) [default: 2]. Every binary must
    /// be of that version.
    #[arg(long, value_name = "VERSION", value_parser = parse_fmi)]
    pub fmi_version: Option<Fmi>,
    /// Where to write the archive (one .fmu for Co-Simulation and Model
    /// Exchange) [default: target/fmu/SmaBipennateActuator.fmu; with
    /// --fmi-version 3: target/fmu/SmaBipennateActuator-fmi3.fmu].
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// A folder laid out as the archive's binaries/: every
    /// <platform>/SmaBipennateActuator.{so,dll,dylib} in it goes in,
    /// <platform> the 2.0 folder (linux64, ...) or, with --fmi-version 3,
    /// the 3.0 platform tuple (x86_64-linux, ...)
    /// (scripts/cross/build-fmu-binaries.sh writes both: binaries/ and
    /// binaries-fmi3/).
    #[arg(long, value_name = "DIR")]
    pub binaries: Option<PathBuf>,
    /// A Linux FMU library: x86_64 goes to linux64 (3.0: x86_64-linux),
    /// aarch64 to aarch64-linux [default, when no binary is given:
    /// libsma_actuator.so, with --fmi-version 3 libsma_actuator_fmi3.so,
    /// next to this executable, i.e. in the same target/release].
    #[arg(long, value_name = "PATH")]
    pub so: Vec<PathBuf>,
    /// The Windows x64 FMU library (win64; 3.0: x86_64-windows).
    #[arg(long, value_name = "PATH")]
    pub dll: Vec<PathBuf>,
    /// The Mac FMU library: one universal x86_64 + arm64 dylib, which goes
    /// to darwin64 and aarch64-darwin (3.0: x86_64-darwin and
    /// aarch64-darwin; fmpy loads darwin64 on both kinds of Mac).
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

fn parse_fmi(s: &str) -> Result<Fmi, String> {
    s.parse()
}

/// The archive being packed: what differs between the two versions, and
/// the options every binary is checked with.
struct Archive {
    fmi: Fmi,
    /// Whether `--fmi-version` named the version (else the default, 2).
    named: bool,
    model_description: &'static str,
    /// The description's GUID (2.0) or instantiationToken (3.0).
    token: &'static str,
    /// The cargo package whose cdylib is the binary, and its crate.
    package: &'static str,
    crate_name: &'static str,
    default_out: &'static str,
    opts: Options,
}

impl Archive {
    fn of(args: &PackageArgs) -> Self {
        let fmi = args.fmi_version.unwrap_or_default();
        let (model_description, token, package, crate_name, default_out) = match fmi {
            Fmi::V2 => (
                sma_actuator::fmi2::MODEL_DESCRIPTION_XML,
                GUID,
                "sma-actuator",
                "sma_actuator",
                "target/fmu/SmaBipennateActuator.fmu",
            ),
            Fmi::V3 => (
                sma_actuator_fmi3::MODEL_DESCRIPTION_XML,
                sma_actuator_fmi3::INSTANTIATION_TOKEN,
                "sma-actuator-fmi3",
                "sma_actuator_fmi3",
                "target/fmu/SmaBipennateActuator-fmi3.fmu",
            ),
        };
        Self {
            fmi,
            named: args.fmi_version.is_some(),
            model_description,
            token,
            package,
            crate_name,
            default_out,
            opts: Options {
                glibc_max: args.glibc_max.clone(),
                fmi,
            },
        }
    }

    /// The variables the page lists: the 2.0 table the 2.0 description is
    /// written from; the 3.0 description's own, read back from it.
    fn variables(&self) -> Result<Vec<Variable>, String> {
        match self.fmi {
            Fmi::V2 => Ok(VARIABLES.iter().map(Variable::from).collect()),
            Fmi::V3 => package::fmi3_variables(self.model_description),
        }
    }

    /// The file name cargo gives the cdylib for a platform of extension
    /// `ext`: `libsma_actuator_fmi3.so`, `sma_actuator_fmi3.dll`.
    fn cdylib(&self, ext: &str) -> String {
        match ext {
            "dll" => format!("{}.dll", self.crate_name),
            _ => format!("lib{}.{ext}", self.crate_name),
        }
    }

    /// How to build the version's binaries when the default one is missing.
    fn build_hint(&self) -> String {
        match self.fmi {
            Fmi::V2 => "cargo build --release".into(),
            Fmi::V3 => format!("cargo build -p {} --release", self.package),
        }
    }

    /// `--fmi-version 3`, `--fmi-version 2 (the default)`.
    fn option(&self) -> String {
        let default = if self.named { "" } else { " (the default)" };
        format!("--fmi-version {}{default}", self.fmi.option_value())
    }

    fn folder(&self, p: &Platform) -> &'static str {
        p.folder_for(self.fmi)
    }

    /// Every platform folder of this version, for messages.
    fn folders(&self) -> String {
        PLATFORMS.map(|p| self.folder(&p)).join(", ")
    }
}

/// One binary that goes in: its platform, where it came from, its bytes.
struct Binary {
    platform: Platform,
    from: String,
    bytes: Vec<u8>,
}

/// Runs the command.
pub fn run(args: &PackageArgs) -> Result<(), Box<dyn Error>> {
    let archive = Archive::of(args);
    let fmi = archive.fmi;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(archive.default_out));
    let binaries = gather(args, &archive)?;
    let modelling = read_modelling(args.modelling.as_deref())?;
    let variables = archive.variables()?;
    let interfaces = package::interfaces(archive.model_description);
    let platforms: Vec<Platform> = binaries.iter().map(|b| b.platform).collect();
    let parts: Vec<(Platform, &[u8])> = binaries
        .iter()
        .map(|b| (b.platform, b.bytes.as_slice()))
        .collect();
    // The page describes the very bytes that go in: their platforms and
    // what each needs, and the variables and interfaces of the description
    // zipped beside.
    let documentation = package::documentation_html(&Page {
        fmi,
        variables: &variables,
        token: archive.token,
        interfaces: &interfaces,
        platforms: &package::packaged(&parts)?,
        modelling: modelling.as_deref(),
    });
    package::write_fmu(
        &out,
        &Contents {
            fmi,
            model_description: archive.model_description,
            binaries: &parts,
            documentation: &documentation,
            licenses: &package::LICENSES,
        },
    )?;
    println!(
        "wrote {} ({fmi} {}; {} variables, {} {}) with",
        out.display(),
        interfaces.join(" + "),
        variables.len(),
        package::token_name(fmi),
        archive.token
    );
    for b in &binaries {
        println!(
            "  {} from {}",
            package::platform_entry(&b.platform, fmi),
            b.from
        );
    }
    let absent: Vec<&str> = PLATFORMS
        .iter()
        .filter(|p| !platforms.contains(p))
        .map(|p| archive.folder(p))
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
fn gather(args: &PackageArgs, archive: &Archive) -> Result<Vec<Binary>, Box<dyn Error>> {
    let mut found = Vec::new();
    if let Some(dir) = &args.binaries {
        found.extend(from_folder(dir, archive)?);
    }
    let given = args.so.iter().map(|p| ("--so", p));
    let given = given.chain(args.dll.iter().map(|p| ("--dll", p)));
    for (option, path) in given.chain(args.dylib.iter().map(|p| ("--dylib", p))) {
        found.extend(from_option(option, path, archive)?);
    }
    if found.is_empty() {
        if let Some(dir) = &args.binaries {
            return Err(format!(
                "--binaries {}: must hold <platform>/{MODEL_IDENTIFIER}.<ext> for at least one of {}; it holds none{}",
                dir.display(),
                archive.folders(),
                other_layout(dir, archive)
            )
            .into());
        }
        let so = beside_executable(&archive.cdylib("so"))?;
        found.extend(from_option("--so", &so, archive)?);
    }
    for (i, b) in found.iter().enumerate() {
        if let Some(a) = found[..i].iter().find(|a| a.platform == b.platform) {
            return Err(format!(
                "{} and {} are both the {} binary: give one",
                a.from,
                b.from,
                archive.folder(&b.platform)
            )
            .into());
        }
    }
    found.sort_by_key(|b| PLATFORMS.iter().position(|p| *p == b.platform));
    Ok(found)
}

/// What a `--binaries` folder holding none of this version's folders holds
/// of the other version's (the 2.0 layout given to a 3.0 archive), for the
/// error; empty if nothing.
fn other_layout(dir: &Path, archive: &Archive) -> String {
    let other = archive.fmi.other();
    let held: Vec<&str> = PLATFORMS
        .iter()
        .map(|p| p.folder_for(other))
        .filter(|f| dir.join(f).is_dir())
        .collect();
    if held.is_empty() {
        return String::new();
    }
    format!(
        " (it holds {}: the folders of an {other} archive, --fmi-version {})",
        held.join(", "),
        other.option_value()
    )
}

/// A binary of the other FMI version is the wrong file, not a broken one:
/// said so, with what was found and what to give, before the checks would
/// list every export it lacks.
fn version_check(p: &Platform, from: &str, bytes: &[u8], archive: &Archive) -> Result<(), String> {
    let fmi = archive.fmi;
    match binary_check::fmi_of(bytes) {
        Ok(Some(found)) if found != fmi => Err(format!(
            "{from}: an {found} binary (it exports {}), but {} packs {fmi} binaries: \
             give the {} library (`{}`: {}), or package this one with --fmi-version {}",
            found.version_function(),
            archive.option(),
            archive.package,
            archive.build_hint(),
            archive.cdylib(p.ext),
            found.option_value()
        )),
        _ => Ok(()),
    }
}

/// Every check of `binary_check` on the binary of `p` (as one of the
/// archive's version); the error names the file (`from`), each failed
/// check and what it found.
fn full_check(p: &Platform, from: &str, bytes: &[u8], archive: &Archive) -> Result<(), String> {
    version_check(p, from, bytes, archive)?;
    let opts = &archive.opts;
    let folder = archive.folder(p);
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
                         the {folder} binary needs {needs}, which documentation/index.html states"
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
                "{from} is no valid {folder} binary ({} of {} checks failed; `sma-actuator check-binary{}` lists them all): {}{hint}",
                report.failures().count(),
                report.checks.len(),
                check_option(archive.fmi),
                report.failure_summary()
            ))
        }
        Err(e) => Err(format!(
            "{from}: must be {} exporting the {} functions; it is {e}",
            binary_check::describe(p),
            archive.fmi.prefix()
        )),
    }
}

/// The option `check-binary` needs to check a binary as `fmi`: none for
/// 2.0, its default.
fn check_option(fmi: Fmi) -> &'static str {
    match fmi {
        Fmi::V2 => "",
        Fmi::V3 => " --fmi-version 3",
    }
}

/// The binaries under `dir`/<platform>/ (the version's folder names), each
/// checked for its platform.
fn from_folder(dir: &Path, archive: &Archive) -> Result<Vec<Binary>, Box<dyn Error>> {
    let mut out = Vec::new();
    for p in PLATFORMS {
        let path = dir
            .join(archive.folder(&p))
            .join(format!("{MODEL_IDENTIFIER}.{}", p.ext));
        if !path.exists() {
            continue;
        }
        let bytes = std::fs::read(&path)
            .map_err(|e| format!("--binaries {}: {}: {e}", dir.display(), path.display()))?;
        let from = format!("--binaries {}", path.display());
        full_check(&p, &from, &bytes, archive)?;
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
fn from_option(
    option: &str,
    path: &Path,
    archive: &Archive,
) -> Result<Vec<Binary>, Box<dyn Error>> {
    let ext = option.trim_start_matches('-');
    let bytes = std::fs::read(path).map_err(|e| {
        format!(
            "{option} {}: cannot read it: {e} (run `{}` first)",
            path.display(),
            archive.build_hint()
        )
    })?;
    let kinds: Vec<Platform> = PLATFORMS.into_iter().filter(|p| p.ext == ext).collect();
    let wanted = || {
        let w: Vec<String> = kinds
            .iter()
            .map(|p| format!("{} ({})", binary_check::describe(p), archive.folder(p)))
            .collect();
        w.join(" or ")
    };
    let prefix = archive.fmi.prefix();
    let from = format!("{option} {}", path.display());
    let fits: Vec<Platform> = binary_check::infer_platforms(&bytes)
        .map_err(|e| {
            format!(
                "{from}: must be {} exporting the {prefix} functions; it is {e}",
                wanted()
            )
        })?
        .into_iter()
        .filter(|p| p.ext == ext)
        .collect();
    if fits.is_empty() {
        let what = binary_check::what_is(&bytes).unwrap_or_else(|e| e.0);
        return Err(format!(
            "{from}: must be {} exporting the {prefix} functions; it is {what}",
            wanted()
        )
        .into());
    }
    let mut out = Vec::new();
    for p in fits {
        full_check(&p, &from, &bytes, archive)?;
        out.push(Binary {
            platform: p,
            from: from.clone(),
            bytes: bytes.clone(),
        });
    }
    Ok(out)
}

/// The cdylib (`libsma_actuator.so`, `libsma_actuator_fmi3.so`) in the
/// folder of the running executable: cargo puts the bin and the cdylibs
/// of the packages it builds with one profile side by side (the 3.0 one
/// only when asked for, `-p sma-actuator-fmi3`: it is no default member).
fn beside_executable(cdylib: &str) -> Result<PathBuf, Box<dyn Error>> {
    let exe = std::env::current_exe()?;
    let dir = exe.parent().ok_or("the executable has no folder")?;
    Ok(dir.join(cdylib))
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
