"""The cost of one fmi2DoStep of the SmaBipennateActuator FMU for the paper's
7 V two-cycle protocol (50 s), at 1 ms and 10 ms communication steps:

- raw ctypes: the .so's C functions called directly (prototypes declared
  once, no per-call checks), the floor of what Python can reach;
- fmpy FMU2Slave: what a user's co-simulation loop in fmpy pays.

Each step sets the voltage and calls doStep, as a master does; the
outputs are read once at the end. Prints figures, asserts nothing; the
pure-physics cost per step is `cargo bench`.

Usage: python bench_dostep.py [--repeat N]
"""

import argparse
import ctypes
import tempfile
import time
from ctypes import byref, c_double, c_uint

import driver
from fmi_ctypes import bind
from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE
from fmpy.fmi2 import fmi2CallbackFreeMemoryTYPE, fmi2StepFinishedTYPE
from fmpy import calloc, free


def _logger(env, instance, status, category, message):
    pass


#: Kept alive for the whole run: the FMU holds pointers to them.
_CALLBACKS = fmi2CallbackFunctions()
_CALLBACKS.logger = fmi2CallbackLoggerTYPE(_logger)
_CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
_CALLBACKS.stepFinished = fmi2StepFinishedTYPE()
_CALLBACKS.componentEnvironment = None


class RawFmu:
    """The FMI 2.0 C API over ctypes, nothing else."""

    def __init__(self, unzipdir, md):
        so = f"{unzipdir}/binaries/linux64/{md.coSimulation.modelIdentifier}.so"
        lib = bind(so, fmi2CallbackFunctions)
        self.lib = lib
        uri = f"file://{unzipdir}/resources".encode()
        self.c = lib.fmi2Instantiate(b"bench", 1, md.guid.encode(), uri, byref(_CALLBACKS), 0, 0)
        assert self.c, "fmi2Instantiate returned NULL"
        check(lib.fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0))
        check(lib.fmi2EnterInitializationMode(self.c))
        check(lib.fmi2ExitInitializationMode(self.c))
        vr = {v.name: v.valueReference for v in md.modelVariables}
        self.voltage_vr = (c_uint * 1)(vr["voltage"])
        self.force_vr = (c_uint * 1)(vr["muscle_force"])
        self.value = (c_double * 1)()

    def set_voltage(self, v):
        self.value[0] = v
        check(self.lib.fmi2SetReal(self.c, self.voltage_vr, 1, self.value))

    def do_step(self, t, h):
        check(self.lib.fmi2DoStep(self.c, t, h, 1))

    def force(self):
        check(self.lib.fmi2GetReal(self.c, self.force_vr, 1, self.value))
        return self.value[0]

    def close(self):
        self.lib.fmi2Terminate(self.c)
        self.lib.fmi2FreeInstance(self.c)


class FmpyFmu:
    """The same loop through fmpy's FMU2Slave."""

    def __init__(self, unzipdir, md):
        self.s = driver.Slave(unzipdir, md, "bench")
        self.s.initialize()
        self.voltage_vr = [self.s.vr["voltage"]]
        self.force_vr = [self.s.vr["muscle_force"]]

    def set_voltage(self, v):
        self.s.fmu.setReal(self.voltage_vr, [v])

    def do_step(self, t, h):
        self.s.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def force(self):
        return self.s.fmu.getReal(self.force_vr)[0]

    def close(self):
        self.s.close()


def check(status):
    if status != 0:
        raise RuntimeError(f"FMI call returned status {status}")


def run(fmu, step):
    """Runs the protocol; returns (seconds, steps, final force)."""
    n = int(round(driver.STOP / step))
    # The schedule is computed beforehand so that only the FMI calls are timed.
    times = [k * step for k in range(n + 1)]
    plan = [(t0, t1 - t0, driver.voltage_at(t0)) for t0, t1 in zip(times, times[1:])]
    start = time.perf_counter()
    for t, h, v in plan:
        fmu.set_voltage(v)
        fmu.do_step(t, h)
    elapsed = time.perf_counter() - start
    return elapsed, n, fmu.force()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per case; the fastest counts")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        unzipdir, md = driver.unpack(tmp)
        print(f"FMU: {driver.FMU}; paper protocol to {driver.STOP} s; best of {args.repeat}")
        print("per step: one fmi2SetReal(voltage) and one fmi2DoStep, as a master loop does")
        print(f"{'interface':<18}{'step':>8}{'steps':>9}{'per step':>14}{'total':>10}   final force")
        for name, cls in (("raw ctypes", RawFmu), ("fmpy FMU2Slave", FmpyFmu)):
            for step in (1e-3, 1e-2):
                best = None
                for _ in range(args.repeat):
                    fmu = cls(unzipdir, md)
                    result = run(fmu, step)
                    fmu.close()
                    best = result if best is None or result[0] < best[0] else best
                elapsed, n, force = best
                print(f"{name:<18}{step * 1e3:>6g} ms{n:>9}{elapsed / n * 1e6:>11.2f} µs{elapsed:>9.3f} s   {force:.6f} N")


if __name__ == "__main__":
    main()
