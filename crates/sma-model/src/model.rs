//! The assembled system: state, rates, switching functions and outputs.
//!
//! Continuous state y = [T (K), σ (MPa), E_el (J), E_conv (J)]: the wire
//! temperature, the wire stress (in MPa so that one tolerance fits every
//! component) and two quadratures, the electrical energy in and the
//! convective energy out, for the energy balance; [`slot`] names the
//! indices. ξ, Δx and ε are algebraic (see `kinetics` and `bipennate`) and
//! are recomputed exactly from y.

use super::bipennate::{Bipennate, Closure, NoEquilibrium};
use super::constitutive::Constitutive;
use super::kinetics::{self, Branch, Fraction, Kinetics, Switching, Transformation};
use super::params::Parameters;
use super::wire::{joule_power, Wire};
use nalgebra::SVector;
use radau5::{OdeSystem, MAX_EVENTS};
use serde::{Deserialize, Serialize};

/// Pa per unit of the stress state.
pub const STRESS_SCALE: f64 = 1e6;

/// The continuous state vector; [`slot`] names its components.
pub type State = SVector<f64, 4>;

/// Where each quantity sits in [`State`].
pub mod slot {
    /// Wire temperature T (K).
    pub const TEMPERATURE: usize = 0;
    /// Wire stress σ, in units of [`STRESS_SCALE`](super::STRESS_SCALE) Pa.
    pub const STRESS: usize = 1;
    /// Electrical energy delivered, E_el (J).
    pub const ELECTRICAL_ENERGY: usize = 2;
    /// Convective energy lost, E_conv (J).
    pub const CONVECTIVE_ENERGY: usize = 3;
}

/// The state from its components (T in K, σ in units of [`STRESS_SCALE`] Pa,
/// E_el and E_conv in J).
#[inline]
pub fn state(
    temperature: f64,
    stress: f64,
    electrical_energy: f64,
    convective_energy: f64,
) -> State {
    // `State::new` takes the components in index order.
    const _: () = assert!(
        slot::TEMPERATURE == 0
            && slot::STRESS == 1
            && slot::ELECTRICAL_ENERGY == 2
            && slot::CONVECTIVE_ENERGY == 3
    );
    State::new(temperature, stress, electrical_energy, convective_energy)
}

/// Inputs that may change at any time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// V_in across the whole series wire (V).
    pub voltage: f64,
    /// T∞ (K).
    pub ambient_temperature: f64,
    /// External force opposing the stroke (N); 0 is the paper's model.
    pub load_force: f64,
    /// Speed of the air across the wire (m/s, sign ignored); read by the
    /// cross-flow convection model only.
    pub air_velocity: f64,
}

impl Inputs {
    /// The inputs' FMI names, in the order of [`Inputs::values`].
    pub const NAMES: [&'static str; 4] = [
        "voltage",
        "ambient_temperature",
        "load_force",
        "air_velocity",
    ];

    /// The values in the order of [`Inputs::NAMES`].
    pub fn values(&self) -> [f64; 4] {
        [
            self.voltage,
            self.ambient_temperature,
            self.load_force,
            self.air_velocity,
        ]
    }

    /// From values in the order of [`Inputs::NAMES`].
    pub fn from_values([voltage, ambient_temperature, load_force, air_velocity]: [f64; 4]) -> Self {
        Self {
            voltage,
            ambient_temperature,
            load_force,
            air_velocity,
        }
    }
}

/// Inputs as first-order polynomials in time from `t_ref` (FMI input derivatives).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InputTrack {
    pub t_ref: f64,
    pub value: Inputs,
    pub rate: Inputs,
}

impl InputTrack {
    /// The inputs at time t.
    pub fn at(&self, t: f64) -> Inputs {
        let dt = t - self.t_ref;
        Inputs {
            voltage: self.value.voltage + self.rate.voltage * dt,
            ambient_temperature: self.value.ambient_temperature
                + self.rate.ambient_temperature * dt,
            load_force: self.value.load_force + self.rate.load_force * dt,
            air_velocity: self.value.air_velocity + self.rate.air_velocity * dt,
        }
    }
}

/// Everything the model computes at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub inputs: Inputs,
    pub fraction: Fraction,
    pub closure: Closure,
    pub modulus: f64,
    pub resistance: f64,
    pub power: f64,
    /// Heat lost to the air (W), the loss of eq (6).
    pub convective_loss: f64,
    /// Ṫ (K/s).
    pub t_dot: f64,
    /// σ̇ (Pa/s).
    pub sigma_dot: f64,
    /// ξ̇ (1/s).
    pub xi_dot: f64,
    /// ε̇ (1/s).
    pub strain_dot: f64,
    /// Δẋ (m/s).
    pub stroke_dot: f64,
}

/// A [`Point`] remembered with what it was evaluated at (time, state bit
/// for bit, inputs and kinetic state): a cache for the getters after a step,
/// not state, so it is neither serialised nor compared (two actuators that
/// differ only in it are equal), and a lookup anywhere else misses.
#[derive(Clone, Copy, Debug, Default)]
pub struct PointMemo {
    at: Option<(f64, State, InputTrack, Kinetics, Point)>,
}

impl PartialEq for PointMemo {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

impl PointMemo {
    /// Remembers `p`, the point of `model` at `(t, y)`.
    pub fn store(&mut self, model: &Model, t: f64, y: &State, p: Point) {
        self.at = Some((t, *y, model.inputs, model.kinetics, p));
    }

    /// The point of `model` at `(t, y)`, if it is the one remembered.
    pub fn get(&self, model: &Model, t: f64, y: &State) -> Option<Point> {
        let (t0, y0, inputs, kinetics, p) = self.at.as_ref()?;
        let same = t.to_bits() == t0.to_bits()
            && y.iter()
                .zip(y0.iter())
                .all(|(a, b)| a.to_bits() == b.to_bits())
            && model.inputs == *inputs
            && model.kinetics == *kinetics;
        same.then_some(*p)
    }
}

/// The model equations for fixed parameters, inputs and kinetic branch.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Model {
    pub wire: Wire,
    pub law: Constitutive,
    pub transformation: Transformation,
    pub geometry: Bipennate,
    pub inputs: InputTrack,
    pub kinetics: Kinetics,
}

impl Model {
    /// The equations of a validated parameter set, paper's initial kinetics.
    pub fn new(p: &Parameters, inputs: InputTrack) -> Self {
        Self {
            wire: Wire::new(p),
            law: Constitutive::new(p),
            transformation: Transformation::new(p),
            geometry: Bipennate::new(p),
            inputs,
            kinetics: Kinetics::martensite(),
        }
    }

    /// Evaluates the model on a given kinetic branch.
    // Inlined (with `point` and `Bipennate::close`): the right-hand side reads
    // a few fields of the Point, and the compiler then builds only those
    // (10 % of a building month's instructions; the results are the same bits).
    #[inline(always)]
    pub fn point_on(&self, kin: &Kinetics, t: f64, y: &State) -> Result<Point, NoEquilibrium> {
        let u = self.inputs.at(t);
        let (temp, sigma) = (y[slot::TEMPERATURE], y[slot::STRESS] * STRESS_SCALE);
        let fraction = kin.fraction(&self.transformation, temp, sigma);
        let xi = fraction.xi;
        let modulus = self.law.modulus(xi);
        let closure = self.geometry.close(sigma, modulus, u.load_force)?;
        let resistance = self.wire.resistance(xi);
        let power = joule_power(u.voltage, resistance);
        let convective_loss = self.wire.convective_loss(temp, &u);
        let heat = power - convective_loss;
        let (t_dot, sigma_dot) =
            self.solve_rates(&fraction, &closure, modulus, heat, (temp, sigma));
        let xi_dot = fraction.eta_t * t_dot + fraction.eta_sigma * sigma_dot;
        let e_dot = self.law.modulus_slope() * xi_dot;
        let f_dot = self.inputs.rate.load_force;
        let strain_dot = closure.d_strain_d_stress * sigma_dot
            + closure.d_strain_d_modulus * e_dot
            + closure.d_strain_d_load * f_dot;
        let [ds, de, df] = closure.d_stroke;
        let stroke_dot = ds * sigma_dot + de * e_dot + df * f_dot;
        Ok(Point {
            inputs: u,
            fraction,
            closure,
            modulus,
            resistance,
            power,
            convective_loss,
            t_dot,
            sigma_dot,
            xi_dot,
            strain_dot,
            stroke_dot,
        })
    }

    /// Evaluates the model on its current branch.
    #[inline(always)]
    pub fn point(&self, t: f64, y: &State) -> Result<Point, NoEquilibrium> {
        self.point_on(&self.kinetics, t, y)
    }

    /// Solves heat balance (6) and the closed constitutive law (2) together
    /// for (Ṫ, σ̇), with ξ̇ = η_T Ṫ + η_σ σ̇ (eq 5); `heat` is the right-hand
    /// side of (6), V²/R − h_T A_c (T − T∞):
    ///   (m c_p − m ΔH η_T) Ṫ − m ΔH η_σ σ̇ = V²/R − h_T A_c (T − T∞)
    ///   (E k η_T − θ_T) Ṫ + (1 + E ∂ε/∂σ + E k η_σ) σ̇ = −E ∂ε/∂F_L Ḟ_L
    /// where k is the law's coefficient of ξ̇ ([`Constitutive::xi_coefficient`]).
    fn solve_rates(
        &self,
        fr: &Fraction,
        cl: &Closure,
        modulus: f64,
        heat: f64,
        (temp, sigma): (f64, f64),
    ) -> (f64, f64) {
        let latent = self.wire.latent;
        // k only multiplies η_T and η_σ, both 0 off a transformation (most
        // of a building day): skip its divisions there (k · 0 is 0 either
        // way, so the results are the same bits).
        let transforming = fr.eta_t != 0.0 || fr.eta_sigma != 0.0;
        let k = if transforming {
            self.law
                .xi_coefficient(cl.d_strain_d_modulus, modulus, sigma, temp)
        } else {
            0.0
        };
        let a11 = self.wire.heat_capacity - latent * fr.eta_t;
        let a12 = -latent * fr.eta_sigma;
        let a21 = modulus * k * fr.eta_t - self.law.theta;
        let a22 = 1.0 + modulus * cl.d_strain_d_stress + modulus * k * fr.eta_sigma;
        let b1 = heat;
        let b2 = -modulus * cl.d_strain_d_load * self.inputs.rate.load_force;
        let det = a11 * a22 - a12 * a21;
        ((b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det)
    }

    /// The branch the Elahinia–Ahmadian conditions select at (t, y), and the
    /// kinetics entered on it (memory anchored to keep ξ continuous).
    /// `crossed` is the switching function the solver stopped on, if any.
    pub fn select_branch(
        &self,
        t: f64,
        y: &State,
        crossed: Option<usize>,
    ) -> Result<Kinetics, NoEquilibrium> {
        let xi = self.point(t, y)?.fraction.xi;
        let temp = y[slot::TEMPERATURE];
        let frozen = Kinetics::enter(Branch::None, &self.transformation, temp, 0.0, xi);
        let p = self.point_on(&frozen, t, y)?;
        let sigma = y[slot::STRESS] * STRESS_SCALE;
        let tr = &self.transformation;
        let branch = kinetics::active_branch(
            self.kinetics.branch,
            crossed,
            xi,
            [
                tr.reverse_angle(temp, sigma),
                tr.reverse_angle_rate(p.t_dot, p.sigma_dot),
            ],
            [
                tr.forward_angle(temp, sigma),
                tr.forward_angle_rate(p.t_dot, p.sigma_dot),
            ],
        );
        Ok(Kinetics::enter(branch, tr, temp, sigma, xi))
    }

    /// The two switching functions on the current branch. On an active branch
    /// they are positive exactly while it stays active (inside its band, in
    /// its direction). Off a branch, the function that detects its start
    /// leaves out the band's far end: a step that carries the wire across the
    /// whole band (fast heating through a few kelvin) still sees the sign
    /// change at the band's start, and the solver stops there.
    fn switching(&self, p: &Point, y: &State) -> [f64; 2] {
        self.switching_parts(p, y).map(|s| s.value())
    }

    /// [`Self::switching`] in its parts (band and direction terms).
    #[inline(always)]
    pub fn switching_parts(&self, p: &Point, y: &State) -> [Switching; 2] {
        let tr = &self.transformation;
        let (temp, sigma) = (y[slot::TEMPERATURE], y[slot::STRESS] * STRESS_SCALE);
        let xi = p.fraction.xi;
        let phi_a = tr.reverse_angle(temp, sigma);
        let phi_a_dot = tr.reverse_angle_rate(p.t_dot, p.sigma_dot);
        let phi_m = tr.forward_angle(temp, sigma);
        let phi_m_dot = tr.forward_angle_rate(p.t_dot, p.sigma_dot);
        let branch = self.kinetics.branch;
        [
            if branch == Branch::Reverse {
                kinetics::reverse_switching(xi, phi_a, phi_a_dot)
            } else {
                kinetics::reverse_start_switching(xi, phi_a, phi_a_dot)
            },
            if branch == Branch::Forward {
                kinetics::forward_switching(xi, phi_m, phi_m_dot)
            } else {
                kinetics::forward_start_switching(xi, phi_m, phi_m_dot)
            },
        ]
    }

    /// The state's rates at a point of (t, y).
    fn rates(&self, p: &Point) -> State {
        state(
            p.t_dot,
            p.sigma_dot / STRESS_SCALE,
            p.power,
            p.convective_loss,
        )
    }
}

/// The event functions' slots in the solver's array.
fn store(s: [f64; 2], g: &mut [f64; MAX_EVENTS]) {
    g[0] = s[0];
    g[1] = s[1];
}

impl OdeSystem<4> for Model {
    fn rhs(&self, t: f64, y: &State) -> State {
        match self.point(t, y) {
            Ok(p) => self.rates(&p),
            Err(NoEquilibrium) => State::repeat(f64::NAN),
        }
    }

    /// One `point` serves both (it is most of the cost of either).
    fn rhs_and_events(&self, t: f64, y: &State, g: &mut [f64; MAX_EVENTS]) -> State {
        match self.point(t, y) {
            Ok(p) => {
                store(self.switching(&p, y), g);
                self.rates(&p)
            }
            Err(NoEquilibrium) => {
                store([f64::NAN; 2], g);
                State::repeat(f64::NAN)
            }
        }
    }

    /// E_el and E_conv: nothing reads them.
    fn quadratures(&self) -> usize {
        2
    }

    fn event_count(&self) -> usize {
        2
    }

    fn events(&self, t: f64, y: &State, g: &mut [f64; MAX_EVENTS]) {
        let s = match self.point(t, y) {
            Ok(p) => self.switching(&p, y),
            Err(NoEquilibrium) => [f64::NAN; 2],
        };
        store(s, g);
    }
}
