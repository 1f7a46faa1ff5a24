//! modelDescription.xml for FMI 3.0 (Model Exchange and Co-Simulation) from
//! the same validated interface as the 2.0 one ([`super::xml`]): the same
//! variables, names, value references, units and descriptions; Real is
//! Float64 and Integer Int32; value references (not indices) in
//! ModelStructure; the event indicators as variables
//! (`fmi3_event_indicator` in the TOML).

use super::spec::{Interface, Variable};
use super::xml::{
    default_experiment, dependencies, document, element, empty, log_categories, root_attrs,
    type_attrs, unit_definitions, variable_attrs, Attrs, W,
};
use std::io;

/// Writes the whole document; `token` is `instantiationToken`, `generated`
/// `generationDateAndTime`.
pub fn model_description(
    spec: &Interface,
    token: &str,
    version: &str,
    generated: &str,
) -> io::Result<String> {
    if !spec.type_definitions.is_empty() {
        // Importers that matter here drop Enumerations; the interface has none.
        return Err(io::Error::other(
            "FMI 3.0: Enumeration types are not written",
        ));
    }
    let root = root_attrs(
        spec,
        ("3.0", "instantiationToken", token),
        version,
        generated,
    );
    document(&root, |w| {
        model_exchange(w, spec)?;
        co_simulation(w, spec)?;
        unit_definitions(w, &spec.units)?;
        log_categories(w, spec, |text| spec.in_fmi3_words(text))?;
        default_experiment(w, spec)?;
        model_variables(w, spec)?;
        model_structure(w, spec)
    })
}

/// The capabilities both interfaces share (FMI 3.0 spelling).
fn common_flags(spec: &Interface) -> Attrs<'static> {
    let flag = |name, on: bool| (name, on.to_string());
    vec![
        ("modelIdentifier", spec.model.model_identifier.clone()),
        flag("needsExecutionTool", false),
        flag("canBeInstantiatedOnlyOncePerProcess", false),
        flag("canGetAndSetFMUState", true),
        flag("canSerializeFMUState", true),
        flag("providesDirectionalDerivatives", true),
    ]
}

fn model_exchange(w: &mut W, spec: &Interface) -> io::Result<()> {
    let mut attrs = common_flags(spec);
    attrs.push(("needsCompletedIntegratorStep", "true".into()));
    empty(w, "ModelExchange", &attrs)
}

/// Co-Simulation as the 2.0 one: variable steps, first output
/// derivatives; early return at a state limit (and, with Event Mode, at a
/// branch switch), the switches and limits as events.
fn co_simulation(w: &mut W, spec: &Interface) -> io::Result<()> {
    let mut attrs = common_flags(spec);
    attrs.extend([
        ("canHandleVariableCommunicationStepSize", "true".into()),
        ("maxOutputDerivativeOrder", "1".into()),
        ("mightReturnEarlyFromDoStep", "true".into()),
        ("hasEventMode", "true".into()),
    ]);
    empty(w, "CoSimulation", &attrs)
}

/// The FMI 3.0 element of a variable type.
fn type_element(type_name: &str) -> io::Result<&'static str> {
    match type_name {
        "Real" => Ok("Float64"),
        "Integer" => Ok("Int32"),
        "Boolean" => Ok("Boolean"),
        "String" => Ok("String"),
        other => Err(io::Error::other(format!(
            "FMI 3.0: no element for type {other}"
        ))),
    }
}

fn model_variables(w: &mut W, spec: &Interface) -> io::Result<()> {
    element(w, "ModelVariables", &vec![], |w| {
        for v in &spec.variables {
            variable(w, spec, v)?;
        }
        for e in spec.fmi3_event_indicators.iter() {
            let Some(vr) = e.vr else { continue };
            let mut attrs: Attrs = vec![
                ("name", e.name.clone()),
                ("valueReference", vr.to_string()),
                (
                    "description",
                    e.description
                        .clone()
                        .expect("validated: own indicators have one"),
                ),
                ("causality", "local".into()),
                ("variability", "continuous".into()),
                ("initial", "calculated".into()),
            ];
            if let Some(u) = &e.unit {
                attrs.push(("unit", u.clone()));
            }
            empty(w, "Float64", &attrs)?;
        }
        Ok(())
    })
}

/// One variable: FMI 3.0 puts the type's attributes on the variable.
fn variable(w: &mut W, spec: &Interface, v: &Variable) -> io::Result<()> {
    let mut attrs = variable_attrs(v);
    for (name, value) in attrs.iter_mut() {
        if *name == "description" {
            *value = spec.in_fmi3_words(value);
        }
    }
    if let Some(i) = &v.initial {
        attrs.push(("initial", i.clone()));
    }
    let state = v.derivative.as_deref().map(|s| vr_of(spec, s).to_string());
    attrs.extend(type_attrs(v, state));
    empty(w, type_element(&v.type_name)?, &attrs)
}

/// The value reference of the variable named `name` (validated).
fn vr_of(spec: &Interface, name: &str) -> u32 {
    spec.find(name).expect("validated name").vr
}

fn model_structure(w: &mut W, spec: &Interface) -> io::Result<()> {
    element(w, "ModelStructure", &vec![], |w| {
        for v in spec.variables.iter().filter(|v| v.causality == "output") {
            unknown(w, spec, "Output", v.vr, v.depends_on.as_deref())?;
        }
        for v in spec.derivatives() {
            unknown(
                w,
                spec,
                "ContinuousStateDerivative",
                v.vr,
                v.depends_on.as_deref(),
            )?;
        }
        for v in spec.variables.iter().filter(|v| spec.is_initial_unknown(v)) {
            unknown(
                w,
                spec,
                "InitialUnknown",
                v.vr,
                v.initial_depends_on.as_deref(),
            )?;
        }
        for e in &spec.fmi3_event_indicators {
            let vr = e.vr.unwrap_or_else(|| vr_of(spec, &e.name));
            empty(
                w,
                "EventIndicator",
                &vec![("valueReference", vr.to_string())],
            )?;
        }
        Ok(())
    })
}

/// An unknown of ModelStructure; `deps` None leaves `dependencies` out
/// (depends on all knowns), an empty list writes `dependencies=""`.
fn unknown(
    w: &mut W,
    spec: &Interface,
    element_name: &str,
    vr: u32,
    deps: Option<&[String]>,
) -> io::Result<()> {
    let mut attrs: Attrs = vec![("valueReference", vr.to_string())];
    if let Some(deps) = deps {
        let vrs = deps.iter().map(|d| u64::from(vr_of(spec, d))).collect();
        attrs.extend(dependencies(vrs));
    }
    empty(w, element_name, &attrs)
}
