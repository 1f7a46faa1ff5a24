//! The Mac binary (one universal Mach-O dylib, x86_64 + arm64, for both
//! darwin64 and aarch64-darwin, x86_64-darwin and aarch64-darwin in FMI 3.0:
//! fmpy loads darwin64 on both kinds of Mac):
//! the checks a shell script once made with llvm-objdump and llvm-nm,
//! read with `object`; the page hashes of the signature stay with
//! `scripts/cross/macho-signature.py`.
//!
//! - `universal`: a fat file with exactly an x86_64 and an arm64 slice;
//! - per slice (`x86_64 ...`, `arm64 ...`): `format`, `shared-library`
//!   (64-bit `MH_DYLIB`), `fmi2-exports` and `only-fmi2-exports` (`fmi3-...`
//!   for FMI 3.0) on the export trie (what dlsym sees; older zig dropped
//!   rustc's exported symbols list and the dylib exported every Rust
//!   symbol), `external-symbols` (the external defined symbols: the same
//!   list),
//!   `no-rust-symbols`, `dylibs` (only /usr/lib/ and /System/Library/),
//!   `thread-vars` (a non-empty `__thread_vars` and
//!   `MH_HAS_TLV_DESCRIPTORS`: dyld never unloads such an image,
//!   crates/sma-instance/src/pin.rs), `min-os` (not above the platform's macOS) and, on
//!   arm64, `code-signature` (an embedded signature: Apple Silicon loads no
//!   unsigned code).

use super::symbols::{expected, export_checks, list, lossy, mangled_check};
use super::{arch_name, Fmi, Platform, Report, Unreadable, Version, PLATFORMS};
use object::macho;
use object::read::macho::{FatArch, LoadCommandVariant, MachHeader, MachOFatFile, MachOFile64};
use object::read::macho::{MachOFatFile32, MachOFatFile64};
use object::{Architecture, BinaryFormat, Endianness, FileKind, Object, ObjectSection};
use object::{ObjectSegment, ObjectSymbol, SectionFlags};
use std::collections::BTreeSet;

fn damaged(e: object::Error) -> Unreadable {
    Unreadable(format!("a damaged or truncated Mach-O file ({e})"))
}

/// The slices of a file: a thin file is its own single slice.
struct Slices<'a> {
    fat: bool,
    slices: Vec<(Architecture, &'a [u8])>,
}

fn fat_slices<'a, F: FatArch>(
    fat: object::Result<MachOFatFile<'a, F>>,
    bytes: &'a [u8],
) -> Result<Vec<(Architecture, &'a [u8])>, Unreadable> {
    let fat = fat.map_err(damaged)?;
    fat.arches()
        .iter()
        .map(|a| Ok((a.architecture(), a.data(bytes).map_err(damaged)?)))
        .collect()
}

fn slices(bytes: &[u8]) -> Result<Slices<'_>, Unreadable> {
    let kind = FileKind::parse(bytes).map_err(damaged)?;
    Ok(match kind {
        FileKind::MachOFat32 => Slices {
            fat: true,
            slices: fat_slices(MachOFatFile32::parse(bytes), bytes)?,
        },
        FileKind::MachOFat64 => Slices {
            fat: true,
            slices: fat_slices(MachOFatFile64::parse(bytes), bytes)?,
        },
        _ => {
            let file = MachOFile64::<Endianness>::parse(bytes).map_err(damaged)?;
            Slices {
                fat: false,
                slices: vec![(file.architecture(), bytes)],
            }
        }
    })
}

fn names(arches: &[Architecture]) -> String {
    let n: Vec<&str> = arches
        .iter()
        .map(|a| arch_name(BinaryFormat::MachO, *a))
        .collect();
    n.join(" + ")
}

/// The architectures of a thin or universal Mach-O file.
pub(super) fn architectures(bytes: &[u8]) -> Result<Vec<Architecture>, Unreadable> {
    Ok(slices(bytes)?.slices.iter().map(|s| s.0).collect())
}

/// The minimum macOS each slice declares (`LC_BUILD_VERSION` or
/// `LC_VERSION_MIN_MACOSX`, as the `min-os` check reads it; `None`: it
/// declares none), by architecture: what a user's Mac must run, for the
/// documentation.
pub(super) fn min_macos(bytes: &[u8]) -> Result<Vec<(Architecture, Option<Version>)>, Unreadable> {
    let mut out = Vec::new();
    for (arch, data) in slices(bytes)?.slices {
        let min = match FileKind::parse(data) {
            Ok(FileKind::MachO64) => {
                let file = MachOFile64::<Endianness>::parse(data).map_err(damaged)?;
                commands(&file, data)?.min_os
            }
            _ => None,
        };
        out.push((arch, min));
    }
    Ok(out)
}

/// `a universal Mach-O x86_64 + arm64 file`.
pub(super) fn what_is(bytes: &[u8]) -> Result<String, Unreadable> {
    if FileKind::parse(bytes) == Ok(FileKind::MachO32) {
        return Ok("a 32-bit Mach-O file".into());
    }
    let s = slices(bytes)?;
    let arches: Vec<Architecture> = s.slices.iter().map(|s| s.0).collect();
    Ok(if s.fat {
        format!("a universal Mach-O {} file", names(&arches))
    } else {
        format!("a thin Mach-O {} file", names(&arches))
    })
}

pub(super) fn check(p: &Platform, bytes: &[u8], r: &mut Report) -> Result<(), Unreadable> {
    let s = slices(bytes)?;
    let mut arches: Vec<Architecture> = s.slices.iter().map(|s| s.0).collect();
    arches.sort_by_key(|a| arch_name(BinaryFormat::MachO, *a));
    let both = [Architecture::Aarch64, Architecture::X86_64];
    let found = names(&arches);
    if s.fat && arches == both {
        r.add(
            "universal",
            true,
            format!("a fat file with the {found} slices"),
        );
    } else {
        let what = if s.fat { "universal" } else { "thin" };
        let why = match r.fmi {
            Fmi::V2 => {
                "it goes in darwin64 and aarch64-darwin: fmpy loads darwin64 on both kinds of Mac"
            }
            Fmi::V3 => {
                "it goes in x86_64-darwin and aarch64-darwin, one file as in the 2.0 archive"
            }
        };
        r.add(
            "universal",
            false,
            format!("a {what} {found} file, expected one universal arm64 + x86_64 dylib ({why})"),
        );
    }
    for (arch, data) in &s.slices {
        slice(p, *arch, data, s.fat, r)?;
    }
    Ok(())
}

/// One slice, its checks named `<arch> <check>`.
fn slice(
    p: &Platform,
    arch: Architecture,
    data: &[u8],
    fat: bool,
    r: &mut Report,
) -> Result<(), Unreadable> {
    let a = arch_name(BinaryFormat::MachO, arch);
    let prefix = format!("{a} ");
    let mac = PLATFORMS
        .iter()
        .find(|q| q.format == BinaryFormat::MachO && q.arch == arch);
    let Some(mac) = mac else {
        r.add(
            format!("{prefix}format"),
            false,
            format!("a {a} slice: no Mac platform (x86_64, arm64) has it"),
        );
        return Ok(());
    };
    if FileKind::parse(data) != Ok(FileKind::MachO64) {
        r.add(
            format!("{prefix}format"),
            false,
            "the slice is no 64-bit Mach-O file",
        );
        return Ok(());
    }
    let file = MachOFile64::<Endianness>::parse(data).map_err(damaged)?;
    let e = file.endian();
    let header = file.macho_header();
    let got = arch_name(BinaryFormat::MachO, file.architecture());
    let want = arch_name(BinaryFormat::MachO, p.arch);
    let (ok, detail) = if file.architecture() != arch {
        (
            false,
            format!("the fat header's {a} slice holds a Mach-O {got}"),
        )
    } else if !fat && arch != p.arch {
        (
            false,
            format!("a thin Mach-O {a} file, not {want} ({})", r.folder()),
        )
    } else {
        (true, format!("Mach-O 64-bit {a}"))
    };
    r.add(format!("{prefix}format"), ok, detail);
    let filetype = header.filetype(e);
    r.add(
        format!("{prefix}shared-library"),
        filetype == macho::MH_DYLIB,
        if filetype == macho::MH_DYLIB {
            "MH_DYLIB".to_string()
        } else {
            format!("file type {filetype}, not a dylib (MH_DYLIB)")
        },
    );

    let lc = commands(&file, data)?;
    let code = code_ranges(&file);
    let (exported, functions) = match &lc.trie {
        Some(t) => trie_exports(t, &code).map_err(Unreadable)?,
        None => (BTreeSet::new(), BTreeSet::new()),
    };
    let what = if lc.trie.is_some() {
        "export trie"
    } else {
        "export trie (none)"
    };
    export_checks(r, &prefix, what, &exported, &functions);

    let external: BTreeSet<String> = file
        .exports()
        .map_err(damaged)?
        .iter()
        .map(|x| unprefixed(x.name()))
        .collect();
    let expected = expected(r.fmi);
    let missing: Vec<&&str> = expected
        .iter()
        .filter(|x| !external.contains(**x))
        .collect();
    let extra: Vec<&String> = external
        .iter()
        .filter(|x| !expected.contains(x.as_str()))
        .collect();
    if missing.is_empty() && extra.is_empty() {
        r.add(
            format!("{prefix}external-symbols"),
            true,
            format!(
                "exactly the {} {}* functions",
                expected.len(),
                r.fmi.prefix()
            ),
        );
    } else {
        r.add(
            format!("{prefix}external-symbols"),
            false,
            format!(
                "{} external defined symbols, missing {}: {}; extra {}: {}",
                external.len(),
                missing.len(),
                list(&missing, 5),
                extra.len(),
                list(&extra, 5)
            ),
        );
    }
    // The undefined symbols (what the image imports), read from the symbol
    // table directly: `imports()` refuses the special library ordinals.
    let imported: Vec<String> = file
        .symbols()
        .filter(|s| s.is_undefined())
        .filter_map(|s| s.name_bytes().ok().map(unprefixed))
        .collect();
    mangled_check(
        r,
        &prefix,
        "exported, external and imported symbols",
        exported
            .iter()
            .chain(&external)
            .chain(&imported)
            .map(String::as_str),
    );

    let bad: Vec<&String> = lc
        .dylibs
        .iter()
        .filter(|d| !(d.starts_with("/usr/lib/") || d.starts_with("/System/Library/")))
        .collect();
    if bad.is_empty() {
        r.add(
            format!("{prefix}dylibs"),
            true,
            format!("only system dylibs: {}", lc.dylibs.join(" ")),
        );
    } else {
        r.add(
            format!("{prefix}dylibs"),
            false,
            format!(
                "dylibs outside /usr/lib and /System/Library: {}",
                list(&bad, 5)
            ),
        );
    }
    if let Some(id) = &lc.install_name {
        r.notes.push(format!("{a} install name: {id}"));
    }

    let tlv_size: u64 = file
        .sections()
        .filter(|s| s.name() == Ok("__thread_vars"))
        .map(|s| s.size())
        .sum();
    let flag = header.flags(e) & macho::MH_HAS_TLV_DESCRIPTORS != 0;
    let tlv_ok = tlv_size > 0 && flag;
    r.add(
        format!("{prefix}thread-vars"),
        tlv_ok,
        if tlv_ok {
            format!(
                "{} thread-local variables in __thread_vars, MH_HAS_TLV_DESCRIPTORS: dyld never unloads it",
                tlv_size / 24
            )
        } else {
            format!(
                "no thread-local variables (__thread_vars: {tlv_size} bytes, MH_HAS_TLV_DESCRIPTORS {}): dyld may unload it on dlclose",
                if flag { "set" } else { "unset" }
            )
        },
    );

    let limit: Version = mac
        .macos_min
        .unwrap_or("11.0")
        .parse()
        .expect("a platform's macos_min is a version");
    match &lc.min_os {
        Some(v) if *v <= limit => r.add(
            format!("{prefix}min-os"),
            true,
            format!(
                "minimum macOS {v}, not above {limit} ({})",
                mac.folder_for(r.fmi)
            ),
        ),
        Some(v) => r.add(
            format!("{prefix}min-os"),
            false,
            format!(
                "minimum macOS {v}, above {limit} ({}: {})",
                mac.folder_for(r.fmi),
                mac.min_os
            ),
        ),
        None => r.add(
            format!("{prefix}min-os"),
            false,
            "no LC_BUILD_VERSION for macOS nor LC_VERSION_MIN_MACOSX",
        ),
    }

    if arch == Architecture::Aarch64 {
        let (ok, detail) = match lc.signature {
            Some((off, size)) => {
                let blob = data.get(off..off.saturating_add(size));
                let magic = blob
                    .and_then(|b| b.get(..4))
                    .map(|m| u32::from_be_bytes([m[0], m[1], m[2], m[3]]));
                match magic {
                    Some(0xfade_0cc0) => (
                        true,
                        format!(
                            "embedded signature, {size} bytes (page hashes: scripts/cross/macho-signature.py)"
                        ),
                    ),
                    Some(m) => (
                        false,
                        format!("LC_CODE_SIGNATURE data is no embedded signature (magic {m:#010x})"),
                    ),
                    None => (
                        false,
                        format!("LC_CODE_SIGNATURE points past the slice ({size} bytes at {off})"),
                    ),
                }
            }
            None => (
                false,
                "no LC_CODE_SIGNATURE: Apple Silicon loads no unsigned code".to_string(),
            ),
        };
        r.add(format!("{prefix}code-signature"), ok, detail);
    }
    Ok(())
}

/// The names the export tries of a thin or universal file hold, all
/// slices together, as the export checks read them.
pub(super) fn exported(bytes: &[u8]) -> Result<BTreeSet<String>, Unreadable> {
    let mut names = BTreeSet::new();
    for (_, data) in slices(bytes)?.slices {
        if FileKind::parse(data) != Ok(FileKind::MachO64) {
            continue;
        }
        let file = MachOFile64::<Endianness>::parse(data).map_err(damaged)?;
        if let Some(trie) = commands(&file, data)?.trie {
            names.extend(trie_exports(trie, &[]).map_err(Unreadable)?.0);
        }
    }
    Ok(names)
}

/// A Mach-O symbol name without its leading underscore.
fn unprefixed(name: &[u8]) -> String {
    lossy(name.strip_prefix(b"_").unwrap_or(name))
}

/// What the load commands say.
#[derive(Default)]
struct Commands<'a> {
    dylibs: Vec<String>,
    install_name: Option<String>,
    trie: Option<&'a [u8]>,
    min_os: Option<Version>,
    signature: Option<(usize, usize)>,
}

fn version(v: u32) -> Version {
    format!("{}.{}.{}", v >> 16, (v >> 8) & 0xff, v & 0xff)
        .parse()
        .expect("three numbers")
}

fn commands<'a>(
    file: &MachOFile64<'a, Endianness>,
    data: &'a [u8],
) -> Result<Commands<'a>, Unreadable> {
    let e = file.endian();
    let mut c = Commands::default();
    let range = |off: u32, size: u32| -> Result<&'a [u8], Unreadable> {
        let (off, size) = (off as usize, size as usize);
        data.get(off..off.saturating_add(size)).ok_or_else(|| {
            Unreadable(format!(
                "a Mach-O export trie past the end ({size} bytes at {off})"
            ))
        })
    };
    let mut commands = file.macho_load_commands().map_err(damaged)?;
    while let Some(cmd) = commands.next().map_err(damaged)? {
        match cmd.variant().map_err(damaged)? {
            LoadCommandVariant::Dylib(d) => {
                c.dylibs
                    .push(lossy(cmd.string(e, d.dylib.name).map_err(damaged)?));
            }
            LoadCommandVariant::IdDylib(d) => {
                c.install_name = Some(lossy(cmd.string(e, d.dylib.name).map_err(damaged)?));
            }
            LoadCommandVariant::DyldInfo(d) if d.export_size.get(e) > 0 => {
                c.trie = Some(range(d.export_off.get(e), d.export_size.get(e))?);
            }
            LoadCommandVariant::LinkeditData(l) => match cmd.cmd() {
                macho::LC_DYLD_EXPORTS_TRIE if l.datasize.get(e) > 0 => {
                    c.trie = Some(range(l.dataoff.get(e), l.datasize.get(e))?);
                }
                macho::LC_CODE_SIGNATURE => {
                    c.signature = Some((l.dataoff.get(e) as usize, l.datasize.get(e) as usize));
                }
                _ => {}
            },
            LoadCommandVariant::BuildVersion(b) if b.platform.get(e) == macho::PLATFORM_MACOS => {
                c.min_os = Some(version(b.minos.get(e)));
            }
            LoadCommandVariant::VersionMin(v) if cmd.cmd() == macho::LC_VERSION_MIN_MACOSX => {
                c.min_os = Some(version(v.version.get(e)));
            }
            _ => {}
        }
    }
    Ok(c)
}

/// The image offsets of the sections holding code.
fn code_ranges(file: &MachOFile64<'_, Endianness>) -> Vec<(u64, u64)> {
    let base = file
        .segments()
        .find(|s| s.file_range().0 == 0 && s.file_range().1 > 0)
        .map_or(0, |s| s.address());
    let instructions = macho::S_ATTR_PURE_INSTRUCTIONS | macho::S_ATTR_SOME_INSTRUCTIONS;
    file.sections()
        .filter(|s| matches!(s.flags(), SectionFlags::MachO { flags } if flags & instructions != 0))
        .map(|s| {
            let lo = s.address().wrapping_sub(base);
            (lo, lo + s.size())
        })
        .collect()
}

fn uleb(data: &[u8], pos: &mut usize) -> Option<u64> {
    let mut value = 0u64;
    for shift in (0..64).step_by(7) {
        let byte = *data.get(*pos)?;
        *pos += 1;
        value |= u64::from(byte & 0x7f) << shift;
        if byte & 0x80 == 0 {
            return Some(value);
        }
    }
    None
}

/// The names of an export trie (underscore dropped) and those of them
/// that are regular symbols at an address in code.
fn trie_exports(
    trie: &[u8],
    code: &[(u64, u64)],
) -> Result<(BTreeSet<String>, BTreeSet<String>), String> {
    let bad = |what: &str| format!("a damaged Mach-O export trie ({what})");
    let mut exported = BTreeSet::new();
    let mut functions = BTreeSet::new();
    let mut stack: Vec<(usize, Vec<u8>)> = vec![(0, Vec::new())];
    let mut visited = 0usize;
    while let Some((node, prefix)) = stack.pop() {
        visited += 1;
        if visited > trie.len() + 1 {
            return Err(bad("a cycle"));
        }
        let mut pos = node;
        let terminal = uleb(trie, &mut pos).ok_or_else(|| bad("node past the end"))? as usize;
        let children_at = pos.saturating_add(terminal);
        if terminal > 0 {
            let flags = uleb(trie, &mut pos).ok_or_else(|| bad("flags"))? as u32;
            let name = unprefixed(&prefix);
            let kind = flags & macho::EXPORT_SYMBOL_FLAGS_KIND_MASK;
            let reexport = flags & macho::EXPORT_SYMBOL_FLAGS_REEXPORT != 0;
            if kind == macho::EXPORT_SYMBOL_FLAGS_KIND_REGULAR && !reexport {
                let address = uleb(trie, &mut pos).ok_or_else(|| bad("address"))?;
                if code.iter().any(|(lo, hi)| (*lo..*hi).contains(&address)) {
                    functions.insert(name.clone());
                }
            }
            exported.insert(name);
        }
        let mut pos = children_at;
        let count = *trie.get(pos).ok_or_else(|| bad("child count"))?;
        pos += 1;
        for _ in 0..count {
            let len = trie[pos.min(trie.len())..]
                .iter()
                .position(|&b| b == 0)
                .ok_or_else(|| bad("edge label"))?;
            let mut label = prefix.clone();
            label.extend_from_slice(&trie[pos..pos + len]);
            pos += len + 1;
            let child = uleb(trie, &mut pos).ok_or_else(|| bad("child offset"))? as usize;
            if child >= trie.len() {
                return Err(bad("child offset past the end"));
            }
            stack.push((child, label));
        }
    }
    Ok((exported, functions))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_trie() {
        // root -> "_fmi2" -> {"DoStep" at 0x100, "Reset" at 0x900}.
        let mut trie = vec![0u8, 1];
        trie.extend(b"_fmi2\0");
        trie.push(9); // the node at 9
        assert_eq!(trie.len(), 9);
        trie.extend([0u8, 2]);
        trie.extend(b"DoStep\0");
        trie.push(26);
        trie.extend(b"Reset\0");
        trie.push(31);
        assert_eq!(trie.len(), 26);
        trie.extend([3u8, 0, 0x80, 0x02, 0]); // flags 0, address 0x100, no child
        assert_eq!(trie.len(), 31);
        trie.extend([3u8, 0, 0x80, 0x12, 0]); // address 0x900
        let (all, functions) = trie_exports(&trie, &[(0x100, 0x200)]).unwrap();
        let all: Vec<&str> = all.iter().map(String::as_str).collect();
        assert_eq!(all, ["fmi2DoStep", "fmi2Reset"]);
        assert_eq!(functions.len(), 1);
        assert!(functions.contains("fmi2DoStep"));
        assert!(trie_exports(&trie[..20], &[]).is_err());
        // A child pointing back at the root: refused, not a hang.
        let cycle = [0u8, 1, b'a', 0, 0];
        assert!(trie_exports(&cycle, &[]).is_err());
    }

    #[test]
    fn versions_as_nibbles() {
        assert_eq!(version(0x000a_0c00).to_string(), "10.12.0");
        assert_eq!(version(0x000b_0000), "11.0".parse().unwrap());
    }
}
