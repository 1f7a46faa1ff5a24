//! Writes the FMI 3.0 `modelDescription.xml` of the interface
//! (`modelDescription/variables.toml`) to the file given:
//! `cargo run -p sma-codegen --example fmi3_description -- OUT.xml`.
//! The same text the FMI 3.0 binary's build script writes into
//! `SmaBipennateActuator-fmi3.fmu` (fmi3/build.rs), checked against the
//! FMI 3.0 schema by tests/python/test_fmi3_description.py.

use std::path::Path;

fn main() {
    let Some(out) = std::env::args_os().nth(1) else {
        eprintln!("usage: fmi3_description OUT.xml");
        std::process::exit(2);
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let interface = sma_codegen::parse(&root);
    let token = sma_codegen::instantiation_token_of(&interface);
    let generated = sma_codegen::source_date(&root);
    let xml = sma_codegen::xml3::model_description(
        &interface,
        &token,
        env!("CARGO_PKG_VERSION"),
        &generated,
    )
    .unwrap_or_else(|e| panic!("FMI 3.0 description: {e}"));
    sma_codegen::write(Path::new(&out), &xml);
}
