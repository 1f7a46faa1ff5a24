//! The FMI 3.0 description (`sma-codegen` reads
//! `modelDescription/variables.toml`): writes into OUT_DIR
//! `modelDescription.xml` (3.0, with the instantiationToken the
//! `sma-instance` table carries too), `indicators.rs`, the value
//! references of the event indicators that are variables of their own, and
//! `words.rs`, the 3.0 names for the 2.0 ones in the instance's messages.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let root = manifest.join("..");
    let interface = sma_codegen::load(&root);
    let token = sma_codegen::instantiation_token_of(&interface);
    let version = std::env::var("CARGO_PKG_VERSION").expect("cargo sets it");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    let generated = sma_codegen::generation_date_and_time(&root);
    let xml = sma_codegen::xml3::model_description(&interface, &token, &version, &generated)
        .expect("in-memory write");
    sma_codegen::write(&out.join("modelDescription.xml"), &xml);
    let own: Vec<String> = (interface.fmi3_event_indicators.iter().enumerate())
        .filter_map(|(k, e)| e.vr.map(|vr| format!("({vr}, {k})")))
        .collect();
    let table = format!(
        "/// (value reference, index in fmi3GetEventIndicators) of each event\n\
         /// indicator that is a variable of its own (not one of the 2.0 table).\n\
         pub const OWN_INDICATORS: &[(u32, usize)] = &[{}];\n",
        own.join(", ")
    );
    sma_codegen::write(&out.join("indicators.rs"), &table);
    let words: Vec<String> = (interface.fmi3_words.iter())
        .map(|w| format!("    ({:?}, {:?}),\n", w.fmi2, w.fmi3))
        .collect();
    let words = format!(
        "/// The 2.0 names in the instance's messages and their 3.0 counterparts\n\
         /// (`[[fmi3_word]]` in modelDescription/variables.toml), in order.\n\
         const WORDS: &[(&str, &str)] = &[\n{}];\n",
        words.concat()
    );
    sma_codegen::write(&out.join("words.rs"), &words);
    keep_loaded_on_linux();
}

/// As the 2.0 library: `-z nodelete` on Linux, so dlclose never unloads the
/// registries (crates/sma-instance/src/pin.rs says what the other platforms do).
fn keep_loaded_on_linux() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}
