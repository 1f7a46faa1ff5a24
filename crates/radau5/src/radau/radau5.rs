//! The solver's state and its public settings and counters; the step lives
//! in `step` and the files it calls.

use super::dense::Collocation;
use super::memo::EndMemo;
use super::segment::{bits_equal, Ahead};
use super::tolerances::Derived;
use crate::system::{OdeSystem, SolverConfig, SolverError, Stats, MAX_EVENTS};
use nalgebra::{Complex, SMatrix, SVector};

/// A 3-stage Radau IIA (order 5) integrator for stiff systems of size `N`.
///
/// Keeps its step size, Jacobian and LU factors between [`integrate`] calls,
/// so integrating many short equal intervals is cheap. A copy continues
/// bit-identically, and so does one restored from its [`Checkpoint`] (the
/// serializable form, with exact float formatting).
///
/// Tolerances are transformed as in RADAU5 (`0.1·rtol^(2/3)` on the embedded
/// error estimate), so the achieved accuracy is of the order of `rtol`.
///
/// If `integrate` is called with a `(t, y)` other than where the previous call
/// left off, the solver drops only its Newton predictor; call [`restart`] after
/// input jumps or discrete-state switches of the system.
///
/// [`integrate`]: Radau5::integrate
/// [`restart`]: Radau5::restart
/// [`Checkpoint`]: super::Checkpoint
// Copy: an FMU step backs up the whole actuator, in one memcpy. What is
// serialized is the Checkpoint (checkpoint.rs), not these fields.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radau5<const N: usize> {
    pub(super) config: SolverConfig,
    pub(super) derived: Derived,
    /// Step size the controller wants next; 0 = unknown (guess it).
    pub(super) h_cand: f64,
    /// No step accepted since the last restart.
    pub(super) first: bool,
    /// The previous attempt was rejected (limits the next growth).
    pub(super) reject: bool,
    /// Last accepted step and its error, for Gustafsson's controller (h_acc = 0: none).
    pub(super) h_acc: f64,
    pub(super) err_acc: f64,
    /// Newton contraction estimate θ/(1−θ), carried across steps (RADAU5's
    /// `FACCON`).
    pub(super) contraction: f64,
    pub(super) jac: SMatrix<f64, N, N>,
    /// `jac` may serve the next step (it converged fast enough with it).
    pub(super) jac_ok: bool,
    /// LU factors of `U1/h·I − J` and `(ALPH + i BETA)/h·I − J` for `h = lu_h`.
    pub(super) e1: SMatrix<f64, N, N>,
    pub(super) e1_piv: SVector<usize, N>,
    pub(super) e2: SMatrix<Complex<f64>, N, N>,
    pub(super) e2_piv: SVector<usize, N>,
    pub(super) lu_h: f64,
    pub(super) lu_ok: bool,
    pub(super) poly: Collocation<N>,
    /// `poly` ends at `(end_t, end_y)` and may predict the next step.
    pub(super) poly_ok: bool,
    pub(super) end_t: f64,
    pub(super) end_y: SVector<f64, N>,
    pub(super) stats: Stats,
    /// The step past the caller's point that served it (`integrate_ahead`).
    pub(super) ahead: Option<Ahead<N>>,
    /// The step size proposed after the first step accepted since the last
    /// restart (0: none yet): the first guess after the next restart.
    pub(super) h_restart: f64,
    /// `f` and `g` at `(end_t, end_y)`, if the last call landed there (not
    /// in the checkpoint: a restored solver evaluates them again).
    pub(super) memo: EndMemo<N>,
}

impl<const N: usize> Radau5<N> {
    /// A solver with the given settings and no history.
    pub fn new(config: SolverConfig) -> Self {
        Self {
            config,
            derived: Derived::new(&config),
            h_cand: 0.0,
            first: true,
            reject: false,
            h_acc: 0.0,
            err_acc: 0.0,
            contraction: 1.0,
            jac: SMatrix::zeros(),
            jac_ok: false,
            e1: SMatrix::zeros(),
            e1_piv: SVector::zeros(),
            e2: SMatrix::zeros(),
            e2_piv: SVector::zeros(),
            lu_h: 0.0,
            lu_ok: false,
            poly: Collocation::zeros(),
            poly_ok: false,
            end_t: 0.0,
            end_y: SVector::zeros(),
            stats: Stats::default(),
            ahead: None,
            h_restart: 0.0,
            memo: EndMemo::default(),
        }
    }

    /// The settings in use.
    pub fn config(&self) -> &SolverConfig {
        &self.config
    }

    /// Replaces the settings and [`restart`](Self::restart)s.
    pub fn set_config(&mut self, config: SolverConfig) {
        self.config = config;
        self.derived = Derived::new(&config);
        self.h_restart = 0.0;
        self.restart();
    }

    /// Forget step-size history and cached Jacobian/LU: call after an input
    /// jump or a switch of the system's discrete state. Counters are kept,
    /// and so is the step size the first step after the previous restart
    /// proposed: it is the first guess now (a master that changes an input
    /// at every step restarts alike every time; the guess it replaces,
    /// `initial_step`, missed such a transient by 10–100×, two rejected
    /// steps a call).
    pub fn restart(&mut self) {
        self.h_cand = self.h_restart;
        self.first = true;
        self.reject = false;
        self.h_acc = 0.0;
        self.err_acc = 0.0;
        self.contraction = 1.0;
        self.jac_ok = false;
        self.lu_ok = false;
        self.poly_ok = false;
        self.ahead = None;
        self.memo.forget();
    }

    /// The predictor extrapolates the previous step: it stays valid only
    /// for a call that continues bit for bit where that step ended.
    pub(super) fn keep_predictor_only_at(&mut self, t: f64, y: &SVector<f64, N>) {
        if self.poly_ok && (t.to_bits() != self.end_t.to_bits() || !bits_equal(y, &self.end_y)) {
            self.poly_ok = false;
        }
    }

    /// The solver's end point is `(t, y)` (the next call starts there).
    pub(super) fn end_at(&mut self, t: f64, y: &SVector<f64, N>) {
        self.end_t = t;
        self.end_y = *y;
    }

    /// Counters since creation.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// `f(t, y)`, counted and checked.
    #[inline]
    pub(super) fn eval<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: f64,
        y: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SolverError> {
        self.stats.rhs_evals += 1;
        finite(sys.rhs(t, y), t)
    }

    /// `f(t, y)` and the event values into `g`, from one evaluation where
    /// the system shares it; counted as one `f`, `f` checked.
    #[inline]
    pub(super) fn eval_with_events<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t: f64,
        y: &SVector<f64, N>,
        g: &mut [f64; MAX_EVENTS],
    ) -> Result<SVector<f64, N>, SolverError> {
        self.stats.rhs_evals += 1;
        finite(sys.rhs_and_events(t, y, g), t)
    }
}

/// `f` if every component is finite.
#[inline]
pub(super) fn finite<const N: usize>(
    f: SVector<f64, N>,
    t: f64,
) -> Result<SVector<f64, N>, SolverError> {
    if f.iter().all(|v| v.is_finite()) {
        Ok(f)
    } else {
        Err(SolverError::NonFinite { t })
    }
}
