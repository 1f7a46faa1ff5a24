//! The checks of `Interface::validate` that the build scripts rely on.

use sma_codegen::spec;

/// The interface checks the build scripts run: a model parameter without a range
/// (or with a start outside it) stops the build with a message naming it.
fn interface_check(physics: serde_json::Value) -> Result<(), String> {
    let interface = serde_json::json!({
        "model": {"model_name": "M", "model_identifier": "M", "description": "d",
                  "author": "a", "license": "MIT"},
        "default_experiment": {"start_time": 0.0, "stop_time": 1.0, "tolerance": 1e-6,
                               "step_size": 0.1},
        "log_category": [],
        "unit": [{"name": "m", "base": {"m": 1}}],
        "variable": [{"name": "wire_length", "vr": 1, "type": "Real",
                      "causality": "parameter", "variability": "fixed", "initial": "exact",
                      "start": 0.083, "unit": "m", "description": "l0", "physics": physics}],
    });
    let interface: spec::Interface = serde_json::from_value(interface).unwrap();
    interface.validate()
}

#[test]
fn a_parameter_without_a_range_fails_the_build() {
    assert_eq!(
        interface_check(serde_json::json!({"range": [0.0, 100.0]})),
        Ok(())
    );
    let named = |e: Result<(), String>, what: &str| {
        let e = e.expect_err(what);
        assert!(
            e.starts_with("variable `wire_length`: ") && e.contains(what),
            "{e}"
        );
    };
    named(
        interface_check(serde_json::json!({})),
        "needs its plausible range",
    );
    named(
        interface_check(serde_json::json!({"range": [0.0, 0.05]})),
        "outside",
    );
    named(
        interface_check(serde_json::json!({"range": [1.0, -1.0]})),
        "lo <= hi",
    );
    named(
        interface_check(serde_json::json!({"field": "levels[x].a", "range": [0.0, 1.0]})),
        "is not `name` or `name[index].name`",
    );
}
