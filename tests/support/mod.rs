//! Shared by the FMU's test binaries (tests/fmi/, tests/hardening/,
//! tests/hardening_sequences/ and the suites kept alone, each declaring it
//! with `#[path = "../support/mod.rs"] mod support;` or, at the top of
//! tests/, `#[path = "support/mod.rs"]`): finds and loads the cdylib that
//! `cargo test` built, and drives instances into each state.

#![allow(dead_code)] // each suite uses a part

pub mod rng;

use fmi2_importer::{Fmu, Instance, LogMessage, Status};
use sma_actuator::fmi2::variables::vr;
use std::env::consts::{DLL_PREFIX, DLL_SUFFIX};
use std::path::PathBuf;
use std::sync::OnceLock;

pub use sma_actuator::fmi2::GUID;

/// The cdylib that `cargo test` built with this test binary: beside it in
/// target/<profile>/deps (cargo does not copy it up to target/<profile> in a
/// test build, so that copy may be stale), which follows CARGO_TARGET_DIR by
/// construction; else target/<profile> (scripts/test.sh's fast-release, or
/// debug, release) of CARGO_TARGET_DIR or the manifest. The environment
/// variable `SMA_ACTUATOR_LIBRARY` names another binary to test instead
/// (scripts/test.sh: the zigbuilt glibc-2.17 `.so` that ships).
pub fn library_path() -> PathBuf {
    if let Some(path) = std::env::var_os("SMA_ACTUATOR_LIBRARY") {
        let path = PathBuf::from(path);
        assert!(
            path.exists(),
            "SMA_ACTUATOR_LIBRARY={} does not exist",
            path.display()
        );
        return path;
    }
    let name = &format!("{DLL_PREFIX}sma_actuator{DLL_SUFFIX}");
    let exe = std::env::current_exe().expect("test binary path");
    if let Some(deps) = exe.parent().filter(|d| d.join(name).exists()) {
        return deps.join(name);
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"));
    ["fast-release", "debug", "release"]
        .iter()
        .map(|p| target.join(p).join(name))
        .find(|p| p.exists())
        .unwrap_or_else(|| {
            panic!(
                "{name} not found next to {} nor in {}",
                exe.display(),
                target.display()
            )
        })
}

/// The number the environment variable `name` holds, else `default` (the
/// suites' sizes: `SMA_LOAD_STEPS`, `SMA_FUZZ_CASES`, ...).
pub fn env_number<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(default)
}

/// The FMU binary, loaded once per test process.
pub fn fmu() -> &'static Fmu {
    static FMU: OnceLock<Fmu> = OnceLock::new();
    FMU.get_or_init(|| Fmu::load(&library_path()).expect("load the FMU binary"))
}

/// A fresh instance, debug logging off.
pub fn instance(name: &str) -> Instance<'static> {
    fmu().instantiate(name, GUID).expect("instantiate")
}

/// An instance in Initialization Mode.
pub fn initializing(name: &str) -> Instance<'static> {
    let mut i = instance(name);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    i
}

/// An instance in StepComplete at t = 0 with Table 1.
pub fn ready(name: &str) -> Instance<'static> {
    let mut i = initializing(name);
    assert_eq!(
        i.exit_initialization_mode(),
        Status::Ok,
        "{:?}",
        i.messages()
    );
    i
}

/// An instance in StepFailed: limit_action = discard, max_wire_temperature
/// barely above ambient, 10 V on, one step.
pub fn step_failed(name: &str) -> Instance<'static> {
    let mut i = initializing(name);
    assert_eq!(i.set_integer(&[vr::LIMIT_ACTION], &[2]), Status::Ok);
    assert_eq!(
        i.set_real(&[vr::MAX_WIRE_TEMPERATURE], &[299.0]),
        Status::Ok
    );
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[10.0]), Status::Ok);
    assert_eq!(i.do_step(0.0, 1.0, false), Status::Discard);
    i
}

/// An instance in Terminated after one step.
pub fn terminated(name: &str) -> Instance<'static> {
    let mut i = ready(name);
    assert_eq!(i.do_step(0.0, 0.1, false), Status::Ok);
    assert_eq!(i.terminate(), Status::Ok);
    i
}

/// An instance in the Error state (after a rejected call).
pub fn errored(name: &str) -> Instance<'static> {
    let mut i = ready(name);
    assert_eq!(i.do_step(0.0, -1.0, false), Status::Error);
    i
}

/// Asserts that the last message has `status` and contains every part.
pub fn assert_last(i: &Instance, status: Status, parts: &[&str]) {
    let messages = i.messages();
    let last: &LogMessage = messages
        .last()
        .unwrap_or_else(|| panic!("no message logged"));
    assert_eq!(last.status, status, "{last:?}");
    let text = last.text();
    for part in parts {
        assert!(text.contains(part), "`{text}` lacks `{part}`");
    }
}

/// Every Real output, by value reference (generated: a new output is in it).
pub use sma_actuator::fmi2::variables::REAL_OUTPUTS as OUTPUTS;

/// The outputs a Model Exchange run is compared on (with the
/// Co-Simulation run, or another Model Exchange run), by value reference.
pub const ME_OUTPUTS: [u32; 5] = [
    vr::MUSCLE_FORCE,
    vr::WIRE_TEMPERATURE,
    vr::STRESS,
    vr::STROKE,
    vr::MARTENSITE_FRACTION,
];

/// Steps `i` from `t0` by `h` `n` times at `volts`; returns the outputs
/// after each step (as bits, for exact comparisons).
pub fn run(i: &mut Instance, t0: f64, h: f64, n: usize, volts: f64) -> Vec<Vec<u64>> {
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[volts]), Status::Ok);
    let mut t = t0;
    let mut rows = Vec::new();
    for _ in 0..n {
        assert_eq!(i.do_step(t, h, false), Status::Ok, "{:?}", i.messages());
        t += h;
        let y = i.get_real(&OUTPUTS).expect("outputs");
        rows.push(y.iter().map(|v| v.to_bits()).collect());
    }
    rows
}

/// A fresh Model Exchange instance, debug logging off.
pub fn me_instance(name: &str) -> Instance<'static> {
    let options = fmi2_importer::Options::model_exchange(name, GUID);
    fmu().instantiate_with(&options).expect("instantiate ME")
}

/// A Model Exchange instance in Continuous-Time Mode at t = 0 (Table 1),
/// through the initial event iteration.
pub fn me_continuous(name: &str) -> Instance<'static> {
    let mut i = me_instance(name);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(
        i.exit_initialization_mode(),
        Status::Ok,
        "{:?}",
        i.messages()
    );
    let info = i.new_discrete_states().expect("initial event");
    assert!(!info.new_discrete_states_needed);
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    i
}
