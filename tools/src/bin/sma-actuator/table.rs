//! The per-cycle table: what the model gives beside what the paper reports.
//!
//! Printed as a Markdown table so that it can be pasted into the README as it
//! is, and parsed back by a test (every row is `| a | b | c | … | e |`): one
//! model column per run (per form of the constitutive law), then the paper's.

use sma_model::protocol::{CycleFigures, Protocol};
use sma_model::KELVIN_OFFSET;

/// Shown where the paper gives no figure.
pub const NONE: &str = "—";

/// One line of the table, already formatted.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub quantity: &'static str,
    /// `1`, `2`, … or `all` for a figure over the whole run.
    pub cycle: String,
    /// One value per model column.
    pub models: Vec<String>,
    pub paper_simulation: &'static str,
    pub paper_experiment: &'static str,
}

/// What the paper reports for the 7 V two-cycle run: (quantity, cycle,
/// simulation, experiment). Simulation: the text and the Fig. 4 caption
/// (stress, stroke and ξmin over both cycles). Experiment: the text; the
/// 40 °C at the start of cycle 2 is read off the measured Fig. 2b.
const PAPER: [(&str, &str, &str, &str); 8] = [
    (FORCE, "1", "78", "96"),
    (FORCE, "2", "150", "105"),
    (TEMPERATURE, "1", "89", "75"),
    (TEMPERATURE, "2", "94", "83"),
    (STRESS, "all", "106", NONE),
    (STROKE, "all", "270", NONE),
    (XI_MIN, "all", "0.91", NONE),
    (START_TEMPERATURE, "2", NONE, "40"),
];

const FORCE: &str = "peak force [N]";
const TEMPERATURE: &str = "peak temperature [°C]";
const STRESS: &str = "peak stress [MPa]";
const STROKE: &str = "peak stroke [µm]";
const XI_MIN: &str = "min martensite fraction";
const START_TEMPERATURE: &str = "temperature at cycle start [°C]";

/// True when the protocol is the paper's (7 V, 10 s on, 15 s off, at least
/// two cycles): only then are the paper's figures comparable.
pub fn is_paper_protocol(p: &Protocol) -> bool {
    let paper = Protocol::default();
    p.voltage == paper.voltage
        && p.on_time == paper.on_time
        && p.off_time == paper.off_time
        && p.cycles >= paper.cycles
        && p.stop_time >= paper.stop_time
}

/// How a quantity is summarised over the whole run, where the paper does so.
#[derive(Clone, Copy)]
enum Overall {
    /// Per cycle only.
    No,
    Max,
    Min,
}

/// A table quantity: name, value of one cycle (display units), decimals, overall.
type Quantity = (&'static str, fn(&CycleFigures) -> f64, usize, Overall);

const QUANTITIES: [Quantity; 5] = [
    (FORCE, |c| c.peak_force, 1, Overall::No),
    (
        TEMPERATURE,
        |c| c.peak_temperature - KELVIN_OFFSET,
        1,
        Overall::No,
    ),
    (STRESS, |c| c.peak_stress / 1e6, 1, Overall::Max),
    (STROKE, |c| c.peak_stroke * 1e6, 1, Overall::Max),
    (XI_MIN, |c| c.min_martensite_fraction, 4, Overall::Min),
];

/// Builds the rows from the per-cycle figures of each run (one model column
/// each, all of the same protocol); `with_paper` false leaves the paper
/// columns empty (a protocol other than the paper's).
pub fn rows(runs: &[&[CycleFigures]], with_paper: bool) -> Vec<Row> {
    let mut out = Vec::new();
    let mut push = |quantity, cycle: String, models: Vec<String>| {
        let paper = PAPER
            .iter()
            .find(|(q, c, _, _)| *q == quantity && *c == cycle)
            .filter(|_| with_paper);
        out.push(Row {
            quantity,
            cycle,
            models,
            paper_simulation: paper.map_or(NONE, |p| p.2),
            paper_experiment: paper.map_or(NONE, |p| p.3),
        });
    };
    let count = runs.iter().map(|r| r.len()).min().unwrap_or(0);
    for (quantity, value, digits, overall) in QUANTITIES {
        let values: Vec<Vec<f64>> = runs
            .iter()
            .map(|r| r[..count].iter().map(value).collect())
            .collect();
        let text = |v: f64| format!("{v:.digits$}");
        for k in 0..count {
            push(
                quantity,
                (k + 1).to_string(),
                values.iter().map(|v| text(v[k])).collect(),
            );
        }
        let all = |v: &Vec<f64>| match overall {
            Overall::No => None,
            Overall::Max => v.iter().copied().reduce(f64::max),
            Overall::Min => v.iter().copied().reduce(f64::min),
        };
        if let Some(models) = values.iter().map(all).collect::<Option<Vec<f64>>>() {
            push(
                quantity,
                "all".into(),
                models.into_iter().map(text).collect(),
            );
        }
    }
    for k in 1..count {
        let models = runs
            .iter()
            .map(|r| format!("{:.1}", r[k].start_temperature - KELVIN_OFFSET))
            .collect();
        push(START_TEMPERATURE, (k + 1).to_string(), models);
    }
    out
}

/// Renders rows as a Markdown table (heading, rule, one line per row), with
/// one model column per name in `models` (e.g. `model (integrated)`).
pub fn render(models: &[String], rows: &[Row]) -> String {
    let mut head = vec!["quantity".to_string(), "cycle".to_string()];
    head.extend(models.iter().cloned());
    head.extend(["paper (simulation)".into(), "paper (experiment)".into()]);
    let mut s = line(&head);
    s.push_str(&format!("|---|{}\n", "---:|".repeat(head.len() - 1)));
    for r in rows {
        let mut cells = vec![r.quantity.to_string(), r.cycle.clone()];
        cells.extend(r.models.iter().cloned());
        cells.extend([
            r.paper_simulation.to_string(),
            r.paper_experiment.to_string(),
        ]);
        s.push_str(&line(&cells));
    }
    s
}

fn line(cells: &[String]) -> String {
    format!("| {} |\n", cells.join(" | "))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figures(force: f64) -> CycleFigures {
        CycleFigures {
            peak_force: force,
            peak_temperature: 90.0 + KELVIN_OFFSET,
            peak_stress: 100e6,
            peak_stroke: 250e-6,
            min_martensite_fraction: 0.9 + force / 1e4,
            start_temperature: 40.0 + KELVIN_OFFSET,
        }
    }

    #[test]
    fn rows_carry_paper_figures_and_overall_extremes() {
        let r = rows(&[&[figures(80.0), figures(150.0)]], true);
        let find = |q: &str, c: &str| r.iter().find(|x| x.quantity == q && x.cycle == c).unwrap();
        assert_eq!(find(FORCE, "2").models, ["150.0"]);
        assert_eq!(find(FORCE, "2").paper_simulation, "150");
        assert_eq!(find(FORCE, "1").paper_experiment, "96");
        assert_eq!(find(XI_MIN, "all").models, ["0.9080"]);
        assert_eq!(find(XI_MIN, "1").paper_simulation, NONE);
        assert_eq!(find(START_TEMPERATURE, "2").paper_experiment, "40");
        assert_eq!(find(STROKE, "all").models, ["250.0"]);
    }

    #[test]
    fn other_protocols_get_no_paper_figures() {
        let r = rows(&[&[figures(80.0)]], false);
        assert!(r
            .iter()
            .all(|x| x.paper_simulation == NONE && x.paper_experiment == NONE));
        assert!(!is_paper_protocol(&Protocol {
            voltage: 6.0,
            ..Protocol::default()
        }));
        assert!(is_paper_protocol(&Protocol::default()));
    }

    #[test]
    fn render_is_a_markdown_table() {
        let text = render(
            &["model (integrated)".into()],
            &rows(&[&[figures(80.0), figures(150.0)]], true),
        );
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with("| quantity | cycle | model (integrated) |"));
        assert!(lines.iter().all(|l| l.starts_with('|') && l.ends_with('|')));
        assert!(lines.iter().all(|l| l.matches('|').count() == 6));
    }

    #[test]
    fn two_runs_give_two_model_columns_side_by_side() {
        let names = ["model (integrated)".into(), "model (paper_rate)".into()];
        let (a, b) = (
            [figures(80.0), figures(150.0)],
            [figures(79.0), figures(149.0)],
        );
        let r = rows(&[&a, &b], true);
        let force2 = r
            .iter()
            .find(|x| x.quantity == FORCE && x.cycle == "2")
            .unwrap();
        assert_eq!(force2.models, ["150.0", "149.0"]);
        assert_eq!(force2.paper_simulation, "150");
        let text = render(&names, &r);
        assert!(text.lines().all(|l| l.matches('|').count() == 7));
        assert!(text.starts_with("| quantity | cycle | model (integrated) | model (paper_rate) |"));
    }
}
