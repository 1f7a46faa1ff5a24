//! `simulate --limit-action` and the validity limits as parameters: the
//! CLI uses the FMU's guard (physics::limits) and names the limit.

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
    let dir = std::env::temp_dir().join(format!("sma-limits-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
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
    assert!(err.contains("beyond yield_stress = 345000000 Pa"), "{err}");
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
