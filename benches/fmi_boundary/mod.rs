//! Part of the physics bench: the cost of the C boundary. One fmi2DoStep
//! and one fmi2GetReal through the exported C functions (registry lookup,
//! lock, catch_unwind, state check) against the same operation called on
//! an [`Instance`] directly (state check only), and the lookup alone; the
//! best of three runs. Printed, never asserted. (A module of
//! benches/physics.rs, not a bench target of its own.)

use sma_actuator::fmi2::ffi::*;
use sma_actuator::fmi2::instance::{Instance, Request};
use sma_actuator::fmi2::machine::{Call, Interface, FLAVOUR};
use sma_actuator::fmi2::types::*;
use sma_actuator::fmi2::variables::{vr, GUID};
use sma_instance::logger::Sink;
use std::ffi::CString;
use std::hint::black_box;
use std::ptr;
use std::time::Instant;

unsafe extern "C" fn quiet(
    _: fmi2ComponentEnvironment,
    _: fmi2String,
    _: fmi2Status,
    _: fmi2String,
    _: fmi2String,
) {
}

fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: fmi2_importer::variadic_logger(quiet),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    }
}

const H: f64 = 1e-3;
const STEPS: usize = 20_000;
const GETS: usize = 1_000_000;
const VRS: [fmi2ValueReference; 3] = [vr::WIRE_TEMPERATURE, vr::STROKE, vr::MUSCLE_FORCE];

/// An instance in StepComplete at 6 V, through the C functions.
fn c_instance(functions: &fmi2CallbackFunctions) -> fmi2Component {
    let guid = CString::new(GUID).unwrap();
    unsafe {
        let c = fmi2Instantiate(
            c"bench".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            functions,
            0,
            0,
        );
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2SetReal(c, &vr::VOLTAGE, 1, &6.0), fmi2OK);
        c
    }
}

/// The same instance, called directly.
fn rust_instance(functions: &fmi2CallbackFunctions) -> Instance {
    let guid = CString::new(GUID).unwrap();
    let request = Request {
        flavour: &FLAVOUR,
        name: Some(c"bench"),
        interface: Ok(Interface::CoSimulation),
        token: Some(&guid),
        resource_location: None,
        sink: functions.logger.map(Sink::Fmi2),
        environment: functions.componentEnvironment,
        logging_on: false,
        handles: sma_instance::Handles::default(),
    };
    let mut i = Instance::instantiate(&request).expect("instantiates");
    assert_eq!(
        i.run(Call::SetupExperiment, |i| i
            .setup_experiment(None, 0.0, None)),
        fmi2OK
    );
    assert_eq!(
        i.run(
            Call::EnterInitializationMode,
            Instance::enter_initialization_mode
        ),
        fmi2OK
    );
    assert_eq!(
        i.run(
            Call::ExitInitializationMode,
            Instance::exit_initialization_mode
        ),
        fmi2OK
    );
    assert_eq!(
        i.run(Call::SetReal, |i| i.set_real(&[vr::VOLTAGE], &[6.0])),
        fmi2OK
    );
    i
}

/// Nanoseconds per call of `f`, the best of three runs of `n` calls.
fn per_call(n: usize, mut f: impl FnMut(usize)) -> f64 {
    let mut best = f64::INFINITY;
    for run in 0..3 {
        let start = Instant::now();
        for k in 0..n {
            f(run * n + k);
        }
        best = best.min(start.elapsed().as_secs_f64() / n as f64 * 1e9);
    }
    best
}

/// Measures and prints the figures.
pub fn print() {
    let functions = callbacks();
    let c = c_instance(&functions);
    let mut i = rust_instance(&functions);
    let mut out = [0.0; 3];
    let c_step = per_call(STEPS, |k| {
        let status = unsafe { fmi2DoStep(c, k as f64 * H, H, 0) };
        assert!(status == fmi2OK || status == fmi2Warning);
    });
    let rust_step = per_call(STEPS, |k| {
        let status = i.run(Call::DoStep, |i| i.do_step(k as f64 * H, H));
        assert!(status == fmi2OK || status == fmi2Warning);
    });
    let c_get = per_call(GETS, |_| {
        let status = unsafe { fmi2GetReal(c, VRS.as_ptr(), 3, out.as_mut_ptr()) };
        assert_eq!(status, fmi2OK);
        black_box(&out);
    });
    let rust_get = per_call(GETS, |_| {
        let status = i.run(Call::GetReal, |i| i.get_real(&VRS, &mut out));
        assert_eq!(status, fmi2OK);
        black_box(&out);
    });
    let lookup = per_call(GETS, |_| {
        black_box(Instance::with_live(black_box(c), |i| i.mode()));
    });
    println!("\nthe C boundary (benches/fmi_boundary)");
    println!("fmi2DoStep (h = 1 ms, 6 V), best of 3 x {STEPS} steps:");
    println!("  through C (lookup + lock):  {c_step:>9.1} ns/call");
    println!("  Instance::run directly:     {rust_step:>9.1} ns/call");
    println!("fmi2GetReal (3 values), best of 3 x {GETS} calls:");
    println!("  through C (lookup + lock):  {c_get:>9.1} ns/call");
    println!("  Instance::run directly:     {rust_get:>9.1} ns/call");
    println!("registry lookup + lock alone: {lookup:>9.1} ns/call");
    unsafe { fmi2FreeInstance(c) };
}
