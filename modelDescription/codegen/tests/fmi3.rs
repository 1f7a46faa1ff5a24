//! The FMI 3.0 description written from the same interface as the 2.0 one:
//! every 2.0 variable with its name, value reference, unit and description,
//! the types renamed, ModelStructure by value reference, the event
//! indicators as variables, and the 2.0 GUID untouched by the 3.0 entries.

use sma_codegen::{guid_of, instantiation_token_of, parse, spec, xml, xml3};
use std::path::Path;

fn interface() -> spec::Interface {
    parse(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."))
}

fn attr(element: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let start = element.find(&key)? + key.len();
    Some(element[start..].split('"').next()?.to_string())
}

/// The empty elements `<tag .../>` of the document, as text.
fn elements<'a>(xml: &'a str, tag: &str) -> Vec<&'a str> {
    let open = format!("<{tag} ");
    xml.match_indices(&open)
        .map(|(i, _)| &xml[i..i + xml[i..].find("/>").expect("an empty element")])
        .collect()
}

#[test]
fn every_variable_keeps_its_name_reference_unit_and_description() {
    let spec = interface();
    let doc = xml3::model_description(&spec, "{token}", "0.0.0", "2026-01-01T00:00:00Z").unwrap();
    assert!(doc.contains("fmiVersion=\"3.0\"") && doc.contains("instantiationToken=\"{token}\""));
    let declared: Vec<&str> = ["Float64", "Int32"]
        .iter()
        .flat_map(|t| elements(&doc, t))
        .collect();
    for v in &spec.variables {
        let e = declared
            .iter()
            .find(|e| attr(e, "name").as_deref() == Some(v.name.as_str()))
            .unwrap_or_else(|| panic!("{} is not declared", v.name));
        let tag = if v.type_name == "Real" {
            "<Float64 "
        } else {
            "<Int32 "
        };
        assert!(e.starts_with(tag), "{e}");
        assert_eq!(
            attr(e, "valueReference"),
            Some(v.vr.to_string()),
            "{}",
            v.name
        );
        assert_eq!(attr(e, "unit"), v.unit.clone(), "{}", v.name);
        let worded = spec.in_fmi3_words(&v.description);
        let description = quick_xml::escape::escape(worded.as_str()).into_owned();
        assert_eq!(attr(e, "description"), Some(description), "{}", v.name);
        if let Some(state) = &v.derivative {
            let vr = spec.find(state).unwrap().vr.to_string();
            assert_eq!(attr(e, "derivative"), Some(vr), "{}", v.name);
        }
    }
    let own = spec
        .fmi3_event_indicators
        .iter()
        .filter(|e| e.vr.is_some())
        .count();
    assert_eq!(declared.len(), spec.variables.len() + own);
}

#[test]
fn model_structure_refers_by_value_reference_and_lists_the_event_indicators() {
    let spec = interface();
    let doc = xml3::model_description(&spec, "{t}", "0.0.0", "2026-01-01T00:00:00Z").unwrap();
    let indicators = elements(&doc, "EventIndicator");
    assert_eq!(indicators.len(), spec.model.event_indicators as usize);
    let vrs: Vec<String> = indicators
        .iter()
        .map(|e| attr(e, "valueReference").unwrap())
        .collect();
    // Indicators 2 and 4 are variables of the 2.0 interface too.
    assert_eq!(vrs[2], spec.find("yield_margin").unwrap().vr.to_string());
    assert_eq!(vrs[4], spec.find("stress").unwrap().vr.to_string());
    let outputs = elements(&doc, "Output");
    let expected = spec
        .variables
        .iter()
        .filter(|v| v.causality == "output")
        .count();
    assert_eq!(outputs.len(), expected);
    let derivatives = elements(&doc, "ContinuousStateDerivative");
    let order: Vec<String> = spec.derivatives().map(|v| v.vr.to_string()).collect();
    let got: Vec<String> = derivatives
        .iter()
        .map(|e| attr(e, "valueReference").unwrap())
        .collect();
    assert_eq!(got, order, "the state vector's order");
    assert!(!doc.contains(" index=\""), "FMI 3.0 has no indices");
}

#[test]
fn the_fmi3_entries_leave_the_fmi2_guid_and_description_alone() {
    let mut spec = interface();
    let (guid, token) = (guid_of(&spec), instantiation_token_of(&spec));
    let two = xml::model_description(&spec, &guid, "0.0.0", "2026-01-01T00:00:00Z").unwrap();
    spec.fmi3_event_indicators.clear();
    assert_eq!(guid_of(&spec), guid);
    assert_ne!(instantiation_token_of(&spec), token);
    assert_ne!(token, guid);
    let without = xml::model_description(&spec, &guid, "0.0.0", "2026-01-01T00:00:00Z").unwrap();
    assert_eq!(two, without);
}

/// The interface with its `fmi3_event_indicator` entries replaced by `entries`.
fn with_indicators(entries: &str) -> Result<(), String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join(sma_codegen::SOURCE)).unwrap();
    let cut = text
        .find("[[fmi3_event_indicator]]")
        .expect("the file has them");
    let interface: spec::Interface = toml::from_str(&format!("{}{entries}", &text[..cut])).unwrap();
    interface.validate()
}

#[test]
fn bad_event_indicator_entries_fail_the_build_naming_the_rule() {
    let entry =
        |name: &str, extra: &str| format!("[[fmi3_event_indicator]]\nname = \"{name}\"\n{extra}\n");
    let five = |last: String| {
        let mut s: String = ["stress", "strain", "stroke", "wire_temperature"]
            .iter()
            .map(|n| entry(n, ""))
            .collect();
        s.push_str(&last);
        s
    };
    assert_eq!(with_indicators(&five(entry("yield_margin", ""))), Ok(()));
    let cases = [
        (five(entry("stress", "")), "`stress`: listed twice"),
        (
            entry("stress", ""),
            "1 fmi3_event_indicator entries for model.event_indicators = 5",
        ),
        (five(entry("no_such", "")), "`no_such`: no such variable"),
        (
            five(entry("branches", "")),
            "`branches`: an event indicator must be a continuous Real",
        ),
        (
            five(entry("power", "vr = 90\ndescription = \"d\"")),
            "`power`: name is that of another variable",
        ),
        (
            five(entry("margin", "vr = 10\ndescription = \"d\"")),
            "`margin`: value reference is not unique",
        ),
        (
            five(entry("margin", "vr = 90")),
            "`margin`: an own variable needs a description",
        ),
        (
            five(entry(
                "margin",
                "vr = 90\ndescription = \"d\"\nunit = \"furlong\"",
            )),
            "`margin`: unit is not defined",
        ),
    ];
    for (entries, message) in cases {
        let e = with_indicators(&entries).expect_err(message);
        assert!(e.contains(message), "{e}");
    }
}
