//! `Radau5::integrate` never touches the heap.
//!
//! A counting global allocator records allocations made on the test thread
//! while a flag is set; this file holds a single test so nothing else runs
//! in the process meanwhile.

use nalgebra::{Matrix4, Vector4};
use radau5::{OdeSystem, Outcome, Radau5, SolverConfig, MAX_EVENTS};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn note_allocation() {
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note_allocation();
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note_allocation();
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note_allocation();
        System.realloc(ptr, layout, new_size)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Nonlinear 4-state system with a periodic event, a finite-difference
/// Jacobian and an input changed between calls: every solver path runs
/// (Jacobian updates, refactorisations, rejections, event location).
struct Plant {
    input: Cell<f64>,
}

impl OdeSystem<4> for Plant {
    fn rhs(&self, _t: f64, y: &Vector4<f64>) -> Vector4<f64> {
        let a = Matrix4::new(
            -200.0, 10.0, 0.0, 0.0, //
            50.0, -100.0, 5.0, 0.0, //
            0.0, 20.0, -10.0, 1.0, //
            0.0, 0.0, 2.0, -1.0,
        );
        let u = self.input.get();
        a * y
            + Vector4::new(
                200.0 * u * u - 5.0 * y[0] * y[0].abs(),
                0.0,
                y[1].sin(),
                0.0,
            )
    }
    fn event_count(&self) -> usize {
        2
    }
    fn events(&self, _t: f64, y: &Vector4<f64>, g: &mut [f64; MAX_EVENTS]) {
        g[0] = y[0] - 0.5;
        g[1] = y[2] - 0.1;
    }
}

#[test]
fn integrate_does_not_allocate() {
    let plant = Plant {
        input: Cell::new(0.0),
    };
    let mut solver = Radau5::<4>::new(SolverConfig::default());
    let (mut t, mut y) = (0.0, Vector4::zeros());
    let mut events = 0usize;
    let mut run = |steps: u32, solver: &mut Radau5<4>| {
        for k in 0..steps {
            plant.input.set((f64::from(k) * 0.01).sin().abs());
            let t_end = t + 1e-3;
            while t < t_end {
                if let Outcome::Event { .. } =
                    solver.integrate(&plant, &mut t, &mut y, t_end).unwrap()
                {
                    events += 1;
                    solver.restart();
                }
            }
        }
    };
    run(200, &mut solver); // warm-up (also lets std set up its thread-locals)

    COUNTING.with(|c| c.set(true));
    run(3000, &mut solver);
    COUNTING.with(|c| c.set(false));

    assert!(
        events > 2,
        "the run should exercise event location ({events} events)"
    );
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0);
}
