//! Is a file the FMU binary of a platform? The `.fmu` packaging checks each
//! binary before it goes in: the object format and machine of the platform
//! (ELF x86_64 / aarch64, PE x86_64, Mach-O x86_64 + arm64, thin or fat), a
//! shared library, exporting every fmi2 function of
//! `scripts/cross/fmi2-exports.txt` (the list the cross-build checks use).

use object::read::macho::{FatArch, MachOFatFile32, MachOFatFile64};
use object::{Architecture, BinaryFormat, FileKind, Object, ObjectKind};

/// The functions every FMU binary exports, one a line.
pub const FMI2_EXPORTS: &str = include_str!("../../scripts/cross/fmi2-exports.txt");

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
}

/// Every platform of the `.fmu`, in the order of the archive.
pub const PLATFORMS: [Platform; 5] = [
    Platform {
        folder: "linux64",
        ext: "so",
        format: BinaryFormat::Elf,
        arch: Architecture::X86_64,
        min_os: "Linux x86-64 with glibc 2.17 or newer (manylinux2014: RHEL/CentOS 7, Ubuntu 14.04 and later)",
    },
    Platform {
        folder: "aarch64-linux",
        ext: "so",
        format: BinaryFormat::Elf,
        arch: Architecture::Aarch64,
        min_os: "Linux aarch64 with glibc 2.17 or newer",
    },
    Platform {
        folder: "win64",
        ext: "dll",
        format: BinaryFormat::Pe,
        arch: Architecture::X86_64,
        min_os: "Windows 10 (x64) or newer",
    },
    Platform {
        folder: "darwin64",
        ext: "dylib",
        format: BinaryFormat::MachO,
        arch: Architecture::X86_64,
        min_os: "macOS 10.12 on Intel (built and checked, not run on a Mac)",
    },
    Platform {
        folder: "aarch64-darwin",
        ext: "dylib",
        format: BinaryFormat::MachO,
        arch: Architecture::Aarch64,
        min_os: "macOS 11.0 on Apple Silicon (built and checked, not run on a Mac)",
    },
];

/// The platform of a folder name.
pub fn platform(folder: &str) -> Option<Platform> {
    PLATFORMS.iter().copied().find(|p| p.folder == folder)
}

/// Checks `bytes` as the binary of `p`; the error says what it is instead.
pub fn check(p: &Platform, bytes: &[u8]) -> Result<(), String> {
    let kind = FileKind::parse(bytes).map_err(|_| format!("not {}", describe(p)))?;
    match kind {
        FileKind::MachOFat32 => fat_slice(p, MachOFatFile32::parse(bytes), bytes),
        FileKind::MachOFat64 => fat_slice(p, MachOFatFile64::parse(bytes), bytes),
        _ => check_thin(p, bytes),
    }
}

/// What the binary of `p` must be, for messages.
pub fn describe(p: &Platform) -> String {
    let format = match p.format {
        BinaryFormat::Elf => "an ELF",
        BinaryFormat::Pe => "a PE",
        _ => "a Mach-O",
    };
    format!("{format} {:?} shared library", p.arch)
}

fn fat_slice<F: FatArch>(
    p: &Platform,
    fat: object::read::Result<object::read::macho::MachOFatFile<'_, F>>,
    bytes: &[u8],
) -> Result<(), String> {
    let fat = fat.map_err(|e| format!("a damaged universal Mach-O file ({e})"))?;
    let slice = fat
        .arches()
        .iter()
        .find(|a| a.architecture() == p.arch)
        .ok_or_else(|| format!("a universal Mach-O file without a {:?} slice", p.arch))?;
    let data = slice
        .data(bytes)
        .map_err(|e| format!("a damaged universal Mach-O file ({e})"))?;
    check_thin(p, data)
}

fn check_thin(p: &Platform, bytes: &[u8]) -> Result<(), String> {
    let file = object::File::parse(bytes).map_err(|e| format!("not {} ({e})", describe(p)))?;
    let found = (file.format(), file.architecture());
    if found != (p.format, p.arch) || file.kind() != ObjectKind::Dynamic {
        return Err(format!(
            "{:?} {:?} {:?}, not {}",
            found.0,
            found.1,
            file.kind(),
            describe(p)
        ));
    }
    let exports = file
        .exports()
        .map_err(|e| format!("unreadable export table ({e})"))?;
    let names: Vec<&[u8]> = exports.iter().map(|e| e.name()).collect();
    let prefix: &[u8] = if p.format == BinaryFormat::MachO {
        b"_"
    } else {
        b""
    };
    let missing: Vec<&str> = FMI2_EXPORTS
        .lines()
        .filter(|f| {
            !names
                .iter()
                .any(|n| n.strip_prefix(prefix) == Some(f.as_bytes()))
        })
        .collect();
    match missing.as_slice() {
        [] => Ok(()),
        m => Err(format!(
            "{} that does not export {} of the fmi2 functions ({}{})",
            describe(p),
            m.len(),
            m[..m.len().min(3)].join(", "),
            if m.len() > 3 { ", ..." } else { "" }
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_no_binary() {
        let e = check(&PLATFORMS[0], b"# README\n").unwrap_err();
        assert!(e.contains("not an ELF X86_64 shared library"), "{e}");
    }

    #[test]
    fn the_list_has_the_cs_and_me_functions() {
        // 24 common + 10 CS-only + 10 ME-only functions of fmi2Functions.h.
        assert_eq!(FMI2_EXPORTS.lines().count(), 44);
        assert!(FMI2_EXPORTS.lines().any(|l| l == "fmi2DoStep"));
        assert!(FMI2_EXPORTS.lines().any(|l| l == "fmi2GetDerivatives"));
    }

    #[test]
    fn platforms_by_folder() {
        assert_eq!(platform("win64").map(|p| p.ext), Some("dll"));
        assert!(platform("win32").is_none());
    }
}
