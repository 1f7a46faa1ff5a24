//! The model part of an instance: parameters, inputs, time and the
//! actuator, with the rules for reading and writing variables. This is what
//! an FMU state saves; it knows nothing of C, loggers or call masks.

use super::machine::{Interface, Mode};
use super::outcome::{Failure, Outcome};
use super::settings::{LimitAction, Settings, TOLERANCE_RANGE};
use super::small::Small;
use super::variables::{binding, Binding, Input, Var, STATES};
use radau5::float::{positive_finite, Readable};
use radau5::SolverConfig;
use serde::{Deserialize, Serialize};
use sma_model::actuator::exchange::{INDICATORS, STATES as NX};
use sma_model::limits::{self, Limit, LimitSet};
use sma_model::wire::{joule_power, Wire};
use sma_model::{Actuator, Branch, EnergyBalance, Inputs, Outputs, Parameters};
use std::borrow::Cow;
use std::cmp::Ordering;

mod early;
pub use early::{Handles, EARLY_RETURN_TOLERANCE};
mod exchange;
mod partials;

/// The largest |derivative| fmi2SetRealInputDerivatives accepts, in SI
/// units per second (V/s, K/s, N/s). Far beyond anything physical for this
/// actuator (a 1 s ramp of 1e12 V or N), yet small enough that the output
/// derivatives computed from it stay finite.
pub const MAX_INPUT_RATE: f64 = 1e12;

/// Relative tolerance on the communication point (then the instance time
/// is used, so rounding in the master's time cannot make the FMU drift).
const TIME_MATCH: f64 = 1e-12;

/// Everything needed to continue a simulation bit-identically (an FMU
/// state in memory is a copy; its byte form is a `snapshot::Snapshot`).
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    pub mode: Mode,
    pub settings: Settings,
    /// The inputs now (after a ramp: their values at the current time).
    pub inputs: Inputs,
    /// Their first derivatives (fmi2SetRealInputDerivatives), until the
    /// input's value is set again.
    pub rates: Inputs,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The communication time (s).
    pub time: f64,
    /// The model, from fmi2ExitInitializationMode on.
    pub actuator: Option<Actuator>,
    /// |voltage| is above `max_voltage` and the warning has been given.
    pub over_voltage: bool,
    /// `limit_exceeded`: the limits passed at the end of the last step (of
    /// a discarded step: those that discarded it).
    pub limit_exceeded: LimitSet,
    /// A step was discarded at a limit (`limit_action` = discard): no
    /// smaller step cures that, so fmi2Terminated answers true.
    pub terminated: bool,
    /// Model Exchange instances only.
    pub exchange: Option<Exchange>,
}

/// What only a Model Exchange instance has.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Exchange {
    /// z_i > 0 at the last event (or at the end of initialization), for
    /// every indicator (the kinetic ones decide the branch switch).
    pub relations: [bool; INDICATORS],
    /// The first kinetic indicator whose relation had changed at
    /// fmi2EnterEventMode: the crossing fmi2NewDiscreteStates handles.
    pub pending: Option<usize>,
    /// A load step in Event Mode moved the stress state (elastic jump):
    /// reported as valuesOfContinuousStatesChanged.
    pub states_changed: bool,
    /// The state limits crossed and reported at the last event; one is
    /// reported again only after the state has been back within it (at an
    /// event or an accepted integrator step).
    pub reported: LimitSet,
}

/// What a completed step reports: the branch before and after, and the
/// warning for the limits it newly crossed (`limit_action` = warn).
pub struct StepReport {
    pub branches: (Branch, Branch),
    pub warning: Option<String>,
}

/// The model quantities at one instant, computed once per get call.
struct Values {
    outputs: Outputs,
    energy: EnergyBalance,
    branch: Branch,
}

impl Simulation {
    /// The instance as fmi2Instantiate (and fmi2Reset) leaves it: every
    /// variable at its start value from modelDescription.xml.
    pub fn start() -> Self {
        let zero = Inputs {
            voltage: 0.0,
            ambient_temperature: 0.0,
            load_force: 0.0,
            air_velocity: 0.0,
        };
        let mut sim = Self {
            mode: Mode::Instantiated,
            settings: Settings::unset(Parameters::table1()),
            inputs: zero,
            rates: zero,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            actuator: None,
            over_voltage: false,
            exchange: None,
            limit_exceeded: LimitSet::NONE,
            terminated: false,
        };
        for var in Var::ALL {
            if let Some(start) = var.start_value() {
                sim.store(var, start);
            }
        }
        sim.settings.tolerance_set = false;
        sim
    }

    /// [`Self::start`] for an instance of `interface`.
    pub fn start_as(interface: Interface) -> Self {
        let mut sim = Self::start();
        if interface == Interface::ModelExchange {
            sim.exchange = Some(Exchange::default());
        }
        sim
    }

    /// fmi2SetupExperiment; returns the warning text when the tolerance was
    /// clamped to [`TOLERANCE_RANGE`].
    pub fn setup(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome<Option<String>> {
        if !start.is_finite() {
            return Err(Failure::error(format!(
                "startTime must be finite, got {start}"
            )));
        }
        if let Some(stop) = stop.filter(|s| !(s.is_finite() && *s >= start)) {
            return Err(Failure::error(format!(
                "stopTime {stop} is not a time after startTime {start}"
            )));
        }
        if let Some(tol) = tolerance.filter(|t| !t.is_finite()) {
            return Err(Failure::error(format!(
                "tolerance must be a finite number, got {tol}"
            )));
        }
        // A relative_tolerance set by the importer wins over this one, which
        // is then neither used nor warned about.
        let mut warning = None;
        if let (Some(t), false) = (tolerance, self.settings.tolerance_set) {
            let (lo, hi) = TOLERANCE_RANGE;
            let clamped = t.clamp(lo, hi);
            if clamped != t {
                warning = Some(format!(
                    "tolerance {t:e} is outside the integrator's range [{lo:e}, {hi:e}]; it runs \
                     at {clamped:e}"
                ));
            }
            self.settings.relative_tolerance = clamped;
        }
        self.start_time = start;
        self.time = start;
        self.stop_time = stop;
        Ok(warning)
    }

    /// The Real values of `vars`.
    pub fn get_reals(&self, vars: &[Var]) -> Outcome<Small<f64>> {
        let (mut values, mut derivatives) = (None, None);
        let each = vars
            .iter()
            .map(|&var| self.get_real(var, &mut values, &mut derivatives));
        Small::try_collect(each, 0.0)
    }

    /// One Real value; `values` and `derivatives` are filled on first use,
    /// so one get call evaluates the model (and its derivatives) once.
    fn get_real(
        &self,
        var: Var,
        values: &mut Option<Values>,
        derivatives: &mut Option<[f64; NX]>,
    ) -> Outcome<f64> {
        real_only(var, "fmi2GetInteger")?;
        let mut settings = self.settings;
        let mut inputs = self.inputs;
        Ok(match binding(var) {
            Binding::Time => self.time,
            Binding::Input(i) => *i.slot(&mut inputs),
            Binding::Parameter(slot) => *slot(&mut settings),
            Binding::Output { value, .. } => value(&self.values(values)?.outputs),
            Binding::Local(value) => {
                let v = self.values(values)?;
                value(&v.outputs, &v.energy)
            }
            Binding::Derivative(row) => match derivatives {
                Some(dx) => dx[row],
                None => {
                    let dx = self.view()?.derivatives();
                    derivatives.insert(dx.map_err(|e| Failure::discard(e.to_string()))?)[row]
                }
            },
            Binding::Branch | Binding::Count(_) | Binding::LimitExceeded | Binding::LimitAction => {
                unreachable!("Integer variables")
            }
        })
    }

    /// The Integer values of `vars`.
    pub fn get_integers(&self, vars: &[Var]) -> Outcome<Vec<i32>> {
        let mut values = None;
        let mut settings = self.settings;
        let mut one = |var: Var| match binding(var) {
            Binding::Branch => Ok(self.values(&mut values)?.branch as i32),
            Binding::LimitExceeded => Ok(i32::from(self.limit_exceeded.0)),
            Binding::LimitAction => Ok(self.settings.limit_action as i32),
            // Set from a non-negative fmi2Integer, so it fits.
            Binding::Count(slot) => Ok(i32::try_from(*slot(&mut settings)).unwrap_or(i32::MAX)),
            _ => Err(wrong_type(var, "fmi2GetReal")),
        };
        vars.iter().map(|&v| one(v)).collect()
    }

    /// The model values, computed on first use.
    fn values<'a>(&self, cache: &'a mut Option<Values>) -> Outcome<&'a Values> {
        if cache.is_none() {
            let a = self.view()?;
            let (outputs, energy) = a.outputs_and_energy();
            *cache = Some(Values {
                outputs,
                energy,
                branch: a.branch(),
            });
        }
        Ok(cache.as_ref().expect("just filled"))
    }

    /// The actuator, or in Initialization Mode the one the current values
    /// would give (so outputs can be read before the start, as FMI allows).
    fn view(&self) -> Outcome<Cow<'_, Actuator>> {
        match &self.actuator {
            Some(a) => Ok(Cow::Borrowed(a)),
            None => self.build().map(Cow::Owned),
        }
    }

    /// Sets Real variables, all or nothing (fmi2SetReal): every value is
    /// checked before any is stored, and the inputs take effect together
    /// ([`Self::apply_inputs`]); if that fails, the inputs are as they were.
    /// (Parameters can be set only before the model exists, where applying
    /// cannot fail.) No copy of the whole simulation: this runs at every
    /// communication step of a master.
    pub fn set_reals(&mut self, vars: &[Var], values: &[f64]) -> Outcome {
        for (&var, &value) in vars.iter().zip(values) {
            self.check_real(var, value)?;
        }
        let (inputs, rates) = (self.inputs, self.rates);
        for (&var, &value) in vars.iter().zip(values) {
            self.store(var, value);
        }
        self.apply_inputs().inspect_err(|_| {
            (self.inputs, self.rates) = (inputs, rates);
        })
    }

    /// Whether `value` may be stored in the Real variable `var` now.
    fn check_real(&self, var: Var, value: f64) -> Outcome {
        real_only(var, "fmi2SetInteger")?;
        self.settable(var)?;
        if !value.is_finite() {
            let name = var.spec().name;
            return Err(Failure::error(format!(
                "`{name}` must be finite, got {value}"
            )));
        }
        Ok(())
    }

    /// Sets an Integer variable (the counts `branches`, `hierarchy_levels`
    /// and `level[k].branches`): a negative value is an error at once, the
    /// range is checked at fmi2ExitInitializationMode.
    pub fn set_integer(&mut self, var: Var, value: i32) -> Outcome {
        if var.is_real() {
            return Err(wrong_type(var, "fmi2SetReal"));
        }
        self.settable(var)?;
        let slot = match binding(var) {
            Binding::Count(slot) => slot,
            Binding::LimitAction => return self.set_limit_action(value),
            _ => unreachable!("an Integer that can be set is a count or limit_action"),
        };
        let Ok(count) = u32::try_from(value) else {
            return Err(Failure::error(format!(
                "`{}` must be at least 1, got {value}",
                var.spec().name
            )));
        };
        *slot(&mut self.settings) = count;
        Ok(())
    }

    /// Sets `limit_action` (1 warn, 2 discard).
    fn set_limit_action(&mut self, value: i32) -> Outcome {
        let Some(action) = LimitAction::from_i32(value) else {
            return Err(Failure::error(format!(
                "`limit_action` must be 1 (warn) or 2 (discard), got {value}"
            )));
        };
        self.settings.limit_action = action;
        Ok(())
    }

    /// Whether `var` may be set now: inputs always, parameters before the
    /// end of initialization, nothing else ever.
    fn settable(&self, var: Var) -> Outcome {
        let spec = var.spec();
        match spec.causality {
            "input" => Ok(()),
            "parameter" if matches!(self.mode, Mode::Instantiated | Mode::InitializationMode) => {
                Ok(())
            }
            "parameter" => Err(Failure::error(format!(
                "`{}` is a fixed parameter: it cannot be changed after initialization",
                spec.name
            ))),
            causality => Err(Failure::error(format!(
                "`{}` has causality {causality}: it cannot be set",
                spec.name
            ))),
        }
    }

    /// Stores a value; setting an input's value clears its derivative.
    fn store(&mut self, var: Var, value: f64) {
        match binding(var) {
            Binding::Input(i) => {
                *i.slot(&mut self.inputs) = value;
                *i.slot(&mut self.rates) = 0.0;
            }
            Binding::Parameter(slot) => {
                *slot(&mut self.settings) = value;
                self.settings.tolerance_set |= var == Var::RelativeTolerance;
            }
            Binding::Count(slot) => *slot(&mut self.settings) = value as u32,
            Binding::LimitAction => {
                self.settings.limit_action =
                    LimitAction::from_i32(value as i32).expect("a valid start value")
            }
            _ => unreachable!("only inputs and parameters are stored"),
        }
    }

    /// fmi2SetRealInputDerivatives for one input.
    pub fn set_input_rate(&mut self, var: Var, order: i32, value: f64) -> Outcome {
        let name = var.spec().name;
        let Binding::Input(input) = binding(var) else {
            return Err(Failure::error(format!(
                "`{name}` is not an input: only inputs have derivatives"
            )));
        };
        if order != 1 {
            return Err(Failure::error(format!(
                "derivative order {order} of `{name}` is not supported (only 1: inputs ramp linearly)"
            )));
        }
        if !value.is_finite() {
            return Err(Failure::error(format!(
                "the derivative of `{name}` must be finite, got {value}"
            )));
        }
        if value.abs() > MAX_INPUT_RATE {
            return Err(Failure::error(format!(
                "the derivative of `{name}` must be at most {MAX_INPUT_RATE:e} per second in \
                 magnitude (SI units), got {value}"
            )));
        }
        *input.slot(&mut self.rates) = value;
        Ok(())
    }

    /// Hands the inputs and their derivatives to the model, if it exists.
    /// In Continuous-Time Mode the branch stays frozen and a load step
    /// (`load_force`, a continuous input the standard lets the importer
    /// set there) waits for the next event, where the stress may jump: the
    /// model keeps the load in force at the last event until then, and
    /// fmi2CompletedIntegratorStep asks for that event. A load step the
    /// model could not take up now is refused at once.
    pub fn apply_inputs(&mut self) -> Outcome {
        let (inputs, rates) = (self.inputs, self.rates);
        let frozen = self.mode == Mode::ContinuousTimeMode;
        let Some(a) = &mut self.actuator else {
            return Ok(());
        };
        if frozen {
            let in_force = Inputs {
                load_force: a.inputs().load_force,
                ..inputs
            };
            if in_force.load_force != inputs.load_force {
                a.clone().set_input_track(inputs, rates).map_err(|e| {
                    Failure::error(format!("load_force = {} N: {e}", inputs.load_force))
                })?;
            }
            return a.set_inputs_frozen(in_force, rates).map_err(Failure::error);
        }
        let before = a.inputs();
        a.set_input_track(inputs, rates)
            .map_err(|e| Failure::error(e.to_string()))?;
        if a.inputs() != before {
            self.inputs_changed_at_event(inputs.load_force != before.load_force);
        }
        Ok(())
    }

    /// Checks a snapshot restored from bytes (fmi2DeSerializeFMUstate): a
    /// payload with a valid checksum can still be inconsistent. Times and
    /// inputs must be finite, input derivatives within [`MAX_INPUT_RATE`];
    /// with a model, the settings must pass the checks of
    /// fmi2ExitInitializationMode, the model's parameters must be the
    /// settings' ones, and the model must pass [`Actuator::check`] (derived
    /// constants, finite state, an equilibrium) and agree with the instance
    /// on time and inputs. Before initialization the settings are checked
    /// at fmi2ExitInitializationMode as usual.
    pub fn check_restored(&self) -> Result<(), String> {
        let mut times = vec![("time", self.time), ("start_time", self.start_time)];
        times.extend(self.stop_time.map(|s| ("stop_time", s)));
        if let Some((name, v)) = times.iter().find(|(_, v)| !v.is_finite()) {
            return Err(format!("`{name}` = {v} is not finite"));
        }
        if matches!(self.stop_time, Some(stop) if stop < self.start_time) {
            return Err("stop_time is before start_time".into());
        }
        let (u, r) = (self.inputs, self.rates);
        for (name, v, rate) in [
            ("voltage", u.voltage, r.voltage),
            (
                "ambient_temperature",
                u.ambient_temperature,
                r.ambient_temperature,
            ),
            ("load_force", u.load_force, r.load_force),
            ("air_velocity", u.air_velocity, r.air_velocity),
        ] {
            if !v.is_finite() || !(rate.abs() <= MAX_INPUT_RATE) {
                return Err(format!(
                    "input `{name}` = {v} with derivative {rate}: not finite or out of range"
                ));
            }
        }
        let Some(a) = &self.actuator else {
            return Ok(());
        };
        let s = &self.settings;
        check_tolerance(s.relative_tolerance)?;
        let p = &s.params;
        for (name, v) in [
            ("max_wire_temperature", p.max_wire_temperature),
            ("max_voltage", p.max_voltage),
            ("yield_stress", p.yield_stress),
        ] {
            if !positive_finite(v) {
                return Err(format!("parameter `{name}` = {v}: must be finite and > 0"));
            }
        }
        a.check().map_err(|e| e.to_string())?;
        let mut params = s.params;
        params.ambient_temperature = a.params().ambient_temperature;
        if params != *a.params() {
            return Err("the model's parameters are not the instance's parameters".into());
        }
        if !(params.max_wire_temperature > params.ambient_temperature) {
            return Err(format!(
                "parameter `max_wire_temperature` = {} K is not above the initial wire \
                 temperature {} K",
                params.max_wire_temperature, params.ambient_temperature
            ));
        }
        let elapsed = self.time - self.start_time;
        if (elapsed - a.time()).abs() > TIME_MATCH * self.time.abs().max(1.0) {
            return Err(format!(
                "the model time {} s does not match the instance time {} s (start {} s)",
                a.time(),
                self.time,
                self.start_time
            ));
        }
        // Model Exchange: a load set in Continuous-Time Mode may be pending
        // (until fmi2NewDiscreteStates).
        let mut model_inputs = a.inputs();
        if self.exchange.is_some() {
            model_inputs.load_force = self.inputs.load_force;
        }
        if model_inputs != self.inputs {
            return Err("the model's inputs are not the instance's inputs".into());
        }
        let mut probe = a.clone();
        probe
            .set_input_track(self.inputs, self.rates)
            .map_err(|e| e.to_string())?;
        Ok(())
    }

    /// fmi2ExitInitializationMode: the model from the values set so far
    /// (Model Exchange: with the relations of the initial event).
    pub fn exit_initialization(&mut self) -> Outcome {
        self.actuator = Some(self.build()?);
        if self.is_model_exchange() {
            self.freeze_relations()?;
        }
        Ok(())
    }

    /// The actuator from the settings: the wire starts at the ambient input.
    fn build(&self) -> Outcome<Actuator> {
        let s = &self.settings;
        let mut params = s.params;
        params.ambient_temperature = self.inputs.ambient_temperature;
        // Written so that NaN fails too.
        if params
            .max_wire_temperature
            .partial_cmp(&params.ambient_temperature)
            != Some(Ordering::Greater)
        {
            return Err(Failure::error(format!(
                "parameter `max_wire_temperature`: must be above the initial wire temperature \
                 (the input ambient_temperature = {} K), got {} K",
                params.ambient_temperature, params.max_wire_temperature
            )));
        }
        for (name, value, unit) in [
            ("max_voltage", params.max_voltage, "V"),
            ("yield_stress", params.yield_stress, "Pa"),
        ] {
            if !(value > 0.0) {
                return Err(Failure::error(format!(
                    "parameter `{name}`: must be > 0 {unit}, got {value} {unit}"
                )));
            }
        }
        check_tolerance(s.relative_tolerance).map_err(Failure::error)?;
        let config = SolverConfig {
            rtol: s.relative_tolerance,
            // The state is in K, MPa and J: one tolerance fits all.
            atol: s.relative_tolerance,
            ..SolverConfig::default()
        };
        let fail = |e: sma_model::ModelError| Failure::error(e.to_string());
        let mut a = Actuator::new(params, config).map_err(fail)?;
        a.set_input_track(self.inputs, self.rates).map_err(fail)?;
        let sigma = a.outputs().stress;
        if !(sigma.abs() < params.yield_stress) {
            return Err(Failure::error(format!(
                "parameter `yield_stress`: must be above the initial wire stress, {sigma} Pa \
                 ({} MPa, from the spring preload and load_force = {} N), got {} Pa",
                sigma / 1e6,
                self.inputs.load_force,
                params.yield_stress
            )));
        }
        Ok(a)
    }

    /// fmi2DoStep: integrates exactly to `t + h`, in place with one
    /// backup. On a model failure the instance stays at `t` (the last
    /// successful time) and the failure is a Discard; a non-finite value is
    /// an Error; a validity limit is handled as `limit_action` says.
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome<StepReport> {
        let target = self.check_step(t, h)?;
        let a = self.actuator.as_mut().expect("StepComplete has a model");
        let backup = a.clone();
        if let Err(f) = advance(a, target - self.start_time, self.time, target) {
            self.actuator = Some(backup);
            return Err(f);
        }
        self.finish_step(backup, target)
    }

    /// The end of a step to `target`, the actuator there (`backup`: as it
    /// was at the step's start, restored if the limits refuse the step).
    fn finish_step(&mut self, backup: Actuator, target: f64) -> Outcome<StepReport> {
        let before = backup.branch();
        let a = self.actuator.as_ref().expect("StepComplete has a model");
        let (y, energy) = a.outputs_and_energy();
        let voltage = a.inputs().voltage;
        let after = a.branch();
        let newly = match self.check_limits(&y, &energy, voltage, target) {
            Ok(newly) => newly,
            Err(f) => {
                self.actuator = Some(backup);
                return Err(f);
            }
        };
        let a = self.actuator.as_ref().expect("kept");
        self.inputs = a.inputs();
        self.time = target;
        let warning = (!newly.is_empty()).then(|| self.limit_warning(newly, &y, voltage));
        Ok(StepReport {
            branches: (before, after),
            warning,
        })
    }

    /// The guard rails at the end of a step to `target`: every value
    /// finite (else an Error), then the validity limits of
    /// [`limits::check`]. Sets `limit_exceeded`; with `limit_action` =
    /// discard a state limit is a Discard and sets `terminated`, with warn
    /// it returns the state limits crossed anew (warned once per crossing).
    /// Formats nothing unless the step fails.
    fn check_limits(
        &mut self,
        y: &Outputs,
        energy: &EnergyBalance,
        voltage: f64,
        target: f64,
    ) -> Outcome<LimitSet> {
        self.check_finite(y, energy, target)?;
        let p = &self.settings.params;
        let crossed = limits::check(p, y, voltage);
        let newly = crossed.newly(self.limit_exceeded).state_limits();
        self.limit_exceeded = crossed;
        let state = crossed.state_limits();
        if state.is_empty() || self.settings.limit_action == LimitAction::Warn {
            return Ok(newly);
        }
        self.terminated = true;
        let why: Vec<String> = state
            .iter()
            .map(|l| limits::describe(l, p, y, voltage))
            .collect();
        Err(Failure::discard(format!(
            "at t = {} s, {}; limit_action = discard: the instance stays at t = {} s and \
             fmi2GetBooleanStatus(fmi2Terminated) is now true (no smaller step cures a limit)",
            Readable(target),
            why.join("; "),
            Readable(self.time)
        )))
    }

    /// The guard against non-finite values at `target` (the end of a step
    /// or, in Model Exchange, an accepted state): any is an Error.
    fn check_finite(&self, y: &Outputs, energy: &EnergyBalance, target: f64) -> Outcome {
        let all = [
            y.muscle_force,
            y.stroke,
            y.wire_temperature,
            y.stress,
            y.strain,
            y.martensite_fraction,
            y.current,
            y.power,
            y.resistance,
            y.youngs_modulus,
            energy.electrical,
            energy.convective,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(Failure::error(format!(
                "the model gives a non-finite output at t = {} s; the instance stays at t = {} s",
                Readable(target),
                Readable(self.time)
            )));
        }
        Ok(())
    }

    /// The warning for the state limits `newly` crossed in a step that
    /// went on (`limit_action` = warn).
    fn limit_warning(&self, newly: LimitSet, y: &Outputs, voltage: f64) -> String {
        let p = &self.settings.params;
        let why: Vec<String> = newly
            .iter()
            .map(|l| limits::describe(l, p, y, voltage))
            .collect();
        format!(
            "at t = {} s, {}; limit_action = warn: the run goes on outside the model's validity \
             (limit_exceeded = {}; warned once until the value is back within the limit)",
            Readable(self.time),
            why.join("; "),
            self.limit_exceeded.0
        )
    }

    /// The over-voltage guard: a warning text when |voltage| has just gone
    /// above `max_voltage` (once per crossing: quiet while it stays above,
    /// re-armed when it is back within). The voltage is applied either way;
    /// its sign does not matter (Joule heating is V²/R).
    pub fn voltage_warning(&mut self) -> Option<String> {
        let v = self.inputs.voltage;
        let max = self.settings.params.max_voltage;
        let over = limits::voltage_exceeded(&self.settings.params, v);
        let crossed = over && !self.over_voltage;
        self.over_voltage = over;
        if !crossed {
            return None;
        }
        let p = &self.settings.params;
        let wire = Wire::new(p);
        let cold = joule_power(v, wire.resistance(1.0));
        let hot = joule_power(v, wire.resistance(0.0));
        let steady = wire.steady_temperature(hot, &self.inputs);
        Some(format!(
            "{} is above max_voltage = {max} V, the limit of the model's validity: \
             V^2/R = {cold:.1} W into the cold (martensite) wire, a steady temperature of about \
             {steady:.0} K in austenite; the voltage is applied (warned once until |voltage| is \
             back within the limit)",
            limits::voltage_phrase(p, v)
        ))
    }

    /// A warning text when the stress is beyond a limit now (after a load
    /// step, which the wire takes up elastically at once: beyond yield, or
    /// below zero), saying what the next fmi2DoStep will do.
    pub fn stress_warning(&self) -> Option<String> {
        let a = self.actuator.as_ref()?;
        let y = a.outputs();
        let p = &self.settings.params;
        let crossed = limits::check(p, &y, self.inputs.voltage).state_limits();
        let crossed = LimitSet(crossed.0 & (Limit::Yield.bit() | Limit::Slack.bit()));
        if crossed.is_empty() {
            return None;
        }
        let why: Vec<String> = crossed
            .iter()
            .map(|l| limits::describe(l, p, &y, self.inputs.voltage))
            .collect();
        let next = match (self.settings.limit_action, self.is_model_exchange()) {
            (LimitAction::Warn, false) => {
                "the next fmi2DoStep returns fmi2Warning (limit_action = warn)"
            }
            (LimitAction::Discard, false) => {
                "fmi2DoStep will return fmi2Discard until the load is changed (limit_action = \
                 discard)"
            }
            (LimitAction::Warn, true) => {
                "fmi2NewDiscreteStates reports it with fmi2Warning (limit_action = warn)"
            }
            (LimitAction::Discard, true) => {
                "fmi2NewDiscreteStates ends the run with terminateSimulation = true \
                 (limit_action = discard)"
            }
        };
        Some(format!(
            "load_force = {} N: {}; {next}",
            self.inputs.load_force,
            why.join("; ")
        ))
    }

    /// Checks the step's arguments; returns its end time.
    fn check_step(&self, t: f64, h: f64) -> Outcome<f64> {
        if !positive_finite(h) {
            return Err(Failure::error(format!(
                "communication step size must be > 0, got {h}"
            )));
        }
        let off = (t - self.time).abs();
        if off.is_nan() || off > TIME_MATCH * self.time.abs().max(1.0) {
            return Err(Failure::error(format!(
                "currentCommunicationPoint = {t} s is not the instance time {} s",
                self.time
            )));
        }
        let target = self.time + h;
        if let Some(stop) = self.stop_time {
            if target > stop + TIME_MATCH * stop.abs().max(1.0) {
                return Err(Failure::error(format!(
                    "the step to t = {target} s goes past stopTime = {stop} s"
                )));
            }
        }
        Ok(target)
    }

    /// fmi2GetRealOutputDerivatives: first derivatives of Real outputs.
    pub fn output_rates(&self, vars: &[Var], orders: &[i32]) -> Outcome<Vec<f64>> {
        let a = self.view()?;
        let rates = a.output_rates();
        let one = |(&var, &order): (&Var, &i32)| {
            let name = var.spec().name;
            let Binding::Output { rate, .. } = binding(var) else {
                return Err(Failure::error(format!("`{name}` is not a Real output")));
            };
            if order != 1 {
                return Err(Failure::error(format!(
                    "derivative order {order} of `{name}` is not available (maxOutputDerivativeOrder = 1)"
                )));
            }
            Ok(rate(&rates))
        };
        vars.iter().zip(orders).map(one).collect()
    }

    /// fmi2GetDirectionalDerivative: Σ_j ∂unknown_i/∂known_j · dv_j, with
    /// the unknowns Real outputs and the knowns inputs (exact); with
    /// continuous states among the knowns or state derivatives among the
    /// unknowns, see `partials`.
    pub fn directional(&self, unknowns: &[Var], knowns: &[Var], dv: &[f64]) -> Outcome<Vec<f64>> {
        let state = |k: &Var| STATES.iter().any(|s| s.0 == *k);
        let derivative = |u: &Var| matches!(binding(*u), Binding::Derivative(_));
        if knowns.iter().any(state) || unknowns.iter().any(derivative) {
            return self.partials(unknowns, knowns, dv);
        }
        let inputs = knowns.iter().map(|&k| match binding(k) {
            Binding::Input(i) => Ok(i),
            _ => Err(Failure::error(format!(
                "known `{}` is not an input (the knowns are the inputs)",
                k.spec().name
            ))),
        });
        let inputs: Vec<Input> = inputs.collect::<Outcome<_>>()?;
        if let Some(bad) = dv.iter().find(|d| !d.is_finite()) {
            return Err(Failure::error(format!("dvKnown must be finite, got {bad}")));
        }
        let s = self.view()?.input_sensitivities();
        let one = |&u: &Var| {
            let Binding::Output { feedthrough, .. } = binding(u) else {
                return Err(Failure::error(format!(
                    "unknown `{}` is not a Real output (the unknowns are the outputs)",
                    u.spec().name
                )));
            };
            Ok(inputs
                .iter()
                .zip(dv)
                .map(|(&i, d)| feedthrough.partial(i, &s) * d)
                .sum())
        };
        unknowns.iter().map(one).collect()
    }
}

fn real_only(var: Var, other: &str) -> Outcome {
    if var.is_real() {
        Ok(())
    } else {
        Err(wrong_type(var, other))
    }
}

fn wrong_type(var: Var, other: &str) -> Failure {
    let spec = var.spec();
    let article = if spec.type_name.starts_with('I') {
        "an"
    } else {
        "a"
    };
    Failure::error(format!(
        "`{}` (vr {}) is {article} {}: use {other}",
        spec.name, spec.value_reference, spec.type_name
    ))
}

/// `relative_tolerance` within [`TOLERANCE_RANGE`], as a parameter's rule.
fn check_tolerance(value: f64) -> Result<(), String> {
    let (lo, hi) = TOLERANCE_RANGE;
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(format!(
            "parameter `relative_tolerance`: must lie in [{lo:e}, {hi:e}], got {value:e}"
        ))
    }
}

/// Integrates `a` to model time `to` (the instance time `target`; the step
/// starts at instance time `from`): a failure is the step's Discard.
fn advance(a: &mut Actuator, to: f64, from: f64, target: f64) -> Outcome {
    a.advance_to(to).map_err(|e| step_failure(from, target, e))
}

/// The Discard of a step from `from` to `target` the model failed.
fn step_failure(from: f64, target: f64, e: impl std::fmt::Display) -> Failure {
    Failure::discard(format!(
        "the step from t = {} s to {} s failed: {e}; the instance stays at t = {} s",
        Readable(from),
        Readable(target),
        Readable(from)
    ))
}
