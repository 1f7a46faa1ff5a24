"""A second, independent importer: fmi-sim 0.7.0 (crates.io; the rust-fmi
project's simulator, modelled on the Reference FMUs' fmusim) loads the
packaged .fmu through the `fmi` crate and runs the paper's 7 V protocol in
Co-Simulation and in Model Exchange. Every per-cycle figure (peak force,
temperature, stress, stroke, minimum martensite fraction), sampled on the
0.01 s grid, is compared with the native run of the same protocol
(`sma-actuator simulate`, bit-identical to the .fmu's Co-Simulation through
our own importer: scripts/run-paper.sh checks it).

- Co-Simulation: fmi-sim calls fmi2DoStep(k h, h) on the same 0.01 s grid
  with the same inputs; the FMU's own Radau solver (rtol 1e-8) does the
  integration, so the figures agree to within the solver's tolerance: 1e-7
  relative, ten times its rtol (measured: 1e-13; fmpy's steps of
  (k+1) h - k h, which differ from h by rounding, move the adaptive steps
  and give 6.5e-9). A wrong input (the jumps one step late) gives 3.7e-3.
- Model Exchange: fmi-sim's only ME solver is explicit Euler with one step
  per output interval (0.7.0 does not read its --step option), events detected only at the end of a step (so a
  transformation starts up to one step late). Its global error is of first
  order in h: at h = 1e-4 s every figure must be within 0.1 % (the tolerance
  tests/python/test_me.py sets for fmpy's solvers), and at least five times
  closer than at h = 1e-3 s (first order gives 10x; an error that did not
  shrink with h, i.e. a wrong derivative or event handling, would give ~1x).

Both archives: the FMI 2.0 one as it is; the FMI 3.0 one through a copy
whose description fmi-schema 0.8.0 (the `fmi` crate's parser, the newest
on crates.io) can read: it knows no `unit`, `displayUnit` or `nominal` on a
Float64 variable and spells BaseUnit's `A` and `K` in lower case, contrary
to fmi3Variable.xsd and fmi3Unit.xsd, and refuses the real description
(which fmpy validates against the XSD: tests/python/test_fmi3.py). The copy
drops those attributes and nothing else, so what fmi-sim checks here is the
3.0 binary.

Run by scripts/test.sh's own step with SMA_FMI_SIM naming the binary
(.ci/run installs it); the plain `pytest tests/python` does not collect this
file (its name does not start with test_). `pytest -s` prints the table.
"""

import csv
import os
import pathlib
import re
import subprocess
import zipfile

import numpy as np
import pytest

import driver

#: The figures of each cycle, as crates/sma-model/src/protocol.rs computes them.
FIGURES = {
    "peak force [N]": ("muscle_force", np.max, 1.0),
    "peak temperature [K]": ("wire_temperature", np.max, 1.0),
    "peak stress [MPa]": ("stress", np.max, 1e-6),
    "peak stroke [um]": ("stroke", np.max, 1e6),
    "min martensite fraction": ("martensite_fraction", np.min, 1.0),
}
PERIOD = 25.0
STEP = 0.01
NAMES = [n for n, _, _ in FIGURES.values()]


def fmi_sim():
    path = os.environ.get("SMA_FMI_SIM")
    if not path:
        pytest.skip("SMA_FMI_SIM not set (scripts/test.sh sets it when fmi-sim is installed)")
    return path


def fmi_schema_subset(xml):
    """The FMI 3.0 description as fmi-schema 0.8.0 reads it (module doc)."""
    def float64(m):
        return re.sub(r' (unit|displayUnit|nominal)="[^"]*"', "", m.group(0))
    def base_unit(m):
        return m.group(0).replace(' A="', ' a="').replace(' K="', ' k="')
    xml = re.sub(r"<Float64 [^>]*>", float64, xml)
    return re.sub(r"<BaseUnit [^>]*>", base_unit, xml)


@pytest.fixture(scope="module", params=["2.0", "3.0"])
def fmu(request, tmp_path_factory):
    """The archive of each FMI version as fmi-sim can load it."""
    if request.param == "2.0":
        return driver.FMU
    if not driver.FMU3.is_file():
        pytest.fail(f"{driver.FMU3} is missing")
    copy = tmp_path_factory.mktemp("fmi3") / "SmaBipennateActuator-fmi3.fmu"
    with zipfile.ZipFile(driver.FMU3) as src, zipfile.ZipFile(copy, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                data = fmi_schema_subset(data.decode()).encode()
            dst.writestr(item, data)
    return copy


def write_input(path, switches):
    """An fmi-sim input CSV: the protocol's voltage with each jump at the
    given times as a repeated time row (value before, then after)."""
    rows = [(0.0, switches[0][1])]
    for (_, before), (t, after) in zip(switches, switches[1:]):
        rows += [(t, before), (t, after)]
    rows.append((driver.STOP, switches[-1][1]))
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "voltage", "ambient_temperature", "load_force"])
        w.writerows((repr(t), repr(v), "298.15", "0.0") for t, v in rows)
    return path


def run_fmi_sim(tmp_path, fmu, interface, interval, switches):
    """One fmi-sim run of the archive `fmu`; its output rows on the 0.01 s
    grid (the last row of a repeated time, i.e. the values after an event)."""
    inp = write_input(tmp_path / f"{interface}-{interval}-in.csv", switches)
    out = tmp_path / f"{interface}-{interval}-out.csv"
    cmd = [fmi_sim(), "--model", str(fmu), "-i", str(inp), "-o", str(out), interface,
           "-s", "0", "-f", repr(driver.STOP), "--output-interval", repr(interval)]
    done = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "RUST_LOG": "info"})
    assert done.returncode == 0, f"{' '.join(cmd)}\n{done.stdout}\n{done.stderr}"
    with open(out) as f:
        header = next(csv.reader(f))
    data = np.loadtxt(out, delimiter=",", skiprows=1, usecols=[header.index(n) for n in ["time"] + NAMES])
    k = data[:, 0] / STEP
    on_grid = np.isclose(k, np.round(k), rtol=0, atol=1e-6)
    last = np.append(np.diff(data[:, 0]) > 0, True)
    rows = data[on_grid & last]
    np.testing.assert_allclose(rows[:, 0], driver.grid(STEP), rtol=0, atol=1e-9)
    result = {"time": rows[:, 0]} | {n: rows[:, i + 1] for i, n in enumerate(NAMES)}
    return result, done.stderr.strip().splitlines()[-1:]


def label(fmu):
    """The run's FMI version, for the table."""
    return "FMI 3.0" if "fmi3" in pathlib.Path(fmu).name else "FMI 2.0"


def figures(result):
    """{(figure, cycle): value} of a run."""
    cycle = np.minimum((np.asarray(result["time"]) // PERIOD).astype(int), 1)
    out = {}
    for label, (name, reduce, scale) in FIGURES.items():
        for k in (0, 1):
            out[(label, k + 1)] = float(reduce(np.asarray(result[name])[cycle == k]) * scale)
    return out


def deviation(label, cs, other, table):
    """The largest relative deviation of a run's figures; rows for the table."""
    worst = 0.0
    for key, ref in cs.items():
        dev = abs(other[key] - ref) / abs(ref)
        worst = max(worst, dev)
        table.append(f"| {label} | {key[0]} | {key[1]} | {ref:.6f} | {other[key]:.6f} | {dev:.2e} |")
    return worst


@pytest.fixture(scope="module")
def table():
    rows = [
        "| fmi-sim run | figure | cycle | native (= CS) | fmi-sim | rel. deviation |",
        "|---|---|---:|---:|---:|---:|",
    ]
    yield rows
    print("\n" + "\n".join(rows))


@pytest.fixture(scope="module")
def reference(native):
    """The native run's figures (conftest's `native`: 0.01 s grid, display
    units in the CSV) in the FMU's units."""
    return figures({
        "time": native["time"],
        "muscle_force": native["muscle_force_N"],
        "wire_temperature": native["wire_temperature_degC"] + 273.15,
        "stress": native["stress_MPa"] * 1e6,
        "stroke": native["stroke_um"] * 1e-6,
        "martensite_fraction": native["martensite_fraction"],
    })


def test_co_simulation_gives_the_same_figures(tmp_path, fmu, reference, table):
    """fmi-sim's FMI 2.0 CS loop sets each input to its value just before
    the communication point (fmusim's convention: afterEvent false), so a
    jump listed at 10 s would act from 10.01 s; listed half a step early,
    every step sees the protocol's voltage, as in fmpy's run. Its FMI 3.0
    loop takes the value after a jump listed at the point (measured: the
    half-step shift gives 2e-3 there, as listed 2e-9), so 3.0 gets the
    jumps as listed."""
    if label(fmu) == "FMI 3.0":
        switches = driver.SWITCHES
    else:
        switches = [(t - STEP / 2 if t > 0 else t, v) for t, v in driver.SWITCHES]
    result, log = run_fmi_sim(tmp_path, fmu, "co-simulation", STEP, switches)
    worst = deviation(f"{label(fmu)} CS, h = 0.01 s", reference, figures(result), table)
    table.append(f"| CS log | {' '.join(log)} | | | | |")
    assert worst < 1e-7


def test_model_exchange_euler_converges_to_co_simulation(tmp_path, fmu, reference, table):
    """Explicit Euler, first order: within 0.1 % at h = 1e-4 s and at least
    five times closer than at h = 1e-3 s. Input events land exactly on the
    jumps (fmi-sim steps to them and applies the value after the event)."""
    worst = {}
    for h in (1e-3, 1e-4):
        result, log = run_fmi_sim(tmp_path, fmu, "model-exchange", h, driver.SWITCHES)
        worst[h] = deviation(f"{label(fmu)} ME Euler, h = {h:g} s", reference, figures(result), table)
        table.append(f"| ME log, h = {h:g} s | {' '.join(log)} | | | | |")
    assert worst[1e-4] < 1e-3
    assert worst[1e-4] < worst[1e-3] / 5
