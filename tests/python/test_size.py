"""`sma-actuator size` re-run through the .fmu: the command's best designs
(designs.json) are driven through fmpy's FMU2Slave with the same
open-hold-close loop as the native co-simulation (tools/src/sizing/cosim.rs:
linkage, thermostat, phases, in the same floating-point order), and every
recorded series must agree with the native run to 1e-9 relative.

The request is the fmpy damper example's 100 mm branch damper driven by the
paper's one muscle (a search whose answer is known to be feasible; see
tools/tests/sizing.rs), with two lever ratios.
"""

import json
import math
import subprocess

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

import driver

REQUEST = ["--torque", "0.0174", "--torque-closed", "0.008", "--friction", "0.0015",
           "--supply-voltage", "9", "--power-budget", "25", "--design-stress", "345",
           "--open-time", "30", "--close-time", "60", "--diameters", "0.51", "--lengths", "83",
           "--branches", "12", "--pennation-angles", "40", "--levels", "1", "--max-modules", "1",
           "--lever-positions", "0.6,0.9"]

SERIES = ["voltage", "load_force", "angle", "stroke", "wire_temperature", "stress", "power",
          "electrical_energy"]


@pytest.fixture(scope="module")
def designs(tmp_path_factory):
    out = tmp_path_factory.mktemp("size")
    proc = subprocess.run([str(driver.BIN), "size", *REQUEST, "--out-dir", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    doc = json.loads((out / "designs.json").read_text())
    assert doc["feasible"], proc.stdout
    return doc


class Loop:
    """The native co-simulation's loop, through the FMU."""

    def __init__(self, unzipdir, md, design, request):
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        kind = {v.name: v.type for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName="size")
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        for name, value in design["parameters"].items():
            if kind[name] == "Integer":
                self.fmu.setInteger([self.vr[name]], [int(value)])
            else:
                self.fmu.setReal([self.vr[name]], [float(value)])
        self.ambient = design["run"]["ambient_temperature_K"]
        self.fmu.setReal([self.vr["ambient_temperature"]], [self.ambient])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.design, self.request = design, request

    def settle(self, free, compliance, previous):
        """Linkage::settle."""
        r = self.request
        g = self.design["lever_ratio_rad_per_m"]
        slope = (r["torque_open_Nm"] - r["torque_closed_Nm"]) / r["rotation_rad"]
        cg = compliance * g
        denominator = 1.0 / g + cg * slope
        opening = (free - cg * (r["torque_closed_Nm"] + r["friction_Nm"])) / denominator
        closing = (free - cg * (r["torque_closed_Nm"] - r["friction_Nm"])) / denominator
        if opening > previous:
            angle = min(opening, r["rotation_rad"])
        elif closing < previous:
            angle = max(closing, 0.0)
        else:
            angle = previous
        return angle, max((free - angle / g) / compliance, 0.0)

    def drive(self, temperature, resistance):
        """Thermostat::power and drive."""
        r, th = self.request, self.thermostat
        limit = min(r["power_budget_W"], r["supply_voltage_V"] * r["supply_voltage_V"] / resistance)
        error = th["target_K"] - temperature
        raw = th["feedforward_W"] + th["gain_W_per_K"] * error + self.integral
        power = 0.0 if raw < 0.0 else limit if raw > limit else raw
        if power == raw:
            self.integral += th["integral_gain_W_per_K_s"] * error * r["step_s"]
        return math.sqrt(power * resistance)

    def run(self):
        r, vr = self.request, self.vr
        self.thermostat, self.integral = self.design["run"]["thermostat"], 0.0
        rotation, arrival, h = r["rotation_rad"], r["arrival"], r["step_s"]
        angle, force, phase, since, e0, t = 0.0, 0.0, "open", 0.0, 0.0, 0.0
        rows = {k: [] for k in ["time"] + SERIES}
        inputs = [vr["voltage"], vr["ambient_temperature"], vr["load_force"], vr["air_velocity"]]
        after = [vr["stroke"], vr["wire_temperature"], vr["stress"], vr["power"]]
        while True:
            stroke, temperature, resistance = self.fmu.getReal(
                [vr["stroke"], vr["wire_temperature"], vr["resistance"]])
            compliance = -self.fmu.getDirectionalDerivative([vr["stroke"]], [vr["load_force"]], [1.0])[0]
            angle, force = self.settle(stroke + compliance * force, compliance, angle)
            energy = self.fmu.getReal([vr["electrical_energy"]])[0]
            if phase == "open" and angle >= (1.0 - arrival) * rotation:
                phase, since, e0 = "hold", t, energy
            elif phase == "open":
                assert t < r["open_time_s"], "did not open"
            elif phase == "hold" and t >= since + r["hold_time_s"]:
                phase, since = "close", t
            elif phase == "close" and angle <= arrival * rotation:
                return rows
            elif phase == "close":
                assert t - since < r["close_time_s"], "did not close"
            voltage = 0.0 if phase == "close" else self.drive(temperature, resistance)
            self.fmu.setReal(inputs, [voltage, self.ambient, force, r["air_velocity_m_per_s"]])
            now = dict(zip(["stroke", "wire_temperature", "stress", "power"], self.fmu.getReal(after)))
            sample = {"time": t, "voltage": voltage, "load_force": force, "angle": angle,
                      "electrical_energy": energy, **now}
            for k, v in sample.items():
                rows[k].append(v)
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h


def test_the_best_designs_run_through_the_fmu_as_natively_to_1e_9(designs, tmp_path):
    unzipdir = extract(str(driver.FMU), unzipdir=str(tmp_path / "fmu"))
    md = read_model_description(str(driver.FMU))
    assert designs["designs"], "no design to re-run"
    for k, design in enumerate(designs["designs"]):
        loop = Loop(unzipdir, md, design, designs["request"])
        rows = loop.run()
        native = design["run"]["series"]
        assert rows["time"] == native["time"], f"design {k}: the communication grid"
        worst = 0.0
        for name in SERIES:
            scale = max(max(abs(v) for v in native[name]), 1e-300)
            for a, b in zip(rows[name], native[name]):
                worst = max(worst, abs(a - b) / scale)
        print(f"design {k}: {len(rows['time'])} steps, largest difference {worst:.3g} of scale")
        assert worst <= 1e-9, f"design {k}"
        loop.fmu.terminate()
        loop.fmu.freeInstance()
