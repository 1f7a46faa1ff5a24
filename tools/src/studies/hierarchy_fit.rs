//! Identifying the hierarchy's branch table from the paper's two N = 5
//! figures (Fig. 7d, which held the table, is not in the text).
//!
//! The unknowns are the upper levels' branch counts n_2..n_5 and their
//! pennation angle; level 1 stays the study's (n_1 = 12 at 40°), and the
//! study's constraints hold (1 m of wire, same current, same pre-stress).
//! The target is the paper's two ratios of N = 5 to N = 1, which do not
//! depend on how far our N = 1 actuator is from the paper's 150 N:
//!
//! * force ×17.2 (2.58 kN / 150 N: three and three significant figures),
//! * stroke ×0.0072 (2 µm / 277 µm: the 2 µm has one significant figure).
//!
//! The distance is a χ-like sum over the log-ratios, each in units of its
//! printed precision (half a unit of the last printed digit, relative,
//! combined over numerator and denominator):
//! `d² = (ln(r_F/17.2)/u_F)² + (ln(r_x/0.0072)/u_x)²`, u_F ≈ 0.39 %,
//! u_x ≈ 25 %. A stroke off by 25 % therefore weighs as much as a force off
//! by 0.39 %.
//!
//! Physical bounds: every wire at least `min_wire_length` long (1 mm by
//! default, about two wire diameters), and the study's wire budget (the same
//! total wire at every N). The model depends on the upper levels through
//! Π n_k and the angles, not their order (`a_permuted_table_gives_the_same_
//! figures`), so only non-increasing tables n_2 ≥ n_3 ≥ n_4 ≥ n_5 are run.

use super::evaluate::{evaluate, Evaluation};
use super::hierarchy::{HierarchyStudy, PAPER_N1, PAPER_N5};
use rayon::prelude::*;
use sma_model::params::MAX_LEVELS;
use sma_model::protocol::Protocol;

/// Upper levels of the actuator: levels 2..=5.
pub const UPPER: usize = MAX_LEVELS - 1;

/// The paper's force ratio of N = 5 to N = 1 (2.58 kN / 150 N = 17.2).
pub const PAPER_FORCE_RATIO: f64 = PAPER_N5.0 / PAPER_N1.0;
/// The paper's stroke ratio of N = 5 to N = 1 (2 µm / 277 µm ≈ 0.0072).
pub const PAPER_STROKE_RATIO: f64 = PAPER_N5.1 / PAPER_N1.1;

/// Relative precision of a printed figure: half a unit of its last digit.
fn printed(value: f64, unit_of_last_digit: f64) -> f64 {
    0.5 * unit_of_last_digit / value
}

/// Relative uncertainty of the force ratio: 2.58 kN (±5 N) over 150 N (±0.5 N).
pub fn force_ratio_uncertainty() -> f64 {
    printed(2580.0, 10.0).hypot(printed(150.0, 1.0))
}

/// Relative uncertainty of the stroke ratio: 2 µm (±0.5 µm) over 277 µm (±0.5 µm).
pub fn stroke_ratio_uncertainty() -> f64 {
    printed(2.0, 1.0).hypot(printed(277.0, 1.0))
}

/// The stated distance of a pair of ratios (N = 5 over N = 1) to the
/// paper's: log-ratios, each divided by its relative uncertainty.
pub fn distance(force_ratio: f64, stroke_ratio: f64) -> f64 {
    let f = (force_ratio / PAPER_FORCE_RATIO).ln() / force_ratio_uncertainty();
    let x = (stroke_ratio / PAPER_STROKE_RATIO).ln() / stroke_ratio_uncertainty();
    f.hypot(x)
}

/// What the search runs over.
#[derive(Clone, Debug, PartialEq)]
pub struct FitSpace {
    /// Inclusive range of every upper n_k.
    pub branches: (u32, u32),
    /// Upper pennation angles tried (rad), one angle for all upper levels.
    pub angles: Vec<f64>,
    /// Shortest allowed wire (m): l_1 = total wire / (n_1 Π n_k).
    pub min_wire_length: f64,
}

impl Default for FitSpace {
    /// n_k in 2..=6, the study's 40°, wires of at least 1 mm.
    fn default() -> Self {
        Self {
            branches: (2, 6),
            angles: vec![40.0 * (std::f64::consts::PI / 180.0)],
            min_wire_length: 1e-3,
        }
    }
}

/// Every non-increasing table n_2 ≥ … ≥ n_5 in `lo..=hi`, in descending
/// lexicographic order (the order ties are kept in).
pub fn tables(lo: u32, hi: u32) -> Vec<[u32; UPPER]> {
    let mut out = Vec::new();
    let mut t = [0; UPPER];
    fill(&mut t, 0, hi, lo, &mut out);
    out
}

fn fill(t: &mut [u32; UPPER], k: usize, top: u32, lo: u32, out: &mut Vec<[u32; UPPER]>) {
    if k == UPPER {
        out.push(*t);
        return;
    }
    for n in (lo..=top).rev() {
        t[k] = n;
        fill(t, k + 1, n, lo, out);
    }
}

/// One candidate: its upper levels, its N = 5 run and its ratios to N = 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// (n_k, α_k in rad) of levels 2..=5.
    pub upper: [(u32, f64); UPPER],
    /// l_1 (m).
    pub wire_length: f64,
    /// The N = 5 run.
    pub n5: Evaluation,
    /// Peak force and stroke of N = 5 over those of N = 1.
    pub force_ratio: f64,
    pub stroke_ratio: f64,
    /// [`distance`] of the two ratios.
    pub distance: f64,
}

/// The study with these upper levels.
pub fn with_upper(study: &HierarchyStudy, upper: [(u32, f64); UPPER]) -> HierarchyStudy {
    HierarchyStudy {
        upper,
        ..study.clone()
    }
}

/// The candidates of `space` within its bounds, in generation order
/// (angles, then [`tables`]).
pub fn candidates(study: &HierarchyStudy, space: &FitSpace) -> Vec<[(u32, f64); UPPER]> {
    let (lo, hi) = space.branches;
    let mut out = Vec::new();
    for &angle in &space.angles {
        for t in tables(lo, hi) {
            let upper = std::array::from_fn(|k| (t[k], angle));
            let p = with_upper(study, upper).parameters(MAX_LEVELS as u32);
            if p.wire_length >= space.min_wire_length {
                out.push(upper);
            }
        }
    }
    out
}

/// Runs every candidate at N = 5 (on rayon's pool; the result does not
/// depend on the thread count) and ranks them by [`distance`], nearest
/// first; equal distances keep the generation order. Runs that did not end
/// ok are left out. Also returns the N = 1 run the ratios refer to.
pub fn fit(
    study: &HierarchyStudy,
    space: &FitSpace,
    protocol: &Protocol,
    rtol: f64,
) -> (Evaluation, Vec<Candidate>) {
    let n1 = evaluate(&study.parameters(1), protocol, rtol);
    let mut ranked: Vec<Candidate> = candidates(study, space)
        .into_par_iter()
        .map(|upper| candidate(study, upper, &n1, protocol, rtol))
        .filter(|c| c.n5.status.is_ok())
        .collect();
    ranked.sort_by(|a, b| a.distance.total_cmp(&b.distance));
    (n1, ranked)
}

/// One candidate's N = 5 run, its ratios to `n1` and their distance.
pub fn candidate(
    study: &HierarchyStudy,
    upper: [(u32, f64); UPPER],
    n1: &Evaluation,
    protocol: &Protocol,
    rtol: f64,
) -> Candidate {
    let p = with_upper(study, upper).parameters(MAX_LEVELS as u32);
    let n5 = evaluate(&p, protocol, rtol);
    let force_ratio = n5.peaks.force / n1.peaks.force;
    let stroke_ratio = n5.peaks.stroke / n1.peaks.stroke;
    Candidate {
        upper,
        wire_length: p.wire_length,
        n5,
        force_ratio,
        stroke_ratio,
        distance: distance(force_ratio, stroke_ratio),
    }
}
