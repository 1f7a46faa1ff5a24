"""`sma-actuator simulate --input FILE.csv` reads fmpy's input format as fmpy
does: one file (a voltage that steps and ramps, an ambient ramp, an
air-velocity ramp under cross_flow, a ramp corner off the output grid)
through fmpy's simulate_fmu (Co-Simulation) and through the CLI (native
physics) gives the same states to the last bits of the interpolated inputs.
The two results differ only in when an output an input feeds straight
through is sampled: the CLI's row at t is after the inputs of t are set,
fmpy's before, so `current` lags by one step in fmpy's wherever the voltage
changes."""

import subprocess

import numpy as np
from fmpy import read_csv, simulate_fmu

import driver

# A ramp corner off the output grid (6.03 s): neither fmpy nor the CLI
# stops there; both stop at the jump (4 s, a time given twice).
ROWS = """time,voltage,ambient_temperature,air_velocity
0,7,300,0
4,7,305,1
4,0,305,3
6.03,4,299,3
8,5,295,3
12,5,295,0
"""


def test_an_input_file_gives_fmpys_states_bit_for_bit(tmp_path):
    inputs = tmp_path / "inputs.csv"
    inputs.write_text(ROWS)
    csv, png = tmp_path / "cli.csv", tmp_path / "cli.png"
    subprocess.run([str(driver.BIN), "simulate", "--input", str(inputs),
                    "--param", "convection_model=2", "--output-step", "0.05",
                    "--csv", str(csv), "--plot", str(png)], check=True, capture_output=True)
    cli = np.genfromtxt(csv, delimiter=",", names=True)
    res = simulate_fmu(str(driver.FMU), stop_time=12, output_interval=0.05,
                       input=read_csv(str(inputs)), start_values={"convection_model": 2},
                       output=["wire_temperature", "stress", "muscle_force", "current",
                               "martensite_fraction"])
    assert len(res) == len(cli) == 241
    assert np.array_equal(res["time"], cli["time"])
    # The same steps and inputs; the interpolated inputs may differ in the
    # last bit (fmpy weighs v0 and v1; the CLI is exact on flat segments),
    # while a different grid or hold would differ by ~1e-3.
    same = {"rtol": 1e-12, "atol": 0}
    np.testing.assert_allclose(res["stress"] / 1e6, cli["stress_MPa"], **same)
    np.testing.assert_allclose(res["muscle_force"], cli["muscle_force_N"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(res["wire_temperature"] - 273.15, cli["wire_temperature_degC"], **same)
    # current = voltage/R: fmpy samples it before the inputs of t are set,
    # the CLI after, so fmpy's is the CLI's of the step before (R is constant
    # here: the wire stays martensite, below A_s').
    assert np.all(res["martensite_fraction"] == 1.0)
    np.testing.assert_allclose(res["current"][1:], cli["current_A"][:-1], **same)
    assert res["current"][80] > 1.7 and cli["current_A"][80] == 0.0  # t = 4 s
