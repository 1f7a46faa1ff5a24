//! The `.fmu` archive: build it from its parts, and take the binary back out.
//!
//! Pure functions over bytes and paths; the command line (`sma-actuator
//! package`) gathers the parts. Layout, as FMI 2.0 §2.3 prescribes:
//!
//! ```text
//! modelDescription.xml
//! binaries/<platform>/SmaBipennateActuator.{so,dll,dylib}   each one built
//! documentation/index.html
//! documentation/licenses/...   the project's and those linked statically
//! ```
//!
//! Entries are deflated, named with `/` separators and stamped with the zip
//! epoch (1980-01-01), so the same parts always give the same bytes.

use crate::binary_check::Platform;
use sma_actuator::fmi2::variables::VariableSpec;
use std::fmt::Write as _;
use std::io::{self, Cursor, Read, Seek, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

/// The FMU's model identifier: the name of the binary and of the archive.
pub use sma_actuator::fmi2::MODEL_IDENTIFIER;

/// The platform folder of the binary that [`extract_binary`] takes out.
pub const PLATFORM: &str = "linux64";

/// Where the linux64 binary sits inside the archive.
pub fn binary_entry() -> String {
    format!("binaries/{PLATFORM}/{MODEL_IDENTIFIER}.so")
}

/// Where the binary of `p` sits inside the archive.
pub fn platform_entry(p: &Platform) -> String {
    format!("binaries/{}/{MODEL_IDENTIFIER}.{}", p.folder, p.ext)
}

/// `documentation/licenses/`: the project's license and those of what the
/// binaries link statically (the texts are in the repository's licenses/).
pub const LICENSES: [(&str, &[u8]); 7] = [
    ("LICENSE.txt", include_bytes!("../../LICENSE")),
    (
        "THIRD-PARTY.md",
        include_bytes!("../../licenses/THIRD-PARTY.md"),
    ),
    ("MIT.txt", include_bytes!("../../licenses/MIT.txt")),
    (
        "Apache-2.0.txt",
        include_bytes!("../../licenses/Apache-2.0.txt"),
    ),
    ("GPL-3.0.txt", include_bytes!("../../licenses/GPL-3.0.txt")),
    (
        "GCC-runtime-library-exception-3.1.txt",
        include_bytes!("../../licenses/GCC-runtime-library-exception-3.1.txt"),
    ),
    (
        "mingw-w64.txt",
        include_bytes!("../../licenses/mingw-w64.txt"),
    ),
];

/// Why packaging or unpacking failed.
#[derive(Debug)]
pub enum PackageError {
    Io {
        path: PathBuf,
        source: io::Error,
    },
    Zip(zip::result::ZipError),
    /// An archive without the entry asked for.
    Missing {
        entry: String,
    },
}

impl std::fmt::Display for PackageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Self::Zip(e) => write!(f, "zip archive: {e}"),
            Self::Missing { entry } => write!(f, "the archive has no entry `{entry}`"),
        }
    }
}

impl std::error::Error for PackageError {}

impl From<zip::result::ZipError> for PackageError {
    fn from(e: zip::result::ZipError) -> Self {
        Self::Zip(e)
    }
}

/// The parts of the archive.
pub struct Contents<'a> {
    /// `modelDescription.xml`.
    pub model_description: &'a str,
    /// The shared library of each platform included, each platform once.
    pub binaries: &'a [(Platform, &'a [u8])],
    /// `documentation/index.html`.
    pub documentation: &'a str,
    /// `documentation/licenses/<name>`.
    pub licenses: &'a [(&'a str, &'a [u8])],
}

/// The archive as bytes.
pub fn fmu_bytes(c: &Contents) -> Result<Vec<u8>, PackageError> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let mut entries: Vec<(String, &[u8])> = vec![(
        "modelDescription.xml".into(),
        c.model_description.as_bytes(),
    )];
    entries.extend(c.binaries.iter().map(|(p, b)| (platform_entry(p), *b)));
    entries.push((
        "documentation/index.html".into(),
        c.documentation.as_bytes(),
    ));
    let licenses = c.licenses.iter();
    entries.extend(licenses.map(|(n, b)| (format!("documentation/licenses/{n}"), *b)));
    for (name, bytes) in entries {
        zip.start_file(name, options)?;
        zip.write_all(bytes).map_err(zip::result::ZipError::Io)?;
    }
    Ok(zip.finish()?.into_inner())
}

/// Writes the archive to `out`, creating its folder.
pub fn write_fmu(out: &Path, c: &Contents) -> Result<(), PackageError> {
    let bytes = fmu_bytes(c)?;
    let io = |source| PackageError::Io {
        path: out.to_path_buf(),
        source,
    };
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    std::fs::write(out, bytes).map_err(io)
}

/// Reads one entry of an archive.
pub fn read_entry(archive: impl Read + Seek, entry: &str) -> Result<Vec<u8>, PackageError> {
    let mut zip = ZipArchive::new(archive)?;
    let mut file = match zip.by_name(entry) {
        Ok(f) => f,
        Err(zip::result::ZipError::FileNotFound) => {
            return Err(PackageError::Missing {
                entry: entry.into(),
            })
        }
        Err(e) => return Err(e.into()),
    };
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes)
        .map_err(zip::result::ZipError::Io)?;
    Ok(bytes)
}

/// Extracts the linux64 binary of the `.fmu` at `fmu` into folder `dir`, as
/// an importer does before loading it; returns the path of the `.so`.
pub fn extract_binary(fmu: &Path, dir: &Path) -> Result<PathBuf, PackageError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PackageError::Io { path, source }
    };
    let file = std::fs::File::open(fmu).map_err(io(fmu))?;
    let bytes = read_entry(file, &binary_entry())?;
    let so = dir.join(format!("{MODEL_IDENTIFIER}.so"));
    std::fs::write(&so, bytes).map_err(io(&so))?;
    Ok(so)
}

/// What `documentation/index.html` says when no modelling notes are given.
pub const MODELLING_PLACEHOLDER: &str =
    "<p>The modelling choices are described in the README of the source repository.</p>";

/// The paper the model implements.
pub const PAPER: &str = "K. L. Chaurasiya, A. Sri Harsha, Y. Sinha, B. Bhattacharya: \
Design and development of non-magnetic hierarchical actuator powered by shape memory alloy \
based bipennate muscle. Scientific Reports 12, 10758 (2022), doi:10.1038/s41598-022-14848-w.";

/// `documentation/index.html`: what the model is, the platforms of the
/// binaries with the oldest system of each, every variable with its unit,
/// start value and description, the modelling choices (an HTML fragment, or
/// a placeholder) and the paper reference.
pub fn documentation_html(
    vars: &[VariableSpec],
    guid: &str,
    platforms: &[Platform],
    modelling: Option<&str>,
) -> String {
    let mut h = String::new();
    h.push_str(concat!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\">",
        "<title>SmaBipennateActuator</title>\n",
        "<style>body{font-family:sans-serif;max-width:70em;margin:auto}",
        "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px}",
        "th{background:#eee}</style></head>\n<body>\n",
        "<h1>SmaBipennateActuator</h1>\n",
        "<p>An FMI 2.0 model (Co-Simulation and Model Exchange) of a bipennate actuator driven by ",
        "Joule-heated NiTi shape-memory-alloy wires: the voltage heats the wire, ",
        "the martensite turns to austenite, the wire contracts against a bias ",
        "spring and the arm delivers a muscle force and a stroke. Heat balance, ",
        "phase kinetics with stress-dependent transformation temperatures, ",
        "constitutive law and bipennate kinematics are integrated by an implicit ",
        "Radau IIA solver that lands exactly on every communication point.</p>\n",
    ));
    let _ = writeln!(
        h,
        "<p>Model identifier <code>{MODEL_IDENTIFIER}</code>, GUID <code>{}</code>.</p>",
        escape(guid)
    );
    platforms_table(&mut h, platforms);
    variables_table(&mut h, vars);
    h.push_str("<h2>Modelling choices</h2>\n");
    h.push_str(modelling.unwrap_or(MODELLING_PLACEHOLDER));
    let _ = write!(
        h,
        "\n<h2>Reference</h2>\n<p>{}</p>\n</body>\n</html>\n",
        escape(PAPER)
    );
    h
}

/// Markdown notes (e.g. `docs/modelling.md`) as an HTML fragment for the
/// "Modelling choices" section: tables on, headings demoted two levels so
/// that the notes' own `#` title sits below that section's `<h2>`.
pub fn markdown_fragment(markdown: &str) -> String {
    use pulldown_cmark::{html, Event, HeadingLevel, Options, Parser, Tag, TagEnd};
    let demote = |level: HeadingLevel| {
        HeadingLevel::try_from((level as usize + 2).min(6)).unwrap_or(HeadingLevel::H6)
    };
    let events = Parser::new_ext(markdown, Options::ENABLE_TABLES).map(|e| match e {
        Event::Start(Tag::Heading {
            level,
            id,
            classes,
            attrs,
        }) => Event::Start(Tag::Heading {
            level: demote(level),
            id,
            classes,
            attrs,
        }),
        Event::End(TagEnd::Heading(level)) => Event::End(TagEnd::Heading(demote(level))),
        other => other,
    });
    let mut out = String::new();
    html::push_html(&mut out, events);
    out
}

/// The binaries in this archive and the oldest system each runs on.
fn platforms_table(h: &mut String, platforms: &[Platform]) {
    h.push_str("<h2>Platforms</h2>\n<table>\n<tr><th>folder</th><th>binary</th>");
    h.push_str("<th>runs on</th></tr>\n");
    for p in platforms {
        let _ = writeln!(
            h,
            "<tr><td><code>binaries/{}</code></td><td><code>{MODEL_IDENTIFIER}.{}</code></td><td>{}</td></tr>",
            p.folder,
            p.ext,
            escape(p.min_os)
        );
    }
    h.push_str("</table>\n<p>The licenses of the project and of what the binaries link ");
    h.push_str("statically are in <code>documentation/licenses/</code>.</p>\n");
}

/// The causalities, in the order users look for them, with their headings.
const GROUPS: [(&str, &str); 6] = [
    ("input", "Inputs"),
    ("output", "Outputs"),
    ("parameter", "Parameters"),
    ("calculatedParameter", "Calculated parameters"),
    ("local", "Other quantities (locals)"),
    ("independent", "Independent variable"),
];

/// The variables grouped by causality (start values in SI units).
fn variables_table(h: &mut String, vars: &[VariableSpec]) {
    h.push_str("<h2>Variables</h2>\n<p>Start values are in the SI unit of the variable.</p>\n");
    for (causality, title) in GROUPS {
        let in_group: Vec<&VariableSpec> =
            vars.iter().filter(|v| v.causality == causality).collect();
        write_group(h, title, &in_group);
    }
}

fn write_group(h: &mut String, title: &str, vars: &[&VariableSpec]) {
    if vars.is_empty() {
        return;
    }
    let _ = writeln!(h, "<h3>{title}</h3>");
    h.push_str("<table>\n<tr><th>name</th><th>type</th><th>variability</th>");
    h.push_str("<th>unit</th><th>display unit</th><th>start</th><th>description</th></tr>\n");
    for v in vars {
        let cells = [
            v.name,
            v.type_name,
            v.variability,
            v.unit.unwrap_or(""),
            v.display_unit.unwrap_or(""),
            v.start.unwrap_or("—"),
            v.description,
        ];
        h.push_str("<tr>");
        for (i, c) in cells.iter().enumerate() {
            let tag = if i == 0 { "td><code" } else { "td" };
            let close = if i == 0 { "code></td" } else { "td" };
            let _ = write!(h, "<{tag}>{}</{close}>", escape(c));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
}

/// Escapes text for HTML element content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::binary_check::PLATFORMS;

    const BINARIES: [(Platform, &[u8]); 2] =
        [(PLATFORMS[0], b"\x7fELF fake"), (PLATFORMS[2], b"MZ fake")];

    fn contents() -> Contents<'static> {
        Contents {
            model_description: "<fmiModelDescription/>",
            binaries: &BINARIES,
            documentation: "<html></html>",
            licenses: &[("MIT.txt", b"MIT")],
        }
    }

    #[test]
    fn archive_has_the_entries_deflated_with_slashes() {
        let bytes = fmu_bytes(&contents()).unwrap();
        let mut zip = ZipArchive::new(Cursor::new(&bytes)).unwrap();
        let mut names = Vec::new();
        for i in 0..zip.len() {
            let f = zip.by_index(i).unwrap();
            assert_eq!(f.compression(), CompressionMethod::Deflated);
            names.push(f.name().unwrap().to_string());
        }
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/SmaBipennateActuator.so",
                "binaries/win64/SmaBipennateActuator.dll",
                "documentation/index.html",
                "documentation/licenses/MIT.txt"
            ]
        );
        let so = read_entry(Cursor::new(&bytes), &binary_entry()).unwrap();
        assert_eq!(so, b"\x7fELF fake");
    }

    #[test]
    fn same_parts_same_bytes() {
        assert_eq!(
            fmu_bytes(&contents()).unwrap(),
            fmu_bytes(&contents()).unwrap()
        );
    }

    #[test]
    fn missing_entry_is_named() {
        let bytes = fmu_bytes(&contents()).unwrap();
        let e = read_entry(Cursor::new(&bytes), "nope.txt").unwrap_err();
        assert!(e.to_string().contains("nope.txt"));
    }

    #[test]
    fn documentation_lists_variables_and_escapes() {
        let vars = sma_actuator::fmi2::variables::VARIABLES;
        let html = documentation_html(vars, "{g}", &PLATFORMS, Some("<p>notes & more</p>"));
        for v in vars {
            assert!(
                html.contains(&format!("<code>{}</code>", escape(v.name))),
                "{}",
                v.name
            );
        }
        assert!(html.contains("<p>notes & more</p>"));
        assert!(html.contains("bipennate muscle"));
        for p in PLATFORMS {
            assert!(
                html.contains(&format!("binaries/{}", p.folder)),
                "{}",
                p.folder
            );
            assert!(html.contains(&escape(p.min_os)), "{}", p.min_os);
        }
        let placeholder = documentation_html(vars, "{g}", &PLATFORMS[..1], None);
        assert!(placeholder.contains(MODELLING_PLACEHOLDER));
        assert_eq!(escape("a<b&\"c\""), "a&lt;b&amp;&quot;c&quot;");
    }

    #[test]
    fn markdown_notes_become_a_fragment_below_h2() {
        let html = markdown_fragment(
            "# Notes\n\n## Eq (5)\n\n`a < b` and *c*\n\n| x | y |\n|---|---|\n| 1 | 2 |\n",
        );
        assert!(html.contains("<h3>Notes</h3>"), "{html}");
        assert!(html.contains("<h4>Eq (5)</h4>"), "{html}");
        assert!(html.contains("<code>a &lt; b</code>"), "{html}");
        assert!(html.contains("<table>"), "{html}");
    }
}
