//! The per-cycle table: what the model gives beside what the paper reports.
//!
//! Printed as a Markdown table so that it can be pasted into the README as it
//! is, and parsed back by a test (every row is `| a | b | c | d | e |`).

use sma_actuator::physics::KELVIN_OFFSET;
use sma_actuator::protocol::{CycleFigures, Protocol};

/// Shown where the paper gives no figure.
pub const NONE: &str = "—";

/// The column headings, in order.
pub const HEADINGS: [&str; 5] = [
    "quantity",
    "cycle",
    "model",
    "paper (simulation)",
    "paper (experiment)",
];

/// One line of the table, already formatted.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub quantity: &'static str,
    /// `1`, `2`, … or `all` for a figure over the whole run.
    pub cycle: String,
    pub model: String,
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

/// Builds the rows from the per-cycle figures; `with_paper` false leaves the
/// paper columns empty (a protocol other than the paper's).
pub fn rows(cycles: &[CycleFigures], with_paper: bool) -> Vec<Row> {
    let mut out = Vec::new();
    let mut push = |quantity, cycle: String, model: String| {
        let paper = PAPER
            .iter()
            .find(|(q, c, _, _)| *q == quantity && *c == cycle)
            .filter(|_| with_paper);
        out.push(Row {
            quantity,
            cycle,
            model,
            paper_simulation: paper.map_or(NONE, |p| p.2),
            paper_experiment: paper.map_or(NONE, |p| p.3),
        });
    };
    for (quantity, value, digits, overall) in QUANTITIES {
        let values: Vec<f64> = cycles.iter().map(value).collect();
        for (k, v) in values.iter().enumerate() {
            push(quantity, (k + 1).to_string(), format!("{v:.digits$}"));
        }
        let all = match overall {
            Overall::No => None,
            Overall::Max => values.iter().copied().reduce(f64::max),
            Overall::Min => values.iter().copied().reduce(f64::min),
        };
        if let Some(v) = all {
            push(quantity, "all".into(), format!("{v:.digits$}"));
        }
    }
    for (k, c) in cycles.iter().enumerate().skip(1) {
        let v = format!("{:.1}", c.start_temperature - KELVIN_OFFSET);
        push(START_TEMPERATURE, (k + 1).to_string(), v);
    }
    out
}

/// Renders rows as a Markdown table (heading, rule, one line per row).
pub fn render(rows: &[Row]) -> String {
    let mut s = line(&HEADINGS.map(String::from));
    s.push_str("|---|---:|---:|---:|---:|\n");
    for r in rows {
        s.push_str(&line(&[
            r.quantity.to_string(),
            r.cycle.clone(),
            r.model.clone(),
            r.paper_simulation.to_string(),
            r.paper_experiment.to_string(),
        ]));
    }
    s
}

fn line(cells: &[String; 5]) -> String {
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
        let r = rows(&[figures(80.0), figures(150.0)], true);
        let find = |q: &str, c: &str| r.iter().find(|x| x.quantity == q && x.cycle == c).unwrap();
        assert_eq!(find(FORCE, "2").model, "150.0");
        assert_eq!(find(FORCE, "2").paper_simulation, "150");
        assert_eq!(find(FORCE, "1").paper_experiment, "96");
        assert_eq!(find(XI_MIN, "all").model, "0.9080");
        assert_eq!(find(XI_MIN, "1").paper_simulation, NONE);
        assert_eq!(find(START_TEMPERATURE, "2").paper_experiment, "40");
        assert_eq!(find(STROKE, "all").model, "250.0");
    }

    #[test]
    fn other_protocols_get_no_paper_figures() {
        let r = rows(&[figures(80.0)], false);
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
        let text = render(&rows(&[figures(80.0), figures(150.0)], true));
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with("| quantity | cycle | model |"));
        assert!(lines.iter().all(|l| l.starts_with('|') && l.ends_with('|')));
        assert!(lines.iter().all(|l| l.matches('|').count() == 6));
    }
}
