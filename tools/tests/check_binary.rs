//! The FMU binary check (`binary_check`, `sma-actuator check-binary`) on the
//! cdylibs of this workspace (the FMI 2.0 one, and the FMI 3.0 one: each
//! passes as its version and fails as the other's, by the two export checks
//! alone), and on binaries it must refuse: a text file,
//! a truncated copy, an ELF of another machine, a relocatable object, and
//! small shared libraries built here with `cc -shared` (all fmi2 functions;
//! one missing; extra exports, one Rust-mangled; no `-z nodelete`; a
//! non-system NEEDED; a symbol of glibc 2.25) and, with MinGW-w64's gcc,
//! DLLs. With `SMA_ACTUATOR_BINARIES` naming the folder of the cross builds
//! (scripts/cross/build-fmu-binaries.sh: target/fmu-binaries/binaries),
//! those five binaries too, and a thin slice of the universal dylib; the
//! FMI 3.0 ones of binaries-fmi3/ beside that folder, as FMI 3.0.
//!
//! Without a C compiler the tests built on one print why and pass, except
//! where `CI` is set (to anything but empty or `false`): there they fail,
//! so that CI never passes a check it did not run.
#![cfg(all(target_os = "linux", target_env = "gnu"))]

use sma_actuator_tools::binary_check::{
    self, check_binary, fmi_of, infer_platforms, platform, Fmi, Options, Report, Version,
};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

const BIN: &str = env!("CARGO_BIN_EXE_sma-actuator");

fn cdylib() -> PathBuf {
    common::cdylib()
}

/// The glibc of this machine: the ceiling of the native build.
fn host_glibc() -> Version {
    common::host_glibc().parse().unwrap()
}

fn native() -> Options {
    Options {
        glibc_max: Some(host_glibc()),
        ..Options::default()
    }
}

/// [`native`], checking as the binary of `fmi`.
fn native_as(fmi: Fmi) -> Options {
    Options { fmi, ..native() }
}

/// The platform's checks only, as the binary of `fmi`.
fn as_version(fmi: Fmi) -> Options {
    Options {
        fmi,
        ..Options::default()
    }
}

fn linux64() -> binary_check::Platform {
    platform("linux64").unwrap()
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("check-binary", name)
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("run sma-actuator")
}

fn text(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The names of the failed checks.
fn failed(r: &Report) -> Vec<&str> {
    r.failures().map(|c| c.name.as_str()).collect()
}

/// Whether a test needing `tool` cannot run: prints why and skips, but
/// fails under CI (`CI` set), where every check must run.
fn missing(tool: &str) -> bool {
    let found = Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if found {
        return false;
    }
    let ci = std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "false");
    assert!(
        !ci,
        "CI is set, so this check must run, but `{tool}` is missing"
    );
    println!("skipped: `{tool}` is not available");
    true
}

#[test]
fn the_fmu_binary_passes_every_check() {
    let so = cdylib();
    let bytes = std::fs::read(&so).unwrap();
    assert_eq!(infer_platforms(&bytes).unwrap(), [linux64()]);
    let r = check_binary(&linux64(), &bytes, &native()).unwrap();
    assert!(r.passed(), "{}: {}", so.display(), r.failure_summary());
    let names: Vec<&str> = r.checks.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "format",
            "shared-library",
            "fmi2-exports",
            "only-fmi2-exports",
            "no-rust-symbols",
            "glibc",
            "needed",
            "nodelete",
            "stack"
        ]
    );
    assert!(r
        .get("only-fmi2-exports")
        .unwrap()
        .detail
        .contains("44 symbols, all fmi2*"));

    let glibc = host_glibc().to_string();
    let o = run(&["check-binary", s(&so), "--glibc-max", &glibc]);
    let out = text(&o);
    println!("{out}");
    assert_eq!(o.status.code(), Some(0), "{out}");
    for part in [
        "as linux64",
        "ok:   fmi2-exports: .dynsym: all 44 fmi2* functions",
        "ok:   nodelete: FLAGS_1",
        "check-binary: 9 checks passed",
    ] {
        assert!(out.contains(part), "`{part}` missing from:\n{out}");
    }
    assert!(!out.contains("FAIL"), "{out}");
}

/// The FMI 3.0 cdylib passes every check as FMI 3.0, the same nine checks
/// but the two export checks named for 3.0; `check-binary` infers 3.0 from
/// its exports (fmi3GetVersion) and spells the platform as 3.0 does.
#[test]
fn the_fmi3_binary_passes_as_fmi3() {
    let so = common::fmi3_cdylib();
    let bytes = std::fs::read(&so).unwrap();
    assert_eq!(fmi_of(&bytes).unwrap(), Some(Fmi::V3));
    let r = check_binary(&linux64(), &bytes, &native_as(Fmi::V3)).unwrap();
    assert!(r.passed(), "{}: {}", so.display(), r.failure_summary());
    let names: Vec<&str> = r.checks.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "format",
            "shared-library",
            "fmi3-exports",
            "only-fmi3-exports",
            "no-rust-symbols",
            "glibc",
            "needed",
            "nodelete",
            "stack"
        ]
    );
    let detail = &r.get("only-fmi3-exports").unwrap().detail;
    assert_eq!(detail, ".dynsym: 75 symbols, all fmi3*");

    let glibc = host_glibc().to_string();
    for extra in [&[][..], &["--fmi-version", "3"], &["--platform", "linux64"]] {
        let mut args = vec!["check-binary", s(&so), "--glibc-max", &glibc];
        args.extend(extra);
        let o = run(&args);
        let out = text(&o);
        assert_eq!(o.status.code(), Some(0), "{extra:?}: {out}");
        for part in [
            "as x86_64-linux (an ELF x86_64 shared library",
            "ok:   fmi3-exports: .dynsym: all 75 fmi3* functions of the FMU's table",
            "check-binary: 9 checks passed",
        ] {
            assert!(out.contains(part), "`{part}` missing from:\n{out}");
        }
        let why = if extra.is_empty() || extra[0] == "--platform" {
            "FMI 3.0 (it exports fmi3GetVersion)"
        } else {
            "FMI 3.0 (--fmi-version 3)"
        };
        assert!(out.contains(why), "`{why}` missing from:\n{out}");
    }
}

/// Each version's binary fails as the other's: the two export checks
/// only, the first saying what the binary is; `check-binary` says which
/// option checks it as what it is.
#[test]
fn each_binary_fails_as_the_other_version_by_its_exports() {
    let cases = [
        (
            common::fmi3_cdylib(),
            Fmi::V2,
            "fmi2",
            "fmi3GetVersion: an FMI 3.0 binary, not FMI 2.0",
        ),
        (
            cdylib(),
            Fmi::V3,
            "fmi3",
            "fmi2GetVersion: an FMI 2.0 binary, not FMI 3.0",
        ),
    ];
    let glibc = host_glibc().to_string();
    for (so, fmi, prefix, what) in cases {
        let bytes = std::fs::read(&so).unwrap();
        let r = check_binary(&linux64(), &bytes, &native_as(fmi)).unwrap();
        let exports = format!("{prefix}-exports");
        let only = format!("only-{prefix}-exports");
        assert_eq!(
            failed(&r),
            [exports.as_str(), only.as_str()],
            "{}",
            so.display()
        );
        let detail = &r.get(&exports).unwrap().detail;
        let n = fmi.exports().len();
        assert!(
            detail.contains(&format!("{n} of the {n} {prefix}* functions not exported")),
            "{detail}"
        );
        assert!(
            detail.ends_with(&format!("(it exports {what})")),
            "{detail}"
        );

        let o = run(&[
            "check-binary",
            s(&so),
            "--glibc-max",
            &glibc,
            "--fmi-version",
            fmi.option_value(),
        ]);
        let out = text(&o);
        assert_eq!(o.status.code(), Some(1), "{out}");
        let other = fmi.other().option_value();
        for part in [
            format!("FAIL: {exports}: .dynsym: {n} of the {n}"),
            format!("FAIL: {only}: .dynsym: "),
            format!(
                "check-binary: 2 of 9 checks failed: {} ({exports}, {only})",
                s(&so)
            ),
            format!("note: it exports {}", fmi.other().version_function()),
            format!("--fmi-version {other} checks it as one"),
        ] {
            assert!(out.contains(&part), "`{part}` missing from:\n{out}");
        }
    }
}

/// `--fmi-version` takes 2 or 3 (2.0, 3.0): anything else is a usage error
/// (exit 2) naming the option, the rule and the value; `--platform` takes
/// both spellings of a folder and nothing else.
#[test]
fn fmi_version_and_platform_values() {
    let so = cdylib();
    for bad in ["4", "3.1", "three", ""] {
        let o = run(&["check-binary", s(&so), "--fmi-version", bad]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{bad}: {err}");
        let named = format!("invalid value '{bad}' for '--fmi-version <VERSION>'");
        assert!(err.contains(&named), "{err}");
        assert!(
            err.contains(&format!("must be 2 or 3 (FMI 2.0 or FMI 3.0); got `{bad}`")),
            "{err}"
        );
    }
    let glibc = host_glibc().to_string();
    for good in ["2", "2.0"] {
        let o = run(&[
            "check-binary",
            s(&so),
            "--glibc-max",
            &glibc,
            "--fmi-version",
            good,
        ]);
        assert_eq!(o.status.code(), Some(0), "{good}: {}", text(&o));
    }
    let o = run(&[
        "check-binary",
        s(&so),
        "--glibc-max",
        &glibc,
        "--platform",
        "x86_64-linux",
    ]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(
        out.contains("as linux64 (an ELF"),
        "2.0 checked, 2.0 spelled: {out}"
    );
    assert!(out.contains("FMI 2.0 (it exports fmi2GetVersion)"), "{out}");
    // The 3.0 spelling of another platform: its checks, its name.
    let o = run(&[
        "check-binary",
        s(&so),
        "--platform",
        "x86_64-windows",
        "--fmi-version",
        "3",
    ]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("FAIL: format: an ELF x86_64 shared library, not a PE x86_64 shared library (x86_64-windows)"), "{out}");
    let o = run(&["check-binary", s(&so), "--platform", "x86_64-win"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("x86_64-windows"),
        "the valid names listed: {}",
        text(&o)
    );
}

#[test]
fn unreadable_input_exits_2() {
    let dir = scratch("unreadable");
    let o = run(&["check-binary", s(&dir.join("nonexistent.so"))]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("nonexistent.so: cannot read it"),
        "{}",
        text(&o)
    );

    // A text file: no object file at all.
    let readme = dir.join("README.md");
    std::fs::write(&readme, "# not a library\n").unwrap();
    let o = run(&["check-binary", s(&readme), "--platform", "linux64"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("README.md: not an ELF, PE or Mach-O file"),
        "{}",
        text(&o)
    );
    assert!(binary_check::check(&linux64(), b"# not a library\n").is_err());

    // The cdylib cut short: its headers point past the end.
    let bytes = std::fs::read(cdylib()).unwrap();
    let cut = dir.join("truncated.so");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let e = check_binary(&linux64(), &bytes[..bytes.len() / 2], &native()).unwrap_err();
    assert!(e.0.contains("damaged or truncated ELF"), "{e}");
    let o = run(&["check-binary", s(&cut)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("truncated.so: a damaged or truncated ELF file"),
        "{}",
        text(&o)
    );

    // Options checked before the file is read.
    let o = run(&["check-binary", s(&cut), "--platform", "win32"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let o = run(&["check-binary", s(&cut), "--glibc-max", "two"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_elf_of_another_machine_fails_the_format_check() {
    let dir = scratch("machine");
    let mut bytes = std::fs::read(cdylib()).unwrap();
    // e_machine (offset 18, little-endian): EM_X86_64 62 -> EM_AARCH64 183.
    assert_eq!(&bytes[18..20], &[62, 0]);
    bytes[18] = 183;
    let r = check_binary(&linux64(), &bytes, &native()).unwrap();
    assert_eq!(failed(&r), ["format"], "{}", r.failure_summary());
    let detail = &r.get("format").unwrap().detail;
    assert_eq!(
        detail,
        "ELF 64-bit LSB aarch64, expected ELF 64-bit LSB x86_64 (linux64)"
    );
    // Without --platform the machine says aarch64-linux.
    assert_eq!(
        infer_platforms(&bytes).unwrap(),
        [platform("aarch64-linux").unwrap()]
    );

    let edited = dir.join("aarch64.so");
    std::fs::write(&edited, &bytes).unwrap();
    let glibc = host_glibc().to_string();
    let o = run(&[
        "check-binary",
        s(&edited),
        "--platform",
        "linux64",
        "--glibc-max",
        &glibc,
    ]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(
        out.contains("FAIL: format: ELF 64-bit LSB aarch64, expected"),
        "{out}"
    );
    assert!(out.contains("check-binary: 1 of 9 checks failed"), "{out}");
    assert!(out.contains("aarch64.so (format)"), "{out}");
    // An ELF for a platform of another format.
    let r = check_binary(&platform("win64").unwrap(), &bytes, &native()).unwrap();
    assert_eq!(failed(&r), ["format"]);
    assert!(r.checks[0]
        .detail
        .starts_with("an ELF aarch64 shared library, not a PE x86_64"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The C source of a library exporting `names` (functions, default
/// visibility; everything else hidden).
fn c_source(names: &[&str], body: &str) -> String {
    let mut c = String::from("#define EXPORT __attribute__((visibility(\"default\")))\n");
    for n in names {
        c.push_str(&format!("EXPORT void {n}(void) {{}}\n"));
    }
    c.push_str(body);
    c
}

fn fmi2() -> Vec<&'static str> {
    binary_check::fmi2_exports().collect()
}

/// `cc -shared` of `source` into `dir/name`, with `args` at the end.
fn cc_shared(dir: &Path, name: &str, source: &str, args: &[&str]) -> PathBuf {
    let c = dir.join(format!("{name}.c"));
    std::fs::write(&c, source).unwrap();
    let out = dir.join(name);
    let o = Command::new("cc")
        .args([
            "-shared",
            "-fPIC",
            "-fvisibility=hidden",
            "-o",
            s(&out),
            s(&c),
        ])
        .args(args)
        .output()
        .expect("run cc");
    assert!(o.status.success(), "cc {name}: {}", text(&o));
    out
}

fn check_file(path: &Path, opts: &Options) -> Report {
    check_binary(&linux64(), &std::fs::read(path).unwrap(), opts).unwrap()
}

#[test]
fn small_libraries_pass_or_fail_by_what_they_export_and_link() {
    if missing("cc") {
        return;
    }
    let dir = scratch("cc");
    let nodelete = ["-Wl,-z,nodelete"];
    let good = cc_shared(&dir, "libgood.so", &c_source(&fmi2(), ""), &nodelete);
    let r = check_file(&good, &Options::default());
    assert!(r.passed(), "{}", r.failure_summary());

    let mut fewer = fmi2();
    fewer.retain(|n| *n != "fmi2DoStep");
    let lib = cc_shared(&dir, "libmissing.so", &c_source(&fewer, ""), &nodelete);
    let r = check_file(&lib, &Options::default());
    assert_eq!(failed(&r), ["fmi2-exports"]);
    let detail = &r.get("fmi2-exports").unwrap().detail;
    assert!(
        detail.contains("1 of the 44 fmi2* functions not exported: fmi2DoStep"),
        "{detail}"
    );
    let o = run(&["check-binary", s(&lib)]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(
        out.contains("FAIL: fmi2-exports: .dynsym: 1 of the 44"),
        "{out}"
    );
    assert!(out.contains("1 of 9 checks failed"), "{out}");
    assert!(out.contains("libmissing.so (fmi2-exports)"), "{out}");

    // Extra exports: a helper, a variable named fmi2 but no function, and a
    // Rust-mangled name (a legal C identifier).
    let mut more = fmi2();
    more.extend(["helper", "_ZN4core3fmt5write17h0123456789abcdefE"]);
    more.retain(|n| *n != "fmi2Reset");
    let body = "EXPORT int fmi2Reset = 1;\n";
    let lib = cc_shared(&dir, "libextra.so", &c_source(&more, body), &nodelete);
    let r = check_file(&lib, &Options::default());
    assert_eq!(
        failed(&r),
        ["fmi2-exports", "only-fmi2-exports", "no-rust-symbols"],
        "{}",
        r.failure_summary()
    );
    assert!(r
        .get("fmi2-exports")
        .unwrap()
        .detail
        .contains("fmi2Reset (exported, not a function in code)"));
    let extra = &r.get("only-fmi2-exports").unwrap().detail;
    assert!(
        extra.contains("2 other symbols exported: _ZN4core3fmt5write17h0123456789abcdefE, helper"),
        "{extra}"
    );

    // No -z nodelete: dlclose would unload it.
    let lib = cc_shared(&dir, "libunloadable.so", &c_source(&fmi2(), ""), &[]);
    let r = check_file(&lib, &Options::default());
    assert_eq!(failed(&r), ["nodelete"]);
    assert!(r
        .get("nodelete")
        .unwrap()
        .detail
        .contains("no FLAGS_1 entry"));

    // A NEEDED library that is not the system's.
    let helper = cc_shared(
        &dir,
        "libhelper.so",
        "int helper_value(void) { return 7; }\n",
        &[],
    );
    let body =
        "extern int helper_value(void);\nEXPORT int uses_helper(void) { return helper_value(); }\n";
    let lib = cc_shared(
        &dir,
        "libneeds.so",
        &c_source(&fmi2(), body),
        &["-Wl,-z,nodelete", "-Wl,--no-as-needed", s(&helper)],
    );
    let r = check_file(&lib, &Options::default());
    assert_eq!(
        failed(&r),
        ["only-fmi2-exports", "needed"],
        "{}",
        r.failure_summary()
    );
    assert!(r.get("needed").unwrap().detail.ends_with("libhelper.so"));

    // getrandom is GLIBC_2.25: over the 2.17 baseline, under this machine's.
    let body =
        "#include <sys/random.h>\nEXPORT long fill(char *b) { return getrandom(b, 4, 0); }\n";
    let lib = cc_shared(&dir, "libnew.so", &c_source(&fmi2(), body), &nodelete);
    let r = check_file(&lib, &Options::default());
    assert_eq!(
        failed(&r),
        ["only-fmi2-exports", "glibc"],
        "{}",
        r.failure_summary()
    );
    let glibc = &r.get("glibc").unwrap().detail;
    assert!(
        glibc.contains("newest GLIBC_2.25 (for getrandom), ceiling 2.17 (the linux64 baseline)"),
        "{glibc}"
    );
    let r = check_file(&lib, &native());
    assert_eq!(failed(&r), ["only-fmi2-exports"]);
    let o = run(&["check-binary", s(&lib), "--glibc-max", "2.24"]);
    assert!(
        text(&o).contains("FAIL: glibc: needs a newer glibc: newest GLIBC_2.25"),
        "{}",
        text(&o)
    );
    assert!(
        text(&o).contains("ceiling 2.24 (--glibc-max)"),
        "{}",
        text(&o)
    );

    // A relocatable object: no shared library.
    let c = dir.join("object.c");
    std::fs::write(&c, c_source(&fmi2(), "")).unwrap();
    let obj = dir.join("object.o");
    let o = Command::new("cc")
        .args(["-c", "-o", s(&obj), s(&c)])
        .output()
        .unwrap();
    assert!(o.status.success());
    let r = check_file(&obj, &Options::default());
    assert!(
        failed(&r).contains(&"shared-library"),
        "{}",
        r.failure_summary()
    );
    assert!(r
        .get("shared-library")
        .unwrap()
        .detail
        .starts_with("relocatable object, not a shared library"));
    let o = run(&["check-binary", s(&obj)]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

fn fmi3() -> Vec<&'static str> {
    binary_check::fmi3_exports().collect()
}

/// The same small libraries for FMI 3.0: every fmi3 function passes as 3.0
/// (and `check-binary` infers 3.0), one missing fails `fmi3-exports`, and
/// a library exporting both versions' functions passes as neither.
#[test]
fn small_fmi3_libraries_pass_or_fail_by_their_exports() {
    if missing("cc") {
        return;
    }
    let dir = scratch("cc-fmi3");
    let nodelete = ["-Wl,-z,nodelete"];
    let good = cc_shared(&dir, "libgood3.so", &c_source(&fmi3(), ""), &nodelete);
    let r = check_file_as(&good, Fmi::V3);
    assert!(r.passed(), "{}", r.failure_summary());
    let r = check_file_as(&good, Fmi::V2);
    assert_eq!(failed(&r), ["fmi2-exports", "only-fmi2-exports"]);
    let o = run(&["check-binary", s(&good)]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("FMI 3.0 (it exports fmi3GetVersion)"), "{out}");

    let mut fewer = fmi3();
    fewer.retain(|n| *n != "fmi3DoStep");
    let lib = cc_shared(&dir, "libmissing3.so", &c_source(&fewer, ""), &nodelete);
    let r = check_file_as(&lib, Fmi::V3);
    assert_eq!(failed(&r), ["fmi3-exports"]);
    let detail = &r.get("fmi3-exports").unwrap().detail;
    assert_eq!(
        detail,
        ".dynsym: 1 of the 75 fmi3* functions not exported: fmi3DoStep"
    );

    let both = [fmi2(), fmi3()].concat();
    let lib = cc_shared(&dir, "libboth.so", &c_source(&both, ""), &nodelete);
    let bytes = std::fs::read(&lib).unwrap();
    assert_eq!(fmi_of(&bytes).unwrap(), None);
    for (fmi, only, n) in [
        (Fmi::V2, "only-fmi2-exports", 75),
        (Fmi::V3, "only-fmi3-exports", 44),
    ] {
        let r = check_file_as(&lib, fmi);
        assert_eq!(failed(&r), [only], "{}", r.failure_summary());
        let detail = &r.get(only).unwrap().detail;
        assert!(
            detail.contains(&format!("{n} other symbols exported")),
            "{detail}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn check_file_as(path: &Path, fmi: Fmi) -> Report {
    check_binary(&linux64(), &std::fs::read(path).unwrap(), &as_version(fmi)).unwrap()
}

#[test]
fn small_dlls_pass_or_fail_by_their_exports() {
    let gcc = "x86_64-w64-mingw32-gcc";
    if missing(gcc) {
        return;
    }
    let dir = scratch("dll");
    let build = |name: &str, names: &[&str], body: &str| {
        let mut c = String::new();
        for n in names {
            c.push_str(&format!("__declspec(dllexport) void {n}(void) {{}}\n"));
        }
        c.push_str(body);
        let src = dir.join(format!("{name}.c"));
        std::fs::write(&src, c).unwrap();
        let out = dir.join(name);
        let o = Command::new(gcc)
            .args(["-shared", "-o", s(&out), s(&src)])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
        std::fs::read(out).unwrap()
    };
    let win64 = platform("win64").unwrap();
    let good = build("good.dll", &fmi2(), "");
    assert_eq!(infer_platforms(&good).unwrap(), [win64]);
    let r = check_binary(&win64, &good, &Options::default()).unwrap();
    assert!(r.passed(), "{}", r.failure_summary());
    assert_eq!(r.checks.len(), 6);

    let bad = build(
        "extra.dll",
        &fmi2(),
        "__declspec(dllexport) int helper = 1;\n",
    );
    let r = check_binary(&win64, &bad, &Options::default()).unwrap();
    assert_eq!(failed(&r), ["only-fmi2-exports"]);
    assert!(r
        .get("only-fmi2-exports")
        .unwrap()
        .detail
        .contains("1 other symbol exported: helper"));
    // The Linux checks of a DLL: a format mismatch only.
    let r = check_binary(&linux64(), &good, &Options::default()).unwrap();
    assert_eq!(failed(&r), ["format"]);
    assert!(r.checks[0]
        .detail
        .starts_with("a PE x86_64 DLL, not an ELF x86_64"));
    // A 3.0 DLL: passes as 3.0 only, its version read from the export table.
    let good3 = build("good3.dll", &fmi3(), "");
    assert_eq!(fmi_of(&good3).unwrap(), Some(Fmi::V3));
    let r = check_binary(&win64, &good3, &as_version(Fmi::V3)).unwrap();
    assert!(r.passed(), "{}", r.failure_summary());
    let r = check_binary(&win64, &good3, &Options::default()).unwrap();
    assert_eq!(failed(&r), ["fmi2-exports", "only-fmi2-exports"]);
    let r = check_binary(&linux64(), &good3, &as_version(Fmi::V3)).unwrap();
    assert_eq!(
        r.checks[0].detail,
        "a PE x86_64 DLL, not an ELF x86_64 shared library (x86_64-linux)"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The binaries of scripts/cross/build-fmu-binaries.sh, when
/// `SMA_ACTUATOR_BINARIES` names their folder (e.g.
/// target/fmu-binaries/binaries): not by default, since scripts/test.sh runs
/// the tests before it builds them afresh, and an older build need not pass
/// newer checks. The FMI 3.0 ones, in binaries-fmi3/ beside it under the
/// platform tuples, as FMI 3.0 (and none of them as 2.0).
#[test]
fn the_cross_built_binaries_pass_when_given() {
    let Some(dir) = std::env::var_os("SMA_ACTUATOR_BINARIES").map(PathBuf::from) else {
        println!("skipped: SMA_ACTUATOR_BINARIES not set");
        return;
    };
    assert!(
        dir.is_dir(),
        "SMA_ACTUATOR_BINARIES={}: no folder",
        dir.display()
    );
    cross_built(&dir, Fmi::V2);
    let fmi3 = dir.with_file_name("binaries-fmi3");
    if fmi3.is_dir() {
        cross_built(&fmi3, Fmi::V3);
    } else {
        println!("skipped: no {}", fmi3.display());
    }
}

/// Every binary of a folder laid out as the `binaries/` of an archive of
/// `fmi`, checked as that version; the universal dylib's thin slice too.
fn cross_built(dir: &Path, fmi: Fmi) {
    for p in binary_check::PLATFORMS {
        let path = dir
            .join(p.folder_for(fmi))
            .join(format!("SmaBipennateActuator.{}", p.ext));
        let Ok(bytes) = std::fs::read(&path) else {
            println!("skipped: no {}", path.display());
            continue;
        };
        assert_eq!(fmi_of(&bytes).unwrap(), Some(fmi), "{}", path.display());
        let r = check_binary(&p, &bytes, &as_version(fmi)).unwrap();
        assert!(r.passed(), "{}: {}", path.display(), r.failure_summary());
        let r = check_binary(&p, &bytes, &as_version(fmi.other())).unwrap();
        assert!(!r.passed(), "{} passed as {}", path.display(), fmi.other());
        if p.folder == "aarch64-darwin" {
            // One slice alone is no universal binary.
            let arm64 = thin_slice(&bytes, 0x0100_000c);
            let r = check_binary(&p, arm64, &as_version(fmi)).unwrap();
            assert_eq!(failed(&r), ["universal"], "{}", r.failure_summary());
            let r = check_binary(&platform("darwin64").unwrap(), arm64, &as_version(fmi)).unwrap();
            assert_eq!(
                failed(&r),
                ["universal", "arm64 format"],
                "{}",
                r.failure_summary()
            );
        }
    }
}

/// The slice of `cputype` in a fat Mach-O file (32-bit fat header).
fn thin_slice(fat: &[u8], cputype: u32) -> &[u8] {
    let be = |at: usize| u32::from_be_bytes(fat[at..at + 4].try_into().unwrap());
    assert_eq!(be(0), 0xcafe_babe);
    (0..be(4) as usize)
        .map(|i| 8 + 20 * i)
        .find(|&at| be(at) == cputype)
        .map(|at| &fat[be(at + 8) as usize..(be(at + 8) + be(at + 12)) as usize])
        .expect("the slice")
}
