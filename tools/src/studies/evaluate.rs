//! One run of a protocol reduced to the figures the studies compare: peak
//! force, stroke and temperature over all cycles, and whether the run is
//! usable: it finished and stayed within the model's validity limits
//! (physics::limits, the guard the FMU and the CLI use: the wire below
//! `max_wire_temperature`, its stress below `yield_stress`).

use radau5::SolverConfig;
use sma_model::limits::{self, Limit, LimitSet};
use sma_model::protocol::{self, Protocol, Summary};
use sma_model::{Actuator, ModelError, Parameters, KELVIN_OFFSET};

/// The wire temperature above which a sample counts as overheated (K):
/// 200 °C, over a hundred kelvin past A_f (87.5 °C), Table 1's
/// `max_wire_temperature` (the limit the guard applies is the parameter).
/// A design that gets there is burning power the transformation no longer
/// needs, and the model's Table 1 material data were not meant for it.
pub const OVERHEAT_LIMIT: f64 = 200.0 + KELVIN_OFFSET;

/// Peaks over every cycle of a run, sampled on the protocol's output grid
/// (a peak between two grid points is missed by at most what the curve
/// moves in one step). NaN where the run never produced a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peaks {
    /// Largest muscle force F_m (N).
    pub force: f64,
    /// Largest stroke Δx (m).
    pub stroke: f64,
    /// Largest wire temperature T (K).
    pub temperature: f64,
    /// Largest wire stress σ (Pa).
    pub stress: f64,
    /// Current at t = 0 under the first pulse, wire fully martensite (A).
    pub current: f64,
}

/// Whether a run can be used.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Finished within every validity limit.
    Ok,
    /// Finished, but the wire went above `max_wire_temperature`.
    Overheated,
    /// Finished below `max_wire_temperature`, but the stress went beyond
    /// `yield_stress` (or below zero): the elastic model does not hold.
    BeyondYield,
    /// The model stopped; `kind` groups the reasons for counting.
    Failed { kind: &'static str, detail: String },
}

impl Status {
    /// True for [`Status::Ok`].
    pub fn is_ok(&self) -> bool {
        matches!(self, Status::Ok)
    }

    /// The outcome as a number for CSV files (fmpy's `read_csv` reads only
    /// numbers): 0 ok, 1 overheating, 2 the model stopped, 3 beyond yield.
    pub fn code(&self) -> u8 {
        match self {
            Status::Ok => 0,
            Status::Overheated => 1,
            Status::Failed { .. } => 2,
            Status::BeyondYield => 3,
        }
    }

    /// True when the run finished (whatever limit it crossed).
    pub fn finished(&self) -> bool {
        !matches!(self, Status::Failed { .. })
    }

    /// A short class of the outcome: "ok", "overheating", "beyond yield",
    /// or the error kind.
    pub fn kind(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Overheated => "overheating",
            Status::BeyondYield => "beyond yield",
            Status::Failed { kind, .. } => kind,
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Ok => f.write_str("ok"),
            Status::Overheated => write!(
                f,
                "finished outside the validity limits: overheating (wire above {} °C)",
                OVERHEAT_LIMIT - KELVIN_OFFSET
            ),
            Status::BeyondYield => f.write_str(
                "finished outside the validity limits: beyond yield (the wire stress passed \
                 yield_stress)",
            ),
            Status::Failed { detail, .. } => write!(f, "failed: {detail}"),
        }
    }
}

/// The peaks of one run and its status.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Peaks over the samples the run produced (all of them if it finished).
    pub peaks: Peaks,
    pub status: Status,
}

/// Solver settings for a relative tolerance, used as absolute one too (as
/// the FMU's `relative_tolerance` parameter does).
pub fn solver_config(rtol: f64) -> SolverConfig {
    SolverConfig {
        rtol,
        atol: rtol,
        ..SolverConfig::default()
    }
}

/// Runs `protocol` on a fresh actuator at the parameters' ambient
/// temperature and no load, and reduces it to peaks and a status. Never
/// panics on bad parameters: they come back as [`Status::Failed`].
pub fn evaluate(params: &Parameters, protocol: &Protocol, rtol: f64) -> Evaluation {
    let mut summary = Summary::new(*protocol);
    let mut current = f64::NAN;
    let mut crossed = LimitSet::NONE;
    let result = Actuator::new(*params, solver_config(rtol)).and_then(|mut actuator| {
        protocol::run(
            &mut actuator,
            protocol,
            params.ambient_temperature,
            0.0,
            |s| {
                if current.is_nan() {
                    current = s.outputs.current;
                }
                crossed = crossed.union(limits::check(params, &s.outputs, s.voltage));
                summary.add(s);
            },
        )
    });
    let peaks = peaks_of(&summary, current);
    let status = match result {
        Err(e) => failure(&e),
        Ok(()) if crossed.contains(Limit::Overheat) => Status::Overheated,
        Ok(()) if crossed.contains(Limit::Yield) || crossed.contains(Limit::Slack) => {
            Status::BeyondYield
        }
        Ok(()) => Status::Ok,
    };
    Evaluation { peaks, status }
}

fn peaks_of(summary: &Summary, current: f64) -> Peaks {
    let max = |f: fn(&protocol::CycleFigures) -> f64| {
        summary.cycles().iter().map(f).fold(f64::NAN, f64::max)
    };
    Peaks {
        force: max(|c| c.peak_force),
        stroke: max(|c| c.peak_stroke),
        temperature: max(|c| c.peak_temperature),
        stress: max(|c| c.peak_stress),
        current,
    }
}

fn failure(e: &ModelError) -> Status {
    let kind = match e {
        ModelError::Parameter(_) => "invalid parameters",
        ModelError::Input { .. } | ModelError::Time { .. } => "invalid input",
        ModelError::Solver(_) => "integration failed",
        ModelError::NoEquilibrium { .. } => "no mechanical equilibrium",
        ModelError::Chattering { .. } => "branch chattering",
    };
    Status::Failed {
        kind,
        detail: e.to_string(),
    }
}
