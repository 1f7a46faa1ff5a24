//! The six curves of a run, as the plot's panels (the paper's Fig. 4/5 set).

use crate::plot::{Panel, Series};
use sma_model::protocol::Sample;
use sma_model::KELVIN_OFFSET;

/// A curve over time, in display units.
fn curve(samples: &[Sample], name: &'static str, f: fn(&Sample) -> f64) -> Series {
    Series {
        name,
        points: samples.iter().map(|s| (s.time, f(s))).collect(),
    }
}

/// A panel with one curve over time.
fn single(
    samples: &[Sample],
    title: &'static str,
    y_label: &'static str,
    f: fn(&Sample) -> f64,
) -> Panel {
    Panel {
        title,
        x_label: "time [s]",
        y_label,
        series: vec![curve(samples, title, f)],
    }
}

/// Temperature, martensite fraction, stress, stroke, force, and voltage with
/// current, in reading order for a 3×2 grid.
pub fn of(samples: &[Sample]) -> Vec<Panel> {
    vec![
        single(samples, "Wire temperature", "T [°C]", |s| {
            s.outputs.wire_temperature - KELVIN_OFFSET
        }),
        single(samples, "Martensite fraction", "ξ [1]", |s| {
            s.outputs.martensite_fraction
        }),
        single(samples, "Wire stress", "σ [MPa]", |s| {
            s.outputs.stress / 1e6
        }),
        single(samples, "Stroke", "Δx [µm]", |s| s.outputs.stroke * 1e6),
        single(samples, "Muscle force", "F_m [N]", |s| {
            s.outputs.muscle_force
        }),
        Panel {
            title: "Voltage and current",
            x_label: "time [s]",
            y_label: "V [V], I [A]",
            series: vec![
                curve(samples, "voltage [V]", |s| s.voltage),
                curve(samples, "current [A]", |s| s.outputs.current),
            ],
        },
    ]
}
