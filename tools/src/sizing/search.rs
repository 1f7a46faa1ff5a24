//! The search: characterise every module design, screen every pack of it
//! analytically, co-simulate the survivors at both ends of the ambient
//! range (in parallel), keep the ones within every limit.

use super::cosim::{self, Figures, Missed, Run};
use super::request::Request;
use super::screen::{self, Characteristic, Reject};
use super::space::{Candidate, Module, Space};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// A co-simulated candidate: its worst figures over the ambient range and
/// the first limit it missed, if any.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluated {
    pub candidate: Candidate,
    pub figures: Figures,
    pub missed: Option<Missed>,
}

/// What the search found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Candidates considered (module designs × wirings × lever positions).
    pub candidates: usize,
    /// Candidates refused by each screen.
    pub rejected: BTreeMap<Reject, usize>,
    /// Every co-simulated candidate.
    pub simulated: Vec<Evaluated>,
    /// Every module design with its characteristic.
    pub characterised: Vec<(Module, Characteristic)>,
}

impl Outcome {
    /// The co-simulated candidates within every limit.
    pub fn feasible(&self) -> Vec<&Evaluated> {
        self.simulated
            .iter()
            .filter(|e| e.missed.is_none())
            .collect()
    }
}

/// Runs the search; `tick` is called once per co-simulated candidate (a
/// progress bar), `planned` once with their number.
pub fn search(
    space: &Space,
    request: &Request,
    planned: impl Fn(usize),
    tick: impl Fn() + Sync,
) -> Outcome {
    let characteristics = characterise_all(space, request);
    search_given(space, request, &characteristics, planned, tick)
}

/// The characteristic of every module design of the space, in
/// `space.modules()` order (`None`: the model failed on it). It depends on
/// the wire, the air, the supply and the design stress, not on the
/// damper's torques, so one serves every scale of [`largest_scale`].
pub fn characterise_all(space: &Space, request: &Request) -> Vec<Option<Characteristic>> {
    let modules = space.modules();
    modules
        .par_iter()
        .map(|m| screen::characterise(m, request).ok())
        .collect()
}

/// [`search`] with the modules' characteristics given ([`characterise_all`]).
pub fn search_given(
    space: &Space,
    request: &Request,
    characteristics: &[Option<Characteristic>],
    planned: impl Fn(usize),
    tick: impl Fn() + Sync,
) -> Outcome {
    let modules = space.modules();
    let mut outcome = Outcome::default();
    let mut survivors = Vec::new();
    for (module, c) in modules.iter().zip(characteristics) {
        let wirings = space.wirings(request.supply_voltage, module_max_voltage(module, request));
        let per_module = wirings.len() * space.levers();
        outcome.candidates += per_module;
        let Some(c) = c else {
            *outcome.rejected.entry(Reject::Uncharacterised).or_default() += per_module;
            continue;
        };
        outcome.characterised.push((*module, *c));
        screen_module(
            space,
            request,
            module,
            c,
            &wirings,
            &mut outcome,
            &mut survivors,
        );
    }
    planned(survivors.len());
    outcome.simulated = survivors
        .par_iter()
        .map(|candidate| {
            let e = evaluate(candidate, request);
            tick();
            e
        })
        .collect();
    let missed = outcome
        .simulated
        .iter()
        .filter(|e| e.missed.is_some())
        .count();
    if missed > 0 {
        outcome.rejected.insert(Reject::Simulation, missed);
    }
    outcome
}

fn module_max_voltage(module: &Module, request: &Request) -> f64 {
    module
        .parameters(request, request.ambient_range.0)
        .max_voltage
}

/// The packs of one module design that pass the screens, into `survivors`.
fn screen_module(
    space: &Space,
    request: &Request,
    module: &Module,
    c: &Characteristic,
    wirings: &[(u32, u32)],
    outcome: &mut Outcome,
    survivors: &mut Vec<Candidate>,
) {
    let positions = space.levers();
    for &(modules, modules_in_series) in wirings {
        let ratios: Vec<f64> = match (space.lever_ratio, screen::lever_window(c, modules, request))
        {
            (Some(g), _) => vec![g],
            (None, Ok((lo, hi))) => space
                .lever_positions
                .iter()
                .map(|x| lo * (hi / lo).powf(*x))
                .collect(),
            (None, Err(r)) => {
                *outcome.rejected.entry(r).or_default() += positions;
                continue;
            }
        };
        for lever_ratio in ratios {
            let candidate = Candidate {
                module: *module,
                modules,
                modules_in_series,
                lever_ratio,
                working_temperature: c.working_temperature,
            };
            match screen::bounds(&candidate, request) {
                Ok(()) => survivors.push(candidate),
                Err(r) => *outcome.rejected.entry(r).or_default() += 1,
            }
        }
    }
}

/// Co-simulates a candidate at the coldest ambient (slowest to open) and,
/// if it differs, the hottest (slowest to close): the worst of both.
pub fn evaluate(candidate: &Candidate, request: &Request) -> Evaluated {
    let (cold, hot) = request.ambient_range;
    let first = cosim::run(candidate, request, cold, false);
    let worst = if hot != cold && first.missed.is_none() {
        let second = cosim::run(candidate, request, hot, false);
        worse(first, second)
    } else {
        first
    };
    Evaluated {
        candidate: *candidate,
        figures: worst.figures,
        missed: worst.missed,
    }
}

/// Each figure at its worst of two runs; the first limit missed.
fn worse(a: Run, b: Run) -> Run {
    let (x, y) = (a.figures, b.figures);
    Run {
        figures: Figures {
            open_time: x.open_time.max(y.open_time),
            close_time: x.close_time.max(y.close_time),
            opening_energy: x.opening_energy.max(y.opening_energy),
            holding_power: x.holding_power.max(y.holding_power),
            peak_power: x.peak_power.max(y.peak_power),
            peak_current: x.peak_current.max(y.peak_current),
            peak_stress: x.peak_stress.max(y.peak_stress),
            peak_temperature: x.peak_temperature.max(y.peak_temperature),
        },
        missed: a.missed.or(b.missed),
        samples: Vec::new(),
    }
}

/// The fewest modules of a design that could turn the damper by some
/// lever: s₀² ≥ 4 (k/m) τ θ_max gives m ≥ 4 k τ θ_max / s₀².
pub fn fewest_modules(c: &Characteristic, request: &Request) -> f64 {
    let d = &request.damper;
    4.0 * c.stroke_per_newton * d.peak_torque() * d.rotation / (c.free_stroke * c.free_stroke)
}

/// The torque scale (of τ₀, τ₁ and τ_f together) the best pack of the
/// space can still drive within every other limit: halving from 1 until a
/// design fits (at most down to `floor`), then `steps` bisections in log
/// scale between that and the last that did not. From above, so that each
/// search co-simulates only the few packs near the boundary. `None` if not
/// even `floor` of it.
pub fn largest_scale(
    space: &Space,
    request: &Request,
    floor: f64,
    steps: u32,
) -> Option<(f64, Outcome)> {
    let characteristics = characterise_all(space, request);
    let at = |scale: f64| {
        let mut r = *request;
        r.damper.torque_closed *= scale;
        r.damper.torque_open *= scale;
        r.damper.friction *= scale;
        let o = search_given(space, &r, &characteristics, |_| {}, || {});
        (!o.feasible().is_empty()).then_some(o)
    };
    let mut hi = 1.0f64;
    let mut best = loop {
        let scale = 0.5 * hi;
        if scale < floor {
            return None;
        }
        if let Some(o) = at(scale) {
            break (scale, o);
        }
        hi = scale;
    };
    let (mut lo, mut hi) = (best.0.ln(), hi.ln());
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        match at(mid.exp()) {
            Some(o) => {
                lo = mid;
                best = (mid.exp(), o);
            }
            None => hi = mid,
        }
    }
    Some(best)
}
