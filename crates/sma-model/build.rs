//! The model's tables, from `modelDescription/variables.toml`, into OUT_DIR:
//! `parameters.rs` (included by src/params.rs: Table 1's defaults, units and
//! plausible ranges of the variables with a `physics` table) and
//! `outputs.rs` (included by src/actuator.rs: `Outputs`, `OutputRates`,
//! `InputSensitivities`, one field per declared output).

use std::path::PathBuf;

fn main() {
    let crate_dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let workspace = crate_dir.join("../..");
    let interface = sma_codegen::load(&workspace);
    let table = sma_codegen::physics::parameter_table(&interface)
        .unwrap_or_else(|e| panic!("{}: {e}", sma_codegen::SOURCE));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    sma_codegen::write(&out.join("parameters.rs"), &table);
    let outputs = sma_codegen::outputs::output_structs(&interface)
        .unwrap_or_else(|e| panic!("{}: {e}", sma_codegen::SOURCE));
    sma_codegen::write(&out.join("outputs.rs"), &outputs);
}
