//! The model's parameter table (`parameters.rs` in OUT_DIR, included by
//! src/params.rs): Table 1's defaults, units and plausible ranges, from the
//! variables of `modelDescription/variables.toml` with a `physics` table.

use std::path::PathBuf;

fn main() {
    let crate_dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let workspace = crate_dir.join("../..");
    let interface = sma_codegen::load(&workspace);
    let table = sma_codegen::physics::parameter_table(&interface)
        .unwrap_or_else(|e| panic!("{}: {e}", sma_codegen::SOURCE));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    sma_codegen::write(&out.join("parameters.rs"), &table);
}
