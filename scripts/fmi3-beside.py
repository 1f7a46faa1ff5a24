"""The main job's last part: the paper's 7 V protocol through both archives
with fmpy (Co-Simulation), the per-cycle peak force and temperature side by
side, and whether the two runs are the same bits.

    python scripts/fmi3-beside.py FMU2 FMU3 INPUT.csv
"""

import sys

import numpy as np
from fmpy import read_csv, simulate_fmu

NAMES = ["muscle_force", "wire_temperature", "stress", "stroke", "martensite_fraction"]


def run(fmu, pulses):
    return simulate_fmu(fmu, stop_time=50, output_interval=0.01, input=pulses, output=NAMES)


def main(fmu2, fmu3, inputs):
    pulses = read_csv(inputs)
    two, three = run(fmu2, pulses), run(fmu3, pulses)
    cycle = np.minimum((two["time"] // 25.0).astype(int), 1)
    print("| figure | cycle | FMI 2.0 | FMI 3.0 |")
    print("|---|---:|---:|---:|")
    for name, unit, scale, offset in (("muscle_force", "N", 1.0, 0.0),
                                      ("wire_temperature", "degC", 1.0, -273.15)):
        for k in (0, 1):
            a, b = (r[name][cycle == k].max() * scale + offset for r in (two, three))
            print(f"| peak {name} [{unit}] | {k + 1} | {a:.1f} | {b:.1f} |")
    same = all(np.array_equal(two[n], three[n]) for n in ["time"] + NAMES)
    print(f"FMI 3.0 and FMI 2.0 time series ({len(two)} points, {len(NAMES)} outputs): "
          + ("bit-identical" if same else "DIFFER"))
    return 0 if same else 1


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
