//! `simulate --limit-action` and the validity limits as parameters: the
//! CLI uses the FMU's guard (physics::limits) and names the limit.

mod common;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sma-actuator");

fn run(dir: &std::path::Path, extra: &[&str]) -> Output {
    let csv = dir.join("run.csv");
    let png = dir.join("run.png");
    let mut args = vec!["simulate", "--csv", csv.to_str().unwrap(), "--plot"];
    args.push(png.to_str().unwrap());
    args.extend_from_slice(extra);
    Command::new(BIN)
        .args(&args)
        .output()
        .expect("the binary runs")
}

fn scratch(name: &str) -> std::path::PathBuf {
    common::scratch("limits", name)
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn warn_names_the_limit_and_finishes_the_run() {
    let dir = scratch("warn");
    let o = run(&dir, &["--voltage", "30", "--output-step", "0.1"]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning: at t = ") && err.contains("beyond yield_stress"),
        "{err}"
    );
    assert!(err.contains("above max_voltage"), "{err}");
    assert!(
        out.contains("validity limits crossed during the run: beyond yield"),
        "{out}"
    );
    let rows = std::fs::read_to_string(dir.join("run.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 502, "header + 501 points to 50 s");
}

#[test]
fn discard_stops_at_the_last_point_within_and_fails() {
    let dir = scratch("discard");
    let o = run(
        &dir,
        &[
            "--voltage",
            "30",
            "--output-step",
            "0.1",
            "--limit-action",
            "discard",
        ],
    );
    let (_, err) = text(&o);
    assert!(!o.status.success());
    assert!(
        err.contains("--limit-action discard: the run stopped at t = "),
        "{err}"
    );
    assert!(err.contains("beyond yield_stress = 345 MPa"), "{err}");
    // Sentences, punctuated: "at t = 3.81 s, the wire stress ...", a full stop.
    assert!(err.contains(" s, the wire stress "), "{err}");
    assert!(err.trim_end().ends_with("within the limits."), "{err}");
    let rows = std::fs::read_to_string(dir.join("run.csv"))
        .unwrap()
        .lines()
        .count();
    assert!(rows > 2 && rows < 502, "{rows}");
}

#[test]
fn the_limits_are_parameters_of_the_cli_too() {
    let dir = scratch("param");
    let o = run(
        &dir,
        &[
            "--voltage",
            "30",
            "--output-step",
            "0.1",
            "--param",
            "yield_stress=1e10",
            "--param",
            "max_wire_temperature=2000",
            "--param",
            "max_voltage=40",
        ],
    );
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(!err.contains("warning"), "{err}");
    assert!(!out.contains("validity limits crossed"), "{out}");
}

#[test]
fn the_papers_run_crosses_no_limit() {
    let dir = scratch("paper");
    let o = run(&dir, &["--limit-action", "discard"]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.is_empty() && !out.contains("validity limits"), "{err}");
}

fn envelope(args: &[&str]) -> Output {
    Command::new(BIN)
        .arg("envelope")
        .args(args)
        .output()
        .expect("the binary runs")
}

#[test]
fn a_building_day_gives_a_verdict() {
    let o = envelope(&[
        "--schedule",
        "building",
        "--duration",
        "1d",
        "--voltages",
        "6,7",
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.is_empty(), "no progress bar off a terminal: {err}");
    assert!(
        out.contains("constitutive law integrated (constitutive_law = 1)")
            && out.contains("1 d (86400 s) runs"),
        "{out}"
    );
    // 15 min from 08:00 and 17:00: 6 V stays within, 7 V passes yield
    // 24.5 s into the first pulse (tests/fmi/me_limits.rs: 24.46 s).
    assert!(
        out.contains("| 6 | 15 min at 08:00, 17:00 daily | 195.8 | 103.8 | 26.4, 25.0 | none (within the envelope) |"),
        "{out}"
    );
    assert!(
        out.contains("| 7 | 15 min at 08:00, 17:00 daily | 425.6 | 127.4 | 26.4, 25.0 | beyond yield at day 1, 08:00:24.5 |"),
        "{out}"
    );
}

#[test]
fn a_day_of_the_papers_pulses_under_both_laws() {
    let o = envelope(&[
        "--duration",
        "1d",
        "--voltages",
        "6",
        "--pulse-voltages",
        "7",
        "--duty-cycles",
        "0.4",
        "--laws",
        "integrated,paper_rate",
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let tables: Vec<&str> = out.split("validity envelope of").skip(1).collect();
    assert_eq!(tables.len(), 2, "{out}");
    assert!(tables[0].contains("constitutive law integrated"), "{out}");
    assert!(tables[1].contains("constitutive law paper_rate"), "{out}");
    // 3456 cycles of 10 s on, 15 s off: the integrated law's cold state
    // stays where the first cycle left it, paper_rate's creeps 31 -> 183 MPa.
    let row = "| 7 | 0.4 of 25 s |";
    assert!(
        tables[0].contains(&format!(
            "{row} 151.6 | 99.2 | 31.4, 43.2 | none (within the envelope) |"
        )),
        "{out}"
    );
    assert!(
        tables[1].contains(&format!(
            "{row} 200.2 | 102.9 | 183.4, 41.9 | none (within the envelope) |"
        )),
        "{out}"
    );
}

#[test]
fn a_bad_duration_is_refused_by_name() {
    for (value, says) in [
        ("0", "--duration must be > 0 and finite, got 0"),
        ("-1d", "--duration must be > 0 and finite, got -86400"),
        ("inf", "--duration must be > 0 and finite, got inf"),
        ("ten", "invalid value 'ten' for '--duration <TIME>'"),
        (
            "3w",
            "not a duration: give seconds or a number with a unit s, min, h, d or y",
        ),
    ] {
        let o = envelope(&["--duration", value]);
        let (out, err) = text(&o);
        assert!(!o.status.success(), "--duration {value}: {out}");
        assert!(err.contains(says), "--duration {value}: {err}");
        assert!(!err.contains("panicked") && out.is_empty(), "{err}");
    }
    let o = envelope(&["--laws", "brinson"]);
    let (_, err) = text(&o);
    assert!(
        err.contains("invalid value 'brinson' for '--laws <LAW>'"),
        "{err}"
    );
}
