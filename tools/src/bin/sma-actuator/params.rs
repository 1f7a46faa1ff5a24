//! The parameter set of a run: a preset, then a file, then `--param`
//! overrides, in that order, validated at the end.

use sma_model::params::{ParameterSpec, PARAMETERS, PRESETS};
use sma_model::Parameters;
use std::error::Error;
use std::path::Path;

/// Where the parameters come from, as given on the command line.
pub struct Source<'a> {
    /// A preset name from [`PRESETS`].
    pub preset: &'a str,
    /// A TOML or JSON file (by extension) with any subset of the fields.
    pub file: Option<&'a Path>,
    /// `name=value` overrides in SI units.
    pub overrides: &'a [String],
}

/// The parameter set and a name for it, as printed and plotted.
pub struct Named {
    pub name: String,
    pub params: Parameters,
}

/// Builds and validates the parameter set.
pub fn load(src: &Source) -> Result<Named, Box<dyn Error>> {
    let mut params = Parameters::preset(src.preset).ok_or_else(|| {
        format!(
            "unknown preset `{}`; known presets: {}",
            src.preset,
            PRESETS.join(", ")
        )
    })?;
    let mut name = src.preset.to_string();
    if let Some(path) = src.file {
        // A file is a whole set: its missing fields take Table 1 values
        // (serde defaults). The command line forbids --preset beside it.
        params = from_file(path)?;
        name = format!("file {}", path.display());
    }
    for o in src.overrides {
        let (key, value) = parse_override(o)?;
        if ParameterSpec::named(key).is_none() {
            return Err(unknown_parameter(o, key).into());
        }
        params.set(key, value)?;
        name.push_str(&format!(", {key}={value}"));
    }
    Ok(Named {
        name,
        params: params.validated()?,
    })
}

/// Reads a parameter file: `.toml` or `.json`.
fn from_file(path: &Path) -> Result<Parameters, Box<dyn Error>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read parameter file {}: {e}", path.display()))?;
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let parsed: Result<Parameters, String> = match ext {
        "toml" => toml::from_str(&text).map_err(|e| e.to_string()),
        "json" => serde_json::from_str(&text).map_err(|e| e.to_string()),
        _ => Err("the file name must end in .toml or .json".into()),
    };
    parsed.map_err(|e| format!("parameter file {}: {e}", path.display()).into())
}

/// The message for `--param` with a name the model does not declare: the
/// name, and every name it does (as `--help` cannot list 50 of them).
fn unknown_parameter(option: &str, key: &str) -> String {
    let names: Vec<&str> = PARAMETERS.iter().map(|s| s.name).collect();
    format!(
        "--param `{option}`: no parameter is named `{key}`; the parameters are: {}",
        names.join(", ")
    )
}

/// Splits `name=value` and parses the value as a number.
fn parse_override(s: &str) -> Result<(&str, f64), Box<dyn Error>> {
    let (key, value) = s
        .split_once('=')
        .ok_or_else(|| format!("--param `{s}`: expected name=value"))?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("--param `{s}`: `{value}` is not a number"))?;
    Ok((key.trim(), value))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn override_sets_si_value() {
        let o = ["wire_diameter=0.4e-3".to_string()];
        let src = Source {
            preset: "table1",
            file: None,
            overrides: &o,
        };
        let n = load(&src).unwrap();
        assert_eq!(n.params.wire_diameter, 0.4e-3);
        assert!(n.name.contains("wire_diameter"));
    }

    #[test]
    fn bad_inputs_name_the_problem() {
        let bad = |preset, o: &str| {
            let o = [o.to_string()];
            let src = Source {
                preset,
                file: None,
                overrides: &o,
            };
            load(&src).err().unwrap().to_string()
        };
        assert!(bad("nope", "branches=3").contains("unknown preset"));
        assert!(bad("table1", "branches").contains("name=value"));
        let unknown = bad("table1", "wire_diam=0.5e-3");
        assert!(unknown.contains("`wire_diam`"), "{unknown}");
        assert!(unknown.contains("wire_diameter, "), "{unknown}");
        assert!(bad("table1", "wire_diameter=-1").contains("wire_diameter"));
    }
}
