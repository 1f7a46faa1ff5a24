//! The inputs `simulate` applies: the protocol's voltage pulses, a constant
//! `--load-force`, or the columns of an `--input` file in fmpy's CSV format
//! (a `time` column, one column per input, linear between rows, a repeated
//! time a jump, the first and last rows held outside).

use sma_model::protocol::Protocol;
use sma_model::Inputs;
use std::path::Path;

/// An input file: its row times (non-decreasing, a time at most twice: a
/// jump) and the columns it gives, in the order of [`Inputs::NAMES`].
#[derive(Clone, Debug, PartialEq)]
pub struct InputFile {
    times: Vec<f64>,
    columns: [Option<Vec<f64>>; 4],
}

impl InputFile {
    /// Reads and checks an fmpy input CSV; errors name the option, the rule
    /// and the value.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("--input {}: cannot read it: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("--input {}: {e}", path.display()))
    }

    /// Parses the CSV text (see [`InputFile::read`]).
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = lines
            .next()
            .ok_or("the file is empty: give a header row `time,voltage,...` and rows")?;
        let names: Vec<&str> = header
            .split(',')
            .map(|n| n.trim().trim_matches('"'))
            .collect();
        let slots = header_slots(&names)?;
        let mut times = Vec::new();
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for (index, line) in lines {
            let row = parse_row(line, names.len(), index + 1)?;
            check_time(&times, row[0], index + 1)?;
            times.push(row[0]);
            rows.push(row);
        }
        if rows.is_empty() {
            return Err("the file has a header but no rows: give at least one row".into());
        }
        let mut columns: [Option<Vec<f64>>; 4] = Default::default();
        for (col, &slot) in slots.iter().enumerate() {
            columns[slot] = Some(rows.iter().map(|r| r[col + 1]).collect());
        }
        Ok(Self { times, columns })
    }

    /// Whether the file gives this input (one of [`Inputs::NAMES`]).
    pub fn gives(&self, name: &str) -> bool {
        Inputs::NAMES
            .iter()
            .position(|n| *n == name)
            .is_some_and(|i| self.columns[i].is_some())
    }

    /// The time of the last row.
    pub fn last_time(&self) -> f64 {
        *self.times.last().expect("parse keeps at least one row")
    }

    /// Input `slot`'s value applied from `t` on: linear between rows, after
    /// a jump at `t` the later row's, held before the first and after the
    /// last row; `None` if the file does not give it.
    fn value_at(&self, slot: usize, t: f64) -> Option<f64> {
        let values = self.columns[slot].as_ref()?;
        let after = self.times.partition_point(|&ti| ti <= t);
        if after == 0 {
            return Some(values[0]);
        }
        if after == self.times.len() {
            return Some(values[after - 1]);
        }
        let (t0, t1) = (self.times[after - 1], self.times[after]);
        let (v0, v1) = (values[after - 1], values[after]);
        // Exact on a flat segment (fmpy's weights w0 v0 + (1 - w0) v1 are
        // not: 7 V may come out as 6.999999999999999 V), so the paper's
        // file is the pulsed protocol bit for bit.
        Some(v0 + (v1 - v0) * (t - t0) / (t1 - t0))
    }

    /// The times of the jumps (a time given twice), as fmpy finds its
    /// input events.
    fn jump_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.times.windows(2).filter(|w| w[0] == w[1]).map(|w| w[0])
    }
}

/// The slot in [`Inputs::NAMES`] of each column after `time`, which must
/// come first.
fn header_slots(names: &[&str]) -> Result<Vec<usize>, String> {
    if names.first() != Some(&"time") {
        return Err(format!(
            "the first column must be `time`, not `{}`",
            names.first().unwrap_or(&"")
        ));
    }
    let mut slots = Vec::new();
    for name in &names[1..] {
        let slot = Inputs::NAMES
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| {
                format!(
                    "column `{name}` is not an input of the FMU; the inputs are {}",
                    Inputs::NAMES.join(", ")
                )
            })?;
        if slots.contains(&slot) {
            return Err(format!("column `{name}` appears twice"));
        }
        slots.push(slot);
    }
    if slots.is_empty() {
        return Err(format!(
            "no input column besides `time`; give one of {}",
            Inputs::NAMES.join(", ")
        ));
    }
    Ok(slots)
}

/// One data row: as many finite numbers as the header has names.
fn parse_row(line: &str, width: usize, number: usize) -> Result<Vec<f64>, String> {
    let fields: Vec<&str> = line.split(',').map(str::trim).collect();
    if fields.len() != width {
        return Err(format!(
            "line {number} has {} fields, the header {width}",
            fields.len()
        ));
    }
    fields
        .iter()
        .map(|f| match f.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("line {number}: `{f}` is not a finite number")),
        })
        .collect()
}

/// Times start at 0 or later, never decrease, and repeat at most once.
fn check_time(before: &[f64], t: f64, number: usize) -> Result<(), String> {
    if t < 0.0 {
        return Err(format!(
            "line {number}: time {t} s is before the start (0 s)"
        ));
    }
    let n = before.len();
    match before.last() {
        Some(&last) if t < last => Err(format!(
            "line {number}: time {t} s is before the previous row's {last} s; times must not decrease"
        )),
        Some(&last) if t == last && n >= 2 && before[n - 2] == t => Err(format!(
            "line {number}: time {t} s appears a third time; a jump is two rows at one time"
        )),
        _ => Ok(()),
    }
}

/// What `simulate` applies at each communication point.
#[derive(Clone, Debug)]
pub struct Schedule {
    /// The voltage pulses (used unless the file gives `voltage`).
    pub protocol: Protocol,
    /// T∞ when the file does not give it (the parameter set's).
    pub ambient_temperature: f64,
    /// F_L when the file does not give it (`--load-force`).
    pub load_force: f64,
    /// The `--input` file, if any.
    pub file: Option<InputFile>,
}

impl Schedule {
    /// The inputs applied on [t, next communication point): each held over
    /// a step at its value at the step's start, as fmpy's Co-Simulation
    /// loop applies an input file (without input derivatives).
    pub fn at(&self, t: f64) -> Inputs {
        let from_file = |slot: usize| self.file.as_ref().and_then(|f| f.value_at(slot, t));
        Inputs {
            voltage: from_file(0).unwrap_or_else(|| self.protocol.voltage_at(t)),
            ambient_temperature: from_file(1).unwrap_or(self.ambient_temperature),
            load_force: from_file(2).unwrap_or(self.load_force),
            air_velocity: from_file(3).unwrap_or(0.0),
        }
    }

    /// The communication points: the protocol's grid (its switch times only
    /// when its pulses are the voltage) and the file's jump times within
    /// the run, sorted, without duplicates: where fmpy's Co-Simulation
    /// stops too.
    pub fn grid(&self) -> Vec<f64> {
        let Some(file) = &self.file else {
            return self.protocol.grid();
        };
        let mut protocol = self.protocol;
        if file.gives("voltage") {
            protocol.cycles = 0; // no pulses: only the output step's multiples
        }
        let stop = protocol.stop_time;
        let mut grid = protocol.grid();
        grid.extend(file.jump_times().filter(|&t| t > 0.0 && t < stop));
        grid.sort_by(f64::total_cmp);
        grid.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * stop.max(1.0));
        grid
    }

    /// Whether every input is the paper's at every point of `grid`: the
    /// protocol's voltage, no load, still air, the parameter set's ambient.
    pub fn is_protocol_alone(&self, grid: &[f64]) -> bool {
        grid.iter().all(|&t| {
            let i = self.at(t);
            i.voltage == self.protocol.voltage_at(t)
                && i.ambient_temperature == self.ambient_temperature
                && i.load_force == 0.0
                && i.air_velocity == 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_linear_between_jump_at_a_repeated_time_and_held_outside() {
        let f = InputFile::parse("time,load_force\n1,0\n3,20\n3,-5\n5,-5\n").unwrap();
        let at = |t| f.value_at(2, t).unwrap();
        assert_eq!((at(0.0), at(1.0), at(2.0)), (0.0, 0.0, 10.0));
        assert_eq!((at(3.0), at(4.0), at(9.0)), (-5.0, -5.0, -5.0));
        assert!(f.gives("load_force") && !f.gives("voltage"));
        assert_eq!(f.value_at(0, 2.0), None);
        assert_eq!(f.jump_times().collect::<Vec<_>>(), [3.0]);
    }

    #[test]
    fn quoted_names_and_comment_lines_are_read_as_fmpy_writes_them() {
        let f = InputFile::parse("# made by hand\n\"time\",\"voltage\"\n0,7\n").unwrap();
        assert!(f.gives("voltage"));
    }

    #[test]
    fn bad_files_say_the_rule_and_the_value() {
        let cases = [
            ("", "the file is empty"),
            (
                "t,voltage\n0,1\n",
                "the first column must be `time`, not `t`",
            ),
            (
                "time,speed\n0,1\n",
                "column `speed` is not an input of the FMU",
            ),
            ("time\n0\n", "no input column besides `time`"),
            (
                "time,voltage,voltage\n0,1,1\n",
                "column `voltage` appears twice",
            ),
            ("time,voltage\n", "no rows"),
            ("time,voltage\n0,1,2\n", "line 2 has 3 fields, the header 2"),
            ("time,voltage\n0,x\n", "line 2: `x` is not a finite number"),
            (
                "time,voltage\n0,inf\n",
                "line 2: `inf` is not a finite number",
            ),
            (
                "time,voltage\n-1,0\n",
                "line 2: time -1 s is before the start",
            ),
            (
                "time,voltage\n2,0\n1,0\n",
                "line 3: time 1 s is before the previous row's 2 s",
            ),
            (
                "time,voltage\n1,0\n1,1\n1,2\n",
                "line 4: time 1 s appears a third time",
            ),
        ];
        for (text, message) in cases {
            let e = InputFile::parse(text).unwrap_err();
            assert!(e.contains(message), "{text:?}: {e}");
        }
    }
}
