"""Drives the SmaBipennateActuator FMU through fmpy's FMU2Slave, as an
importer would: the paper's pulsed-voltage protocol on a communication grid.

Shared by the tests and the benchmark.
"""

import os
import pathlib

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]

#: The packaged FMU (scripts/test.sh sets the variable).
FMU = pathlib.Path(os.environ.get("SMA_ACTUATOR_FMU", ROOT / "target/fmu/SmaBipennateActuator.fmu"))

#: The FMI 3.0 archive (scripts/test.sh sets the variable).
FMU3 = pathlib.Path(os.environ.get("SMA_ACTUATOR_FMU3", ROOT / "target/fmu/SmaBipennateActuator-fmi3.fmu"))

#: The command-line program, for the native reference run.
BIN = pathlib.Path(os.environ.get("SMA_ACTUATOR_BIN", ROOT / "target/release/sma-actuator"))

#: Outputs compared between runs.
OUTPUTS = ["wire_temperature", "muscle_force", "stress", "stroke", "martensite_fraction", "current"]

#: The paper's protocol: 7 V on [0, 10) and [25, 35), 0 V otherwise, to 50 s.
SWITCHES = [(0.0, 7.0), (10.0, 0.0), (25.0, 7.0), (35.0, 0.0)]
STOP = 50.0


def voltage_at(t):
    """The voltage the protocol applies from time t on."""
    v = 0.0
    for start, value in SWITCHES:
        if t >= start - 1e-12:
            v = value
    return v


def input_signal(ambient=298.15):
    """The protocol as an fmpy input signal: a structured array with a repeated
    time row at every voltage jump (value before, then after); the ambient
    temperature and the load are held at their start values."""
    rows = [(0.0, 7.0)]
    for t, v in SWITCHES[1:]:
        rows += [(t, voltage_at(t - 1e-9)), (t, v)]
    rows.append((STOP, voltage_at(STOP)))
    dtype = [(n, np.float64) for n in ("time", "voltage", "ambient_temperature", "load_force")]
    return np.array([(t, v, ambient, 0.0) for t, v in rows], dtype=dtype)


def grid(step, stop=STOP):
    """Communication points k * step (as fmpy computes them), 0 to stop."""
    n = int(round(stop / step))
    return [k * step for k in range(n + 1)]


class Slave:
    """One FMU instance with its value references looked up by name."""

    def __init__(self, unzipdir, md, name="instance"):
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        self.time = 0.0

    def initialize(self, start=0.0):
        self.fmu.setupExperiment(startTime=start)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.time = start

    def set(self, **values):
        names = list(values)
        self.fmu.setReal([self.vr[n] for n in names], [values[n] for n in names])

    def get(self, names=OUTPUTS):
        return self.fmu.getReal([self.vr[n] for n in names])

    def step_to(self, t):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=t - self.time)
        self.time = t

    def run(self, points, voltage=voltage_at):
        """Sets the voltage at each point, steps to the next; returns the
        outputs at every point after the first (an array, one row each)."""
        rows = []
        for t0, t1 in zip(points, points[1:]):
            assert abs(t0 - self.time) < 1e-12
            self.set(voltage=voltage(t0))
            self.step_to(t1)
            rows.append(self.get())
        return np.array(rows)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def unpack(tmpdir):
    """Extracts the FMU once; returns (unzipdir, model description)."""
    return extract(str(FMU), unzipdir=str(tmpdir)), read_model_description(str(FMU))
