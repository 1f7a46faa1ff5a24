"""What the README tells a first-time user to run with fmpy: the paper's
7 V protocol from docs/paper-7v-input.csv, through fmpy's command line
(`fmpy simulate --input-file`) and through the README's Python snippet,
without a `missing input` warning; and the FMU's generation date."""

import re
import subprocess
import sys

import numpy as np
from fmpy import read_csv, read_model_description, simulate_fmu

import driver

INPUT = driver.ROOT / "docs/paper-7v-input.csv"
KELVIN = 273.15


def test_fmpy_cli_with_the_shipped_input_file_is_the_native_run(native, tmp_path):
    out = tmp_path / "fmpy.csv"
    cmd = [sys.executable, "-m", "fmpy.cli", "simulate", str(driver.FMU),
           "--input-file", str(INPUT), "--output-interval", "0.01",
           "--output-variables", "muscle_force", "wire_temperature", "stroke",
           "--output-file", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "missing input" not in proc.stdout + proc.stderr
    result = read_csv(str(out))
    assert len(result) == len(native) == 5001
    np.testing.assert_allclose(result["time"], native["time"], rtol=0, atol=1e-9)
    force, ref = result["muscle_force"], native["muscle_force_N"]
    np.testing.assert_allclose(force, ref, rtol=1e-6, atol=1e-6 * np.abs(ref).max())
    temperature = result["wire_temperature"] - KELVIN
    np.testing.assert_allclose(temperature, native["wire_temperature_degC"], rtol=1e-6)


def test_readme_snippet_is_quiet_and_gives_the_readme_figure(capfd):
    res = simulate_fmu(str(driver.FMU), stop_time=50, output_interval=0.01,
                       input=read_csv(str(INPUT)),
                       output=["muscle_force", "wire_temperature", "stroke"])
    captured = capfd.readouterr()
    assert "missing input" not in captured.out + captured.err
    assert f"{res['muscle_force'].max():.1f}" == "225.4"


def test_generation_date_is_set():
    md = read_model_description(str(driver.FMU))
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", md.generationDateAndTime or "")
