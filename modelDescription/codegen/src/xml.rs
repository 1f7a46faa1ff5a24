//! modelDescription.xml (FMI 2.0, Model Exchange and Co-Simulation) from the
//! validated interface.

use super::spec::{format_real, Interface, Unit, Variable};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use std::io;

pub(crate) type W = Writer<Vec<u8>>;

/// Attribute list with owned values; empty values are left out.
pub(crate) type Attrs<'a> = Vec<(&'a str, String)>;

/// Writes the whole document; `generated` is `generationDateAndTime`.
pub fn model_description(
    spec: &Interface,
    guid: &str,
    version: &str,
    generated: &str,
) -> io::Result<String> {
    let mut root = root_attrs(spec, ("2.0", "guid", guid), version, generated);
    root.push((
        "numberOfEventIndicators",
        spec.model.event_indicators.to_string(),
    ));
    document(&root, |w| {
        model_exchange(w, spec)?;
        co_simulation(w, spec)?;
        unit_definitions(w, &spec.units)?;
        type_definitions(w, spec)?;
        log_categories(w, spec, str::to_owned)?;
        default_experiment(w, spec)?;
        model_variables(w, spec)?;
        model_structure(w, spec)
    })
}

/// The root element's attributes both versions have, in this order;
/// `(fmi_version, id_name, id)`: "2.0", "guid" or "3.0",
/// "instantiationToken".
pub(crate) fn root_attrs<'a>(
    spec: &Interface,
    (fmi_version, id_name, id): (&str, &'a str, &str),
    version: &str,
    generated: &str,
) -> Attrs<'a> {
    let m = &spec.model;
    vec![
        ("fmiVersion", fmi_version.into()),
        ("modelName", m.model_name.clone()),
        (id_name, id.into()),
        ("description", m.description.clone()),
        ("author", m.author.clone()),
        ("version", version.into()),
        ("license", m.license.clone()),
        (
            "generationTool",
            format!("sma-actuator {version} build.rs (quick-xml)"),
        ),
        ("generationDateAndTime", generated.into()),
        ("variableNamingConvention", "structured".into()),
    ]
}

/// The whole document: the XML declaration and `fmiModelDescription` with
/// `root` and the content `body` writes.
pub(crate) fn document<F>(root: &Attrs, body: F) -> io::Result<String>
where
    F: FnOnce(&mut W) -> io::Result<()>,
{
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    element(&mut w, "fmiModelDescription", root, body)?;
    let mut text = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    Ok(text)
}

pub(crate) fn element<F>(w: &mut W, name: &str, attrs: &Attrs, inner: F) -> io::Result<()>
where
    F: FnOnce(&mut W) -> io::Result<()>,
{
    let pairs = attrs.iter().map(|(k, v)| (*k, v.as_str()));
    w.create_element(name)
        .with_attributes(pairs)
        .write_inner_content(inner)?;
    Ok(())
}

pub(crate) fn empty(w: &mut W, name: &str, attrs: &Attrs) -> io::Result<()> {
    let pairs = attrs.iter().map(|(k, v)| (*k, v.as_str()));
    w.create_element(name)
        .with_attributes(pairs)
        .write_empty()?;
    Ok(())
}

/// The capability flags: true only for what src/fmi2 really implements.
fn co_simulation(w: &mut W, spec: &Interface) -> io::Result<()> {
    let flag = |name, on: bool| (name, on.to_string());
    let attrs: Attrs = vec![
        ("modelIdentifier", spec.model.model_identifier.clone()),
        flag("needsExecutionTool", false),
        flag("canHandleVariableCommunicationStepSize", true),
        flag("canInterpolateInputs", true),
        ("maxOutputDerivativeOrder", "1".into()),
        flag("canRunAsynchronuously", false),
        flag("canBeInstantiatedOnlyOncePerProcess", false),
        flag("canNotUseMemoryManagementFunctions", true),
        flag("canGetAndSetFMUstate", true),
        flag("canSerializeFMUstate", true),
        flag("providesDirectionalDerivative", true),
    ];
    empty(w, "CoSimulation", &attrs)
}

/// The Model Exchange flags: the same binary, the same capabilities.
fn model_exchange(w: &mut W, spec: &Interface) -> io::Result<()> {
    let flag = |name, on: bool| (name, on.to_string());
    let attrs: Attrs = vec![
        ("modelIdentifier", spec.model.model_identifier.clone()),
        flag("needsExecutionTool", false),
        flag("completedIntegratorStepNotNeeded", false),
        flag("canBeInstantiatedOnlyOncePerProcess", false),
        flag("canNotUseMemoryManagementFunctions", true),
        flag("canGetAndSetFMUstate", true),
        flag("canSerializeFMUstate", true),
        flag("providesDirectionalDerivative", true),
    ];
    empty(w, "ModelExchange", &attrs)
}

pub(crate) fn unit_definitions(w: &mut W, units: &[Unit]) -> io::Result<()> {
    element(w, "UnitDefinitions", &vec![], |w| {
        for u in units {
            unit(w, u)?;
        }
        Ok(())
    })
}

/// The Enumeration types, if there are any.
fn type_definitions(w: &mut W, spec: &Interface) -> io::Result<()> {
    if spec.type_definitions.is_empty() {
        return Ok(());
    }
    element(w, "TypeDefinitions", &vec![], |w| {
        for t in &spec.type_definitions {
            let attrs: Attrs = vec![
                ("name", t.name.clone()),
                ("description", t.description.clone()),
            ];
            element(w, "SimpleType", &attrs, |w| {
                element(w, "Enumeration", &vec![], |w| {
                    for it in &t.items {
                        let item: Attrs = vec![
                            ("name", it.name.clone()),
                            ("value", it.value.to_string()),
                            ("description", it.description.clone()),
                        ];
                        empty(w, "Item", &item)?;
                    }
                    Ok(())
                })
            })?;
        }
        Ok(())
    })
}

fn unit(w: &mut W, u: &Unit) -> io::Result<()> {
    let name: Attrs = vec![("name", u.name.clone())];
    let base: Attrs = u
        .base
        .exponents()
        .into_iter()
        .map(|(k, e)| (k, e.to_string()))
        .collect();
    if base.is_empty() && u.display.is_empty() {
        return empty(w, "Unit", &name);
    }
    element(w, "Unit", &name, |w| {
        if !base.is_empty() {
            empty(w, "BaseUnit", &base)?;
        }
        for d in &u.display {
            let mut attrs: Attrs = vec![("name", d.name.clone())];
            if d.factor != 1.0 {
                attrs.push(("factor", format_real(d.factor)));
            }
            if d.offset != 0.0 {
                attrs.push(("offset", format_real(d.offset)));
            }
            empty(w, "DisplayUnit", &attrs)?;
        }
        Ok(())
    })
}

/// The log categories, their descriptions as `words` puts them (2.0: as
/// written, 3.0: in the 3.0 names).
pub(crate) fn log_categories(
    w: &mut W,
    spec: &Interface,
    words: impl Fn(&str) -> String,
) -> io::Result<()> {
    element(w, "LogCategories", &vec![], |w| {
        for c in &spec.log_categories {
            let attrs = vec![
                ("name", c.name.clone()),
                ("description", words(&c.description)),
            ];
            empty(w, "Category", &attrs)?;
        }
        Ok(())
    })
}

pub(crate) fn default_experiment(w: &mut W, spec: &Interface) -> io::Result<()> {
    let e = &spec.default_experiment;
    let attrs: Attrs = vec![
        ("startTime", format_real(e.start_time)),
        ("stopTime", format_real(e.stop_time)),
        ("tolerance", format_real(e.tolerance)),
        ("stepSize", format_real(e.step_size)),
    ];
    empty(w, "DefaultExperiment", &attrs)
}

fn model_variables(w: &mut W, spec: &Interface) -> io::Result<()> {
    element(w, "ModelVariables", &vec![], |w| {
        for (i, v) in spec.variables.iter().enumerate() {
            // The index is what ModelStructure refers to: say it.
            let comment = format!(" index {}: {} ", i + 1, v.name);
            w.write_event(Event::Comment(quick_xml::events::BytesText::new(&comment)))?;
            scalar_variable(w, spec, v)?;
        }
        Ok(())
    })
}

fn scalar_variable(w: &mut W, spec: &Interface, v: &Variable) -> io::Result<()> {
    let mut attrs = variable_attrs(v);
    if let Some(i) = &v.initial {
        attrs.push(("initial", i.clone()));
    }
    let mut typed: Attrs = Vec::new();
    if let Some(t) = &v.declared_type {
        typed.push(("declaredType", t.clone()));
    }
    let state = v
        .derivative
        .as_deref()
        .map(|s| spec.index_of(s).to_string());
    typed.extend(type_attrs(v, state));
    element(w, "ScalarVariable", &attrs, |w| {
        empty(w, &v.type_name, &typed)
    })
}

/// A variable's own attributes, in both versions.
pub(crate) fn variable_attrs(v: &Variable) -> Attrs<'static> {
    vec![
        ("name", v.name.clone()),
        ("valueReference", v.vr.to_string()),
        ("description", v.description.clone()),
        ("causality", v.causality.clone()),
        ("variability", v.variability.clone()),
    ]
}

/// Its type's attributes (2.0: on the type element, 3.0: on the
/// variable); `derivative`: how this version refers to the state.
pub(crate) fn type_attrs(v: &Variable, derivative: Option<String>) -> Attrs<'static> {
    let optional = [
        ("unit", v.unit.clone()),
        ("displayUnit", v.display_unit.clone()),
        ("min", v.min.map(|x| x.to_string())),
        ("max", v.max.map(|x| x.to_string())),
        ("start", v.start_text()),
        ("derivative", derivative),
        ("nominal", v.nominal.map(format_real)),
    ];
    optional
        .into_iter()
        .filter_map(|(k, x)| x.map(|x| (k, x)))
        .collect()
}

fn model_structure(w: &mut W, spec: &Interface) -> io::Result<()> {
    element(w, "ModelStructure", &vec![], |w| {
        element(w, "Outputs", &vec![], |w| {
            for v in spec.variables.iter().filter(|v| v.causality == "output") {
                unknown(w, spec, v, v.depends_on.as_deref())?;
            }
            Ok(())
        })?;
        element(w, "Derivatives", &vec![], |w| {
            for v in spec.derivatives() {
                unknown(w, spec, v, v.depends_on.as_deref())?;
            }
            Ok(())
        })?;
        element(w, "InitialUnknowns", &vec![], |w| {
            for v in spec.variables.iter().filter(|v| spec.is_initial_unknown(v)) {
                unknown(w, spec, v, v.initial_depends_on.as_deref())?;
            }
            Ok(())
        })
    })
}

/// An `<Unknown>`; `deps` None leaves `dependencies` out (depends on all
/// knowns), an empty list writes `dependencies=""` (depends on none).
fn unknown(w: &mut W, spec: &Interface, v: &Variable, deps: Option<&[String]>) -> io::Result<()> {
    let mut attrs: Attrs = vec![("index", spec.index_of(&v.name).to_string())];
    if let Some(deps) = deps {
        let indices = deps.iter().map(|d| spec.index_of(d) as u64).collect();
        attrs.extend(dependencies(indices));
    }
    empty(w, "Unknown", &attrs)
}

/// `dependencies` (sorted) and, unless empty, `dependenciesKind`.
pub(crate) fn dependencies(mut ids: Vec<u64>) -> Attrs<'static> {
    ids.sort_unstable();
    let list: Vec<String> = ids.iter().map(u64::to_string).collect();
    let mut attrs: Attrs = vec![("dependencies", list.join(" "))];
    if !list.is_empty() {
        // Every dependency here is nonlinear or has a time-varying factor.
        attrs.push(("dependenciesKind", vec!["dependent"; list.len()].join(" ")));
    }
    attrs
}
