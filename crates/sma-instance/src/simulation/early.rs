//! Co-Simulation steps for an importer that handles early returns and
//! events (FMI 3.0 `earlyReturnAllowed`, `eventModeUsed`).
//!
//! Early return: a step that would cross a state limit anew
//! (`physics::limits`: the yield stress, the wire temperature, a slack
//! wire) ends at the crossing, located by bisection in time to
//! [`EARLY_RETURN_TOLERANCE`]:
//! - `limit_action` = warn: just past the crossing (the limit is reached,
//!   `limit_exceeded` set, the step's warning says so); the run may go on;
//! - `limit_action` = discard: just before it (still within the model's
//!   validity), with `terminate`: the run cannot go on past it, so the
//!   importer is asked to stop, instead of the step being discarded.
//!
//! Events: a branch switch of the kinetics (located by the solver) and a
//! limit crossing are events. With early return too, the step ends at the
//! first of them, which it reports; without, the step goes to its end and
//! reports that one happened on the way.
//!
//! A step with neither option is the 2.0 step; with early return only, a
//! step that crosses no limit is the 2.0 step, bit for bit.

use super::{advance, step_failure, Simulation, StepReport};
use crate::outcome::Outcome;
use crate::settings::LimitAction;
use sma_model::limits;
use sma_model::Actuator;

/// How close (s, relative to max(1, |t|)) the returned time is to the
/// crossing: the bisection stops when its bracket is this narrow.
pub const EARLY_RETURN_TOLERANCE: f64 = 1e-9;

/// What the importer handles (FMI 3.0 fmi3InstantiateCoSimulation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Handles {
    /// `earlyReturnAllowed`.
    pub early_return: bool,
    /// `eventModeUsed`.
    pub events: bool,
}

/// A time and the actuator there.
type Point = (f64, Actuator);

/// A step as FMI 3.0 reports it.
pub struct EarlyStep {
    pub report: StepReport,
    /// The step ended before t + h (at a limit or a branch switch).
    pub returned_early: bool,
    /// The importer should stop (a limit with `limit_action` = discard).
    pub terminate: bool,
    /// An event (a branch switch, a limit crossed) at the step's end, or on
    /// the way when it did not return early: eventHandlingNeeded.
    pub event: bool,
}

impl Simulation {
    /// fmi3DoStep for an importer that `handles` early returns and events
    /// (see the module doc).
    pub fn do_step_handling(&mut self, t: f64, h: f64, handles: Handles) -> Outcome<EarlyStep> {
        let target = self.check_step(t, h)?;
        let backup = self.actuator.clone().expect("StepComplete has a model");
        let mut trial = backup.clone();
        let (end, switched) = if handles.early_return && handles.events {
            let to = target - self.start_time;
            let switched =
                (trial.advance_to_switch(to)).map_err(|e| step_failure(self.time, target, e))?;
            let end = if switched {
                trial.time() + self.start_time
            } else {
                target
            };
            (end, switched && end < target)
        } else {
            advance(&mut trial, target - self.start_time, self.time, target)?;
            (target, false)
        };
        if handles.early_return && self.crosses_anew(&trial) {
            return self.return_at_limit(backup, (end, trial), handles);
        }
        let event =
            handles.events && (trial.switches() != backup.switches() || self.crosses_anew(&trial));
        self.actuator = Some(trial);
        let report = self.finish_step(backup, end)?;
        Ok(EarlyStep {
            report,
            returned_early: switched,
            terminate: false,
            event,
        })
    }

    /// The step ends at the limit crossed between its start and `beyond`.
    fn return_at_limit(
        &mut self,
        backup: Actuator,
        beyond: Point,
        handles: Handles,
    ) -> Outcome<EarlyStep> {
        let (before, after) = self.bracket(&backup, beyond)?;
        let discard = self.settings.limit_action == LimitAction::Discard;
        let ((time, actuator), terminate) = if discard {
            (before, true)
        } else {
            (after, false)
        };
        self.actuator = Some(actuator);
        let report = self.finish_step(backup, time)?;
        self.terminated |= terminate;
        Ok(EarlyStep {
            report,
            returned_early: true,
            terminate,
            event: handles.events,
        })
    }

    /// Whether the actuator `a` is beyond a state limit that the instance
    /// is not beyond yet.
    fn crosses_anew(&self, a: &Actuator) -> bool {
        let (y, _) = a.outputs_and_energy();
        let crossed = limits::check(&self.settings.params, &y, a.inputs().voltage);
        !crossed.newly(self.limit_exceeded).state_limits().is_empty()
    }

    /// The crossing between the step's start (`start`: the actuator there,
    /// not beyond) and `beyond` (a time and the actuator there, beyond):
    /// the last point found within and the first found beyond, at most
    /// the tolerance apart. Each trial integrates from the last point within.
    fn bracket(&self, start: &Actuator, beyond: Point) -> Outcome<(Point, Point)> {
        let mut within = (self.time, start.clone());
        let mut beyond = beyond;
        let tolerance = EARLY_RETURN_TOLERANCE * beyond.0.abs().max(1.0);
        while beyond.0 - within.0 > tolerance {
            let mid = within.0 + 0.5 * (beyond.0 - within.0);
            let mut trial = within.1.clone();
            advance(&mut trial, mid - self.start_time, within.0, mid)?;
            if self.crosses_anew(&trial) {
                beyond = (mid, trial);
            } else {
                within = (mid, trial);
            }
        }
        Ok((within, beyond))
    }
}
