//! The symbol checks every format shares: the exports against
//! the function table of the binary's FMI version, Rust mangling; and the
//! lists in messages.

use super::{Fmi, Report};
use std::collections::BTreeSet;

/// At most `max` names joined by `, `, then how many more; a name longer
/// than 60 characters (a mangled Rust symbol) cut to its first 57.
pub(super) fn list<S: AsRef<str>>(names: &[S], max: usize) -> String {
    let mut out: Vec<String> = names
        .iter()
        .take(max)
        .map(|n| {
            let n = n.as_ref();
            match n.char_indices().nth(57) {
                Some((cut, _)) if n.chars().count() > 60 => format!("{}...", &n[..cut]),
                _ => n.to_string(),
            }
        })
        .collect();
    let more = names.len().saturating_sub(max);
    if more > 0 {
        out.push(format!("and {more} more"));
    }
    out.join(", ")
}

/// The expected exports of a binary of `fmi`.
pub(super) fn expected(fmi: Fmi) -> BTreeSet<&'static str> {
    fmi.exports().into_iter().collect()
}

/// The version whose `fmiXGetVersion` is among `exported`, if exactly one.
pub(super) fn version_of<S: AsRef<str> + Ord>(exported: &BTreeSet<S>) -> Option<Fmi> {
    let has = |v: Fmi| exported.iter().any(|e| e.as_ref() == v.version_function());
    let mut found = Fmi::ALL.into_iter().filter(|v| has(*v));
    match (found.next(), found.next()) {
        (Some(v), None) => Some(v),
        _ => None,
    }
}

/// What a failed export check adds when the binary is one of the other
/// FMI version: a wrong file given, not a broken one.
fn other_version(fmi: Fmi, exported: &BTreeSet<String>) -> String {
    match version_of(exported) {
        Some(found) if found != fmi => format!(
            " (it exports {}: an {found} binary, not {fmi})",
            found.version_function()
        ),
        _ => String::new(),
    }
}

/// The two export checks every format has: every function of the version's
/// table among the exported functions (`functions`), and nothing among the
/// exported symbols (`exported`) but them. `prefix` names the slice of a
/// universal file, `what` the table read; the checks are named by the
/// version (`fmi2-exports`, `only-fmi3-exports`).
pub(super) fn export_checks(
    r: &mut Report,
    prefix: &str,
    what: &str,
    exported: &BTreeSet<String>,
    functions: &BTreeSet<String>,
) {
    let fmi = r.fmi;
    let v = fmi.prefix();
    let expected = expected(fmi);
    let missing: Vec<String> = expected
        .iter()
        .filter(|e| !functions.contains(**e))
        .map(|e| {
            if exported.contains(*e) {
                format!("{e} (exported, not a function in code)")
            } else {
                e.to_string()
            }
        })
        .collect();
    let n = expected.len();
    if missing.is_empty() {
        r.add(
            format!("{prefix}{v}-exports"),
            true,
            format!("{what}: all {n} {v}* functions of the FMU's table, defined functions in code"),
        );
    } else {
        r.add(
            format!("{prefix}{v}-exports"),
            false,
            format!(
                "{what}: {} of the {n} {v}* functions not exported: {}{}",
                missing.len(),
                list(&missing, 8),
                other_version(fmi, exported)
            ),
        );
    }
    let extra: Vec<&String> = exported
        .iter()
        .filter(|e| !expected.contains(e.as_str()))
        .collect();
    if extra.is_empty() {
        r.add(
            format!("{prefix}only-{v}-exports"),
            true,
            format!("{what}: {} symbols, all {v}*", exported.len()),
        );
    } else {
        r.add(
            format!("{prefix}only-{v}-exports"),
            false,
            format!(
                "{what}: {} exported: {}",
                plural(extra.len(), "other symbol"),
                list(&extra, 8)
            ),
        );
    }
}

/// Whether a symbol name is Rust-mangled: legacy (`_ZN...`) or v0 (`_R...`).
pub(super) fn is_rust_mangled(name: &str) -> bool {
    name.starts_with("_ZN")
        || name
            .strip_prefix("_R")
            .and_then(|rest| rest.chars().next())
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// No Rust-mangled name among `names` (what the dynamic linker sees,
/// defined or undefined).
pub(super) fn mangled_check<'a>(
    r: &mut Report,
    prefix: &str,
    what: &str,
    names: impl IntoIterator<Item = &'a str>,
) {
    let mut found: Vec<&str> = names.into_iter().filter(|n| is_rust_mangled(n)).collect();
    found.sort_unstable();
    found.dedup();
    if found.is_empty() {
        r.add(
            format!("{prefix}no-rust-symbols"),
            true,
            format!("no Rust-mangled (_ZN..., _R...) name among the {what}"),
        );
    } else {
        r.add(
            format!("{prefix}no-rust-symbols"),
            false,
            format!(
                "{} among the {what}: {}",
                plural(found.len(), "Rust-mangled name"),
                list(&found, 5)
            ),
        );
    }
}

/// `1 symbol`, `2 symbols`.
pub(super) fn plural(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

pub(super) fn lossy(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rust_mangling_is_recognised() {
        assert!(is_rust_mangled("_ZN4core3fmt5write17h0123456789abcdefE"));
        assert!(is_rust_mangled("_RNvCs1234_7mycrate3foo"));
        assert!(!is_rust_mangled("fmi2DoStep"));
        assert!(!is_rust_mangled("_R"));
        assert!(!is_rust_mangled("__cxa_finalize"));
    }

    #[test]
    fn the_version_is_that_of_the_one_get_version() {
        let set =
            |names: &[&str]| -> BTreeSet<String> { names.iter().map(|n| n.to_string()).collect() };
        assert_eq!(version_of(&set(&["fmi3GetVersion", "x"])), Some(Fmi::V3));
        assert_eq!(version_of(&set(&["fmi2GetVersion"])), Some(Fmi::V2));
        assert_eq!(
            version_of(&set(&["fmi2GetVersion", "fmi3GetVersion"])),
            None
        );
        assert_eq!(version_of(&set(&["fmi3DoStep"])), None);
        let text = other_version(Fmi::V3, &set(&["fmi2GetVersion"]));
        assert_eq!(
            text,
            " (it exports fmi2GetVersion: an FMI 2.0 binary, not FMI 3.0)"
        );
        assert_eq!(other_version(Fmi::V2, &set(&["fmi2GetVersion"])), "");
    }

    #[test]
    fn lists_are_cut() {
        assert_eq!(list(&["a", "b", "c"], 2), "a, b, and 1 more");
        assert_eq!(list(&["a"], 2), "a");
        let long = "x".repeat(61);
        assert_eq!(list(&[long.as_str()], 2), format!("{}...", &long[..57]));
        assert_eq!(list(&["y".repeat(60)], 2), "y".repeat(60));
    }
}
