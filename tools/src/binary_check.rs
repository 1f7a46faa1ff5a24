//! The check of an FMU binary: is a file the shared library of a platform,
//! exporting the API of its FMI version (2.0 or 3.0, [`Fmi`]) and nothing
//! else, loadable where the platform promises? One checker for the native
//! test build, the cross builds (`scripts/cross/build-fmu-binaries.sh`) and
//! `sma-actuator package`, which runs it on every binary it packs;
//! `sma-actuator check-binary` prints it.
//!
//! Every platform: the object format and machine, a shared library, every
//! function of the version's table exported as a function (`fmi2-exports`:
//! `sma_actuator::fmi2::machine::FUNCTIONS`; `fmi3-exports`:
//! `sma_actuator_fmi3::machine::FUNCTIONS`), nothing else exported
//! (`only-fmi2-exports`, `only-fmi3-exports`), no Rust-mangled symbol. The
//! version changes those two checks only; then per format, the same for
//! both versions:
//! - ELF ([`elf`]): no `GLIBC_x.y` symbol version newer than the ceiling
//!   (the platform's 2.17, or [`Options::glibc_max`]), NEEDED only system
//!   libraries, `DF_1_NODELETE`, a non-executable stack;
//! - PE ([`pe`]): imports only DLLs every Windows 10+ has;
//! - Mach-O ([`macho`]): one universal file with the x86_64 and arm64
//!   slices, and in each: the export trie and the external symbols, only
//!   system dylibs, thread-local variables (dyld never unloads the image),
//!   the minimum macOS, a code signature on arm64 (its page hashes:
//!   `scripts/cross/macho-signature.py`, which `object` cannot check).
//!
//! A file that is no object file at all, or whose headers are cut short,
//! is [`Unreadable`]; anything else gives a [`Report`] of checks.

mod elf;
mod macho;
mod pe;
mod symbols;

use object::{Architecture, BinaryFormat, FileKind};
use std::cmp::Ordering;
use std::collections::BTreeSet;
use std::fmt;
use std::str::FromStr;

/// The functions every FMI 2.0 binary exports (and nothing else): the
/// names of the 2.0 FMU's one table of FMI functions
/// (`sma_actuator::fmi2::machine`).
pub fn fmi2_exports() -> impl Iterator<Item = &'static str> {
    sma_actuator::fmi2::machine::FUNCTIONS.iter().map(|f| f.0)
}

/// The functions every FMI 3.0 binary exports (and nothing else): the
/// names of the 3.0 FMU's table (`sma_actuator_fmi3::machine`).
pub fn fmi3_exports() -> impl Iterator<Item = &'static str> {
    sma_actuator_fmi3::machine::FUNCTIONS.iter().map(|f| f.0)
}

/// The FMI version a binary implements: which table of functions it must
/// export. Nothing else of the check depends on it (the same glibc,
/// libraries, NODELETE, Mac slices for both).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Fmi {
    /// FMI 2.0 (the `sma-actuator` package), the default: what every
    /// check meant before there were two versions.
    #[default]
    V2,
    /// FMI 3.0 (the `sma-actuator-fmi3` package).
    V3,
}

impl Fmi {
    /// Both versions, oldest first.
    pub const ALL: [Fmi; 2] = [Fmi::V2, Fmi::V3];

    /// The prefix of its function names and of its check names: `fmi2`.
    pub fn prefix(self) -> &'static str {
        match self {
            Self::V2 => "fmi2",
            Self::V3 => "fmi3",
        }
    }

    /// The version as the standard writes it: `2.0`.
    pub fn number(self) -> &'static str {
        match self {
            Self::V2 => "2.0",
            Self::V3 => "3.0",
        }
    }

    /// The value of `--fmi-version` that names it: `2`.
    pub fn option_value(self) -> &'static str {
        match self {
            Self::V2 => "2",
            Self::V3 => "3",
        }
    }

    /// The names of the functions its binary exports, and nothing else.
    pub fn exports(self) -> Vec<&'static str> {
        match self {
            Self::V2 => fmi2_exports().collect(),
            Self::V3 => fmi3_exports().collect(),
        }
    }

    /// The function every binary of this version exports and no binary of
    /// the other: what tells the two apart (`fmi2GetVersion`).
    pub fn version_function(self) -> &'static str {
        match self {
            Self::V2 => "fmi2GetVersion",
            Self::V3 => "fmi3GetVersion",
        }
    }

    /// The other version.
    pub fn other(self) -> Fmi {
        match self {
            Self::V2 => Self::V3,
            Self::V3 => Self::V2,
        }
    }
}

impl fmt::Display for Fmi {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "FMI {}", self.number())
    }
}

impl FromStr for Fmi {
    type Err = String;
    /// `2` or `3` (`2.0`, `3.0` too): the values of `--fmi-version`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "2" | "2.0" => Ok(Self::V2),
            "3" | "3.0" => Ok(Self::V3),
            _ => Err(format!("must be 2 or 3 (FMI 2.0 or FMI 3.0); got `{s}`")),
        }
    }
}

/// A platform this project ships, with its folder in either archive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The folder under `binaries/` of an FMI 2.0 archive (FMI 2.0.5 §2.3);
    /// the platform's name in messages about a 2.0 binary.
    pub folder: &'static str,
    /// The folder under `binaries/` of an FMI 3.0 archive: its platform
    /// tuple `<arch>-<sys>` (`x86_64-linux`).
    pub tuple: &'static str,
    /// The file extension of the shared library.
    pub ext: &'static str,
    pub format: BinaryFormat,
    pub arch: Architecture,
    /// The oldest system the binary is built for.
    pub min_os: &'static str,
    /// Linux: the newest `GLIBC_` symbol version the binary may need.
    pub glibc_max: Option<&'static str>,
    /// Mac: the newest minimum macOS the slice may declare.
    pub macos_min: Option<&'static str>,
}

/// Every platform of the `.fmu`, in the order of the archive.
pub const PLATFORMS: [Platform; 5] = [
    Platform {
        folder: "linux64",
        tuple: "x86_64-linux",
        ext: "so",
        format: BinaryFormat::Elf,
        arch: Architecture::X86_64,
        min_os: "Linux x86-64 with glibc 2.17 or newer (manylinux2014: RHEL/CentOS 7, Ubuntu 14.04 and later)",
        glibc_max: Some("2.17"),
        macos_min: None,
    },
    Platform {
        folder: "aarch64-linux",
        tuple: "aarch64-linux",
        ext: "so",
        format: BinaryFormat::Elf,
        arch: Architecture::Aarch64,
        min_os: "Linux aarch64 with glibc 2.17 or newer",
        glibc_max: Some("2.17"),
        macos_min: None,
    },
    Platform {
        folder: "win64",
        tuple: "x86_64-windows",
        ext: "dll",
        format: BinaryFormat::Pe,
        arch: Architecture::X86_64,
        min_os: "Windows 10 (x64) or newer",
        glibc_max: None,
        macos_min: None,
    },
    Platform {
        folder: "darwin64",
        tuple: "x86_64-darwin",
        ext: "dylib",
        format: BinaryFormat::MachO,
        arch: Architecture::X86_64,
        min_os: "macOS 10.12 on Intel (built and checked, not run on a Mac)",
        glibc_max: None,
        macos_min: Some("10.12"),
    },
    Platform {
        folder: "aarch64-darwin",
        tuple: "aarch64-darwin",
        ext: "dylib",
        format: BinaryFormat::MachO,
        arch: Architecture::Aarch64,
        min_os: "macOS 11.0 on Apple Silicon (built and checked, not run on a Mac)",
        glibc_max: None,
        macos_min: Some("11.0"),
    },
];

impl Platform {
    /// Its folder under `binaries/` in an archive of version `fmi`.
    pub fn folder_for(&self, fmi: Fmi) -> &'static str {
        match fmi {
            Fmi::V2 => self.folder,
            Fmi::V3 => self.tuple,
        }
    }
}

/// The platform of a folder name, its FMI 2.0 folder (`linux64`) or its
/// FMI 3.0 platform tuple (`x86_64-linux`): each names one platform.
pub fn platform(name: &str) -> Option<Platform> {
    PLATFORMS
        .iter()
        .copied()
        .find(|p| p.folder == name || p.tuple == name)
}

/// Every name [`platform`] knows: the 2.0 folders, then the 3.0 tuples
/// that are not also 2.0 folders (`aarch64-linux` is both).
pub fn platform_names() -> Vec<&'static str> {
    let mut names: Vec<&'static str> = PLATFORMS.iter().map(|p| p.folder).collect();
    for p in PLATFORMS {
        if !names.contains(&p.tuple) {
            names.push(p.tuple);
        }
    }
    names
}

/// A dotted version number (`2.17`, `2.2.5`, `10.12`); `2.17` and `2.17.0`
/// compare equal.
#[derive(Clone, Debug)]
pub struct Version(Vec<u32>);

impl Version {
    fn significant(&self) -> &[u32] {
        let n = self.0.iter().rposition(|&c| c != 0).map_or(0, |i| i + 1);
        &self.0[..n]
    }
}

impl FromStr for Version {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let parts: Result<Vec<u32>, _> = s.split('.').map(str::parse).collect();
        match parts {
            Ok(p) if !s.is_empty() => Ok(Self(p)),
            _ => Err(format!("`{s}` is not a version such as 2.17")),
        }
    }
}

impl fmt::Display for Version {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.0.iter().map(u32::to_string).collect();
        f.write_str(&parts.join("."))
    }
}

impl PartialEq for Version {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Version {}
impl PartialOrd for Version {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Version {
    fn cmp(&self, other: &Self) -> Ordering {
        self.significant().cmp(other.significant())
    }
}

/// What a check may be told beyond the platform.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Linux: the newest glibc the binary may need, instead of the
    /// platform's (the native test build: this machine's glibc).
    pub glibc_max: Option<Version>,
    /// The FMI version the binary implements: whose functions it must
    /// export, and how the platform folder is spelled in messages.
    pub fmi: Fmi,
}

/// One check: a short name (`exports`, `x86_64 dylibs`), whether it
/// passed, and what was found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Check {
    pub name: String,
    pub passed: bool,
    pub detail: String,
}

/// Every check of one binary against one platform.
#[derive(Clone, Debug)]
pub struct Report {
    pub platform: Platform,
    /// The FMI version it was checked as.
    pub fmi: Fmi,
    pub checks: Vec<Check>,
    /// What was found beside the checks (other symbol versions, a search
    /// path, the install name).
    pub notes: Vec<String>,
}

impl Report {
    fn new(platform: Platform, fmi: Fmi) -> Self {
        Self {
            platform,
            fmi,
            checks: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// The platform's folder as the checked version spells it.
    pub fn folder(&self) -> &'static str {
        self.platform.folder_for(self.fmi)
    }

    /// Whether every check passed.
    pub fn passed(&self) -> bool {
        self.checks.iter().all(|c| c.passed)
    }

    /// The checks that failed.
    pub fn failures(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| !c.passed)
    }

    /// The check of that name, if it ran.
    pub fn get(&self, name: &str) -> Option<&Check> {
        self.checks.iter().find(|c| c.name == name)
    }

    fn add(&mut self, name: impl Into<String>, passed: bool, detail: impl Into<String>) {
        self.checks.push(Check {
            name: name.into(),
            passed,
            detail: detail.into(),
        });
    }

    /// The failed checks, `name: detail` joined by `; `.
    pub fn failure_summary(&self) -> String {
        let failed: Vec<String> = self
            .failures()
            .map(|c| format!("{}: {}", c.name, c.detail))
            .collect();
        failed.join("; ")
    }
}

/// The file is no object file the checker can read (not ELF, PE or
/// Mach-O, or its headers are cut short or damaged).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unreadable(pub String);

impl fmt::Display for Unreadable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Unreadable {}

/// Checks `bytes` as the FMI 2.0 binary of `p` with the platform's limits;
/// the error says what failed and what was found.
pub fn check(p: &Platform, bytes: &[u8]) -> Result<(), String> {
    match check_binary(p, bytes, &Options::default()) {
        Ok(r) if r.passed() => Ok(()),
        Ok(r) => Err(r.failure_summary()),
        Err(e) => Err(e.0),
    }
}

/// Runs every check of `p` on `bytes`.
pub fn check_binary(p: &Platform, bytes: &[u8], opts: &Options) -> Result<Report, Unreadable> {
    let kind = kind(bytes)?;
    let mut report = Report::new(*p, opts.fmi);
    match (p.format, kind) {
        (BinaryFormat::Elf, FileKind::Elf64 | FileKind::Elf32) => {
            elf::check(p, bytes, kind, opts, &mut report)?
        }
        (BinaryFormat::Pe, FileKind::Pe64 | FileKind::Pe32) => {
            pe::check(p, bytes, kind, &mut report)?
        }
        (BinaryFormat::MachO, FileKind::MachO64 | FileKind::MachOFat32 | FileKind::MachOFat64) => {
            macho::check(p, bytes, &mut report)?
        }
        _ => {
            let found = what_is(bytes)?;
            let folder = report.folder();
            report.add(
                "format",
                false,
                format!("{found}, not {} ({folder})", describe(p)),
            );
        }
    }
    Ok(report)
}

/// The names a binary exports, as its export checks read them (ELF: the
/// defined global dynamic symbols; PE: the export table; Mach-O: the
/// export tries of all slices); empty for a file of no format checked.
pub fn exported_names(bytes: &[u8]) -> Result<BTreeSet<String>, Unreadable> {
    match kind(bytes)? {
        FileKind::Elf64 => elf::exported(bytes),
        FileKind::Pe64 => pe::exported(bytes),
        FileKind::MachO64 | FileKind::MachOFat32 | FileKind::MachOFat64 => macho::exported(bytes),
        _ => Ok(BTreeSet::new()),
    }
}

/// The FMI version a binary's exports say it implements: the one whose
/// `fmiXGetVersion` it exports (`None`: neither or both). What
/// `check-binary` checks by default, and how `package` tells a 2.0 binary
/// given for a 3.0 archive (or the reverse) from a broken one.
pub fn fmi_of(bytes: &[u8]) -> Result<Option<Fmi>, Unreadable> {
    Ok(symbols::version_of(&exported_names(bytes)?))
}

/// The platforms `bytes` is a binary of by its format and machine alone
/// (a universal Mach-O file: those of its slices); empty if none.
pub fn infer_platforms(bytes: &[u8]) -> Result<Vec<Platform>, Unreadable> {
    let (format, arches) = match kind(bytes)? {
        FileKind::Elf64 => (BinaryFormat::Elf, vec![elf::architecture(bytes)?]),
        FileKind::Pe64 => (BinaryFormat::Pe, vec![pe::architecture(bytes)?]),
        FileKind::MachO64 | FileKind::MachOFat32 | FileKind::MachOFat64 => {
            (BinaryFormat::MachO, macho::architectures(bytes)?)
        }
        _ => return Ok(Vec::new()),
    };
    Ok(PLATFORMS
        .into_iter()
        .filter(|p| p.format == format && arches.contains(&p.arch))
        .collect())
}

/// The newest glibc release an ELF shared library requires, read from its
/// `.gnu.version_r` as the `glibc` check reads it (`None`: no `GLIBC_x.y`
/// at all): what `sma-actuator package` writes in the documentation, so
/// the page says what the binary needs, not what the platform aims at.
pub fn glibc_needed(bytes: &[u8]) -> Result<Option<Version>, Unreadable> {
    match kind(bytes)? {
        FileKind::Elf64 => elf::glibc_needed(bytes),
        _ => Err(Unreadable(format!(
            "{}, not a 64-bit ELF file",
            what_is(bytes)?
        ))),
    }
}

/// The minimum macOS each slice of a Mach-O file declares, by architecture
/// as Apple names it (`x86_64`, `arm64`), read as the `min-os` check reads
/// it: for the documentation `sma-actuator package` writes.
pub fn macos_min(bytes: &[u8]) -> Result<Vec<(&'static str, Option<Version>)>, Unreadable> {
    match kind(bytes)? {
        FileKind::MachO64 | FileKind::MachOFat32 | FileKind::MachOFat64 => {
            Ok(macho::min_macos(bytes)?
                .into_iter()
                .map(|(a, v)| (arch_name(BinaryFormat::MachO, a), v))
                .collect())
        }
        _ => Err(Unreadable(format!(
            "{}, not a Mach-O file",
            what_is(bytes)?
        ))),
    }
}

/// The architecture of `p` as its platform's tools write it (`x86_64`,
/// `aarch64`, `arm64` on the Mac), for text that names the platform.
pub fn arch_label(p: &Platform) -> &'static str {
    arch_name(p.format, p.arch)
}

/// What the binary of `p` must be, for messages.
pub fn describe(p: &Platform) -> String {
    let format = match p.format {
        BinaryFormat::Elf => "an ELF",
        BinaryFormat::Pe => "a PE",
        _ => "a Mach-O",
    };
    format!("{format} {} shared library", arch_name(p.format, p.arch))
}

/// What `bytes` is, for messages: `an ELF aarch64 shared library`.
pub fn what_is(bytes: &[u8]) -> Result<String, Unreadable> {
    match kind(bytes)? {
        FileKind::Elf32 | FileKind::Elf64 => elf::what_is(bytes),
        FileKind::Pe32 | FileKind::Pe64 => pe::what_is(bytes),
        FileKind::MachO32 | FileKind::MachO64 | FileKind::MachOFat32 | FileKind::MachOFat64 => {
            macho::what_is(bytes)
        }
        FileKind::Coff | FileKind::CoffBig | FileKind::CoffImport => {
            Ok("a COFF object file".into())
        }
        _ => Ok("an object file of another format".into()),
    }
}

fn kind(bytes: &[u8]) -> Result<FileKind, Unreadable> {
    FileKind::parse(bytes).map_err(|_| {
        let start: String = bytes
            .iter()
            .take(8)
            .map(|&b| {
                if b.is_ascii_graphic() || b == b' ' {
                    char::from(b)
                } else {
                    '.'
                }
            })
            .collect();
        Unreadable(format!(
            "not an ELF, PE or Mach-O file ({} bytes, starting `{start}`)",
            bytes.len()
        ))
    })
}

/// The name of an architecture as the platform's tools write it.
fn arch_name(format: BinaryFormat, arch: Architecture) -> &'static str {
    match (format, arch) {
        (BinaryFormat::MachO, Architecture::Aarch64) => "arm64",
        (_, Architecture::X86_64) => "x86_64",
        (_, Architecture::Aarch64) => "aarch64",
        (_, Architecture::I386) => "i386",
        (_, Architecture::Arm) => "arm",
        (_, Architecture::Riscv64) => "riscv64",
        (_, Architecture::PowerPc64) => "ppc64",
        (_, Architecture::PowerPc) => "ppc",
        _ => "other-architecture",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_no_binary() {
        let e = check(&PLATFORMS[0], b"# README\n").unwrap_err();
        assert!(e.contains("not an ELF, PE or Mach-O file"), "{e}");
        assert!(e.contains("starting `# README`"), "{e}");
        assert!(infer_platforms(b"# README\n").is_err());
    }

    #[test]
    fn the_list_has_the_cs_and_me_functions() {
        // 24 common + 10 CS-only + 10 ME-only functions of fmi2Functions.h.
        assert_eq!(fmi2_exports().count(), 44);
        assert_eq!(symbols::expected(Fmi::V2).len(), 44);
        assert!(fmi2_exports().any(|l| l == "fmi2DoStep"));
        assert!(fmi2_exports().any(|l| l == "fmi2GetDerivatives"));
    }

    #[test]
    fn the_fmi3_list_is_the_three_zero_table() {
        // fmi3Functions.h: 75 functions, Co-Simulation, Model Exchange and
        // Scheduled Execution together.
        assert_eq!(fmi3_exports().count(), 75);
        assert_eq!(Fmi::V3.exports().len(), 75);
        assert!(fmi3_exports().any(|l| l == "fmi3GetVersion"));
        assert!(fmi3_exports().all(|l| l.starts_with("fmi3")));
        assert_eq!(Fmi::V2.exports(), fmi2_exports().collect::<Vec<_>>());
        assert_eq!(Fmi::default(), Fmi::V2);
    }

    #[test]
    fn fmi_versions_by_value() {
        for (text, fmi) in [
            ("2", Fmi::V2),
            ("2.0", Fmi::V2),
            ("3", Fmi::V3),
            ("3.0", Fmi::V3),
        ] {
            assert_eq!(text.parse::<Fmi>(), Ok(fmi), "{text}");
        }
        for bad in ["", "1", "4", "3.1", "v3", "FMI3"] {
            let e = bad.parse::<Fmi>().unwrap_err();
            assert!(e.starts_with("must be 2 or 3"), "{e}");
            assert!(e.ends_with(&format!("got `{bad}`")), "{e}");
        }
        assert_eq!(Fmi::V3.to_string(), "FMI 3.0");
    }

    #[test]
    fn platforms_by_folder() {
        assert_eq!(platform("win64").map(|p| p.ext), Some("dll"));
        assert!(platform("win32").is_none());
        let tuples: Vec<&str> = PLATFORMS.iter().map(|p| p.folder_for(Fmi::V3)).collect();
        assert_eq!(
            tuples,
            [
                "x86_64-linux",
                "aarch64-linux",
                "x86_64-windows",
                "x86_64-darwin",
                "aarch64-darwin"
            ]
        );
        for p in PLATFORMS {
            assert_eq!(platform(p.tuple), Some(p));
            assert_eq!(p.folder_for(Fmi::V2), p.folder);
        }
        assert_eq!(platform_names().len(), 8);
        assert_eq!(describe(&PLATFORMS[0]), "an ELF x86_64 shared library");
        assert_eq!(describe(&PLATFORMS[4]), "a Mach-O arm64 shared library");
    }

    #[test]
    fn versions_compare_by_number() {
        let v = |s: &str| s.parse::<Version>().unwrap();
        assert!(v("2.2.5") < v("2.17"));
        assert!(v("2.17") < v("2.34"));
        assert_eq!(v("2.17"), v("2.17.0"));
        assert!(v("10.12") < v("11.0"));
        assert_eq!(v("2.2.5").to_string(), "2.2.5");
        for bad in ["", "2.", "two", "2.17a", "GLIBC_2.17"] {
            assert!(bad.parse::<Version>().is_err(), "{bad}");
        }
    }
}
