//! The actuator in time: state, inputs, integration to requested times,
//! switching of the kinetic branch, and the outputs.
//!
//! While the inputs stay as they are, a requested time is served from the
//! solver's dense output of a step of its own size that covers it
//! (`Radau5::integrate_ahead`): a master's short communication steps then
//! cost a polynomial evaluation each, not an implicit step each. Right after
//! an input change the next request is landed on exactly (the inputs tend
//! to change again, as in a building simulation's every step), and before an
//! input change takes effect at a served point, the step is redone from its
//! start exactly to that point (`settle`), so the change starts from a step
//! result, as it did when every request was landed on.

use super::bipennate::NoEquilibrium;
use super::kinetics::{Branch, Kinetics};
use super::model::{slot, state, InputTrack, Inputs, Model, Point, PointMemo, State, STRESS_SCALE};
use super::params::{ParameterError, Parameters};
use radau5::float::Readable;
use radau5::{Outcome, Radau5, SolverConfig, SolverError, Stats};
use serde::{Deserialize, Serialize};

mod checkpoint;
pub mod exchange;
mod late;

pub use checkpoint::Checkpoint;

/// Branch switches allowed in one `advance_to` call; more means chattering.
const MAX_SWITCHES: u32 = 10_000;

/// Why the model cannot go on.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// A parameter breaks a physical rule.
    Parameter(ParameterError),
    /// An input is NaN or infinite.
    Input { name: &'static str, value: f64 },
    /// The requested time is not after the current time.
    Time { now: f64, requested: f64 },
    /// The integrator failed.
    Solver(SolverError),
    /// The stress exceeds what the bipennate geometry can hold at time t.
    NoEquilibrium { t: f64 },
    /// The branch switched too often in one call (chattering) at time t.
    Chattering { t: f64 },
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Parameter(e) => e.fmt(f),
            Self::Input { name, value } => write!(f, "input `{name}` must be finite, got {value}"),
            Self::Time { now, requested } => {
                write!(
                    f,
                    "time {} s is not after the current time {} s",
                    Readable(*requested),
                    Readable(*now)
                )
            }
            Self::Solver(e) => write!(f, "integration failed: {e}"),
            Self::NoEquilibrium { t } => write!(
                f,
                "no mechanical equilibrium at t = {} s: the stress is beyond what the geometry carries",
                Readable(*t)
            ),
            Self::Chattering { t } => {
                write!(f, "transformation branch chattering at t = {} s", Readable(*t))
            }
        }
    }
}

impl std::error::Error for ModelError {}

impl From<ParameterError> for ModelError {
    fn from(e: ParameterError) -> Self {
        Self::Parameter(e)
    }
}

include!(concat!(env!("OUT_DIR"), "/outputs.rs"));

/// The energy account since the start (J): electrical in = convective out +
/// sensible heat + latent heat.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnergyBalance {
    pub electrical: f64,
    pub convective: f64,
    pub sensible: f64,
    pub latent: f64,
}

/// A switch of the kinetic branch, as located by the solver.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Switch {
    /// When (s).
    pub time: f64,
    /// The branch entered.
    pub branch: Branch,
    /// The outputs at that instant.
    pub outputs: Outputs,
}

/// One SMA bipennate actuator: parameters, state, solver. Its serializable
/// form is its [`Checkpoint`].
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator {
    params: Parameters,
    model: Model,
    solver: Radau5<4>,
    time: f64,
    state: State,
    initial: (f64, f64),
    switches: u64,
    last_switch: Option<Switch>,
    /// The inputs did not change since the last `advance_to`: the next one
    /// integrates ahead.
    steady: bool,
    /// The model's point where integrating ahead served the last request
    /// (it was checked there): what the getters after the step read.
    served: PointMemo,
}

impl Actuator {
    /// The actuator at t = 0 in the paper's initial state: T = T∞, ξ = 1,
    /// Δx = 0, σ = σ₀ from the spring preload, F_m = 0; inputs 0 V, T∞, no load.
    pub fn new(params: Parameters, config: SolverConfig) -> Result<Self, ModelError> {
        let params = params.validated()?;
        if !(config.rtol > 0.0 && config.rtol < 1.0) {
            return Err(ModelError::Parameter(ParameterError {
                name: "relative_tolerance",
                rule: format!("must lie in (0, 1), got {}", config.rtol),
            }));
        }
        let inputs = Inputs {
            voltage: 0.0,
            ambient_temperature: params.ambient_temperature,
            load_force: 0.0,
            air_velocity: 0.0,
        };
        let track = InputTrack {
            t_ref: 0.0,
            value: inputs,
            rate: Inputs {
                voltage: 0.0,
                ambient_temperature: 0.0,
                load_force: 0.0,
                air_velocity: 0.0,
            },
        };
        let t0 = params.ambient_temperature;
        let state = state(t0, params.initial_stress() / STRESS_SCALE, 0.0, 0.0);
        let mut a = Self {
            params,
            model: Model::new(&params, track),
            solver: Radau5::new(config),
            time: 0.0,
            state,
            initial: (t0, 1.0),
            switches: 0,
            last_switch: None,
            steady: false,
            served: PointMemo::default(),
        };
        a.reselect(None)?;
        Ok(a)
    }

    /// Checks a deserialized actuator: its parameters are valid, every
    /// constant derived from them is what they give, its state is finite and
    /// its mechanics has an equilibrium. A restored state must pass this
    /// before it is used (a payload can be well-formed yet inconsistent).
    pub fn check(&self) -> Result<(), ModelError> {
        let params = self.params.validated()?;
        let fresh = Model::new(&params, self.model.inputs);
        let derived_equal = fresh.wire == self.model.wire
            && fresh.law == self.model.law
            && fresh.transformation == self.model.transformation
            && fresh.geometry == self.model.geometry;
        let finite = self.time.is_finite()
            && self.state.iter().all(|v| v.is_finite())
            && self.model.kinetics.memory.is_finite();
        let t = self.time;
        if !(derived_equal && finite) {
            return Err(ModelError::Parameter(ParameterError {
                name: "(state)",
                rule: "the restored state does not match its parameters".into(),
            }));
        }
        self.model
            .point(t, &self.state)
            .map(|_| ())
            .map_err(|NoEquilibrium| ModelError::NoEquilibrium { t })
    }

    /// The validated parameters.
    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Solver counters.
    pub fn stats(&self) -> Stats {
        self.solver.stats()
    }

    /// Branch switches so far.
    pub fn switches(&self) -> u64 {
        self.switches
    }

    /// The latest branch switch located by an event.
    pub fn last_switch(&self) -> Option<Switch> {
        self.last_switch
    }

    /// The active kinetic branch.
    pub fn branch(&self) -> Branch {
        self.model.kinetics.branch
    }

    /// The inputs in force now.
    pub fn inputs(&self) -> Inputs {
        self.model.inputs.at(self.time)
    }

    /// Sets the inputs from now on, held constant (rates zero). A jump is a
    /// discontinuity: the solver restarts and the branch is re-selected; a
    /// jump of the load is taken up elastically at once (see `rebalance`).
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), ModelError> {
        let zero = Inputs {
            voltage: 0.0,
            ambient_temperature: 0.0,
            load_force: 0.0,
            air_velocity: 0.0,
        };
        self.set_input_track(inputs, zero)
    }

    /// Sets the inputs and their first time derivatives from now on
    /// (inputs ramp linearly until set again).
    pub fn set_input_track(&mut self, value: Inputs, rate: Inputs) -> Result<(), ModelError> {
        check_inputs(&value, &rate)?;
        let old = self.model.inputs;
        let new = InputTrack {
            t_ref: self.time,
            value,
            rate,
        };
        if new.at(self.time) == old.at(self.time) && new.rate == old.rate {
            return Ok(());
        }
        // All or nothing: a load step or the branch selection may find no
        // equilibrium after the actuator has changed.
        let backup = self.clone();
        self.change_inputs(new, old.at(self.time).load_force, &backup)
            .inspect_err(|_| *self = backup)
    }

    /// [`Self::set_input_track`] once the inputs differ (`before`: the
    /// actuator as it is now): settle, take up a load step, restart the
    /// solver, select the branch.
    fn change_inputs(
        &mut self,
        new: InputTrack,
        old_load: f64,
        before: &Actuator,
    ) -> Result<(), ModelError> {
        self.settle(before);
        self.steady = false;
        self.model.inputs = new;
        if new.value.load_force != old_load {
            self.rebalance(old_load, new.value.load_force)?;
        }
        self.solver.restart();
        self.reselect(None)
    }

    /// Integrates to `t_end`: exactly onto it after an input change, else
    /// ahead, `t_end` served from the dense output of a step of the solver's
    /// own size (see the module doc). Where integrating ahead fails, or its
    /// point has no mechanical equilibrium, `t_end` is landed on exactly.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), ModelError> {
        if !(t_end > self.time) || !t_end.is_finite() {
            return Err(ModelError::Time {
                now: self.time,
                requested: t_end,
            });
        }
        if self.steady {
            self.advance_with(t_end, true)?;
            match self.model.point(self.time, &self.state) {
                Ok(p) => self.served.store(&self.model, self.time, &self.state, p),
                Err(NoEquilibrium) => {
                    if let Some((t0, y0)) = self.solver.served_from(self.time, &self.state) {
                        (self.time, self.state) = (t0, y0);
                    }
                    self.advance_with(t_end, false)?;
                }
            }
        } else {
            self.advance_with(t_end, false)?;
        }
        self.steady = true;
        Ok(())
    }

    /// Integrates towards `t_end` and stops right after the first branch
    /// switch on the way (returns true; the time is the switch's, located
    /// by the solver's event search), else lands exactly on `t_end`
    /// (false). For an importer that handles the switches as events (FMI
    /// 3.0 Event Mode in Co-Simulation); never integrates ahead, so its
    /// points are step ends.
    pub fn advance_to_switch(&mut self, t_end: f64) -> Result<bool, ModelError> {
        if !(t_end > self.time) || !t_end.is_finite() {
            return Err(ModelError::Time {
                now: self.time,
                requested: t_end,
            });
        }
        // A point served from inside a step of the solver: go on from that
        // step's start, as a plain `integrate` must (no switch lies between).
        if let Some((t0, y0)) = self.solver.served_from(self.time, &self.state) {
            (self.time, self.state) = (t0, y0);
        }
        let mut events = 0;
        loop {
            let (sys, t, y) = (&self.model, &mut self.time, &mut self.state);
            let outcome = self.solver.integrate(sys, t, y, t_end);
            match outcome.map_err(|e| self.solver_error(e))? {
                Outcome::Reached => return Ok(false),
                Outcome::Event { index } => {
                    events += 1;
                    if events > MAX_SWITCHES {
                        return Err(ModelError::Chattering { t: self.time });
                    }
                    if self.switch_at(index)? {
                        self.steady = false;
                        return Ok(true);
                    }
                }
            }
        }
    }

    /// The solver's calls to `t_end` (`ahead`: `integrate_ahead`, else
    /// `integrate`), with the branch switched at every event on the way.
    fn advance_with(&mut self, t_end: f64, ahead: bool) -> Result<(), ModelError> {
        let mut switches = 0;
        loop {
            let (sys, t, y) = (&self.model, &mut self.time, &mut self.state);
            let outcome = if ahead {
                self.solver.integrate_ahead(sys, t, y, t_end)
            } else {
                self.solver.integrate(sys, t, y, t_end)
            };
            match outcome.map_err(|e| self.solver_error(e))? {
                Outcome::Reached => return Ok(()),
                Outcome::Event { index } => {
                    switches += 1;
                    if switches > MAX_SWITCHES {
                        return Err(ModelError::Chattering { t: self.time });
                    }
                    self.switch_at(index)?;
                }
            }
        }
    }

    /// At a point served from inside a solver step: redoes that step from
    /// its start exactly to now with the inputs so far, so that what comes
    /// next (an input change) starts from a step result. If the redo fails,
    /// the served point stands (`before` is the actuator as it is now: the
    /// caller's backup, copied back only then).
    fn settle(&mut self, before: &Actuator) {
        let Some((t0, y0)) = self.solver.served_from(self.time, &self.state) else {
            return;
        };
        if t0 >= self.time {
            return;
        }
        let t = self.time;
        (self.time, self.state) = (t0, y0);
        if self.advance_with(t, false).is_err() || self.time != t {
            *self = before.clone();
        }
    }

    /// At a zero of switching function `index`: re-selects the branch and,
    /// if it changed, counts and records the switch and restarts the solver.
    /// Returns whether the branch changed.
    fn switch_at(&mut self, index: usize) -> Result<bool, ModelError> {
        let before = self.model.kinetics;
        self.reselect(Some(index))?;
        let changed = self.model.kinetics.branch != before.branch;
        if changed {
            self.switches += 1;
            self.last_switch = Some(Switch {
                time: self.time,
                branch: self.model.kinetics.branch,
                outputs: self.outputs(),
            });
            self.solver.restart();
        }
        Ok(changed)
    }

    /// The outputs now.
    pub fn outputs(&self) -> Outputs {
        let p = self.point_now();
        self.outputs_of(&p)
    }

    /// Time derivatives of the outputs now.
    pub fn output_rates(&self) -> OutputRates {
        let p = self.point_now();
        let (df_ds, df_dx) = self.model.geometry.muscle_force_slopes();
        let u = p.inputs;
        let r_dot = self.model.wire.resistance_slope() * p.xi_dot;
        let v_dot = self.model.inputs.rate.voltage;
        let r = p.resistance;
        let current = v_dot / r - u.voltage * r_dot / (r * r);
        let power = 2.0 * u.voltage * v_dot / r - u.voltage * u.voltage * r_dot / (r * r);
        OutputRates {
            muscle_force: df_ds * p.sigma_dot + df_dx * p.stroke_dot,
            stroke: p.stroke_dot,
            wire_temperature: p.t_dot,
            stress: p.sigma_dot,
            strain: p.strain_dot,
            martensite_fraction: p.xi_dot,
            current,
            power,
            resistance: r_dot,
            yield_margin: -p.sigma_dot,
            module_current: current * self.current_share(),
            module_power: power / self.params.module_count(),
        }
    }

    /// Partial derivatives of the outputs with respect to the inputs at the
    /// current point: how the outputs would change if the inputs were set to
    /// other values now. Only the current and power feel the voltage; a load
    /// change is taken up elastically (see `rebalance`), which moves stress,
    /// strain, stroke and force; T, ξ and R do not jump.
    pub fn input_sensitivities(&self) -> InputSensitivities {
        let p = self.point_now();
        let e = p.modulus;
        let c = &p.closure;
        let v = p.inputs.voltage;
        let r = p.resistance;
        let power_by_voltage = 2.0 * v / r;
        let d_sigma = -e * c.d_strain_d_load / (1.0 + e * c.d_strain_d_stress);
        let d_stroke = c.d_stroke[0] * d_sigma + c.d_stroke[2];
        let (df_ds, df_dx) = self.model.geometry.muscle_force_slopes();
        InputSensitivities {
            current_by_voltage: 1.0 / r,
            power_by_voltage,
            module_current_by_voltage: self.current_share() / r,
            module_power_by_voltage: power_by_voltage / self.params.module_count(),
            stress_by_load: d_sigma,
            strain_by_load: c.d_strain_d_stress * d_sigma + c.d_strain_d_load,
            stroke_by_load: d_stroke,
            muscle_force_by_load: df_ds * d_sigma + df_dx * d_stroke,
            yield_margin_by_load: -d_sigma,
        }
    }

    /// The energy account since t = 0.
    pub fn energy(&self) -> EnergyBalance {
        self.energy_at(self.point_now().fraction.xi)
    }

    /// [`Self::outputs`] and [`Self::energy`] from one evaluation of the model.
    // inline (and the two it calls): the FMU's step calls it once per step
    // from its own crate, which inlines across crates only what says so.
    #[inline]
    pub fn outputs_and_energy(&self) -> (Outputs, EnergyBalance) {
        let p = self.point_now();
        (self.outputs_of(&p), self.energy_at(p.fraction.xi))
    }

    #[inline]
    fn energy_at(&self, xi: f64) -> EnergyBalance {
        EnergyBalance {
            electrical: self.state[slot::ELECTRICAL_ENERGY],
            convective: self.state[slot::CONVECTIVE_ENERGY],
            sensible: self.model.wire.heat_capacity
                * (self.state[slot::TEMPERATURE] - self.initial.0),
            latent: -self.model.wire.latent * (xi - self.initial.1),
        }
    }

    fn point_now(&self) -> Point {
        if let Some(p) = self.served.get(&self.model, self.time, &self.state) {
            return p;
        }
        // The state is only ever accepted where the closure holds.
        self.model
            .point(self.time, &self.state)
            .expect("accepted states have an equilibrium")
    }

    #[inline]
    fn outputs_of(&self, p: &Point) -> Outputs {
        let sigma = self.state[slot::STRESS] * STRESS_SCALE;
        let [a_s, a_f, m_s, m_f] = self.model.transformation.modified_temperatures(sigma);
        let current = p.inputs.voltage / p.resistance;
        Outputs {
            muscle_force: self.model.geometry.muscle_force(sigma, p.closure.stroke),
            stroke: p.closure.stroke,
            wire_temperature: self.state[slot::TEMPERATURE],
            stress: sigma,
            strain: p.closure.strain,
            martensite_fraction: p.fraction.xi,
            current,
            power: p.power,
            resistance: p.resistance,
            youngs_modulus: p.modulus,
            austenite_start_effective: a_s,
            austenite_finish_effective: a_f,
            martensite_start_effective: m_s,
            martensite_finish_effective: m_f,
            yield_margin: self.params.yield_stress - sigma,
            module_current: current * self.current_share(),
            module_power: p.power / self.params.module_count(),
        }
    }

    /// A module's share of the supply current, s/m (one of m/s strings).
    #[inline]
    fn current_share(&self) -> f64 {
        f64::from(self.params.modules_in_series) / self.params.module_count()
    }

    /// Re-selects the kinetic branch at the current point, after the solver
    /// stopped on switching function `crossed` (or after an input change).
    fn reselect(&mut self, crossed: Option<usize>) -> Result<(), ModelError> {
        let t = self.time;
        self.model.kinetics = self
            .model
            .select_branch(t, &self.state, crossed)
            .map_err(|NoEquilibrium| ModelError::NoEquilibrium { t })?;
        Ok(())
    }

    /// A load step is taken up elastically at frozen T and ξ: the new stress
    /// σ⁺ satisfies σ⁺ − σ⁻ = −E (ε(σ⁺, F⁺) − ε(σ⁻, F⁻)), the integral of
    /// eq (2) across the jump. The transformation then follows continuously.
    fn rebalance(&mut self, old_load: f64, new_load: f64) -> Result<(), ModelError> {
        let t = self.time;
        let fail = |_| ModelError::NoEquilibrium { t };
        let xi = self.model.point(t, &self.state).map_err(fail)?.fraction.xi;
        self.model.kinetics = Kinetics {
            branch: Branch::None,
            memory: xi,
        };
        let e = self.model.law.modulus(xi);
        let geo = self.model.geometry;
        let sigma0 = self.state[slot::STRESS] * STRESS_SCALE;
        let eps0 = geo.close(sigma0, e, old_load).map_err(fail)?.strain;
        let mut sigma = sigma0;
        for _ in 0..50 {
            let c = geo.close(sigma, e, new_load).map_err(fail)?;
            let f = sigma - sigma0 + e * (c.strain - eps0);
            let step = f / (1.0 + e * c.d_strain_d_stress);
            sigma -= step;
            // Relative to the stress scale, not to σ itself, which may pass 0.
            if step.abs() <= 1e-13 * sigma.abs().max(sigma0.abs()).max(STRESS_SCALE) {
                self.state[slot::STRESS] = sigma / STRESS_SCALE;
                return Ok(());
            }
        }
        Err(ModelError::NoEquilibrium { t })
    }

    fn solver_error(&self, e: SolverError) -> ModelError {
        ModelError::Solver(e)
    }
}

fn check_inputs(value: &Inputs, rate: &Inputs) -> Result<(), ModelError> {
    let all = [
        ("voltage", value.voltage),
        ("ambient_temperature", value.ambient_temperature),
        ("load_force", value.load_force),
        ("air_velocity", value.air_velocity),
        ("voltage derivative", rate.voltage),
        ("ambient_temperature derivative", rate.ambient_temperature),
        ("load_force derivative", rate.load_force),
        ("air_velocity derivative", rate.air_velocity),
    ];
    for (name, v) in all {
        if !v.is_finite() {
            return Err(ModelError::Input { name, value: v });
        }
    }
    if value.ambient_temperature <= 0.0 {
        return Err(ModelError::Input {
            name: "ambient_temperature",
            value: value.ambient_temperature,
        });
    }
    Ok(())
}
