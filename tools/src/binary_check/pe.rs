//! The Windows binary (PE32+ DLL, x86_64): the checks of
//! a shell script once made with MinGW objdump, read with `object`.
//!
//! - `format`, `shared-library`: PE32+ for AMD64, `IMAGE_FILE_DLL`;
//! - `fmi2-exports`, `only-fmi2-exports` (`fmi3-...` for FMI 3.0): the
//!   export table names exactly the functions of the version's table
//!   (forwarders count as exported, not as functions), each in an
//!   executable section;
//! - `no-rust-symbols`: no mangled name exported or imported;
//! - `imports`: the import and delay-load tables name only DLLs every
//!   Windows 10+ has: no MinGW runtime (libgcc_s_seh-1.dll,
//!   libwinpthread-1.dll, libstdc++-6.dll) to ship beside it.

use super::symbols::{export_checks, list, lossy, mangled_check};
use super::{Platform, Report, Unreadable};
use object::pe;
use object::read::pe::PeFile64;
use object::{Architecture, FileKind, LittleEndian as LE, Object, ObjectSection, SectionFlags};
use std::collections::BTreeSet;

/// System DLLs of Windows 10+ (api-ms-win-core-* are its API sets). Rust's
/// std imports these; bcryptprimitives.dll (ProcessPrng) is Windows 10+ only.
fn system_dll(name: &str) -> bool {
    const SYSTEM: [&str; 10] = [
        "kernel32",
        "ntdll",
        "msvcrt",
        "advapi32",
        "bcrypt",
        "bcryptprimitives",
        "userenv",
        "ws2_32",
        "shell32",
        "ole32",
    ];
    let lower = name.to_ascii_lowercase();
    let Some(stem) = lower.strip_suffix(".dll") else {
        return false;
    };
    SYSTEM.contains(&stem)
        || stem.strip_prefix("api-ms-win-core-").is_some_and(|rest| {
            !rest.is_empty()
                && rest
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
        })
}

fn damaged(e: object::Error) -> Unreadable {
    Unreadable(format!("a damaged or truncated PE file ({e})"))
}

fn machine_name(machine: u16) -> String {
    match machine {
        pe::IMAGE_FILE_MACHINE_AMD64 => "x86_64".into(),
        pe::IMAGE_FILE_MACHINE_I386 => "i386".into(),
        pe::IMAGE_FILE_MACHINE_ARM64 => "aarch64".into(),
        m => format!("machine {m:#06x}"),
    }
}

/// The machine of a PE32+ file.
pub(super) fn architecture(bytes: &[u8]) -> Result<Architecture, Unreadable> {
    let file = PeFile64::parse(bytes).map_err(damaged)?;
    Ok(file.architecture())
}

/// `a PE x86_64 DLL`.
pub(super) fn what_is(bytes: &[u8]) -> Result<String, Unreadable> {
    if FileKind::parse(bytes) == Ok(FileKind::Pe32) {
        return Ok("a 32-bit PE file (PE32)".into());
    }
    let file = PeFile64::parse(bytes).map_err(damaged)?;
    let header = file.nt_headers().file_header;
    let dll = header.characteristics.get(LE) & pe::IMAGE_FILE_DLL != 0;
    Ok(format!(
        "a PE {} {}",
        machine_name(header.machine.get(LE)),
        if dll { "DLL" } else { "executable" }
    ))
}

/// Every name of the export table (forwarders too).
fn export_names(file: &PeFile64<'_>) -> Result<BTreeSet<String>, Unreadable> {
    let mut exported = BTreeSet::new();
    if let Some(table) = file.export_table().map_err(damaged)? {
        for (pointer, _) in table.name_iter() {
            exported.insert(lossy(table.name_from_pointer(pointer).map_err(damaged)?));
        }
    }
    Ok(exported)
}

/// The names a PE32+ file exports, as the export checks read them.
pub(super) fn exported(bytes: &[u8]) -> Result<BTreeSet<String>, Unreadable> {
    export_names(&PeFile64::parse(bytes).map_err(damaged)?)
}

pub(super) fn check(
    p: &Platform,
    bytes: &[u8],
    kind: FileKind,
    r: &mut Report,
) -> Result<(), Unreadable> {
    if kind == FileKind::Pe32 {
        r.add(
            "format",
            false,
            format!(
                "a 32-bit PE file (PE32), not {} ({})",
                super::describe(p),
                r.folder()
            ),
        );
        return Ok(());
    }
    let file = PeFile64::parse(bytes).map_err(damaged)?;
    let header = file.nt_headers().file_header;
    let machine = header.machine.get(LE);
    let found = format!("PE32+ {}", machine_name(machine));
    if file.architecture() == p.arch {
        r.add("format", true, found);
    } else {
        r.add(
            "format",
            false,
            format!("{found}, expected PE32+ x86_64 ({})", r.folder()),
        );
    }
    let dll = header.characteristics.get(LE) & pe::IMAGE_FILE_DLL != 0;
    r.add(
        "shared-library",
        dll,
        if dll {
            "IMAGE_FILE_DLL set"
        } else {
            "an executable (no IMAGE_FILE_DLL), not a DLL"
        },
    );

    // Every name of the export table; the functions: those whose address
    // is in an executable section (forwarders have none).
    let exported = export_names(&file)?;
    let code: Vec<(u64, u64)> = file
        .sections()
        .filter(|s| match s.flags() {
            SectionFlags::Coff { characteristics } => {
                characteristics & pe::IMAGE_SCN_MEM_EXECUTE != 0
            }
            _ => false,
        })
        .map(|s| (s.address(), s.address() + s.size()))
        .collect();
    let functions: BTreeSet<String> = file
        .exports()
        .map_err(damaged)?
        .iter()
        .filter(|x| {
            code.iter()
                .any(|(lo, hi)| (*lo..*hi).contains(&x.address()))
        })
        .map(|x| lossy(x.name()))
        .collect();
    export_checks(r, "", "export table", &exported, &functions);

    let imports = file.imports().map_err(damaged)?;
    let imported: Vec<String> = imports.iter().map(|i| lossy(i.name())).collect();
    mangled_check(
        r,
        "",
        "exported and imported names",
        exported.iter().chain(&imported).map(String::as_str),
    );

    let mut dlls: Vec<String> = Vec::new();
    if let Some(table) = file.import_table().map_err(damaged)? {
        let mut descriptors = table.descriptors().map_err(damaged)?;
        while let Some(d) = descriptors.next().map_err(damaged)? {
            dlls.push(lossy(table.name(d.name.get(LE)).map_err(damaged)?));
        }
    }
    let sections = file.section_table();
    let delay = file
        .data_directories()
        .delay_load_import_table(bytes, &sections)
        .map_err(damaged)?;
    if let Some(table) = delay {
        let mut descriptors = table.descriptors().map_err(damaged)?;
        while let Some(d) = descriptors.next().map_err(damaged)? {
            let name = lossy(table.name(d.dll_name_rva.get(LE)).map_err(damaged)?);
            dlls.push(format!("{name} (delay-load)"));
        }
    }
    dlls.sort_by_key(|d| d.to_ascii_lowercase());
    dlls.dedup_by_key(|d| d.to_ascii_lowercase());
    let bad: Vec<&String> = dlls
        .iter()
        .filter(|d| !system_dll(d.trim_end_matches(" (delay-load)")))
        .collect();
    if bad.is_empty() {
        r.add(
            "imports",
            true,
            format!("only Windows 10+ system DLLs: {}", dlls.join(" ")),
        );
    } else {
        r.add(
            "imports",
            false,
            format!(
                "DLLs outside the system's (link the MinGW runtime statically): {}",
                list(&bad, 8)
            ),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn system_dlls_case_blind() {
        for ok in [
            "KERNEL32.dll",
            "msvcrt.dll",
            "api-ms-win-core-synch-l1-2-0.dll",
            "bcryptprimitives.dll",
        ] {
            assert!(system_dll(ok), "{ok}");
        }
        for bad in [
            "libgcc_s_seh-1.dll",
            "libwinpthread-1.dll",
            "kernel32",
            "api-ms-win-core-.dll",
        ] {
            assert!(!system_dll(bad), "{bad}");
        }
    }
}
