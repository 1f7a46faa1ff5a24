//! `--limit-action`: the model's validity limits (physics::limits, the
//! same guard the FMU uses) checked at every communication point of a run.

use clap::ValueEnum;
use sma_model::limits::{self, LimitSet};
use sma_model::protocol::Sample;
use sma_model::Parameters;

/// What a run does at a validity limit, as the FMU's `limit_action`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LimitAction {
    /// Name the limit once per crossing (on stderr) and go on.
    Warn,
    /// Stop at the last point within the limits; write what ran; exit 1.
    Discard,
}

impl LimitAction {
    /// The FMU's enumeration value (1 warn, 2 discard).
    pub fn fmi_value(self) -> i32 {
        match self {
            LimitAction::Warn => 1,
            LimitAction::Discard => 2,
        }
    }
}

/// The guard of one run.
pub struct Guard {
    params: Parameters,
    action: LimitAction,
    /// The limits crossed at the previous point (warned once per crossing).
    previous: LimitSet,
    /// Every limit crossed during the run.
    pub crossed: LimitSet,
    /// Why the run stopped (discard), naming the limit and the time.
    pub stopped: Option<String>,
}

impl Guard {
    /// A guard for the limits in `params`.
    pub fn new(params: Parameters, action: LimitAction) -> Self {
        Self {
            params,
            action,
            previous: LimitSet::NONE,
            crossed: LimitSet::NONE,
            stopped: None,
        }
    }

    /// Checks one sample; false when the run must stop before it (discard
    /// at a state limit: the sample is not kept).
    pub fn accept(&mut self, s: &Sample) -> bool {
        let now = limits::check(&self.params, &s.outputs, s.voltage);
        let newly = now.newly(self.previous);
        self.previous = now;
        self.crossed = self.crossed.union(now);
        let why = |set: LimitSet| -> String {
            let parts: Vec<String> = set
                .iter()
                .map(|l| limits::describe(l, &self.params, &s.outputs, s.voltage))
                .collect();
            format!("at t = {} s, {}", s.time, parts.join("; "))
        };
        if self.action == LimitAction::Discard && !now.state_limits().is_empty() {
            self.stopped = Some(why(now.state_limits()));
            return false;
        }
        if !newly.is_empty() {
            eprintln!(
                "warning: {} (--limit-action warn: the run goes on)",
                why(newly)
            );
        }
        true
    }

    /// One line for the end of the run, if a limit was crossed.
    pub fn summary(&self) -> Option<String> {
        if self.crossed.is_empty() {
            return None;
        }
        let names: Vec<&str> = self.crossed.iter().map(|l| l.name()).collect();
        Some(format!(
            "validity limits crossed during the run: {} (the model is not valid there)",
            names.join(", ")
        ))
    }
}
