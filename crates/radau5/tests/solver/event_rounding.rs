//! Event location where a re-step lands within rounding of the root.
//!
//! A re-step onto a located root can land on a step result whose event value
//! is zero to rounding but still of the old sign. The next step's collocation
//! polynomial, rebuilt from the step's end and stages, differs from that
//! start point by a few ulps of `y` (large offsets make that visible), and may
//! put the root right at its start; re-stepping there moves by one ulp of `t`
//! and the same happens again. Without a way out the solver crept an ulp at a
//! time until its step budget ran out (found in the sensitivity sweep: 5 of
//! 250 samples). The solver must instead search such a bracket on step
//! results and report the event within `event_tol`, in a bounded number of
//! steps, landing or integrating ahead.

use nalgebra::Vector2;
use radau5::{OdeSystem, Outcome, Radau5, SolverConfig, MAX_EVENTS};

/// A damped oscillator about `offset`: x' = v, v' = −(x − offset) − 0.1·v;
/// the event function is x − offset − level.
struct Offset {
    offset: f64,
    level: f64,
}
impl OdeSystem<2> for Offset {
    fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(y[1], -(y[0] - self.offset) - 0.1 * y[1])
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&self, _t: f64, y: &Vector2<f64>, g: &mut [f64; MAX_EVENTS]) {
        g[0] = y[0] - self.offset - self.level;
    }
}

/// Steps an event of the oscillator at least needs; generous.
const STEP_BOUND: u64 = 200;

/// Runs to the first event (requests every 0.1 s when `ahead`, else one
/// request to 3 s); returns the event's time, its state and the steps taken.
fn first_event(sys: &Offset, rtol: f64, ahead: bool) -> (f64, Vector2<f64>, u64) {
    let mut solver = Radau5::<2>::new(SolverConfig {
        rtol,
        atol: rtol,
        ..SolverConfig::default()
    });
    let (mut t, mut y) = (0.0, Vector2::new(sys.offset + 1.0, 0.0));
    let mut request = if ahead { 0.1 } else { 3.0 };
    loop {
        let outcome = if ahead {
            solver.integrate_ahead(sys, &mut t, &mut y, request)
        } else {
            solver.integrate(sys, &mut t, &mut y, request)
        };
        match outcome {
            Ok(Outcome::Event { index: 0 }) => return (t, y, solver.stats().steps),
            Ok(Outcome::Reached) if request < 3.0 => request += 0.1,
            other => panic!("level {}: {other:?} at t = {t}", sys.level),
        }
    }
}

#[test]
fn an_event_landed_on_within_rounding_is_reported_in_bounded_steps() {
    for (offset, rtol, ahead) in [
        (361.0, 1e-6, true),
        (1e4, 1e-8, true),
        (361.0, 1e-6, false),
        (1e4, 1e-8, false),
    ] {
        let mut worst = 0;
        for k in 0..2000 {
            // x − offset falls from 1 through every level before t = 3 s.
            let level = -0.8 + 1.6 * f64::from(k) / 2000.0;
            let sys = Offset { offset, level };
            let (t, y, steps) = first_event(&sys, rtol, ahead);
            let exact = first_event(&Offset { offset: 0.0, level }, 1e-12, false).0;
            assert!(y[0] - offset <= level, "level {level}: the new sign holds");
            assert!(
                (t - exact).abs() < 1e3 * rtol,
                "level {level}: t = {t}, root {exact}"
            );
            worst = worst.max(steps);
        }
        println!("offset {offset}, rtol {rtol:e}, ahead {ahead}: at most {worst} steps");
        assert!(worst <= STEP_BOUND, "{worst} steps");
    }
}
