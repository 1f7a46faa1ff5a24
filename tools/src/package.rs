//! The `.fmu` archive: build it from its parts, and take the binary back out.
//!
//! Pure functions over bytes and paths; the command line (`sma-actuator
//! package`) gathers the parts. Layout, as FMI 2.0 §2.3 prescribes and
//! FMI 3.0 keeps (an archive is of one version, [`Contents::fmi`]):
//!
//! ```text
//! modelDescription.xml
//! binaries/<platform>/SmaBipennateActuator.{so,dll,dylib}   each one built
//! documentation/index.html
//! documentation/licenses/...   the project's and those linked statically
//! ```
//!
//! `<platform>` is the 2.0 folder (`linux64`, `win64`, `darwin64`, ...) in
//! a 2.0 archive and the 3.0 platform tuple (`x86_64-linux`,
//! `x86_64-windows`, `x86_64-darwin`, ...) in a 3.0 one
//! ([`Platform::folder_for`]).
//!
//! Entries are deflated, named with `/` separators and stamped with the zip
//! epoch (1980-01-01), so the same parts always give the same bytes.

use crate::binary_check::{self, Fmi, Platform, Unreadable, Version};
use object::BinaryFormat;
use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};
use sma_actuator::fmi2::variables::VariableSpec;
use std::fmt::Write as _;
use std::io::{self, Cursor, Read, Seek, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

/// The FMU's model identifier: the name of the binary and of the archive.
pub use sma_actuator::fmi2::MODEL_IDENTIFIER;

/// The platform folder of the binary that [`extract_binary`] takes out
/// (of an FMI 2.0 archive: what `simulate --fmu` loads).
pub const PLATFORM: &str = "linux64";

/// Where the linux64 binary sits inside an FMI 2.0 archive.
pub fn binary_entry() -> String {
    format!("binaries/{PLATFORM}/{MODEL_IDENTIFIER}.so")
}

/// Where the binary of `p` sits inside an archive of version `fmi`.
pub fn platform_entry(p: &Platform, fmi: Fmi) -> String {
    format!(
        "binaries/{}/{MODEL_IDENTIFIER}.{}",
        p.folder_for(fmi),
        p.ext
    )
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
    /// The FMI version of the archive: how its binaries' folders are named.
    pub fmi: Fmi,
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
    entries.extend(
        c.binaries
            .iter()
            .map(|(p, b)| (platform_entry(p, c.fmi), *b)),
    );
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

/// What a packaged binary needs of the system it runs on, read from the
/// binary itself rather than taken from the platform's target: a native
/// build without the cross toolchains needs this machine's glibc, not the
/// 2.17 of the portable one, and the page must say what was built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Needs {
    /// Linux: the newest glibc its symbol versions require (`None`: it
    /// requires no `GLIBC_` version, any glibc will do).
    Glibc(Option<Version>),
    /// Mac: each slice's architecture (as Apple names it) and the minimum
    /// macOS it declares (`None`: it declares none).
    MacOs(Vec<(&'static str, Option<Version>)>),
    /// Windows: nothing a binary states reliably (the PE header's OS version
    /// is the linker's default); the platform's baseline, which the
    /// `imports` check enforces, stands instead.
    Windows,
}

/// One platform folder of the archive and what its binary needs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Packaged {
    pub platform: Platform,
    pub needs: Needs,
}

/// What each binary going into the archive needs, read from its bytes with
/// the readers of [`binary_check`] (the ones its checks use), so that
/// `documentation/index.html` describes exactly the binaries it ships with.
pub fn packaged(binaries: &[(Platform, &[u8])]) -> Result<Vec<Packaged>, Unreadable> {
    binaries
        .iter()
        .map(|(platform, bytes)| {
            let needs = match platform.format {
                BinaryFormat::Elf => Needs::Glibc(binary_check::glibc_needed(bytes)?),
                BinaryFormat::MachO => Needs::MacOs(binary_check::macos_min(bytes)?),
                _ => Needs::Windows,
            };
            Ok(Packaged {
                platform: *platform,
                needs,
            })
        })
        .collect()
}

/// The FMI interfaces `modelDescription.xml` declares, as the standard names
/// them: the page lists what the archive's description offers, not a
/// sentence that can drift from it.
pub fn interfaces(model_description: &str) -> Vec<&'static str> {
    [
        ("<CoSimulation", "Co-Simulation"),
        ("<ModelExchange", "Model Exchange"),
    ]
    .into_iter()
    .filter(|(element, _)| model_description.contains(element))
    .map(|(_, name)| name)
    .collect()
}

/// `a`, `a and b`, `a, b and c`: a list in a sentence.
fn and_list(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [one] => (*one).to_string(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// One variable as `documentation/index.html` lists it: what the archive's
/// description declares.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Variable {
    /// Its name, e.g. `wire_temperature`.
    pub name: String,
    /// As the version names it: `Real`, `Integer` (2.0); `Float64`, `Int32` (3.0).
    pub type_name: String,
    /// `input`, `output`, `parameter`, `local`, ...: the page's group.
    pub causality: String,
    /// `fixed`, `tunable`, `discrete`, `continuous`, ...
    pub variability: String,
    /// The unit, e.g. `K`.
    pub unit: Option<String>,
    /// The preferred display unit, e.g. `degC`.
    pub display_unit: Option<String>,
    /// The start value as the description writes it.
    pub start: Option<String>,
    /// What it is, with the paper's symbol.
    pub description: String,
}

impl From<&VariableSpec> for Variable {
    /// A row of the 2.0 table, which `modelDescription.xml` is written from.
    fn from(v: &VariableSpec) -> Self {
        let owned = |s: Option<&str>| s.map(str::to_string);
        Self {
            name: v.name.into(),
            type_name: v.type_name.into(),
            causality: v.causality.into(),
            variability: v.variability.into(),
            unit: owned(v.unit),
            display_unit: owned(v.display_unit),
            start: owned(v.start),
            description: v.description.into(),
        }
    }
}

/// The variables of an FMI 3.0 `modelDescription.xml`, in its order: each
/// element directly under `<ModelVariables>`, its type the element's name.
/// Read back from the XML rather than from the 2.0 table, since the 3.0
/// description declares more (its types, the event indicators that are
/// variables of their own) and the page lists what ships beside it.
pub fn fmi3_variables(xml: &str) -> Result<Vec<Variable>, String> {
    let bad = |e: quick_xml::Error| format!("the FMI 3.0 modelDescription.xml: {e}");
    let mut reader = Reader::from_str(xml);
    // Depth below <ModelVariables>, once inside it.
    let mut depth: Option<usize> = None;
    let mut out = Vec::new();
    loop {
        match reader.read_event().map_err(bad)? {
            Event::Start(e) => match depth {
                None if e.name().as_ref() == "ModelVariables" => depth = Some(0),
                None => {}
                Some(d) => {
                    if d == 0 {
                        out.push(variable(&e)?);
                    }
                    depth = Some(d + 1);
                }
            },
            Event::Empty(e) if depth == Some(0) => out.push(variable(&e)?),
            Event::End(_) => match depth {
                Some(0) => return Ok(out),
                Some(d) => depth = Some(d - 1),
                None => {}
            },
            Event::Eof => return Ok(out),
            _ => {}
        }
    }
}

/// One variable element of a 3.0 description; it must have a name.
fn variable(e: &BytesStart) -> Result<Variable, String> {
    let type_name = e.name().as_ref().to_string();
    // FMI 3.0's defaults where an attribute is left out.
    let variability = match type_name.as_str() {
        "Float32" | "Float64" => "continuous",
        _ => "discrete",
    };
    let mut v = Variable {
        name: String::new(),
        type_name,
        causality: "local".into(),
        variability: variability.into(),
        unit: None,
        display_unit: None,
        start: None,
        description: String::new(),
    };
    for attribute in e.attributes() {
        let a = attribute.map_err(|err| format!("a <{}> element: {err}", v.type_name))?;
        let value = a
            .normalized_value(XmlVersion::Explicit1_0)
            .map_err(|err| format!("a <{}> element: {err}", v.type_name))?
            .into_owned();
        match a.key.as_ref() {
            "name" => v.name = value,
            "causality" => v.causality = value,
            "variability" => v.variability = value,
            "unit" => v.unit = Some(value),
            "displayUnit" => v.display_unit = Some(value),
            "start" => v.start = Some(value),
            "description" => v.description = value,
            _ => {}
        }
    }
    if v.name.is_empty() {
        return Err(format!("a <{}> variable without a name", v.type_name));
    }
    Ok(v)
}

/// What `documentation/index.html` is made of.
pub struct Page<'a> {
    /// The FMI version of the archive: the wording, the name of the token,
    /// the folders of the binaries.
    pub fmi: Fmi,
    /// The variables of the description, in its order.
    pub variables: &'a [Variable],
    /// The description's GUID (2.0) or instantiationToken (3.0).
    pub token: &'a str,
    /// The interfaces the description declares ([`interfaces`]).
    pub interfaces: &'a [&'a str],
    /// The binaries in the archive and what each needs ([`packaged`]).
    pub platforms: &'a [Packaged],
    /// The modelling notes, an HTML fragment (`None`: a placeholder).
    pub modelling: Option<&'a str>,
}

/// The name FMI gives the description's identity: 2.0's `guid`, 3.0's
/// `instantiationToken`.
pub fn token_name(fmi: Fmi) -> &'static str {
    match fmi {
        Fmi::V2 => "GUID",
        Fmi::V3 => "instantiationToken",
    }
}

/// `documentation/index.html`: what the model is (of which FMI version)
/// and the FMI interfaces its description declares, the platforms packaged
/// with what each binary needs, every variable with its unit, start value
/// and description, the modelling choices (an HTML fragment, or a
/// placeholder) and the paper reference.
pub fn documentation_html(page: &Page) -> String {
    let Page {
        fmi,
        variables,
        token,
        interfaces,
        platforms,
        modelling,
    } = *page;
    let mut h = String::new();
    h.push_str(concat!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\">",
        "<title>SmaBipennateActuator</title>\n",
        "<style>body{font-family:sans-serif;max-width:70em;margin:auto}",
        "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px}",
        "th{background:#eee}</style></head>\n<body>\n",
        "<h1>SmaBipennateActuator</h1>\n",
    ));
    let kinds = match interfaces {
        [] => String::new(),
        names => format!(" ({})", and_list(names)),
    };
    let _ = write!(
        h,
        "<p>An FMI {} model{kinds} of a bipennate actuator driven by ",
        fmi.number(),
        kinds = escape(&kinds)
    );
    h.push_str(concat!(
        "Joule-heated NiTi shape-memory-alloy wires: the voltage heats the wire, ",
        "the martensite turns to austenite, the wire contracts against a bias ",
        "spring and the arm delivers a muscle force and a stroke. Heat balance, ",
        "phase kinetics with stress-dependent transformation temperatures, ",
        "constitutive law and bipennate kinematics are integrated by an implicit ",
        "Radau IIA solver that lands exactly on every communication point.</p>\n",
    ));
    if !interfaces.is_empty() {
        let _ = writeln!(
            h,
            "<p>FMI interfaces: {}, served by the one binary of each platform.</p>",
            escape(&and_list(interfaces))
        );
    }
    let _ = writeln!(
        h,
        "<p>Model identifier <code>{MODEL_IDENTIFIER}</code>, {} <code>{}</code>.</p>",
        token_name(fmi),
        escape(token)
    );
    platforms_table(&mut h, platforms, fmi);
    variables_table(&mut h, variables);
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

/// The binaries in this archive and what each needs: only the folders
/// packaged (named as the version names them), so a build without the
/// cross toolchains names linux64 (x86_64-linux) alone.
fn platforms_table(h: &mut String, platforms: &[Packaged], fmi: Fmi) {
    h.push_str("<h2>Platforms</h2>\n");
    if platforms.is_empty() {
        h.push_str("<p>This archive holds no binary.</p>\n");
    } else {
        let checker = match fmi {
            Fmi::V2 => "sma-actuator check-binary",
            Fmi::V3 => "sma-actuator check-binary --fmi-version 3",
        };
        h.push_str("<p>The binaries in this archive; what each needs was read from ");
        h.push_str("the binary when it was packaged, after it passed the checks of ");
        let _ = write!(h, "<code>{checker}</code>.</p>\n<table>\n");
        h.push_str("<tr><th>folder</th><th>binary</th><th>runs on</th></tr>\n");
    }
    for p in platforms {
        let _ = writeln!(
            h,
            "<tr><td><code>binaries/{}</code></td><td><code>{MODEL_IDENTIFIER}.{}</code></td><td>{}</td></tr>",
            p.platform.folder_for(fmi),
            p.platform.ext,
            escape(&runs_on(p))
        );
    }
    if !platforms.is_empty() {
        h.push_str("</table>\n");
    }
    h.push_str("<p>The licenses of the project and of what the binaries link ");
    h.push_str("statically are in <code>documentation/licenses/</code>.</p>\n");
}

/// The "runs on" cell: the system and architecture of the platform and
/// the versions read from its binary (no version typed here, so the page
/// cannot promise a glibc or macOS the build did not target).
fn runs_on(p: &Packaged) -> String {
    let arch = binary_check::arch_label(&p.platform);
    match &p.needs {
        Needs::Glibc(Some(v)) => format!("Linux {arch} with glibc {v} or newer"),
        Needs::Glibc(None) => {
            format!("Linux {arch}, any glibc (the binary requires no GLIBC symbol version)")
        }
        Needs::MacOs(slices) => {
            let each: Vec<String> = slices
                .iter()
                .map(|(a, min)| match min {
                    Some(v) => format!("macOS {} or newer on {a}", macos_version(v)),
                    None => format!("{a}: no minimum macOS declared"),
                })
                .collect();
            format!(
                "{} (one universal binary; built and checked, not run on a Mac)",
                each.join(", ")
            )
        }
        Needs::Windows => p.platform.min_os.to_string(),
    }
}

/// A macOS version as Apple writes it: the load commands hold three
/// numbers (`10.13.0`), the release is named by two (`10.13`, `11.0`).
fn macos_version(v: &Version) -> String {
    let mut text = v.to_string();
    while text.matches('.').count() > 1 && text.ends_with(".0") {
        text.truncate(text.len() - 2);
    }
    text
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

/// The variables grouped by causality (start values in SI units); one of
/// a causality no group names goes last, under "Other variables", so that
/// no variable of the description is left off the page.
fn variables_table(h: &mut String, vars: &[Variable]) {
    h.push_str("<h2>Variables</h2>\n<p>Start values are in the SI unit of the variable.</p>\n");
    for (causality, title) in GROUPS {
        let in_group: Vec<&Variable> = vars.iter().filter(|v| v.causality == causality).collect();
        write_group(h, title, &in_group);
    }
    let others: Vec<&Variable> = vars
        .iter()
        .filter(|v| GROUPS.iter().all(|(c, _)| v.causality != *c))
        .collect();
    write_group(h, "Other variables", &others);
}

fn write_group(h: &mut String, title: &str, vars: &[&Variable]) {
    if vars.is_empty() {
        return;
    }
    let _ = writeln!(h, "<h3>{title}</h3>");
    h.push_str("<table>\n<tr><th>name</th><th>type</th><th>variability</th>");
    h.push_str("<th>unit</th><th>display unit</th><th>start</th><th>description</th></tr>\n");
    for v in vars {
        let cells = [
            v.name.as_str(),
            &v.type_name,
            &v.variability,
            v.unit.as_deref().unwrap_or(""),
            v.display_unit.as_deref().unwrap_or(""),
            v.start.as_deref().unwrap_or("—"),
            &v.description,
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
            fmi: Fmi::V2,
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

    /// The same parts in a 3.0 archive: the binaries under the platform
    /// tuples, nothing else moved.
    #[test]
    fn a_three_zero_archive_names_the_folders_by_tuple() {
        let c = Contents {
            fmi: Fmi::V3,
            ..contents()
        };
        let bytes = fmu_bytes(&c).unwrap();
        let mut zip = ZipArchive::new(Cursor::new(&bytes)).unwrap();
        let names: Vec<String> = (0..zip.len())
            .map(|i| zip.by_index(i).unwrap().name().unwrap().to_string())
            .collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/x86_64-linux/SmaBipennateActuator.so",
                "binaries/x86_64-windows/SmaBipennateActuator.dll",
                "documentation/index.html",
                "documentation/licenses/MIT.txt",
            ]
        );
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

    /// The platforms of a full build as the page generator gets them, with
    /// versions a test chooses (none of them the platforms' own).
    fn synthetic(folders: &[&str]) -> Vec<Packaged> {
        let v = |s: &str| Some(s.parse::<Version>().unwrap());
        folders
            .iter()
            .map(|f| {
                let platform = crate::binary_check::platform(f).unwrap();
                let needs = match platform.format {
                    BinaryFormat::Elf => Needs::Glibc(v("2.17")),
                    BinaryFormat::MachO => {
                        Needs::MacOs(vec![("x86_64", v("10.13")), ("arm64", v("11.1"))])
                    }
                    _ => Needs::Windows,
                };
                Packaged { platform, needs }
            })
            .collect()
    }

    /// The page's Platforms section, up to the variables.
    fn platforms_section(html: &str) -> &str {
        let start = html.find("<h2>Platforms</h2>").unwrap();
        let end = html.find("<h2>Variables</h2>").unwrap();
        &html[start..end]
    }

    /// The `binaries/<folder>` the page names, in order.
    fn named_folders(html: &str) -> Vec<&str> {
        html.split("<code>binaries/")
            .skip(1)
            .filter_map(|rest| rest.split('<').next())
            .collect()
    }

    /// The 2.0 table as the page lists it.
    fn fmi2_variables() -> Vec<Variable> {
        let vars = sma_actuator::fmi2::variables::VARIABLES;
        vars.iter().map(Variable::from).collect()
    }

    /// A 2.0 page of `platforms` with the interfaces and notes given.
    fn page_html(interfaces: &[&str], platforms: &[Packaged], modelling: Option<&str>) -> String {
        documentation_html(&Page {
            fmi: Fmi::V2,
            variables: &fmi2_variables(),
            token: "{g}",
            interfaces,
            platforms,
            modelling,
        })
    }

    #[test]
    fn documentation_lists_variables_and_escapes() {
        let vars = sma_actuator::fmi2::variables::VARIABLES;
        let all: Vec<&str> = PLATFORMS.iter().map(|p| p.folder).collect();
        let html = page_html(
            &["Co-Simulation"],
            &synthetic(&all),
            Some("<p>notes & more</p>"),
        );
        for v in vars {
            assert!(
                html.contains(&format!("<code>{}</code>", escape(v.name))),
                "{}",
                v.name
            );
        }
        assert!(html.contains("<p>notes & more</p>"));
        assert!(html.contains("bipennate muscle"));
        assert!(html.contains("GUID <code>{g}</code>"));
        assert_eq!(named_folders(&html), all);
        assert!(!html.contains("Other variables"));
        let placeholder = page_html(&[], &synthetic(&all[..1]), None);
        assert!(placeholder.contains(MODELLING_PLACEHOLDER));
        assert!(placeholder.contains("<p>An FMI 2.0 model of a bipennate"));
        assert_eq!(escape("a<b&\"c\""), "a&lt;b&amp;&quot;c&quot;");
    }

    /// The 3.0 page: FMI 3.0, the instantiationToken where 2.0 has the
    /// GUID, the platform tuples, and every variable of the 3.0 description
    /// with its 3.0 type (the event indicators of their own among them).
    #[test]
    fn the_three_zero_page_says_so_and_lists_its_description() {
        let xml = sma_actuator_fmi3::MODEL_DESCRIPTION_XML;
        let vars = fmi3_variables(xml).unwrap();
        assert_eq!(
            vars.len(),
            xml.matches("<Float64 ").count() + xml.matches("<Int32 ").count()
        );
        assert!(vars.len() > sma_actuator::fmi2::variables::VARIABLES.len());
        let all: Vec<&str> = PLATFORMS.iter().map(|p| p.folder).collect();
        let token = sma_actuator_fmi3::INSTANTIATION_TOKEN;
        let html = documentation_html(&Page {
            fmi: Fmi::V3,
            variables: &vars,
            token,
            interfaces: &interfaces(xml),
            platforms: &synthetic(&all),
            modelling: None,
        });
        assert!(html.contains("<p>An FMI 3.0 model (Co-Simulation and Model Exchange)"));
        assert!(html.contains(&format!("instantiationToken <code>{token}</code>")));
        assert!(
            !html.contains("GUID") && !html.contains("FMI 2.0"),
            "{html}"
        );
        assert!(html.contains("check-binary --fmi-version 3"));
        let tuples = [
            "x86_64-linux",
            "aarch64-linux",
            "x86_64-windows",
            "x86_64-darwin",
            "aarch64-darwin",
        ];
        assert_eq!(named_folders(&html), tuples);
        for v in &vars {
            let row = format!(
                "<tr><td><code>{}</code></td><td>{}</td>",
                escape(&v.name),
                v.type_name
            );
            assert!(html.contains(&row), "{row}");
        }
        let ambient = vars
            .iter()
            .find(|v| v.name == "ambient_temperature")
            .unwrap();
        assert_eq!(ambient.type_name, "Float64");
        assert_eq!(ambient.display_unit.as_deref(), Some("degC"));
        assert!(
            ambient.description.contains("A_f'"),
            "{}",
            ambient.description
        );
        assert!(vars.iter().any(|v| v.type_name == "Int32"));
    }

    #[test]
    fn a_three_zero_description_is_read_as_written() {
        let xml = concat!(
            "<fmiModelDescription><ModelVariables>",
            "<Float64 name=\"x\" causality=\"output\" unit=\"m\" description=\"a &lt; b\"/>",
            "<Int32 name=\"n\" causality=\"parameter\" variability=\"fixed\" start=\"2\">",
            "<Dimension start=\"1\"/></Int32>",
            "</ModelVariables><ModelStructure><Output valueReference=\"1\"/></ModelStructure>",
            "</fmiModelDescription>"
        );
        let vars = fmi3_variables(xml).unwrap();
        let names: Vec<(&str, &str)> = vars
            .iter()
            .map(|v| (v.name.as_str(), v.type_name.as_str()))
            .collect();
        assert_eq!(names, [("x", "Float64"), ("n", "Int32")]);
        assert_eq!(vars[0].description, "a < b");
        assert_eq!(vars[1].start.as_deref(), Some("2"));
        assert_eq!(
            vars[0].variability, "continuous",
            "3.0's default for a Float64"
        );
        assert_eq!(vars[1].variability, "fixed");
        let nameless = "<a><ModelVariables><Float64 causality=\"local\"/></ModelVariables></a>";
        assert!(fmi3_variables(nameless)
            .unwrap_err()
            .contains("without a name"));
        assert!(fmi3_variables("<a><ModelVariables><b></c></a>").is_err());
    }

    /// linux64 needing 2.17, win64 and darwin64: each named with what it
    /// needs, no other platform, no other glibc, both interfaces.
    #[test]
    fn page_names_the_packaged_platforms_and_nothing_else() {
        let packaged = synthetic(&["linux64", "win64", "darwin64"]);
        let both = ["Co-Simulation", "Model Exchange"];
        let html = page_html(&both, &packaged, None);
        assert_eq!(named_folders(&html), ["linux64", "win64", "darwin64"]);
        let section = platforms_section(&html);
        for absent in ["aarch64-linux", "aarch64-darwin", "aarch64"] {
            assert!(!section.contains(absent), "{absent} in {section}");
        }
        let linux = "Linux x86_64 with glibc 2.17 or newer";
        assert!(section.contains(linux), "{section}");
        assert_eq!(html.matches("glibc").count(), 1, "{html}");
        assert!(section.contains(&escape(PLATFORMS[2].min_os)), "{section}");
        let mac = "macOS 10.13 or newer on x86_64, macOS 11.1 or newer on arm64";
        assert!(section.contains(mac), "{section}");
        assert!(!section.contains("10.12") && !section.contains("11.0"));
        assert!(
            html.contains("FMI 2.0 model (Co-Simulation and Model Exchange)"),
            "{html}"
        );
        assert!(html.contains("FMI interfaces: Co-Simulation and Model Exchange"));
        let none = [Packaged {
            platform: PLATFORMS[0],
            needs: Needs::Glibc(None),
        }];
        let html = page_html(&both, &none, None);
        assert!(html.contains("any glibc"), "{html}");
    }

    #[test]
    fn interfaces_of_the_model_description() {
        let xml = sma_actuator::fmi2::MODEL_DESCRIPTION_XML;
        assert_eq!(interfaces(xml), ["Co-Simulation", "Model Exchange"]);
        assert_eq!(
            interfaces("<fmiModelDescription><ModelExchange/></fmiModelDescription>"),
            ["Model Exchange"]
        );
        assert_eq!(and_list(&["a", "b", "c"]), "a, b and c");
    }

    /// A thin 64-bit Mach-O dylib of `cputype` holding one load command,
    /// `LC_BUILD_VERSION` for macOS `minos` (0xXXXXYYZZ).
    fn macho_slice(cputype: u32, minos: u32) -> Vec<u8> {
        let words = [
            0xfeed_facf, // MH_MAGIC_64
            cputype,
            0,
            6,  // MH_DYLIB
            1,  // ncmds
            24, // sizeofcmds
            0,
            0,
            0x32, // LC_BUILD_VERSION
            24,
            1, // PLATFORM_MACOS
            minos,
            minos,
            0,
        ];
        words.iter().flat_map(|w: &u32| w.to_le_bytes()).collect()
    }

    /// The two slices in a universal file (32-bit fat header, big-endian).
    fn universal(slices: &[(u32, Vec<u8>)]) -> Vec<u8> {
        let mut fat: Vec<u8> = [0xcafe_babe_u32, slices.len() as u32]
            .iter()
            .flat_map(|w| w.to_be_bytes())
            .collect();
        let mut offset = 4096;
        for (cputype, data) in slices {
            for w in [*cputype, 0, offset, data.len() as u32, 12] {
                fat.extend(w.to_be_bytes());
            }
            offset += 4096;
        }
        for (_, data) in slices {
            fat.resize(fat.len().next_multiple_of(4096), 0);
            fat.extend(data);
        }
        fat
    }

    #[test]
    fn packaged_reads_the_minimum_macos_of_each_slice() {
        const X86_64: u32 = 0x0100_0007;
        const ARM64: u32 = 0x0100_000c;
        let dylib = universal(&[
            (X86_64, macho_slice(X86_64, 0x000a_0d00)),
            (ARM64, macho_slice(ARM64, 0x000b_0100)),
        ]);
        let darwin = crate::binary_check::platform("darwin64").unwrap();
        let got = packaged(&[(darwin, &dylib)]).unwrap();
        let v = |s: &str| Some(s.parse::<Version>().unwrap());
        let want = Needs::MacOs(vec![("x86_64", v("10.13")), ("arm64", v("11.1"))]);
        assert_eq!(got[0].needs, want);
        let text = runs_on(&got[0]);
        assert!(
            text.starts_with("macOS 10.13 or newer on x86_64, macOS 11.1 or newer on arm64"),
            "{text}"
        );
        assert_eq!(macos_version(&"11.0.0".parse().unwrap()), "11.0");
        assert_eq!(macos_version(&"10.12.1".parse().unwrap()), "10.12.1");
    }

    #[test]
    fn packaged_reads_what_each_binary_needs() {
        let windows = packaged(&[(PLATFORMS[2], b"MZ fake")]).unwrap();
        assert_eq!(windows[0].needs, Needs::Windows);
        assert!(packaged(&[(PLATFORMS[0], b"\x7fELF fake")]).is_err());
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
