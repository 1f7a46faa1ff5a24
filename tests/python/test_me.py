"""Model Exchange through fmpy: its CVode (and Euler) integrate the same
physics the Co-Simulation side integrates with its own Radau solver.

Every per-cycle figure of the paper's 7 V protocol (peak force, temperature,
stress, stroke, minimum martensite fraction), sampled on the same 0.01 s
output grid, must agree with the Co-Simulation run within 0.1 %. Run with
`-s` to see the table (one row per figure, run and tolerance).
"""

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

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
#: Agreement required of every figure.
RTOL = 1e-3
#: Other parameter sets: (label, voltage, start values).
VARIANTS = [
    ("8 V", 8.0, {}),
    ("7 V, pennation 30 deg", 7.0, {"pennation_angle": 0.5235987755982988}),
]


def signal(voltage):
    """The protocol's input with `voltage` in the pulses."""
    u = driver.input_signal()
    u["voltage"] = np.where(u["voltage"] > 0, voltage, 0.0)
    return u


def run(fmi_type, voltage=7.0, start_values=None, calls=None, interval=STEP, log=None, **options):
    """One fmpy run of the protocol, recorded every `interval` (fmpy's Euler
    takes one step per output interval); the result on the 0.01 s grid."""
    names = [n for n, _, _ in FIGURES.values()]
    result = simulate_fmu(
        str(driver.FMU),
        fmi_type=fmi_type,
        stop_time=driver.STOP,
        output_interval=interval,
        record_events=False,
        input=signal(voltage),
        start_values=start_values or {},
        output=names,
        fmi_call_logger=calls,
        debug_logging=log is not None,
        logger=log,
        **options,
    )
    k = result["time"] / STEP
    on_grid = np.isclose(k, np.round(k), rtol=0, atol=1e-6)
    result = result[on_grid]
    assert len(result) == round(driver.STOP / STEP) + 1
    np.testing.assert_allclose(result["time"], driver.grid(STEP), atol=1e-9)
    return result


def figures(result):
    """{(figure, cycle): value} of a run."""
    cycle = np.minimum((result["time"] // PERIOD).astype(int), 1)
    out = {}
    for label, (name, reduce, scale) in FIGURES.items():
        for k in (0, 1):
            out[(label, k + 1)] = reduce(result[name][cycle == k]) * scale
    return out


def compare(label, cs, me, table):
    """Relative deviation of every figure; rows for the table."""
    worst = 0.0
    for key, ref in cs.items():
        dev = abs(me[key] - ref) / abs(ref)
        worst = max(worst, dev)
        table.append(f"| {label} | {key[0]} | {key[1]} | {ref:.6g} | {me[key]:.6g} | {dev:.2e} |")
    return worst


@pytest.fixture(scope="module")
def table():
    rows = [
        "| run | figure | cycle | CS (Radau, 1e-8) | ME | rel. deviation |",
        "|---|---|---:|---:|---:|---:|",
    ]
    yield rows
    print("\n" + "\n".join(rows))


def test_validate_fmu_finds_no_problems():
    assert validate_fmu(str(driver.FMU)) == []


@pytest.mark.parametrize("rtol", [None, 1e-5, 1e-10])
def test_cvode_matches_co_simulation(rtol, table):
    cs = figures(run("CoSimulation"))
    me = figures(run("ModelExchange", relative_tolerance=rtol))
    label = f"CVode rtol {rtol or 'default (1e-8)'}"
    assert compare(label, cs, me, table) < RTOL


def test_euler_at_a_small_step_matches_co_simulation(table):
    """fmpy's explicit Euler (first order, fixed step, events located only
    to within a step): within 0.1 % at h = 1e-4 s, and about ten times
    closer than at h = 1e-3 s."""
    cs = figures(run("CoSimulation"))
    def euler(h):
        return figures(run("ModelExchange", solver="Euler", step_size=h, interval=h))

    coarse = compare("Euler h = 1e-3 s", cs, euler(1e-3), table)
    fine = compare("Euler h = 1e-4 s", cs, euler(1e-4), table)
    assert fine < RTOL
    assert fine < coarse / 3


@pytest.mark.parametrize("label, voltage, values", VARIANTS)
def test_other_parameter_sets(label, voltage, values, table):
    cs = figures(run("CoSimulation", voltage, values))
    me = figures(run("ModelExchange", voltage, values))
    assert compare(f"CVode default, {label}", cs, me, table) < RTOL


def test_events_are_the_branch_switches(table):
    """fmpy's CVode run enters Event Mode at each located crossing and at
    the three voltage steps; every branch switch it makes is one the
    Co-Simulation run makes (the native run of the same protocol reports
    6 branch switches: `sma-actuator simulate`)."""
    calls, me_switches, cs_switches = [], [], []

    def switches(into):
        def log(_env, _name, _status, _category, message):
            if b"transformation branch" in message:
                into.append(message.decode())

        return log

    run("ModelExchange", calls=calls.append, log=switches(me_switches))
    run("CoSimulation", log=switches(cs_switches))
    events = sum(m.startswith("fmi2EnterEventMode") for m in calls)
    table.append(
        f"\nevents: ME (CVode, default tolerance) {events} x fmi2EnterEventMode, "
        f"{len(me_switches)} branch switches; CS on the 0.01 s grid: "
        f"{len(cs_switches)} steps with a branch change"
    )
    assert len(me_switches) == 6
    # The same branch sequence as the Co-Simulation steps report.
    branch = [m.split("branch ")[1].split(" at ")[0] for m in me_switches]
    cs_branch = [m.split("branch ")[1].split(" in ")[0] for m in cs_switches]
    assert branch == cs_branch
    assert events >= 3 + len(me_switches)
