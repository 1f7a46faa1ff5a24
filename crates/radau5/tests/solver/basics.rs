//! Behaviour of the Radau5 integrator, readable as its specification.

use nalgebra::{Matrix2, Matrix4, SMatrix, SVector, Vector1, Vector2, Vector4};
use radau5::{OdeSystem, Outcome, Radau5, SolverConfig, SolverError, MAX_EVENTS};
use std::cell::Cell;
use std::f64::consts::PI;

fn config(rtol: f64, atol: f64) -> SolverConfig {
    SolverConfig {
        rtol,
        atol,
        ..SolverConfig::default()
    }
}

// --- Test systems ---------------------------------------------------------

/// y' = −k·y.
struct Decay {
    k: f64,
}
impl OdeSystem<1> for Decay {
    fn rhs(&self, _t: f64, y: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(-self.k * y[0])
    }
}

/// y' = A·y with A = P·diag(−1, −1e6)·P⁻¹, P = [[1, 1], [1, −1]].
struct StiffLinear {
    analytic_jacobian: bool,
}
impl StiffLinear {
    fn a() -> Matrix2<f64> {
        Matrix2::new(-500_000.5, 499_999.5, 499_999.5, -500_000.5)
    }
    /// Exact solution from y(0) = (2, 0).
    fn exact(t: f64) -> Vector2<f64> {
        let (slow, fast) = ((-t).exp(), (-1e6 * t).exp());
        Vector2::new(slow + fast, slow - fast)
    }
}
impl OdeSystem<2> for StiffLinear {
    fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        Self::a() * y
    }
    fn jacobian(&self, _t: f64, _y: &Vector2<f64>) -> Option<Matrix2<f64>> {
        self.analytic_jacobian.then(Self::a)
    }
}

/// Van der Pol oscillator x'' − μ(1 − x²)x' + x = 0 (period ≈ 1614 for μ = 1000).
struct VanDerPol {
    mu: f64,
}
impl OdeSystem<2> for VanDerPol {
    fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(y[1], self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0])
    }
    fn jacobian(&self, _t: f64, y: &Vector2<f64>) -> Option<Matrix2<f64>> {
        Some(Matrix2::new(
            0.0,
            1.0,
            -2.0 * self.mu * y[0] * y[1] - 1.0,
            self.mu * (1.0 - y[0] * y[0]),
        ))
    }
}

/// y'' = −y as (y0, y1) = (y, y'); from (1, 0) the solution is (cos t, −sin t).
/// Event i is `y0 − levels[i]`.
struct Oscillator {
    levels: &'static [f64],
}
impl OdeSystem<2> for Oscillator {
    fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(y[1], -y[0])
    }
    fn event_count(&self) -> usize {
        self.levels.len()
    }
    fn events(&self, _t: f64, y: &Vector2<f64>, g: &mut [f64; MAX_EVENTS]) {
        for (gi, level) in g.iter_mut().zip(self.levels) {
            *gi = y[0] - level;
        }
    }
}

/// A mildly stiff 4-state linear chain (time constants 1 ms … 1 s), like a
/// thermal/mechanical actuator model, driven by a constant input.
struct Chain4;
impl Chain4 {
    fn a() -> Matrix4<f64> {
        Matrix4::new(
            -1000.0, 10.0, 0.0, 0.0, //
            50.0, -100.0, 5.0, 0.0, //
            0.0, 20.0, -10.0, 1.0, //
            0.0, 0.0, 2.0, -1.0,
        )
    }
}
impl OdeSystem<4> for Chain4 {
    fn rhs(&self, _t: f64, y: &Vector4<f64>) -> Vector4<f64> {
        Self::a() * y + Vector4::new(1000.0, 0.0, 0.0, 0.0)
    }
}

/// Van der Pol (μ = 1000) with two quadratures, ∫x² dt and ∫x·x' dt, that
/// nothing reads; `declared` says whether the system tells the solver so.
struct VanDerPolWithQuadratures {
    declared: bool,
}
impl OdeSystem<4> for VanDerPolWithQuadratures {
    fn rhs(&self, _t: f64, y: &Vector4<f64>) -> Vector4<f64> {
        let (x, v) = (y[0], y[1]);
        Vector4::new(v, 1000.0 * (1.0 - x * x) * v - x, x * x, x * v)
    }
    fn quadratures(&self) -> usize {
        if self.declared {
            2
        } else {
            0
        }
    }
}

/// Returns NaN from `nan_after` on (in time).
struct NanAfter {
    nan_after: f64,
}
impl OdeSystem<1> for NanAfter {
    fn rhs(&self, t: f64, y: &Vector1<f64>) -> Vector1<f64> {
        if t >= self.nan_after {
            Vector1::new(f64::NAN)
        } else {
            Vector1::new(-y[0])
        }
    }
}

fn rel_err<const N: usize>(y: &SVector<f64, N>, exact: &SVector<f64, N>) -> f64 {
    (y - exact).norm() / exact.norm()
}

// --- Accuracy -------------------------------------------------------------

#[test]
fn exponential_decay_matches_exact_solution() {
    let sys = Decay { k: 1.0 };
    let mut solver = Radau5::<1>::new(config(1e-10, 1e-14));
    let (mut t, mut y) = (0.0, Vector1::new(1.0));
    for k in 1..=20 {
        let t_end = 0.1 * f64::from(k);
        assert_eq!(
            solver.integrate(&sys, &mut t, &mut y, t_end),
            Ok(Outcome::Reached)
        );
        assert_eq!(t, t_end);
        let exact = (-t).exp();
        assert!(
            ((y[0] - exact) / exact).abs() <= 1e-8,
            "t = {t}: {} vs {exact}",
            y[0]
        );
    }
}

#[test]
fn stiff_linear_system_is_stable_and_accurate_in_few_steps() {
    for analytic_jacobian in [true, false] {
        let sys = StiffLinear { analytic_jacobian };
        let mut solver = Radau5::<2>::new(config(1e-8, 1e-10));
        let (mut t, mut y) = (0.0, Vector2::new(2.0, 0.0));
        assert_eq!(
            solver.integrate(&sys, &mut t, &mut y, 5.0),
            Ok(Outcome::Reached)
        );
        let exact = StiffLinear::exact(5.0);
        assert!(rel_err(&y, &exact) < 1e-7, "{y} vs {exact}");
        let s = solver.stats();
        // An explicit method would need ~1e6·5/2 steps for stability alone.
        assert!(s.steps < 150, "{s:?}");
        // Linear: Newton converges at once, so J is kept for the whole run.
        assert!(s.jacobian_evals <= 3 && s.rejected <= 3, "{s:?}");
    }
}

#[test]
fn van_der_pol_mu_1000_finishes_in_bounded_steps() {
    let sys = VanDerPol { mu: 1000.0 };
    let mut solver = Radau5::<2>::new(SolverConfig {
        rtol: 1e-6,
        atol: 1e-6,
        h_max: 100.0,
        ..SolverConfig::default()
    });
    let (mut t, mut y) = (0.0, Vector2::new(2.0, 0.0));
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 3000.0),
        Ok(Outcome::Reached)
    );
    assert_eq!(t, 3000.0);
    assert!(y[0].abs() <= 2.1, "{y}");
    let s = solver.stats();
    assert!(s.steps < 3000, "{s:?}");
    assert!(s.rejected < s.steps / 2, "{s:?}");
}

#[test]
fn tightening_tolerance_by_100_reduces_error() {
    let sys = Oscillator { levels: &[] };
    let error_at = |rtol: f64| {
        let mut solver = Radau5::<2>::new(config(rtol, rtol * 1e-3));
        let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
        solver.integrate(&sys, &mut t, &mut y, 10.0).unwrap();
        (y - Vector2::new(t.cos(), -t.sin())).norm()
    };
    let (loose, tight) = (error_at(1e-6), error_at(1e-8));
    assert!(
        tight * 10.0 < loose,
        "rtol 1e-6: {loose:e}, rtol 1e-8: {tight:e}"
    );
    assert!(loose < 1e-5, "{loose:e}");
}

// --- Landing on the end time ---------------------------------------------

#[test]
fn lands_exactly_on_awkward_end_times() {
    let sys = Decay { k: 3.0 };
    for t_end in [
        0.1 + 0.2,
        1.0 / 3.0,
        1e-300,
        7.0 * f64::EPSILON,
        0.3 + 1e-15,
    ] {
        let mut solver = Radau5::<1>::new(SolverConfig::default());
        let (mut t, mut y) = (0.0, Vector1::new(1.0));
        assert_eq!(
            solver.integrate(&sys, &mut t, &mut y, t_end),
            Ok(Outcome::Reached)
        );
        assert_eq!(t.to_bits(), t_end.to_bits());
        assert!(((y[0] - (-3.0 * t_end).exp()) / y[0]).abs() < 1e-7);
    }
}

#[test]
fn many_short_intervals_land_exactly_and_reuse_the_factorisation() {
    let sys = Chain4;
    let mut solver = Radau5::<4>::new(SolverConfig::default());
    let (mut t, mut y) = (0.0, Vector4::zeros());
    for k in 1..=2000u32 {
        let t_end = f64::from(k) * 1e-3;
        assert_eq!(
            solver.integrate(&sys, &mut t, &mut y, t_end),
            Ok(Outcome::Reached)
        );
        assert_eq!(t.to_bits(), t_end.to_bits(), "interval {k}");
    }
    // Same result as one long call, within tolerance.
    let mut reference = Radau5::<4>::new(config(1e-11, 1e-13));
    let (mut tr, mut yr) = (0.0, Vector4::zeros());
    reference.integrate(&sys, &mut tr, &mut yr, 2.0).unwrap();
    assert!(rel_err(&y, &yr) < 1e-6, "{y} vs {yr}");

    let s = solver.stats();
    // Once the step size settles, every interval reuses J and the LU.
    assert!(s.lu_decompositions < 40, "{s:?}");
    assert!(s.jacobian_evals < 20, "{s:?}");
    assert!(s.rhs_evals < 10 * 2000, "{s:?}");
}

#[test]
fn end_time_equal_to_start_is_a_no_op_and_earlier_is_an_error() {
    let sys = Decay { k: 1.0 };
    let mut solver = Radau5::<1>::new(SolverConfig::default());
    let (mut t, mut y) = (1.0, Vector1::new(1.0));
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 1.0),
        Ok(Outcome::Reached)
    );
    assert_eq!((t, y[0]), (1.0, 1.0));
    assert_eq!(solver.stats().rhs_evals, 0);
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 0.5),
        Err(SolverError::StepTooSmall { t: 1.0 })
    );
    assert_eq!((t, y[0]), (1.0, 1.0));
    assert!(solver.integrate(&sys, &mut t, &mut y, f64::NAN).is_err());
}

// --- Events ---------------------------------------------------------------

#[test]
fn event_located_at_quarter_period_with_accurate_state() {
    let sys = Oscillator { levels: &[0.0] };
    let mut solver = Radau5::<2>::new(config(1e-10, 1e-12));
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 4.0),
        Ok(Outcome::Event { index: 0 })
    );
    assert!((t - PI / 2.0).abs() <= 1e-9, "t = {t}");
    assert!(t >= PI / 2.0 - 1e-12, "t is the right end of the bracket");
    assert!((y - Vector2::new(t.cos(), -t.sin())).norm() < 1e-9, "{y}");

    // Continuing finds the next crossing, then reaches the end.
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 6.0),
        Ok(Outcome::Event { index: 0 })
    );
    assert!((t - 1.5 * PI).abs() <= 1e-9, "t = {t}");
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 6.0),
        Ok(Outcome::Reached)
    );
    assert_eq!(t, 6.0);
}

#[test]
fn event_state_is_just_past_the_root_even_with_long_steps() {
    // Loose tolerances give long steps, whose collocation polynomial is
    // only O(h⁴) inside; the returned state itself must still sit just past
    // the root: g has the new sign and |g| ≤ |ġ|·event_tol (ġ = −sin t ≈ −1).
    let cases: [(f64, &'static [f64]); 4] = [
        (1e-5, &[0.0]),
        (1e-6, &[0.3]),
        (1e-7, &[-0.71]),
        (1e-8, &[0.9]),
    ];
    for (rtol, levels) in cases {
        let level = levels[0];
        let sys = Oscillator { levels };
        let mut solver = Radau5::<2>::new(SolverConfig {
            h_max: 10.0,
            ..config(rtol, rtol)
        });
        let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
        let outcome = solver.integrate(&sys, &mut t, &mut y, 3.0);
        assert_eq!(outcome, Ok(Outcome::Event { index: 0 }));
        let g = y[0] - level;
        let tol = solver.config().event_tol;
        assert!(
            g <= 0.0 && g > -1.5 * tol * t.sin(),
            "rtol {rtol}: g = {g:e}"
        );
        assert!((t - level.acos()).abs() < 1e-3, "rtol {rtol}: t = {t}");
    }
}

#[test]
fn of_two_events_in_one_step_the_earliest_is_reported() {
    // Roots 1.2e-4 s apart, so inside one step; the earlier has the higher index.
    let sys = Oscillator {
        levels: &[0.5, 0.5001],
    };
    let mut solver = Radau5::<2>::new(config(1e-8, 1e-10));
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 2.0),
        Ok(Outcome::Event { index: 1 })
    );
    assert!((t - 0.5001f64.acos()).abs() < 1e-8, "t = {t}");
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 2.0),
        Ok(Outcome::Event { index: 0 })
    );
    assert!((t - PI / 3.0).abs() < 1e-8, "t = {t}");
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 2.0),
        Ok(Outcome::Reached)
    );
}

#[test]
fn event_function_starting_at_zero_does_not_trigger() {
    // y0 − 1 is 0 at t = 0 and negative afterwards.
    let sys = Oscillator { levels: &[1.0] };
    let mut solver = Radau5::<2>::new(SolverConfig::default());
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    assert_eq!(
        solver.integrate(&sys, &mut t, &mut y, 1.0),
        Ok(Outcome::Reached)
    );
}

#[test]
fn event_at_an_interval_end_is_reported_there() {
    // cos has its root at π/2: integrate in intervals whose end is that root's bracket.
    let sys = Oscillator { levels: &[0.0] };
    let mut solver = Radau5::<2>::new(config(1e-10, 1e-12));
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    let mut events = 0;
    let mut k = 0u32;
    while t < 2.0 {
        let t_end = (f64::from(k + 1) * 0.01).min(2.0);
        match solver.integrate(&sys, &mut t, &mut y, t_end).unwrap() {
            Outcome::Reached => k += 1,
            Outcome::Event { index } => {
                assert_eq!(index, 0);
                assert!((t - PI / 2.0).abs() <= 1e-9, "t = {t}");
                events += 1;
            }
        }
    }
    assert_eq!(events, 1);
}

// --- Reproducibility and snapshots ----------------------------------------

fn run_chain(solver: &mut Radau5<4>, t: &mut f64, y: &mut Vector4<f64>, from: u32, to: u32) {
    for k in from..to {
        solver
            .integrate(&Chain4, t, y, f64::from(k + 1) * 1e-3)
            .unwrap();
    }
}

fn bits<const N: usize>(y: &SVector<f64, N>) -> Vec<u64> {
    y.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn identical_runs_are_bit_identical() {
    let run = || {
        let mut s = Radau5::<4>::new(SolverConfig::default());
        let (mut t, mut y) = (0.0, Vector4::zeros());
        run_chain(&mut s, &mut t, &mut y, 0, 500);
        let vdp = VanDerPol { mu: 1000.0 };
        let mut v = Radau5::<2>::new(config(1e-6, 1e-6));
        let (mut tv, mut yv) = (0.0, Vector2::new(2.0, 0.0));
        v.integrate(&vdp, &mut tv, &mut yv, 1000.0).unwrap();
        (bits(&y), s.stats(), bits(&yv), v.stats())
    };
    assert_eq!(run(), run());
}

#[test]
fn clone_mid_run_continues_bit_identically() {
    let mut a = Radau5::<4>::new(SolverConfig::default());
    let (mut t, mut y) = (0.0, Vector4::zeros());
    run_chain(&mut a, &mut t, &mut y, 0, 300);
    let mut b = a;
    let (mut tb, mut yb) = (t, y);
    run_chain(&mut a, &mut t, &mut y, 300, 600);
    run_chain(&mut b, &mut tb, &mut yb, 300, 600);
    assert_eq!(bits(&y), bits(&yb));
    assert_eq!(a, b);
}

#[test]
fn serde_round_trip_mid_run_continues_bit_identically() {
    let sys = Oscillator { levels: &[0.0] };
    let mut a = Radau5::<2>::new(config(1e-9, 1e-12));
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    for k in 1..=37 {
        let _ = a
            .integrate(&sys, &mut t, &mut y, f64::from(k) * 0.0123)
            .unwrap();
    }
    let json = serde_json::to_string(&a.checkpoint()).unwrap();
    let mut b = Radau5::<2>::restore(&serde_json::from_str(&json).unwrap()).unwrap();
    assert_eq!(a, b);
    let (mut tb, mut yb) = (t, y);
    for k in 38..=500 {
        let end = f64::from(k) * 0.0123;
        let ra = a.integrate(&sys, &mut t, &mut y, end);
        let rb = b.integrate(&sys, &mut tb, &mut yb, end);
        assert_eq!(ra, rb);
        assert_eq!((t.to_bits(), bits(&y)), (tb.to_bits(), bits(&yb)));
    }
    assert_eq!(a, b);
}

#[test]
fn restart_forgets_history_but_its_first_step_and_stays_accurate() {
    let sys = StiffLinear {
        analytic_jacobian: false,
    };
    let mut solver = Radau5::<2>::new(config(1e-8, 1e-10));
    let (mut t, mut y) = (0.0, Vector2::new(2.0, 0.0));
    solver.integrate(&sys, &mut t, &mut y, 1.0).unwrap();
    let before = solver.stats();
    solver.restart();
    solver.integrate(&sys, &mut t, &mut y, 2.0).unwrap();
    let after = solver.stats();
    assert!(after.jacobian_evals > before.jacobian_evals);
    assert!(after.lu_decompositions > before.lu_decompositions);
    assert!(rel_err(&y, &StiffLinear::exact(2.0)) < 1e-7);

    // A restart keeps one thing, the step size the first step after the
    // previous restart proposed, as its first guess (a fresh solver guesses
    // from f): the results differ within the tolerance.
    let mut fresh = Radau5::<2>::new(config(1e-8, 1e-10));
    let (mut tf, mut yf) = (t, y);
    solver.restart();
    solver.integrate(&sys, &mut t, &mut y, 3.0).unwrap();
    fresh.integrate(&sys, &mut tf, &mut yf, 3.0).unwrap();
    assert!(rel_err(&y, &StiffLinear::exact(3.0)) < 1e-7);
    assert!(rel_err(&yf, &StiffLinear::exact(3.0)) < 1e-7);
}

/// y' = −k·(y − u): relaxation towards an input `u` a master sets.
struct Relax {
    k: f64,
    input: Cell<f64>,
}
impl OdeSystem<1> for Relax {
    fn rhs(&self, _t: f64, y: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(-self.k * (y[0] - self.input.get()))
    }
}

#[test]
fn restarts_at_alike_input_steps_start_with_the_last_first_step() {
    // A building master: the input moves a little every 60 s, the solver
    // restarts each time, the state relaxes with τ = 6 s. Starting each
    // restart from the last restart's first step (not from f, which sees
    // no transient coming and guesses far too long a step) saves the
    // rejected attempts, at the same accuracy.
    let sys = Relax {
        k: 1.0 / 6.0,
        input: Cell::new(0.0),
    };
    let mut kept = Radau5::<1>::new(config(1e-8, 1e-8));
    let (mut t, mut y) = (0.0, Vector1::new(0.0));
    let (mut fresh_attempts, mut fresh_rejected, mut fresh_y) = (0, 0, Vector1::new(0.0));
    let mut exact = 0.0;
    for k in 1..=100 {
        let (t0, level) = (t, 0.01 * f64::from(k));
        sys.input.set(level);
        kept.restart();
        kept.integrate(&sys, &mut t, &mut y, 60.0 * f64::from(k))
            .unwrap();
        // What a restart did before: forget everything.
        let mut fresh = Radau5::<1>::new(config(1e-8, 1e-8));
        let mut tf = t0;
        fresh.integrate(&sys, &mut tf, &mut fresh_y, t).unwrap();
        fresh_attempts += fresh.stats().steps + fresh.stats().rejected;
        fresh_rejected += fresh.stats().rejected;
        exact = level + (exact - level) * (-(t - t0) / 6.0).exp();
    }
    let s = kept.stats();
    println!(
        "attempts: first step kept {} ({} rejected), fresh at every restart {fresh_attempts} \
         ({fresh_rejected} rejected)",
        s.steps + s.rejected,
        s.rejected
    );
    assert!(s.steps + s.rejected < fresh_attempts);
    assert!(s.rejected < fresh_rejected);
    assert!((y[0] - exact).abs() < 1e-7, "{} vs {exact}", y[0]);
    assert!(
        (fresh_y[0] - exact).abs() < 1e-7,
        "{} vs {exact}",
        fresh_y[0]
    );
}

#[test]
fn input_jump_with_restart_is_handled() {
    // A piecewise-constant input switched between calls, as a co-simulation master does.
    struct Driven {
        u: Cell<f64>,
    }
    impl OdeSystem<1> for Driven {
        fn rhs(&self, _t: f64, y: &Vector1<f64>) -> Vector1<f64> {
            Vector1::new(-50.0 * (y[0] - self.u.get()))
        }
    }
    let sys = Driven { u: Cell::new(0.0) };
    let mut solver = Radau5::<1>::new(config(1e-9, 1e-12));
    let (mut t, mut y) = (0.0, Vector1::new(1.0));
    solver.integrate(&sys, &mut t, &mut y, 0.5).unwrap();
    sys.u.set(2.0);
    solver.restart();
    solver.integrate(&sys, &mut t, &mut y, 1.0).unwrap();
    let y05 = (-25.0f64).exp();
    let exact = 2.0 + (y05 - 2.0) * (-25.0f64).exp();
    assert!((y[0] - exact).abs() < 1e-8, "{} vs {exact}", y[0]);
}

#[test]
fn changing_config_applies_and_restarts() {
    let mut solver = Radau5::<1>::new(SolverConfig::default());
    let c = config(1e-4, 1e-6);
    solver.set_config(c);
    assert_eq!(solver.config(), &c);
    let (mut t, mut y) = (0.0, Vector1::new(1.0));
    solver
        .integrate(&Decay { k: 1.0 }, &mut t, &mut y, 1.0)
        .unwrap();
    assert!((y[0] - (-1.0f64).exp()).abs() < 1e-4);
}

// --- Failures never panic -------------------------------------------------

#[test]
fn nan_right_hand_side_is_reported() {
    let mut solver = Radau5::<1>::new(SolverConfig::default());
    let (mut t, mut y) = (0.0, Vector1::new(1.0));
    let always = NanAfter { nan_after: -1.0 };
    assert_eq!(
        solver.integrate(&always, &mut t, &mut y, 1.0),
        Err(SolverError::NonFinite { t: 0.0 })
    );

    let later = NanAfter { nan_after: 0.5 };
    let mut solver = Radau5::<1>::new(SolverConfig::default());
    match solver.integrate(&later, &mut t, &mut y, 1.0) {
        Err(SolverError::NonFinite { t: at }) => assert!(at <= 0.5 && at > 0.49, "{at}"),
        other => panic!("{other:?}"),
    }
    assert!(t <= 0.5 && y[0].is_finite());
}

#[test]
fn blow_up_ends_in_an_error_not_a_hang() {
    // y' = y², y(0) = 1 explodes at t = 1.
    struct BlowUp;
    impl OdeSystem<1> for BlowUp {
        fn rhs(&self, _t: f64, y: &Vector1<f64>) -> Vector1<f64> {
            Vector1::new(y[0] * y[0])
        }
    }
    let mut solver = Radau5::<1>::new(SolverConfig::default());
    let (mut t, mut y) = (0.0, Vector1::new(1.0));
    let r = solver.integrate(&BlowUp, &mut t, &mut y, 2.0);
    assert!(r.is_err(), "{r:?}");
    assert!(t < 1.001, "{t}");
}

#[test]
fn step_budget_is_enforced() {
    let mut solver = Radau5::<2>::new(SolverConfig {
        max_steps: 20,
        ..config(1e-10, 1e-12)
    });
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    let r = solver.integrate(&Oscillator { levels: &[] }, &mut t, &mut y, 100.0);
    assert!(matches!(r, Err(SolverError::TooManySteps { .. })), "{r:?}");
    assert!(t > 0.0 && t < 100.0);
}

#[test]
fn singular_iteration_matrix_is_survived() {
    // J = U1/h·I for a particular h cannot be hit exactly; a zero Jacobian
    // and a constant rhs exercise the degenerate-but-valid path.
    struct Constant;
    impl OdeSystem<3> for Constant {
        fn rhs(&self, _t: f64, _y: &SVector<f64, 3>) -> SVector<f64, 3> {
            SVector::<f64, 3>::new(1.0, -2.0, 0.5)
        }
        fn jacobian(&self, _t: f64, _y: &SVector<f64, 3>) -> Option<SMatrix<f64, 3, 3>> {
            Some(SMatrix::zeros())
        }
    }
    let mut solver = Radau5::<3>::new(SolverConfig::default());
    let (mut t, mut y) = (0.0, SVector::<f64, 3>::zeros());
    solver.integrate(&Constant, &mut t, &mut y, 10.0).unwrap();
    assert!((y - SVector::<f64, 3>::new(10.0, -20.0, 5.0)).norm() < 1e-9);
}

/// y' = 1 (so y = t); g = w² − (y − 5)² is positive only on (5 − w, 5 + w):
/// a switching function that crosses zero twice, close together.
struct Bump {
    half_width: f64,
}
impl OdeSystem<1> for Bump {
    fn rhs(&self, _t: f64, _y: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(1.0)
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&self, _t: f64, y: &Vector1<f64>, g: &mut [f64; MAX_EVENTS]) {
        g[0] = self.half_width.powi(2) - (y[0] - 5.0).powi(2);
    }
}

#[test]
fn a_long_step_does_not_step_over_a_double_crossing() {
    // y' = 1 is integrated exactly, so the error test lets the step grow
    // eightfold every time: only the event horizon stops it from jumping
    // over the bump on the way to 1e6.
    for w in [0.5, 0.1, 1e-3] {
        let mut solver = Radau5::<1>::new(config(1e-6, 1e-6));
        let (mut t, mut y) = (0.0, Vector1::new(0.0));
        let r = solver.integrate(&Bump { half_width: w }, &mut t, &mut y, 1e6);
        assert_eq!(r, Ok(Outcome::Event { index: 0 }), "w = {w}");
        assert!((t - (5.0 - w)).abs() < 1e-8, "w = {w}: t = {t}");
        let steps = solver.stats().steps;
        assert!(steps < 200, "w = {w}: {steps} steps");
        // Past the bump the step grows again: the rest takes few steps.
        let r = solver.integrate(&Bump { half_width: w }, &mut t, &mut y, 1e6);
        assert_eq!(r, Ok(Outcome::Event { index: 0 }), "w = {w}: the way out");
        assert!((t - (5.0 + w)).abs() < 1e-8, "w = {w}: t = {t}");
        let r = solver.integrate(&Bump { half_width: w }, &mut t, &mut y, 1e6);
        assert_eq!((r, t), (Ok(Outcome::Reached), 1e6));
        assert!(solver.stats().steps - steps < 300, "{:?}", solver.stats());
    }
}

#[test]
fn a_long_interval_at_rest_takes_a_few_dozen_steps() {
    // No fixed largest step: 1e7 s of a decay whose event never fires.
    let mut solver = Radau5::<1>::new(config(1e-8, 1e-10));
    let (mut t, mut y) = (0.0, Vector1::new(1.0));
    let r = solver.integrate(&Decay { k: 0.2 }, &mut t, &mut y, 1e7);
    assert_eq!((r, t), (Ok(Outcome::Reached), 1e7));
    assert!(y[0].abs() < 1e-12, "{y}");
    assert!(solver.stats().steps < 200, "{:?}", solver.stats());
}

// --- Integrating ahead ------------------------------------------------------

/// `n` requests `dt` apart through `integrate_ahead`; every outcome.
fn serve_grid<S: OdeSystem<2>>(
    solver: &mut Radau5<2>,
    sys: &S,
    (t, y): (&mut f64, &mut Vector2<f64>),
    dt: f64,
    n: u32,
) -> Vec<Outcome> {
    let t0 = *t;
    (1..=n)
        .map(|k| {
            let end = t0 + f64::from(k) * dt;
            let mut out = solver.integrate_ahead(sys, t, y, end).unwrap();
            while out != Outcome::Reached {
                out = solver.integrate_ahead(sys, t, y, end).unwrap();
            }
            assert_eq!(*t, end, "lands on the request");
            out
        })
        .collect()
}

#[test]
fn ahead_serves_short_intervals_from_few_steps_as_accurately_as_landing() {
    let sys = Oscillator { levels: &[] };
    let mut ahead = Radau5::<2>::new(config(1e-8, 1e-10));
    let mut landing = ahead;
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    let (mut tl, mut yl) = (t, y);
    let (mut worst, mut worst_landing) = (0.0f64, 0.0f64);
    for k in 1..=10_000 {
        let end = f64::from(k) * 1e-3;
        assert_eq!(
            ahead.integrate_ahead(&sys, &mut t, &mut y, end),
            Ok(Outcome::Reached)
        );
        assert_eq!(
            landing.integrate(&sys, &mut tl, &mut yl, end),
            Ok(Outcome::Reached)
        );
        let exact = Vector2::new(end.cos(), -end.sin());
        worst = worst.max((y - exact).norm());
        worst_landing = worst_landing.max((yl - exact).norm());
    }
    let (steps, landed) = (ahead.stats().steps, landing.stats().steps);
    assert!(
        steps * 20 < landed,
        "{steps} steps ahead vs {landed} landing"
    );
    assert!(
        worst < 1e-7,
        "served points off by {worst} (landing: {worst_landing})"
    );
}

#[test]
fn ahead_reports_an_event_once_a_request_reaches_it() {
    let sys = Oscillator { levels: &[0.0] };
    let mut solver = Radau5::<2>::new(config(1e-10, 1e-12));
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    let mut event_at = None;
    for k in 1..=2000 {
        let end = f64::from(k) * 1e-3;
        match solver.integrate_ahead(&sys, &mut t, &mut y, end).unwrap() {
            Outcome::Reached => assert_eq!(t, end),
            Outcome::Event { index } => {
                assert_eq!(index, 0);
                assert!(event_at.is_none(), "one crossing");
                assert!(
                    t <= end && t > end - 1e-3,
                    "reported by the request passing it"
                );
                event_at = Some(t);
                assert_eq!(
                    solver.integrate_ahead(&sys, &mut t, &mut y, end),
                    Ok(Outcome::Reached)
                );
            }
        }
    }
    let te = event_at.expect("the crossing at pi/2");
    assert!(
        (te - PI / 2.0).abs() <= 1e-9 && te >= PI / 2.0 - 1e-12,
        "t = {te}"
    );
}

#[test]
fn ahead_falls_back_to_landing_where_a_step_past_the_request_fails() {
    // f is NaN from t = 1 on: a step past 1 fails, landing short of it does not.
    let sys = NanAfter { nan_after: 1.0 };
    let mut solver = Radau5::<1>::new(config(1e-8, 1e-10));
    let (mut t, mut y) = (0.0, Vector1::new(1.0));
    for end in (1..=99).map(|k| f64::from(k) * 0.01).chain([0.999_999]) {
        assert_eq!(
            solver.integrate_ahead(&sys, &mut t, &mut y, end),
            Ok(Outcome::Reached)
        );
        assert_eq!(t, end);
        assert!((y[0] - (-end).exp()).abs() < 1e-7, "t = {end}: {}", y[0]);
    }
}

#[test]
fn a_served_point_can_be_redone_as_a_step_from_its_step_start() {
    let sys = Oscillator { levels: &[] };
    let mut solver = Radau5::<2>::new(config(1e-8, 1e-10));
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    serve_grid(&mut solver, &sys, (&mut t, &mut y), 1e-3, 1234);
    let (t0, y0) = solver
        .served_from(t, &y)
        .expect("served from inside a step");
    assert!(t0 < t);
    assert_eq!(
        solver.served_from(t, &(y * 2.0)),
        None,
        "only the point served"
    );
    let (mut tr, mut yr) = (t0, y0);
    assert_eq!(
        solver.integrate(&sys, &mut tr, &mut yr, t),
        Ok(Outcome::Reached)
    );
    assert_eq!(tr, t);
    assert!((yr - y).norm() < 1e-7, "{yr} vs served {y}");
    assert_eq!(
        solver.served_from(t, &y),
        None,
        "integrate ends the segment"
    );
}

#[test]
fn serde_round_trip_inside_a_step_ahead_continues_bit_identically() {
    let sys = Oscillator { levels: &[0.0] };
    let mut a = Radau5::<2>::new(config(1e-9, 1e-12));
    let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
    serve_grid(&mut a, &sys, (&mut t, &mut y), 1e-3, 777);
    assert!(a.served_from(t, &y).is_some(), "inside a step");
    let json = serde_json::to_string(&a.checkpoint()).unwrap();
    let mut b = Radau5::<2>::restore(&serde_json::from_str(&json).unwrap()).unwrap();
    assert_eq!(a, b);
    let (mut tb, mut yb) = (t, y);
    let ra = serve_grid(&mut a, &sys, (&mut t, &mut y), 1e-3, 3000);
    let rb = serve_grid(&mut b, &sys, (&mut tb, &mut yb), 1e-3, 3000);
    assert_eq!(ra, rb);
    assert_eq!((t.to_bits(), bits(&y)), (tb.to_bits(), bits(&yb)));
    assert_eq!(a, b);
}

#[test]
fn declared_quadratures_save_jacobian_evaluations_and_change_no_bit() {
    let run = |declared| {
        let mut s = Radau5::<4>::new(config(1e-6, 1e-6));
        let (mut t, mut y) = (0.0, Vector4::new(2.0, 0.0, 0.0, 0.0));
        s.integrate(
            &VanDerPolWithQuadratures { declared },
            &mut t,
            &mut y,
            1000.0,
        )
        .unwrap();
        (bits(&y), s.stats())
    };
    let ((plain, plain_stats), (declared, declared_stats)) = (run(false), run(true));
    assert_eq!(
        plain, declared,
        "the quadratures' Jacobian columns are zero either way"
    );
    assert_eq!(plain_stats.steps, declared_stats.steps);
    assert!(plain_stats.jacobian_evals > 10, "{plain_stats:?}");
    // Two of the four difference columns are skipped at every Jacobian.
    assert_eq!(
        plain_stats.rhs_evals - declared_stats.rhs_evals,
        2 * plain_stats.jacobian_evals,
        "{plain_stats:?} vs {declared_stats:?}"
    );
    // ∫x·x' dt = (x(t)² − x(0)²)/2: the quadrature is still integrated.
    let x = f64::from_bits(declared[0]);
    let integral = f64::from_bits(declared[3]);
    assert!(
        (integral - (x * x - 4.0) / 2.0).abs() < 1e-4,
        "{integral} vs {}",
        (x * x - 4.0) / 2.0
    );
}
