//! `sma-actuator package --fmi-version 3`: the FMI 3.0 archive, read as a
//! reviewer would check it against FMI 3.0. Its entries are those of the
//! 2.0 archive but for the folders of the binaries (the platform tuples:
//! x86_64-linux, not linux64), its description is the 3.0 package's, its
//! page says FMI 3.0 and the instantiationToken, and it takes only FMI 3.0
//! binaries (a 2.0 one is refused, naming the option and what it is, as a
//! 3.0 binary is by the 2.0 archive).

use sma_actuator_tools::package;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

const BIN: &str = env!("CARGO_BIN_EXE_sma-actuator");

/// The 3.0 platform tuples, in the order of the archive.
const TUPLES: [&str; 5] = [
    "x86_64-linux",
    "aarch64-linux",
    "x86_64-windows",
    "x86_64-darwin",
    "aarch64-darwin",
];

/// `sma-actuator ARGS` in `dir`.
fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run sma-actuator")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("package-fmi3", name)
}

/// The entry names of an archive, in its order.
fn entries(fmu: &Path) -> Vec<String> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    (0..zip.len())
        .map(|i| zip.by_index(i).unwrap().name().unwrap().to_string())
        .collect()
}

fn entry(fmu: &Path, name: &str) -> Vec<u8> {
    package::read_entry(std::fs::File::open(fmu).unwrap(), name).unwrap()
}

/// `package --fmi-version 3` of the native 3.0 cdylib (this machine's
/// glibc as the ceiling) into `fmu`, with `extra` options.
fn package3(dir: &Path, fmu: &Path, extra: &[&str]) -> Output {
    let so = common::fmi3_cdylib();
    let glibc = common::host_glibc();
    let mut args = vec!["package", "--fmi-version", "3", "--so", s(&so)];
    args.extend(["--glibc-max", &glibc, "--out", s(fmu)]);
    args.extend(extra);
    run_in(dir, &args)
}

/// The archive: the 3.0 description, the binary under x86_64-linux (the
/// very bytes given), the page, the licenses, in that order and nothing
/// else; the page says FMI 3.0, names the instantiationToken (no GUID) and
/// the tuple folder, and lists every variable of the 3.0 description.
#[test]
fn the_fmi3_archive_has_the_three_zero_entries_and_folders() {
    let dir = scratch("entries");
    let fmu = dir.join("x.fmu");
    let o = package3(&dir, &fmu, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let token = sma_actuator_fmi3::INSTANTIATION_TOKEN;
    for part in [
        format!(
            "(FMI 3.0 Co-Simulation + Model Exchange; 80 variables, instantiationToken {token})"
        ),
        "binaries/x86_64-linux/SmaBipennateActuator.so from --so".to_string(),
        format!("not in it: {}", TUPLES[1..].join(", ")),
    ] {
        assert!(out.contains(&part), "`{part}` not in:\n{out}");
    }

    let mut want = vec![
        "modelDescription.xml".to_string(),
        "binaries/x86_64-linux/SmaBipennateActuator.so".into(),
        "documentation/index.html".into(),
    ];
    want.extend(package::LICENSES.map(|(n, _)| format!("documentation/licenses/{n}")));
    assert_eq!(entries(&fmu), want);

    let xml = String::from_utf8(entry(&fmu, "modelDescription.xml")).unwrap();
    assert_eq!(xml, sma_actuator_fmi3::MODEL_DESCRIPTION_XML);
    assert!(xml.contains("fmiVersion=\"3.0\""));
    assert!(xml.contains(&format!("instantiationToken=\"{token}\"")));
    let so = entry(&fmu, &want[1]);
    assert_eq!(so, std::fs::read(common::fmi3_cdylib()).unwrap());

    let html = String::from_utf8(entry(&fmu, "documentation/index.html")).unwrap();
    assert!(html.contains("<p>An FMI 3.0 model (Co-Simulation and Model Exchange)"));
    assert!(html.contains(&format!("instantiationToken <code>{token}</code>")));
    assert!(
        !html.contains("GUID") && !html.contains("FMI 2.0"),
        "{html}"
    );
    assert!(
        html.contains("<code>binaries/x86_64-linux</code>"),
        "{html}"
    );
    assert!(!html.contains("linux64"), "{html}");
    let variables = package::fmi3_variables(&xml).unwrap();
    assert_eq!(variables.len(), 80);
    for v in &variables {
        let cell = format!(
            "<td><code>{}</code></td><td>{}</td>",
            package::escape(&v.name),
            v.type_name
        );
        assert!(html.contains(&cell), "{cell}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Without `--out` the 3.0 archive is target/fmu/SmaBipennateActuator-fmi3.fmu
/// (beside the 2.0 archive's name, which it leaves alone).
#[test]
fn the_fmi3_archive_has_its_own_default_name() {
    let dir = scratch("default-out");
    let so = common::fmi3_cdylib();
    let glibc = common::host_glibc();
    let o = run_in(
        &dir,
        &[
            "package",
            "--fmi-version",
            "3",
            "--so",
            s(&so),
            "--glibc-max",
            &glibc,
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir
        .join("target/fmu/SmaBipennateActuator-fmi3.fmu")
        .is_file());
    assert!(!dir.join("target/fmu/SmaBipennateActuator.fmu").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--binaries` in the 3.0 layout (tuples) goes in; a folder in the 2.0
/// layout holds none of a 3.0 archive's, and the error says what it holds.
#[test]
fn a_binaries_folder_is_read_in_the_three_zero_layout() {
    let dir = scratch("binaries");
    let bin = dir.join("bin");
    let glibc = common::host_glibc();
    let fmu = dir.join("x.fmu");
    let args = [
        "package",
        "--fmi-version",
        "3",
        "--binaries",
        s(&bin),
        "--glibc-max",
        &glibc,
        "--out",
        s(&fmu),
    ];
    std::fs::create_dir_all(bin.join("linux64")).unwrap();
    let o = run_in(&dir, &args);
    let err = stderr(&o);
    assert!(!o.status.success());
    let want = format!(
        "--binaries {}: must hold <platform>/SmaBipennateActuator.<ext> for at least one of {}; \
         it holds none (it holds linux64: the folders of an FMI 2.0 archive, --fmi-version 2)",
        s(&bin),
        TUPLES.join(", ")
    );
    assert!(err.contains(&want), "{err}");

    let linux = bin.join("x86_64-linux");
    std::fs::create_dir_all(&linux).unwrap();
    std::fs::copy(common::fmi3_cdylib(), linux.join("SmaBipennateActuator.so")).unwrap();
    let o = run_in(&dir, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let names = entries(&fmu);
    assert!(names.contains(&"binaries/x86_64-linux/SmaBipennateActuator.so".to_string()));
    assert!(!names.iter().any(|n| n.contains("linux64")), "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A 2.0 binary given to the 3.0 archive, and a 3.0 one to the 2.0 archive
/// (the default): refused before any check, naming the option, the file,
/// what it is (by the fmiXGetVersion it exports) and what to give; no
/// archive is written.
#[test]
fn each_archive_refuses_the_other_versions_binary() {
    let dir = scratch("wrong-version");
    let fmu = dir.join("x.fmu");
    let glibc = common::host_glibc();
    let (two, three) = (common::cdylib(), common::fmi3_cdylib());
    let cases = [
        (
            vec!["--fmi-version", "3", "--so", s(&two)],
            format!(
                "--so {}: an FMI 2.0 binary (it exports fmi2GetVersion), but --fmi-version 3 \
                 packs FMI 3.0 binaries: give the sma-actuator-fmi3 library (`cargo build -p \
                 sma-actuator-fmi3 --release`: libsma_actuator_fmi3.so), or package this one \
                 with --fmi-version 2",
                s(&two)
            ),
        ),
        (
            vec!["--so", s(&three)],
            format!(
                "--so {}: an FMI 3.0 binary (it exports fmi3GetVersion), but --fmi-version 2 \
                 (the default) packs FMI 2.0 binaries: give the sma-actuator library (`cargo \
                 build --release`: libsma_actuator.so), or package this one with --fmi-version 3",
                s(&three)
            ),
        ),
    ];
    for (options, want) in cases {
        let mut args = vec!["package", "--glibc-max", &glibc, "--out", s(&fmu)];
        args.extend(options);
        let o = run_in(&dir, &args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(&want), "`{want}` not in: {err}");
        assert!(!fmu.exists());
    }
    // The same through --binaries: the 2.0 build in the 3.0 layout.
    let linux = dir.join("bin/x86_64-linux");
    std::fs::create_dir_all(&linux).unwrap();
    let so = linux.join("SmaBipennateActuator.so");
    std::fs::copy(&two, &so).unwrap();
    let bin = dir.join("bin");
    let args = ["package", "--fmi-version", "3", "--binaries", s(&bin)];
    let o = run_in(
        &dir,
        &[&args[..], &["--glibc-max", &glibc, "--out", s(&fmu)]].concat(),
    );
    let err = stderr(&o);
    assert!(
        err.contains(&format!("--binaries {}: an FMI 2.0 binary", s(&so))),
        "{err}"
    );
    assert!(!fmu.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--fmi-version` takes 2 or 3 (2.0, 3.0): anything else is a usage error
/// naming the option, the rule and the value, before any file is read.
#[test]
fn bad_fmi_versions_are_refused_by_name_rule_and_value() {
    let dir = scratch("bad-version");
    for bad in ["1", "4", "3.1", "fmi3"] {
        let o = run_in(
            &dir,
            &["package", "--fmi-version", bad, "--so", "nowhere.so"],
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{bad}: {err}");
        for part in [
            format!("invalid value '{bad}' for '--fmi-version <VERSION>'"),
            format!("must be 2 or 3 (FMI 2.0 or FMI 3.0); got `{bad}`"),
        ] {
            assert!(err.contains(&part), "`{part}` not in: {err}");
        }
        assert!(!err.contains("nowhere.so"), "{err}");
    }
    let o = run_in(&dir, &["package", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    let flat = help.split_whitespace().collect::<Vec<_>>().join(" ");
    for part in [
        "--fmi-version <VERSION>",
        "target/fmu/SmaBipennateActuator-fmi3.fmu",
        "libsma_actuator_fmi3.so",
        "x86_64-linux",
    ] {
        assert!(flat.contains(part), "`{part}` not in: {help}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The default `--so` of the 3.0 archive is libsma_actuator_fmi3.so beside
/// the executable: packed when a build put it there, else named in the
/// error with how to build it.
#[test]
fn the_default_fmi3_binary_is_the_fmi3_cdylib_beside_the_executable() {
    let dir = scratch("default-so");
    let beside = Path::new(BIN).with_file_name("libsma_actuator_fmi3.so");
    let glibc = common::host_glibc();
    let fmu = dir.join("x.fmu");
    let o = run_in(
        &dir,
        &[
            "package",
            "--fmi-version",
            "3",
            "--glibc-max",
            &glibc,
            "--out",
            s(&fmu),
        ],
    );
    let err = stderr(&o);
    if beside.exists() {
        assert!(o.status.success(), "{err}");
        assert_eq!(
            entry(&fmu, "binaries/x86_64-linux/SmaBipennateActuator.so"),
            std::fs::read(&beside).unwrap()
        );
    } else {
        let want = format!("--so {}: cannot read it", beside.display());
        assert!(err.contains(&want), "`{want}` not in: {err}");
        assert!(
            err.contains("(run `cargo build -p sma-actuator-fmi3 --release` first)"),
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
