//! The paper's experiment as a reusable driver: a pulsed voltage (7 V for
//! 10 s, 0 V for 15 s, two cycles, to 50 s), sampled on an output grid, with
//! the per-cycle figures the paper reports.
//!
//! The FMU, the CLI and the studies all run this protocol; it only uses the
//! physics' public API, so any implementation of a step function (native or
//! through an FMU) can be driven the same way.

use crate::{Actuator, Inputs, ModelError, Outputs};
use serde::{Deserialize, Serialize};

/// A pulsed-voltage protocol.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Protocol {
    /// Voltage while on (V).
    pub voltage: f64,
    /// Length of each heating pulse (s).
    pub on_time: f64,
    /// Cooling time after each pulse (s).
    pub off_time: f64,
    /// Number of pulses.
    pub cycles: u32,
    /// End of the run (s).
    pub stop_time: f64,
    /// Output (communication) step (s).
    pub output_step: f64,
}

impl Default for Protocol {
    /// The paper's 7 V two-cycle experiment.
    fn default() -> Self {
        Self {
            voltage: 7.0,
            on_time: 10.0,
            off_time: 15.0,
            cycles: 2,
            stop_time: 50.0,
            output_step: 0.01,
        }
    }
}

impl Protocol {
    fn period(&self) -> f64 {
        self.on_time + self.off_time
    }

    /// The voltage applied on [t, next grid point).
    pub fn voltage_at(&self, t: f64) -> f64 {
        let k = (t / self.period()).floor();
        let on = k >= 0.0 && k < f64::from(self.cycles) && t - k * self.period() < self.on_time;
        if on {
            self.voltage
        } else {
            0.0
        }
    }

    /// Times at which the voltage switches, inside (0, stop_time).
    pub fn switch_times(&self) -> Vec<f64> {
        (0..self.cycles)
            .flat_map(|k| {
                let start = f64::from(k) * self.period();
                [start, start + self.on_time]
            })
            .filter(|&t| t > 0.0 && t < self.stop_time)
            .collect()
    }

    /// The communication points: every multiple of the output step and every
    /// switch time, sorted, from 0 to stop_time inclusive.
    pub fn grid(&self) -> Vec<f64> {
        let n = (self.stop_time / self.output_step).round() as u64;
        let mut grid: Vec<f64> = (0..=n)
            .map(|k| (k as f64 * self.output_step).min(self.stop_time))
            .collect();
        grid.extend(self.switch_times());
        grid.push(self.stop_time);
        grid.sort_by(f64::total_cmp);
        grid.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * self.stop_time.max(1.0));
        grid
    }

    /// Which cycle a time belongs to (cycle k spans [k·period, (k+1)·period),
    /// the last one runs to the end).
    pub fn cycle_of(&self, t: f64) -> usize {
        let k = (t / self.period()).floor().max(0.0) as usize;
        k.min(self.cycles.max(1) as usize - 1)
    }

    /// Checks the protocol is runnable.
    pub fn validate(&self) -> Result<(), String> {
        let ok = self.voltage.is_finite()
            && self.on_time > 0.0
            && self.off_time >= 0.0
            && self.cycles >= 1
            && self.stop_time > 0.0
            && self.output_step > 0.0
            && self.stop_time.is_finite()
            && self.output_step <= self.stop_time;
        if ok {
            Ok(())
        } else {
            Err(format!("invalid protocol: {self:?}"))
        }
    }
}

/// One output sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub time: f64,
    pub voltage: f64,
    pub outputs: Outputs,
}

/// The figures the paper reports for each cycle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CycleFigures {
    /// Peak muscle force (N).
    pub peak_force: f64,
    /// Peak wire temperature (K).
    pub peak_temperature: f64,
    /// Peak stress (Pa).
    pub peak_stress: f64,
    /// Peak stroke (m).
    pub peak_stroke: f64,
    /// Minimum martensite fraction (1).
    pub min_martensite_fraction: f64,
    /// Wire temperature when the cycle starts (K).
    pub start_temperature: f64,
}

/// Accumulates per-cycle figures from a stream of samples.
#[derive(Clone, Debug)]
pub struct Summary {
    protocol: Protocol,
    cycles: Vec<CycleFigures>,
}

impl Summary {
    /// An empty summary for a protocol.
    pub fn new(protocol: Protocol) -> Self {
        Self {
            protocol,
            cycles: Vec::new(),
        }
    }

    /// Takes one sample into account.
    pub fn add(&mut self, s: &Sample) {
        let k = self.protocol.cycle_of(s.time);
        let o = &s.outputs;
        while self.cycles.len() <= k {
            self.cycles.push(CycleFigures {
                peak_force: f64::NEG_INFINITY,
                peak_temperature: f64::NEG_INFINITY,
                peak_stress: f64::NEG_INFINITY,
                peak_stroke: f64::NEG_INFINITY,
                min_martensite_fraction: f64::INFINITY,
                start_temperature: o.wire_temperature,
            });
        }
        let c = &mut self.cycles[k];
        c.peak_force = c.peak_force.max(o.muscle_force);
        c.peak_temperature = c.peak_temperature.max(o.wire_temperature);
        c.peak_stress = c.peak_stress.max(o.stress);
        c.peak_stroke = c.peak_stroke.max(o.stroke);
        c.min_martensite_fraction = c.min_martensite_fraction.min(o.martensite_fraction);
    }

    /// The figures of each cycle seen so far.
    pub fn cycles(&self) -> &[CycleFigures] {
        &self.cycles
    }
}

/// Runs the protocol on a native actuator from its current state (t = 0),
/// calling `on_sample` at every grid point (t = 0 included). The ambient
/// temperature and load stay at `ambient` and `load`.
pub fn run(
    actuator: &mut Actuator,
    protocol: &Protocol,
    ambient: f64,
    load: f64,
    mut on_sample: impl FnMut(&Sample),
) -> Result<(), ModelError> {
    let grid = protocol.grid();
    for (i, &t) in grid.iter().enumerate() {
        if i > 0 {
            actuator.advance_to(t)?;
        }
        let voltage = protocol.voltage_at(t);
        actuator.set_inputs(Inputs {
            voltage,
            ambient_temperature: ambient,
            load_force: load,
            air_velocity: 0.0,
        })?;
        on_sample(&Sample {
            time: t,
            voltage,
            outputs: actuator.outputs(),
        });
    }
    Ok(())
}
