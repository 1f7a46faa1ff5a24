//! What the CLI's test crates share: the native cdylibs of the FMI 2.0 and
//! 3.0 FMUs, this machine's glibc, a scratch folder. (Each test crate uses
//! some of it.)
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// The cdylib of the root package (the FMI 2.0 FMU): `SMA_ACTUATOR_LIBRARY`
/// if set, else found or built as [`cdylib_of`] says.
pub fn cdylib() -> PathBuf {
    cdylib_of("sma-actuator", "libsma_actuator.so", "SMA_ACTUATOR_LIBRARY")
}

/// The cdylib of the FMI 3.0 package `sma-actuator-fmi3`:
/// `SMA_ACTUATOR_FMI3_LIBRARY` if set, else found or built as
/// [`cdylib_of`] says.
pub fn fmi3_cdylib() -> PathBuf {
    cdylib_of(
        "sma-actuator-fmi3",
        "libsma_actuator_fmi3.so",
        "SMA_ACTUATOR_FMI3_LIBRARY",
    )
}

/// The cdylib `name` of `package`: the file `env` names if set; else
/// beside this test in target/<profile>/deps (cargo builds a dependency's
/// cdylib there with the test: the tools depend on both FMU packages), or
/// in target/<profile>/ after a workspace build; else built now with
/// `cargo build -p <package> --lib` for this profile.
pub fn cdylib_of(package: &str, name: &str, env: &str) -> PathBuf {
    if let Some(path) = std::env::var_os(env) {
        let path = PathBuf::from(path);
        assert!(path.exists(), "{env}={}: no such file", path.display());
        return path;
    }
    let exe = std::env::current_exe().expect("the test's path");
    let deps = exe.parent().expect("target/<profile>/deps");
    let profile_dir = deps.parent().expect("target/<profile>");
    for dir in [deps, profile_dir] {
        if dir.join(name).exists() {
            return dir.join(name);
        }
    }
    let target = profile_dir.parent().expect("target");
    let profile = match profile_dir.file_name().and_then(|n| n.to_str()) {
        Some("debug") => "dev",
        Some(p) => p,
        None => panic!("no profile folder above {}", exe.display()),
    };
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "-p", package, "--lib", "--profile", profile])
        .env("CARGO_TARGET_DIR", target)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .status()
        .expect("run cargo build");
    assert!(status.success(), "cargo build -p {package} --lib failed");
    let built = profile_dir.join(name);
    assert!(built.exists(), "{} not built", built.display());
    built
}

/// This machine's glibc, e.g. "2.36": the ceiling (`--glibc-max`) of the
/// native build.
pub fn host_glibc() -> String {
    // SAFETY: returns a static NUL-terminated string.
    let v = unsafe { std::ffi::CStr::from_ptr(libc::gnu_get_libc_version()) };
    v.to_str().expect("ASCII").to_string()
}

/// A fresh, empty folder `sma-<suite>-<pid>-<name>` in the temp dir.
pub fn scratch(suite: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sma-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
