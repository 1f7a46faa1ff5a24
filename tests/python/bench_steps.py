"""Cost per fmi2DoStep through raw ctypes, for several FMU binaries side by
side (ours, a baseline build, the trivial Dahlquist FMU of
benches/trivial_fmu): the paper protocol at 1 ms, 10 ms and 100 ms (50 s,
7 V pulses), a day of 60 s steps and a month of 900 s steps (0 V but for two
900 s steps a day at 5 V, the ambient set anew every step, a daily swing of
+-5 K), and one doStep of 1e6 s and of 1e7 s at 0 V (status, time, wire
temperature). The month once more with the tolerance 1e-6 a building master
may give in fmi2SetupExperiment (the others: none given, the model's 1e-8).
Needs only ctypes. Prints, asserts nothing.

Usage: python bench_steps.py --so ours=PATH [--so trivial=PATH ...]
         [--guid GUID] [--repeat N] [--case NAME]   (--case: one case, once,
         for callgrind: the instructions of a case minus those of case none,
         over its steps (1ms 50000, 60s-day 1440, 900s-month and
         900s-tol1e-6 2880), are one step's, Python's loop included)
"""

import argparse
import ctypes
import math
import time
from ctypes import byref, c_char_p, c_double, c_int, c_uint, c_void_p

from fmi_ctypes import bind

VOLTAGE, AMBIENT, WIRE_TEMPERATURE = 1, 2, 12
PAPER_STOP = 50.0

LOGGER = ctypes.CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p)
ALLOC = ctypes.CFUNCTYPE(c_void_p, ctypes.c_size_t, ctypes.c_size_t)
FREE = ctypes.CFUNCTYPE(None, c_void_p)
libc = ctypes.CDLL(None)
libc.calloc.restype = c_void_p
libc.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
libc.free.argtypes = [c_void_p]


class Callbacks(ctypes.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", ALLOC), ("freeMemory", FREE),
                ("stepFinished", c_void_p), ("componentEnvironment", c_void_p)]


_CB = Callbacks(LOGGER(lambda *a: None), ALLOC(lambda n, s: libc.calloc(n, s)),
                FREE(lambda p: libc.free(p)), None, None)


def paper_voltage(t):
    # Two 7 V pulses: on 0-10 s and 25-35 s (the paper's protocol).
    return 7.0 if (t % 25.0) < 10.0 else 0.0


class Raw:
    def __init__(self, so, guid, tolerance=None):
        lib = bind(so, Callbacks)
        self.lib = lib
        self.c = lib.fmi2Instantiate(b"bench", 1, guid.encode(), b"file:///tmp", byref(_CB), 0, 0)
        assert self.c, "fmi2Instantiate returned NULL"
        defined = 0 if tolerance is None else 1
        for status in (lib.fmi2SetupExperiment(self.c, defined, c_double(tolerance or 0.0), 0.0, 0, 0.0),
                       lib.fmi2EnterInitializationMode(self.c), lib.fmi2ExitInitializationMode(self.c)):
            assert status == 0, status
        self.vr = (c_uint * 2)(VOLTAGE, AMBIENT)
        self.val = (c_double * 2)()
        self.out_vr = (c_uint * 1)(WIRE_TEMPERATURE)

    def close(self):
        self.lib.fmi2Terminate(self.c)
        self.lib.fmi2FreeInstance(self.c)

    def temperature(self):
        self.lib.fmi2GetReal(self.c, self.out_vr, 1, self.val)
        return self.val[0]


def paper(fmu, h):
    n = int(round(PAPER_STOP / h))
    plan = [(k * h, paper_voltage(k * h)) for k in range(n)]
    set_real, do_step, c, vr, val = fmu.lib.fmi2SetReal, fmu.lib.fmi2DoStep, fmu.c, fmu.vr, fmu.val
    start = time.perf_counter()
    for t, v in plan:
        val[0] = v
        set_real(c, vr, 1, val)
        do_step(c, t, h, 1)
    return time.perf_counter() - start, n


def building_inputs(t):
    """(voltage, ambient) from t on in the building cases: 5 V in two 900 s
    windows a day (06:00, 18:00), else 0 V; the ambient 293.15 K +- 5 K,
    a daily sine. Shared with bench_dostep.py's year through fmpy."""
    day = t % 86400
    on = (21600 <= day < 22500) or (64800 <= day < 65700)
    return 5.0 if on else 0.0, 293.15 + 5.0 * math.sin(2 * math.pi * t / 86400)


def building(fmu, h, days):
    """h-second steps for `days` of building_inputs, set at every step."""
    n = int(round(days * 86400 / h))
    plan = [(k * h, *building_inputs(k * h)) for k in range(n)]
    set_real, do_step, c, vr, val = fmu.lib.fmi2SetReal, fmu.lib.fmi2DoStep, fmu.c, fmu.vr, fmu.val
    bad = 0
    start = time.perf_counter()
    for t, v, amb in plan:
        val[0], val[1] = v, amb
        set_real(c, vr, 2, val)
        bad += do_step(c, t, h, 1) > 1
    return time.perf_counter() - start, n, bad


def month(fmu):
    """The building month of 900 s steps: (elapsed, steps)."""
    return building(fmu, 900.0, 30)[:2]


CASES = {
    "none": lambda f: (0.0, 1),
    "1ms": lambda f: paper(f, 1e-3),
    "10ms": lambda f: paper(f, 1e-2),
    "100ms": lambda f: paper(f, 1e-1),
    "60s-day": lambda f: building(f, 60.0, 1)[:2],
    "900s-month": month,
    "900s-tol1e-6": month,
}
# The tolerance a case gives in fmi2SetupExperiment (none: the model's).
TOLERANCE = {"900s-tol1e-6": 1e-6}


def one_step(fmu, span):
    start = time.perf_counter()
    status = fmu.lib.fmi2DoStep(fmu.c, 0.0, span, 1)
    return status, time.perf_counter() - start, fmu.temperature()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--so", action="append", required=True, help="label=path")
    ap.add_argument("--guid", default="")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--case")
    args = ap.parse_args()
    sos = [s.split("=", 1) for s in args.so]
    if args.case:
        for label, so in sos:
            fmu = Raw(so, args.guid, TOLERANCE.get(args.case))
            print(label, args.case, CASES[args.case](fmu))
            fmu.close()
        return
    print(f"raw ctypes, one fmi2SetReal + one fmi2DoStep per step; best of {args.repeat}; us per step")
    print(f"{'case':<12}" + "".join(f"{label:>14}" for label, _ in sos) + "   (ratio to the last column)")
    rows = {}
    for case, fn in CASES.items():
        if case == "none":
            continue
        row = []
        for label, so in sos:
            best = math.inf
            for _ in range(args.repeat):
                fmu = Raw(so, args.guid, TOLERANCE.get(case))
                elapsed, n = fn(fmu)
                fmu.close()
                best = min(best, elapsed / n * 1e6)
            row.append(best)
        rows[case] = row
        ratios = " ".join(f"{r / row[-1]:.2f}x" for r in row[:-1])
        print(f"{case:<12}" + "".join(f"{r:>14.2f}" for r in row) + f"   {ratios}")
    print(f"{'900s / 1ms':<12}" + "".join(f"{m / p:>13.2f}x" for m, p in zip(rows["900s-month"], rows["1ms"]))
          + "   (a 900 s step of the month over a 1 ms step of the paper protocol)")
    print(f"{'tol 1e-6':<12}" + "".join(f"{m / p:>13.2f}x" for m, p in zip(rows["900s-tol1e-6"], rows["1ms"]))
          + "   (the same month at the master's tolerance 1e-6 over the same 1 ms step)")
    for span in (1e6, 1e7):
        for label, so in sos:
            fmu = Raw(so, args.guid)
            status, secs, temp = one_step(fmu, span)
            fmu.close()
            print(f"one doStep of {span:g} s at 0 V, {label}: status {status}, {secs * 1e3:.3f} ms, "
                  f"wire temperature {temp:.6f} K")


if __name__ == "__main__":
    main()
