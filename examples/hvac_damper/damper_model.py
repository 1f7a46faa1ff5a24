"""The damper side of the HVAC co-simulation: blade, linkage, return spring,
friction, airflow torque, and the controller. Plain Python (no fmpy): the
co-simulation master in damper.py couples it to the actuator FMU.

Sign conventions: the blade angle theta is the opening, 0 = closed (against
the closed stop), pi/2 = fully open (against the open stop). The actuator's
stroke (positive in contraction) opens the blade; every other torque here
closes it. SI units throughout (rad, m, N, N*m, s).
"""

import math
from dataclasses import dataclass


@dataclass
class Damper:
    """A small round single-blade damper (a 100 mm branch-duct damper).

    The numbers are those of a light aluminium blade with a fail-safe
    return spring; see README.md for where they come from.
    """

    #: Blade diameter D (m): the aerodynamic torque scales with D^3.
    diameter: float = 0.100
    #: Moment of inertia of blade, shaft and pulley about the shaft (kg m^2):
    #: a 1 mm aluminium disc of 100 mm is 1.3e-5, the rest is shaft and pulley.
    inertia: float = 2.0e-5
    #: Return (torsion) spring: preload at closed (N m) and rate (N m/rad).
    #: It closes the damper when the actuator lets go: fail-safe closed.
    return_preload: float = 0.008
    return_rate: float = 0.006
    #: Coulomb friction of bearings and seal (N m), same for stick and slip.
    coulomb_friction: float = 0.0015
    #: Viscous friction (N m s/rad).
    viscous_friction: float = 2.0e-4
    #: Aerodynamic torque coefficient C_T of tau = C_T q D^3 sin(2 theta),
    #: q = rho v^2 / 2 the dynamic pressure of the duct flow: a closing torque
    #: that is zero closed and fully open and largest in between (the shape
    #: of butterfly-valve torque curves, here kept to one sine).
    torque_coefficient: float = 0.33
    #: Air density (kg/m^3).
    air_density: float = 1.2
    #: Travel between the stops (rad).
    max_angle: float = math.pi / 2

    def return_torque(self, theta):
        """Closing torque of the return spring (N m) and its slope."""
        return self.return_preload + self.return_rate * theta, self.return_rate

    def aero_torque(self, theta, velocity):
        """Closing aerodynamic torque (N m) at duct velocity v (m/s), and its slope."""
        k = self.torque_coefficient * 0.5 * self.air_density * velocity**2 * self.diameter**3
        return k * math.sin(2.0 * theta), 2.0 * k * math.cos(2.0 * theta)

    def load_torque(self, theta, velocity):
        """Everything but friction and inertia the actuator works against (N m)."""
        return self.return_torque(theta)[0] + self.aero_torque(theta, velocity)[0]


@dataclass
class Linkage:
    """Actuator arm -> blade shaft: a lever amplifier of ratio `amplification`
    (output travel / arm travel) pulling a cable wound on a pulley of radius
    `pulley_radius` on the blade shaft. Then theta = G * x with
    G = amplification / pulley_radius (rad per m of arm travel), exactly (a
    cable on a pulley is linear), and the arm feels F = G * tau for a shaft
    torque tau (a lever keeps the work: force falls as travel grows). The
    cable only pulls: with no tension it goes slack and the blade is free of
    the actuator. The lever and the cable are massless and lossless.
    """

    amplification: float = 60.0
    pulley_radius: float = 0.020

    @property
    def ratio(self):
        """G (rad/m)."""
        return self.amplification / self.pulley_radius


@dataclass
class BladeState:
    theta: float = 0.0
    omega: float = 0.0


def step_blade(state, damper, linkage, x_free, compliance, velocity, h, substeps):
    """Advances the blade over one communication step h with the actuator
    held as its Thevenin equivalent: the arm, if nothing held it, would be at
    its free position x_free, and it gives way by `compliance` (m/N) under a
    load. With the cable taut the arm sits at theta/G, so the cable tension
    is F = (x_free - theta/G) / compliance.

    Implicit Euler on (theta, omega) with set-valued Coulomb friction
    (stick when the other torques cannot overcome it) and inelastic stops.
    Returns the mean cable tension over the step (N): the load the actuator
    sees during it.
    """
    g = linkage.ratio
    dt = h / substeps
    j = damper.inertia
    force_sum = 0.0
    for _ in range(substeps):
        th, om = state.theta, state.omega
        stretch = x_free - th / g
        if stretch > 0.0:
            # Taut: opening torque F/G and its (negative) slope in theta.
            drive = stretch / (compliance * g)
            drive_slope = -1.0 / (compliance * g * g)
        else:
            drive, drive_slope = 0.0, 0.0
        ret, ret_slope = damper.return_torque(th)
        aero, aero_slope = damper.aero_torque(th, velocity)
        torque = drive - ret - aero
        stiffness = -(drive_slope - ret_slope - aero_slope)
        # (J/dt + b + dt K) w' = J w/dt + torque - tau_c sgn(w')
        push = j * om / dt + torque
        if abs(push) <= damper.coulomb_friction:
            om_new = 0.0
        else:
            lhs = j / dt + damper.viscous_friction + dt * stiffness
            om_new = (push - math.copysign(damper.coulomb_friction, push)) / lhs
        th_new = th + dt * om_new
        if th_new <= 0.0:
            th_new, om_new = 0.0, 0.0
        elif th_new >= damper.max_angle:
            th_new, om_new = damper.max_angle, 0.0
        state.theta, state.omega = th_new, om_new
        force_sum += max(0.0, (x_free - th_new / g) / compliance)
    return force_sum / substeps


@dataclass
class Controller:
    """PI on the voltage from the blade-angle error, saturated to
    [0, v_max], with back-calculation anti-windup, and a thermal clamp that
    keeps the wire below `temperature_limit`: the voltage never exceeds
    thermal_gain * (temperature_limit - T). (A real controller without a
    thermocouple on the wire would estimate T from the wire's resistance,
    which the FMU also outputs.)
    """

    kp: float = 0.2  # V/deg
    ki: float = 0.04  # V/(deg s)
    v_max: float = 9.0  # V
    temperature_limit: float = 120.0 + 273.15  # K
    thermal_gain: float = 2.0  # V/K
    tracking_time: float = 2.0  # s, anti-windup back-calculation
    integral: float = 0.0  # V

    def voltage(self, setpoint, angle, temperature, dt):
        """The voltage for the next step (V); angles in degrees. A set point
        of 0 deg (or below) is "closed": no power, the return spring closes
        the damper, and the integral starts again from zero. (Otherwise the
        blade reaching the closed stop with the integral still positive
        would freeze it there: zero error, a few volts held for ever.)"""
        if setpoint <= 0.0:
            self.integral = 0.0
            return 0.0
        error = setpoint - angle
        wanted = self.kp * error + self.integral
        thermal = max(0.0, self.thermal_gain * (self.temperature_limit - temperature))
        applied = min(max(wanted, 0.0), self.v_max, thermal)
        self.integral += dt * (self.ki * error + (applied - wanted) / self.tracking_time)
        return applied


def schedule_value(schedule, t):
    """The value of a piecewise-constant schedule [(t0, v0), (t1, v1), ...] at t."""
    value = schedule[0][1]
    for start, v in schedule:
        if t >= start - 1e-9:
            value = v
    return value
