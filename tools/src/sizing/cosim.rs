//! The closed-loop run of one candidate: open, hold, close, with the
//! damper coupled through the linkage every communication step, as an FMI
//! master would run the `.fmu` (the same calls in the same order:
//! tests/python/test_size.py repeats it through fmpy and checks the
//! numbers).
//!
//! Each step at t: read the outputs and the compliance c = −∂stroke/∂F_L;
//! settle the blade against the free stroke stroke + c F; pick the voltage;
//! set voltage, ambient, load and air velocity at once; advance by h.
//! The controller is a thermostat on the wire temperature ([`Thermostat`]:
//! the steady power at the working temperature, plus proportional and
//! integral action, within the most the supply and the power budget give,
//! V = √(P R)): it **opens** and **holds** the blade by holding the wire at
//! the candidate's working temperature (the blade is open once within
//! [`ARRIVAL`] of the stop; the holding power is measured over the hold
//! time), and **closes** at 0 V (the fail-safe: what a power cut does)
//! until within [`ARRIVAL`] of closed.

use super::damper::Linkage;
use super::request::{Request, ARRIVAL};
use super::screen;
use super::space::Candidate;
use crate::studies::evaluate::solver_config;
use sma_model::wire::{joule_power, Wire};
use sma_model::{Actuator, Inputs, ModelError, Outputs};

/// The thermostat's closed-loop time constant (s): its gain is C / this.
pub const CONTROL_TIME: f64 = 2.0;

/// The thermostat's integral time (s).
pub const INTEGRAL_TIME: f64 = 10.0;

/// One communication point as the master saw it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// t (s).
    pub time: f64,
    /// The voltage set at t (V).
    pub voltage: f64,
    /// The cable tension set at t (N).
    pub load_force: f64,
    /// θ (rad).
    pub angle: f64,
    /// The outputs after the inputs were set.
    pub stroke: f64,
    pub wire_temperature: f64,
    pub stress: f64,
    pub power: f64,
    pub electrical_energy: f64,
}

/// What a run measured (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Figures {
    pub open_time: f64,
    pub close_time: f64,
    /// Electrical energy from the command to open (J).
    pub opening_energy: f64,
    /// Mean power over the hold (W).
    pub holding_power: f64,
    pub peak_power: f64,
    pub peak_current: f64,
    pub peak_stress: f64,
    pub peak_temperature: f64,
}

/// A limit the run did not keep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Missed {
    /// The blade was not open at the opening time; the angle it reached (rad).
    OpenTime(f64),
    /// Not closed at the closing time; the angle it was at (rad).
    CloseTime(f64),
    Stress,
    Temperature,
    Power,
    /// The model stopped (no equilibrium, the solver failed).
    Model,
}

/// A run: its figures, the limit it missed if any, its samples if recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub figures: Figures,
    pub missed: Option<Missed>,
    pub samples: Vec<Sample>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Open,
    /// Holding since `since` (s; the energy then, J).
    Hold {
        since: f64,
        energy: f64,
    },
    /// Closing since (s).
    Close(f64),
}

/// A sampled PI thermostat on the wire temperature with feedforward of the
/// steady power, in watts; integrates only while its output is not clipped
/// (no wind-up while the wire heats at full power).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thermostat {
    /// T_w (K).
    pub target: f64,
    /// The steady loss at T_w in the run's air (W).
    pub feedforward: f64,
    /// K_p = C / [`CONTROL_TIME`] (W/K), C the pack's heat capacity.
    pub gain: f64,
    /// K_i = K_p / [`INTEGRAL_TIME`] (W/(K·s)).
    pub integral_gain: f64,
    /// The integral term (W).
    pub integral: f64,
}

impl Thermostat {
    /// The thermostat of `candidate` at `ambient` (K).
    pub fn new(candidate: &Candidate, request: &Request, ambient: f64) -> Self {
        let p = candidate.parameters(request, ambient);
        let target = candidate.working_temperature;
        let gain = Wire::new(&p).heat_capacity / CONTROL_TIME;
        Self {
            target,
            feedforward: screen::steady_loss(&p, request, target),
            gain,
            integral_gain: gain / INTEGRAL_TIME,
            integral: 0.0,
        }
    }

    /// The power (W) to apply for the next `step` (s) at wire temperature
    /// `temperature` (K), at most `limit` (W).
    pub fn power(&mut self, temperature: f64, limit: f64, step: f64) -> f64 {
        let error = self.target - temperature;
        let raw = self.feedforward + self.gain * error + self.integral;
        let power = raw.clamp(0.0, limit);
        if power == raw {
            self.integral += self.integral_gain * error * step;
        }
        power
    }
}

/// The voltage of the thermostat's power at the present outputs: the most
/// the supply and the budget allow is min(P_max, V_s²/R).
fn drive(request: &Request, thermostat: &mut Thermostat, y: &Outputs) -> f64 {
    let r = y.resistance;
    let limit = request
        .power_budget
        .min(joule_power(request.supply_voltage, r));
    (thermostat.power(y.wire_temperature, limit, request.step) * r).sqrt()
}

/// Runs `candidate` open-hold-close at `ambient` (K); `record` keeps the
/// samples.
pub fn run(candidate: &Candidate, request: &Request, ambient: f64, record: bool) -> Run {
    let mut out = Run {
        figures: Figures::default(),
        missed: None,
        samples: Vec::new(),
    };
    if let Err(missed) = drive_loop(candidate, request, ambient, record, &mut out) {
        out.missed = Some(missed);
    }
    out
}

/// What the phase machine says at one point: go on in a phase, or done.
enum Next {
    Go(Phase),
    Finished,
}

/// The open-hold-close sequence at time `t`: records the open and close
/// times and the holding power in `f` as they happen; a missed time or
/// peak limit is the run's [`Missed`].
fn next_phase(
    phase: Phase,
    (t, angle, energy): (f64, f64, f64),
    request: &Request,
    f: &mut Figures,
) -> Result<Next, Missed> {
    let rotation = request.damper.rotation;
    let next = match phase {
        Phase::Open if angle >= (1.0 - ARRIVAL) * rotation => {
            f.open_time = t;
            f.opening_energy = energy;
            Phase::Hold { since: t, energy }
        }
        Phase::Open if t >= request.open_time => return Err(Missed::OpenTime(angle)),
        Phase::Hold { since, energy: e0 } if t >= since + request.hold_time => {
            f.holding_power = (energy - e0) / (t - since);
            Phase::Close(t)
        }
        Phase::Close(since) if angle <= ARRIVAL * rotation => {
            f.close_time = t - since;
            check_peaks(f, request)?;
            return Ok(Next::Finished);
        }
        Phase::Close(since) if t - since >= request.close_time => {
            return Err(Missed::CloseTime(angle))
        }
        other => other,
    };
    Ok(Next::Go(next))
}

/// The run's peaks so far, with the outputs just after the inputs were set.
fn add_peaks(f: &mut Figures, now: &Outputs) {
    f.peak_power = f.peak_power.max(now.power);
    f.peak_current = f.peak_current.max(now.current.abs());
    f.peak_stress = f.peak_stress.max(now.stress);
    f.peak_temperature = f.peak_temperature.max(now.wire_temperature);
}

fn drive_loop(
    candidate: &Candidate,
    request: &Request,
    ambient: f64,
    record: bool,
    out: &mut Run,
) -> Result<(), Missed> {
    let model = |_: ModelError| Missed::Model;
    let p = candidate.parameters(request, ambient);
    // The FMU's default relative_tolerance, so the .fmu reruns the same bits.
    let mut a = Actuator::new(p, solver_config(1e-8)).map_err(model)?;
    let linkage = Linkage {
        damper: request.damper,
        ratio: candidate.lever_ratio,
    };
    let mut thermostat = Thermostat::new(candidate, request, ambient);
    let (mut angle, mut force, mut phase) = (0.0, 0.0, Phase::Open);
    let mut t = 0.0;
    loop {
        let (y, energy) = a.outputs_and_energy();
        let energy = energy.electrical;
        let compliance = -a.input_sensitivities().stroke_by_load;
        let settled = linkage.settle(y.stroke + compliance * force, compliance, angle);
        (angle, force) = (settled.angle, settled.force);
        phase = match next_phase(phase, (t, angle, energy), request, &mut out.figures)? {
            Next::Go(phase) => phase,
            Next::Finished => return Ok(()),
        };
        let voltage = match phase {
            Phase::Open | Phase::Hold { .. } => drive(request, &mut thermostat, &y),
            Phase::Close(_) => 0.0,
        };
        a.set_inputs(Inputs {
            voltage,
            ambient_temperature: ambient,
            load_force: force,
            air_velocity: request.air_velocity,
        })
        .map_err(model)?;
        let now = a.outputs();
        add_peaks(&mut out.figures, &now);
        if record {
            out.samples.push(Sample {
                time: t,
                voltage,
                load_force: force,
                angle,
                stroke: now.stroke,
                wire_temperature: now.wire_temperature,
                stress: now.stress,
                power: now.power,
                electrical_energy: energy,
            });
        }
        // t + h, as the FMU's fmi2DoStep(t, h) computes its end.
        t += request.step;
        a.advance_to(t).map_err(model)?;
    }
}

/// The peaks of a finished run against the request's limits.
fn check_peaks(f: &Figures, request: &Request) -> Result<(), Missed> {
    if f.peak_stress > request.design_stress {
        return Err(Missed::Stress);
    }
    if f.peak_temperature > request.max_wire_temperature {
        return Err(Missed::Temperature);
    }
    if f.peak_power > request.power_budget * (1.0 + 1e-9) {
        return Err(Missed::Power);
    }
    Ok(())
}
