//! The FMU's interface from its single source of truth,
//! `modelDescription/variables.toml`: parsed and checked against the FMI 2.0
//! rules ([`spec`]), then written as the tables each crate includes and as
//! `modelDescription.xml`. A build-dependency: the model crate's build script
//! writes its parameter table ([`physics`]), the FMU's writes the variable
//! table ([`rust`]) and the XML ([`xml`]), both from one parse, so there is
//! no second reader of the TOML.

pub mod binding;
pub mod outputs;
pub mod physics;
pub mod rust;
pub mod spec;
pub mod xml;
pub mod xml3;

use std::path::Path;

/// The interface file, relative to the workspace root.
pub const SOURCE: &str = "modelDescription/variables.toml";

/// Reads and checks the interface at `workspace/modelDescription/variables.toml`
/// and tells cargo to rerun the build script when it changes.
pub fn load(workspace: &Path) -> spec::Interface {
    println!(
        "cargo:rerun-if-changed={}",
        workspace.join(SOURCE).display()
    );
    println!(
        "cargo:rerun-if-changed={}",
        workspace.join("modelDescription/codegen").display()
    );
    parse(workspace)
}

/// Reads and checks the interface (as [`load`], without cargo's output).
pub fn parse(workspace: &Path) -> spec::Interface {
    let path = workspace.join(SOURCE);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{SOURCE}: {e}"));
    let interface: spec::Interface =
        toml::from_str(&text).unwrap_or_else(|e| panic!("{SOURCE}: {e}"));
    if let Err(e) = interface.validate() {
        panic!("{SOURCE}: {e}");
    }
    interface
}

/// Writes `text` to `path`, or panics naming the file (a build script's error).
pub fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

/// FNV-1a (128 bit) over the canonical JSON of the parsed interface, so
/// comments and layout of the TOML do not change it but any content does.
/// The FMI 2.0 GUID: the FMI 3.0-only entries are not in that JSON.
pub fn guid_of(interface: &spec::Interface) -> String {
    let canonical = serde_json::to_string(interface).expect("plain data serializes");
    guid_form(fnv1a(canonical.bytes()))
}

/// The FMI 3.0 instantiationToken: the same hash over the 2.0 interface,
/// the 3.0 event indicators and the version, so it differs from the 2.0
/// GUID and changes with either.
pub fn instantiation_token_of(interface: &spec::Interface) -> String {
    let two = serde_json::to_string(interface).expect("plain data serializes");
    let three =
        serde_json::to_string(&interface.fmi3_event_indicators).expect("plain data serializes");
    let words = serde_json::to_string(&interface.fmi3_words).expect("plain data serializes");
    let canonical = format!("3.0{two}{three}{words}");
    guid_form(fnv1a(canonical.bytes()))
}

fn fnv1a(bytes: impl Iterator<Item = u8>) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes.fold(OFFSET, |h, b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

/// 128 bits as `{8-4-4-4-12}` hex digits.
fn guid_form(h: u128) -> String {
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

/// `generationDateAndTime`, reproducible: SOURCE_DATE_EPOCH when set (the
/// reproducible-builds convention), else the commit time of HEAD in `dir`,
/// else a fixed date (a source tarball without git). Never the clock, so two
/// builds of one commit give the same XML (and the same archive).
pub fn generation_date_and_time(dir: &Path) -> String {
    // HEAD's time when the build script last ran: a commit alone does not
    // rerun it (watching git would rebuild the FMU after every commit), so a
    // fresh build, or SOURCE_DATE_EPOCH, is what pins the date.
    println!("cargo:rerun-if-env-changed=SOURCE_DATE_EPOCH");
    source_date(dir)
}

/// [`generation_date_and_time`] without cargo's output (outside a build
/// script).
pub fn source_date(dir: &Path) -> String {
    const FALLBACK: i64 = 1_767_225_600; // 2026-01-01T00:00:00Z
    let secs = match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(s) => s.trim().parse::<i64>().unwrap_or_else(|_| {
            panic!("SOURCE_DATE_EPOCH must be whole seconds since 1970, got `{s}`")
        }),
        Err(_) => head_commit_time(dir).unwrap_or(FALLBACK),
    };
    iso8601_utc(secs)
}

/// `git log -1 --format=%ct` in `dir`, if git and a commit exist.
fn head_commit_time(dir: &Path) -> Option<i64> {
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
pub fn iso8601_utc(secs: i64) -> String {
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
