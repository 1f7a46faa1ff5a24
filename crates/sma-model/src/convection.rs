//! Convection from a thin horizontal wire to still or moving air: the
//! correlations a velocity-dependent heat transfer coefficient h replaces the
//! paper's fixed h_T of eq (6) with (`convection_model = 2`, through
//! [`crate::wire::CrossFlow`]). Pure physics, SI units, no allocation.
//!
//! * Air: dry air at 1 atm at the film temperature T_f = (T_w + T∞)/2
//!   ([`AirProperties`]): Sutherland's law for μ and k, a published quadratic
//!   for c_p, the ideal gas for ρ and β = 1/T_f.
//! * Forced convection across the wire: Churchill & Bernstein (1977)
//!   ([`cross_flow_nusselt`]).
//! * Natural convection from the horizontal wire: Churchill & Chu (1975)
//!   ([`natural_nusselt`]).
//! * Both at once: Churchill's superposition Nu⁴ = Nu_F⁴ + Nu_N⁴
//!   ([`mixed_nusselt`]), so that 0 m/s is natural convection exactly and a
//!   fast stream is forced convection.
//! * [`coefficient`] h = Nu k / D: what eq (6) calls.
//!
//! Off unless their parameters say otherwise: the yaw of a wire inclined to
//! the stream ([`yawed_cross_velocity`], `flow_yaw_angle`) and radiation
//! ([`radiation_coefficient`], `emissivity`).
//!
//! The correlations claim about ±20 % against measurements (Incropera et
//! al., Fundamentals of Heat and Mass Transfer, 6th ed., §7.4 and §9.6); the
//! tests hold them to the published data with that tolerance.
//!
//! Smoothness in T (the Radau solver's Newton iteration uses a Jacobian):
//! every function is C^∞ in the wire temperature except two documented
//! joins: |ΔT| is regularized ([`TEMPERATURE_DIFFERENCE_FLOOR`]) and the
//! forced term is tapered below Re·Pr = 0.2 with a C² join
//! ([`MIN_PECLET`]).

/// Standard atmosphere (Pa): the pressure the air properties are for.
pub const ATMOSPHERIC_PRESSURE: f64 = 101_325.0;

/// Specific gas constant of dry air, R/M = 8.314462618 / 0.0289647 (J/(kg·K)).
pub const AIR_GAS_CONSTANT: f64 = 287.05;

/// Standard gravity (m/s²).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Stefan–Boltzmann constant, CODATA 2018 (W/(m²·K⁴)).
pub const STEFAN_BOLTZMANN: f64 = 5.670_374_419e-8;

/// δ (K) of the regularized temperature difference √(ΔT² + δ²) used in the
/// Rayleigh number.
///
/// Nu_N grows like |ΔT|^(1/6), whose derivative is infinite at ΔT = 0: the
/// Jacobian entry ∂h/∂T would be unbounded there. With δ = 1 mK, h is C^∞
/// and even in ΔT, unchanged to 1e-7 relative for |ΔT| ≥ 1 K, and ∂h/∂T is
/// bounded (a few hundred W/(m²·K²) for a 0.5 mm wire, reached at |ΔT| ≈ δ,
/// where it adds under 1 W/(m²·K) to ∂(h ΔT)/∂T).
pub const TEMPERATURE_DIFFERENCE_FLOOR: f64 = 1e-3;

/// Lower validity limit of Churchill & Bernstein, Re·Pr ≥ 0.2.
pub const MIN_PECLET: f64 = 0.2;

/// Reference of Sutherland's law for the viscosity of air: μ = 1.716e-5 Pa·s
/// at 273.15 K, S = 110.4 K (White, Viscous Fluid Flow, 3rd ed., Table 1-2;
/// the constants of the CFD-Wiki "Sutherland's law" table).
const VISCOSITY_REFERENCE: f64 = 1.716e-5;
const VISCOSITY_REFERENCE_TEMPERATURE: f64 = 273.15;
const VISCOSITY_SUTHERLAND_TEMPERATURE: f64 = 110.4;

/// Sutherland's law for the conductivity of air: k = 0.0241 W/(m·K) at
/// 273 K, S = 194 K (White, Viscous Fluid Flow, Table 1-3).
const CONDUCTIVITY_REFERENCE: f64 = 0.0241;
const CONDUCTIVITY_REFERENCE_TEMPERATURE: f64 = 273.0;
const CONDUCTIVITY_SUTHERLAND_TEMPERATURE: f64 = 194.0;

/// Dry air at 1 atm at one temperature: the properties the correlations use.
///
/// Accuracy against Incropera et al. Table A.4 over 250–500 K (measured by
/// the tests): μ within 1.2 %, k within 1.3 %, c_p within 0.1 %, Pr within
/// 0.7 %, ν within 1.2 % once the table's densities, which are those of
/// 100 kPa rather than 1 atm, are scaled to 1 atm (2.5 % against the table's
/// ν as printed). Outside 250–500 K the laws are extrapolated: Sutherland's
/// law stays within about 2 % from 170 K to 1900 K (White), the quadratic
/// c_p stays positive for every T.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirProperties {
    /// T (K).
    pub temperature: f64,
    /// ρ = p/(R T) (kg/m³).
    pub density: f64,
    /// μ (Pa·s).
    pub dynamic_viscosity: f64,
    /// ν = μ/ρ (m²/s).
    pub kinematic_viscosity: f64,
    /// k (W/(m·K)).
    pub thermal_conductivity: f64,
    /// c_p (J/(kg·K)).
    pub specific_heat: f64,
    /// α = k/(ρ c_p) (m²/s).
    pub thermal_diffusivity: f64,
    /// Pr = μ c_p / k (1).
    pub prandtl: f64,
    /// β = 1/T, ideal gas (1/K).
    pub expansion_coefficient: f64,
}

impl AirProperties {
    /// The properties at `temperature` (K); for T ≤ 0 or NaN some fields
    /// are NaN or infinite.
    pub fn at(temperature: f64) -> Self {
        let density = air_density(temperature);
        let dynamic_viscosity = air_viscosity(temperature);
        let thermal_conductivity = air_conductivity(temperature);
        let specific_heat = air_specific_heat(temperature);
        Self {
            temperature,
            density,
            dynamic_viscosity,
            kinematic_viscosity: dynamic_viscosity / density,
            thermal_conductivity,
            specific_heat,
            thermal_diffusivity: thermal_conductivity / (density * specific_heat),
            prandtl: dynamic_viscosity * specific_heat / thermal_conductivity,
            expansion_coefficient: 1.0 / temperature,
        }
    }
}

/// Film temperature T_f = (T_w + T∞)/2 (K), where the properties are taken.
pub fn film_temperature(wire_temperature: f64, ambient_temperature: f64) -> f64 {
    0.5 * (wire_temperature + ambient_temperature)
}

/// ρ = p/(R T) of dry air at 1 atm (kg/m³).
pub fn air_density(temperature: f64) -> f64 {
    ATMOSPHERIC_PRESSURE / (AIR_GAS_CONSTANT * temperature)
}

/// μ of air by Sutherland's law (Pa·s); NaN for T < 0.
pub fn air_viscosity(temperature: f64) -> f64 {
    sutherland(
        temperature,
        VISCOSITY_REFERENCE,
        VISCOSITY_REFERENCE_TEMPERATURE,
        VISCOSITY_SUTHERLAND_TEMPERATURE,
    )
}

/// k of air by Sutherland's law (W/(m·K)); NaN for T < 0.
pub fn air_conductivity(temperature: f64) -> f64 {
    sutherland(
        temperature,
        CONDUCTIVITY_REFERENCE,
        CONDUCTIVITY_REFERENCE_TEMPERATURE,
        CONDUCTIVITY_SUTHERLAND_TEMPERATURE,
    )
}

/// c_p of dry air at 1 atm (J/(kg·K)): 1030.5 − 0.19975 T + 3.9734e-4 T²,
/// the fit of McQuillan, Culham & Yovanovich, "Properties of dry air at one
/// atmosphere", Univ. Waterloo MHTL report UW/MHTL 8406 G-01 (1984), within
/// 0.15 % over 200–400 K; within 0.1 % of Incropera Table A.4 up to 500 K.
pub fn air_specific_heat(temperature: f64) -> f64 {
    1030.5 - 0.19975 * temperature + 3.9734e-4 * temperature * temperature
}

/// x_ref (T/T_ref)^(3/2) (T_ref + S)/(T + S).
fn sutherland(temperature: f64, reference: f64, reference_temperature: f64, s: f64) -> f64 {
    let ratio = temperature / reference_temperature;
    reference * ratio * ratio.sqrt() * (reference_temperature + s) / (temperature + s)
}

/// Re_D = |V| D / ν (1): the direction of a cross-flow does not matter.
pub fn reynolds(diameter: f64, air_velocity: f64, air: &AirProperties) -> f64 {
    air_velocity.abs() * diameter / air.kinematic_viscosity
}

/// √(ΔT² + δ²) (K): |ΔT|, smoothed at 0 ([`TEMPERATURE_DIFFERENCE_FLOOR`]).
pub fn regularized_temperature_difference(temperature_difference: f64) -> f64 {
    let floor = TEMPERATURE_DIFFERENCE_FLOOR;
    (temperature_difference * temperature_difference + floor * floor).sqrt()
}

/// Ra_D = g β |ΔT| D³ / (ν α) (1), with |ΔT| regularized: a wire colder
/// than the air is heated by it under the same law (the buoyant plume runs
/// downwards instead of upwards).
pub fn rayleigh(diameter: f64, temperature_difference: f64, air: &AirProperties) -> f64 {
    let dt = regularized_temperature_difference(temperature_difference);
    STANDARD_GRAVITY * air.expansion_coefficient * dt * diameter * diameter * diameter
        / (air.kinematic_viscosity * air.thermal_diffusivity)
}

/// Churchill & Bernstein (1977, J. Heat Transfer 99:300, eq 5): mean Nu_D of
/// a cylinder in cross-flow,
/// 0.3 + 0.62 Re^½ Pr^⅓ / [1 + (0.4/Pr)^⅔]^¼ · [1 + (Re/282 000)^⅝]^⅘,
/// for Re·Pr ≥ 0.2 and every Re measured (to about 1e7).
///
/// Below Re·Pr = 0.2 the equation is outside its data: its authors call it a
/// lower bound "except possibly for RePr < 0.2" and, in the complete absence
/// of free convection, point there to the theory of Nakai & Okazaki, which
/// goes to 0 with Pe; the equation's constant 0.3 does not. Returned there
/// instead is the equation times 1 − (1 − Pe/0.2)³ (our choice, not
/// data): it joins the equation with a C² contact at Pe = 0.2 and goes to 0
/// with the velocity, so that the mixed Nusselt number is natural
/// convection alone at 0 m/s rather than counting the 0.3 on top of it.
/// For the 0.51 mm wire in air, Pe = 0.2 is about 1 cm/s.
///
/// Re ≥ 0, Pr > 0; NaN in, NaN out.
pub fn cross_flow_nusselt(reynolds: f64, prandtl: f64) -> f64 {
    let full = churchill_bernstein(reynolds, prandtl);
    let peclet = reynolds * prandtl;
    if peclet >= MIN_PECLET {
        return full;
    }
    let gap = 1.0 - peclet / MIN_PECLET;
    full * (1.0 - gap * gap * gap)
}

/// Churchill & Bernstein's equation as printed, for every Re ≥ 0.
fn churchill_bernstein(reynolds: f64, prandtl: f64) -> f64 {
    let laminar = 0.62 * reynolds.sqrt() * libm::cbrt(prandtl)
        / libm::pow(1.0 + libm::pow(0.4 / prandtl, 2.0 / 3.0), 0.25);
    let wake = libm::pow(1.0 + libm::pow(reynolds / 282_000.0, 0.625), 0.8);
    0.3 + laminar * wake
}

/// Churchill & Chu (1975, Int. J. Heat Mass Transfer 18:1049, eq 16): mean
/// Nu_D of an isothermal horizontal cylinder in free convection,
/// {0.60 + 0.387 Ra^(1/6) / [1 + (0.559/Pr)^(9/16)]^(8/27)}²,
/// for 1e-5 ≤ Ra ≤ 1e12.
///
/// As Ra → 0 it tends to 0.60² = 0.36, the equation's asymptote (an
/// infinite cylinder has no steady conduction limit, and measured Nusselt
/// numbers keep falling slowly: Morgan's 0.675 Ra^0.058, which the equation
/// exceeds by 13 % at Ra = 1e-4 and 21 % at 1e-5). With the regularized
/// ΔT of [`rayleigh`] the value at ΔT = 0 is slightly above 0.36 (0.42 for
/// the 0.51 mm wire, Ra = 1.2e-5), which does not matter to the flux
/// h ΔT, 0 there. Ra ≥ 0, Pr > 0; NaN in, NaN out.
pub fn natural_nusselt(rayleigh: f64, prandtl: f64) -> f64 {
    let prandtl_factor = libm::pow(1.0 + libm::pow(0.559 / prandtl, 9.0 / 16.0), 8.0 / 27.0);
    let root = 0.60 + 0.387 * libm::pow(rayleigh, 1.0 / 6.0) / prandtl_factor;
    root * root
}

/// Mixed convection, Nu = (Nu_F⁴ + Nu_N⁴)^¼ (1).
///
/// Churchill's superposition (S. W. Churchill, AIChE J. 23:10, 1977;
/// Incropera et al. §9.9, eq 9.56): n = 3 fits assisting and opposing flows
/// along the buoyancy; for transverse flows, n = 4 for cylinders (7/2 for
/// horizontal plates). A cross-flow over a horizontal wire is transverse to
/// gravity, hence n = 4. Continuous and smooth in both arguments; the larger
/// one dominates (within 1 % once it is 2.3 times the other).
pub fn mixed_nusselt(forced: f64, natural: f64) -> f64 {
    let larger = forced.max(natural);
    if larger == 0.0 {
        return 0.0;
    }
    let f = forced / larger;
    let n = natural / larger;
    let f2 = f * f;
    let n2 = n * n;
    larger * (f2 * f2 + n2 * n2).sqrt().sqrt()
}

/// Mixed Nusselt number Nu_D (1) of a horizontal wire of `diameter` (m) at
/// `wire_temperature` (K) in air at `ambient_temperature` (K) crossing it at
/// `air_velocity` (m/s, sign ignored). NaN for inputs out of domain (see
/// [`coefficient`]).
pub fn nusselt(
    diameter: f64,
    wire_temperature: f64,
    ambient_temperature: f64,
    air_velocity: f64,
) -> f64 {
    let mixed = wire_nusselt(
        diameter,
        wire_temperature,
        ambient_temperature,
        air_velocity,
    );
    mixed.map_or(f64::NAN, |(nu, _)| nu)
}

/// h = Nu k(T_f) / D (W/(m²·K)): the convection coefficient of a horizontal
/// wire of `diameter` (m) at `wire_temperature` (K) in air at
/// `ambient_temperature` (K) crossing it at `air_velocity` (m/s, either
/// sign); at 0 m/s, natural convection.
///
/// Returns NaN, and never panics, unless D > 0, T_w > 0 and T∞ > 0 are
/// finite and the velocity is finite: the model's non-finite checks then
/// reject the step, as for any other NaN in the rhs. Finite inputs in the
/// FMU's ranges (D 1e-6–0.1 m, temperatures 1–1e4 K) give a finite, positive
/// h.
pub fn coefficient(
    diameter: f64,
    wire_temperature: f64,
    ambient_temperature: f64,
    air_velocity: f64,
) -> f64 {
    let mixed = wire_nusselt(
        diameter,
        wire_temperature,
        ambient_temperature,
        air_velocity,
    );
    mixed.map_or(f64::NAN, |(nu, air)| {
        nu * air.thermal_conductivity / diameter
    })
}

/// The mixed Nusselt number and the film properties it was taken at, for
/// inputs in the domain.
fn wire_nusselt(d: f64, wire: f64, ambient: f64, velocity: f64) -> Option<(f64, AirProperties)> {
    if !in_domain(d, wire, ambient, velocity) {
        return None;
    }
    let air = AirProperties::at(film_temperature(wire, ambient));
    let forced = cross_flow_nusselt(reynolds(d, velocity, &air), air.prandtl);
    let natural = natural_nusselt(rayleigh(d, wire - ambient, &air), air.prandtl);
    Some((mixed_nusselt(forced, natural), air))
}

/// Whether the inputs are physical and finite.
fn in_domain(diameter: f64, wire: f64, ambient: f64, velocity: f64) -> bool {
    let positive = |x: f64| x > 0.0 && x.is_finite();
    positive(diameter) && positive(wire) && positive(ambient) && velocity.is_finite()
}

/// The velocity (m/s) to give [`coefficient`] for a stream of `speed` at
/// `yaw_angle` (rad) from the wire's normal plane (0: pure cross-flow, π/2:
/// flow along the wire): U_eff = |U| √(cos²φ + k² sin²φ). Not applied by
/// default.
///
/// `axial_cooling_ratio` k = 0 is the independence principle (only the
/// normal component U cos φ cools); the effective-velocity law with k > 0
/// is Champagne, Sleicher & Wehrmann (1967, J. Fluid Mech. 28:153), who
/// found k ≈ 0.2 for hot wires with length/diameter ≈ 200, falling as the
/// wire gets longer.
pub fn yawed_cross_velocity(speed: f64, yaw_angle: f64, axial_cooling_ratio: f64) -> f64 {
    speed.abs() * yaw_factor(yaw_angle, axial_cooling_ratio)
}

/// √(cos² ψ + k² sin² ψ): [`yawed_cross_velocity`] per unit speed, a
/// constant of a wire's arrangement (exactly 1 at ψ = 0).
pub fn yaw_factor(yaw_angle: f64, axial_cooling_ratio: f64) -> f64 {
    let normal = libm::cos(yaw_angle);
    let axial = axial_cooling_ratio * libm::sin(yaw_angle);
    (normal * normal + axial * axial).sqrt()
}

/// Linearized radiation coefficient h_r = ε σ (T_w² + T_s²)(T_w + T_s)
/// (W/(m²·K)) of a wire of `emissivity` ε at `wire_temperature` (K) in
/// surroundings at `surroundings_temperature` (K): h_r (T_w − T_s) is exactly
/// ε σ (T_w⁴ − T_s⁴), the loss of a small body in a large enclosure. Not
/// applied by default; it adds to h.
pub fn radiation_coefficient(
    emissivity: f64,
    wire_temperature: f64,
    surroundings_temperature: f64,
) -> f64 {
    let (w, s) = (wire_temperature, surroundings_temperature);
    emissivity * STEFAN_BOLTZMANN * (w * w + s * s) * (w + s)
}
