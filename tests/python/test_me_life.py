"""Model Exchange over many cycles through stock fmpy (CVode).

12 paper cycles (7 V for 10 s, 0 V for 15 s) at every tolerance and output
interval a user is likely to pick, under both forms of the constitutive
law: every cycle's peak stress within 1 % of the Co-Simulation run on the
same output grid. Before the indicators had a hysteresis, CVode's secant
could land on T = A_s' bit for bit, where the raw indicator is exactly 0;
that "not yet crossed" zero was re-armed past and a whole cycle heated to
~103 °C with ξ = 1 (peak stress ~56 MPa against ~152 MPa). And a slowly
varying input, which fmpy's ME loop applies only between integrator calls,
must not make CVode give up (it did with energy nominals of 1 J).
"""

import numpy as np
import pytest
from fmpy import simulate_fmu

import driver

CYCLES = 12
PERIOD = 25.0
ON = 10.0
INTEGRATED, PAPER_RATE = 1, 2


def pulses():
    """12 paper cycles as an fmpy input, a repeated time at every jump."""
    rows = [(0.0, 7.0)]
    for k in range(CYCLES):
        rows += [(k * PERIOD + ON, 7.0), (k * PERIOD + ON, 0.0)]
        if k + 1 < CYCLES:
            rows += [((k + 1) * PERIOD, 0.0), ((k + 1) * PERIOD, 7.0)]
    rows.append((CYCLES * PERIOD, 0.0))
    return np.array(rows, dtype=[("time", np.float64), ("voltage", np.float64)])


def peak_stress(fmi_type, law, interval, **options):
    """Each cycle's peak stress (Pa) on the output grid."""
    result = simulate_fmu(
        str(driver.FMU),
        fmi_type=fmi_type,
        stop_time=CYCLES * PERIOD,
        output_interval=interval,
        input=pulses(),
        output=["stress"],
        start_values={"constitutive_law": law},
        **options,
    )
    cycle = np.minimum((result["time"] // PERIOD).astype(int), CYCLES - 1)
    return np.array([result["stress"][cycle == k].max() for k in range(CYCLES)])


@pytest.mark.parametrize("law", [INTEGRATED, PAPER_RATE])
@pytest.mark.parametrize("interval", [0.05, 0.1, 0.2, 0.25])
def test_every_cycle_transforms_at_every_tolerance(law, interval):
    cs = peak_stress("CoSimulation", law, interval)
    # Every cycle transforms in Co-Simulation (recovery stress > 100 MPa).
    assert cs.min() > 100e6
    for tol in (None, 1e-5, 1e-6):
        options = {} if tol is None else {"relative_tolerance": tol}
        me = peak_stress("ModelExchange", law, interval, **options)
        deviation = np.abs(me / cs - 1.0)
        worst = int(deviation.argmax())
        # Measured: at most 5.9e-3 (rtol 1e-5), 4e-4 (1e-6), 7e-6 (default).
        assert deviation.max() < 0.01, (
            f"law {law}, output {interval} s, rtol {tol}: cycle {worst + 1} peaks at "
            f"{me[worst] / 1e6:.1f} MPa, Co-Simulation {cs[worst] / 1e6:.1f} MPa"
        )


def test_an_ambient_ramp_for_a_day_completes_in_stock_fmpy_model_exchange():
    # 2 K/h for a day at 0 V, fmpy's default output interval and
    # tolerance; fmpy applies the input only between CVode calls, so the
    # derivative jumps at every output point.
    day = 86400.0
    ramp = np.array(
        [(0.0, 0.0, 298.15, 0.0), (day, 0.0, 298.15 + 48.0, 0.0)],
        dtype=[(n, np.float64) for n in ("time", "voltage", "ambient_temperature", "load_force")],
    )
    result = simulate_fmu(str(driver.FMU), fmi_type="ModelExchange", stop_time=day,
                          input=ramp, output=["wire_temperature"])
    assert result["time"][-1] == pytest.approx(day)
    # The wire follows the ambient (its time constant is seconds, not hours).
    assert result["wire_temperature"][-1] == pytest.approx(298.15 + 48.0, abs=0.01)
