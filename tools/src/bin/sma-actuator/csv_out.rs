//! The time series as CSV, in the layout fmpy's `read_csv` accepts.
//!
//! fmpy reads with numpy's `genfromtxt(names=True)`, so the first column is
//! `time` and every name is a plain identifier: the unit goes into the name
//! (`stress_MPa`), never into brackets or spaces.

use sma_model::protocol::Sample;
use sma_model::KELVIN_OFFSET;
use std::io::{self, Write};

/// A column: its header name and how to read it off a sample (display units).
type Column = (&'static str, fn(&Sample) -> f64);

/// The columns, in order.
pub const COLUMNS: [Column; 10] = [
    ("time", |s| s.time),
    ("voltage_V", |s| s.voltage),
    ("wire_temperature_degC", |s| {
        s.outputs.wire_temperature - KELVIN_OFFSET
    }),
    ("martensite_fraction", |s| s.outputs.martensite_fraction),
    ("stress_MPa", |s| s.outputs.stress / 1e6),
    ("stroke_um", |s| s.outputs.stroke * 1e6),
    ("muscle_force_N", |s| s.outputs.muscle_force),
    ("current_A", |s| s.outputs.current),
    ("power_W", |s| s.outputs.power),
    ("resistance_Ohm", |s| s.outputs.resistance),
];

/// The header line (without newline).
pub fn header() -> String {
    COLUMNS.map(|c| c.0).join(",")
}

/// Writes the header and one line per sample. Values use Rust's shortest
/// round-trip formatting, so a reader gets the computed numbers back exactly
/// (up to the unit conversion).
pub fn write(out: &mut impl Write, samples: &[Sample]) -> io::Result<()> {
    writeln!(out, "{}", header())?;
    for s in samples {
        let cells: Vec<String> = COLUMNS.iter().map(|c| (c.1)(s).to_string()).collect();
        writeln!(out, "{}", cells.join(","))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_names_are_identifiers_starting_with_time() {
        let h = header();
        assert!(h.starts_with("time,"));
        for name in h.split(',') {
            assert!(name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'));
        }
    }
}
