"""What the README tells a first-time user to run with fmpy: the paper's
7 V protocol from docs/paper-7v-input.csv, through fmpy's command line
(`fmpy simulate --input-file`) and through the README's Python snippets,
run as they are written there, printing the figures their comments give,
without a `missing input` warning; and the FMU's generation date."""

import contextlib
import io
import os
import re
import subprocess
import sys

import numpy as np
from fmpy import read_csv, read_model_description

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


README = driver.ROOT / "README.md"
README_FMU = "target/fmu/SmaBipennateActuator.fmu"
README_FMU3 = "target/fmu/SmaBipennateActuator-fmi3.fmu"


def readme_python_blocks():
    """The README's ```python blocks, in order (the quick start)."""
    return re.findall(r"^```python\n(.*?)^```", README.read_text(), flags=re.S | re.M)


def printed_figures(block):
    """The figures the README's comments say each print() gives: "# 225.4 N"."""
    return re.findall(r"^print\(.*#\s*([-+0-9.]+ [^\s:,;()]+)", block, flags=re.M)


def test_readme_python_blocks_print_the_figures_their_comments_give(capfd):
    blocks = readme_python_blocks()
    assert len(blocks) >= 3, "the README's quick start has a CS, an ME and an FMI 3.0 snippet"
    namespace, cwd = {}, os.getcwd()
    os.chdir(driver.ROOT)  # the README's paths are relative to the repository root
    try:
        for block in blocks:
            expected = printed_figures(block)
            assert expected, f"no `print(...)  # figure unit` in:\n{block}"
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                code = block.replace(README_FMU, str(driver.FMU)).replace(README_FMU3, str(driver.FMU3))
                exec(compile(code, "README.md", "exec"), namespace)
            assert out.getvalue().split("\n")[:-1] == expected, block
    finally:
        os.chdir(cwd)
    captured = capfd.readouterr()
    assert "missing input" not in captured.out + captured.err


def test_generation_date_is_set():
    md = read_model_description(str(driver.FMU))
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", md.generationDateAndTime or "")
