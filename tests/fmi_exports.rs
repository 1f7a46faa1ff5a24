//! The portable-binary check (scripts/check-binary.sh) on the cdylib that
//! `cargo test` built: exactly the 44 fmi2* functions exported (CS and ME), no glibc
//! symbol newer than this machine's, NEEDED only libc/libm/libgcc_s/ld-linux.
//!
//! The script needs binutils (nm, objdump, readelf); without them the tests
//! print why and pass without checking, except where the environment
//! variable `CI` is set (to anything but empty or `false`): there a missing
//! tool fails the test, so that CI never passes a check it did not run.
//! Linux only: the checks are of an ELF binary.
#![cfg(target_os = "linux")]

mod fmi_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/check-binary.sh")
}

/// Why the script cannot run here, if it cannot.
fn missing_tool() -> Option<String> {
    for tool in ["bash", "nm", "objdump", "readelf"] {
        let found = Command::new(tool)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
        if !found {
            return Some(format!(
                "`{tool}` is not available (binutils: apt-get install binutils)"
            ));
        }
    }
    None
}

/// Whether the test cannot run here: `Some` reason prints and skips, but
/// fails under CI (`CI` set), where every check must run.
fn cannot_run(why: Option<String>) -> bool {
    let Some(why) = why else {
        return false;
    };
    let ci = std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "false");
    assert!(!ci, "CI is set, so this check must run, but {why}");
    println!("skipped: {why}");
    true
}

fn check(args: &[&Path]) -> Output {
    Command::new("bash")
        .arg(script())
        .args(args)
        .output()
        .expect("run bash")
}

fn text(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr)
}

#[test]
fn the_fmu_binary_is_portable_and_exports_only_the_fmi_api() {
    if cannot_run(missing_tool()) {
        return;
    }
    let so = fmi_support::library_path();
    let out = check(&[&so]);
    let report = text(&out);
    println!("{report}");
    assert!(out.status.success(), "{report}");
    for part in [
        "ok:   exports all 44 fmi2* functions",
        "ok:   exports nothing else: 44 global symbols",
        "ok:   no Rust-mangled",
        "not newer than this machine's glibc",
        "ok:   NEEDED only among",
        "check-binary: 7 checks passed",
    ] {
        assert!(report.contains(part), "`{part}` missing from:\n{report}");
    }
}

#[test]
fn the_check_rejects_a_library_that_is_not_this_fmu() {
    if cannot_run(missing_tool()) {
        return;
    }
    // libgcc_s, which the FMU needs: found where the loader finds it.
    let so = fmi_support::library_path();
    let ldd = Command::new("ldd").arg(&so).output();
    let Some(libgcc) = ldd.ok().and_then(|o| {
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        text.lines()
            .filter(|l| l.contains("libgcc_s"))
            .find_map(|l| l.split_whitespace().nth(2).map(PathBuf::from))
    }) else {
        cannot_run(Some("ldd does not show where libgcc_s is".into()));
        return;
    };
    let out = check(&[&libgcc]);
    let report = text(&out);
    assert_eq!(out.status.code(), Some(1), "{report}");
    assert!(
        report.contains("FAIL: fmi2* functions not exported"),
        "{report}"
    );
    assert!(
        report.contains("FAIL: other global symbols are exported"),
        "{report}"
    );
    assert!(report.contains("_Unwind_Resume"), "{report}");
    assert!(report.contains("checks failed"), "{report}");
}

#[test]
fn the_check_needs_one_existing_file() {
    if cannot_run(missing_tool()) {
        return;
    }
    assert_eq!(check(&[]).status.code(), Some(2));
    let out = check(&[Path::new("/nonexistent/lib.so")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out).contains("no such file"));
}
