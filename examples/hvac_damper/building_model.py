"""The plain-Python plant of the building-day co-simulation (building.py):
the VAV damper's torque, its flow characteristic, the duct, the room, the
room-temperature controller, the day's schedules and the actuator model the
Modelica Buildings Library puts on its dampers. No fmpy here: building.py
couples these to the actuator FMU.

Sources:

- The damper's flow characteristic is that of the Modelica Buildings
  Library 13.0.0, `Buildings.Fluid.Actuators.Dampers.Exponential`
  (`BaseClasses.PartialDamperExponential`, `BaseClasses.exponentialDamper`,
  `Fluid.BaseClasses.FlowModels.basicFlowFunction_dp`), which is the
  exponential characteristic of ASHRAE 825-RP (Haves, Norford, DeSimone and
  Mei, "A Standard Simulation Testbed for the Evaluation of Control
  Algorithms & Strategies", ASHRAE Final Report 825-RP, 1996), with y = 0
  closed and y = 1 open.
- Its actuator is that library's `BaseClasses.ActuatorSignal`: since
  Buildings 12.0.0 a slew-rate limiter with `strokeTime = 120` s (before,
  up to 11.x, a 2nd-order filter with `riseTime = 120` s).

SI units throughout (rad, m, N, N*m, s, K, W, kg/s, Pa).
"""

import math
from dataclasses import dataclass, field

KELVIN = 273.15


# ------------------------------------------------------------ the damper

@dataclass
class VavDamper:
    """A VAV damper's blade as the actuator sees it: a fail-safe return
    spring that closes it, torque_closed at 0 and torque_open at max_angle
    (linear in between), plus Coulomb friction. The torques come from the
    sizing request (the design JSON), so that the co-simulation loads the
    pack with the torque it was sized for; the airflow torque on the blade
    is taken to be inside that rating (a VAV damper's rated torque covers
    it), so aero_torque is zero.

    It has the interface damper_model.step_blade expects of a damper
    (return_torque, aero_torque, inertia, friction, max_angle), so the
    example's Thevenin coupling drives it unchanged.
    """

    torque_closed: float
    torque_open: float
    coulomb_friction: float
    #: A 300 mm round steel blade of 1.5 mm (0.83 kg: m r^2 / 4 = 4.7e-3)
    #: with its shaft (kg m^2).
    inertia: float = 5.0e-3
    #: Viscous friction of bearings and seal (N m s/rad).
    viscous_friction: float = 0.01
    max_angle: float = math.pi / 2

    def return_torque(self, theta):
        """Closing torque of the return spring (N m) and its slope."""
        rate = (self.torque_open - self.torque_closed) / self.max_angle
        return self.torque_closed + rate * theta, rate

    def aero_torque(self, theta, velocity):
        """Zero: the rated torque includes the airflow's (see the class)."""
        return 0.0, 0.0

    def load_torque(self, theta, velocity=0.0):
        return self.return_torque(theta)[0]


@dataclass
class Lever:
    """The linkage as damper_model.step_blade sees it: theta = G x at the
    arm, F = G tau. G comes from the design JSON (lever_ratio_rad_per_m)."""

    ratio: float


# ------------------------------------------------ flow: Buildings 13.0.0

@dataclass
class ExponentialDamper:
    """Buildings.Fluid.Actuators.Dampers.Exponential (Buildings 13.0.0)
    with its default coefficients (opposed blades, ASHRAE 825-RP).

    The loss coefficient k_d (pressure drop / dynamic pressure at the face
    velocity) is exp(a + b (1 - y)) for yL <= y <= yU and exp of a quadratic
    outside, matched in value and slope at yL and yU and to k0 at y = 0 and
    k1 at y = 1. k0 follows from the leakage l = k(y=0)/k(y=1) of the flow
    coefficients. The flow coefficient is k(y) = sqrt(2 rho / k_d(y)) A.
    """

    area: float
    a: float = -1.51
    b: float = 0.105 * 90
    yL: float = 15 / 90
    yU: float = 55 / 90
    k1: float = 0.45
    leakage: float = 0.0001
    rho: float = 1.2
    cL: tuple = field(init=False)
    cU: tuple = field(init=False)

    def __post_init__(self):
        a, b, yL, yU = self.a, self.b, self.yL, self.yU
        k_max = math.sqrt(2.0 * self.rho / self.k1) * self.area
        k0 = 2.0 * self.rho * (self.area / (self.leakage * k_max)) ** 2
        l0, l1 = math.log(k0), math.log(self.k1)
        self.cL = ((l0 - b - a) / yL**2, (-b * yL - 2 * l0 + 2 * b + 2 * a) / yL, l0)
        d = yU**2 - 2 * yU + 1
        self.cU = ((l1 - a) / d,
                   (-b * yU**2 - 2 * l1 * yU - (-2 * b - 2 * a) * yU - b) / d,
                   (l1 * yU**2 + b * yU**2 + (-2 * b - 2 * a) * yU + b + a) / d)

    def loss_coefficient(self, y):
        """k_d(y): exponentialDamper(...)^2 (the library returns its root)."""
        if y < self.yL:
            c, y = self.cL, max(0.0, y)
        elif y > self.yU:
            c, y = self.cU, min(1.0, y)
        else:
            return math.exp(self.a + self.b * (1.0 - y))
        return math.exp(c[2] + y * (c[1] + y * c[0]))

    def flow_coefficient(self, y):
        """kDam = sqrt(2 rho) A / sqrt(k_d(y)), kg/s per sqrt(Pa)."""
        return math.sqrt(2.0 * self.rho) * self.area / math.sqrt(self.loss_coefficient(y))


def basic_flow_dp(dp, k, m_flow_turbulent):
    """Buildings.Fluid.BaseClasses.FlowModels.basicFlowFunction_dp: m = k
    sqrt(dp), with its polynomial regularisation below the turbulent
    transition (it matters here only for the nearly closed damper)."""
    dp_turbulent = (m_flow_turbulent / k) ** 2
    if abs(dp) > dp_turbulent:
        return math.copysign(k * math.sqrt(abs(dp)), dp)
    x = dp / dp_turbulent
    return (1.40625 + (0.15625 * x * x - 0.5625) * x * x) * m_flow_turbulent * x


@dataclass
class Duct:
    """The branch from the supply duct to the room: a fan holds a fixed
    static pressure difference dp between the supply duct and the room,
    across the damper in series with a fixed resistance (duct, VAV box,
    diffuser), sized so that the fully open damper passes m_flow_nominal.
    As in the library's damper with dpFixed_nominal: 1/k^2 = 1/kFixed^2 +
    1/kDam^2, m = basicFlowFunction_dp(dp, k, deltaM m_flow_nominal)."""

    diameter: float = 0.30  # m: a 300 mm round VAV inlet
    dp: float = 100.0  # Pa, held by the fan's static-pressure control
    m_flow_nominal: float = 0.40  # kg/s fully open (333 l/s, 4.7 m/s)
    delta_m: float = 0.3  # the library's default transition (fraction of nominal)
    rho: float = 1.2

    def __post_init__(self):
        self.area = math.pi * self.diameter**2 / 4.0
        self.damper = ExponentialDamper(self.area, rho=self.rho)
        k_open = self.m_flow_nominal / math.sqrt(self.dp)
        k_dam = self.damper.flow_coefficient(1.0)
        if k_open >= k_dam:
            raise ValueError("the open damper alone cannot pass m_flow_nominal at dp")
        self.k_fixed = 1.0 / math.sqrt(1.0 / k_open**2 - 1.0 / k_dam**2)

    def mass_flow(self, y):
        """Mass flow rate (kg/s) at the fractional opening y."""
        k_dam = self.damper.flow_coefficient(y)
        k = 1.0 / math.sqrt(1.0 / self.k_fixed**2 + 1.0 / k_dam**2)
        return basic_flow_dp(self.dp, k, self.delta_m * self.m_flow_nominal)

    def velocity(self, m_flow):
        """Mean air velocity in the duct at the damper (m/s): what the wire sees."""
        return m_flow / (self.rho * self.area)


# ------------------------------------------------------------ the room

@dataclass
class Room:
    """One node of air and furniture/structure mass:
    C dT/dt = m c_p (T_supply - T) + Q_gains + UA (T_out - T).
    A 60 m^2 office: air 215 kJ/K plus 1.8 MJ/K of mass that follows it."""

    capacity: float = 2.0e6  # J/K
    ua: float = 60.0  # W/K, envelope and infiltration
    cp: float = 1005.0  # J/(kg K)

    def step(self, temperature, m_flow, t_supply, gains, t_out, h):
        """T after h s, exact for inputs held over the step (the node is
        linear in T, so this is stable at any step)."""
        g = m_flow * self.cp + self.ua
        t_inf = (m_flow * self.cp * t_supply + gains + self.ua * t_out) / g
        return t_inf + (temperature - t_inf) * math.exp(-g * h / self.capacity)


@dataclass
class Day:
    """The day's schedules (t in s from midnight): an office occupied
    7:00-19:00 with 24 degC, set back to 28 degC outside; occupancy, lights
    and equipment gains; sun on the facade in the afternoon; a sinusoidal
    outdoor temperature (min at 4:00, max at 16:00); 14 degC supply air."""

    occupied: tuple = (7.0, 19.0)  # h
    setpoint_occupied: float = 24.0 + KELVIN
    setpoint_unoccupied: float = 28.0 + KELVIN
    gains_base: float = 300.0  # W, always on
    gains_occupied: float = 1800.0  # W, people, lights, equipment
    solar_peak: float = 800.0  # W, half sine 12:00-20:00
    t_out_mean: float = 24.0 + KELVIN
    t_out_swing: float = 7.0  # K amplitude
    t_supply: float = 14.0 + KELVIN

    def is_occupied(self, t):
        hour = (t / 3600.0) % 24.0
        return self.occupied[0] <= hour < self.occupied[1]

    def setpoint(self, t):
        return self.setpoint_occupied if self.is_occupied(t) else self.setpoint_unoccupied

    def gains(self, t):
        hour = (t / 3600.0) % 24.0
        q = self.gains_base + (self.gains_occupied if self.is_occupied(t) else 0.0)
        if 12.0 <= hour < 20.0:
            q += self.solar_peak * math.sin(math.pi * (hour - 12.0) / 8.0)
        return q

    def t_out(self, t):
        hour = (t / 3600.0) % 24.0
        return self.t_out_mean - self.t_out_swing * math.cos(2 * math.pi * (hour - 4.0) / 24.0)


@dataclass
class RoomController:
    """PI on the room temperature (cooling: warmer opens the damper) that
    gives the damper's fractional opening y in [0, 1], with back-calculation
    anti-windup. Below y_min it asks for closed (y = 0): a VAV damper held
    nearly shut passes nearly nothing (the exponential characteristic), and
    for the SMA pack "closed" means power off."""

    kp: float = 0.5  # 1/K
    ti: float = 900.0  # s
    y_min: float = 0.05
    tracking_time: float = 300.0  # s
    integral: float = 0.0

    def opening(self, t_room, t_set, dt):
        error = t_room - t_set
        wanted = self.kp * error + self.integral
        applied = min(max(wanted, 0.0), 1.0)
        self.integral += dt * (self.kp * error / self.ti + (applied - wanted) / self.tracking_time)
        return applied if applied >= self.y_min else 0.0


@dataclass
class StrokeTimeActuator:
    """The Buildings Library's damper actuator (ActuatorSignal, Buildings
    12.0.0 and later): Modelica.Blocks.Nonlinear.SlewRateLimiter with
    Rising = 1/strokeTime, Falling = -1/strokeTime, Td = 0.001 strokeTime:
    dy/dt = (u - y)/Td limited to +-1/strokeTime. Integrated exactly over a
    step (the position moves at the rate limit until it reaches u)."""

    stroke_time: float = 120.0
    y: float = 0.0

    def step(self, u, h):
        limit = h / self.stroke_time
        self.y += min(max(u - self.y, -limit), limit)
        return self.y
