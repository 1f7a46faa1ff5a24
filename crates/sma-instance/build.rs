//! The instance's side of the interface (`sma-codegen` reads
//! `modelDescription/variables.toml` and checks it): writes into OUT_DIR
//! `variables.rs`, the Rust variable table with the 2.0 GUID and the 3.0
//! instantiation token, and `binding.rs`, what each variable is in the
//! model (both included by src/variables.rs). The descriptions
//! (modelDescription.xml) are the FMU packages' build scripts'.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let root = manifest.join("../..");
    let interface = sma_codegen::load(&root);
    let guid = sma_codegen::guid_of(&interface);
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    let table = sma_codegen::rust::variable_table(&interface, &guid);
    sma_codegen::write(&out.join("variables.rs"), &table);
    let token = sma_codegen::instantiation_token_of(&interface);
    let token = format!(
        "/// The FMI 3.0 instantiationToken (a hash of the interface, its 3.0 entries included).\n\
         pub const INSTANTIATION_TOKEN: &str = {token:?};\n"
    );
    sma_codegen::write(&out.join("token.rs"), &token);
    let binding = sma_codegen::binding::binding_table(&interface);
    sma_codegen::write(&out.join("binding.rs"), &binding);
}
