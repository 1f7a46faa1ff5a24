"""Over a life, through the .fmu: closed heat/cool cycles close.

The default constitutive law (constitutive_law = 1, integrated) makes the
stress a function of the state, so a cold, unpowered actuator comes back to
the same stroke after every cycle, however many. Eq (2) as the paper prints
it (constitutive_law = 2, paper_rate) does not: its cold state creeps
contracted with every cycle. Both are pinned here as fmpy's FMU2Slave sees
them (crates/sma-model/tests/model/life.rs pins the same figures natively).

The loops call FMU2Slave's fmi2SetReal / fmi2DoStep with prebuilt ctypes
arrays: a year of 60 s steps is 525,600 steps, 3.5 to 6 s this way.
"""

from ctypes import c_double, c_uint

import numpy as np
import pytest
from fmpy.fmi2 import fmi2True

import driver

#: The paper cycle: 7 V for 10 s, then 0 V for 15 s.
CYCLE, HEAT, VOLTS = 25.0, 10.0, 7.0
#: The building day: 6 V for 15 min at 08:00 and at 17:00, 60 s steps.
DAY_STEPS, DAY_VOLTS = 1440, 6.0
ON_MINUTES = set(range(480, 495)) | set(range(1020, 1035))

INTEGRATED, PAPER_RATE = 1, 2


def slave(unpacked, law=None):
    """An initialized instance; `law` sets constitutive_law (None: the
    FMU's default)."""
    s = driver.Slave(*unpacked)
    if law is not None:
        s.fmu.setInteger([s.vr["constitutive_law"]], [law])
    s.initialize()
    return s


def drive(s, steps, voltages, h, sample_every):
    """Takes `steps` steps on the grid k*h, setting the voltage
    voltages[k % len(voltages)] before step k; returns (stroke, stress)
    after every `sample_every` steps."""
    fmu = s.fmu
    set_real, do_step, c = fmu.fmi2SetReal, fmu.fmi2DoStep, fmu.component
    vr, value = (c_uint * 1)(s.vr["voltage"]), (c_double * 1)()
    period, t, samples = len(voltages), 0.0, []
    for k in range(steps):
        value[0] = voltages[k % period]
        set_real(c, vr, 1, value)
        t_next = (k + 1) * h
        do_step(c, t, t_next - t, fmi2True)
        t = t_next
        if (k + 1) % sample_every == 0:
            samples.append(s.get(["stroke", "stress"]))
    s.time = t
    return np.array(samples)


def paper_cycles(unpacked, law=None, cycles=200, h=0.05):
    """(stroke [m], stress [Pa]) at the end of each paper cycle, t = 25 k s."""
    n, on = round(CYCLE / h), round(HEAT / h)
    s = slave(unpacked, law)
    try:
        return drive(s, cycles * n, [VOLTS if k < on else 0.0 for k in range(n)], h, n)
    finally:
        s.close()


def building_midnights(unpacked, law=None, days=365):
    """The stroke (m) at each midnight of `days` building days."""
    s = slave(unpacked, law)
    try:
        day = [DAY_VOLTS if m in ON_MINUTES else 0.0 for m in range(DAY_STEPS)]
        return drive(s, days * DAY_STEPS, day, 60.0, DAY_STEPS)[:, 0]
    finally:
        s.close()


def test_the_default_law_is_integrated(unpacked):
    _, md = unpacked
    law = next(v for v in md.modelVariables if v.name == "constitutive_law")
    assert (law.type, law.causality, law.variability) == ("Integer", "parameter", "fixed")
    assert int(law.start) == INTEGRATED


def test_two_hundred_paper_cycles_end_where_cycle_10_ended(unpacked):
    ends = paper_cycles(unpacked)  # default parameters: the integrated law
    assert len(ends) == 200
    (x10, s10), (x200, s200) = ends[9], ends[199]
    # The spec: within 1 um of stroke and 0.5 MPa of stress.
    assert abs(x200 - x10) < 1e-6, f"stroke {x10 * 1e6:.4f} -> {x200 * 1e6:.4f} um"
    assert abs(s200 - s10) < 0.5e6, f"stress {s10 / 1e6:.4f} -> {s200 / 1e6:.4f} MPa"
    # Measured: 19.3328 um and 31.4263 MPa at cycle 10 and at cycle 200
    # (the first cycles still settle: 17.29 um after cycle 1, 19.12 after 2).
    assert x10 * 1e6 == pytest.approx(19.3328, abs=0.01)
    assert s10 / 1e6 == pytest.approx(31.4263, abs=0.005)
    assert abs(x200 - x10) < 1e-9 and abs(s200 - s10) < 1e3


def test_eq_2_as_printed_drifts_with_every_paper_cycle(unpacked):
    ends = paper_cycles(unpacked, PAPER_RATE)

    def stroke_um(k):
        return ends[k - 1][0] * 1e6

    def stress_mpa(k):
        return ends[k - 1][1] / 1e6

    # The law as printed, as measured: not a bug to fix.
    assert stroke_um(1) == pytest.approx(19.645, abs=0.01)
    assert stroke_um(10) == pytest.approx(53.515, abs=0.01)
    assert stress_mpa(10) == pytest.approx(40.250, abs=0.005)
    assert stroke_um(200) == pytest.approx(443.03, abs=0.1)
    assert stress_mpa(200) == pytest.approx(140.52, abs=0.05)
    # It creeps every cycle, contracted and under more stress.
    assert np.all(np.diff(ends[:, 0]) > 0) and np.all(np.diff(ends[:, 1]) > 0)


def test_a_building_year_comes_back_to_the_same_cold_stroke_every_midnight(unpacked):
    midnights = building_midnights(unpacked)  # default parameters: integrated
    assert len(midnights) == 365
    day2, day365 = midnights[1], midnights[364]
    # The spec: day 365 within 1 um of day 2. Measured: 0.000003 um and
    # -0.013 um, the as-built cold state up to the integration error after
    # 730 transformations.
    assert abs(day365 - day2) < 1e-6, f"{day2 * 1e6:.4f} -> {day365 * 1e6:.4f} um"
    assert np.abs(midnights).max() < 0.1e-6


def test_a_building_month_under_eq_2_as_printed_creeps_contracted(unpacked):
    # A month is enough to show it (a year ends at 759 um).
    midnights = building_midnights(unpacked, PAPER_RATE, days=30)
    assert midnights[0] * 1e6 == pytest.approx(9.340, abs=0.01)
    assert midnights[1] * 1e6 == pytest.approx(18.582, abs=0.01)
    assert midnights[29] * 1e6 == pytest.approx(242.51, abs=0.05)
