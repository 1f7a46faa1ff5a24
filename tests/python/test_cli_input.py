"""`sma-actuator simulate --input FILE.csv` reads fmpy's input format as fmpy
does: the same file through fmpy's simulate_fmu (Co-Simulation) and through
the CLI (native physics) gives the same states bit for bit, with a voltage
that steps and ramps, an ambient ramp and an air-velocity ramp under
cross_flow. The two results differ only in when an output an input feeds
straight through is sampled: the CLI's row at t is after the inputs of t
are set, fmpy's before, so `current` lags by one step in fmpy's wherever
the voltage changes."""

import subprocess

import numpy as np
from fmpy import read_csv, simulate_fmu

import driver

ROWS = """time,voltage,ambient_temperature,air_velocity
0,7,300,0
4,7,305,1
4,0,305,3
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
    assert np.array_equal(res["stress"] / 1e6, cli["stress_MPa"])
    assert np.array_equal(res["muscle_force"], cli["muscle_force_N"])
    assert np.array_equal(res["wire_temperature"] - 273.15, cli["wire_temperature_degC"])
    # current = voltage/R: fmpy samples it before the inputs of t are set,
    # the CLI after, so fmpy's is the CLI's of the step before (R is constant
    # here: the wire stays martensite, below A_s').
    assert np.all(res["martensite_fraction"] == 1.0)
    assert np.array_equal(res["current"][1:], cli["current_A"][:-1])
    assert res["current"][80] > 1.7 and cli["current_A"][80] == 0.0  # t = 4 s
