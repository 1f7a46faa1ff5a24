//! When `envelope` applies the voltage (steady, a duty cycle, a building's
//! daily switching), and the option values that say so: durations with a
//! unit (`300`, `15min`, `8h`, `1d`, `1y`) and times of day (`08:00`).

/// A day (s).
pub const DAY: f64 = 86_400.0;
/// A year of 365 days (s).
pub const YEAR: f64 = 365.0 * DAY;

/// When the voltage is on; the run starts at t = 0 (midnight for `Daily`).
#[derive(Clone, Debug, PartialEq)]
pub enum Schedule {
    /// On for the whole run.
    Steady,
    /// On for `on` s at the start of every `period` s (0 < on < period).
    Duty { on: f64, period: f64 },
    /// On for `on` s from each of `starts` (s after midnight, increasing,
    /// checked by [`check_daily`]), every day.
    Daily { starts: Vec<f64>, on: f64 },
}

/// A stretch of constant voltage, [start, end).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub start: f64,
    pub end: f64,
    pub on: bool,
}

impl Schedule {
    /// The stretches of constant voltage from t = 0 on, without end (the
    /// caller stops at its duration). One stretch's end is the next one's
    /// start, bit for bit, and none is empty.
    pub fn segments(&self) -> Box<dyn Iterator<Item = Segment> + '_> {
        let seg = |start, end, on| Segment { start, end, on };
        match self {
            Schedule::Steady => Box::new(std::iter::once(seg(0.0, f64::INFINITY, true))),
            &Schedule::Duty { on, period } => Box::new((0u64..).flat_map(move |n| {
                let start = n as f64 * period;
                let off = start + on;
                [
                    seg(start, off, true),
                    seg(off, (n + 1) as f64 * period, false),
                ]
            })),
            Schedule::Daily { starts, on } => {
                let mut day = Vec::with_capacity(2 * starts.len() + 1);
                let mut t = 0.0;
                for &s in starts {
                    day.push(seg(t, s, false));
                    day.push(seg(s, s + on, true));
                    t = s + on;
                }
                day.push(seg(t, DAY, false));
                day.retain(|s| s.end > s.start);
                Box::new((0u64..).flat_map(move |d| {
                    let base = d as f64 * DAY;
                    day.clone()
                        .into_iter()
                        .map(move |s| seg(base + s.start, base + s.end, s.on))
                }))
            }
        }
    }
}

/// Refuses daily start times that overlap or run past midnight: each
/// `start + on` must not pass the next start, the last not 24:00.
pub fn check_daily(starts: &[f64], on: f64) -> Result<(), String> {
    for (k, &s) in starts.iter().enumerate() {
        let next = starts.get(k + 1).copied().unwrap_or(DAY);
        if s + on > next {
            let what = if k + 1 < starts.len() {
                format!("the next start {}", clock(next))
            } else {
                "midnight".to_string()
            };
            return Err(format!(
                "--on-at times must increase and each, plus --on-for ({}), must end by {what}, \
                 got {} to {}",
                human(on),
                clock(s),
                clock(s + on)
            ));
        }
    }
    Ok(())
}

/// Parses a duration: seconds, or a number with a unit s, min, h, d or y
/// (365 d). The sign and finiteness are checked later, by option name.
pub fn parse_duration(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (number, scale) = [
        ("min", 60.0),
        ("s", 1.0),
        ("h", 3600.0),
        ("d", DAY),
        ("y", YEAR),
    ]
    .iter()
    .find_map(|&(unit, scale)| t.strip_suffix(unit).map(|n| (n, scale)))
    .unwrap_or((t, 1.0));
    number
        .trim()
        .parse::<f64>()
        .map(|x| x * scale)
        .map_err(|_| {
            "not a duration: give seconds or a number with a unit s, min, h, d or y (365 d), \
         e.g. 300, 15min, 8h, 1d, 1y"
                .to_string()
        })
}

/// Parses a time of day HH:MM (00:00 to 23:59) into seconds after midnight.
pub fn parse_clock(text: &str) -> Result<f64, String> {
    let bad = || "not a time of day: give HH:MM, 00:00 to 23:59, e.g. 08:00".to_string();
    let (hh, mm) = text.trim().split_once(':').ok_or_else(bad)?;
    if hh.is_empty() || hh.len() > 2 || mm.len() != 2 {
        return Err(bad());
    }
    let (h, m): (u32, u32) = (
        hh.parse().map_err(|_| bad())?,
        mm.parse().map_err(|_| bad())?,
    );
    if h > 23 || m > 59 {
        return Err(bad());
    }
    Ok(f64::from(h * 3600 + m * 60))
}

/// A time of day, HH:MM (24:00 at midnight's end).
pub fn clock(s: f64) -> String {
    let m = (s / 60.0).round() as u64;
    format!("{:02}:{:02}", m / 60, m % 60)
}

/// A duration as users write it: whole years, days or hours by unit, whole
/// minutes under an hour, otherwise seconds.
pub fn human(s: f64) -> String {
    for (unit, size) in [("y", YEAR), ("d", DAY), ("h", 3600.0)] {
        if s >= size && (s / size).fract() == 0.0 {
            return format!("{} {unit}", s / size);
        }
    }
    if (60.0..3600.0).contains(&s) && (s / 60.0).fract() == 0.0 {
        return format!("{} min", s / 60.0);
    }
    format!("{s} s")
}

/// A time into a run: seconds within the first hour, then the day (the
/// first is day 1) and the time of day, as a run starts at 00:00.
pub fn when(t: f64) -> String {
    if t < 3600.0 {
        return format!("{t:.1} s");
    }
    let tenths = (t * 10.0).round() as u64;
    let (day, of_day) = (tenths / 864_000, tenths % 864_000);
    let (h, m, s) = (of_day / 36_000, of_day / 600 % 60, of_day % 600);
    format!("day {}, {h:02}:{m:02}:{:04.1}", day + 1, s as f64 / 10.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_take_units() {
        assert_eq!(parse_duration("300"), Ok(300.0));
        assert_eq!(parse_duration("2.5s"), Ok(2.5));
        assert_eq!(parse_duration("15min"), Ok(900.0));
        assert_eq!(parse_duration("8 h"), Ok(28_800.0));
        assert_eq!(parse_duration("1d"), Ok(DAY));
        assert_eq!(parse_duration("1y"), Ok(31_536_000.0));
        assert_eq!(parse_duration("-25"), Ok(-25.0));
        assert!(parse_duration("inf").unwrap().is_infinite());
        assert!(parse_duration("1w").unwrap_err().contains("not a duration"));
        assert!(parse_duration("").is_err());
        assert_eq!(human(25.0), "25 s");
        assert_eq!(human(900.0), "15 min");
        assert_eq!(human(DAY), "1 d");
        assert_eq!(human(YEAR), "1 y");
        assert_eq!(when(24.46), "24.5 s");
        assert_eq!(when(3.0 * DAY), "day 4, 00:00:00.0");
        assert_eq!(when(28_824.46), "day 1, 08:00:24.5");
        assert_eq!(when(YEAR - 0.5), "day 365, 23:59:59.5");
    }

    #[test]
    fn clocks_are_hh_mm() {
        assert_eq!(parse_clock("08:00"), Ok(28_800.0));
        assert_eq!(parse_clock("17:30"), Ok(63_000.0));
        for bad in ["24:00", "8", "08:60", "a:00", "08:000", "-1:00"] {
            assert!(parse_clock(bad).is_err(), "{bad}");
        }
        assert_eq!(clock(63_000.0), "17:30");
    }

    #[test]
    fn segments_tile_time() {
        let duty = Schedule::Duty {
            on: 10.0,
            period: 25.0,
        };
        let s: Vec<Segment> = duty.segments().take(4).collect();
        assert_eq!(
            s[0],
            Segment {
                start: 0.0,
                end: 10.0,
                on: true
            }
        );
        assert_eq!(
            s[1],
            Segment {
                start: 10.0,
                end: 25.0,
                on: false
            }
        );
        assert_eq!(s[3].end, 50.0);
        let building = Schedule::Daily {
            starts: vec![0.0, 61_200.0],
            on: 900.0,
        };
        let s: Vec<Segment> = building.segments().take(5).collect();
        assert!(
            s[0].on && s[0].end == 900.0,
            "no empty stretch before 00:00"
        );
        assert_eq!(
            s[2],
            Segment {
                start: 61_200.0,
                end: 62_100.0,
                on: true
            }
        );
        assert_eq!(
            s[3],
            Segment {
                start: 62_100.0,
                end: DAY,
                on: false
            }
        );
        assert_eq!(s[4].start, DAY);
        for w in s.windows(2) {
            assert_eq!(w[0].end, w[1].start);
        }
    }

    #[test]
    fn daily_starts_must_not_overlap() {
        assert!(check_daily(&[28_800.0, 61_200.0], 900.0).is_ok());
        let e = check_daily(&[28_800.0, 29_000.0], 900.0).unwrap_err();
        assert!(e.contains("--on-at") && e.contains("08:00 to 08:15"), "{e}");
        let e = check_daily(&[61_200.0, 28_800.0], 900.0).unwrap_err();
        assert!(e.contains("next start 08:00"), "{e}");
        let e = check_daily(&[85_800.0], 900.0).unwrap_err();
        assert!(e.contains("midnight") && e.contains("24:05"), "{e}");
    }
}
