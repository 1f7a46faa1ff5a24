"""Two co-simulation engines that nobody here wrote run the packaged .fmu:
Ecos (ecospy 0.7.2, whose loader fmi4c dlcloses and re-dlopens the FMU's
library for each new instance) and the Open Simulation Platform's libcosim
(libcosimpy 0.0.6, loading through FMI Library). Both from PyPI
(tests/python/requirements.txt); ecospy's libecosc.so needs Debian's
libtbb12 (.ci/run installs it).

Each engine runs the paper's protocol (7 V on [0, 10) and [25, 35) s, 0 V
otherwise, to 50 s, 0.01 s steps) with TWO instances of the FMU in one
simulation: "driven" gets the protocol's voltage, "idle" 0 V. The Integer
parameters go in through each engine's own API before initialization:
limit_action = 2 on both instances, constitutive_law = 2 on the idle one
and, in the second run of each engine, on the driven one too.

- The driven instance's stress, wire_temperature and stroke at every
  communication point equal an fmpy FMU2Slave run (same parameters) on the
  engine's own grid, to 1e-9 relative (measured: bit-identical). The grid
  is the engine's: the FMU's adaptive solver sees the step sizes, and
  grids that differ in the last bit (fmpy's (k+1) h - k h, Ecos's
  t += h, libcosim's integer nanoseconds k h / 1e9) move its results by
  7e-12 relative at 0.01 s steps, 5e-11 at 0.05 s (measured). Ecos calls
  fmi2DoStep(t, h) with t += h; libcosim fmi2DoStep(t_k, t_k+1 - t_k)
  with t_k = k h_ns / 1e9; the times each engine reports are checked
  against that grid exactly.
  (fmpy's simulate_fmu would differ by ~2e-7: its linear interpolation of
  the input table gives 7.000000000000001 V at some points, and the
  adaptive steps follow that last bit.)
- The idle instance stays at ambient: wire_temperature 298.15 K, stroke 0.
- The parameters took effect: read back through each engine (driven 2/1 or
  2/2, idle 2/2: no aliasing between the instances), constitutive_law = 2
  moves the driven instance's cycle-2 peak stress from 146.6 MPa to
  145.1 MPa, and limit_action = 2 (discard) changes how each engine's run
  ends at a limit (test_limit_action_discard_reaches_the_fmu).

Without an engine the tests skip, except under CI (CI set), where they fail.
"""

import importlib
import os

import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave

import driver

STEP = 0.01
NAMES = ["stress", "wire_temperature", "stroke"]
AMBIENT = 298.15

#: Engine -> (module that must import, how to get it).
ENGINES = {
    "ecos": ("ecospy", "pip install ecospy==0.7.2 (tests/python/requirements.txt); apt-get install libtbb12"),
    "libcosim": ("libcosimpy.CosimExecution", "pip install libcosimpy==0.0.6 (tests/python/requirements.txt)"),
}


def require(engine):
    """The engine's Python package, its native library loaded; skip (fail
    under CI) when it is missing."""
    module, how = ENGINES[engine]
    try:
        mod = importlib.import_module(module)
        if engine == "libcosim":
            # libcosimpy loads libcosimc.so on first use: load it now.
            importlib.import_module("libcosimpy._internal").libcosimc()
        return mod
    except (ImportError, OSError) as e:
        msg = f"{engine}: cannot load {module} ({e}); {how}"
        if os.environ.get("CI"):
            pytest.fail(f"CI is set: {msg}")
        pytest.skip(msg)


class StepFailed(Exception):
    """The engine reported a failed step."""


class Ecos:
    """One Ecos simulation of named instances of the FMU."""

    def __init__(self, step, instances):
        require("ecos")
        from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

        EcosLib.set_log_level("warn")
        self.step_size = step
        self.time = 0.0
        with EcosSimulationStructure() as structure:
            for name in instances:
                structure.add_model(name, str(driver.FMU))
            # Parameters: a parameter set of "instance::variable" values
            # (a Python int becomes an Integer), applied by init().
            params = {f"{n}::{p}": v for n, ps in instances.items() for p, v in ps.items()}
            structure.add_parameter_set("parameters", params)
            self.sim = EcosSimulation(structure=structure, step_size=step)
        assert self.sim.init(parameter_set="parameters"), EcosLib.get_last_error()

    def set_voltage(self, name, volts):
        self.sim.set_real(f"{name}::voltage", volts)

    def step(self):
        """One step; returns the engine's time after it, checked against
        its grid: fmi2DoStep(t, h), then t += h."""
        self.time += self.step_size
        t = self.sim.step()
        assert t == self.time
        return t

    def reals(self, name, variables):
        return [self.sim.get_real(f"{name}::{v}") for v in variables]

    def integers(self, name, variables):
        return [self.sim.get_integer(f"{name}::{v}") for v in variables]

    def close(self):
        self.sim.terminate()
        self.sim.free()

    @staticmethod
    def grid(step, n):
        """(t, dt) of each fmi2DoStep Ecos makes."""
        t, out = 0.0, []
        for _ in range(n):
            out.append((t, step))
            t += step
        return out


class Libcosim:
    """One libcosim execution of named instances of the FMU."""

    def __init__(self, step, instances):
        require("libcosim")
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimManipulator import CosimManipulator
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy.CosimSlave import CosimLocalSlave

        log_output_level(CosimLogLevel.WARNING)
        self.step_ns = round(step * 1e9)
        self.steps = 0
        self.ex = CosimExecution.from_step_size(self.step_ns)
        self.slaves, self.index = [], {}
        for name in instances:
            self.slaves.append(CosimLocalSlave(str(driver.FMU), name))
            self.index[name] = self.ex.add_local_slave(self.slaves[-1])
        first = next(iter(self.index.values()))
        self.vr = {v.name.decode(): v.reference for v in self.ex.slave_variables(first)}
        # Inputs during the run: an override manipulator; outputs: the last
        # value observer (fmi2GetReal/GetInteger after every step).
        self.manipulator = CosimManipulator.create_override()
        assert self.ex.add_manipulator(self.manipulator)
        self.observer = CosimObserver.create_last_value()
        assert self.ex.add_observer(self.observer)
        # Parameters: initial values by (slave index, value reference).
        for name, params in instances.items():
            for p, v in params.items():
                if isinstance(v, int):
                    assert self.ex.integer_initial_value(self.index[name], self.vr[p], v)
                else:
                    assert self.ex.real_initial_value(self.index[name], self.vr[p], v)

    def set_voltage(self, name, volts):
        assert self.manipulator.slave_real_values(self.index[name], [self.vr["voltage"]], [volts])

    def step(self):
        """One step; returns the engine's time after it (integer
        nanoseconds, checked against k h_ns), in seconds."""
        if not self.ex.step():
            from libcosimpy._internal import get_last_error_message

            raise StepFailed(get_last_error_message())
        self.steps += 1
        now = self.ex.status().current_time
        assert now == self.steps * self.step_ns
        return now / 1e9

    def reals(self, name, variables):
        return self.observer.last_real_values(self.index[name], [self.vr[v] for v in variables])

    def integers(self, name, variables):
        return self.observer.last_integer_values(self.index[name], [self.vr[v] for v in variables])

    def close(self):
        pass

    @staticmethod
    def grid(step, n):
        """(t, dt) of each fmi2DoStep libcosim makes: its times are integer
        nanoseconds, converted to double at each end of the step."""
        ns = round(step * 1e9)
        points = [k * ns / 1e9 for k in range(n + 1)]
        return list(zip(points, np.diff(points)))


ENGINE_CLASSES = {"ecos": Ecos, "libcosim": Libcosim}


def fmpy_run(unpacked, steps, params):
    """The driven instance alone through fmpy's FMU2Slave: the same
    parameters (fmi2SetInteger before initialization), the protocol's
    voltage set before each fmi2DoStep(t, dt) of `steps`; NAMES after each."""
    unzipdir, md = unpacked
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="reference")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    if params:
        fmu.setInteger([vr[p] for p in params], list(params.values()))
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    rows = []
    for k, (t, dt) in enumerate(steps):
        fmu.setReal([vr["voltage"]], [driver.voltage_at(k * STEP)])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
        rows.append(fmu.getReal([vr[n] for n in NAMES]))
    fmu.terminate()
    fmu.freeInstance()
    return np.array(rows)


def peak_stress_cycle_2(times, stress):
    """The largest stress [MPa] from 25 s on (the second heating pulse)."""
    return float(np.max(stress[np.asarray(times) >= 25.0 - 1e-9]) / 1e6)


@pytest.mark.parametrize("law", [1, 2], ids=["law1", "law2"])
@pytest.mark.parametrize("engine", list(ENGINES))
def test_two_instances_match_fmpy(engine, law, unpacked):
    cls = ENGINE_CLASSES[engine]
    driven = {"limit_action": 2} | ({"constitutive_law": 2} if law == 2 else {})
    idle = {"limit_action": 2, "constitutive_law": 2}
    sim = cls(STEP, {"driven": driven, "idle": idle})
    n = round(driver.STOP / STEP)
    times, rows, rest = [], [], []
    try:
        for k in range(n):
            sim.set_voltage("driven", driver.voltage_at(k * STEP))
            sim.set_voltage("idle", 0.0)
            times.append(sim.step())
            rows.append(sim.reals("driven", NAMES))
            rest.append(sim.reals("idle", ["wire_temperature", "stroke"]))
        # Read back through the engine after the run: each instance keeps its own.
        read_back = {i: sim.integers(i, ["limit_action", "constitutive_law"]) for i in ("driven", "idle")}
    finally:
        sim.close()
    rows, rest = np.array(rows), np.array(rest)

    assert read_back == {"driven": [2, law], "idle": [2, 2]}
    np.testing.assert_allclose(times[-1], driver.STOP, rtol=1e-12)

    steps = cls.grid(STEP, n)
    ref = fmpy_run(unpacked, steps, driven)
    dev = np.abs(rows - ref) / np.abs(ref)
    worst = {name: float(dev[:, i].max()) for i, name in enumerate(NAMES)}
    print(f"\n{engine}, constitutive_law {law}: max rel. deviation from fmpy {worst}")
    for i, name in enumerate(NAMES):
        np.testing.assert_allclose(rows[:, i], ref[:, i], rtol=1e-9, atol=0, err_msg=f"{engine} driven {name}")
    # The run really is the paper's: the wire heats far above ambient.
    assert rows[:, 1].max() > 355.0

    # The idle instance: at ambient, no stroke, the whole run.
    print(f"{engine}: idle wire_temperature {np.unique(rest[:, 0])} K, stroke {np.unique(rest[:, 1])} m")
    np.testing.assert_allclose(rest[:, 0], AMBIENT, rtol=1e-12, atol=0)
    np.testing.assert_allclose(rest[:, 1], 0.0, rtol=0, atol=1e-15)

    # constitutive_law = 2 (paper_rate) is the observable one: its cold state
    # drifts, and the second pulse peaks lower.
    peak = peak_stress_cycle_2(times, rows[:, 0])
    print(f"{engine}, constitutive_law {law}: cycle-2 peak stress {peak:.2f} MPa")
    assert peak == pytest.approx({1: 146.6, 2: 145.1}[law], abs=0.05)


@pytest.mark.parametrize("engine", list(ENGINES))
def test_limit_action_discard_reaches_the_fmu(engine):
    """max_wire_temperature lowered to 300 K, 7 V for 0.3 s: the wire
    crosses it in the step that ends at 0.17 s. limit_action = 1 (warn): the
    run goes on heating. limit_action = 2 (discard): the FMU returns
    fmi2Discard and stays at the step's start (299.97 K). Ecos ignores the
    discard and steps on with the instance frozen there; libcosim stops the
    execution with "Step not complete" at 0.16 s."""
    cls = ENGINE_CLASSES[engine]
    ends = {}
    for action in (1, 2):
        sim = cls(STEP, {"wire": {"limit_action": action, "max_wire_temperature": 300.0}})
        temps, error = [], None
        try:
            for _ in range(30):
                sim.set_voltage("wire", 7.0)
                try:
                    sim.step()
                except StepFailed as e:
                    error = str(e)
                    break
                temps.append(sim.reals("wire", ["wire_temperature"])[0])
            limits = sim.integers("wire", ["limit_exceeded", "limit_action"])
        finally:
            sim.close()
        ends[action] = (temps, error, limits)
    temps, error, limits = ends[1]
    assert error is None and len(temps) == 30 and temps[-1] > 301.0
    assert limits == [2, 1]
    temps, error, limits = ends[2]
    assert temps[15] < 300.0
    if engine == "ecos":
        assert error is None and len(temps) == 30
        assert temps[16:] == [temps[15]] * 14
        assert limits == [2, 2]
    else:
        assert len(temps) == 16
        assert error is not None and "Step not complete" in error
    print(f"\n{engine}: warn ends at {ends[1][0][-1]:.3f} K; discard: {ends[2][1] or 'frozen at'} "
          f"{ends[2][0][-1]:.3f} K")
