//! The damper the pack turns, and the quasi-static linkage between them.
//!
//! The damper closes on its return spring: it needs τ(θ) = τ₀ + (τ₁ − τ₀)
//! θ/θ_max to be held at θ (N·m), plus Coulomb friction τ_f against the
//! motion. A lever and cable turn arm travel x into blade angle θ = G x (G
//! in rad/m), so the arm pulls with F = G τ. The blade's inertia is left
//! out: it settles in milliseconds, the pack in seconds.
//!
//! The actuator is coupled as its Thevenin equivalent over a communication
//! step (as the fmpy damper example does): its free stroke x_free (the
//! stroke it would have without load) and its compliance c = −∂stroke/∂F_L
//! (the FMU's directional derivative). With the cable taut the arm sits at
//! θ/G and pulls with (x_free − θ/G)/c; [`Linkage::settle`] finds the
//! blade's angle where that balances the damper.

/// A damper as the actuator sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damper {
    /// θ_max: the rotation from closed to open (rad).
    pub rotation: f64,
    /// τ₀: torque that holds the blade closed, the return spring's preload (N·m).
    pub torque_closed: f64,
    /// τ₁: torque to hold it fully open (N·m).
    pub torque_open: f64,
    /// τ_f: Coulomb friction against the motion (N·m).
    pub friction: f64,
}

impl Damper {
    /// The closing torque τ(θ) at blade angle `angle` (rad).
    pub fn torque(&self, angle: f64) -> f64 {
        self.torque_closed + self.slope() * angle
    }

    /// dτ/dθ (N·m/rad).
    fn slope(&self) -> f64 {
        (self.torque_open - self.torque_closed) / self.rotation
    }

    /// The largest torque the actuator must overcome (N·m).
    pub fn peak_torque(&self) -> f64 {
        self.torque_closed.max(self.torque_open) + self.friction
    }
}

/// The lever and cable between the pack's arm and the blade.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linkage {
    pub damper: Damper,
    /// G: blade radians per metre of arm travel (rad/m).
    pub ratio: f64,
}

/// Where the blade settles over one step, and what the cable pulls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settled {
    /// θ (rad).
    pub angle: f64,
    /// The cable tension at the arm, the actuator's `load_force` (N, ≥ 0).
    pub force: f64,
}

impl Linkage {
    /// The blade's angle and the cable tension for the actuator's free
    /// stroke `free_stroke` (m) and compliance `compliance` (m/N, > 0),
    /// from the angle `previous` (rad). Opening moves it where the pull
    /// balances τ + τ_f, closing where it balances τ − τ_f; in between the
    /// friction holds it (stick). The stops are at 0 and θ_max; the cable
    /// cannot push (a slack cable pulls 0).
    pub fn settle(&self, free_stroke: f64, compliance: f64, previous: f64) -> Settled {
        let d = &self.damper;
        let g = self.ratio;
        let cg = compliance * g;
        let denominator = 1.0 / g + cg * d.slope();
        let opening = (free_stroke - cg * (d.torque_closed + d.friction)) / denominator;
        let closing = (free_stroke - cg * (d.torque_closed - d.friction)) / denominator;
        let angle = if opening > previous {
            opening.min(d.rotation)
        } else if closing < previous {
            closing.max(0.0)
        } else {
            previous
        };
        let force = ((free_stroke - angle / g) / compliance).max(0.0);
        Settled { angle, force }
    }
}
