//! An importer that unloads the FMU's library between instances and loads
//! it again (fmi4c's dlclose and dlopen, FreeLibrary and LoadLibrary on
//! Windows), and one that loads two extracted copies of the `.fmu`: the
//! handles never alias.
//!
//! The library is kept loaded once it has handed out a handle (`-z nodelete`
//! on Linux, pinned on Windows, dyld keeps images with thread-locals on the
//! Mac: crates/sma-instance/src/pin.rs), so an instance created before the unload lives on
//! and is used through the reloaded library, independent of the new one.
//! Two copies are two libraries: each refuses the other's handles.
//!
//! Each test loads the library itself (not `support::fmu()`, which would
//! hold it loaded) and they run one at a time.
//!
//! A test binary of its own on purpose, not a module of `tests/fmi/`: an
//! unload is only one if nothing else in the process holds the library,
//! and the suites there share the one `support::fmu()` keeps loaded.

#[path = "support/mod.rs"]
mod support;

use fmi2_importer::types::{fmi2Component, fmi2Error, fmi2OK, fmi2Status};
use fmi2_importer::{Fmu, Functions, Instance};
use sma_actuator::fmi2::variables::vr;
use sma_model::protocol::Protocol;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use support::{library_path, GUID, OUTPUTS};

/// The ambient temperature (K) an idle instance stays at (the start value).
const AMBIENT: f64 = 298.15;

/// The tests load and unload one library: one test at a time.
static SERIAL: Mutex<()> = Mutex::new(());

fn load(path: &Path) -> Fmu {
    Fmu::load(path).unwrap_or_else(|e| panic!("load {}: {e}", path.display()))
}

/// An instance in StepComplete at t = 0, handed over as its raw handle:
/// kept alive across the unload of `fmu` (its logger's sink is leaked with
/// it, so the FMU's logging keeps a valid environment).
fn ready_component(fmu: &Fmu, name: &str) -> fmi2Component {
    let mut i: Instance = fmu.instantiate(name, GUID).expect("instantiate");
    assert_eq!(
        i.setup_experiment(None, 0.0, None),
        fmi2_importer::Status::Ok
    );
    assert_eq!(i.enter_initialization_mode(), fmi2_importer::Status::Ok);
    assert_eq!(i.exit_initialization_mode(), fmi2_importer::Status::Ok);
    let c = i.component();
    std::mem::forget(i);
    c
}

/// An instance driven by raw calls through some load of the library.
struct Raw<'a> {
    f: &'a Functions,
    c: fmi2Component,
}

impl Raw<'_> {
    fn get(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut v = vec![0.0; vrs.len()];
        let s = unsafe { (self.f.fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        if s == fmi2OK {
            Ok(v)
        } else {
            Err(s)
        }
    }

    fn wire_temperature(&self) -> Result<f64, fmi2Status> {
        self.get(&[vr::WIRE_TEMPERATURE]).map(|v| v[0])
    }

    /// The paper's protocol (7 V for 10 s, 0 V for 15 s, twice, to 50 s) on
    /// a 0.1 s grid; the outputs at every grid point.
    fn run_protocol(&self) -> Vec<Vec<f64>> {
        let p = Protocol {
            output_step: 0.1,
            ..Protocol::default()
        };
        let grid = p.grid();
        let mut rows = vec![self.get(&OUTPUTS).expect("outputs at t = 0")];
        for w in grid.windows(2) {
            let u = p.voltage_at(w[0]);
            let f = self.f;
            let s = unsafe { (f.fmi2SetReal)(self.c, &vr::VOLTAGE, 1, &u) };
            assert_eq!(s, fmi2OK, "fmi2SetReal at t = {}", w[0]);
            let s = unsafe { (f.fmi2DoStep)(self.c, w[0], w[1] - w[0], 1) };
            assert_eq!(s, fmi2OK, "fmi2DoStep at t = {}", w[0]);
            rows.push(self.get(&OUTPUTS).expect("outputs"));
        }
        rows
    }

    fn free(self) {
        unsafe { (self.f.fmi2FreeInstance)(self.c) }
    }
}

/// The two runs agree to 1e-12 relative (absolute near zero).
fn assert_same_run(got: &[Vec<f64>], want: &[Vec<f64>]) {
    assert_eq!(got.len(), want.len());
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        for (j, (a, b)) in g.iter().zip(w).enumerate() {
            let tol = 1e-12 * a.abs().max(b.abs()).max(1e-300);
            assert!((a - b).abs() <= tol, "row {k}, output {j}: {a} vs {b}");
        }
    }
}

/// A run of the protocol on a fresh instance, alone in its library.
fn fresh_run(fmu: &Fmu) -> Vec<Vec<f64>> {
    let c = ready_component(fmu, "fresh");
    let fresh = Raw { f: fmu.raw(), c };
    let rows = fresh.run_protocol();
    fresh.free();
    rows
}

/// Is the library at `path` still in the process (dlopen with RTLD_NOLOAD)?
#[cfg(target_os = "linux")]
fn still_loaded(path: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let name = std::ffi::CString::new(path.as_os_str().as_bytes()).expect("no NUL");
    let h = unsafe { libc::dlopen(name.as_ptr(), libc::RTLD_NOW | libc::RTLD_NOLOAD) };
    if h.is_null() {
        return false;
    }
    unsafe { libc::dlclose(h) };
    true
}

#[test]
fn an_instance_outlives_the_unload_and_the_reload_hands_out_another_handle() {
    let _serial = SERIAL.lock().unwrap_or_else(|p| p.into_inner());
    let path = library_path();
    let first = load(&path);
    let a = ready_component(&first, "A");
    first.close().expect("dlclose / FreeLibrary");
    #[cfg(target_os = "linux")]
    assert!(
        still_loaded(&path),
        "dlclose unloaded {}: not linked with -z nodelete",
        path.display()
    );
    let second = load(&path);
    let b = ready_component(&second, "B");
    println!("handles: A {a:?} before the reload, B {b:?} after it");
    assert_ne!(a, b, "the reloaded library handed out A's handle again");

    let (a, b) = (
        Raw {
            f: second.raw(),
            c: a,
        },
        Raw {
            f: second.raw(),
            c: b,
        },
    );
    // The library was kept: A lives on, reached through the new load.
    assert_eq!(
        a.wire_temperature(),
        Ok(AMBIENT),
        "A's handle after the reload (was the library unloaded?)"
    );
    let driven = a.run_protocol();
    assert!(
        driven.iter().any(|row| row[2] > AMBIENT + 50.0),
        "7 V heats the wire"
    );
    assert_eq!(b.wire_temperature(), Ok(AMBIENT), "B stayed idle");
    assert_eq!(b.get(&[vr::TIME]), Ok(vec![0.0]), "B at t = 0");
    a.free();
    // B driven now, A freed: both runs are the run of a fresh instance.
    let b_run = b.run_protocol();
    b.free();
    let fresh = fresh_run(&second);
    assert_same_run(&driven, &fresh);
    assert_same_run(&b_run, &fresh);
    second.close().expect("dlclose / FreeLibrary");
}

/// A copy of the library under another name in a folder of its own, as a
/// second extracted `.fmu` would be. Copies of earlier runs are removed
/// where the system lets (a pinned DLL stays locked until its process ends).
fn copy_of(library: &Path) -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    let dir = exe.parent().expect("a folder").join("fmi_reload-copies");
    std::fs::create_dir_all(&dir).expect("create the copies' folder");
    for old in std::fs::read_dir(&dir)
        .expect("read the copies' folder")
        .flatten()
    {
        let _ = std::fs::remove_file(old.path());
    }
    let name = library.file_name().expect("a file name").to_string_lossy();
    let copy = dir.join(format!("{}-copy-{name}", std::process::id()));
    std::fs::copy(library, &copy).expect("copy the library");
    copy
}

#[test]
fn two_copies_hand_out_different_handles_and_refuse_each_others() {
    let _serial = SERIAL.lock().unwrap_or_else(|p| p.into_inner());
    let path = library_path();
    let copy = copy_of(&path);
    let (one, two) = (load(&path), load(&copy));
    let a = Raw {
        f: one.raw(),
        c: ready_component(&one, "in one"),
    };
    let b = Raw {
        f: two.raw(),
        c: ready_component(&two, "in two"),
    };
    println!(
        "handles: {:?} from {}, {:?} from {}",
        a.c,
        path.display(),
        b.c,
        copy.display()
    );
    assert_ne!(a.c, b.c, "two copies handed out the same handle");
    let a_in_two = Raw {
        f: two.raw(),
        c: a.c,
    };
    let b_in_one = Raw {
        f: one.raw(),
        c: b.c,
    };
    assert_eq!(
        a_in_two.wire_temperature(),
        Err(fmi2Error),
        "foreign to two"
    );
    assert_eq!(
        b_in_one.wire_temperature(),
        Err(fmi2Error),
        "foreign to one"
    );
    // Freeing through the wrong copy is the no-op the standard requires.
    a_in_two.free();
    b_in_one.free();
    assert_eq!(a.wire_temperature(), Ok(AMBIENT));
    assert_eq!(b.wire_temperature(), Ok(AMBIENT));
    let freed = a.c;
    a.free();
    b.free();
    let stale = Raw {
        f: one.raw(),
        c: freed,
    };
    assert_eq!(stale.wire_temperature(), Err(fmi2Error), "freed");
    one.close().expect("dlclose / FreeLibrary");
    two.close().expect("dlclose / FreeLibrary");
    let _ = std::fs::remove_file(&copy);
}
