//! Derives the FMU interface from its single source of truth,
//! `modelDescription/variables.toml`: checks it against the FMI 2.0 rules and
//! writes into OUT_DIR
//! - `variables.rs`: the Rust variable table (included by src/fmi2/variables.rs),
//! - `modelDescription.xml`: generated with quick-xml,
//!
//! both carrying the same GUID, a hash of the parsed interface, and
//! - `parameters.rs`: the model's parameter table (included by
//!   src/physics/params.rs), from the variables with a `physics` table.

#[path = "modelDescription/codegen/physics.rs"]
mod physics;
#[path = "modelDescription/codegen/rust.rs"]
mod rust;
#[path = "modelDescription/codegen/spec.rs"]
mod spec;
#[path = "modelDescription/codegen/xml.rs"]
mod xml;

use std::path::PathBuf;

const SOURCE: &str = "modelDescription/variables.toml";

fn main() {
    println!("cargo:rerun-if-changed={SOURCE}");
    println!("cargo:rerun-if-changed=modelDescription/codegen");
    let text = std::fs::read_to_string(SOURCE).unwrap_or_else(|e| panic!("{SOURCE}: {e}"));
    let interface: spec::Interface =
        toml::from_str(&text).unwrap_or_else(|e| panic!("{SOURCE}: {e}"));
    if let Err(e) = interface.validate() {
        panic!("{SOURCE}: {e}");
    }
    let guid = guid_of(&interface);
    let version = std::env::var("CARGO_PKG_VERSION").expect("cargo sets it");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    let generated = generation_date_and_time();
    let xml =
        xml::model_description(&interface, &guid, &version, &generated).expect("in-memory write");
    write(&out.join("modelDescription.xml"), &xml);
    write(
        &out.join("variables.rs"),
        &rust::variable_table(&interface, &guid),
    );
    let parameters =
        physics::parameter_table(&interface).unwrap_or_else(|e| panic!("{SOURCE}: {e}"));
    write(&out.join("parameters.rs"), &parameters);
    keep_loaded_on_linux();
}

/// Links the Linux `.so` with `-z nodelete` (DF_1_NODELETE): dlclose never
/// unloads it, so an importer that closes and reopens the library between
/// instances finds its registries (live instances, FMU states) as it left
/// them (src/fmi2/pin.rs says what the other platforms do). GNU ld, lld and
/// zig's linker (cargo-zigbuild) take it; the MinGW and Mach-O linkers do not
/// know `-z`, hence the target's OS, not the host's.
fn keep_loaded_on_linux() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}

/// `generationDateAndTime`, reproducible: SOURCE_DATE_EPOCH when set (the
/// reproducible-builds convention), else the commit time of HEAD, else a
/// fixed date (a source tarball without git). Never the clock, so two
/// builds of one commit give the same XML (and the same archive).
fn generation_date_and_time() -> String {
    // HEAD's time when this script last ran: a commit alone does not rerun
    // it (watching git would rebuild the FMU after every commit), so a
    // fresh build, or SOURCE_DATE_EPOCH, is what pins the date.
    println!("cargo:rerun-if-env-changed=SOURCE_DATE_EPOCH");
    const FALLBACK: i64 = 1_767_225_600; // 2026-01-01T00:00:00Z
    let secs = match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(s) => s.trim().parse::<i64>().unwrap_or_else(|_| {
            panic!("SOURCE_DATE_EPOCH must be whole seconds since 1970, got `{s}`")
        }),
        Err(_) => head_commit_time().unwrap_or(FALLBACK),
    };
    iso8601_utc(secs)
}

/// `git log -1 --format=%ct` in the package folder, if git and a commit exist.
fn head_commit_time() -> Option<i64> {
    let dir = std::env::var("CARGO_MANIFEST_DIR").ok()?;
    let out = std::process::Command::new("git")
        .args(["log", "-1", "--format=%ct"])
        .current_dir(dir)
        .output()
        .ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    out.status.success().then_some(())?;
    text.trim().parse().ok()
}

/// Seconds since 1970 as `YYYY-MM-DDThh:mm:ssZ` (xs:dateTime, UTC), by
/// Hinnant's days-to-civil algorithm.
fn iso8601_utc(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    let (h, m, s) = (rem / 3600, rem / 60 % 60, rem % 60);
    format!("{year:04}-{month:02}-{day:02}T{h:02}:{m:02}:{s:02}Z")
}

fn write(path: &std::path::Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

/// FNV-1a (128 bit) over the canonical JSON of the parsed interface, so
/// comments and layout of the TOML do not change it but any content does.
fn guid_of(interface: &spec::Interface) -> String {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    let canonical = serde_json::to_string(interface).expect("plain data serializes");
    let h = canonical
        .bytes()
        .fold(OFFSET, |h, b| (h ^ u128::from(b)).wrapping_mul(PRIME));
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}
