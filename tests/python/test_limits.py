"""The validity limits through fmpy: a steady 7 V crosses the 345 MPa yield
strength at about 25 s (Table 1). `limit_action` says what the FMU does."""

import numpy as np
from fmpy import simulate_fmu

import driver

YIELD = 345e6
#: Bits of `limit_exceeded`.
BEYOND_YIELD, OVERHEATED = 1, 2


def steady_7v(**start_values):
    return simulate_fmu(
        str(driver.FMU),
        stop_time=50.0,
        output_interval=0.1,
        start_values={"voltage": 7.0, "ambient_temperature": 298.15, "load_force": 0.0, **start_values},
        output=["stress", "wire_temperature", "limit_exceeded"],
    )


def test_warn_by_default_gives_the_whole_run_with_the_overstress_visible():
    result = steady_7v()
    assert result["time"][-1] == 50.0
    assert len(result) == 501
    beyond = (result["limit_exceeded"] & BEYOND_YIELD) != 0
    # Exactly the points beyond 345 MPa are flagged, from about 25 s on.
    np.testing.assert_array_equal(beyond, result["stress"] > YIELD)
    first = result["time"][np.argmax(beyond)]
    assert 15.0 < first < 35.0, first
    assert beyond[-1]
    assert result["stress"][0] < YIELD


def test_discard_keeps_the_result_up_to_the_last_successful_time():
    warned = steady_7v()
    result = steady_7v(limit_action=2)
    last = result["time"][-1]
    crossing = warned["time"][np.argmax(warned["stress"] > YIELD)]
    # fmpy reads fmi2Terminated = true and stops at fmi2LastSuccessfulTime:
    # the last point within the limit, one output step before the crossing.
    assert last == crossing - 0.1 or np.isclose(last, crossing - 0.1), (last, crossing)
    assert (result["stress"] <= YIELD).all()
    # The values are those of the last successful time; limit_exceeded,
    # read after the discarded step, names the limit that discarded it.
    assert (result["limit_exceeded"][:-1] == 0).all()
    assert result["limit_exceeded"][-1] == BEYOND_YIELD
    n = len(result)
    np.testing.assert_array_equal(result["stress"][: n - 1], warned["stress"][: n - 1])
