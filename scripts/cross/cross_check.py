"""Reference results in the FMI Cross-Check layout, for every platform and
interface of one .fmu:

    OUT/fmus/2.0/{cs,me}/{platform}/sma-actuator/<version>/SmaBipennateActuator/
        SmaBipennateActuator.fmu      the multi-platform archive
        SmaBipennateActuator_ref.csv  the native CLI's run (not the FMU's), SI units
        SmaBipennateActuator_in.csv   the voltage input, steps as repeated times
        SmaBipennateActuator_ref.opt  StepSize, StartTime, StopTime, RelTol
        ReadMe.txt

`me` only when the modelDescription declares <ModelExchange>; the platforms
are the binaries/ folders of the archive. Standard library only (the checks
with fmpy are tests/python/test_cross_check.py).

Usage: python3 cross_check.py FMU NATIVE_CSV OUT
  NATIVE_CSV: `sma-actuator simulate --csv` of the paper protocol (display
  units: degC, MPa, um); converted here to the FMU's variables and SI units.
"""

import csv
import os
import shutil
import sys
import xml.etree.ElementTree as ET
import zipfile

MODEL = "SmaBipennateActuator"
TOOL = "sma-actuator"
MAX_CSV = 1_000_000  # the layout's cap for a non-FMU file

# CLI column -> (FMU variable, factor, offset): SI = value * factor + offset.
COLUMNS = {
    "wire_temperature_degC": ("wire_temperature", 1.0, 273.15),
    "martensite_fraction": ("martensite_fraction", 1.0, 0.0),
    "stress_MPa": ("stress", 1e6, 0.0),
    "stroke_um": ("stroke", 1e-6, 0.0),
    "muscle_force_N": ("muscle_force", 1.0, 0.0),
    "current_A": ("current", 1.0, 0.0),
    "power_W": ("power", 1.0, 0.0),
    "resistance_Ohm": ("resistance", 1.0, 0.0),
}


def model_description(fmu):
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
        platforms = sorted(
            {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") == 2}
        )
    return root, platforms


def read_native(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "time" not in rows[0] or "voltage_V" not in rows[0]:
        sys.exit(f"cross_check: {path}: not a `sma-actuator simulate --csv` file (time, voltage_V, ...)")
    return rows


def write_ref(rows, path):
    """The outputs in SI units; every other sample if the file would pass 1 MB."""
    header = ["time"] + [v for v, _, _ in COLUMNS.values()]
    lines = []
    for r in rows:
        values = [float(r[c]) * k + o for c, (_, k, o) in COLUMNS.items()]
        lines.append(",".join([r["time"]] + [f"{v:.10g}" for v in values]))
    stride = 1
    while sum(len(l) + 1 for l in lines[::stride]) + 200 > MAX_CSV:
        stride += 1
    kept = lines[::stride]
    if (len(lines) - 1) % stride:
        kept.append(lines[-1])  # the stop time stays in
    with open(path, "w") as f:
        f.write(",".join(f'"{h}"' for h in header) + "\n" + "\n".join(kept) + "\n")
    return stride


def write_input(rows, path):
    """The voltage as fmpy reads a step: the switch time given twice."""
    out = [(rows[0]["time"], rows[0]["voltage_V"])]
    for prev, r in zip(rows, rows[1:]):
        if r["voltage_V"] != prev["voltage_V"]:
            out += [(r["time"], prev["voltage_V"]), (r["time"], r["voltage_V"])]
    out.append((rows[-1]["time"], rows[-1]["voltage_V"]))
    # The other inputs at their start values, so that fmpy warns of none.
    with open(path, "w") as f:
        f.write('"time","voltage","ambient_temperature","load_force"\n')
        f.write("".join(f"{t},{v},298.15,0\n" for t, v in out))


def readme(version, guid, platform, interface, stride, experiment):
    return f"""{MODEL} {version} ({TOOL}), FMI 2.0 {interface}, platform {platform}
GUID {guid}

The paper's protocol: 7 V for 10 s, 0 V for 15 s, two cycles, 50 s, on the
Table 1 parameters (the defaults of the .fmu). {MODEL}_in.csv is the voltage
(input `voltage`, steps given as repeated time points); ambient_temperature
and load_force keep their start values (298.15 K, 0 N).

{MODEL}_ref.csv is the native `sma-actuator simulate` run (the model's Rust
code called directly, not through this .fmu), in SI units, every
{stride}. sample of its {experiment['step']} s output grid. The .fmu holds the
binaries of every platform (binaries/); the same archive is under each
platform folder. Options in {MODEL}_ref.opt: the communication step, start
and stop time and the FMU's relative tolerance.

The darwin64 and aarch64-darwin binaries are built and checked, not run on a
Mac. License: MIT (documentation/licenses/ in the .fmu).
"""


def main(fmu, native_csv, out):
    root, platforms = model_description(fmu)
    version, guid = root.get("version"), root.get("guid")
    de = root.find("DefaultExperiment")
    rows = read_native(native_csv)
    step = float(rows[1]["time"]) - float(rows[0]["time"])
    experiment = {"step": f"{step:g}"}
    interfaces = [("cs", "CoSimulation")]
    if root.find("ModelExchange") is not None:
        interfaces.append(("me", "ModelExchange"))
    for kind, interface in interfaces:
        for platform in platforms:
            d = os.path.join(out, "fmus", "2.0", kind, platform, TOOL, version, MODEL)
            os.makedirs(d, exist_ok=True)
            shutil.copyfile(fmu, os.path.join(d, MODEL + ".fmu"))
            stride = write_ref(rows, os.path.join(d, MODEL + "_ref.csv"))
            write_input(rows, os.path.join(d, MODEL + "_in.csv"))
            with open(os.path.join(d, MODEL + "_ref.opt"), "w") as f:
                f.write(f"StepSize,{step:g}\nStartTime,{rows[0]['time']}\n")
                f.write(f"StopTime,{rows[-1]['time']}\nRelTol,{float(de.get('tolerance', '1e-6')):g}\n")
            with open(os.path.join(d, "ReadMe.txt"), "w") as f:
                f.write(readme(version, guid, platform, interface, stride, experiment))
            print(f"cross_check: {d}")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
