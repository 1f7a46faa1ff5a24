//! The Nth-level hierarchical actuator study (paper: "Introducing the Nth
//! level hierarchical actuator", Fig. 7): peak force and stroke for
//! N = 1…5 under the study's three constraints.
//!
//! 1. The same active wire at every N: Π n_i · l_1 = 1 m, so l_1 = 1 m / Π n_i.
//!    For N = 1 that is 83.33 mm rather than Table 1's 83 mm (12 × 83 mm =
//!    0.996 m): the study says 1 m, so 1 m it is at every N, N = 1 included.
//! 2. The same current: all wires are in series, so the same total length at
//!    the same voltage is the same resistance and current.
//! 3. The same pre-stress in every wire: σ₀ = K_x x0 / (A Π n_i cos α_i) is
//!    held at the level-1 actuator's value by scaling the spring's
//!    pre-displacement x0 with Π_{k≥2} n_k cos α_k.
//!
//! The paper's branch table (Fig. 7d) is not in its text. The default here
//! keeps Table 1's level 1 (n_1 = 12 at 40°) and makes every upper level a
//! bipennate pair (n_k = 2 at 40°) whose branch is as long as the level
//! below projects on its line of action (l_k = l_{k−1} cos α_{k−1}, as
//! [`sma_model::params::Level::default_for`]). Every choice is an
//! option of `sma-actuator hierarchy`.
//!
//! The peaks are maxima over both cycles of the paper's protocol; the
//! second cycle starts warm and peaks higher than the first.

use super::evaluate::{evaluate, Evaluation};
use sma_model::params::{Level, MAX_LEVELS};
use sma_model::protocol::Protocol;
use sma_model::Parameters;
use std::f64::consts::PI;

/// The paper's N = 1 figures: peak force (N) and stroke (m).
pub const PAPER_N1: (f64, f64) = (150.0, 277e-6);
/// The paper's N = 5 figures: peak force (N) and stroke (m).
pub const PAPER_N5: (f64, f64) = (2.58e3, 2e-6);

/// The study's geometry: what every N shares and what each level adds.
#[derive(Clone, Debug, PartialEq)]
pub struct HierarchyStudy {
    /// Everything not set below (material, spring, heat): Table 1 by default.
    pub base: Parameters,
    /// Active wire in series, the same at every N (m).
    pub total_wire_length: f64,
    /// n_1 and α_1 (rad) of level 1, the wires.
    pub level1: (u32, f64),
    /// (n_k, α_k in rad) of levels 2..=5.
    pub upper: [(u32, f64); MAX_LEVELS - 1],
}

impl Default for HierarchyStudy {
    /// The documented default: Table 1's level 1, bipennate pairs at 40° above.
    fn default() -> Self {
        let base = Parameters::table1();
        Self {
            base,
            total_wire_length: 1.0,
            level1: (base.branches, base.pennation_angle),
            upper: [(2, 40.0 * PI / 180.0); MAX_LEVELS - 1],
        }
    }
}

impl HierarchyStudy {
    /// The parameters of the N-level actuator under the study's constraints.
    pub fn parameters(&self, levels: u32) -> Parameters {
        let mut p = self.base;
        p.hierarchy_levels = levels;
        (p.branches, p.pennation_angle) = self.level1;
        // Every level is filled (unused ones are ignored by the model) so
        // that the chain of branch lengths does not depend on N.
        for (slot, &(branches, pennation_angle)) in p.levels.iter_mut().zip(&self.upper) {
            *slot = Level {
                branches,
                pennation_angle,
                branch_length: 0.0,
            };
        }
        p.wire_length = self.total_wire_length / p.wire_count();
        chain_branch_lengths(&mut p);
        p.spring_predisplacement = self.base.spring_predisplacement * upper_force_factor(&p);
        p
    }
}

/// Π_{k=2..N} n_k cos α_k: the x0 scale that keeps K_x x0 / (A Π n_i cos α_i)
/// at the N = 1 actuator's value. Exactly 1.0 for N = 1 (an empty product),
/// so the N = 1 actuator keeps the base x0 bit for bit.
fn upper_force_factor(p: &Parameters) -> f64 {
    p.upper_levels().iter().fold(1.0, |acc, l| {
        acc * f64::from(l.branches) * l.pennation_angle.cos()
    })
}

/// l_k = l_{k−1} cos α_{k−1}: a branch of level k is as long as the level
/// below it projects on its own line of action.
fn chain_branch_lengths(p: &mut Parameters) {
    let mut below = (p.wire_length, p.pennation_angle);
    for level in p.levels.iter_mut() {
        level.branch_length = below.0 * below.1.cos();
        below = (level.branch_length, level.pennation_angle);
    }
}

/// One row of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct HierarchyRow {
    /// N.
    pub levels: u32,
    /// The parameters run.
    pub params: Parameters,
    /// Peaks (over both cycles of the protocol) and status.
    pub evaluation: Evaluation,
}

/// Runs N = 1..=max_levels under `protocol` (the paper's by default).
pub fn run_study(
    study: &HierarchyStudy,
    protocol: &Protocol,
    max_levels: u32,
    rtol: f64,
) -> Vec<HierarchyRow> {
    (1..=max_levels)
        .map(|levels| {
            let params = study.parameters(levels);
            HierarchyRow {
                levels,
                params,
                evaluation: evaluate(&params, protocol, rtol),
            }
        })
        .collect()
}
