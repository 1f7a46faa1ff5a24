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

    python examples/sweep_dask/sweep.py --fmu target/fmu/SmaBipennateActuator.fmu --samples 200 --out out/sweep_dask
"""

import argparse
import csv
import hashlib
import json
import logging
import math
import os
import pathlib
import shutil
import sys
import tempfile
import time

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
    [(index, peaks [force N, stroke m, temperature K], status text), ...]."""
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    unzipdir, md = _unpacked_fmu(fmu_bytes, digest)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [vr["muscle_force"], vr["stroke"], vr["wire_temperature"]]
    grid = protocol_grid(step)
    results = []
    for index, values in chunk:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                        modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName=f"sample{index}")
        fmu.instantiate()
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
                status = f"failed: overheating (wire above {OVERHEAT_LIMIT - KELVIN:g} degC)"
            elif crossed & (1 | 4):
                status = "failed: beyond yield (the wire stress passed yield_stress)"
        except FMICallException as e:
            status = f"failed: {e}"
        finally:
            try:
                fmu.terminate()
            except FMICallException:
                pass
            fmu.freeInstance()
        peaks = [p if math.isfinite(p) else math.nan for p in peaks]
        results.append((index, peaks, status))
    return results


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
    """Evaluates all points on the cluster; returns [(peaks, status)] in order."""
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
    done = 0
    for future in as_completed(futures):
        for index, peaks, status in future.result():
            results[index] = (peaks, status)
        done += 1
        if sys.stderr.isatty():
            print(f"\r{done}/{len(chunks)} chunks", end="", file=sys.stderr)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    return results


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


def main(argv=None):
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
    args = p.parse_args(argv)

    if not pathlib.Path(args.fmu).is_file():
        sys.exit(f"{args.fmu} not found: build it first (see the README)")
    native = None
    if args.samples_csv:
        native = read_native_csv(args.samples_csv)
        points, exact = native_points([shown for shown, _, _ in native], args.seed, args.design)
        print(f"{args.samples_csv}: {len(points)} samples, "
              + (f"the native design of seed {args.seed} ({args.design}): its exact SI values"
                 if exact else "converted from the CSV's display units (mm, deg)"))
    else:
        if args.samples < 2:
            sys.exit("--samples must be at least 2")
        points = design_points(args.samples, args.seed, args.design)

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
        results = run_on_dask(client, args.fmu, points, args.relative_tolerance,
                              args.output_step, chunk)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    wall = time.perf_counter() - started

    force = [peaks[0] for peaks, _ in results]
    ok = np.array([status == "ok" for _, status in results])
    rho = correlations(points, force, ok)
    where = args.scheduler or f"a LocalCluster of {args.workers} {'threads' if args.threads else 'processes'}"
    print(f"sensitivity sweep through {args.fmu}: {len(points)} samples on {where} "
          f"({workers} workers), rtol {args.relative_tolerance:g}, peaks on a {args.output_step:g} s grid, "
          f"{wall:.1f} s wall time")
    tally = {}
    for _, status in results:
        kind = "ok" if status == "ok" else status.split(" (")[0].split(" at ")[0]
        tally[kind] = tally.get(kind, 0) + 1
    print("outcomes: " + ", ".join(f"{k}: {n}" for k, n in sorted(tally.items())))

    summary = {"samples": len(points), "ok": int(ok.sum()), "wall_time_s": wall,
               "relative_tolerance": args.relative_tolerance, "output_step": args.output_step,
               "factors": [f[1] for f in FACTORS], "rho": rho}
    print()
    if native is None:
        print(f"{'factor':<8} {'Spearman rho':>14}")
        for f, r in zip(FACTORS, rho):
            print(f"{f[1]:<8} {fmt(r):>14}")
    else:
        n_force = [peaks[0] for _, peaks, _ in native]
        n_ok = np.array([o for _, _, o in native])
        n_rho = correlations(points, n_force, n_ok)
        both = ok & n_ok
        rel = np.abs(np.array(force)[both] - np.array(n_force)[both]) / np.abs(np.array(n_force)[both])
        summary.update({"native_rho": n_rho, "exact_samples": exact,
                        "same_outcomes": bool(np.array_equal(ok, n_ok)),
                        "max_relative_force_difference": float(rel.max()) if rel.size else None})
        print(f"{'factor':<8} {'rho (dask)':>14} {'rho (native)':>14} {'difference':>12}")
        for f, r, q in zip(FACTORS, rho, n_rho):
            diff = "-" if r is None or q is None else f"{abs(r - q):.1e}"
            print(f"{f[1]:<8} {fmt(r):>14} {fmt(q):>14} {diff:>12}")
        print(f"\nsame ok/failed samples as the native sweep: {'yes' if summary['same_outcomes'] else 'NO'}; "
              f"peak force: largest relative difference {summary['max_relative_force_difference']:.1e}")
    print()

    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    csv_path = out.with_name(out.name + ".csv")
    json_path = out.with_name(out.name + ".json")
    png_path = out.with_name(out.name + "_tornado.png")
    write_csv(csv_path, points, results)
    json_path.write_text(json.dumps(summary, indent=2) + "\n")
    tornado(png_path, rho, f"Peak force sensitivity, FMU on Dask ({int(ok.sum())} ok samples)")
    for path in (csv_path, json_path, png_path):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
