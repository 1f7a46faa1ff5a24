//! Phase kinetics: the Liang–Rogers/Brinson cosine laws (eqs 3–4) with the
//! Elahinia–Ahmadian activation conditions and stress-modified temperatures.
//!
//! The martensite fraction ξ is not integrated: inside an active branch it is
//! the closed form (3) or (4) of (T, σ), outside it is frozen. This is the
//! exact reduction of the rate form (5), whose coefficients are the partial
//! derivatives returned by [`Kinetics::fraction`]:
//! η_T = ∂ξ/∂T and η_σ = ∂ξ/∂σ.

use super::params::Parameters;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Which transformation is active.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Branch {
    /// No transformation: ξ is frozen.
    None = 0,
    /// Reverse transformation, martensite → austenite (heating), eq (3).
    Reverse = 1,
    /// Forward transformation, austenite → martensite (cooling), eq (4).
    Forward = 2,
}

/// The transformation constants derived once from the parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transformation {
    a_a: f64,
    a_m: f64,
    austenite_start: f64,
    martensite_finish: f64,
    c_a: f64,
    c_m: f64,
}

/// ξ with its partial derivatives η_T = ∂ξ/∂T and η_σ = ∂ξ/∂σ (eq 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fraction {
    pub xi: f64,
    pub eta_t: f64,
    pub eta_sigma: f64,
}

impl Transformation {
    /// a_A = π/(A_f − A_s), a_M = π/(M_s − M_f); b = −a/C is applied through
    /// the stress-modified temperatures.
    pub fn new(p: &Parameters) -> Self {
        Self {
            a_a: PI / (p.austenite_finish - p.austenite_start),
            a_m: PI / (p.martensite_start - p.martensite_finish),
            austenite_start: p.austenite_start,
            martensite_finish: p.martensite_finish,
            c_a: p.austenite_stress_slope,
            c_m: p.martensite_stress_slope,
        }
    }

    /// Phase angle of eq (3): a_A (T − A_s) + b_A σ = a_A (T − A_s'),
    /// 0 at A_s' and π at A_f'.
    pub fn reverse_angle(&self, t: f64, sigma: f64) -> f64 {
        self.a_a * (t - self.austenite_start - sigma / self.c_a)
    }

    /// Phase angle of eq (4): a_M (T − M_f) + b_M σ = a_M (T − M_f'),
    /// 0 at M_f' and π at M_s'.
    pub fn forward_angle(&self, t: f64, sigma: f64) -> f64 {
        self.a_m * (t - self.martensite_finish - sigma / self.c_m)
    }

    /// Rate of the reverse angle for given Ṫ, σ̇ (rad/s); its sign is the
    /// Elahinia–Ahmadian heating condition Ṫ − σ̇/C_A > 0.
    pub fn reverse_angle_rate(&self, t_dot: f64, sigma_dot: f64) -> f64 {
        self.a_a * (t_dot - sigma_dot / self.c_a)
    }

    /// Rate of the forward angle (rad/s); negative is the cooling condition
    /// Ṫ − σ̇/C_M < 0.
    pub fn forward_angle_rate(&self, t_dot: f64, sigma_dot: f64) -> f64 {
        self.a_m * (t_dot - sigma_dot / self.c_m)
    }

    /// Stress-modified temperatures [A_s', A_f', M_s', M_f'] at stress σ (K).
    pub fn modified_temperatures(&self, sigma: f64) -> [f64; 4] {
        let a_s = self.austenite_start + sigma / self.c_a;
        let m_f = self.martensite_finish + sigma / self.c_m;
        [a_s, a_s + PI / self.a_a, m_f + PI / self.a_m, m_f]
    }
}

/// The discrete kinetic state: the active branch and its memory value
/// (ξ when frozen, ξ_M for reverse, ξ_A for forward).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Kinetics {
    pub branch: Branch,
    pub memory: f64,
}

impl Kinetics {
    /// Full martensite, no transformation: the paper's initial state.
    pub fn martensite() -> Self {
        Self {
            branch: Branch::None,
            memory: 1.0,
        }
    }

    /// ξ and its partial derivatives at (T, σ) on the active branch.
    pub fn fraction(&self, tr: &Transformation, t: f64, sigma: f64) -> Fraction {
        let m = self.memory;
        match self.branch {
            Branch::None => Fraction {
                xi: m,
                eta_t: 0.0,
                eta_sigma: 0.0,
            },
            Branch::Reverse => {
                // eq (3): ξ = ξ_M/2 [cos φ + 1]
                let (phi, inside) = clamp_angle(tr.reverse_angle(t, sigma));
                let d = -0.5 * m * libm::sin(phi) * tr.a_a * inside;
                Fraction {
                    xi: 0.5 * m * (libm::cos(phi) + 1.0),
                    eta_t: d,
                    eta_sigma: -d / tr.c_a,
                }
            }
            Branch::Forward => {
                // eq (4): ξ = (1−ξ_A)/2 cos φ + (1+ξ_A)/2
                let (phi, inside) = clamp_angle(tr.forward_angle(t, sigma));
                let d = -0.5 * (1.0 - m) * libm::sin(phi) * tr.a_m * inside;
                Fraction {
                    xi: 0.5 * (1.0 - m) * libm::cos(phi) + 0.5 * (1.0 + m),
                    eta_t: d,
                    eta_sigma: -d / tr.c_m,
                }
            }
        }
    }

    /// Enters `branch` at the point (T, σ) where the fraction is `xi`: the
    /// memory value is chosen so that the branch's curve passes through the
    /// current point, which keeps ξ continuous. When a transformation starts
    /// at its boundary (A_s' or M_s') this is exactly the paper's ξ_M / ξ_A,
    /// "the fraction reached before heating / cooling".
    ///
    /// The memory value may leave [0, 1] (ξ_M > 1 or ξ_A < 0) when a load
    /// step has moved the point beyond the major loop: ξ itself still stays
    /// in [0, 1], because on a branch it only moves from its entry value
    /// towards the branch's end value (0 or 1).
    pub fn enter(branch: Branch, tr: &Transformation, t: f64, sigma: f64, xi: f64) -> Self {
        let memory = match branch {
            Branch::None => xi,
            Branch::Reverse => {
                let c = libm::cos(tr.reverse_angle(t, sigma).clamp(0.0, PI));
                anchor(2.0 * xi, 1.0 + c, xi).max(0.0)
            }
            Branch::Forward => {
                let c = libm::cos(tr.forward_angle(t, sigma).clamp(0.0, PI));
                anchor(2.0 * xi - 1.0 - c, 1.0 - c, xi).min(1.0)
            }
        };
        Self { branch, memory }
    }
}

/// The phase angle held to its band [0, π], and 1 inside / 0 outside: past
/// the band's end the transformation is complete (ξ = 0 above A_f', ξ = 1
/// below M_f'), so a step that overshoots the finishing event by a hair
/// cannot turn the cosine back.
fn clamp_angle(phi: f64) -> (f64, f64) {
    if phi <= 0.0 {
        (0.0, 0.0)
    } else if phi >= PI {
        (PI, 0.0)
    } else {
        (phi, 1.0)
    }
}

/// num/den; `fallback` where the curve is degenerate (den ≈ 0, at the
/// finishing end of a band, where the current ξ is the only choice).
fn anchor(num: f64, den: f64, fallback: f64) -> f64 {
    if den > 1e-12 {
        num / den
    } else {
        fallback
    }
}

/// Which branch the Elahinia–Ahmadian conditions make active at a point,
/// given the reverse and forward phase angles and their rates evaluated with
/// ξ frozen. A transformation runs only inside its band (0 ≤ φ < π), in its
/// direction, and while there is phase left to transform. The transformation
/// itself only slows the angle's rate (latent heat and recovery stress both
/// oppose it), never reverses it, so the frozen rates decide the sign.
///
/// `crossed` names the switching function (0 reverse, 1 forward) whose zero
/// the solver has just located, if any. That function sits at (or within
/// rounding of) zero, so its sign cannot decide: the crossing toggles its
/// branch — on if it was off (and the function is not clearly negative),
/// off if it was on.
pub fn active_branch(
    current: Branch,
    crossed: Option<usize>,
    xi: f64,
    [phi_a, phi_a_dot]: [f64; 2],
    [phi_m, phi_m_dot]: [f64; 2],
) -> Branch {
    let on = |index: usize, branch: Branch, g: f64| match crossed {
        Some(i) if i == index => current != branch && g >= 0.0,
        _ => g > 0.0,
    };
    if on(0, Branch::Reverse, reverse_indicator(xi, phi_a, phi_a_dot)) {
        Branch::Reverse
    } else if on(1, Branch::Forward, forward_indicator(xi, phi_m, phi_m_dot)) {
        Branch::Forward
    } else {
        Branch::None
    }
}

/// A switching function in its parts: positive exactly while there is phase
/// left to transform and both the band term (rad: how far inside the band)
/// and the direction term (rad/s: the phase angle's rate, signed so that
/// positive is the transformation's direction) are. The parts have their
/// own units, so an importer-side hysteresis offsets each on its own scale
/// (the FMU's Model Exchange layer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switching {
    pub phase_left: bool,
    /// rad.
    pub band: f64,
    /// rad/s.
    pub direction: f64,
}

impl Switching {
    /// The switching function's value: −1 without phase left, else the
    /// smaller part.
    #[inline(always)]
    pub fn value(&self) -> f64 {
        if !self.phase_left {
            return -1.0;
        }
        self.band.min(self.direction)
    }

    /// The value with each part moved by its own offset (rad, rad/s).
    #[inline(always)]
    pub fn offset(&self, band: f64, direction: f64) -> f64 {
        if !self.phase_left {
            return -1.0;
        }
        (self.band + band).min(self.direction + direction)
    }
}

/// Positive exactly where the reverse transformation is active; continuous in
/// the state, so its zero crossings are the switching events.
pub fn reverse_indicator(xi: f64, phi: f64, phi_dot: f64) -> f64 {
    reverse_switching(xi, phi, phi_dot).value()
}

/// [`reverse_indicator`] in its parts.
#[inline(always)]
pub fn reverse_switching(xi: f64, phi: f64, phi_dot: f64) -> Switching {
    Switching {
        phase_left: !(xi <= 0.0),
        band: phi.min(PI - phi),
        direction: phi_dot,
    }
}

/// Positive exactly where the forward transformation is active.
pub fn forward_indicator(xi: f64, phi: f64, phi_dot: f64) -> f64 {
    forward_switching(xi, phi, phi_dot).value()
}

/// [`forward_indicator`] in its parts.
#[inline(always)]
pub fn forward_switching(xi: f64, phi: f64, phi_dot: f64) -> Switching {
    Switching {
        phase_left: !(xi >= 1.0),
        band: phi.min(PI - phi),
        direction: -phi_dot,
    }
}

/// Crosses zero upwards where a reverse transformation starts: at A_s'
/// while heating, or where heating resumes inside the band. Unlike
/// [`reverse_indicator`] it stays positive past A_f', so a step that jumps
/// the whole band still shows the sign change. In its parts.
#[inline(always)]
pub fn reverse_start_switching(xi: f64, phi: f64, phi_dot: f64) -> Switching {
    Switching {
        phase_left: !(xi <= 0.0),
        band: phi,
        direction: phi_dot,
    }
}

/// Crosses zero upwards where a forward transformation starts: at M_s'
/// while cooling, or where cooling resumes inside the band; stays positive
/// below M_f'. In its parts.
#[inline(always)]
pub fn forward_start_switching(xi: f64, phi: f64, phi_dot: f64) -> Switching {
    Switching {
        phase_left: !(xi >= 1.0),
        band: PI - phi,
        direction: -phi_dot,
    }
}
