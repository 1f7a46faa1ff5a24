//! The FMI 3.0 doStep beside the 2.0 one, through the exported C functions
//! on the paper's protocol (7 V pulses, 50 s, 1 ms communication steps):
//! wall time and heap allocations per step (counted by a global
//! allocator), best of three runs; 3.0 plain, with early return allowed,
//! and with Event Mode too. Printed, never asserted:
//! `cargo bench -p sma-actuator-fmi3 --bench dostep`.

use sma_actuator::fmi2::ffi as two;
use sma_actuator::fmi2::types::*;
use sma_actuator_fmi3::ffi::*;
use sma_actuator_fmi3::types::*;
use sma_actuator_fmi3::INSTANTIATION_TOKEN;
use sma_instance::variables::{vr, GUID};
use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::CString;
use std::ptr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const H: f64 = 1e-3;
const STEPS: usize = 50_000;

fn voltage(t: f64) -> f64 {
    if (0.0..10.0).contains(&t) || (25.0..35.0).contains(&t) {
        7.0
    } else {
        0.0
    }
}

unsafe extern "C" fn quiet2(
    _: *mut libc::c_void,
    _: fmi2String,
    _: fmi2Status,
    _: fmi2String,
    _: fmi2String,
) {
}

/// One run of the 2.0 functions: (wall s per step, allocations per step).
fn run2() -> (f64, f64) {
    let functions = fmi2CallbackFunctions {
        logger: fmi2_importer::variadic_logger(quiet2),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    let guid = CString::new(GUID).unwrap();
    unsafe {
        let c = two::fmi2Instantiate(
            c"b".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            0,
            0,
        );
        two::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        two::fmi2EnterInitializationMode(c);
        two::fmi2ExitInitializationMode(c);
        let (start, allocs) = (Instant::now(), ALLOCATIONS.load(Ordering::Relaxed));
        for k in 0..STEPS {
            let t = k as f64 * H;
            two::fmi2SetReal(c, &vr::VOLTAGE, 1, &voltage(t));
            assert_eq!(two::fmi2DoStep(c, t, H, 1), fmi2OK);
        }
        let figures = per_step(start, allocs);
        two::fmi2FreeInstance(c);
        figures
    }
}

/// One run of the 3.0 functions with earlyReturnAllowed / eventModeUsed.
fn run3(early_return: bool, events: bool) -> (f64, f64) {
    let token = CString::new(INSTANTIATION_TOKEN).unwrap();
    unsafe {
        let i = fmi3InstantiateCoSimulation(
            c"b".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            0,
            0,
            u8::from(events),
            u8::from(early_return),
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
        );
        fmi3EnterInitializationMode(i, 0, 0.0, 0.0, 0, 0.0);
        fmi3ExitInitializationMode(i);
        if events {
            fmi3EnterStepMode(i);
        }
        let (start, allocs) = (Instant::now(), ALLOCATIONS.load(Ordering::Relaxed));
        let (mut event, mut stop, mut early, mut last) = (0, 0, 0, 0.0);
        for k in 0..STEPS {
            let (mut t, end) = (k as f64 * H, (k + 1) as f64 * H);
            fmi3SetFloat64(i, &vr::VOLTAGE, 1, &voltage(t), 1);
            while t < end {
                let s = fmi3DoStep(
                    i,
                    t,
                    end - t,
                    1,
                    &mut event,
                    &mut stop,
                    &mut early,
                    &mut last,
                );
                assert_eq!(s, fmi3OK);
                t = last;
                if event != 0 {
                    fmi3EnterEventMode(i);
                    let (mut a, mut b, mut c, mut d, mut e, mut f) = (0, 0, 0, 0, 0, 0.0);
                    fmi3UpdateDiscreteStates(i, &mut a, &mut b, &mut c, &mut d, &mut e, &mut f);
                    fmi3EnterStepMode(i);
                }
            }
        }
        let figures = per_step(start, allocs);
        fmi3FreeInstance(i);
        figures
    }
}

/// (wall s per step, allocations per step) of one run.
type Figures = (f64, f64);

/// One row's run.
type Run = Box<dyn Fn() -> Figures>;

fn per_step(start: Instant, allocs: u64) -> (f64, f64) {
    let n = STEPS as f64;
    let wall = start.elapsed().as_secs_f64() / n;
    (
        wall,
        (ALLOCATIONS.load(Ordering::Relaxed) - allocs) as f64 / n,
    )
}

fn best(run: impl Fn() -> (f64, f64)) -> (f64, f64) {
    let _ = run();
    (0..3)
        .map(|_| run())
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("three runs")
}

fn main() {
    println!("paper protocol, {STEPS} steps of {H} s, best of three");
    println!("{:<42} {:>12} {:>12}", "", "wall/step", "allocs/step");
    let rows: [(&str, Run); 4] = [
        ("FMI 2.0 fmi2DoStep", Box::new(run2)),
        ("FMI 3.0 fmi3DoStep", Box::new(|| run3(false, false))),
        (
            "FMI 3.0, early return allowed",
            Box::new(|| run3(true, false)),
        ),
        (
            "FMI 3.0, early return + Event Mode",
            Box::new(|| run3(true, true)),
        ),
    ];
    for (label, run) in rows {
        let (wall, allocs) = best(run);
        println!("{label:<42} {:>9.2} us {allocs:>12.3}", wall * 1e6);
    }
}
