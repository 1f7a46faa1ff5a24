#!/usr/bin/env python3
"""The sensitivity sweep of the paper's Fig. 6 through the actuator FMU, on
dask.distributed.

Six factors (V_in, l0, alpha, K_x, n, h_T) are sampled over the paper's
ranges; each sample runs the paper's protocol (V_in for 10 s on, 15 s off,
two cycles, 50 s) through SmaBipennateActuator.fmu with fmpy, and the peak
muscle force is ranked against each factor (Spearman's rho).

The samples are those of the native `sma-actuator sweep` for the same
--samples/--seed/--design (the same SplitMix64 Latin hypercube, ported
here), or exactly the rows of a native sweep.csv given with --samples-csv,
in which case the native coefficients are printed beside the Dask ones.

Runs on a LocalCluster by default; --scheduler ADDRESS uses any running
dask scheduler instead (its workers need fmpy and numpy, and run the FMU's
linux64 binary; the FMU itself is shipped to them, no shared disk needed).

The FMU's warnings (one per validity-limit crossing) are counted by kind and
the first few printed; --verbose prints them all. --write-readme FILE puts
the run's tables into FILE between marker lines, so the README's figures
are always those of a run.

    python examples/sweep_dask/sweep.py --fmu target/fmu/SmaBipennateActuator.fmu --samples 200 --out out/sweep_dask
"""

import argparse
import csv
import datetime
import hashlib
import json
import logging
import math
import os
import pathlib
import platform
import shutil
import sys
import tempfile
import threading
import time
import types

import numpy as np

KELVIN = 273.15
DEG = math.pi / 180.0
MASK = (1 << 64) - 1

# ------------------------------------------------------------ the factors
# As tools/src/studies/sweep.rs: (FMU name or "voltage", symbol, CSV column of the
# native sweep.csv, display scale from SI, lo, hi (SI), integer).
FACTORS = [
    ("voltage", "V_in", "voltage_V", 1.0, 4.0, 10.0, False),
    ("wire_length", "l0", "wire_length_mm", 1e3, 40e-3, 100e-3, False),
    ("pennation_angle", "alpha", "pennation_angle_deg", 1.0 / DEG, 20.0 * DEG, 60.0 * DEG, False),
    ("spring_stiffness", "K_x", "spring_stiffness_N_per_m", 1.0, 400.0, 800.0, False),
    ("branches", "n", "branches", 1.0, 4.0, 24.0, True),
    ("convection_coefficient", "h_T", "convection_coefficient_W_per_m2K", 1.0, 40.0, 100.0, False),
]

#: The paper's protocol (crates/sma-model/src/protocol.rs, Protocol::default()).
ON_TIME, OFF_TIME, CYCLES, STOP_TIME = 10.0, 15.0, 2, 50.0

#: A sample is usable when the wire stayed at or below this (K), as the
#: native sweep's OVERHEAT_LIMIT (tools/src/studies/evaluate.rs).
OVERHEAT_LIMIT = 200.0 + KELVIN


# --------------------------------------------- sampling (tools/src/studies/sampling.rs)

class SplitMix64:
    """The native sweep's generator, bit for bit."""

    def __init__(self, seed):
        self.state = seed & MASK

    def next_u64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def next_f64(self):
        return (self.next_u64() >> 11) * (1.0 / (1 << 53))

    def below(self, n):
        threshold = ((1 << 64) - n) % n
        while True:
            m = self.next_u64() * n
            if (m & MASK) >= threshold:
                return m >> 64

    def shuffle(self, items):
        for i in range(len(items) - 1, 0, -1):
            j = self.below(i + 1)
            items[i], items[j] = items[j], items[i]


def unit_points(design, n, seed, dims=len(FACTORS)):
    rng = SplitMix64(seed)
    if design == "uniform":
        return [[rng.next_f64() for _ in range(dims)] for _ in range(n)]
    points = [[0.0] * dims for _ in range(n)]
    strata = list(range(n))
    for d in range(dims):
        rng.shuffle(strata)
        for point, s in zip(points, strata):
            point[d] = (s + rng.next_f64()) / n
    return points


def factor_at(factor, u):
    _, _, _, _, lo, hi, integer = factor
    if integer:
        return min(lo + math.floor(u * (hi - lo + 1.0)), hi)
    return lo + u * (hi - lo)


def design_points(samples, seed, design):
    """The factor values (SI) of every sample: those of the native sweep."""
    return [[factor_at(f, u) for f, u in zip(FACTORS, point)]
            for point in unit_points(design, samples, seed)]


def read_native_csv(path):
    """The samples and results of a native `sma-actuator sweep` sweep.csv:
    [(values in the CSV's display units, [peak force N, peak stroke m,
    peak temperature K], ok)]."""
    rows = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            shown = [float(row[col]) for _, _, col, _, _, _, _ in FACTORS]
            num = lambda key: float(row[key])
            peaks = [num("peak_force_N"), num("peak_stroke_um") / 1e6,
                     num("peak_temperature_degC") + KELVIN]
            rows.append((shown, peaks, int(row["status_code"]) == 0))
    return rows


def native_points(shown, seed, design):
    """The SI factor values of a native sweep.csv's samples, and whether they
    are exact. The CSV holds display units (mm, deg), and dividing by the
    scale can miss the native SI value by an ulp. When the rows are the
    native design of `seed`/`design` (each shown value is exactly what the
    native sweep prints for that design point), the design's own SI values
    are used; otherwise the converted ones."""
    design_values = design_points(len(shown), seed, design)
    same = all(v * f[3] == y for row, pt in zip(shown, design_values)
               for f, v, y in zip(FACTORS, pt, row))
    if same:
        return design_values, True
    return [[y / f[3] for f, y in zip(FACTORS, row)] for row in shown], False


# ------------------------------------------ one run (tools/src/studies/evaluate.rs)

def protocol_grid(step):
    """Protocol::grid(): every multiple of the step and every switch time."""
    n = math.floor(STOP_TIME / step + 0.5)  # Rust's round(): halves away from zero
    grid = [min(k * step, STOP_TIME) for k in range(n + 1)]
    period = ON_TIME + OFF_TIME
    for k in range(CYCLES):
        for t in (k * period, k * period + ON_TIME):
            if 0.0 < t < STOP_TIME:
                grid.append(t)
    grid.append(STOP_TIME)
    grid.sort()
    out = [grid[0]]
    for t in grid[1:]:
        if abs(t - out[-1]) > 1e-9 * max(STOP_TIME, 1.0):
            out.append(t)
    return out


def voltage_at(volts, t):
    """Protocol::voltage_at(): the voltage on [t, next grid point)."""
    period = ON_TIME + OFF_TIME
    k = math.floor(t / period)
    return volts if 0 <= k < CYCLES and t - k * period < ON_TIME else 0.0


# ------------------------------------------------------- the FMU's messages
# The FMU logs a warning whenever a step newly crosses a validity limit
# (limit_action = warn; the sweep lets those runs finish). fmpy's default
# logger prints each one, thousands of lines for a sweep, so every instance
# gets a logger that keeps its messages for the summary (print_messages).

#: FMI status labels, as fmpy prints them ([WARNING] ...).
STATUS_LABELS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]

#: What a message is about, by the limit parameter it names (the FMU's
#: texts, sma_model::limits::describe); a message naming none is counted by
#: its status alone.
MESSAGE_TOPICS = [
    ("max_wire_temperature", "wire above max_wire_temperature"),
    ("yield_stress", "stress beyond yield_stress"),
    ("is below zero", "stress below zero"),
    ("max_voltage", "voltage above max_voltage"),
]

#: Messages printed without --verbose.
FIRST_MESSAGES = 3

#: Where the process-wide logger state lives (see _log_state).
LOG_STATE = "sma_actuator_sweep_fmu_log"


def _log_state():
    """This process's FMU-log state: {instance name (bytes): its message
    list}, a lock, and the callbacks. One per process, because fmpy's logger
    proxy (which formats the FMU's printf-like message) holds one logger per
    process. It is kept in sys.modules, not in a module global: dask ships
    this script's functions to the workers by value (cloudpickle), which
    gives each task its own copy of the globals (and cannot copy a lock)."""
    state = sys.modules.get(LOG_STATE)
    if state is None:
        fresh = types.ModuleType(LOG_STATE)
        fresh.inboxes, fresh.lock, fresh.callbacks = {}, threading.Lock(), None
        state = sys.modules.setdefault(LOG_STATE, fresh)  # the first thread wins
    return state


def _log_message(component, instance_name, status, category, message):
    """The FMU logger of this process: keeps a message of one of the sweep's
    instances for its chunk; prints any other one as fmpy's default logger
    does (the proxy is process-wide, so other fmpy users land here too)."""
    state = _log_state()
    with state.lock:
        inbox = state.inboxes.get(instance_name)
    if inbox is None:
        from fmpy.fmi1 import printLogMessage

        printLogMessage(component, instance_name, status, category, message)
    else:
        inbox.append((status, message.decode("utf-8", "replace")))


def fmu_callbacks():
    """The FMI 2 callbacks with _log_message as the logger, made once per
    process: the structure and its ctypes function must outlive every
    instance that uses them."""
    state = _log_state()
    with state.lock:
        if state.callbacks is None:
            from ctypes import byref

            from fmpy.fmi2 import (calloc, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                                   fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, free)
            from fmpy.logging import addLoggerProxy

            cb = fmi2CallbackFunctions()
            cb.logger = fmi2CallbackLoggerTYPE(_log_message)
            cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            addLoggerProxy(byref(cb))
            state.callbacks = cb
        return state.callbacks


class Inbox:
    """Collects the messages of one FMU instance while the block runs."""

    def __init__(self, instance_name):
        self.key = instance_name.encode("utf-8")
        self.messages = []

    def __enter__(self):
        state = _log_state()
        with state.lock:
            state.inboxes[self.key] = self.messages
        return self.messages

    def __exit__(self, *exc):
        state = _log_state()
        with state.lock:
            state.inboxes.pop(self.key, None)
        return False


def message_kind(status, text):
    """The group a message is counted in, e.g. "warning: wire above
    max_wire_temperature": the status, and what the message is about."""
    label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else f"status {status}"
    topics = [name for key, name in MESSAGE_TOPICS if key in text]
    return label.lower() + (": " + ", ".join(topics) if topics else "")


def message_line(index, status, text):
    """One message as fmpy's default logger prints it, with the sample."""
    label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
    return f"[{label}] sample {index}: {text}"


def message_counts(messages):
    """{kind: count} of [(sample, status, text)], the most frequent first."""
    counts = {}
    for _, status, text in messages:
        kind = message_kind(status, text)
        counts[kind] = counts.get(kind, 0) + 1
    return dict(sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))


def print_messages(messages, verbose):
    """The FMU's messages as a count by kind and the first FIRST_MESSAGES
    (all with --verbose), in sample order: one line per message would bury
    the results (a 2500-sample run logs thousands of warnings)."""
    if not messages:
        print("FMU messages: none")
        return
    counts = message_counts(messages)
    samples = len({index for index, _, _ in messages})
    print(f"FMU messages: {len(messages)} from {samples} samples ("
          + ", ".join(f"{n} {kind}" for kind, n in counts.items()) + ")")
    shown = messages if verbose else messages[:FIRST_MESSAGES]
    if not verbose and len(messages) > len(shown):
        print(f"the first {len(shown)} (--verbose prints all {len(messages)}):")
    for index, status, text in shown:
        print("  " + message_line(index, status, text))


def _unpacked_fmu(fmu_bytes, digest):
    """The FMU unzipped once per machine (keyed by its hash), for workers that
    do not share the client's disk. The unpacked folder appears by one atomic
    rename, so a worker never sees half of it."""
    from fmpy import extract, read_model_description

    root = pathlib.Path(tempfile.gettempdir()) / f"sma-actuator-fmu-{digest[:16]}"
    if not (root / "modelDescription.xml").is_file():
        tmp = pathlib.Path(tempfile.mkdtemp(prefix="sma-fmu-"))
        fmu = tmp / "model.fmu"
        fmu.write_bytes(fmu_bytes)
        unzipped = extract(str(fmu), unzipdir=str(tmp / "x"))
        try:
            os.replace(unzipped, root)
        except OSError:
            pass  # another worker was first
        shutil.rmtree(tmp, ignore_errors=True)
    # Not validated here: lxml cannot build fmpy's XML Schema in several
    # threads at once (a thread-worker cluster failed with "Document is not
    # valid XML Schema"); the client validates it once (run_on_dask).
    return str(root), read_model_description(str(root / "modelDescription.xml"), validate=False)


def evaluate_chunk(fmu_bytes, digest, chunk, rtol, step):
    """Runs samples [(index, values SI), ...] through the FMU; returns
    [(index, peaks [force N, stroke m, temperature K], status text,
    the FMU's messages [(status, text)]), ...]."""
    unzipdir, md = _unpacked_fmu(fmu_bytes, digest)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    grid = protocol_grid(step)
    results = []
    callbacks = fmu_callbacks()
    for index, values in chunk:
        name = f"sample{index}"
        with Inbox(name) as messages:
            peaks, status = _evaluate_one(unzipdir, md, vr, grid, name, callbacks, values, rtol)
        results.append((index, peaks, status, messages))
    return results


def _evaluate_one(unzipdir, md, vr, grid, name, callbacks, values, rtol):
    """One sample on a fresh instance: (peaks, status text)."""
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    outputs = [vr["muscle_force"], vr["stroke"], vr["wire_temperature"]]
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=name)
    fmu.instantiate(callbacks=callbacks)
    peaks = [-math.inf] * 3
    crossed = 0
    status = "ok"
    try:
        fmu.setupExperiment(startTime=0.0)
        volts = values[0]
        for (key, *_), v in zip(FACTORS[1:], values[1:]):
            if key == "branches":
                fmu.setInteger([vr[key]], [int(v)])
            else:
                fmu.setReal([vr[key]], [v])
        fmu.setReal([vr["relative_tolerance"]], [rtol])
        # As the native sweep, run to the end and judge the sample by the
        # FMU's own validity guard: limit_action = warn (the default)
        # lets the run go on, limit_exceeded says which limit each step
        # passed (1 yield, 2 temperature, 4 stress below zero).
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        for i, t in enumerate(grid):
            if i > 0:
                fmu.doStep(currentCommunicationPoint=grid[i - 1],
                           communicationStepSize=t - grid[i - 1])
            fmu.setReal([vr["voltage"]], [voltage_at(volts, t)])
            peaks = [max(p, o) for p, o in zip(peaks, fmu.getReal(outputs))]
            crossed |= fmu.getInteger([vr["limit_exceeded"]])[0]
        if crossed & 2:
            status = ("finished outside the validity limits: overheating "
                      f"(wire above {OVERHEAT_LIMIT - KELVIN:g} degC)")
        elif crossed & (1 | 4):
            status = ("finished outside the validity limits: beyond yield "
                      "(the wire stress passed yield_stress)")
    except FMICallException as e:
        status = f"failed: {e}"
    finally:
        try:
            fmu.terminate()
        except FMICallException:
            pass
        fmu.freeInstance()
    peaks = [p if math.isfinite(p) else math.nan for p in peaks]
    return peaks, status


# ------------------------------------------------------------ statistics

def spearman(x, y):
    """Spearman's rho (average ranks for ties, as scipy and the native sweep);
    None where undefined (fewer than two points or a constant side)."""
    from scipy.stats import spearmanr

    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 2 or np.all(x == x[0]) or np.all(y == y[0]):
        return None
    return float(spearmanr(x, y).statistic)


def correlations(values, force, ok):
    v = np.asarray(values, float)[ok]
    f = np.asarray(force, float)[ok]
    return [spearman(v[:, d], f) for d in range(len(FACTORS))]


# ------------------------------------------------------------ the driver

def run_on_dask(client, fmu_path, points, rtol, step, chunk_size):
    """Evaluates all points on the cluster; returns [(peaks, status)] in
    order and the FMU's messages [(sample, status, text)] in sample order."""
    from distributed import as_completed

    from fmpy import read_model_description

    read_model_description(str(fmu_path))  # validated once, here (see _unpacked_fmu)
    data = pathlib.Path(fmu_path).read_bytes()
    digest = hashlib.sha256(data).hexdigest()
    fmu_future = client.scatter(data, broadcast=True)
    indexed = list(enumerate(points))
    chunks = [indexed[i:i + chunk_size] for i in range(0, len(indexed), chunk_size)]
    futures = [client.submit(evaluate_chunk, fmu_future, digest, c, rtol, step, pure=False)
               for c in chunks]
    results = [None] * len(points)
    messages = [None] * len(points)
    done = 0
    for future in as_completed(futures):
        for index, peaks, status, logged in future.result():
            results[index] = (peaks, status)
            messages[index] = [(index, level, text) for level, text in logged]
        done += 1
        if sys.stderr.isatty():
            print(f"\r{done}/{len(chunks)} chunks", end="", file=sys.stderr)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    return results, [m for sample in messages for m in sample]


def write_csv(path, points, results):
    header = ["sample"] + [f[2] for f in FACTORS] + [
        "peak_force_N", "peak_stroke_um", "peak_temperature_degC", "ok"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for i, (values, (peaks, status)) in enumerate(zip(points, results)):
            shown = [repr(v * f_[3]) for v, f_ in zip(values, FACTORS)]
            w.writerow([i] + shown + [repr(peaks[0]), repr(peaks[1] * 1e6),
                                      repr(peaks[2] - KELVIN), int(status == "ok")])


def tornado(path, rho, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [f[1] for f, r in zip(FACTORS, rho) if r is not None]
    vals = [r for r in rho if r is not None]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    # The native tornado's convention: positive red (C3), negative blue (C0).
    ax.barh(names, vals, color=["C3" if v >= 0 else "C0" for v in vals])
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlim(-1, 1)
    ax.set_xlabel("Spearman rho with the peak muscle force")
    ax.invert_yaxis()
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def fmt(r):
    return "undefined" if r is None else f"{r:+.6f}"


# ------------------------------------------------------ the README's tables

#: The README block a run writes with --write-readme, by what it ran: its
#: own samples, a native sweep.csv's exact design, or a native sweep.csv's
#: values converted from its display units (another seed or design).
README_BLOCKS = {"own": "sweep-tables", "exact": "sweep-native", "converted": "sweep-converted"}

#: Relative peak-force difference above which a sample is listed as
#: differing from the native sweep (round-off is far below).
DIFFERENCE_LISTED = 1e-9


def run_kind(samples_csv, exact):
    """The key of README_BLOCKS for a run; `exact` is None before the CSV is read."""
    if not samples_csv:
        return "own"
    return "exact" if exact else "converted"


def readme_markers(block):
    return f"<!-- {block}:begin -->", f"<!-- {block}:end -->"


def block_lines(lines, block):
    """The indices of the block's begin and end marker lines, or None. A
    marker counts only on a line of its own, so prose may quote it."""
    begin, end = readme_markers(block)
    starts = [i for i, line in enumerate(lines) if line.strip() == begin]
    ends = [i for i, line in enumerate(lines) if line.strip() == end]
    if len(starts) == 1 and len(ends) == 1 and starts[0] < ends[0]:
        return starts[0], ends[0]
    return None


def check_readme(path, block):
    """Fails before the run, not after it, if --write-readme cannot be done:
    the file must exist and hold the block's markers once, in order, each
    on a line of its own."""
    try:
        lines = pathlib.Path(path).read_text().splitlines()
    except OSError as e:
        sys.exit(f"--write-readme {path}: cannot read it ({e.strerror})")
    if block_lines(lines, block) is None:
        begin, end = readme_markers(block)
        sys.exit(f"--write-readme {path}: needs a line `{begin}` followed by a line `{end}`, "
                 f"once each (the block this run writes)")


def replace_block(path, block, body):
    """Puts `body` between the block's marker lines, leaving the rest as it is."""
    lines = pathlib.Path(path).read_text().splitlines(keepends=True)
    first, last = block_lines([line.rstrip("\n") for line in lines], block)
    new = lines[:first + 1] + [body.rstrip() + "\n"] + lines[last:]
    pathlib.Path(path).write_text("".join(new))


def machine():
    """The machine a run is quoted for, as the README says it: cores, CPU
    architecture and date, e.g. "2-core x86-64, 2026-12-24"."""
    arch = platform.machine().replace("_", "-") or "unknown"
    return f"{os.cpu_count()}-core {arch}, {datetime.date.today().isoformat()}"


def run_line(args, summary, where):
    """What ran, in a sentence: the options the figures depend on."""
    if args.samples_csv:
        what = f"the {summary['samples']} samples of a native sweep.csv (`--samples-csv`), " + (
            f"the native design of `--seed {args.seed} --design {args.design}`, so its exact SI values"
            if summary["exact_samples"] else "converted from the CSV's display units (mm, deg)")
    else:
        what = f"`--samples {args.samples} --seed {args.seed} --design {args.design}`"
    return (f"Written by `sweep.py --write-readme` from a run of {what}, rtol "
            f"{args.relative_tolerance:g}, peaks on a {args.output_step:g} s grid, on {where} "
            f"({summary['workers']} workers); {machine()}. "
            f"Wall time {summary['wall_time_s']:.1f} s (cluster start included).")


def differing_sentence(differing):
    if not differing:
        return f"No sample's peak force differs by more than {DIFFERENCE_LISTED:g}."
    listed = ", ".join(f"{index} ({rel:.1e})" for index, rel in differing)
    return f"Samples whose peak force differs by more than {DIFFERENCE_LISTED:g}: {listed}."


def markdown_table(header, rows, align):
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join(align) + " |"]
    return lines + ["| " + " | ".join(map(str, row)) + " |" for row in rows]


def readme_body(args, summary, where):
    """The README block of a run: what ran, its outcomes, its coefficients
    (beside the native ones for --samples-csv) and the FMU's messages."""
    lines = [run_line(args, summary, where), ""]
    lines += markdown_table(["outcome", "samples"], list(summary["outcomes"].items()),
                            ["---", "---:"])
    lines.append("")
    usable = f"ρ over the {summary['ok']} ok samples"
    if "native_rho" in summary:
        rows = [(name, fmt(r), fmt(q), "-" if r is None or q is None else f"{abs(r - q):.1e}")
                for name, r, q in zip(summary["factors"], summary["rho"], summary["native_rho"])]
        lines += markdown_table(["factor", f"{usable} (Dask)", "ρ (native sweep.csv)", "difference"],
                                rows, ["---", "---:", "---:", "---:"])
        diff = summary["max_relative_force_difference"]
        lines += ["", f"Same ok/failed samples as the native sweep: "
                      f"{'yes' if summary['same_outcomes'] else 'no'}. Peak force, largest relative "
                      f"difference: {'-' if diff is None else f'{diff:.1e}'}. "
                      f"{differing_sentence(summary['differing_samples'])}"]
    else:
        rows = [(name, fmt(r)) for name, r in zip(summary["factors"], summary["rho"])]
        lines += markdown_table(["factor", usable], rows, ["---", "---:"])
    counts = summary["fmu_messages"]
    lines += ["", "FMU messages (summarised; `--verbose` prints each): "
              + ("none" if not counts else ", ".join(f"{n} {k}" for k, n in counts.items())) + "."]
    return "\n".join(lines)


# ------------------------------------------------------------ the driver

def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmu", default="target/fmu/SmaBipennateActuator.fmu", help="the actuator FMU")
    p.add_argument("--samples", type=int, default=2500, help="number of samples (default 2500)")
    p.add_argument("--seed", type=int, default=2022,
                   help="seed of the sampling (default 2022); with --samples-csv, the seed "
                        "the CSV's samples are recognized by")
    p.add_argument("--design", choices=["lhs", "uniform"], default="lhs",
                   help="Latin hypercube or uniform sampling (default lhs)")
    p.add_argument("--samples-csv", metavar="CSV",
                   help="evaluate exactly the samples of a native `sma-actuator sweep` sweep.csv "
                        "and compare with its results")
    p.add_argument("--relative-tolerance", type=float, default=1e-6,
                   help="integrator tolerance, as the native sweep's (default 1e-6)")
    p.add_argument("--output-step", type=float, default=0.1,
                   help="communication step the peaks are sampled on [s], as the native "
                        "sweep's --output-step (default 0.1)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running dask scheduler, e.g. tcp://10.0.0.5:8786 (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help="LocalCluster workers (default: one per core)")
    p.add_argument("--threads", action="store_true",
                   help="LocalCluster workers as threads in this process, not processes")
    p.add_argument("--chunk-size", type=int, default=0,
                   help="samples per task (default: about 4 tasks per worker, at most 50)")
    p.add_argument("--out", default="out/sweep_dask",
                   help="output prefix: PREFIX.csv, PREFIX.json, PREFIX_tornado.png")
    p.add_argument("--verbose", action="store_true",
                   help="print every message the FMU logged (default: a count by kind and the "
                        f"first {FIRST_MESSAGES})")
    p.add_argument("--write-readme", metavar="FILE",
                   help="write this run's tables into FILE, between the markers "
                        "`<!-- BLOCK:begin -->` and `<!-- BLOCK:end -->` of its kind of run: "
                        + ", ".join(f"{b} ({k})" for k, b in README_BLOCKS.items()))
    return p.parse_args(argv)


def check_args(args):
    """Option errors before anything starts, each naming its option."""
    if not pathlib.Path(args.fmu).is_file():
        sys.exit(f"--fmu {args.fmu}: not found; build it first (see the README)")
    if args.samples_csv and not pathlib.Path(args.samples_csv).is_file():
        sys.exit(f"--samples-csv {args.samples_csv}: not found; run `sma-actuator sweep` first")
    if not args.samples_csv and args.samples < 2:
        sys.exit(f"--samples must be at least 2, got {args.samples}")
    for option, value in [("--relative-tolerance", args.relative_tolerance),
                          ("--output-step", args.output_step)]:
        if not value > 0:
            sys.exit(f"{option} must be positive, got {value:g}")
    if args.workers < 1:
        sys.exit(f"--workers must be at least 1, got {args.workers}")
    if args.chunk_size < 0:
        sys.exit(f"--chunk-size must be positive (or 0 for the default), got {args.chunk_size}")


def sample_points(args):
    """The samples to run (SI) and, for --samples-csv, the native rows and
    whether the points are the native design's exact values."""
    if not args.samples_csv:
        return design_points(args.samples, args.seed, args.design), None, None
    native = read_native_csv(args.samples_csv)
    points, exact = native_points([shown for shown, _, _ in native], args.seed, args.design)
    print(f"{args.samples_csv}: {len(points)} samples, "
          + (f"the native design of seed {args.seed} ({args.design}): its exact SI values"
             if exact else "converted from the CSV's display units (mm, deg)"))
    return points, native, exact


def run_sweep(args, points):
    """Runs the points on the scheduler or a LocalCluster: (results,
    messages, workers, wall time s, where it ran)."""
    from distributed import Client, LocalCluster

    started = time.perf_counter()
    if args.scheduler:
        client, cluster = Client(args.scheduler), None
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1,
                               processes=not args.threads, dashboard_address=None,
                               silence_logs=logging.ERROR)
        client = Client(cluster)
    try:
        workers = len(client.scheduler_info()["workers"]) or 1
        chunk = args.chunk_size or max(1, min(50, math.ceil(len(points) / (4 * workers))))
        results, messages = run_on_dask(client, args.fmu, points, args.relative_tolerance,
                                        args.output_step, chunk)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    where = args.scheduler or f"a LocalCluster of {args.workers} {'threads' if args.threads else 'processes'}"
    return results, messages, workers, time.perf_counter() - started, where


def outcome_counts(results):
    """{outcome: samples}: "ok" and each kind of failure, without details."""
    tally = {}
    for _, status in results:
        kind = "ok" if status == "ok" else status.split(" (")[0].split(" at ")[0]
        tally[kind] = tally.get(kind, 0) + 1
    return dict(sorted(tally.items()))


def compare_native(summary, points, force, ok, native, exact):
    """Adds the native sweep's coefficients and the differences to summary."""
    n_force = [peaks[0] for _, peaks, _ in native]
    n_ok = np.array([o for _, _, o in native])
    both = ok & n_ok
    rel = np.abs(np.array(force)[both] - np.array(n_force)[both]) / np.abs(np.array(n_force)[both])
    differing = sorted(((int(i), float(r)) for i, r in zip(np.flatnonzero(both), rel)
                        if r > DIFFERENCE_LISTED), key=lambda ir: -ir[1])
    summary.update({"native_rho": correlations(points, n_force, n_ok), "exact_samples": exact,
                    "same_outcomes": bool(np.array_equal(ok, n_ok)),
                    "max_relative_force_difference": float(rel.max()) if rel.size else None,
                    "differing_samples": differing})


def print_coefficients(summary):
    if "native_rho" not in summary:
        print(f"{'factor':<8} {'Spearman rho':>14}")
        for name, r in zip(summary["factors"], summary["rho"]):
            print(f"{name:<8} {fmt(r):>14}")
        return
    print(f"{'factor':<8} {'rho (dask)':>14} {'rho (native)':>14} {'difference':>12}")
    for name, r, q in zip(summary["factors"], summary["rho"], summary["native_rho"]):
        diff = "-" if r is None or q is None else f"{abs(r - q):.1e}"
        print(f"{name:<8} {fmt(r):>14} {fmt(q):>14} {diff:>12}")
    diff = summary["max_relative_force_difference"]
    print(f"\nsame ok/failed samples as the native sweep: {'yes' if summary['same_outcomes'] else 'NO'}; "
          f"peak force: largest relative difference {'-' if diff is None else f'{diff:.1e}'}")
    print(differing_sentence(summary["differing_samples"]))


def write_outputs(args, points, results, summary):
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    csv_path = out.with_name(out.name + ".csv")
    json_path = out.with_name(out.name + ".json")
    png_path = out.with_name(out.name + "_tornado.png")
    write_csv(csv_path, points, results)
    json_path.write_text(json.dumps(summary, indent=2) + "\n")
    tornado(png_path, summary["rho"], f"Peak force sensitivity, FMU on Dask ({summary['ok']} ok samples)")
    for path in (csv_path, json_path, png_path):
        print(f"wrote {path}")


def main(argv=None):
    args = parse_args(argv)
    check_args(args)
    points, native, exact = sample_points(args)
    block = README_BLOCKS[run_kind(args.samples_csv, exact)]
    if args.write_readme:
        check_readme(args.write_readme, block)
    results, messages, workers, wall, where = run_sweep(args, points)

    force = [peaks[0] for peaks, _ in results]
    ok = np.array([status == "ok" for _, status in results])
    summary = {"samples": len(points), "ok": int(ok.sum()), "outcomes": outcome_counts(results),
               "wall_time_s": wall, "workers": workers,
               "relative_tolerance": args.relative_tolerance, "output_step": args.output_step,
               "factors": [f[1] for f in FACTORS], "rho": correlations(points, force, ok),
               "fmu_messages": message_counts(messages)}
    if native is not None:
        compare_native(summary, points, force, ok, native, exact)

    print(f"sensitivity sweep through {args.fmu}: {len(points)} samples on {where} "
          f"({workers} workers), rtol {args.relative_tolerance:g}, peaks on a {args.output_step:g} s grid, "
          f"{wall:.1f} s wall time")
    print("outcomes: " + ", ".join(f"{k}: {n}" for k, n in summary["outcomes"].items()))
    print_messages(messages, args.verbose)
    print()
    print_coefficients(summary)
    print()
    write_outputs(args, points, results, summary)
    if args.write_readme:
        replace_block(args.write_readme, block, readme_body(args, summary, where))
        print(f"wrote the {block} block of {args.write_readme}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
