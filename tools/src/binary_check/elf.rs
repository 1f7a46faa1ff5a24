//! The Linux binary (ELF, x86_64 or aarch64): the checks shell scripts once
//! made with binutils (nm, objdump, readelf), read with `object`.
//!
//! - `format`, `shared-library`: ELF64 little-endian of the platform's
//!   machine, `ET_DYN` and no position-independent executable;
//! - `fmi2-exports`, `only-fmi2-exports` (`fmi3-...` for FMI 3.0): the
//!   dynamic symbol table's defined global symbols (without the absolute
//!   ones, the names of symbol versions) are exactly the functions of the
//!   version's table, each `STT_FUNC` in an executable section;
//! - `no-rust-symbols`: no dynamic symbol, defined or undefined, mangled;
//! - `glibc`: no `GLIBC_x.y` in `.gnu.version_r` newer than the ceiling
//!   (nor `GLIBC_PRIVATE`);
//! - `needed`: `DT_NEEDED` only libc, libm, libgcc_s, the loader, and what
//!   glibc before 2.34 kept apart (libpthread, libdl, librt);
//! - `nodelete`: `DT_FLAGS_1` has `DF_1_NODELETE` (build.rs links with
//!   `-z nodelete`): dlclose never unloads the library (crates/sma-instance/src/pin.rs);
//! - `stack`: a `PT_GNU_STACK` without `PF_X`: glibc 2.41 and newer refuse
//!   to dlopen a library that asks for an executable stack.

use super::symbols::{export_checks, list, lossy, mangled_check};
use super::{arch_name, Options, Platform, Report, Unreadable, Version};
use object::elf;
use object::read::elf::{Dyn, ElfFile64, FileHeader, ProgramHeader, SectionHeader, Sym};
use object::read::elf::{SectionTable, VersionTable};
use object::{Architecture, BinaryFormat, Endianness, FileKind, SectionIndex, SymbolIndex};
use std::collections::{BTreeMap, BTreeSet};

type Elf = elf::FileHeader64<Endianness>;

/// The libraries a portable `.so` may need.
fn allowed_needed(name: &str) -> bool {
    const SYSTEM: [&str; 6] = [
        "libc.so.6",
        "libm.so.6",
        "libgcc_s.so.1",
        "libpthread.so.0",
        "libdl.so.2",
        "librt.so.1",
    ];
    if SYSTEM.contains(&name) {
        return true;
    }
    // ld-linux-x86-64.so.2, ld-linux-aarch64.so.1: ld-linux[-a-z0-9_.]*.so.N
    name.strip_prefix("ld-linux")
        .and_then(|rest| rest.rsplit_once(".so."))
        .is_some_and(|(mid, n)| {
            mid.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "-_.".contains(c))
                && !n.is_empty()
                && n.chars().all(|c| c.is_ascii_digit())
        })
}

fn damaged(e: object::Error) -> Unreadable {
    Unreadable(format!("a damaged or truncated ELF file ({e})"))
}

fn parse(bytes: &[u8]) -> Result<ElfFile64<'_, Endianness>, Unreadable> {
    ElfFile64::parse(bytes).map_err(damaged)
}

fn machine_arch(machine: u16) -> Architecture {
    match machine {
        elf::EM_X86_64 => Architecture::X86_64,
        elf::EM_AARCH64 => Architecture::Aarch64,
        elf::EM_386 => Architecture::I386,
        elf::EM_ARM => Architecture::Arm,
        elf::EM_RISCV => Architecture::Riscv64,
        elf::EM_PPC64 => Architecture::PowerPc64,
        _ => Architecture::Unknown,
    }
}

fn machine_name(machine: u16) -> String {
    match machine_arch(machine) {
        Architecture::Unknown => format!("e_machine {machine}"),
        a => arch_name(BinaryFormat::Elf, a).to_string(),
    }
}

fn type_name(e_type: u16) -> String {
    match e_type {
        elf::ET_DYN => "shared library".into(),
        elf::ET_EXEC => "executable".into(),
        elf::ET_REL => "relocatable object".into(),
        elf::ET_CORE => "core dump".into(),
        t => format!("file of e_type {t}"),
    }
}

/// The machine of a 64-bit ELF file.
pub(super) fn architecture(bytes: &[u8]) -> Result<Architecture, Unreadable> {
    let file = parse(bytes)?;
    Ok(machine_arch(file.elf_header().e_machine(file.endian())))
}

/// `an ELF aarch64 shared library`.
pub(super) fn what_is(bytes: &[u8]) -> Result<String, Unreadable> {
    if FileKind::parse(bytes) == Ok(FileKind::Elf32) {
        return Ok("a 32-bit ELF file".into());
    }
    let file = parse(bytes)?;
    let h = file.elf_header();
    let e = file.endian();
    Ok(format!(
        "an ELF {} {}",
        machine_name(h.e_machine(e)),
        type_name(h.e_type(e))
    ))
}

/// The dynamic section's entries: NEEDED, RPATH/RUNPATH, FLAGS_1.
#[derive(Default)]
struct Dynamic {
    present: bool,
    needed: Vec<String>,
    search_paths: Vec<String>,
    flags_1: Option<u64>,
}

fn dynamic(
    sections: &SectionTable<'_, Elf>,
    e: Endianness,
    bytes: &[u8],
) -> object::Result<Dynamic> {
    let mut d = Dynamic::default();
    let Some((entries, link)) = sections.dynamic(e, bytes)? else {
        return Ok(d);
    };
    d.present = true;
    let strings = sections.strings(e, bytes, link)?;
    for entry in entries {
        match entry.tag32(e) {
            Some(elf::DT_NULL) => break,
            Some(elf::DT_NEEDED) => d.needed.push(lossy(entry.string(e, strings)?)),
            Some(tag @ (elf::DT_RPATH | elf::DT_RUNPATH)) => {
                let kind = if tag == elf::DT_RPATH {
                    "RPATH"
                } else {
                    "RUNPATH"
                };
                let path = lossy(entry.string(e, strings)?);
                d.search_paths.push(format!("{kind} {path}"));
            }
            Some(elf::DT_FLAGS_1) => d.flags_1 = Some(entry.d_val(e)),
            _ => {}
        }
    }
    Ok(d)
}

/// The `DF_1_*` flags by name, as readelf writes them.
fn flags_1_names(flags: u64) -> String {
    const NAMES: [(u32, &str); 12] = [
        (elf::DF_1_NOW, "NOW"),
        (elf::DF_1_GLOBAL, "GLOBAL"),
        (elf::DF_1_GROUP, "GROUP"),
        (elf::DF_1_NODELETE, "NODELETE"),
        (elf::DF_1_LOADFLTR, "LOADFLTR"),
        (elf::DF_1_INITFIRST, "INITFIRST"),
        (elf::DF_1_NOOPEN, "NOOPEN"),
        (elf::DF_1_ORIGIN, "ORIGIN"),
        (elf::DF_1_DIRECT, "DIRECT"),
        (elf::DF_1_INTERPOSE, "INTERPOSE"),
        (elf::DF_1_NODEFLIB, "NODEFLIB"),
        (elf::DF_1_PIE, "PIE"),
    ];
    let mut rest = flags;
    let mut names: Vec<String> = Vec::new();
    for (bit, name) in NAMES {
        if flags & u64::from(bit) != 0 {
            names.push(name.into());
            rest &= !u64::from(bit);
        }
    }
    if rest != 0 {
        names.push(format!("{rest:#x}"));
    }
    names.join(" ")
}

/// The dynamic symbols: what the library exports (defined global
/// symbols, not absolute), which of them are functions in code, every
/// name (for the mangling check), and each undefined one's version.
#[derive(Default)]
struct Symbols {
    exported: BTreeSet<String>,
    functions: BTreeSet<String>,
    all: Vec<String>,
    /// version name -> undefined symbols that need it.
    by_version: BTreeMap<String, BTreeSet<String>>,
}

fn symbols(
    sections: &SectionTable<'_, Elf>,
    e: Endianness,
    bytes: &[u8],
) -> object::Result<Symbols> {
    let mut s = Symbols::default();
    let table = sections.symbols(e, bytes, elf::SHT_DYNSYM)?;
    let versions: Option<VersionTable<'_, Elf>> = sections.versions(e, bytes)?;
    for (i, sym) in table.iter().enumerate().skip(1) {
        let name = lossy(sym.name(e, table.strings())?);
        let shndx = sym.st_shndx(e);
        if sym.is_undefined(e) {
            if let Some(v) = &versions {
                if let Some(version) = v.version(v.version_index(e, SymbolIndex(i)))? {
                    let entry = s.by_version.entry(lossy(version.name())).or_default();
                    entry.insert(name.clone());
                }
            }
        } else {
            let global = matches!(
                sym.st_bind(),
                elf::STB_GLOBAL | elf::STB_WEAK | elf::STB_GNU_UNIQUE
            );
            let visible = matches!(sym.st_visibility(), elf::STV_DEFAULT | elf::STV_PROTECTED);
            if global && visible && shndx != elf::SHN_ABS {
                let in_code = shndx != elf::SHN_COMMON
                    && shndx < elf::SHN_LORESERVE
                    && sections
                        .section(SectionIndex(usize::from(shndx)))
                        .is_ok_and(|h| h.sh_flags(e) & u64::from(elf::SHF_EXECINSTR) != 0);
                let function = matches!(sym.st_type(), elf::STT_FUNC | elf::STT_GNU_IFUNC);
                if function && in_code {
                    s.functions.insert(name.clone());
                }
                s.exported.insert(name.clone());
            }
        }
        s.all.push(name);
    }
    Ok(s)
}

/// The names a 64-bit ELF file exports, as the export checks read them.
pub(super) fn exported(bytes: &[u8]) -> Result<BTreeSet<String>, Unreadable> {
    let file = parse(bytes)?;
    let syms = symbols(file.elf_section_table(), file.endian(), bytes).map_err(damaged)?;
    Ok(syms.exported)
}

/// The symbol versions `.gnu.version_r` requires, by library.
fn version_needs(
    sections: &SectionTable<'_, Elf>,
    e: Endianness,
    bytes: &[u8],
) -> object::Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    let Some((mut needs, link)) = sections.gnu_verneed(e, bytes)? else {
        return Ok(out);
    };
    let strings = sections.strings(e, bytes, link)?;
    while let Some((need, mut aux)) = needs.next()? {
        let file = lossy(need.file(e, strings)?);
        while let Some(a) = aux.next()? {
            out.push((file.clone(), lossy(a.name(e, strings)?)));
        }
    }
    Ok(out)
}

pub(super) fn check(
    p: &Platform,
    bytes: &[u8],
    kind: FileKind,
    opts: &Options,
    r: &mut Report,
) -> Result<(), Unreadable> {
    if kind == FileKind::Elf32 {
        r.add(
            "format",
            false,
            format!(
                "a 32-bit ELF file, not {} ({})",
                super::describe(p),
                r.folder()
            ),
        );
        return Ok(());
    }
    let file = parse(bytes)?;
    let e = file.endian();
    let h = file.elf_header();
    let machine = h.e_machine(e);
    let little = h.is_little_endian();
    let arch_ok = machine_arch(machine) == p.arch;
    let order = if little { "LSB" } else { "MSB" };
    let found = format!("ELF 64-bit {order} {}", machine_name(machine));
    if arch_ok && little {
        r.add("format", true, found);
    } else {
        let want = arch_name(BinaryFormat::Elf, p.arch);
        r.add(
            "format",
            false,
            format!("{found}, expected ELF 64-bit LSB {want} ({})", r.folder()),
        );
    }

    let sections = file.elf_section_table();
    let dynamic = dynamic(sections, e, bytes).map_err(damaged)?;
    let flags_1 = dynamic.flags_1.unwrap_or(0);
    let e_type = h.e_type(e);
    let pie = flags_1 & u64::from(elf::DF_1_PIE) != 0;
    let shared = e_type == elf::ET_DYN && dynamic.present && !pie;
    let what = if pie {
        "position-independent executable (DF_1_PIE)".to_string()
    } else if e_type == elf::ET_DYN && !dynamic.present {
        "ET_DYN without a dynamic section".into()
    } else {
        type_name(e_type)
    };
    r.add(
        "shared-library",
        shared,
        if shared {
            "ET_DYN with a dynamic section".to_string()
        } else {
            format!("{what}, not a shared library (ET_DYN)")
        },
    );

    let syms = symbols(sections, e, bytes).map_err(damaged)?;
    export_checks(r, "", ".dynsym", &syms.exported, &syms.functions);
    mangled_check(
        r,
        "",
        "dynamic symbols",
        syms.all.iter().map(String::as_str),
    );

    let needs = version_needs(sections, e, bytes).map_err(damaged)?;
    glibc_check(p, opts, &needs, &syms, r);

    let bad: Vec<&String> = dynamic
        .needed
        .iter()
        .filter(|n| !allowed_needed(n))
        .collect();
    let needed = if dynamic.needed.is_empty() {
        "none".to_string()
    } else {
        dynamic.needed.join(" ")
    };
    if bad.is_empty() {
        r.add(
            "needed",
            true,
            format!("NEEDED only system libraries: {needed}"),
        );
    } else {
        r.add(
            "needed",
            false,
            format!(
                "NEEDED outside libc, libm, libgcc_s, ld-linux*, libpthread, libdl, librt: {}",
                list(&bad, 8)
            ),
        );
    }
    for path in &dynamic.search_paths {
        r.notes
            .push(format!("the binary carries a search path: {path}"));
    }

    match dynamic.flags_1 {
        Some(f) if f & u64::from(elf::DF_1_NODELETE) != 0 => r.add(
            "nodelete",
            true,
            format!("FLAGS_1 {} (dlclose never unloads it)", flags_1_names(f)),
        ),
        found => r.add(
            "nodelete",
            false,
            format!(
                "FLAGS_1 lacks NODELETE (found: {}): link with -z nodelete (build.rs)",
                found.map_or("no FLAGS_1 entry".into(), flags_1_names)
            ),
        ),
    }

    let stack = file
        .elf_program_headers()
        .iter()
        .find(|ph| ph.p_type(e) == elf::PT_GNU_STACK);
    match stack.map(|ph| ph.p_flags(e)) {
        Some(f) if f & elf::PF_X == 0 => r.add("stack", true, "PT_GNU_STACK not executable"),
        Some(_) => r.add(
            "stack",
            false,
            "PT_GNU_STACK executable (PF_X): glibc 2.41+ refuses to dlopen it",
        ),
        None => r.add(
            "stack",
            false,
            "no PT_GNU_STACK: the loader assumes an executable stack, which glibc 2.41+ refuses to dlopen",
        ),
    }
    Ok(())
}

/// The glibc release a symbol version name stands for: `None` if it is no
/// `GLIBC_` version (libgcc_s's `GCC_3.0`), `Some(None)` if it is one with
/// no release (`GLIBC_PRIVATE`). One reading for the check and for
/// [`glibc_needed`], so the page of the `.fmu` says what the check checked.
fn glibc_version(name: &str) -> Option<Option<Version>> {
    let v = name.strip_prefix("GLIBC_")?;
    Some(match v.parse::<Version>() {
        Ok(version) => Some(version),
        // Packed relative relocations (-z pack-relative-relocs) need the
        // loader of glibc 2.36.
        Err(_) if v == "ABI_DT_RELR" => Some("2.36".parse().expect("a version")),
        Err(_) => None,
    })
}

/// The newest glibc release the `.gnu.version_r` of a 64-bit ELF file
/// requires (`None`: no `GLIBC_x.y` at all), read as the `glibc` check
/// reads it: what a user's system must have, for the documentation.
pub(super) fn glibc_needed(bytes: &[u8]) -> Result<Option<Version>, Unreadable> {
    let file = parse(bytes)?;
    let needs = version_needs(file.elf_section_table(), file.endian(), bytes).map_err(damaged)?;
    Ok(needs
        .iter()
        .filter_map(|(_, name)| glibc_version(name).flatten())
        .max())
}

/// The newest `GLIBC_x.y` required against the ceiling; the other
/// versions (libgcc_s's GCC_3.0, ...) go in the notes.
fn glibc_check(
    p: &Platform,
    opts: &Options,
    needs: &[(String, String)],
    syms: &Symbols,
    r: &mut Report,
) {
    let (ceiling, source) = match (&opts.glibc_max, p.glibc_max) {
        (Some(v), _) => (v.clone(), "--glibc-max".to_string()),
        (None, Some(v)) => (
            v.parse::<Version>()
                .expect("a platform's glibc_max is a version"),
            format!("the {} baseline", p.folder_for(opts.fmi)),
        ),
        (None, None) => ("2.17".parse().expect("a version"), "the default".into()),
    };
    let mut versions: Vec<(Version, String)> = Vec::new();
    let mut odd: Vec<String> = Vec::new();
    let mut others: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (file, name) in needs {
        match glibc_version(name) {
            Some(Some(version)) => versions.push((version, name.clone())),
            Some(None) => odd.push(name.clone()),
            None => others.entry(file).or_default().push(name),
        }
    }
    versions.sort();
    versions.dedup();
    if !others.is_empty() {
        let text: Vec<String> = others
            .iter()
            .map(|(f, v)| format!("{f}: {}", v.join(" ")))
            .collect();
        r.notes.push(format!(
            "other symbol versions required: {}",
            text.join("; ")
        ));
    }
    let referenced: Vec<&str> = versions
        .iter()
        .map(|(_, n)| n.trim_start_matches("GLIBC_"))
        .collect();
    let Some((newest, newest_name)) = versions.last() else {
        r.add(
            "glibc",
            odd.is_empty(),
            if odd.is_empty() {
                format!("requires no GLIBC symbol version (ceiling {ceiling}, {source})")
            } else {
                format!(
                    "requires {}: no glibc version, private to glibc",
                    odd.join(" ")
                )
            },
        );
        return;
    };
    let for_symbols: Vec<&String> = syms
        .by_version
        .get(newest_name)
        .map(|s| s.iter().collect())
        .unwrap_or_default();
    let detail = format!(
        "newest {newest_name} (for {}), ceiling {ceiling} ({source}); referenced: {}",
        if for_symbols.is_empty() {
            "no symbol".to_string()
        } else {
            list(&for_symbols, 5)
        },
        referenced.join(" ")
    );
    if !odd.is_empty() {
        r.add(
            "glibc",
            false,
            format!(
                "requires {}: no glibc version, private to glibc; {detail}",
                odd.join(" ")
            ),
        );
    } else if *newest <= ceiling {
        r.add("glibc", true, detail);
    } else {
        r.add("glibc", false, format!("needs a newer glibc: {detail}"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn system_libraries_only() {
        for ok in [
            "libc.so.6",
            "libgcc_s.so.1",
            "ld-linux-x86-64.so.2",
            "ld-linux-aarch64.so.1",
            "libpthread.so.0",
        ] {
            assert!(allowed_needed(ok), "{ok}");
        }
        for bad in [
            "libz.so.1",
            "libstdc++.so.6",
            "ld-linux.so.",
            "ld-linuX.so.2",
        ] {
            assert!(!allowed_needed(bad), "{bad}");
        }
    }

    #[test]
    fn glibc_ceiling() {
        let p = super::super::PLATFORMS[0];
        let run = |names: &[&str], max: Option<&str>| {
            let needs: Vec<(String, String)> = names
                .iter()
                .map(|n| ("libc.so.6".to_string(), n.to_string()))
                .collect();
            let opts = Options {
                glibc_max: max.map(|m| m.parse().unwrap()),
                ..Options::default()
            };
            let mut r = Report::new(p, opts.fmi);
            glibc_check(&p, &opts, &needs, &Symbols::default(), &mut r);
            r.checks.pop().unwrap()
        };
        assert!(run(&["GLIBC_2.2.5", "GLIBC_2.17"], None).passed);
        let newer = run(&["GLIBC_2.2.5", "GLIBC_2.18"], None);
        assert!(!newer.passed);
        assert!(newer.detail.contains("newest GLIBC_2.18 (for no symbol), ceiling 2.17 (the linux64 baseline); referenced: 2.2.5 2.18"), "{}", newer.detail);
        assert!(run(&["GLIBC_2.18"], Some("2.36")).passed);
        let relr = run(&["GLIBC_2.17", "GLIBC_ABI_DT_RELR"], None);
        assert!(!relr.passed);
        assert!(
            relr.detail.contains("newest GLIBC_ABI_DT_RELR"),
            "{}",
            relr.detail
        );
        assert!(run(&["GLIBC_ABI_DT_RELR"], Some("2.36")).passed);
        let private = run(&["GLIBC_2.17", "GLIBC_PRIVATE"], Some("2.36"));
        assert!(!private.passed);
        assert!(private.detail.starts_with("requires GLIBC_PRIVATE"));
        assert!(run(&[], None).passed);
    }

    #[test]
    fn glibc_versions_by_name() {
        let v = |s: &str| Some(Some(s.parse::<Version>().unwrap()));
        assert_eq!(glibc_version("GLIBC_2.2.5"), v("2.2.5"));
        assert_eq!(glibc_version("GLIBC_ABI_DT_RELR"), v("2.36"));
        assert_eq!(glibc_version("GLIBC_PRIVATE"), Some(None));
        assert_eq!(glibc_version("GCC_3.0"), None);
    }

    #[test]
    fn flags_by_name() {
        let f = u64::from(elf::DF_1_NOW | elf::DF_1_NODELETE);
        assert_eq!(flags_1_names(f), "NOW NODELETE");
        assert_eq!(flags_1_names(1 << 30), "0x40000000");
    }
}
