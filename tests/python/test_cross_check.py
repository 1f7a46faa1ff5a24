"""The FMI Cross-Check tree (scripts/cross/cross-check.sh): every model
directory passes fmpy.cross_check's validate_test_fmu, and on linux64 fmpy's
own run of the .fmu agrees with the native reference by validate_result.

SMA_CROSS_CHECK_DIR is the tree's root (scripts/test.sh sets it)."""

import os
import pathlib
import re
import tomllib
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import validate_test_fmu
from fmpy.util import read_csv, read_ref_opt_file

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODEL = "SmaBipennateActuator"


def tree():
    d = os.environ.get("SMA_CROSS_CHECK_DIR")
    if not d:
        pytest.skip("SMA_CROSS_CHECK_DIR not set (scripts/test.sh sets it)")
    return pathlib.Path(d)


def model_dirs():
    dirs = sorted(tree().glob(f"fmus/2.0/*/*/sma-actuator/*/{MODEL}"))
    assert dirs, f"no model directory under {tree()}"
    return dirs


def cargo_version():
    with open(ROOT / "Cargo.toml", "rb") as f:
        return tomllib.load(f)["workspace"]["package"]["version"]


def test_every_model_directory_validates():
    for d in model_dirs():
        assert validate_test_fmu(str(d)) == [], d
        assert (d / f"{MODEL}.fmu").stat().st_size <= 10e6


def test_a_directory_per_platform_and_interface_of_the_fmu():
    dirs = model_dirs()
    fmu = dirs[0] / f"{MODEL}.fmu"
    md = read_model_description(str(fmu))
    with zipfile.ZipFile(fmu) as z:
        platforms = {n.split("/")[1] for n in z.namelist() if re.match(r"binaries/[^/]+/[^/]+$", n)}
    kinds = {"cs"} | ({"me"} if md.modelExchange is not None else set())
    found = {(d.parts[-5], d.parts[-4]) for d in dirs}
    assert found == {(k, p) for k in kinds for p in platforms}
    assert {d.parts[-2] for d in dirs} == {md.version} == {cargo_version()}


def test_fmpy_result_matches_the_reference_on_linux64():
    d = tree() / f"fmus/2.0/cs/linux64/sma-actuator/{cargo_version()}/{MODEL}"
    opt = read_ref_opt_file(str(d / f"{MODEL}_ref.opt"))
    reference = read_csv(str(d / f"{MODEL}_ref.csv"))
    result = simulate_fmu(
        str(d / f"{MODEL}.fmu"),
        start_time=opt["StartTime"],
        stop_time=opt["StopTime"],
        output_interval=opt["StepSize"],
        relative_tolerance=opt["RelTol"],
        input=read_csv(str(d / f"{MODEL}_in.csv")),
        output=list(reference.dtype.names[1:]),
    )
    problem = validate_result(result, reference, opt["StartTime"], opt["StopTime"])
    assert problem is None, problem
    # Not only inside fmpy's band: the peak temperature to 1e-6 relative.
    peak = np.max(result["wire_temperature"])
    assert abs(peak / np.max(reference["wire_temperature"]) - 1) < 1e-6


def test_documentation_names_each_platform_and_the_licenses_are_in():
    fmu = model_dirs()[0] / f"{MODEL}.fmu"
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
        html = z.read("documentation/index.html").decode()
    platforms = {n.split("/")[1] for n in names if re.match(r"binaries/[^/]+/[^/]+$", n)}
    assert "linux64" in platforms
    for p in platforms:
        assert f"<code>binaries/{p}</code>" in html, p
    for lic in ["LICENSE.txt", "THIRD-PARTY.md", "MIT.txt", "Apache-2.0.txt"]:
        assert f"documentation/licenses/{lic}" in names, lic
