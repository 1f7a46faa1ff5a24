//! `documentation/index.html` of a `.fmu` packaged from the native cdylib
//! alone: it names linux64 only and the glibc that very `.so` needs, as the
//! binary check reads it, not the portable build's baseline.

use sma_actuator_tools::binary_check::{self, PLATFORMS};
use sma_actuator_tools::package;
use std::path::PathBuf;
use std::process::Command;

mod common;

const BIN: &str = env!("CARGO_BIN_EXE_sma-actuator");

use common::{cdylib, host_glibc};

/// Every version the text names right after `glibc ` (`glibc 2.34 or
/// newer` gives `2.34`).
fn glibc_versions(text: &str) -> Vec<&str> {
    text.split("glibc ")
        .skip(1)
        .map(|rest| {
            let end = rest
                .find(|c: char| !(c.is_ascii_digit() || c == '.'))
                .unwrap_or(rest.len());
            rest[..end].trim_end_matches('.')
        })
        .filter(|v| !v.is_empty())
        .collect()
}

/// A fresh folder `name-<pid>` holding a `.fmu` packaged from the native
/// cdylib alone: (folder, .fmu, the .so packed).
fn packaged(name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let fmu = dir.join("SmaBipennateActuator.fmu");
    let so = cdylib();
    let o = Command::new(BIN)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args(["package", "--so", so.to_str().unwrap()])
        .args(["--glibc-max", &host_glibc(), "--out", fmu.to_str().unwrap()])
        .output()
        .expect("the binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (dir, fmu, so)
}

#[test]
fn linux64_only_page_states_the_glibc_the_so_needs() {
    let (dir, fmu, so) = packaged("sma-index");

    let bytes = std::fs::read(&fmu).unwrap();
    let entry = |name: &str| package::read_entry(std::io::Cursor::new(&bytes), name).unwrap();
    let html = String::from_utf8(entry("documentation/index.html")).unwrap();
    let packed = entry(&package::binary_entry());
    assert_eq!(packed, std::fs::read(&so).unwrap());
    let needed = binary_check::glibc_needed(&packed)
        .unwrap()
        .expect("the native .so requires some GLIBC_ version");

    let platforms = html
        .split("<h2>Platforms</h2>")
        .nth(1)
        .and_then(|rest| rest.split("<h2>").next())
        .expect("a Platforms section");
    assert!(
        platforms.contains("<code>binaries/linux64</code>"),
        "{platforms}"
    );
    for p in &PLATFORMS[1..] {
        assert!(
            !html.contains(&format!("binaries/{}", p.folder)),
            "{} named: {platforms}",
            p.folder
        );
    }
    let stated = format!("with glibc {needed} or newer");
    assert!(platforms.contains(&stated), "{stated} not in {platforms}");
    let needed = needed.to_string();
    assert_eq!(glibc_versions(&html), [needed.as_str()], "{html}");
    assert!(
        html.contains("Co-Simulation and Model Exchange"),
        "both interfaces named"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn package_help_names_both_interfaces() {
    let o = Command::new(BIN)
        .args(["package", "--help"])
        .output()
        .expect("the binary runs");
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success());
    let flat = help.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(flat.contains("Co-Simulation and Model Exchange"), "{help}");
    assert!(!flat.contains("Co-Simulation archive"), "{help}");
}

/// `simulate --fmu` sets every parameter of the run on the FMU, the
/// Integer ones too (a pack, two levels, cross-flow convection): its time
/// series is the native run's, bit for bit.
#[test]
fn simulate_through_the_fmu_sets_every_integer_parameter() {
    let (dir, fmu, _) = packaged("sma-fmu-params");
    let pack = [
        "--param",
        "modules=4",
        "--param",
        "modules_in_series=2",
        "--param",
        "hierarchy_levels=2",
        "--param",
        "convection_model=2",
    ];
    let run = |name: &str, extra: &[&str]| {
        let csv = dir.join(format!("{name}.csv"));
        let o = Command::new(BIN)
            .args(["simulate", "--stop-time", "12", "--output-step", "0.1"])
            .args(["--voltage", "14"])
            .args(["--csv", csv.to_str().unwrap()])
            .args(["--plot", dir.join(format!("{name}.png")).to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(csv).unwrap()
    };
    let native = run("native", &pack);
    let fmu_args = [&pack[..], &["--fmu", fmu.to_str().unwrap()]].concat();
    assert_eq!(native, run("fmu", &fmu_args));
    // And the parameters changed the run: the same voltage without them
    // (one module, one level, the paper's h_T) is another series.
    assert_ne!(run("plain", &[]), native);
    std::fs::remove_dir_all(&dir).unwrap();
}
