//! The solver's checkpoint: what a copy needs to continue bit-identically
//! (step-size history, Jacobian and LU factors, the collocation polynomial,
//! the step served ahead, the counters), declared once as plain data. A
//! caller serializes this, never [`Radau5`] itself, so a field the solver
//! adds for itself (a cache, a memo) changes no stored form; a field added
//! here does, and its owner's format version must say so.

use super::dense::Collocation;
use super::radau5::Radau5;
use super::segment::Ahead;
use super::tolerances::Derived;
use crate::system::{SolverConfig, Stats};
use nalgebra::{Complex, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// A [`Radau5`]'s state as data: [`Radau5::checkpoint`] takes one,
/// [`Radau5::restore`] continues from it bit for bit. Opaque: only the
/// solver reads its fields; serde writes them in this order.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint<const N: usize> {
    config: SolverConfig,
    /// Derivable from `config`; kept so that format-5 states (0.2.0's) read
    /// unchanged, and checked against it on restore.
    derived: Derived,
    h_cand: f64,
    first: bool,
    reject: bool,
    h_acc: f64,
    err_acc: f64,
    faccon: f64,
    jac: SMatrix<f64, N, N>,
    jac_ok: bool,
    e1: SMatrix<f64, N, N>,
    e1_piv: SVector<usize, N>,
    e2: SMatrix<Complex<f64>, N, N>,
    e2_piv: SVector<usize, N>,
    lu_h: f64,
    lu_ok: bool,
    poly: Collocation<N>,
    poly_ok: bool,
    end_t: f64,
    end_y: SVector<f64, N>,
    stats: Stats,
    ahead: Option<Ahead<N>>,
    h_restart: f64,
}

impl<const N: usize> Radau5<N> {
    /// The solver's state as a [`Checkpoint`].
    pub fn checkpoint(&self) -> Checkpoint<N> {
        Checkpoint {
            config: self.config,
            derived: self.derived,
            h_cand: self.h_cand,
            first: self.first,
            reject: self.reject,
            h_acc: self.h_acc,
            err_acc: self.err_acc,
            faccon: self.contraction,
            jac: self.jac,
            jac_ok: self.jac_ok,
            e1: self.e1,
            e1_piv: self.e1_piv,
            e2: self.e2,
            e2_piv: self.e2_piv,
            lu_h: self.lu_h,
            lu_ok: self.lu_ok,
            poly: self.poly,
            poly_ok: self.poly_ok,
            end_t: self.end_t,
            end_y: self.end_y,
            stats: self.stats,
            ahead: self.ahead,
            h_restart: self.h_restart,
        }
    }

    /// The solver a [`Checkpoint`] was taken of; refused when its derived
    /// constants are not its settings' (a checkpoint read from bytes may be
    /// anything; the caller checks the settings it allows).
    pub fn restore(c: &Checkpoint<N>) -> Result<Self, InvalidCheckpoint> {
        if Derived::new(&c.config) != c.derived {
            return Err(InvalidCheckpoint(
                "its derived tolerances are not those of its settings",
            ));
        }
        let mut s = Self::new(c.config);
        s.h_cand = c.h_cand;
        s.first = c.first;
        s.reject = c.reject;
        s.h_acc = c.h_acc;
        s.err_acc = c.err_acc;
        s.contraction = c.faccon;
        s.jac = c.jac;
        s.jac_ok = c.jac_ok;
        s.e1 = c.e1;
        s.e1_piv = c.e1_piv;
        s.e2 = c.e2;
        s.e2_piv = c.e2_piv;
        s.lu_h = c.lu_h;
        s.lu_ok = c.lu_ok;
        s.poly = c.poly;
        s.poly_ok = c.poly_ok;
        s.end_t = c.end_t;
        s.end_y = c.end_y;
        s.stats = c.stats;
        s.ahead = c.ahead;
        s.h_restart = c.h_restart;
        Ok(s)
    }
}

/// Why [`Radau5::restore`] refused a checkpoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InvalidCheckpoint(pub &'static str);

impl std::fmt::Display for InvalidCheckpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "not a checkpoint of this solver: {}", self.0)
    }
}

impl std::error::Error for InvalidCheckpoint {}
