//! The README's variable table is the generated interface, not a copy that
//! can drift: every variable of `modelDescription/variables.toml` (through the
//! generated Rust table) has its row, with the same causality, type and unit.

use sma_actuator::fmi2::variables::{VariableSpec, VARIABLES};

fn readme_rows() -> Vec<Vec<String>> {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .expect("README.md");
    let begin = readme
        .find("<!-- variables:begin -->")
        .expect("begin marker");
    let end = readme.find("<!-- variables:end -->").expect("end marker");
    readme[begin..end]
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            l.split(" | ")
                .map(|c| c.trim_matches(['|', ' ', '`']).to_string())
                .collect()
        })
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
        v.description
    )
}

#[test]
fn the_readme_lists_every_variable_with_its_causality_type_and_unit() {
    let rows = readme_rows();
    let listed: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.causality != "independent")
        .collect();
    for (k, v) in listed.iter().enumerate() {
        let row = rows.get(k);
        let same = row.is_some_and(|r| {
            r.len() >= 4
                && r[0] == v.name
                && r[1] == v.causality
                && r[2] == v.type_name
                && r[3] == v.unit.unwrap_or("")
        });
        assert!(
            same,
            "README.md's variable table, row {}: expected `{}`; paste this row there:\n{}",
            k + 1,
            v.name,
            row_of(v)
        );
    }
    assert_eq!(rows.len(), listed.len(), "one row per variable, no other");
}
