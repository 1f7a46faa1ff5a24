//! One envelope run, streamed: the actuator is stepped from sample to
//! sample and each sample is folded into the peaks, the final values and
//! the first crossing of each limit, so memory does not grow with the
//! duration (a year is 3.2e7 s).
//!
//! Samples lie on the 0.1 s grid and at every switch of the voltage. While
//! the stress or the temperature moves, every grid point is a sample (what
//! a 0.1 s sampling gives); where both rest, the gap between samples grows
//! (at most doubling, up to 60 s) as long as the rates predict less than
//! 0.01 MPa and 0.01 K of change across it. The hours a building's damper
//! sits cold then cost a few hundred samples, not 3e5.

use super::schedule::Schedule;
use sma_model::limits::{self, Limit};
use sma_model::{Actuator, Inputs, Parameters};

/// The sampling grid (s).
pub const STEP: f64 = 0.1;
/// The widest gap between samples (s).
pub const MAX_GAP: f64 = 60.0;
/// Change of the stress across a gap that keeps it from widening (Pa).
const STRESS_TOL: f64 = 1e4;
/// Change of the temperature across a gap that keeps it from widening (K).
const TEMPERATURE_TOL: f64 = 0.01;
/// Simulated time between calls of the progress callback (s).
const REPORT_EVERY: f64 = 3600.0;

/// What one run gives.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub peak_stress: f64,
    pub peak_temperature: f64,
    pub last_stress: f64,
    pub last_temperature: f64,
    /// First time each limit was crossed, in [`Limit::ALL`] order.
    pub first: [Option<f64>; 4],
    /// Samples taken.
    pub samples: u64,
}

impl Row {
    fn new() -> Self {
        Self {
            peak_stress: f64::NEG_INFINITY,
            peak_temperature: f64::NEG_INFINITY,
            last_stress: f64::NAN,
            last_temperature: f64::NAN,
            first: [None; 4],
            samples: 0,
        }
    }

    fn take(&mut self, p: &Parameters, t: f64, voltage: f64, actuator: &Actuator) {
        let y = actuator.outputs();
        self.peak_stress = self.peak_stress.max(y.stress);
        self.peak_temperature = self.peak_temperature.max(y.wire_temperature);
        self.last_stress = y.stress;
        self.last_temperature = y.wire_temperature;
        self.samples += 1;
        let crossed = limits::check(p, &y, voltage);
        for (first, l) in self.first.iter_mut().zip(Limit::ALL) {
            if first.is_none() && crossed.contains(l) {
                *first = Some(t);
            }
        }
    }
}

/// Runs `voltage` on `schedule` for `duration` s from the paper's initial
/// state (no load, ambient from `p`), at the FMU's default tolerance
/// (relative_tolerance 1e-8). `progress` is told the simulated seconds done
/// since its last call, about every simulated hour and at the end.
pub fn run(
    p: &Parameters,
    voltage: f64,
    schedule: &Schedule,
    duration: f64,
    progress: &dyn Fn(f64),
) -> Result<Row, String> {
    let mut actuator =
        Actuator::new(*p, crate::plant::solver_config(1e-8)).map_err(|e| e.to_string())?;
    let mut row = Row::new();
    let mut reported = 0.0;
    for seg in schedule.segments() {
        if seg.start >= duration {
            break;
        }
        let end = seg.end.min(duration);
        let v = if seg.on { voltage } else { 0.0 };
        actuator
            .set_inputs(Inputs {
                voltage: v,
                ambient_temperature: p.ambient_temperature,
                load_force: 0.0,
                air_velocity: 0.0,
            })
            .map_err(|e| format!("at t = {} s: {e}", seg.start))?;
        let mut t = seg.start;
        let mut gap = STEP;
        loop {
            row.take(p, t, v, &actuator);
            if t >= end {
                break;
            }
            gap = next_gap(&actuator, gap);
            let k = (t / STEP + 1e-6).floor() + (gap / STEP).floor();
            let next = if k * STEP >= end - 1e-6 {
                end
            } else {
                k * STEP
            };
            actuator
                .advance_to(next)
                .map_err(|e| format!("at t = {t} s: {e}"))?;
            t = next;
            if t - reported >= REPORT_EVERY {
                progress(t - reported);
                reported = t;
            }
            if t >= end && end < duration {
                // The next stretch takes this sample, at its voltage.
                break;
            }
        }
    }
    progress(duration - reported);
    Ok(row)
}

/// The gap to the next sample: [`STEP`] while the stress or temperature
/// moves, widening (at most doubling, up to [`MAX_GAP`]) while their rates
/// predict less than the tolerances across it.
fn next_gap(actuator: &Actuator, gap: f64) -> f64 {
    let r = actuator.output_rates();
    let allowed = (STRESS_TOL / r.stress.abs()).min(TEMPERATURE_TOL / r.wire_temperature.abs());
    let widest = (2.0 * gap).min(MAX_GAP);
    // NaN rates (never seen) keep the grid.
    if allowed >= widest {
        widest
    } else if allowed >= STEP {
        allowed
    } else {
        STEP
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    fn table1() -> Parameters {
        Parameters::preset("table1").unwrap()
    }

    /// The paper's run, and the steady 7 V: the same figures as sampling
    /// every 0.1 s everywhere (the 300 s table before sampling widened).
    #[test]
    fn figures_of_the_300_s_table() {
        let duty = Schedule::Duty {
            on: 10.0,
            period: 25.0,
        };
        let done = Cell::new(0.0);
        let r = run(&table1(), 7.0, &duty, 300.0, &|s| done.set(done.get() + s)).unwrap();
        assert_eq!(done.get(), 300.0);
        let f = |x: f64| format!("{:.1}", x / 1e6);
        assert_eq!(f(r.peak_stress), "151.6");
        assert_eq!(format!("{:.1}", r.peak_temperature - 273.15), "99.2");
        assert_eq!(r.first, [None; 4]);
        let steady = run(&table1(), 7.0, &Schedule::Steady, 300.0, &|_| ()).unwrap();
        assert_eq!(f(steady.peak_stress), "425.6");
        let t = steady.first[0].unwrap();
        assert!((24.4..24.6).contains(&t), "{t}");
        assert!(steady.samples < 3001 / 2, "{} samples", steady.samples);
    }

    /// A building day: the cold hours cost few samples, the figures stay.
    #[test]
    fn a_building_day_samples_sparsely_where_nothing_moves() {
        let building = Schedule::Daily {
            starts: vec![28_800.0, 61_200.0],
            on: 900.0,
        };
        let r = run(&table1(), 5.0, &building, 86_400.0, &|_| ()).unwrap();
        assert!(r.samples < 40_000, "{} samples", r.samples);
        assert_eq!(r.first, [None; 4]);
        assert_eq!(format!("{:.1}", r.peak_temperature - 273.15), "82.4");
        assert!((r.last_temperature - table1().ambient_temperature).abs() < 0.01);
    }
}
