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
    let xml = xml::model_description(&interface, &guid, &version).expect("in-memory write");
    write(&out.join("modelDescription.xml"), &xml);
    write(
        &out.join("variables.rs"),
        &rust::variable_table(&interface, &guid),
    );
    let parameters =
        physics::parameter_table(&interface).unwrap_or_else(|e| panic!("{SOURCE}: {e}"));
    write(&out.join("parameters.rs"), &parameters);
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
