//! The FMU's side of the interface (`sma-codegen` reads
//! `modelDescription/variables.toml` and checks it): writes into OUT_DIR
//! - `variables.rs`: the Rust variable table and `binding.rs`: what each
//!   variable is in the model (both included by src/fmi2/variables.rs),
//! - `modelDescription.xml`: generated with quick-xml,
//!
//! both carrying the same GUID, a hash of the parsed interface. The model's
//! parameter table is the `sma-model` crate's build script's.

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
    let table = sma_codegen::rust::variable_table(&interface, &guid);
    sma_codegen::write(&out.join("variables.rs"), &table);
    let binding = sma_codegen::binding::binding_table(&interface);
    sma_codegen::write(&out.join("binding.rs"), &binding);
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
