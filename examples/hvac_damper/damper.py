#!/usr/bin/env python3
"""HVAC damper co-simulation: the SMA bipennate actuator FMU drives a small
round damper through a lever and a cable pulley, under a PI controller that
holds a requested blade angle.

The co-simulation master uses fmpy's FMU2Slave directly: instantiate,
setupExperiment, enterInitializationMode, exitInitializationMode, then a
fixed-step doStep loop with getReal/setReal by value reference. Each
communication step:

1. read the actuator's stroke, wire temperature and its compliance
   (-d stroke / d load_force, by fmi2GetDirectionalDerivative);
2. the controller picks the voltage from the blade-angle error;
3. the blade is integrated over the step (damper_model.step_blade) against
   the actuator's Thevenin equivalent (free position, compliance), which
   gives the mean cable tension over the step;
4. that tension goes back to the FMU as `load_force`, and the FMU steps.

First it sizes the linkage from what the FMU delivers (stroke and load
sensitivity at a design wire temperature), then runs the set-point schedule
and writes a CSV (fmpy.util.read_csv reads it) and a PNG.

    python examples/hvac_damper/damper.py --fmu target/fmu/SmaBipennateActuator.fmu --out out/damper
"""

import argparse
import math
import pathlib
import shutil
import sys
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from damper_model import BladeState, Controller, Damper, Linkage, schedule_value, step_blade

KELVIN = 273.15
DEG = math.pi / 180.0

#: The FMU's Integer parameter constitutive_law: 1 integrated (the FMU's
#: default: closed heat/cool cycles close), 2 paper_rate (eq (2) as the paper
#: prints it: the cold wire creeps contracted with every cycle).
LAWS = {"integrated": 1, "paper_rate": 2}

#: The columns of the CSV: (name with unit, description). fmpy's read_csv
#: wants a plain header line of names, the first one `time`.
COLUMNS = [
    ("time", "time [s]"),
    ("setpoint_deg", "requested blade angle"),
    ("blade_angle_deg", "blade angle (0 closed, 90 open)"),
    ("voltage_V", "voltage applied to the actuator"),
    ("wire_temperature_degC", "SMA wire temperature (FMU)"),
    ("stroke_um", "actuator stroke (FMU)"),
    ("arm_position_um", "arm position the blade imposes, theta/G"),
    ("load_force_N", "cable tension fed back as load_force"),
    ("muscle_force_N", "muscle force F_m (FMU)"),
    ("actuator_torque_Nm", "opening torque on the shaft, load_force/G"),
    ("load_torque_Nm", "return spring + airflow torque (closing)"),
    ("airflow_velocity_m_per_s", "duct air velocity"),
    ("current_A", "wire current (FMU)"),
    ("power_W", "Joule power (FMU)"),
    ("stress_MPa", "wire stress (FMU)"),
    ("martensite_fraction", "martensite fraction (FMU)"),
]


class Actuator:
    """One FMU instance, driven through fmpy's FMU2Slave by value reference."""

    OUTPUTS = ["stroke", "wire_temperature", "muscle_force", "current", "power", "stress",
               "martensite_fraction"]

    def __init__(self, unzipdir, md, name="actuator", parameters=None, start=0.0, law=None,
                 start_inputs=None):
        """`parameters` (and `start_inputs`, Real inputs whose value at
        initialization matters, e.g. ambient_temperature) are set before
        initialization, each by its FMI type: Integer parameters such as
        `modules` with fmi2SetInteger, the others with fmi2SetReal."""
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        types = {v.name: v.type for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=start)
        for key, value in {**(parameters or {}), **(start_inputs or {})}.items():
            if types[key] == "Integer":
                self.fmu.setInteger([self.vr[key]], [int(value)])
            else:
                self.fmu.setReal([self.vr[key]], [float(value)])
        if law is not None:
            self.fmu.setInteger([self.vr["constitutive_law"]], [LAWS[law]])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.time = start
        self._out = [self.vr[n] for n in self.OUTPUTS]
        self._in = [self.vr["voltage"], self.vr["load_force"]]

    def outputs(self):
        return dict(zip(self.OUTPUTS, self.fmu.getReal(self._out)))

    def compliance(self):
        """-d stroke / d load_force (m/N): how far the arm gives way under load."""
        d = self.fmu.getDirectionalDerivative([self.vr["stroke"]], [self.vr["load_force"]], [1.0])
        return -d[0]

    def step(self, voltage, load, h):
        self.fmu.setReal(self._in, [voltage, load])
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


# ------------------------------------------------------------------ sizing

def hold_temperature(unzipdir, md, temperature, load, duration=60.0, h=0.05, law=None):
    """Heats the actuator from ambient under a constant load with a PI
    thermostat on the voltage to `temperature` (K) and returns its outputs
    and compliance at the end: the stroke it gives at that wire temperature
    on the heating branch."""
    act = Actuator(unzipdir, md, "sizing", law=law)
    integral, t = 0.0, 0.0
    while t < duration - 1e-9:
        err = temperature - act.outputs()["wire_temperature"]
        wanted = 3.0 * err + integral
        v = min(max(wanted, 0.0), 9.0)
        integral += h * (1.0 * err + (v - wanted) / 2.0)
        act.step(v, load, h)
        t += h
    out, c = act.outputs(), act.compliance()
    act.close()
    return out, c


def size_linkage(unzipdir, md, damper, design_temperature, velocity, probe_load=100.0, law=None):
    """What the actuator gives at the design wire temperature, and the range
    of linkage ratios G for which the damper opens fully there.

    The stroke under a load F is about s(F) = s0 - k F (k: the measured
    secant sensitivity, which includes the load's shift of the transformation
    temperatures). Opening to theta takes theta/G of arm travel against a
    force G tau(theta): theta/G + k G tau(theta) <= s0 for every theta. A
    lever trades force for travel but keeps the work, so no G opens a damper
    whose torque is above s0^2 / (4 k theta_max).
    """
    free, compliance = hold_temperature(unzipdir, md, design_temperature, 0.0, law=law)
    loaded, _ = hold_temperature(unzipdir, md, design_temperature, probe_load, law=law)
    s0 = free["stroke"]
    k = (free["stroke"] - loaded["stroke"]) / probe_load
    thetas = np.linspace(0.0, damper.max_angle, 91)
    tau = np.array([damper.load_torque(th, velocity) + damper.coulomb_friction for th in thetas])
    ratios = np.geomspace(300.0, 3e5, 4000)
    need = np.array([np.max(thetas / g + k * g * tau) for g in ratios])
    feasible = ratios[need <= s0]
    return {
        "temperature": free["wire_temperature"],
        "free_stroke": s0,
        "sensitivity": k,
        "compliance": compliance,
        "power": free["power"],
        "stress": loaded["stress"],
        "probe_load": probe_load,
        "torque_max": float(tau.max()),
        "torque_limit": s0**2 / (4.0 * k * damper.max_angle),
        "ratio_range": (float(feasible.min()), float(feasible.max())) if feasible.size else None,
    }


def print_sizing(s, damper, linkage, velocity):
    g = linkage.ratio
    tc = s["temperature"] - KELVIN
    print(f"actuator at {tc:.1f} degC wire temperature (heating branch, {s['power']:.1f} W to hold):")
    print(f"  free stroke s0 = {s['free_stroke'] * 1e6:.0f} um, load sensitivity k = "
          f"{s['sensitivity'] * 1e6:.2f} um/N (instantaneous compliance {s['compliance'] * 1e6:.2f} um/N), "
          f"stress {s['stress'] / 1e6:.0f} MPa at {s['probe_load']:.0f} N")
    print(f"  -> the most torque any lever can turn through {damper.max_angle / DEG:.0f} deg: "
          f"s0^2/(4 k theta) = {s['torque_limit'] * 1e3:.1f} mN m "
          f"(a commercial 2 N m damper actuator gives {2.0 / s['torque_limit']:.0f} times that)")
    print(f"damper: D = {damper.diameter * 1e3:.0f} mm, at most {s['torque_max'] * 1e3:.1f} mN m "
          f"(return spring + airflow at {velocity:.1f} m/s + friction)")
    if s["ratio_range"]:
        lo, hi = s["ratio_range"]
        print(f"  opens fully at that temperature for G = {lo:.0f} .. {hi:.0f} rad/m")
    else:
        print("  no linkage ratio opens it fully at that temperature")
    theta = damper.max_angle
    force = g * (damper.load_torque(theta, velocity) + damper.coulomb_friction)
    print(f"linkage: lever {linkage.amplification:.0f}:1 onto a {linkage.pulley_radius * 1e3:.0f} mm pulley, "
          f"G = {g:.0f} rad/m: 90 deg = {theta / g * 1e6:.0f} um of arm travel, "
          f"{force:.0f} N on the arm when fully open")
    print()


# ------------------------------------------------------- the co-simulation

def parse_schedule(text):
    """'0:0,2:45,45:80' -> [(0.0, 0.0), (2.0, 45.0), (45.0, 80.0)]."""
    pairs = []
    for item in text.split(","):
        t, v = item.split(":")
        pairs.append((float(t), float(v)))
    pairs.sort()
    if pairs[0][0] > 0.0:
        pairs.insert(0, (0.0, pairs[0][1]))
    return pairs


def phase(t, period):
    """t within its period of the repeated set-point schedule (t if none)."""
    if not period:
        return t
    return t - period * math.floor(t / period + 1e-9)


def simulate(unzipdir, md, damper, linkage, controller, setpoints, airflow, stop_time, h,
             substeps=20, law=None, period=None):
    """Runs the closed loop; returns the rows of the CSV (display units).
    With `period`, the set-point schedule repeats every `period` s."""
    act = Actuator(unzipdir, md, "damper", law=law)
    blade = BladeState()
    g = linkage.ratio
    load = 0.0
    rows = []
    n = int(round(stop_time / h))
    try:
        for i in range(n + 1):
            t = i * h
            out = act.outputs()
            compliance = act.compliance()
            velocity = schedule_value(airflow, t)
            setpoint = schedule_value(setpoints, phase(t, period))
            angle = blade.theta / DEG
            voltage = controller.voltage(setpoint, angle, out["wire_temperature"], h)
            rows.append([
                t, setpoint, angle, voltage, out["wire_temperature"] - KELVIN, out["stroke"] * 1e6,
                blade.theta / g * 1e6, load, out["muscle_force"], load / g,
                damper.load_torque(blade.theta, velocity), velocity, out["current"], out["power"],
                out["stress"] / 1e6, out["martensite_fraction"],
            ])
            if i == n:
                break
            # Where the arm would be with no load: the stroke it shows under
            # the load of the last step, plus what that load took off.
            x_free = out["stroke"] + compliance * load
            load = step_blade(blade, damper, linkage, x_free, compliance, velocity, h, substeps)
            act.step(voltage, load, h)
    finally:
        act.close()
    return np.array(rows)


def settling(data, setpoints, tolerance):
    """Per set-point segment: (t_start, t_end, setpoint, settling time or
    None, mean |error| over the last 2 s of the segment)."""
    t = data[:, 0]
    stop = t[-1]
    result = []
    for k, (start, value) in enumerate(setpoints):
        end = setpoints[k + 1][0] if k + 1 < len(setpoints) else stop
        end = min(end, stop)
        if end <= start:
            continue
        seg = (t >= start) & (t <= end)
        err = np.abs(data[seg, 2] - value)
        outside = np.nonzero(err > tolerance)[0]
        if outside.size == 0:
            settle = 0.0
        elif outside[-1] + 1 < err.size:
            settle = t[seg][outside[-1] + 1] - start
        else:
            settle = None
        tail = seg & (t >= end - 2.0)
        result.append((start, end, value, settle, float(np.mean(np.abs(data[tail, 2] - value)))))
    return result


def cycle_ends(data, period, h):
    """Per whole cycle of a repeated schedule: (cycle, the CSV row of its
    last step, the row at its end). The set point and the voltage of the
    last step are the first row's; where the cycle left the blade, the
    second's."""
    steps = period / h
    ends = []
    for k in range(1, int(data[-1, 0] / period + 1e-9) + 1):
        i = int(round(k * steps))
        if i < len(data):
            ends.append((k, data[i - 1], data[i]))
    return ends


def shown_cycles(n):
    """1, 2, 5, 10, 20, 50, ... up to n, and n."""
    shown, m = [], 1
    while m <= n:
        shown += [c for c in (m, 2 * m, 5 * m) if c <= n]
        m *= 10
    return sorted(set(shown + [n]))


def write_csv(path, data):
    header = ",".join(name for name, _ in COLUMNS)
    np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.10g")


def plot(path, data, controller, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    col = {name: i for i, (name, _) in enumerate(COLUMNS)}
    t = data[:, 0]
    fig, ax = plt.subplots(5, 1, figsize=(9, 11), sharex=True)
    ax[0].plot(t, data[:, col["setpoint_deg"]], "k--", label="set point")
    ax[0].plot(t, data[:, col["blade_angle_deg"]], "C0", label="blade angle")
    ax[0].set_ylabel("angle [deg]")
    ax[0].legend(loc="best")
    ax[1].plot(t, data[:, col["voltage_V"]], "C1")
    ax[1].set_ylabel("voltage [V]")
    ax[2].plot(t, data[:, col["wire_temperature_degC"]], "C3", label="wire")
    ax[2].axhline(controller.temperature_limit - KELVIN, color="C3", ls=":", label="limit")
    ax[2].set_ylabel("temperature [°C]")
    ax[2].legend(loc="best")
    ax[3].plot(t, data[:, col["load_force_N"]], "C2", label="cable tension (load_force)")
    ax[3].plot(t, data[:, col["muscle_force_N"]], "C4", label="muscle force F_m (FMU)")
    ax[3].set_ylabel("force [N]")
    ax[3].legend(loc="best")
    ax[4].plot(t, data[:, col["stroke_um"]], "C5", label="actuator stroke")
    ax[4].set_ylabel("stroke [µm]")
    flow = ax[4].twinx()
    flow.plot(t, data[:, col["airflow_velocity_m_per_s"]], "C7--", label="airflow")
    flow.set_ylabel("airflow [m/s]")
    # One legend for both axes of the panel: the stroke and the airflow.
    lines = ax[4].get_lines() + flow.get_lines()
    ax[4].legend(lines, [line.get_label() for line in lines], loc="center right")
    ax[4].set_xlabel("time [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmu", default="target/fmu/SmaBipennateActuator.fmu", help="the actuator FMU")
    p.add_argument("--out", default="out/damper",
                   help="output prefix: writes PREFIX.csv and PREFIX.png (default out/damper)")
    p.add_argument("--stop-time", type=float, default=120.0, help="end of the run [s] (default 120)")
    p.add_argument("--step", type=float, default=0.02, help="communication step [s] (default 0.02)")
    p.add_argument("--setpoints", default="0:0,2:45,40:80,80:20",
                   help="blade angle schedule TIME:DEG,... (default 0:0,2:45,40:80,80:20)")
    p.add_argument("--airflow", default="0:3,25:6",
                   help="duct air velocity schedule TIME:M_PER_S,... (default 0:3,25:6)")
    p.add_argument("--amplification", type=float, default=Linkage.amplification,
                   help="lever ratio, output travel / arm travel (default %(default)s)")
    p.add_argument("--pulley-radius", type=float, default=Linkage.pulley_radius,
                   help="cable pulley radius on the blade shaft [m] (default %(default)s)")
    p.add_argument("--temperature-limit", type=float, default=120.0,
                   help="highest wire temperature the controller allows [degC] (default 120)")
    p.add_argument("--design-temperature", type=float, default=110.0,
                   help="wire temperature the linkage is sized at [degC] (default 110)")
    p.add_argument("--tolerance", type=float, default=2.0,
                   help="settling band around the set point [deg] (default 2)")
    p.add_argument("--kp", type=float, default=Controller.kp,
                   help="proportional gain [V/deg] (default %(default)s)")
    p.add_argument("--ki", type=float, default=Controller.ki,
                   help="integral gain [V/(deg s)] (default %(default)s)")
    p.add_argument("--repeat", type=float, default=None, metavar="PERIOD",
                   help="repeat the set-point schedule every PERIOD s and print where each cycle "
                        "leaves the blade (e.g. --setpoints 0:45,30:0 --repeat 60 opens and "
                        "closes once a minute)")
    p.add_argument("--constitutive-law", choices=list(LAWS), default="integrated",
                   help="the FMU's constitutive_law: integrated (1, the default: heat/cool "
                        "cycles close) or paper_rate (2, eq (2) as printed: the cold wire "
                        "creeps contracted every cycle)")
    p.add_argument("--size-only", action="store_true", help="print the sizing and stop")
    args = p.parse_args(argv)
    if args.repeat is not None and not args.repeat > 0.0:
        p.error("--repeat must be > 0")

    fmu = pathlib.Path(args.fmu)
    if not fmu.is_file():
        sys.exit(f"{fmu} not found: build it first (see the README)")
    md = read_model_description(str(fmu))
    tmp = tempfile.mkdtemp(prefix="damper-fmu-")
    try:
        unzipdir = extract(str(fmu), unzipdir=tmp)
        damper = Damper()
        linkage = Linkage(args.amplification, args.pulley_radius)
        controller = Controller(kp=args.kp, ki=args.ki, temperature_limit=args.temperature_limit + KELVIN)
        setpoints = parse_schedule(args.setpoints)
        airflow = parse_schedule(args.airflow)
        v_design = max(v for _, v in airflow)
        sizing = size_linkage(unzipdir, md, damper, args.design_temperature + KELVIN, v_design,
                              law=args.constitutive_law)
        print_sizing(sizing, damper, linkage, v_design)
        if args.size_only:
            return 0
        data = simulate(unzipdir, md, damper, linkage, controller, setpoints, airflow,
                        args.stop_time, args.step, law=args.constitutive_law, period=args.repeat)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    csv, png = out.with_name(out.name + ".csv"), out.with_name(out.name + ".png")
    write_csv(csv, data)
    col = {name: i for i, (name, _) in enumerate(COLUMNS)}
    print(f"{'from [s]':>8} {'to [s]':>7} {'set [deg]':>9} {'settled after [s]':>18} "
          f"{'mean |error| last 2 s [deg]':>28}")
    first = data if args.repeat is None else data[data[:, 0] <= args.repeat + 1e-9]
    for start, end, value, settle, err in settling(first, setpoints, args.tolerance):
        shown = f"{settle:.1f}" if settle is not None else f"not within {args.tolerance:g} deg"
        print(f"{start:8.1f} {end:7.1f} {value:9.1f} {shown:>18} {err:28.2f}")
    taut = data[:, col["load_force_N"]] > 0
    defect = np.abs(data[taut, col["stroke_um"]] - data[taut, col["arm_position_um"]])
    print(f"peak wire temperature {data[:, col['wire_temperature_degC']].max():.1f} degC "
          f"(limit {args.temperature_limit:g}), peak cable tension {data[:, col['load_force_N']].max():.0f} N, "
          f"peak stress {data[:, col['stress_MPa']].max():.0f} MPa, electrical energy "
          f"{np.sum(data[:-1, col['power_W']]) * args.step:.0f} J")
    if defect.size:
        print(f"coupling defect |stroke - theta/G| while taut: at most {defect.max():.2f} um")
    if args.repeat is not None:
        ends = cycle_ends(data, args.repeat, args.step)
        print(f"constitutive_law = {args.constitutive_law}: where each cycle of {args.repeat:g} s "
              f"leaves the blade")
        print(f"{'cycle':>6} {'t [s]':>9} {'set [deg]':>9} {'voltage [V]':>11} {'blade [deg]':>11} "
              f"{'stroke [um]':>11} {'wire [degC]':>11}")
        for k in shown_cycles(len(ends)):
            _, last, end = ends[k - 1]
            print(f"{k:6d} {end[0]:9.1f} {last[col['setpoint_deg']]:9.1f} {last[col['voltage_V']]:11.2f} "
                  f"{end[col['blade_angle_deg']]:11.3f} {end[col['stroke_um']]:11.2f} "
                  f"{end[col['wire_temperature_degC']]:11.2f}")
    title = (f"SMA actuator on a {damper.diameter * 1e3:.0f} mm damper, lever {linkage.amplification:g}:1, "
             f"pulley {linkage.pulley_radius * 1e3:g} mm (G = {linkage.ratio:.0f} rad/m)")
    plot(png, data, controller, title)
    print(f"wrote {csv}")
    print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
