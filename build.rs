//! The FMI 2.0 description (`sma-codegen` reads
//! `modelDescription/variables.toml` and checks it): writes
//! `modelDescription.xml` into OUT_DIR, carrying the GUID, a hash of the
//! parsed interface (the variable table with the same GUID is the
//! `sma-instance` crate's build script's, the model's parameter table the
//! `sma-model` crate's).

use std::path::PathBuf;

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let interface = sma_codegen::load(&root);
    let guid = sma_codegen::guid_of(&interface);
    let version = std::env::var("CARGO_PKG_VERSION").expect("cargo sets it");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    let generated = sma_codegen::generation_date_and_time(&root);
    let xml = sma_codegen::xml::model_description(&interface, &guid, &version, &generated)
        .expect("in-memory write");
    sma_codegen::write(&out.join("modelDescription.xml"), &xml);
    keep_loaded_on_linux();
}

/// Links the Linux `.so` with `-z nodelete` (DF_1_NODELETE): dlclose never
/// unloads it, so an importer that closes and reopens the library between
/// instances finds its registries (live instances, FMU states) as it left
/// them (crates/sma-instance/src/pin.rs says what the other platforms do). GNU ld, lld and
/// zig's linker (cargo-zigbuild) take it; the MinGW and Mach-O linkers do not
/// know `-z`, hence the target's OS, not the host's.
fn keep_loaded_on_linux() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}
