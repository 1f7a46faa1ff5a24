//! What `size` prints and writes: the request, how many candidates each
//! screen refused, the Pareto set as a table (or which limit makes the
//! request impossible), candidates.csv, pareto.csv, designs.json (the best
//! designs with their parameters by FMU name and their time series, what
//! tests/python/test_size.py re-runs through the `.fmu`) and pareto.png.

use super::cosim::{self, Figures, Missed, Sample};
use super::pareto;
use super::request::Request;
use super::screen::Reject;
use super::search::{self, Evaluated, Outcome};
use super::space::{Candidate, Space};
use crate::studies::files::{create_parent, number, write_csv};
use serde_json::{json, Map, Value};
use sma_model::params::{Field, PARAMETERS};
use sma_model::{Parameters, KELVIN_OFFSET};
use std::path::Path;

/// The objectives of the Pareto set, all minimised: open and close time,
/// opening energy, peak and holding power, wire mass.
pub fn objectives(e: &Evaluated, request: &Request) -> Vec<f64> {
    let f = &e.figures;
    let (_, mass) = e.candidate.wire(request);
    vec![
        f.open_time,
        f.close_time,
        f.opening_energy,
        f.peak_power,
        f.holding_power,
        mass,
    ]
}

/// The Pareto set of the feasible designs, by holding power. Designs whose
/// objectives agree to 1e-9 (the same branches in all, wired otherwise)
/// are one entry: the one with the fewest modules, then the fewest in series.
pub fn pareto_set<'a>(outcome: &'a Outcome, request: &Request) -> Vec<&'a Evaluated> {
    let feasible = outcome.feasible();
    let points: Vec<_> = feasible.iter().map(|e| objectives(e, request)).collect();
    let mut set: Vec<_> = pareto::front(&points)
        .into_iter()
        .map(|i| feasible[i])
        .collect();
    set.sort_by_key(|e| (e.candidate.modules, e.candidate.modules_in_series));
    let mut kept: Vec<&Evaluated> = Vec::new();
    for e in set {
        let b = objectives(e, request);
        let same = |k: &&Evaluated| {
            let a = objectives(k, request);
            a.iter()
                .zip(&b)
                .all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()))
        };
        if !kept.iter().any(same) {
            kept.push(e);
        }
    }
    kept.sort_by(|a, b| a.figures.holding_power.total_cmp(&b.figures.holding_power));
    kept
}

/// The day's energy (J): one opening plus the hold for `open_hours`, and
/// with a latch that holds the blade so the pack is off once open.
pub fn day_energy(f: &Figures, request: &Request) -> (f64, f64) {
    let held = f.opening_energy + f.holding_power * request.open_hours * 3600.0;
    (held, f.opening_energy)
}

pub fn print_request(request: &Request, space: &Space) {
    let d = &request.damper;
    let c = |k: f64| k - KELVIN_OFFSET;
    println!(
        "Damper: {:.2} N.m closed, {:.2} N.m open, {:.2} N.m friction, {:.0} deg; open within {} s, close within {} s",
        d.torque_closed,
        d.torque_open,
        d.friction,
        d.rotation.to_degrees(),
        request.open_time,
        request.close_time
    );
    println!(
        "Supply {} V, at most {} W; ambient {:.0}..{:.0} degC, air {} m/s; wire <= {:.0} MPa, <= {:.0} degC",
        request.supply_voltage,
        request.power_budget,
        c(request.ambient_range.0),
        c(request.ambient_range.1),
        request.air_velocity,
        request.design_stress / 1e6,
        c(request.max_wire_temperature)
    );
    println!(
        "Design space: {} module designs (diameters {:?} mm), up to {} modules, lever positions {:?}",
        space.modules().len(),
        space.diameters.iter().map(|d| d * 1e3).collect::<Vec<_>>(),
        space.max_modules,
        space.lever_positions
    );
}

/// The screens' and the co-simulations' counts (with the search's wall
/// time, if it was one search), then the Pareto set or why nothing fits.
pub fn print_outcome(request: &Request, outcome: &Outcome, wall: Option<f64>) {
    let (n, simulated) = (outcome.candidates, outcome.simulated.len());
    match wall {
        Some(w) => println!(
            "\n{n} candidates, {simulated} co-simulated in {w:.1} s ({:.0} candidates/min, {:.0} co-simulations/min)",
            n as f64 / w * 60.0,
            simulated as f64 / w * 60.0
        ),
        None => println!("\n{n} candidates, {simulated} co-simulated"),
    }
    for (reject, n) in &outcome.rejected {
        println!("  {n:>7} refused: {}", reject.describe());
    }
    let set = pareto_set(outcome, request);
    if set.is_empty() {
        print_impossible(outcome, request);
        return;
    }
    println!(
        "\n{} designs within every limit; the Pareto set ({}), by holding power:",
        outcome.feasible().len(),
        set.len()
    );
    print_table(&set, request);
}

/// Why nothing fits: the screen that refused the most, what the
/// closed-loop runs missed, and how many modules the strongest design
/// would need, with their wire and power.
fn print_impossible(outcome: &Outcome, request: &Request) {
    println!("\nNo design meets the request.");
    print_fewest(outcome, request);
    let most = outcome
        .rejected
        .iter()
        .filter(|(r, _)| **r != Reject::Simulation)
        .max_by_key(|(_, n)| **n);
    if let Some((reject, n)) = most {
        println!("Most candidates ({n}) fail because {}.", reject.describe());
    }
    let mut missed: Vec<(String, usize)> = Vec::new();
    for e in &outcome.simulated {
        let name = missed_name(e.missed);
        match missed.iter_mut().find(|(m, _)| *m == name) {
            Some((_, n)) => *n += 1,
            None => missed.push((name, 1)),
        }
    }
    for (name, n) in missed {
        println!("  closed loop: {n} {name}");
    }
}

fn missed_name(m: Option<Missed>) -> String {
    match m {
        None => "within every limit".into(),
        Some(Missed::OpenTime(_)) => "did not open in time".into(),
        Some(Missed::CloseTime(_)) => "did not close in time".into(),
        Some(Missed::Stress) => "went above the design stress".into(),
        Some(Missed::Temperature) => "went above the wire temperature limit".into(),
        Some(Missed::Power) => "went above the power budget".into(),
        Some(Missed::Model) => "left the model's domain".into(),
    }
}

const COLUMNS: [&str; 22] = [
    "diameter_mm",
    "wire_length_mm",
    "branches",
    "pennation_angle_deg",
    "hierarchy_levels",
    "modules",
    "modules_in_series",
    "lever_ratio_rad_per_m",
    "open_time_s",
    "close_time_s",
    "opening_energy_J",
    "peak_power_W",
    "holding_power_W",
    "peak_current_A",
    "peak_stress_MPa",
    "peak_temperature_degC",
    "total_wire_length_m",
    "wire_mass_g",
    "day_energy_held_kJ",
    "day_energy_latched_kJ",
    "module_voltage_V",
    "feasible",
];

fn row(e: &Evaluated, request: &Request) -> Vec<f64> {
    let c = &e.candidate;
    let f = &e.figures;
    let (length, mass) = c.wire(request);
    let (held, latched) = day_energy(f, request);
    vec![
        c.module.diameter * 1e3,
        c.module.length * 1e3,
        f64::from(c.module.branches),
        c.module.pennation_angle.to_degrees(),
        f64::from(c.module.levels),
        f64::from(c.modules),
        f64::from(c.modules_in_series),
        c.lever_ratio,
        f.open_time,
        f.close_time,
        f.opening_energy,
        f.peak_power,
        f.holding_power,
        f.peak_current,
        f.peak_stress / 1e6,
        f.peak_temperature - KELVIN_OFFSET,
        length,
        mass * 1e3,
        held / 1e3,
        latched / 1e3,
        request.supply_voltage / f64::from(c.modules_in_series),
        if e.missed.is_none() { 1.0 } else { 0.0 },
    ]
}

fn print_table(set: &[&Evaluated], request: &Request) {
    println!(
        "{:>5} {:>4} {:>3} {:>3} {:>2} {:>3} {:>2} {:>6} | {:>6} {:>6} {:>7} {:>6} {:>6} {:>5} {:>5} {:>6} {:>6} {:>7} {:>6}",
        "d mm", "l mm", "n", "deg", "N", "m", "s", "G", "open s", "close", "E_open", "P_peak", "P_hold", "MPa",
        "degC", "wire m", "mass g", "day kJ", "latch"
    );
    for e in set.iter().take(20) {
        let r = row(e, request);
        println!(
            "{:>5.2} {:>4.0} {:>3.0} {:>3.0} {:>2.0} {:>3.0} {:>2.0} {:>6.0} | {:>6.1} {:>6.1} {:>7.1} {:>6.1} {:>6.2} {:>5.0} {:>5.0} {:>6.1} {:>6.1} {:>7.1} {:>6.2}",
            r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9], r[10], r[11], r[12], r[14],
            r[15], r[16], r[17], r[18], r[19]
        );
    }
    if set.len() > 20 {
        println!("({} more in pareto.csv)", set.len() - 20);
    }
}

pub fn write_files(
    dir: &Path,
    request: &Request,
    outcome: &Outcome,
    designs: usize,
) -> Result<(), String> {
    let rows = |list: &[&Evaluated]| -> Vec<Vec<String>> {
        list.iter()
            .map(|e| row(e, request).into_iter().map(number).collect())
            .collect()
    };
    let all: Vec<&Evaluated> = outcome.simulated.iter().collect();
    let set = pareto_set(outcome, request);
    write_csv(&dir.join("candidates.csv"), &COLUMNS, &rows(&all))?;
    write_csv(&dir.join("pareto.csv"), &COLUMNS, &rows(&set))?;
    let best: Vec<&Evaluated> = set.iter().take(designs).copied().collect();
    write_designs(&dir.join("designs.json"), request, outcome, &best)?;
    super::plot::pareto_plot(&dir.join("pareto.png"), &all, &set)?;
    println!(
        "\nwrote {}/candidates.csv, pareto.csv, designs.json, pareto.png",
        dir.display()
    );
    Ok(())
}

/// A pack's parameters by FMU name, those that differ from Table 1 (the
/// ambient is the FMU's input `ambient_temperature`, given apart).
pub fn parameters_json(p: &Parameters) -> Map<String, Value> {
    let table1 = Parameters::table1();
    let mut out = Map::new();
    for spec in PARAMETERS {
        if spec.name == "ambient_temperature" || spec.value(p) == spec.value(&table1) {
            continue;
        }
        let value = match spec.field {
            Field::Real { get, .. } => json!(get(p)),
            Field::Count { get, .. } => json!(get(p)),
        };
        out.insert(spec.name.to_string(), value);
    }
    out
}

fn series_json(samples: &[Sample]) -> Value {
    let col = |f: fn(&Sample) -> f64| Value::from(samples.iter().map(f).collect::<Vec<_>>());
    json!({
        "time": col(|s| s.time),
        "voltage": col(|s| s.voltage),
        "load_force": col(|s| s.load_force),
        "angle": col(|s| s.angle),
        "stroke": col(|s| s.stroke),
        "wire_temperature": col(|s| s.wire_temperature),
        "stress": col(|s| s.stress),
        "power": col(|s| s.power),
        "electrical_energy": col(|s| s.electrical_energy),
    })
}

fn figures_json(f: &Figures) -> Value {
    json!({
        "open_time_s": f.open_time,
        "close_time_s": f.close_time,
        "opening_energy_J": f.opening_energy,
        "holding_power_W": f.holding_power,
        "peak_power_W": f.peak_power,
        "peak_current_A": f.peak_current,
        "peak_stress_Pa": f.peak_stress,
        "peak_temperature_K": f.peak_temperature,
    })
}

fn request_json(request: &Request) -> Value {
    let d = &request.damper;
    json!({
        "rotation_deg": d.rotation.to_degrees(),
        "rotation_rad": d.rotation,
        "torque_closed_Nm": d.torque_closed,
        "torque_open_Nm": d.torque_open,
        "friction_Nm": d.friction,
        "open_time_s": request.open_time,
        "close_time_s": request.close_time,
        "supply_voltage_V": request.supply_voltage,
        "power_budget_W": request.power_budget,
        "ambient_min_K": request.ambient_range.0,
        "ambient_max_K": request.ambient_range.1,
        "air_velocity_m_per_s": request.air_velocity,
        "shielding_factor": request.shielding_factor,
        "design_stress_Pa": request.design_stress,
        "max_wire_temperature_K": request.max_wire_temperature,
        "hold_time_s": request.hold_time,
        "step_s": request.step,
        "open_hours": request.open_hours,
        "arrival": super::request::ARRIVAL,
    })
}

/// designs.json: the request, whether anything fits, and the best designs
/// with a recorded run at the coldest ambient.
fn write_designs(
    path: &Path,
    request: &Request,
    outcome: &Outcome,
    best: &[&Evaluated],
) -> Result<(), String> {
    let cold = request.ambient_range.0;
    let designs: Vec<Value> = best
        .iter()
        .map(|e| design_json(&e.candidate, e, request, cold))
        .collect();
    let doc = json!({
        "request": request_json(request),
        "feasible": !designs.is_empty(),
        "candidates": outcome.candidates,
        "designs": designs,
    });
    create_parent(path)?;
    let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn design_json(c: &Candidate, e: &Evaluated, request: &Request, ambient: f64) -> Value {
    let run = cosim::run(c, request, ambient, true);
    let thermostat = cosim::Thermostat::new(c, request, ambient);
    json!({
        "parameters": parameters_json(&c.parameters(request, ambient)),
        "lever_ratio_rad_per_m": c.lever_ratio,
        "working_temperature_K": c.working_temperature,
        "figures": figures_json(&e.figures),
        "run": {
            "ambient_temperature_K": ambient,
            "thermostat": {
                "target_K": thermostat.target,
                "feedforward_W": thermostat.feedforward,
                "gain_W_per_K": thermostat.gain,
                "integral_gain_W_per_K_s": thermostat.integral_gain,
            },
            "figures": figures_json(&run.figures),
            "series": series_json(&run.samples),
        },
    })
}

/// The module design that needs the fewest modules, and what they take.
fn print_fewest(outcome: &Outcome, request: &Request) {
    let best = outcome.characterised.iter().min_by(|a, b| {
        let m = |x: &(super::space::Module, super::screen::Characteristic)| {
            let p = x.0.parameters(request, request.ambient_range.0);
            search::fewest_modules(&x.1, request) * p.total_wire_length()
        };
        m(a).total_cmp(&m(b))
    });
    let Some((module, c)) = best else {
        return;
    };
    let m = search::fewest_modules(c, request).ceil();
    let p = module.parameters(request, request.ambient_range.0);
    let hold = super::screen::steady_power(module, request, c.working_temperature) * m;
    println!(
        "The least wire that could turn this damper by some lever: {m:.0} modules of {:.2} mm x {:.0} mm x {} branches at {:.0} deg, N = {} \
         ({:.1} m of wire), about {hold:.0} W to hold at {:.1} degC in the coldest air (budget {} W).",
        module.diameter * 1e3,
        module.length * 1e3,
        module.branches,
        module.pennation_angle.to_degrees(),
        module.levels,
        m * p.total_wire_length(),
        c.working_temperature - KELVIN_OFFSET,
        request.power_budget
    );
}
