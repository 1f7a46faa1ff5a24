#!/usr/bin/env python3
"""A building day: an SMA pack (the actuator FMU with `modules` muscles)
drives a VAV damper in the supply duct of an office, under a room
temperature controller, for 86400 s, with a power cut that shows the
fail-safe close, and beside it the same day with the Modelica Buildings
Library's stroke-time actuator model.

The pack comes from a design JSON (`--design`, what `sma-actuator size`
writes): designs[0]'s FMU parameters and lever ratio G, the request's
damper torques, friction and supply voltage. The coupling of the blade to
the FMU is the small example's (damper.py, damper_model.py): the actuator's
Thevenin equivalent (free stroke, compliance from
fmi2GetDirectionalDerivative) drives the blade over each communication
step, the mean cable tension goes back as `load_force`. New here: the duct
velocity at the damper goes to the FMU as `air_velocity` (cross-flow
convection), the damper's flow is the Buildings library's exponential
characteristic, and a room node closes the loop (building_model.py).

    python examples/hvac_damper/building.py --design out/size/designs.json --out out/building
"""

import argparse
import json
import math
import pathlib
import shutil
import sys
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

from building_model import (KELVIN, Day, Duct, Lever, Room, RoomController, StrokeTimeActuator,
                            VavDamper)
from damper import Actuator
from damper_model import BladeState, Controller, schedule_value, step_blade

DEG = math.pi / 180.0
HOUR = 3600.0

#: The request keys the example needs from the design JSON.
REQUEST_KEYS = ["torque_closed_Nm", "torque_open_Nm", "friction_Nm", "supply_voltage_V"]

#: Columns of the day's CSV: fmpy.util.read_csv reads it (`time` first).
DAY_COLUMNS = [
    "time", "room_temperature_degC", "room_setpoint_degC", "outdoor_temperature_degC",
    "gains_W", "opening_setpoint_1", "blade_angle_deg", "mass_flow_kg_per_s",
    "air_velocity_m_per_s", "voltage_V", "powered_1", "wire_temperature_degC", "power_W",
    "module_power_W", "current_A", "load_force_N", "stroke_um", "stress_MPa",
    "ref_opening_1", "ref_room_temperature_degC", "ref_mass_flow_kg_per_s",
]
#: Columns of the step test's CSV (pack and stroke-time model, same steps).
STEP_COLUMNS = ["time", "setpoint_deg", "blade_angle_deg", "ref_blade_angle_deg", "voltage_V",
                "wire_temperature_degC", "power_W", "air_velocity_m_per_s"]


# ---------------------------------------------------------------- design

class DesignError(ValueError):
    """Bad --design input; the message names the option and the key."""


def load_design(path, md):
    """(request, designs[0]) from the size command's JSON, checked against
    the FMU: every parameter must be one of its parameters, G positive."""
    try:
        doc = json.loads(pathlib.Path(path).read_text())
    except OSError as e:
        raise DesignError(f"--design {path}: cannot read it ({e.strerror})")
    except json.JSONDecodeError as e:
        raise DesignError(f"--design {path}: not JSON ({e})")
    request = doc.get("request") if isinstance(doc, dict) else None
    designs = doc.get("designs") if isinstance(doc, dict) else None
    if not isinstance(request, dict):
        raise DesignError(f"--design {path}: no \"request\" object")
    if not isinstance(designs, list) or not designs:
        raise DesignError(f"--design {path}: no designs (\"designs\" is empty or missing)")
    for key in REQUEST_KEYS:
        if not isinstance(request.get(key), (int, float)):
            raise DesignError(f"--design {path}: request.{key} is missing or not a number")
    design = designs[0]
    params = design.get("parameters")
    if not isinstance(params, dict):
        raise DesignError(f"--design {path}: designs[0].parameters is missing")
    known = {v.name: v for v in md.modelVariables if v.causality == "parameter"}
    for name, value in params.items():
        if name not in known:
            raise DesignError(f"--design {path}: designs[0].parameters.{name} is not a parameter "
                              f"of the FMU")
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            raise DesignError(f"--design {path}: designs[0].parameters.{name} is not a number")
        if known[name].type == "Integer" and value != int(value):
            raise DesignError(f"--design {path}: designs[0].parameters.{name} must be an integer")
    g = design.get("lever_ratio_rad_per_m")
    if not isinstance(g, (int, float)) or not g > 0:
        raise DesignError(f"--design {path}: designs[0].lever_ratio_rad_per_m must be > 0")
    return request, design


class Pack(Actuator):
    """The FMU as a pack: damper.Actuator with the design's parameters set
    by their FMI type (Integer ones with fmi2SetInteger), the wire's
    ambient air at the supply temperature, and the duct velocity as
    `air_velocity` on every step."""

    OUTPUTS = Actuator.OUTPUTS + ["module_power", "resistance"]

    def __init__(self, unzipdir, md, parameters, ambient, name="pack"):
        super().__init__(unzipdir, md, name, parameters,
                         start_inputs={"ambient_temperature": ambient})
        self._limit = self.vr["limit_exceeded"]

    def close(self):
        """Terminates and frees the instance; an instance the FMU put in
        its Error state can only be freed."""
        try:
            self.fmu.terminate()
        except FMICallException:
            pass
        self.fmu.freeInstance()

    def limits(self):
        """The FMU's limit_exceeded bit set after the last step."""
        return self.fmu.getInteger([self._limit])[0]

    def step(self, voltage, load, h, velocity=0.0):
        self.fmu.setReal([self.vr["air_velocity"]], [velocity])
        super().step(voltage, load, h)


class PackDrive:
    """The FMU pack, the blade and the pack's controller, one communication
    step at a time: the small example's loop (damper.simulate) with the
    VAV blade, the design's lever and a supply that can be cut."""

    def __init__(self, pack, damper, lever, controller, substeps=20, power_budget=math.inf):
        self.pack, self.damper, self.lever, self.controller = pack, damper, lever, controller
        self.power_budget = power_budget
        self.blade = BladeState()
        self.load = 0.0
        self.substeps = substeps
        self.limit_bits = 0
        self.voltage = 0.0

    @property
    def angle(self):
        return self.blade.theta / DEG

    def observe(self):
        """The pack's outputs now, without stepping (the run's last row)."""
        return self.pack.outputs() | {"voltage": self.voltage, "load": self.load}

    def step(self, setpoint_deg, velocity, powered, h):
        """Advances by h; returns what the CSV records of the pack at the
        step's start (outputs, voltage)."""
        out = self.pack.outputs()
        compliance = self.pack.compliance()
        # Without power the controller gives 0 V (a 0 deg set point is its
        # "off") and comes back with a cleared integral.
        voltage = self.controller.voltage(setpoint_deg if powered else 0.0, self.angle,
                                          out["wire_temperature"], h)
        # The supply's power budget (the size request's): V^2/R at most that.
        voltage = min(voltage, math.sqrt(self.power_budget * out["resistance"]))
        self.voltage = voltage
        x_free = out["stroke"] + compliance * self.load
        load_before = self.load
        self.load = step_blade(self.blade, self.damper, self.lever, x_free, compliance, velocity,
                               h, self.substeps)
        self.pack.step(voltage, self.load, h, velocity)
        self.limit_bits |= self.pack.limits()
        out["voltage"], out["load"] = voltage, load_before
        return out


class StrokeTimeDrive:
    """The Buildings library's actuator on the same damper: the opening
    follows the set point at 1/strokeTime. It has no supply to cut; in the
    power cut it is sent to closed, as a spring-return motor would close."""

    def __init__(self, damper, stroke_time):
        self.act = StrokeTimeActuator(stroke_time)
        self.max_angle = damper.max_angle

    @property
    def angle(self):
        return self.act.y * self.max_angle / DEG

    def step(self, setpoint_deg, velocity, powered, h):
        u = setpoint_deg * DEG / self.max_angle if powered else 0.0
        self.act.step(u, h)
        return None

    def observe(self):
        return None


# ------------------------------------------------------------------- day

def powered_at(t, cut):
    """False inside the power cut (start, duration) in s."""
    return not (cut and cut[0] <= t < cut[0] + cut[1])


def run_day(drive, duct, room, day, controller, start_time, stop_time, h, cut):
    """The room loop around one drive. Per step: the opening gives the
    flow through the duct and the velocity the wire sees, the room PI
    gives the damper set point, the drive moves the blade, the room node
    integrates. The room starts at the set point of start_time. Returns a
    dict of arrays (SI, angles in deg)."""
    t_room = day.setpoint(start_time)
    n = int(round((stop_time - start_time) / h))
    rec = {k: np.full(n + 1, np.nan) for k in ["t", "T", "Tset", "Tout", "Q", "y_set", "angle", "m",
                                          "v", "powered", "V", "Tw", "P", "Pm", "I", "F", "x", "S"]}
    for i in range(n + 1):
        t = start_time + i * h
        y = drive.angle * DEG / (math.pi / 2)
        m = duct.mass_flow(y)
        v = duct.velocity(m)
        t_set = day.setpoint(t)
        y_set = controller.opening(t_room, t_set, h)
        on = powered_at(t, cut)
        for key, val in [("t", t), ("T", t_room), ("Tset", t_set), ("Tout", day.t_out(t)),
                         ("Q", day.gains(t)), ("y_set", y_set), ("angle", drive.angle),
                         ("m", m), ("v", v), ("powered", 1.0 if on else 0.0)]:
            rec[key][i] = val
        out = drive.step(y_set * 90.0, v, on, h) if i < n else drive.observe()
        if out is not None:
            for key, name in [("V", "voltage"), ("Tw", "wire_temperature"), ("P", "power"),
                              ("Pm", "module_power"), ("I", "current"), ("F", "load"),
                              ("x", "stroke"), ("S", "stress")]:
                rec[key][i] = out[name]
        if i < n:
            t_room = room.step(t_room, m, day.t_supply, day.gains(t), day.t_out(t), h)
    return rec


def close_time(rec, cut, below_deg=1.0):
    """Seconds from the power cut until the blade is below `below_deg`
    (None if it does not get there during the cut)."""
    if not cut:
        return None
    t, a = rec["t"], rec["angle"]
    inside = (t >= cut[0]) & (t < cut[0] + cut[1])
    hit = np.nonzero(inside & (a < below_deg))[0]
    return float(t[hit[0]] - cut[0]) if hit.size else None


def occupied_mean(values, occ):
    return float(np.mean(values[occ])) if occ.any() else float("nan")


def day_summary(rec, ref, h, cut, day):
    """The printed/tabled figures of the day."""
    occ = np.array([day.is_occupied(t) for t in rec["t"]])
    steady = (rec["angle"] > 5.0) & (np.abs(rec["angle"] - 90.0 * rec["y_set"]) < 2.0) & (rec["powered"] > 0)
    open_ = rec["angle"] > 1.0
    if cut and not rec["t"][0] <= cut[0] <= rec["t"][-1]:
        cut = None
    angle_at_cut = float(np.interp(cut[0], rec["t"], rec["angle"])) if cut else None
    return {
        "energy_kWh": float(np.sum(rec["P"][:-1]) * h / 3.6e6),
        "energy_MJ": float(np.sum(rec["P"][:-1]) * h / 1e6),
        "holding_power_W": float(np.mean(rec["P"][steady])) if steady.any() else float("nan"),
        "peak_power_W": float(np.max(rec["P"])),
        "mean_error_K": occupied_mean(np.abs(rec["T"] - rec["Tset"]), occ),
        "ref_mean_error_K": occupied_mean(np.abs(ref["T"] - ref["Tset"]), occ),
        "open_hours": float(np.sum(open_) * h / HOUR),
        "ref_open_hours": float(np.sum(ref["angle"] > 1.0) * h / HOUR),
        "peak_wire_degC": float(np.max(rec["Tw"]) - KELVIN),
        "peak_load_N": float(np.max(rec["F"])),
        "peak_stress_MPa": float(np.max(rec["S"]) / 1e6),
        "angle_at_cut_deg": angle_at_cut,
        "close_time_s": close_time(rec, cut),
        "ref_close_time_s": close_time(ref, cut),
        "max_room_degC": float(np.max(rec["T"][occ]) - KELVIN) if occ.any() else float("nan"),
        "ref_max_room_degC": float(np.max(ref["T"][occ]) - KELVIN) if occ.any() else float("nan"),
    }


# ------------------------------------------------------------- step test

def step_schedule(text):
    """'0:0,10:45,310:90' -> [(0, 0), (10, 45), (310, 90)], checked."""
    pairs = []
    try:
        for item in text.split(","):
            t, v = item.split(":")
            pairs.append((float(t), float(v)))
    except ValueError:
        raise ValueError(f"--steps {text!r}: expected TIME:DEG,TIME:DEG,...")
    pairs.sort()
    if any(not 0.0 <= v <= 90.0 for _, v in pairs):
        raise ValueError(f"--steps {text!r}: angles must be within 0..90 deg")
    return pairs


def run_steps(pack_drive, ref_drive, duct, steps, stop_time, h):
    """The same set-point steps through the pack and the stroke-time
    model, the damper in the duct at the fan's pressure (no room): the
    pack's wires see the duct velocity of the pack's opening."""
    n = int(round(stop_time / h))
    rows = []
    for i in range(n + 1):
        t = i * h
        sp = schedule_value(steps, t)
        v = duct.velocity(duct.mass_flow(pack_drive.angle / 90.0))
        row = [t, sp, pack_drive.angle, ref_drive.angle]
        if i < n:
            out = pack_drive.step(sp, v, True, h)
            ref_drive.step(sp, 0.0, True, h)
        else:
            out = pack_drive.observe()
        rows.append(row + [out["voltage"], out["wire_temperature"] - KELVIN, out["power"], v])
    return np.array(rows)


def transients(data, steps, tolerance=2.0, moved=1.0):
    """Per set-point step: (t, from, to, time to the first `moved` deg of
    travel (the dead time, for the pack), time to 90 % of the
    change, settling time within `tolerance`) for the pack (column 2) and
    the stroke-time model (column 3). None where it does not happen before
    the next step."""
    t = data[:, 0]
    result = []
    for k in range(1, len(steps)):
        start, target = steps[k]
        if start >= t[-1]:
            break  # after the end of the test
        end = min(steps[k + 1][0], t[-1]) if k + 1 < len(steps) else t[-1]
        seg = (t >= start - 1e-9) & (t <= end + 1e-9)
        row = [start, steps[k - 1][1], target]
        for col in (2, 3):
            a = data[seg, col]
            ts = t[seg] - start
            a0 = a[0]
            change = target - a0
            dead = ts[np.argmax(np.abs(a - a0) > moved)] if np.any(np.abs(a - a0) > moved) else None
            reach = np.nonzero((a - a0) * math.copysign(1.0, change) >= 0.9 * abs(change))[0]
            t90 = float(ts[reach[0]]) if reach.size and abs(change) > moved else None
            out = np.nonzero(np.abs(a - target) > tolerance)[0]
            if out.size == 0:
                settle = 0.0
            elif out[-1] + 1 < a.size:
                settle = float(ts[out[-1] + 1])
            else:
                settle = None
            row += [None if dead is None else float(dead), t90, settle]
        result.append(row)
    return result


def hysteresis(data, steps, within=1.0):
    """Per set point reached twice, once from below (opening, on the
    heating branch) and once from above (closing, on the cooling branch):
    (angle, wire degC when the blade first gets within `within` deg of it
    from below, the same from above). The same angle at two wire
    temperatures is the wire's hysteresis; a move that overshoots has to
    cross that gap back."""
    t = data[:, 0]
    reached = {}
    for k in range(1, len(steps)):
        start, target = steps[k]
        end = steps[k + 1][0] if k + 1 < len(steps) else t[-1]
        seg = np.nonzero((t >= start) & (t < end))[0]
        hit = seg[np.abs(data[seg, 2] - target) < within] if seg.size else seg
        if target <= 0.0 or not hit.size or steps[k - 1][1] == target:
            continue
        side = "below" if steps[k - 1][1] < target else "above"
        reached.setdefault(target, {})[side] = float(data[hit[0], 5])
    return [(a, e["below"], e["above"]) for a, e in sorted(reached.items()) if len(e) == 2]


# ---------------------------------------------------------------- output

def write_csv(path, columns, data):
    np.savetxt(path, data, delimiter=",", header=",".join(columns), comments="", fmt="%.10g")


def day_table(rec, ref):
    """The day's CSV rows (display units)."""
    return np.column_stack([
        rec["t"], rec["T"] - KELVIN, rec["Tset"] - KELVIN, rec["Tout"] - KELVIN, rec["Q"],
        rec["y_set"], rec["angle"], rec["m"], rec["v"], rec["V"], rec["powered"],
        rec["Tw"] - KELVIN, rec["P"], rec["Pm"], rec["I"], rec["F"], rec["x"] * 1e6, rec["S"] / 1e6,
        ref["angle"] / 90.0, ref["T"] - KELVIN, ref["m"],
    ])


def plot_day(path, rec, ref, cut, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hours = rec["t"] / HOUR
    fig, ax = plt.subplots(5, 1, figsize=(10, 12), sharex=True)
    ax[0].plot(hours, rec["T"] - KELVIN, "C0", label="room (SMA pack)")
    ax[0].plot(hours, ref["T"] - KELVIN, "C1--", label="room (strokeTime model)")
    ax[0].plot(hours, rec["Tset"] - KELVIN, "k:", label="set point")
    ax[0].plot(hours, rec["Tout"] - KELVIN, "C7", lw=0.8, label="outdoor")
    ax[0].set_ylabel("temperature [°C]")
    ax[0].legend(loc="best", fontsize=8)
    ax[1].plot(hours, 90.0 * rec["y_set"], "k:", lw=0.8, label="set point (SMA run)")
    ax[1].plot(hours, rec["angle"], "C0", label="blade, SMA pack")
    ax[1].plot(hours, ref["angle"], "C1--", label="blade, strokeTime model")
    ax[1].set_ylabel("blade angle [deg]")
    ax[1].legend(loc="best", fontsize=8)
    ax[2].plot(hours, rec["m"], "C0", label="mass flow")
    ax[2].set_ylabel("mass flow [kg/s]")
    vel = ax[2].twinx()
    vel.plot(hours, rec["v"], "C2", lw=0.6)
    vel.set_ylabel("duct velocity [m/s]", color="C2")
    ax[3].plot(hours, rec["P"], "C3")
    ax[3].set_ylabel("pack power [W]")
    volt = ax[3].twinx()
    volt.plot(hours, rec["V"], "C1", lw=0.6)
    volt.set_ylabel("voltage [V]", color="C1")
    ax[4].plot(hours, rec["Tw"] - KELVIN, "C3")
    ax[4].set_ylabel("wire [°C]")
    ax[4].set_xlabel("time of day [h]")
    for a in ax:
        a.grid(True, alpha=0.3)
        if cut:
            a.axvspan(cut[0] / HOUR, (cut[0] + cut[1]) / HOUR, color="C3", alpha=0.12)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_steps(path, data, stroke_time):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = data[:, 0]
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    ax[0].plot(t, data[:, 1], "k:", label="set point")
    ax[0].plot(t, data[:, 2], "C0", label="SMA pack (FMU)")
    ax[0].plot(t, data[:, 3], "C1--", label=f"Buildings strokeTime = {stroke_time:g} s")
    ax[0].set_ylabel("blade angle [deg]")
    ax[0].legend(loc="best")
    ax[1].plot(t, data[:, 4], "C1")
    ax[1].set_ylabel("pack voltage [V]")
    ax[2].plot(t, data[:, 5], "C3")
    ax[2].set_ylabel("wire [°C]")
    ax[2].set_xlabel("time [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def fmt(x, spec=".0f", none="—"):
    return none if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def tables_markdown(s, trans, step_data, steps, args, design_path, request, design, stroke_time):
    """The README's tables of a run, with the run that made them."""
    params = ", ".join(f"{k} = {v:g}" for k, v in design["parameters"].items())
    cut = (f"power cut at {args.power_cut[0] / HOUR:g} h for {args.power_cut[1]:g} s"
           if args.power_cut else "no power cut")
    lines = [
        f"From `building.py --design {design_path}` ({args.start_time / HOUR:g} h to "
        f"{args.stop_time / HOUR:g} h at a {args.step:g} s step, {cut}). The pack, designs[0]: "
        f"{params}; lever ratio G = {design['lever_ratio_rad_per_m']:g} rad/m. The request: "
        f"{request['torque_closed_Nm']:g} N·m closed, {request['torque_open_Nm']:g} N·m open, "
        f"friction {request['friction_Nm']:g} N·m, {request['supply_voltage_V']:g} V supply.",
        "",
        "| the day | SMA pack (FMU) | Buildings strokeTime model |",
        "| --- | --- | --- |",
        f"| electrical energy | {s['energy_kWh']:.2f} kWh ({s['energy_MJ']:.1f} MJ) | — |",
        f"| holding power (blade open, settled) | {fmt(s['holding_power_W'])} W | — |",
        f"| peak power | {s['peak_power_W']:.0f} W | — |",
        f"| mean room-temperature error, occupied hours | {s['mean_error_K']:.2f} K | "
        f"{s['ref_mean_error_K']:.2f} K |",
        f"| warmest room while occupied | {s['max_room_degC']:.1f} °C | {s['ref_max_room_degC']:.1f} °C |",
        f"| damper open (> 1°) | {s['open_hours']:.1f} h | {s['ref_open_hours']:.1f} h |",
        f"| closed after the power cut (below 1°, from {fmt(s['angle_at_cut_deg'], '.0f')}°) | "
        f"{fmt(s['close_time_s'])} s | {fmt(s['ref_close_time_s'])} s |",
        f"| peak wire temperature, peak wire stress | {s['peak_wire_degC']:.0f} °C, "
        f"{s['peak_stress_MPa']:.0f} MPa | — |",
        "",
        f"Set-point steps at the fan's pressure ({args.transient_step:g} s step), SMA pack vs "
        f"strokeTime = {stroke_time:g} s:",
        "",
        "| step | first 1° of travel after | 90 % of the change after | within 2° after |",
        "| --- | --- | --- | --- |",
    ]
    if s.get("limit_exceeded_bits"):
        lines[1:1] = ["", f"**The FMU passed a validity limit in this run (limit_exceeded bits "
                          f"{s['limit_exceeded_bits']}): the figures are outside the model's "
                          "validity.**"]
    for row in trans:
        start, a, b = row[:3]
        p, r = row[3:6], row[6:9]
        lines.append(f"| {a:g} → {b:g}° at {start:g} s | {fmt(p[0], '.1f')} s vs {fmt(r[0], '.1f')} s "
                     f"| {fmt(p[1], '.1f')} s vs {fmt(r[1], '.1f')} s | {fmt(p[2], '.1f')} s vs "
                     f"{fmt(r[2], '.1f')} s |")
    held = hysteresis(step_data, steps)
    if held:
        lines += ["", "Wire temperature when the blade first comes within 1° of the same angle "
                      "opening (heating branch) and closing (cooling branch):", "",
                  "| angle | opening | closing |", "| --- | --- | --- |"]
        for angle, below, above in held:
            lines.append(f"| {angle:g}° | {below:.0f} °C | {above:.0f} °C |")
    return "\n".join(lines) + "\n"


BEGIN, END = "<!-- building-tables:begin -->", "<!-- building-tables:end -->"


def write_readme_tables(path, text):
    """Into a file with the markers (the README): replaces what is between
    them; any other file gets the tables alone."""
    path = pathlib.Path(path)
    if path.is_file() and BEGIN in path.read_text():
        doc = path.read_text()
        head, rest = doc.split(BEGIN, 1)
        if END not in rest:
            raise ValueError(f"{BEGIN} without {END}")
        tail = rest.split(END, 1)[1]
        path.write_text(head + BEGIN + "\n" + text + END + tail)
    else:
        path.write_text(text)


def print_summary(s, trans, held, stroke_time, limit_bits):
    print("the day:")
    print(f"  electrical energy {s['energy_kWh']:.2f} kWh ({s['energy_MJ']:.1f} MJ), holding power "
          f"{fmt(s['holding_power_W'])} W, peak {s['peak_power_W']:.0f} W")
    print(f"  mean |T_room - T_set| over occupied hours: {fmt(s['mean_error_K'], '.2f')} K "
          f"(strokeTime model {fmt(s['ref_mean_error_K'], '.2f')} K)")
    print(f"  damper open {s['open_hours']:.1f} h (strokeTime model {s['ref_open_hours']:.1f} h)")
    if s["angle_at_cut_deg"] is None:
        print("  no power cut in the run")
    else:
        print(f"  power cut: from {s['angle_at_cut_deg']:.1f} deg the blade is below 1 deg after "
              f"{fmt(s['close_time_s'])} s (strokeTime model {fmt(s['ref_close_time_s'])} s)")
    print(f"  peak wire temperature {s['peak_wire_degC']:.1f} degC, peak wire stress "
          f"{s['peak_stress_MPa']:.0f} MPa, peak cable load {s['peak_load_N']:.0f} N")
    if limit_bits:
        print(f"  the FMU passed a validity limit (limit_exceeded bits {limit_bits})")
    print(f"set-point steps, SMA pack vs Buildings strokeTime = {stroke_time:g} s "
          "(first 1 deg of travel / 90 % of the change / within 2 deg, s after the step):")
    for row in trans:
        p, r = row[3:6], row[6:9]
        print(f"  {row[1]:5.1f} -> {row[2]:5.1f} deg at {row[0]:6.0f} s:  pack "
              f"{fmt(p[0], '.1f'):>5} / {fmt(p[1], '.1f'):>6} / {fmt(p[2], '.1f'):>6}   "
              f"strokeTime {fmt(r[0], '.1f'):>5} / {fmt(r[1], '.1f'):>6} / {fmt(r[2], '.1f'):>6}")
    for angle, below, above in held:
        print(f"  {angle:g} deg reached opening at a wire temperature of {below:.1f} degC, "
              f"closing at {above:.1f} degC (hysteresis)")


# ------------------------------------------------------------------- main

def parse_cut(text):
    """'HOUR:SECONDS' -> (start s, duration s); 'none' -> None."""
    if text.lower() == "none":
        return None
    try:
        hour, duration = (float(x) for x in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected HOUR:SECONDS (e.g. 15:1800) or none")
    if duration <= 0 or hour < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: HOUR >= 0 and SECONDS > 0")
    return (hour * HOUR, duration)


def positive(text):
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    if not x > 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be > 0")
    return x


def pack_controller(request, args):
    """damper.py's controller scaled to the pack's supply: the same gains
    per volt of the small example's 9 V range, the supply voltage as the
    ceiling, the same thermal clamp (2 V/K per 9 V)."""
    scale = request["supply_voltage_V"] / Controller.v_max
    return Controller(kp=args.kp * scale, ki=args.ki * scale, v_max=request["supply_voltage_V"],
                      temperature_limit=args.temperature_limit + KELVIN,
                      thermal_gain=Controller.thermal_gain * scale)


def run_all(unzipdir, md, args, request, design, damper, lever, duct, day, steps):
    """The day with the Buildings actuator model, the day with the pack,
    and the transient test. Returns (pack day, reference day, step-test
    rows, the FMU's limit_exceeded bits over both pack runs)."""
    params = design["parameters"]
    ref = run_day(StrokeTimeDrive(damper, args.stroke_time), duct, Room(), day,
                  RoomController(), args.start_time, args.stop_time, args.step, args.power_cut)
    pack = Pack(unzipdir, md, params, day.t_supply, "day")
    drive = PackDrive(pack, damper, lever, pack_controller(request, args),
                      power_budget=request.get("power_budget_W", math.inf))
    try:
        rec = run_day(drive, duct, Room(), day, RoomController(), args.start_time,
                      args.stop_time, args.step, args.power_cut)
    finally:
        pack.close()
    pack = Pack(unzipdir, md, params, day.t_supply, "steps")
    step_drive = PackDrive(pack, damper, lever, pack_controller(request, args),
                      power_budget=request.get("power_budget_W", math.inf))
    try:
        step_data = run_steps(step_drive, StrokeTimeDrive(damper, args.stroke_time), duct, steps,
                              args.steps_stop_time, args.transient_step)
    finally:
        pack.close()
    return rec, ref, step_data, drive.limit_bits | step_drive.limit_bits


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--design", required=True,
                   help="the size command's JSON (sma-actuator size ... ): designs[0] is used")
    p.add_argument("--fmu", default="target/fmu/SmaBipennateActuator.fmu", help="the actuator FMU")
    p.add_argument("--out", default="out/building",
                   help="output prefix: PREFIX.csv, PREFIX.png, PREFIX_steps.csv, PREFIX_steps.png")
    p.add_argument("--start-time", type=float, default=0.0,
                   help="start of the run [s from midnight] (default 0); the room starts at "
                        "the set point of that time")
    p.add_argument("--stop-time", type=positive, default=86400.0,
                   help="end of the run [s from midnight] (default 86400: the day)")
    p.add_argument("--step", type=positive, default=0.1,
                   help="communication step of the day [s] (default 0.1; see the README for "
                        "why not 1 s)")
    p.add_argument("--output-interval", type=positive, default=10.0,
                   help="interval of the day's CSV rows [s] (default 10; the summary uses "
                        "every step)")
    p.add_argument("--power-cut", type=parse_cut, default=(15.0 * HOUR, 1800.0),
                   metavar="HOUR:SECONDS",
                   help="cut the pack's supply at HOUR for SECONDS (default 15:1800; none: no cut)")
    p.add_argument("--steps", default="0:0,10:45,310:90,610:45,910:0",
                   help="set-point steps of the transient test TIME:DEG,... "
                        "(default 0:0,10:45,310:90,610:45,910:0)")
    p.add_argument("--steps-stop-time", type=positive, default=1300.0,
                   help="length of the transient test [s] (default 1300)")
    p.add_argument("--transient-step", type=positive, default=0.1,
                   help="communication step of the transient test [s] (default 0.1)")
    p.add_argument("--stroke-time", type=positive, default=120.0,
                   help="strokeTime of the Buildings actuator model [s] (default 120)")
    p.add_argument("--temperature-limit", type=float, default=120.0,
                   help="highest wire temperature the pack's controller allows [degC] (default 120)")
    p.add_argument("--kp", type=float, default=Controller.kp,
                   help="angle PI gain [V/deg per 9 V of supply] (default %(default)s)")
    p.add_argument("--ki", type=float, default=Controller.ki,
                   help="angle PI integral gain [V/(deg s) per 9 V of supply] (default %(default)s)")
    p.add_argument("--write-readme-tables", metavar="FILE",
                   help="write the README's tables of this run to FILE (a file with the "
                        f"{BEGIN} markers, e.g. examples/hvac_damper/README.md, gets them "
                        "between the markers)")
    args = p.parse_args(argv)
    try:
        steps = step_schedule(args.steps)
    except ValueError as e:
        p.error(str(e))
    if not 0.0 <= args.start_time < args.stop_time:
        p.error(f"--start-time {args.start_time:g} must be >= 0 and before --stop-time "
                f"{args.stop_time:g}")

    fmu = pathlib.Path(args.fmu)
    if not fmu.is_file():
        p.error(f"--fmu {fmu}: not found (build it first, see the README)")
    md = read_model_description(str(fmu))
    try:
        request, design = load_design(args.design, md)
    except DesignError as e:
        p.error(str(e))

    damper = VavDamper(request["torque_closed_Nm"], request["torque_open_Nm"], request["friction_Nm"])
    lever = Lever(design["lever_ratio_rad_per_m"])
    duct, day = Duct(), Day()
    tmp = tempfile.mkdtemp(prefix="building-fmu-")
    try:
        unzipdir = extract(str(fmu), unzipdir=tmp)
        rec, ref, step_data, limit_bits = run_all(unzipdir, md, args, request, design, damper,
                                                  lever, duct, day, steps)
    except FMICallException as e:
        sys.exit(f"the FMU stopped the run ({e}); its log above says why. With --design "
                 f"{args.design}: the pack may not carry this damper (see the size command's "
                 "figures), or try a smaller --step")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    csv, png = out.with_name(out.name + ".csv"), out.with_name(out.name + ".png")
    steps_csv, steps_png = out.with_name(out.name + "_steps.csv"), out.with_name(out.name + "_steps.png")
    every = max(1, int(round(args.output_interval / args.step)))
    write_csv(csv, DAY_COLUMNS, day_table(rec, ref)[::every])
    write_csv(steps_csv, STEP_COLUMNS, step_data)
    summary = day_summary(rec, ref, args.step, args.power_cut, day)
    summary["limit_exceeded_bits"] = limit_bits
    trans = transients(step_data, steps)
    print(f"pack: {json.dumps(design['parameters'])}, G = {lever.ratio:g} rad/m")
    if design.get("figures"):
        print(f"the size command's figures for it: {json.dumps(design['figures'])}")
    print_summary(summary, trans, hysteresis(step_data, steps), args.stroke_time, limit_bits)
    title = (f"SMA pack on a {request['torque_open_Nm']:g} N·m VAV damper, G = {lever.ratio:g} rad/m, "
             f"{request['supply_voltage_V']:g} V")
    plot_day(png, rec, ref, args.power_cut, title)
    plot_steps(steps_png, step_data, args.stroke_time)
    summary_path = out.with_name(out.name + "_summary.json")
    summary_path.write_text(json.dumps({"day": summary, "transients": trans}, indent=1))
    if args.write_readme_tables:
        try:
            write_readme_tables(args.write_readme_tables,
                                tables_markdown(summary, trans, step_data, steps, args, args.design,
                                                request, design, args.stroke_time))
        except (OSError, ValueError) as e:
            p.error(f"--write-readme-tables {args.write_readme_tables}: {e}")
        print(f"wrote the tables into {args.write_readme_tables}")
    for path in (csv, png, steps_csv, steps_png, summary_path):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
