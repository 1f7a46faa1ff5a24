//! The README's variable table is the generated interface, not a copy that
//! can drift: every variable of `modelDescription/variables.toml` (through the
//! generated Rust table) has its row, with the same causality, type, unit,
//! start and description; a failure prints the whole table to paste.

use sma_actuator::fmi2::variables::{VariableSpec, VARIABLES};

fn readme_rows() -> Vec<String> {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .expect("README.md");
    let begin = readme
        .find("<!-- variables:begin -->")
        .expect("begin marker");
    let end = readme.find("<!-- variables:end -->").expect("end marker");
    readme[begin..end]
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(String::from)
        .collect()
}

/// The README row of a variable, as it should read.
fn row_of(v: &VariableSpec) -> String {
    format!(
        "| `{}` | {} | {} | {} | {} | {} |",
        v.name,
        v.causality,
        v.type_name,
        v.unit.unwrap_or(""),
        v.start.unwrap_or(""),
        v.description.replace('|', "\\|")
    )
}

#[test]
fn the_readme_lists_every_variable_with_its_causality_type_unit_start_and_description() {
    let rows = readme_rows();
    let listed: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.causality != "independent")
        .collect();
    let table = || {
        let header =
            "| name | causality | type | unit | start | description |\n|---|---|---|---|---|---|";
        let body: Vec<String> = listed.iter().map(|v| row_of(v)).collect();
        format!("{header}\n{}", body.join("\n"))
    };
    for (k, v) in listed.iter().enumerate() {
        let expected = row_of(v);
        let same = rows.get(k) == Some(&expected);
        assert!(
            same,
            "README.md's variable table, row {}: expected\n{expected}\npaste this table between \
             the variables markers:\n{}",
            k + 1,
            table()
        );
    }
    assert_eq!(rows.len(), listed.len(), "one row per variable, no other");
}
