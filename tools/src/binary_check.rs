//! The check of an FMU binary: is a file the shared library of a platform,
//! exporting the FMI 2.0 API and nothing else, loadable where the platform
//! promises? One checker for the native test build, the cross builds
//! (`scripts/cross/build-fmu-binaries.sh`) and `sma-actuator package`, which
//! runs it on every binary it packs; `sma-actuator check-binary` prints it.
//!
//! Every platform: the object format and machine, a shared library, every
//! fmi2 function of the FMU's function table exported as a function,
//! nothing else exported, no Rust-mangled symbol. Then per format:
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
use std::fmt;
use std::str::FromStr;

/// The functions every FMU binary exports (and nothing else): the names of
/// the FMU's one table of FMI functions (`sma_actuator::fmi2::machine`).
pub fn fmi2_exports() -> impl Iterator<Item = &'static str> {
    sma_actuator::fmi2::machine::FUNCTIONS.iter().map(|f| f.0)
}

/// An FMI 2.0 platform folder this project ships.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The folder under `binaries/` (FMI 2.0.5 §2.3).
    pub folder: &'static str,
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
        ext: "so",
        format: BinaryFormat::Elf,
        arch: Architecture::X86_64,
        min_os: "Linux x86-64 with glibc 2.17 or newer (manylinux2014: RHEL/CentOS 7, Ubuntu 14.04 and later)",
        glibc_max: Some("2.17"),
        macos_min: None,
    },
    Platform {
        folder: "aarch64-linux",
        ext: "so",
        format: BinaryFormat::Elf,
        arch: Architecture::Aarch64,
        min_os: "Linux aarch64 with glibc 2.17 or newer",
        glibc_max: Some("2.17"),
        macos_min: None,
    },
    Platform {
        folder: "win64",
        ext: "dll",
        format: BinaryFormat::Pe,
        arch: Architecture::X86_64,
        min_os: "Windows 10 (x64) or newer",
        glibc_max: None,
        macos_min: None,
    },
    Platform {
        folder: "darwin64",
        ext: "dylib",
        format: BinaryFormat::MachO,
        arch: Architecture::X86_64,
        min_os: "macOS 10.12 on Intel (built and checked, not run on a Mac)",
        glibc_max: None,
        macos_min: Some("10.12"),
    },
    Platform {
        folder: "aarch64-darwin",
        ext: "dylib",
        format: BinaryFormat::MachO,
        arch: Architecture::Aarch64,
        min_os: "macOS 11.0 on Apple Silicon (built and checked, not run on a Mac)",
        glibc_max: None,
        macos_min: Some("11.0"),
    },
];

/// The platform of a folder name.
pub fn platform(folder: &str) -> Option<Platform> {
    PLATFORMS.iter().copied().find(|p| p.folder == folder)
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
    pub checks: Vec<Check>,
    /// What was found beside the checks (other symbol versions, a search
    /// path, the install name).
    pub notes: Vec<String>,
}

impl Report {
    fn new(platform: Platform) -> Self {
        Self {
            platform,
            checks: Vec::new(),
            notes: Vec::new(),
        }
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

/// Checks `bytes` as the binary of `p` with the platform's limits; the
/// error says what failed and what was found.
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
    let mut report = Report::new(*p);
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
            report.add(
                "format",
                false,
                format!("{found}, not {} ({})", describe(p), p.folder),
            );
        }
    }
    Ok(report)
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
        assert_eq!(symbols::expected().len(), 44);
        assert!(fmi2_exports().any(|l| l == "fmi2DoStep"));
        assert!(fmi2_exports().any(|l| l == "fmi2GetDerivatives"));
    }

    #[test]
    fn platforms_by_folder() {
        assert_eq!(platform("win64").map(|p| p.ext), Some("dll"));
        assert!(platform("win32").is_none());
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
