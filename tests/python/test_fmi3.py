"""The FMI 3.0 archive through fmpy: no problem by its checks; the paper's
7 V protocol in Co-Simulation equal to the 2.0 archive's bit for bit (with
and without early return allowed, as no limit is crossed); Model Exchange
within 1e-6 of the 2.0 Model Exchange on every per-cycle figure; an early
return at a state limit sampled where the limit is crossed."""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import driver
from test_me import FIGURES, figures, signal

NAMES = [n for n, _, _ in FIGURES.values()] + ["current", "strain", "power"]


@pytest.fixture(scope="module")
def fmu3():
    if not driver.FMU3.is_file():
        pytest.fail(f"{driver.FMU3} is missing: build it with `sma-actuator package --fmi-version 3`")
    return str(driver.FMU3)


def run(fmu, fmi_type, **options):
    return simulate_fmu(
        fmu,
        fmi_type=fmi_type,
        stop_time=driver.STOP,
        output_interval=0.01,
        input=signal(7.0),
        output=NAMES,
        record_events=False,
        **options,
    )


def test_validate_fmu_finds_no_problems(fmu3):
    assert validate_fmu(fmu3) == []
    md = read_model_description(fmu3)
    assert md.fmiVersion == "3.0"
    assert md.coSimulation.mightReturnEarlyFromDoStep


@pytest.mark.parametrize("early_return_allowed", [False, True])
def test_co_simulation_is_the_2_0_run_bit_for_bit(fmu3, early_return_allowed):
    two = run(str(driver.FMU), "CoSimulation")
    three = run(fmu3, "CoSimulation", early_return_allowed=early_return_allowed)
    assert len(three) == len(two) == 5001
    for name in ("time",) + tuple(NAMES):
        np.testing.assert_array_equal(three[name], two[name], err_msg=name)


def test_model_exchange_matches_the_2_0_model_exchange(fmu3):
    two, three = figures(run(str(driver.FMU), "ModelExchange")), figures(run(fmu3, "ModelExchange"))
    for key, ref in two.items():
        assert abs(three[key] - ref) <= 1e-6 * abs(ref), (key, ref, three[key])


def test_an_early_return_is_sampled_at_the_limit(fmu3):
    limit = 330.0
    result = simulate_fmu(
        fmu3,
        fmi_type="CoSimulation",
        stop_time=10.0,
        output_interval=0.5,
        input=signal(7.0),
        start_values={"max_wire_temperature": limit, "limit_action": 1},
        output=["wire_temperature", "limit_exceeded"],
        early_return_allowed=True,
    )
    off_grid = result[~np.isclose(result["time"] / 0.5, np.round(result["time"] / 0.5))]
    assert len(off_grid) == 1, result["time"]
    t, temperature = off_grid["time"][0], off_grid["wire_temperature"][0]
    assert 0.0 <= temperature - limit < 1e-6, temperature
    before = result[result["time"] < t]
    assert (before["wire_temperature"] < limit).all()
    assert result["time"][-1] == 10.0, "the run went on after the early return"


def test_event_mode_returns_at_the_switches_and_keeps_the_figures(fmu3):
    """fmpy with use_event_mode and early_return_allowed: the run stops at
    every branch switch (samples off the 0.01 s grid) and its per-cycle
    figures are the 2.0 run's to 1e-6."""
    two = run(str(driver.FMU), "CoSimulation")
    three = run(fmu3, "CoSimulation", early_return_allowed=True, use_event_mode=True)
    k = three["time"] / 0.01
    on_grid = np.isclose(k, np.round(k), rtol=0, atol=1e-6)
    assert (~on_grid).sum() >= 6, three["time"][~on_grid]
    grid = three[on_grid]
    # fmpy records an input event's instant twice (before and after it).
    assert len(np.unique(np.round(grid["time"] / 0.01))) == 5001
    ref, got = figures(two), figures(grid)
    for key, value in ref.items():
        assert abs(got[key] - value) <= 1e-6 * abs(value), (key, value, got[key])
