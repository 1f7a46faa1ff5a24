//! The README's variable table is the generated interface, not a copy that
//! can drift: every variable of `modelDescription/variables.toml` (through the
//! generated Rust table) has its row, with the same causality, type and unit.

use sma_actuator::fmi2::variables::VARIABLES;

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

#[test]
fn the_readme_lists_every_variable_with_its_causality_type_and_unit() {
    let rows = readme_rows();
    let listed: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.causality != "independent")
        .collect();
    assert_eq!(rows.len(), listed.len(), "one row per variable");
    for (row, v) in rows.iter().zip(listed) {
        assert_eq!(row[0], v.name);
        assert_eq!(row[1], v.causality, "{}", v.name);
        assert_eq!(row[2], v.type_name, "{}", v.name);
        assert_eq!(row[3], v.unit.unwrap_or(""), "{}", v.name);
    }
}
