//! Published reference data for convection from thin wires, shared by the
//! model's tests and the FMU's: Incropera's air table, Hilpert's measured
//! cross-flow Nusselt numbers, Morgan's recommended natural-convection
//! values. Measurements and their fits only, no correlation of the model.

// Each test binary that includes this file uses a part of it.
#![allow(dead_code)]

/// Incropera, DeWitt, Bergman & Lavine, Fundamentals of Heat and Mass
/// Transfer, 6th ed. (2007), Table A.4, air: T (K), c_p (kJ/(kg·K)),
/// μ·1e7 (N·s/m²), ν·1e6 (m²/s), k·1e3 (W/(m·K)), Pr. Every row agrees
/// with the quadratic fits M. M. Yovanovich made to this table for 250–450 K
/// (mhtl.uwaterloo.ca, "Air Properties Correlations", AIRCORR1: ν(300) =
/// 15.92e-6, ν(400) = 26.40e-6, k(300) = 26.25e-3, Pr(300) = 0.709).
/// The table's densities (ρ T = 348.4 kg·K/m³ in every row) are those of
/// 100 kPa, not of 1 atm: its ν = μ/ρ is 1.3 % above that of air at
/// 101.325 kPa.
pub const INCROPERA_A4: [[f64; 6]; 6] = [
    [250.0, 1.006, 159.6, 11.44, 22.3, 0.720],
    [300.0, 1.007, 184.6, 15.89, 26.3, 0.707],
    [350.0, 1.009, 208.2, 20.92, 30.0, 0.700],
    [400.0, 1.014, 230.1, 26.41, 33.8, 0.690],
    [450.0, 1.021, 250.7, 32.39, 37.3, 0.686],
    [500.0, 1.030, 270.1, 38.79, 40.7, 0.684],
];

/// Hilpert, R. (1933), "Wärmeabgabe von geheizten Drähten und Rohren im
/// Luftstrom", Forsch. Ing.-Wes. 4:215–224: heated wires and tubes in an air
/// stream, reduced to Nu = C Re^m Pr^(1/3) by band of Re (Incropera Table
/// 7.2; Knudsen & Katz, Fluid Dynamics and Heat Transfer, 1958, pp.
/// 504–506). The constants as in the public implementation EFCcyl.m that
/// cites both. (Re_low, Re_high, C, m).
pub const HILPERT: [(f64, f64, f64, f64); 5] = [
    (0.4, 4.0, 0.989, 0.330),
    (4.0, 40.0, 0.911, 0.385),
    (40.0, 4e3, 0.683, 0.466),
    (4e3, 4e4, 0.193, 0.618),
    (4e4, 4e5, 0.027, 0.805),
];

/// Hilpert's measured Nu_D at `re` (inside 0.4–4e5).
pub fn hilpert(re: f64, pr: f64) -> f64 {
    let &(_, _, c, m) = HILPERT
        .iter()
        .find(|b| re >= b.0 && re <= b.1)
        .expect("Re inside Hilpert's range");
    c * re.powf(m) * pr.cbrt()
}

/// Morgan, V. T. (1975), "The overall convective heat transfer from smooth
/// circular cylinders", Adv. Heat Transfer 11:199–264: the recommended
/// Nu_D = C Ra^n of a horizontal cylinder from his review of the measured
/// data, as tabulated in the `ht` library (CalebBell/ht,
/// conv_free_immersed.py, Nu_horizontal_cylinder_Morgan).
/// (Ra_low, Ra_high, C, n).
pub const MORGAN: [(f64, f64, f64, f64); 5] = [
    (1e-10, 1e-2, 0.675, 0.058),
    (1e-2, 1e2, 1.02, 0.148),
    (1e2, 1e4, 0.850, 0.188),
    (1e4, 1e7, 0.480, 0.250),
    (1e7, 1e12, 0.125, 0.333),
];

/// Morgan's recommended Nu_D at `ra` (inside 1e-10–1e12).
pub fn morgan(ra: f64) -> f64 {
    let &(_, _, c, n) = MORGAN
        .iter()
        .find(|b| ra >= b.0 && ra < b.1)
        .expect("Ra inside Morgan's range");
    c * ra.powf(n)
}

/// A row of Table A.4 [`INCROPERA_A4`] at `t` (K), interpolated linearly
/// between its rows (250–500 K).
pub fn air_table(t: f64) -> [f64; 6] {
    let rows = INCROPERA_A4;
    let i = rows
        .windows(2)
        .position(|w| t >= w[0][0] && t <= w[1][0])
        .expect("T inside Table A.4's 250-500 K");
    let (a, b) = (rows[i], rows[i + 1]);
    let f = (t - a[0]) / (b[0] - a[0]);
    std::array::from_fn(|c| a[c] + f * (b[c] - a[c]))
}

/// k (W/(m·K)) of air at `t` (K) from Table A.4.
pub fn table_conductivity(t: f64) -> f64 {
    1e-3 * air_table(t)[4]
}

/// ν (m²/s) of air at 1 atm at `t` (K) from Table A.4, the table's 100 kPa
/// densities scaled to 1 atm.
pub fn table_kinematic_viscosity(t: f64) -> f64 {
    1e-6 * air_table(t)[3] * 100e3 / 101_325.0
}

/// Pr (1) of air at `t` (K) from Table A.4.
pub fn table_prandtl(t: f64) -> f64 {
    air_table(t)[5]
}
