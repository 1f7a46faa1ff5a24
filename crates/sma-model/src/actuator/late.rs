//! A transformation whose start was found only after the state had passed
//! its whole band (an importer that stepped over the event without locating
//! it): completed at once, consistently, instead of being skipped.
//!
//! Had the start been located at the band's edge, the branch would have run
//! with memory ξ⁻ (the fraction before) while the wire heated (or cooled)
//! through the band, the latent heat slowing it. Found late, the wire sits
//! beyond the band untransformed, with the latent heat never absorbed (or
//! released). The completion is the adiabatic, instantaneous version of that
//! run, at frozen inputs: the state (T⁺, σ⁺) where
//!
//! * the fraction is the branch's, ξ⁺ = ξ(T⁺, σ⁺) with memory ξ⁻;
//! * the heat balance holds: C (T⁺ − T⁻) = L (ξ⁺ − ξ⁻) (C = m c_p,
//!   L = m ΔH; the reverse transformation cools the wire);
//! * the stress is the integrated law's, σ⁺ − θ_T (T⁺ − T₀) = E(ξ⁺) ε_e⁺
//!   with ε_e⁺ = ε_e⁻ − ε_L (ξ⁺ − ξ⁻) − (ε⁺ − ε⁻), the elastic strain carried
//!   across the jump by the kinematics (both forms of the law: eq (2) as
//!   printed has no function of the state to jump by).
//!
//! The search runs on ξ⁺ between ξ⁻ and the branch's end (see
//! `adiabatic_end`).

use super::{Actuator, ModelError, NoEquilibrium};
use crate::kinetics::{Branch, Kinetics};
use crate::model::{slot, STRESS_SCALE};

/// Bisection steps on ξ⁺ (a bracket of at most 1: to an ulp).
const BISECTIONS: usize = 80;
/// Newton steps on σ⁺ at one ξ⁺.
const NEWTON: usize = 50;

impl Actuator {
    /// Completes the transformation of kinetic indicator `index` (0 reverse,
    /// 1 forward) whose start was found past the end of its band: the state
    /// jumps (T, σ) and the branch is re-selected at the new point. Returns
    /// (T, σ, ξ) before the jump.
    pub(super) fn complete_late_start(&mut self, index: usize) -> Result<[f64; 3], ModelError> {
        let t = self.time;
        let fail = |_: NoEquilibrium| ModelError::NoEquilibrium { t };
        let branch = [Branch::Reverse, Branch::Forward][index];
        let before = self.model.point(t, &self.state).map_err(fail)?;
        let xi0 = before.fraction.xi;
        let start = Start {
            temp: self.state[slot::TEMPERATURE],
            sigma: self.state[slot::STRESS] * STRESS_SCALE,
            xi: xi0,
            strain: before.closure.strain,
            load: before.inputs.load_force,
            kinetics: Kinetics {
                branch,
                memory: xi0,
            },
        };
        let (temp, sigma) = self.adiabatic_end(&start).map_err(fail)?;
        self.state[slot::TEMPERATURE] = temp;
        self.state[slot::STRESS] = sigma / STRESS_SCALE;
        self.model.kinetics = start.kinetics;
        // On the branch inside its band, or past it (complete): by the signs.
        self.reselect(None)?;
        self.switches += 1;
        self.last_switch = Some(super::Switch {
            time: t,
            branch: self.model.kinetics.branch,
            outputs: self.outputs(),
        });
        self.solver.restart();
        Ok([start.temp, start.sigma, start.xi])
    }

    /// (T⁺, σ⁺) of the completion (see the module documentation), found on
    /// ξ⁺: the heat balance gives T⁺ from it, the law σ⁺ at (T⁺, ξ⁺), and
    /// ξ⁺ must be the branch's fraction there. More transformation means a
    /// cooler wire and a higher stress on the reverse branch (a warmer wire
    /// and a lower stress on the forward one), both moving the branch's
    /// fraction back, so the mismatch is monotone in ξ⁺: bisection. Where
    /// the stress would leave the geometry's equilibrium the transformation
    /// went too far (its stress shifts the band past the wire).
    fn adiabatic_end(&self, s: &Start) -> Result<(f64, f64), NoEquilibrium> {
        let end = if s.kinetics.branch == Branch::Forward {
            1.0
        } else {
            0.0
        };
        let mismatch = |xi: f64| -> Option<(f64, f64, f64)> {
            let (temp, sigma) = self.jumped(s, xi).ok()?;
            let branch = s
                .kinetics
                .fraction(&self.model.transformation, temp, sigma)
                .xi;
            Some((branch - xi, temp, sigma))
        };
        let (start_sign, temp, sigma) = mismatch(s.xi).ok_or(NoEquilibrium)?;
        let start_sign = start_sign > 0.0;
        // The whole transformation, if the heat balance allows it.
        if let Some((g, temp, sigma)) = mismatch(end) {
            if (g > 0.0) == start_sign {
                return Ok((temp, sigma));
            }
        }
        let (mut near, mut far, mut best) = (s.xi, end, (temp, sigma));
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (near + far);
            if mid == near || mid == far {
                break;
            }
            match mismatch(mid) {
                Some((g, temp, sigma)) if (g > 0.0) == start_sign => {
                    near = mid;
                    best = (temp, sigma);
                }
                _ => far = mid,
            }
        }
        Ok(best)
    }

    /// (T⁺, σ⁺) for the fraction ξ⁺ = `xi`: the heat balance, then the
    /// law's relation across the jump solved for σ⁺ by Newton's method (as
    /// the elastic jump of a load step).
    fn jumped(&self, s: &Start, xi: f64) -> Result<(f64, f64), NoEquilibrium> {
        let m = &self.model;
        let (law, wire) = (&m.law, &m.wire);
        let temp = s.temp + wire.latent * (xi - s.xi) / wire.heat_capacity;
        let elastic0 = law.elastic_strain(law.modulus(s.xi), s.sigma, s.temp);
        let thermal = law.theta * (temp - law.reference_temperature);
        let e = law.modulus(xi);
        let mut sigma = s.sigma;
        for _ in 0..NEWTON {
            let c = m.geometry.close(sigma, e, s.load)?;
            let elastic = elastic0 - law.max_strain * (xi - s.xi) - (c.strain - s.strain);
            let step = (sigma - thermal - e * elastic) / (1.0 + e * c.d_strain_d_stress);
            sigma -= step;
            if !sigma.is_finite() {
                return Err(NoEquilibrium);
            }
            if step.abs() <= 1e-13 * sigma.abs().max(STRESS_SCALE) {
                return Ok((temp, sigma));
            }
        }
        Err(NoEquilibrium)
    }
}

/// The state the late start was found in, and the branch it enters.
struct Start {
    temp: f64,
    sigma: f64,
    xi: f64,
    strain: f64,
    load: f64,
    kinetics: Kinetics,
}
