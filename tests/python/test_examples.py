"""The examples run as a user runs them: the HVAC damper co-simulation
(examples/hvac_damper) on a shortened horizon, and the Dask sweep
(examples/sweep_dask) on a small sample set against the native
`sma-actuator sweep`.

The FMU is SMA_ACTUATOR_FMU (default target/fmu/SmaBipennateActuator.fmu),
the CLI SMA_ACTUATOR_BIN (default target/release/sma-actuator).
"""

import json
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest
from fmpy.util import read_csv

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = pathlib.Path(os.environ.get("SMA_ACTUATOR_FMU", ROOT / "target/fmu/SmaBipennateActuator.fmu"))
BIN = pathlib.Path(os.environ.get("SMA_ACTUATOR_BIN", ROOT / "target/release/sma-actuator"))
DAMPER = ROOT / "examples/hvac_damper/damper.py"
SWEEP = ROOT / "examples/sweep_dask/sweep.py"

#: A small sweep: 8 samples (two of them overheat and one goes beyond
#: yield, so the failed-sample handling and the FMU's limit warnings are
#: exercised too), on the native sweep's default grid.
SAMPLES, SEED, STEP = 8, 2022, 0.1


@pytest.fixture(scope="module")
def fmu():
    if not FMU.is_file():
        pytest.skip(f"{FMU} is missing: build it with `sma-actuator package` (see README.md)")
    return FMU


def run(args, timeout=120):
    """Runs a command; returns its stdout, failing with its output if it fails."""
    proc = subprocess.run([str(a) for a in args], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)
    if proc.returncode != 0:
        pytest.fail(f"{' '.join(map(str, args))} exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr}")
    return proc.stdout


# ----------------------------------------------------------------- damper

def test_damper_reaches_its_set_point(fmu, tmp_path):
    out = tmp_path / "damper"
    stdout = run([sys.executable, DAMPER, "--fmu", fmu, "--out", out,
                  "--stop-time", "30", "--setpoints", "0:0,2:45"])
    data = read_csv(str(out) + ".csv")
    assert data.dtype.names[0] == "time"
    assert {"setpoint_deg", "blade_angle_deg", "voltage_V", "wire_temperature_degC",
            "load_force_N"} <= set(data.dtype.names)
    assert data["time"][-1] == pytest.approx(30.0)
    # From closed to 45 deg: heating to the transformation takes about 4 s,
    # the blade is within 2 deg of the set point about 11 s after the step.
    # The airflow doubles at 25 s (the default schedule): the blade dips by
    # less than 2 deg and the PI brings it back.
    t, error = data["time"], np.abs(data["blade_angle_deg"] - 45.0)
    held = float(error[t >= 15.0].max())
    final = float(error[t >= 29.0].mean())
    assert held < 2.5, f"the blade left the 2.5 deg band after 15 s (by {held:.2f} deg)"
    assert final < 0.5, f"mean error over the last second {final:.2f} deg"
    assert data["wire_temperature_degC"].max() < 120.0
    assert data["voltage_V"].min() >= 0.0
    # The blade really moved the actuator's arm: a cable tension of tens of
    # newtons went back to the FMU as load_force.
    assert 20.0 < data["load_force_N"][t >= 29.0].mean() < 100.0
    assert "settled after" in stdout
    png = pathlib.Path(str(out) + ".png")
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_damper_thermal_clamp_keeps_the_wire_below_the_limit(fmu, tmp_path):
    # 80 deg needs about 106 degC of wire; with a 100 degC limit the clamp
    # holds the wire below it and the blade short of the set point.
    out = tmp_path / "clamped"
    run([sys.executable, DAMPER, "--fmu", fmu, "--out", out, "--stop-time", "30",
         "--setpoints", "0:0,2:80", "--temperature-limit", "100"])
    data = read_csv(str(out) + ".csv")
    assert data["wire_temperature_degC"].max() < 100.0
    assert data["blade_angle_deg"][-1] < 70.0


#: Opening to 45 deg and closing once a minute (open 30 s, closed 30 s),
#: at a 0.1 s communication step: 600 steps a cycle.
CYCLE_ARGS = ["--setpoints", "0:45,30:0", "--repeat", "60", "--step", "0.1"]
CYCLE_STEPS = 600


def cycles(fmu, out, n, *args):
    """n open/close cycles; returns (stdout, the CSV, blade angle [deg] at
    the end of each cycle, at the end of each open half)."""
    stdout = run([sys.executable, DAMPER, "--fmu", fmu, "--out", out, *CYCLE_ARGS,
                  "--stop-time", 60 * n, *args])
    data = read_csv(str(out) + ".csv")
    ends = np.arange(1, n + 1) * CYCLE_STEPS
    np.testing.assert_allclose(data["time"][ends], 60.0 * np.arange(1, n + 1))
    angle = data["blade_angle_deg"]
    return stdout, data, angle[ends], angle[ends - CYCLE_STEPS // 2]


def test_damper_closes_after_every_cycle_under_the_default_law(fmu, tmp_path):
    # 50 of the README's 1000 cycles (all 1000 end at 0.000 deg too).
    stdout, data, closed, opened = cycles(fmu, tmp_path / "cycles", 50)
    assert "constitutive_law = integrated" in stdout
    assert np.all(np.abs(opened - 45.0) < 2.0), opened
    # Closed at 0 V: the cold wire is back at its as-built length
    # (stroke -0.04 um, the cable slack) and the spring holds the blade
    # on its stop every time.
    assert np.all(closed < 0.01), closed
    t = data["time"] % 60.0
    assert np.all(data["voltage_V"][(t > 30.05) & (t < 59.95)] == 0.0)


def test_damper_under_eq_2_as_printed_no_longer_closes(fmu, tmp_path):
    # constitutive_law = 2: the cold wire creeps contracted with every
    # cycle and, at 0 V, holds the blade open through the cable: 1.0 deg
    # after 10 cycles, 4.0 deg after 20 (35 deg after 500, for good).
    stdout, data, closed, opened = cycles(fmu, tmp_path / "paper", 20,
                                          "--constitutive-law", "paper_rate")
    assert "constitutive_law = paper_rate" in stdout
    assert np.all(np.abs(opened - 45.0) < 2.0), opened
    assert np.all(closed[:5] < 0.01), closed
    assert closed[9] == pytest.approx(1.008, abs=0.05)
    assert closed[19] == pytest.approx(3.972, abs=0.05)
    assert np.all(np.diff(closed[5:]) > 0.0), closed
    t = data["time"] % 60.0
    assert np.all(data["voltage_V"][(t > 30.05) & (t < 59.95)] == 0.0)


# ------------------------------------------------------------------ sweep

@pytest.fixture(scope="module")
def native_sweep(fmu, tmp_path_factory):
    """The native sweep of the same small sample set: (sweep.csv, the
    coefficients it printed)."""
    if not BIN.is_file():
        pytest.fail(f"{BIN} is missing: build it with `cargo build --release`")
    probe = subprocess.run([str(BIN), "sweep", "--help"], capture_output=True, text=True)
    if probe.returncode != 0:
        pytest.skip(f"{BIN} has no `sweep` subcommand to compare with")
    out = tmp_path_factory.mktemp("native_sweep")
    stdout = run([BIN, "sweep", "--samples", SAMPLES, "--seed", SEED, "--output-step", STEP,
                  "--out-dir", out])
    printed = {}
    for line in stdout.splitlines():
        # The columns: rho over all finished samples, rho over the valid
        # ones (status ok), which is what the Dask script computes.
        num = r"([+-]\d+\.\d+|undefined)"
        m = re.match(rf"^(V_in|l0|alpha|K_x|n|h_T)\s+{num}\s+{num}\s", line)
        if m:
            printed[m.group(1)] = None if m.group(3) == "undefined" else float(m.group(3))
    assert len(printed) == 6, stdout
    return out / "sweep.csv", printed


def dask_sweep(fmu, out, *args):
    stdout = run([sys.executable, SWEEP, "--fmu", fmu, "--workers", "2", "--threads",
                  "--output-step", STEP, "--out", out, *args])
    return json.loads(pathlib.Path(str(out) + ".json").read_text()), stdout


def test_dask_sweep_of_the_native_samples_agrees_with_the_native_sweep(fmu, native_sweep, tmp_path):
    csv, printed = native_sweep
    summary, _ = dask_sweep(fmu, tmp_path / "dask", "--samples-csv", csv)
    assert summary["samples"] == SAMPLES
    # The CSV's rows are the native design of the seed, so the script takes
    # that design's exact SI values rather than the CSV's mm and deg.
    assert summary["exact_samples"]
    # The FMU runs the same model, integrator and tolerance on the same
    # communication grid as the native sweep, from the same f64 inputs: the
    # same samples fail and the peak forces agree to round-off (they are
    # bit-identical with the FMU and the CLI from one cargo build). 1e-9
    # leaves room for a different compilation of the two binaries, while
    # any change of the run (grid, tolerance, protocol) shows at 1e-6 or more.
    assert summary["same_outcomes"]
    assert summary["max_relative_force_difference"] < 1e-9
    # With the same peak-force ranks, the coefficients are equal to
    # round-off; the native run printed them to 3 decimals.
    for name, rho, native_rho in zip(summary["factors"], summary["rho"], summary["native_rho"]):
        assert rho == pytest.approx(native_rho, abs=1e-12), name
        assert rho == pytest.approx(printed[name], abs=5e-4 + 1e-12), name


def test_dask_sweep_samples_like_the_native_sweep(fmu, native_sweep, tmp_path):
    # Without --samples-csv the script draws the samples itself: its port of
    # the native SplitMix64 Latin hypercube gives the same ones.
    csv, printed = native_sweep
    summary, stdout = dask_sweep(fmu, tmp_path / "own", "--samples", SAMPLES, "--seed", SEED)
    ours = np.genfromtxt(str(tmp_path / "own") + ".csv", delimiter=",", names=True)
    native = np.genfromtxt(csv, delimiter=",", names=True, dtype=None, encoding="utf-8")
    for column in ["voltage_V", "wire_length_mm", "pennation_angle_deg",
                   "spring_stiffness_N_per_m", "branches", "convection_coefficient_W_per_m2K",
                   "peak_force_N"]:
        np.testing.assert_allclose(ours[column], native[column], rtol=1e-12, err_msg=column)
    np.testing.assert_array_equal(ours["ok"] == 1, native["status_code"] == 0)
    for name, rho in zip(summary["factors"], summary["rho"]):
        assert rho == pytest.approx(printed[name], abs=5e-4 + 1e-12), name
    assert "LocalCluster of 2 threads" in stdout


def test_dask_sweep_summarises_the_fmu_warnings(fmu, tmp_path):
    # The failing samples make the FMU log a warning at each limit crossing
    # (limit_action = warn). The script counts them by kind and quotes the
    # first 3, instead of a [WARNING] line per message as fmpy's default
    # logger prints (thousands for the default 2500 samples); --verbose
    # prints them all.
    def sweep(out, *args):
        command = [sys.executable, SWEEP, "--fmu", fmu, "--workers", 2, "--threads",
                   "--samples", SAMPLES, "--seed", SEED, "--out", out, *args]
        proc = subprocess.run([str(a) for a in command], capture_output=True, text=True,
                              timeout=120, cwd=ROOT)
        assert proc.returncode == 0, proc.stdout + proc.stderr
        counts = json.loads(pathlib.Path(str(out) + ".json").read_text())["fmu_messages"]
        warning_lines = re.findall(r"^\s*\[WARNING\]", proc.stdout + proc.stderr, re.M)
        return proc.stdout, sum(counts.values()), len(warning_lines)

    stdout, logged, printed = sweep(tmp_path / "quiet")
    assert logged > 3, stdout
    assert re.search(rf"^FMU messages: {logged} from \d+ samples \(\d+ warning: ", stdout, re.M), stdout
    assert f"--verbose prints all {logged}" in stdout
    assert printed == 3, stdout
    _, logged_verbose, printed_verbose = sweep(tmp_path / "verbose", "--verbose")
    assert printed_verbose == logged_verbose == logged


# --------------------------------------------------------------- building

#: A small pack for the building-day example: 24 modules of 4 wires
#: (0.51 mm, 250 mm), 2 in series on 24 V, behind a shield that lets 15 %
#: of the duct velocity reach the wires, on a 0.25 -> 0.5 N m damper.
BUILDING_DESIGN = {
    "request": {"rotation_deg": 90, "torque_closed_Nm": 0.25, "torque_open_Nm": 0.5,
                "friction_Nm": 0.05, "supply_voltage_V": 24},
    "designs": [{"parameters": {"wire_diameter": 0.00051, "wire_length": 0.25, "branches": 4,
                                "pennation_angle": 0.35, "modules": 24, "modules_in_series": 2,
                                "convection_model": 2, "spring_stiffness": 900.0,
                                "spring_predisplacement": 0.085, "shielding_factor": 0.15},
                 "lever_ratio_rad_per_m": 3000.0, "figures": {}}],
}


def test_building_day_opens_cools_the_room_and_fails_safe(fmu, tmp_path):
    # 6:30 to 8:30: the room starts at the 28 degC set-back, at 7:00 the
    # set point steps to 24 degC and the room PI opens the damper; the
    # pack's supply is cut at 8:00 for 600 s.
    design = tmp_path / "designs.json"
    design.write_text(json.dumps(BUILDING_DESIGN))
    out = tmp_path / "building"
    tables = tmp_path / "tables.md"
    stdout = run([sys.executable, ROOT / "examples/hvac_damper/building.py", "--fmu", fmu,
                  "--design", design, "--out", out, "--start-time", 23400, "--stop-time", 30600,
                  "--power-cut", "8:600", "--output-interval", 1, "--steps", "0:0,10:90,200:0",
                  "--steps-stop-time", 300, "--write-readme-tables", tables])
    data = read_csv(str(out) + ".csv")
    assert data.dtype.names[0] == "time"
    assert {"room_temperature_degC", "blade_angle_deg", "air_velocity_m_per_s", "voltage_V",
            "module_power_W", "ref_opening_1"} <= set(data.dtype.names)
    t, angle = data["time"], data["blade_angle_deg"]
    # The set-point step at 7:00 asks for fully open: the pack is past 80
    # deg within 30 s (the stroke-time model takes 0.8 * 120 s = 96 s).
    asked = t[np.argmax(data["opening_setpoint_1"] > 0.9)]
    assert asked == pytest.approx(25200.0, abs=2.0)
    assert np.any((t <= asked + 30.0) & (angle > 80.0)), "the pack did not open within 30 s"
    assert data["ref_opening_1"][np.searchsorted(t, asked + 30.0)] < 0.3
    # The duct velocity at the damper is what the wires see: over 4 m/s
    # with the damper fully open.
    velocity = data["air_velocity_m_per_s"]
    assert velocity[(t > asked + 60) & (t < 26500)].min() > 4.0
    # The room cools toward the set point and does not undershoot it by much.
    room = data["room_temperature_degC"]
    assert room[np.searchsorted(t, 28700.0)] < room[np.searchsorted(t, 25200.0)] - 2.0
    assert room[t >= 25200.0].min() > 23.0
    # Power cut at 8:00: 0 V throughout, the return spring closes the blade
    # by cooling the wires, within 20 s.
    cut = (t >= 28800.0) & (t < 29400.0)
    assert np.all(data["voltage_V"][cut] == 0.0) and np.all(data["powered_1"][cut] == 0.0)
    summary = json.loads((tmp_path / "building_summary.json").read_text())["day"]
    assert summary["angle_at_cut_deg"] > 20.0
    assert summary["close_time_s"] is not None and summary["close_time_s"] < 20.0
    assert np.all(angle[(t >= 28820.0) & (t < 29400.0)] < 1.0)
    # The summary's energy (summed over the 0.1 s steps) is the 1 s series'
    # pack power integrated, within the coarser grid's error; the wire
    # stays under the controller's limit.
    series = np.trapezoid(24 * data["module_power_W"], t) / 1e6
    assert summary["energy_MJ"] > 0.0
    assert summary["energy_MJ"] == pytest.approx(series, rel=0.02)
    assert data["wire_temperature_degC"].max() < 120.0
    # The transient test: the pack opens to 90 % of 90 deg well before the
    # stroke-time model (0.9 * 120 s).
    steps = read_csv(str(out) + "_steps.csv")
    ts = steps["time"]
    pack90 = ts[np.argmax(steps["blade_angle_deg"] > 81.0)] - 10.0
    ref90 = ts[np.argmax(steps["ref_blade_angle_deg"] > 81.0)] - 10.0
    assert pack90 < 30.0 and ref90 == pytest.approx(108.0, abs=0.5)
    assert "power cut" in stdout
    assert "| the day |" in tables.read_text()
    for png in (str(out) + ".png", str(out) + "_steps.png"):
        assert pathlib.Path(png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
