//! The actuator as a Model Exchange importer sees it: the continuous state
//! in SI units, its time derivatives (the right-hand side the Radau solver
//! integrates in Co-Simulation), the two switching functions and the three
//! state limits as event indicators, and the branch switch at a crossing
//! the importer located — the same event handling as
//! [`Actuator::advance_to`], so both interfaces share one model.

use super::{check_inputs, Actuator, ModelError, NoEquilibrium};
use crate::kinetics::{Branch, Switching};
use crate::limits::{Indicators, Limit};
use crate::model::{slot, state, InputTrack, Inputs, STRESS_SCALE};

/// What a located kinetic crossing did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Crossing {
    /// The branch switched.
    Switched,
    /// The branch stayed (the crossing changed nothing).
    Unchanged,
    /// A start found past the end of its band: the transformation was
    /// completed at once and the state jumped from (T [K], σ [Pa], ξ).
    CompletedLate { from: [f64; 3] },
}

/// Number of continuous states: [T (K), σ (Pa), E_el (J), E_conv (J)].
pub const STATES: usize = 4;

/// Number of kinetic event indicators, the first ones: the switching
/// functions of the reverse and the forward transformation (start, finish
/// and reversal of each; see `Model::switching`). Only their crossings
/// switch the branch.
pub const KINETIC_INDICATORS: usize = 2;

/// The validity limits of the state whose margins follow the kinetic
/// indicators (indices 2, 3, 4): yield − σ, T_max − T and σ, each positive
/// inside the envelope ([`Indicators::state_margins`]). The voltage limit
/// is an input's, so it has no indicator.
pub const LIMIT_INDICATORS: [Limit; 3] = Limit::STATE;

/// Number of event indicators: the kinetic ones, then the state limits.
pub const INDICATORS: usize = KINETIC_INDICATORS + LIMIT_INDICATORS.len();

/// Fixed nominal magnitudes of the states (K, Pa, J, J): an importer's
/// absolute tolerance is nominal × rtol. The energies at their natural
/// scale (the paper's two pulses deliver 250 J, a building day ~10 kJ): with
/// 1 J, CVode's absolute tolerance of 1e-8 J on `convective_energy`, whose
/// rate carries T∞ directly, made an importer that holds the inputs
/// between calls fail on a slowly varying ambient.
pub const NOMINALS: [f64; STATES] = [300.0, 1e8, 1e3, 1e3];

impl Actuator {
    /// The continuous state [T (K), σ (Pa), E_el (J), E_conv (J)].
    pub fn continuous_states(&self) -> [f64; STATES] {
        let s = &self.state;
        [
            s[slot::TEMPERATURE],
            s[slot::STRESS] * STRESS_SCALE,
            s[slot::ELECTRICAL_ENERGY],
            s[slot::CONVECTIVE_ENERGY],
        ]
    }

    /// Sets the continuous state (the importer's): every component finite,
    /// T > 0. The kinetic branch stays as it is (frozen between events).
    pub fn set_continuous_states(&mut self, x: &[f64; STATES]) -> Result<(), String> {
        const NAMES: [&str; STATES] = [
            "wire_temperature",
            "stress",
            "electrical_energy",
            "convective_energy",
        ];
        if let Some((name, v)) = NAMES.iter().zip(x).find(|(_, v)| !v.is_finite()) {
            return Err(format!("state `{name}` must be finite, got {v}"));
        }
        if !(x[0] > 0.0) {
            return Err(format!(
                "state `wire_temperature` must be above 0 K, got {} K",
                x[0]
            ));
        }
        let y = state(x[0], x[1] / STRESS_SCALE, x[2], x[3]);
        if self.model.point(self.time, &y).is_err() {
            return Err(format!(
                "no mechanical equilibrium at T = {} K, stress = {} Pa: the state is outside                  the model's domain (the geometry cannot carry that stress); the state is not set",
                x[0], x[1]
            ));
        }
        self.state = y;
        Ok(())
    }

    /// Sets the model time (s since the start; finite); refused (the time
    /// unchanged) if the inputs at `t` leave the current state without an
    /// equilibrium.
    pub fn set_time(&mut self, t: f64) -> Result<(), String> {
        if self.model.point(t, &self.state).is_err() {
            return Err(format!(
                "no mechanical equilibrium at t = {t} s with the current state and inputs"
            ));
        }
        self.time = t;
        Ok(())
    }

    /// dx/dt at the current time and state on the current branch: the
    /// solver's right-hand side in SI units (K/s, Pa/s, W, W). The closure
    /// (ξ, Δx, ε from T, σ) is solved here; without an equilibrium the state
    /// is outside the model's domain.
    pub fn derivatives(&self) -> Result<[f64; STATES], ModelError> {
        let t = self.time;
        let p = self
            .model
            .point(t, &self.state)
            .map_err(|NoEquilibrium| ModelError::NoEquilibrium { t })?;
        Ok([p.t_dot, p.sigma_dot, p.power, p.convective_loss])
    }

    /// The event indicators at the current time and state, on the current
    /// branch: the switching functions whose zeros the Radau solver
    /// locates, then the margins to the state limits (from the one guard,
    /// [`Indicators`]), so an importer locates a limit as exactly as a
    /// branch switch.
    pub fn event_indicators(&self) -> Result<[f64; INDICATORS], ModelError> {
        Ok(self.indicators_with_switching()?.0)
    }

    /// [`Self::event_indicators`] and [`Self::kinetic_switching`] from one
    /// evaluation of the model point (what an indicator with hysteresis
    /// needs at every fmi2GetEventIndicators).
    pub fn indicators_with_switching(
        &self,
    ) -> Result<([f64; INDICATORS], [Switching; KINETIC_INDICATORS]), ModelError> {
        let parts = self.kinetic_switching()?;
        let temperature = self.state[slot::TEMPERATURE];
        let stress = self.state[slot::STRESS] * STRESS_SCALE;
        let voltage = self.inputs().voltage;
        let m = Indicators::at(self.params(), temperature, stress, voltage).state_margins();
        let z = [parts[0].value(), parts[1].value(), m[0], m[1], m[2]];
        if z.iter().any(|v| v.is_nan()) {
            return Err(ModelError::NoEquilibrium { t: self.time });
        }
        Ok((z, parts))
    }

    /// The kinetic indicators (the first [`KINETIC_INDICATORS`] of
    /// [`Self::event_indicators`]) in their parts, for a hysteresis that
    /// offsets each part on its own scale.
    pub fn kinetic_switching(&self) -> Result<[Switching; KINETIC_INDICATORS], ModelError> {
        let t = self.time;
        let p = self
            .model
            .point(t, &self.state)
            .map_err(|NoEquilibrium| ModelError::NoEquilibrium { t })?;
        Ok(self.model.switching_parts(&p, &self.state))
    }

    /// The event handling of [`Actuator::advance_to`] at a zero crossing of
    /// the kinetic indicator `index` (< [`KINETIC_INDICATORS`]) that the
    /// importer located: the branch is re-selected as after a solver event.
    /// A start found only past the end of its band (the importer stepped
    /// over it) is completed at once (`late`: the adiabatic jump of T and σ).
    pub fn cross(&mut self, index: usize) -> Result<Crossing, ModelError> {
        debug_assert!(index < KINETIC_INDICATORS, "a kinetic indicator");
        if self.switch_at(index)? {
            return Ok(Crossing::Switched);
        }
        // Off a branch the indicator is its start's: still past zero after
        // a refused switch, the band was passed unseen.
        let started =
            self.branch() == Branch::None && self.kinetic_switching()?[index].value() > 0.0;
        if !started {
            return Ok(Crossing::Unchanged);
        }
        let from = self.complete_late_start(index)?;
        Ok(Crossing::CompletedLate { from })
    }

    /// Sets the inputs in Continuous-Time Mode: the branch stays frozen and
    /// the state does not jump, so a load change (taken up by an elastic
    /// jump of the stress) is refused here; it belongs in Event Mode.
    pub fn set_inputs_frozen(&mut self, value: Inputs, rate: Inputs) -> Result<(), String> {
        check_inputs(&value, &rate).map_err(|e| e.to_string())?;
        let old = self.model.inputs;
        let new = InputTrack {
            t_ref: self.time,
            value,
            rate,
        };
        if new.at(self.time) == old.at(self.time) && new.rate == old.rate {
            return Ok(());
        }
        let old_load = old.at(self.time).load_force;
        if value.load_force != old_load {
            return Err(format!(
                "load_force {} N -> {} N in Continuous-Time Mode: a load step makes the stress \
                 state jump, so set it in Event Mode (after fmi2EnterEventMode)",
                old_load, value.load_force
            ));
        }
        self.model.inputs = new;
        Ok(())
    }
}

impl Actuator {
    /// The state derivatives and the outputs at the current time on the
    /// current branch for the state `x` (SI, as [`Self::continuous_states`])
    /// and the inputs `u`, nothing else changed: what a partial derivative
    /// by a state or an input (at fixed states) perturbs.
    pub fn evaluate_at(
        &self,
        x: &[f64; STATES],
        u: Inputs,
    ) -> Result<([f64; STATES], super::Outputs), ModelError> {
        let mut a = self.clone();
        a.state = state(x[0], x[1] / STRESS_SCALE, x[2], x[3]);
        a.model.inputs = InputTrack {
            t_ref: a.time,
            value: u,
            rate: self.model.inputs.rate,
        };
        let dx = a.derivatives()?;
        let t = a.time;
        let p = a
            .model
            .point(t, &a.state)
            .map_err(|NoEquilibrium| ModelError::NoEquilibrium { t })?;
        Ok((dx, a.outputs_of(&p)))
    }
}
