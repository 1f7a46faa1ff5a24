//! The analytic pre-screen: what a pack can do at best, from one module's
//! measured stroke, before any closed-loop run.
//!
//! Each module design is characterised once ([`characterise`]): held at a
//! steady working temperature, free and against a test load,
//! it gives its free stroke s₀ and the stroke it loses per newton, k (the
//! load's elastic give and its shift of the transformation temperatures),
//! and its stress free and per newton (the wire's stress follows its
//! stroke as well as the load: eq 10 turns the net pull into stroke).
//! m modules side by side give s₀ and k/m. Through a lever G the blade
//! opens fully only if θ_max/G + (k/m) G τ ≤ s₀ (the fmpy damper example's
//! rule), which has a window of G when s₀² ≥ 4 (k/m) τ θ_max. The other
//! screens are bounds the closed loop cannot beat: the power to bring the
//! pack to its austenite start, the time to heat it with the whole budget,
//! the time to cool it from austenite start to martensite start, and the
//! stress at the open stop.

use super::request::Request;
use super::space::{Candidate, Module};
use radau5::SolverConfig;
use sma_model::kinetics::Transformation;
use sma_model::wire::{joule_power, Wire};
use sma_model::{Actuator, Inputs, ModelError, Parameters};

/// What one module does, held hot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Characteristic {
    /// The steady temperature it was held at, what the controller heats
    /// it to (K).
    pub working_temperature: f64,
    /// s₀: free stroke (m).
    pub free_stroke: f64,
    /// k: stroke lost per newton of load on the module (m/N).
    pub stroke_per_newton: f64,
    /// σ free (Pa): the wire pulls its own stroke, so it is loaded even free.
    pub free_stress: f64,
    /// dσ/dF_L per newton on the module (Pa/N).
    pub stress_per_newton: f64,
}

/// Why a candidate cannot meet the request, and the limit that says so.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Reject {
    /// The module design cannot be characterised: no equilibrium when
    /// heated to its working temperature.
    Uncharacterised,
    /// The supply cannot bring the pack to its austenite start within the
    /// power budget (or at the supply voltage).
    Power,
    /// s₀² < 4 (k/m) τ θ_max: no lever turns the damper through its rotation.
    Work,
    /// The pull at the open stop would put the wire above the design stress.
    Stress,
    /// Even the whole power budget heats the pack too slowly.
    OpenTime,
    /// The wire cannot cool from austenite start to martensite start in time.
    CloseTime,
    /// Over the limits in the closed-loop run (the reason is in its figures).
    Simulation,
}

impl Reject {
    /// What the limit is, in words.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Uncharacterised => "the module has no equilibrium when heated to its working temperature",
            Self::Power => "the power budget (or the supply voltage) cannot heat the pack to its austenite start",
            Self::Work => "the pack's stroke and stiffness cannot turn the damper through its rotation by any lever",
            Self::Stress => "the pull at the open stop puts the wire above the design stress",
            Self::OpenTime => "the power budget cannot heat the pack in the opening time",
            Self::CloseTime => "the wire cannot cool below martensite start in the closing time",
            Self::Simulation => "the closed-loop run missed a time, power, stress or temperature limit",
        }
    }
}

/// The steady voltage that holds a module's wire of resistance `resistance`
/// (Ω) at `target` (K).
fn holding_voltage(wire: &Wire, inputs: &Inputs, target: f64, resistance: f64) -> f64 {
    let power = wire.convective_loss(target, inputs);
    (power * resistance).sqrt()
}

/// A module heated from cold to a steady `target` (K) in the request's
/// coldest air, free, approaching it from below as the controller does
/// (the transformation has a memory: a wire that went hotter and came
/// back keeps more austenite): six thermal time constants at the voltage
/// that holds a martensitic wire there (the least resistance, so the least
/// power at a given voltage: no overshoot), then twice four at the voltage
/// for the resistance it has then. Returns the actuator and the time
/// constant.
fn heated(module: &Module, request: &Request, target: f64) -> Result<(Actuator, f64), ModelError> {
    let p = module.parameters(request, request.ambient_range.0);
    let wire = Wire::new(&p);
    let mut a = Actuator::new(p, SolverConfig::default())?;
    let mut inputs = request.air(p.ambient_temperature);
    let tau = wire.heat_capacity / wire.conductance_at(target, &inputs);
    let mut resistance = wire.resistance(1.0);
    for until in [6.0, 10.0, 14.0] {
        inputs.voltage = holding_voltage(&wire, &inputs, target, resistance);
        a.set_inputs(inputs)?;
        a.advance_to(until * tau)?;
        resistance = a.outputs().resistance;
    }
    Ok((a, tau))
}

/// The steady power (W) that holds one module's wire at `target` (K) in
/// the request's coldest air.
pub fn steady_power(module: &Module, request: &Request, target: f64) -> f64 {
    steady_loss(
        &module.parameters(request, request.ambient_range.0),
        request,
        target,
    )
}

/// The steady heat loss (W) of the wire of `p` at `target` (K) in the
/// request's air at `p`'s ambient: the power that holds it there.
pub fn steady_loss(p: &Parameters, request: &Request, target: f64) -> f64 {
    let air = request.air(p.ambient_temperature);
    Wire::new(p).convective_loss(target, &air)
}

/// The free stress a module may have hot: 80 % of the design stress, the
/// rest for the load.
pub const FREE_STRESS_SHARE: f64 = 0.8;

/// Characterises a module at its working temperature: the hottest (up to
/// [`Module::hottest_temperature`]) at which its free wire stays within
/// [`FREE_STRESS_SHARE`] of the design stress (bisection, 0.05 K), then
/// against [`test_load`] for six more time constants.
pub fn characterise(module: &Module, request: &Request) -> Result<Characteristic, ModelError> {
    let target = FREE_STRESS_SHARE * request.design_stress;
    let hottest = module.hottest_temperature(request);
    let (mut a, mut tau) = heated(module, request, hottest)?;
    let mut working = hottest;
    if a.outputs().stress > target {
        let (mut lo, mut hi) = (request.ambient_range.0, hottest);
        while hi - lo > 0.05 {
            let mid = 0.5 * (lo + hi);
            let (b, t) = heated(module, request, mid)?;
            if b.outputs().stress > target {
                hi = mid;
            } else {
                (lo, a, tau, working) = (mid, b, t, mid);
            }
        }
    }
    let free = a.outputs();
    let load = test_load(module, request);
    a.set_inputs(Inputs {
        load_force: load,
        ..a.inputs()
    })?;
    a.advance_to(a.time() + 6.0 * tau)?;
    let loaded = a.outputs();
    Ok(Characteristic {
        working_temperature: working,
        free_stroke: free.stroke,
        stroke_per_newton: (free.stroke - loaded.stroke) / load,
        free_stress: free.stress,
        stress_per_newton: (loaded.stress - free.stress) / load,
    })
}

/// The test load of a module: a tenth of what its wires carry at the
/// design stress.
pub fn test_load(module: &Module, request: &Request) -> f64 {
    let p = module.parameters(request, request.ambient_range.0);
    0.1 * request.design_stress * p.wire_area() * p.force_factor()
}

/// The window of lever ratios (rad/m) in which m modules of `c` turn the
/// damper fully, within the design stress, or why there is none.
pub fn lever_window(
    c: &Characteristic,
    modules: u32,
    request: &Request,
) -> Result<(f64, f64), Reject> {
    let d = &request.damper;
    let m = f64::from(modules);
    let k = c.stroke_per_newton / m;
    let (s0, tau, theta) = (c.free_stroke, d.peak_torque(), d.rotation);
    let disc = s0 * s0 - 4.0 * k * tau * theta;
    if !(s0 > 0.0 && k > 0.0 && disc > 0.0) {
        return Err(Reject::Work);
    }
    let root = disc.sqrt();
    let (lo, hi) = ((s0 - root) / (2.0 * k * tau), (s0 + root) / (2.0 * k * tau));
    // The pull at the open stop, m modules sharing it, within the design stress.
    let spare = (request.design_stress - c.free_stress) / c.stress_per_newton;
    let stress_limit = m * spare / (d.torque_open + d.friction);
    if !(spare > 0.0) || stress_limit < lo {
        return Err(Reject::Stress);
    }
    Ok((lo, hi.min(stress_limit)))
}

/// The bounds of one pack that no controller can beat.
pub fn bounds(candidate: &Candidate, request: &Request) -> Result<(), Reject> {
    let (cold, hot) = request.ambient_range;
    // (Space::wirings keeps only wirings whose module voltage is within
    // max_voltage.)
    let p = candidate.parameters(request, cold);
    let wire = Wire::new(&p);
    let temperatures = |sigma: f64| Transformation::new(&p).modified_temperatures(sigma);
    let [a_s, a_f, _, _] = temperatures(p.initial_stress());
    let air = |ambient: f64| request.air(ambient);
    let start_power = wire.convective_loss(a_s, &air(cold));
    let supply_power = joule_power(request.supply_voltage, wire.resistance(0.0));
    let available = request.power_budget.min(supply_power);
    if available <= start_power {
        return Err(Reject::Power);
    }
    let heat = wire.heat_capacity * (a_f - cold) + wire.latent;
    if heat / available > request.open_time {
        return Err(Reject::OpenTime);
    }
    let [a_s_loaded, _, m_s_loaded, _] = temperatures(request.design_stress);
    let fastest = wire.conductance_at(a_s_loaded, &air(hot));
    let tau = wire.heat_capacity / fastest;
    let cooling = if m_s_loaded > hot {
        tau * ((a_s_loaded - hot) / (m_s_loaded - hot)).ln()
    } else {
        f64::INFINITY
    };
    if cooling > request.close_time {
        return Err(Reject::CloseTime);
    }
    Ok(())
}
