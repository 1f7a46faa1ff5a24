//! The convection correlations of `sma_model::convection` against published
//! measurements, not against themselves: the air properties against
//! Incropera's Table A.4, Churchill & Bernstein against Hilpert's measured
//! cross-flow Nusselt numbers (and Collis & Williams' thin hot wires),
//! Churchill & Chu against Morgan's recommended natural-convection values.
//! The tolerance is the ±20 % the correlations claim. Then the paper's wire
//! (d = 0.51 mm): a table of h (`--nocapture` prints it), the order of the
//! natural-convection h against Table 1's h_T, and the numerical properties
//! the solver needs (smooth in T, NaN out for non-finite inputs).

use sma_model::convection::{self, AirProperties};
use sma_model::Parameters;

#[path = "../reference/convection.rs"]
mod reference;
use reference::{hilpert, morgan, HILPERT, INCROPERA_A4};

/// The tolerance the correlations claim against measurements: Incropera et
/// al., Fundamentals of Heat and Mass Transfer (6th ed.), §7.4 (cross-flow)
/// and §9.6 (free convection), warn that their results may be off by as
/// much as 20 % (paraphrased).
const CLAIMED: f64 = 0.20;

/// Air at 1 atm; Pr of the reference Nusselt data (Incropera Table A.4 at
/// 300 K).
const AIR_PRANDTL: f64 = 0.707;

/// (prediction − reference) / reference.
fn deviation(prediction: f64, reference: f64) -> f64 {
    prediction / reference - 1.0
}

// --- air properties ------------------------------------------------------

#[test]
fn air_properties_follow_incropera_table_a4_from_250_to_500_k() {
    println!("air at 1 atm vs Incropera Table A.4 (deviation of the fit):");
    println!("   T/K     mu      nu      k      c_p     Pr");
    for row in INCROPERA_A4 {
        let [t, cp, mu, nu, k, pr] = row;
        let air = AirProperties::at(t);
        let d = [
            deviation(air.dynamic_viscosity, mu * 1e-7),
            deviation(air.kinematic_viscosity, nu * 1e-6),
            deviation(air.thermal_conductivity, k * 1e-3),
            deviation(air.specific_heat, cp * 1e3),
            deviation(air.prandtl, pr),
        ];
        println!(
            "  {t:5.0} {:+6.2}% {:+6.2}% {:+6.2}% {:+6.2}% {:+6.2}%",
            100.0 * d[0],
            100.0 * d[1],
            100.0 * d[2],
            100.0 * d[3],
            100.0 * d[4]
        );
        // Sutherland's law (μ, k), the MHTL quadratic (c_p), the ideal gas.
        assert!(d[0].abs() < 0.012, "{t} K: mu {:+.4}", d[0]);
        assert!(d[2].abs() < 0.013, "{t} K: k {:+.4}", d[2]);
        assert!(d[3].abs() < 0.001, "{t} K: c_p {:+.4}", d[3]);
        assert!(d[4].abs() < 0.007, "{t} K: Pr {:+.4}", d[4]);
        // ν: the table's 100 kPa density puts it 1.3 % high; less at 1 atm.
        assert!((-0.026..0.0).contains(&d[1]), "{t} K: nu {:+.4}", d[1]);
        let nu_at_1_atm = nu * 1e-6 * 100e3 / convection::ATMOSPHERIC_PRESSURE;
        let d_1_atm = deviation(air.kinematic_viscosity, nu_at_1_atm);
        assert!(d_1_atm.abs() < 0.012, "{t} K: nu at 1 atm {d_1_atm:+.4}");
        assert_eq!(air.expansion_coefficient, 1.0 / t);
    }
}

#[test]
fn air_properties_are_smooth_and_positive_beyond_the_fitted_range() {
    // The FMU's ambient range is 1 K to 1e4 K: no property may turn
    // negative or non-finite there, whatever its accuracy.
    let mut t = 1.0;
    while t <= 1e4 {
        let air = AirProperties::at(t);
        for x in [
            air.density,
            air.dynamic_viscosity,
            air.kinematic_viscosity,
            air.thermal_conductivity,
            air.specific_heat,
            air.thermal_diffusivity,
            air.prandtl,
        ] {
            assert!(x > 0.0 && x.is_finite(), "{t} K: {air:?}");
        }
        t *= 1.1;
    }
}

// --- forced convection: Churchill & Bernstein vs measurements --------------

#[test]
fn cross_flow_is_within_20_percent_of_hilperts_measurements() {
    println!("Churchill-Bernstein vs Hilpert (1933), air, Pr = {AIR_PRANDTL}:");
    let mut worst: f64 = 0.0;
    for &(low, high, _, _) in &HILPERT {
        // Both ends (inside) and the geometric centre of each band.
        for re in [low * 1.0001, (low * high).sqrt(), high * 0.9999] {
            let predicted = convection::cross_flow_nusselt(re, AIR_PRANDTL);
            let measured = hilpert(re, AIR_PRANDTL);
            let d = deviation(predicted, measured);
            println!(
                "  Re {re:10.1}: Nu {predicted:8.3} vs {measured:8.3} ({:+5.1}%)",
                100.0 * d
            );
            // Churchill & Bernstein call their equation a lower bound: in
            // Hilpert's last band (Re > 4e4, turbulent free streams) it lies
            // up to 25 % below; everywhere below Re = 4e4 within 13 %.
            let tolerance = if low >= 4e4 { 0.26 } else { CLAIMED };
            assert!(d.abs() < tolerance, "Re {re}: {d:+.3}");
            if low < 4e4 {
                worst = worst.max(d.abs());
            }
        }
    }
    assert!(worst < 0.13, "worst below Re 4e4: {worst}");
}

#[test]
fn cross_flow_matches_collis_and_williams_thin_hot_wires() {
    // Collis, D. C. & Williams, M. J. (1959), "Two-dimensional convection
    // from heated wires at low Reynolds numbers", J. Fluid Mech. 6:357:
    // measured on wires normal to an air stream, Re 0.01–140, with a break
    // at Re = 44 (onset of the vortex street) and a temperature-loading
    // factor (T_m/T∞)^0.17, 1 at small overheat (abstract, read). The
    // coefficients of their Table 3, Nu = 0.24 + 0.56 Re^0.45 below 44 and
    // 0.48 Re^0.51 above, are as quoted in the hot-wire literature (e.g.
    // Bruun, Hot-Wire Anemometry, 1995), not read from the paper here.
    println!("Churchill-Bernstein vs Collis & Williams (1959), small overheat:");
    for re in [
        0.3_f64, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 40.0, 60.0, 100.0, 140.0,
    ] {
        let measured = if re < 44.0 {
            0.24 + 0.56 * re.powf(0.45)
        } else {
            0.48 * re.powf(0.51)
        };
        let predicted = convection::cross_flow_nusselt(re, AIR_PRANDTL);
        let d = deviation(predicted, measured);
        println!(
            "  Re {re:6.1}: Nu {predicted:6.3} vs {measured:6.3} ({:+5.1}%)",
            100.0 * d
        );
        assert!(d.abs() < CLAIMED, "Re {re}: {d:+.3}");
    }
}

#[test]
fn cross_flow_below_peclet_0_2_tapers_to_zero_with_a_smooth_join() {
    let pr = AIR_PRANDTL;
    let re_min = convection::MIN_PECLET / pr;
    assert_eq!(convection::cross_flow_nusselt(0.0, pr), 0.0);
    // The join at Re·Pr = 0.2: value and slope continuous.
    let h = 1e-6 * re_min;
    let nu = |re: f64| convection::cross_flow_nusselt(re, pr);
    assert!((nu(re_min - h) - nu(re_min + h)).abs() < 1e-5);
    let left = (nu(re_min) - nu(re_min - h)) / h;
    let right = (nu(re_min + h) - nu(re_min)) / h;
    assert!(
        (left - right).abs() < 1e-3 * right,
        "slope {left} vs {right}"
    );
    // Monotone in Re all the way down.
    let mut previous = 0.0;
    for k in 1..=200 {
        let value = nu(re_min * f64::from(k) / 100.0);
        assert!(value > previous);
        previous = value;
    }
}

// --- natural convection: Churchill & Chu vs Morgan --------------------------

#[test]
fn natural_convection_is_within_20_percent_of_morgans_values() {
    println!("Churchill-Chu vs Morgan (1975), Pr = {AIR_PRANDTL}:");
    // Decades and half-decades, off Morgan's band edges (he is discontinuous
    // there): 1e-4 to 1e12.
    let mut ra = 1e-4;
    while ra < 1e12 {
        for x in [ra, 3.0 * ra] {
            let predicted = convection::natural_nusselt(x, AIR_PRANDTL);
            let recommended = morgan(x);
            let d = deviation(predicted, recommended);
            println!(
                "  Ra {x:8.1e}: Nu {predicted:8.3} vs {recommended:8.3} ({:+5.1}%)",
                100.0 * d
            );
            // Lowest at Ra ≈ 10 (−20.0 %): Churchill–Chu is 8–20 % below
            // Morgan for 0.1 ≤ Ra ≤ 1e4, the range of the paper's wire.
            assert!(d.abs() < CLAIMED, "Ra {x}: {d:+.4}");
        }
        ra *= 10.0;
    }
    // Below Ra = 1e-4 (a 25 µm hot wire, not the 0.51 mm SMA wire) the
    // 0.36 floor takes Churchill–Chu above Morgan: +21 % at 1e-5.
    let d = deviation(convection::natural_nusselt(1e-5, AIR_PRANDTL), morgan(1e-5));
    assert!((0.15..0.25).contains(&d), "{d}");
}

#[test]
fn natural_convection_tends_to_0_36_and_is_even_and_continuous_in_delta_t() {
    assert!((convection::natural_nusselt(0.0, AIR_PRANDTL) - 0.36).abs() < 1e-15);
    let p = Parameters::table1();
    let (d, t_inf) = (p.wire_diameter, p.ambient_temperature);
    // Even in ΔT up to the film temperature's share, and continuous at 0.
    for dt in [1e-9, 1e-4, 1e-3, 0.1, 1.0, 10.0] {
        let hot = convection::coefficient(d, t_inf + dt, t_inf, 0.0);
        let cold = convection::coefficient(d, t_inf - dt, t_inf, 0.0);
        // They differ only through the film temperature, T∞ ± ΔT/2.
        assert!((hot / cold - 1.0).abs() < 5e-3 * dt, "{dt}: {hot} {cold}");
    }
    let at_zero = convection::coefficient(d, t_inf, t_inf, 0.0);
    // At ΔT = 0 the regularized Ra (δ = 1 mK) is 1.2e-5: Nu 0.42, not 0.36.
    let nu_zero = convection::nusselt(d, t_inf, t_inf, 0.0);
    assert!((0.41..0.43).contains(&nu_zero), "{nu_zero}");
    let just_above = convection::coefficient(d, t_inf + 1e-9, t_inf, 0.0);
    assert!((just_above / at_zero - 1.0).abs() < 1e-9);
}

#[test]
fn the_heat_flux_has_a_bounded_jacobian_through_delta_t_zero() {
    // q = h(T) (T − T∞): the Newton iteration needs ∂q/∂T = h + ΔT ∂h/∂T.
    // Without the δ = 1 mK regularization ∂h/∂T ∝ |ΔT|^(−5/6) is unbounded
    // at 0; with it, both derivatives are bounded and continuous.
    let p = Parameters::table1();
    let (d, t_inf) = (p.wire_diameter, p.ambient_temperature);
    let h = |t: f64| convection::coefficient(d, t, t_inf, 0.0);
    let q = |t: f64| h(t) * (t - t_inf);
    let step = 1e-6;
    let (mut max_dh, mut max_excess, mut min_excess) = (0.0_f64, 0.0_f64, f64::MAX);
    let (mut previous, mut max_jump) = (f64::NAN, 0.0_f64);
    for k in -2000..=2000 {
        let t = t_inf + 1e-5 * f64::from(k);
        let dh = (h(t + step) - h(t - step)) / (2.0 * step);
        let dq = (q(t + step) - q(t - step)) / (2.0 * step);
        max_dh = max_dh.max(dh.abs());
        // ∂q/∂T − h = ΔT ∂h/∂T ≥ 0: h grows with |ΔT|.
        max_excess = max_excess.max(dq - h(t));
        min_excess = min_excess.min(dq - h(t));
        if k > -2000 {
            max_jump = max_jump.max((dq - previous).abs());
        }
        previous = dq;
    }
    println!(
        "d = {d} m, |dT| <= 20 mK: h from {:.2} to {:.2} W/(m2 K), max |dh/dT| = \
         {max_dh:.0} W/(m2 K2), dq/dT - h in [{min_excess:.3}, {max_excess:.3}] W/(m2 K), \
         largest change of dq/dT per 10 uK {max_jump:.4}",
        h(t_inf),
        h(t_inf + 0.02)
    );
    assert!(max_dh < 1e3, "{max_dh}");
    // The excess is the law's own ΔT ∂h/∂T = (k/D)(0.6 + x) x / 3 with
    // x = 0.387 Ra^(1/6)/[…]^(8/27): 0.94 W/(m²·K) at 20 mK, 0 at ΔT = 0.
    assert!(
        min_excess > -1e-6 && max_excess < 1.5,
        "{min_excess} {max_excess}"
    );
    // No jump: ∂²q/∂T² ≈ 2 ∂h/∂T stays bounded through 0 (unregularized it
    // grows like |ΔT|^(−5/6)).
    assert!(max_jump < 0.02, "{max_jump}");
}

// --- mixed convection -------------------------------------------------------

#[test]
fn mixed_convection_is_natural_at_rest_and_forced_in_a_fast_stream() {
    let p = Parameters::table1();
    let (d, t_inf) = (p.wire_diameter, p.ambient_temperature);
    let t = t_inf + 65.0;
    let air = AirProperties::at(convection::film_temperature(t, t_inf));
    let natural =
        convection::natural_nusselt(convection::rayleigh(d, t - t_inf, &air), air.prandtl);
    assert_eq!(convection::nusselt(d, t, t_inf, 0.0), natural);
    // 20 m/s (Re ≈ 550): forced alone to 0.1 %.
    let re = convection::reynolds(d, 20.0, &air);
    let forced = convection::cross_flow_nusselt(re, air.prandtl);
    assert!(deviation(convection::nusselt(d, t, t_inf, 20.0), forced).abs() < 1e-3);
    // Monotone in the speed, either direction of the stream.
    let mut previous = 0.0;
    for k in 0..=100 {
        let v = 0.05 * f64::from(k);
        let nu = convection::nusselt(d, t, t_inf, v);
        assert!(nu > previous || k == 0);
        assert_eq!(nu, convection::nusselt(d, t, t_inf, -v));
        previous = nu;
    }
    // Between the larger term and 2^(1/4) times it.
    for (f, n) in [(0.0, 0.8), (0.5, 0.8), (0.8, 0.8), (3.0, 0.8), (50.0, 0.4)] {
        let mixed = convection::mixed_nusselt(f, n);
        let larger: f64 = f64::max(f, n);
        assert!(mixed >= larger && mixed <= 2f64.powf(0.25) * larger * (1.0 + 1e-15));
    }
}

// --- the paper's wire ---------------------------------------------------------

#[test]
fn thin_wire_table_and_the_papers_fixed_coefficient() {
    let p = Parameters::table1();
    let (d, t_inf) = (p.wire_diameter, p.ambient_temperature);
    let velocities = [0.0, 0.5, 1.0, 2.0, 5.0];
    let rises = [10.0, 25.0, 50.0, 65.0, 100.0];
    println!(
        "h (W/(m2 K)) of a {:.2} mm wire in air at {t_inf} K:",
        d * 1e3
    );
    println!(
        "  dT/K \\ V  {:>7} {:>7} {:>7} {:>7} {:>7} m/s",
        0.0, 0.5, 1.0, 2.0, 5.0
    );
    for dt in rises {
        let row = velocities.map(|v| convection::coefficient(d, t_inf + dt, t_inf, v));
        println!(
            "  {dt:9.0}  {:7.1} {:7.1} {:7.1} {:7.1} {:7.1}",
            row[0], row[1], row[2], row[3], row[4]
        );
        for w in row.windows(2) {
            assert!(w[0] > 0.0 && w[1] > w[0], "dT {dt}: {row:?}");
        }
        // In a stream (Re ≈ 30–150 at 1–5 m/s; Collis & Williams: free
        // convection matters only for Re below Gr^(1/3) ≈ 1 here) each
        // entry is within the claimed 20 % of Hilpert's measured forced
        // convection at the same film properties.
        let air = AirProperties::at(convection::film_temperature(t_inf + dt, t_inf));
        for (k, &v) in velocities.iter().enumerate().skip(2) {
            let re = convection::reynolds(d, v, &air);
            let measured = hilpert(re, air.prandtl) * air.thermal_conductivity / d;
            let dev = deviation(row[k], measured);
            assert!(dev.abs() < CLAIMED, "dT {dt}, {v} m/s: {dev:+.3}");
        }
    }
    let natural: Vec<f64> = rises
        .iter()
        .map(|dt| convection::coefficient(d, t_inf + dt, t_inf, 0.0))
        .collect();
    assert!(natural.windows(2).all(|w| w[1] > w[0]));

    // The paper's experiment: peaks of 89–94 °C from 25 °C, ΔT ≈ 65 K.
    let t_peak = t_inf + 65.0;
    let h_natural = convection::coefficient(d, t_peak, t_inf, 0.0);
    let ratio = h_natural / p.convection_coefficient;
    let air = AirProperties::at(convection::film_temperature(t_peak, t_inf));
    let ra = convection::rayleigh(d, 65.0, &air);
    let h_morgan = morgan(ra) * air.thermal_conductivity / d;
    let h_radiation = convection::radiation_coefficient(0.5, t_peak, t_inf);
    let draft = speed_for(p.convection_coefficient, d, t_peak, t_inf);
    println!(
        "at rest, dT = 65 K (Ra = {ra:.2}): h = {h_natural:.1} W/(m2 K) (Churchill-Chu), \
         {h_morgan:.1} (Morgan), = {ratio:.2} x Table 1's h_T = {}; radiation at \
         emissivity 0.5 adds {h_radiation:.1}; h_T is reached at {draft:.3} m/s",
        p.convection_coefficient
    );
    // Of the order of h_T: between half and all of it.
    assert!((0.5..1.0).contains(&ratio), "{ratio}");
}

/// The cross-flow speed (m/s) at which h reaches `target`, by bisection.
fn speed_for(target: f64, d: f64, t: f64, t_inf: f64) -> f64 {
    let (mut low, mut high) = (0.0, 10.0);
    for _ in 0..60 {
        let mid = 0.5 * (low + high);
        if convection::coefficient(d, t, t_inf, mid) < target {
            low = mid;
        } else {
            high = mid;
        }
    }
    low
}

// --- numerical hygiene --------------------------------------------------------

#[test]
fn non_finite_or_unphysical_inputs_give_nan_and_finite_ones_a_finite_h() {
    let good = [5.1e-4, 360.0, 298.15, 1.0];
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for k in 0..4 {
            let mut x = good;
            x[k] = bad;
            assert!(
                convection::coefficient(x[0], x[1], x[2], x[3]).is_nan(),
                "{x:?}"
            );
            assert!(
                convection::nusselt(x[0], x[1], x[2], x[3]).is_nan(),
                "{x:?}"
            );
        }
    }
    for k in 0..3 {
        for bad in [0.0, -1.0] {
            let mut x = good;
            x[k] = bad;
            assert!(
                convection::coefficient(x[0], x[1], x[2], x[3]).is_nan(),
                "{x:?}"
            );
        }
    }
    // The FMU's ranges: D 1e-6–0.1 m, temperatures 1–1e4 K; any speed.
    for d in [1e-6, 5.1e-4, 0.1] {
        for t_wire in [1.0, 300.0, 1e4] {
            for t_inf in [1.0, 300.0, 1e4] {
                for v in [-1e3, 0.0, 1e-9, 1.0, 1e3] {
                    let h = convection::coefficient(d, t_wire, t_inf, v);
                    assert!(h > 0.0 && h.is_finite(), "{d} {t_wire} {t_inf} {v}: {h}");
                }
            }
        }
    }
}

// --- optional corrections -----------------------------------------------------

#[test]
fn yaw_and_radiation_corrections() {
    use std::f64::consts::FRAC_PI_2;
    let u = 2.0;
    assert_eq!(convection::yawed_cross_velocity(u, 0.0, 0.2), u);
    assert_eq!(convection::yawed_cross_velocity(-u, 0.0, 0.0), u);
    for yaw in [0.3_f64, 0.7, 1.2] {
        // Independence principle: the normal component alone.
        let independent = convection::yawed_cross_velocity(u, yaw, 0.0);
        assert!((independent - u * yaw.cos()).abs() < 1e-15);
        assert!(convection::yawed_cross_velocity(u, yaw, 0.2) > independent);
    }
    assert!((convection::yawed_cross_velocity(u, FRAC_PI_2, 0.2) - 0.2 * u).abs() < 1e-15);

    // h_r (T_w − T_s) = ε σ (T_w⁴ − T_s⁴) exactly; 4 ε σ T³ at equal T.
    let sigma = convection::STEFAN_BOLTZMANN;
    for (e, tw, ts) in [
        (0.3, 363.15, 298.15),
        (0.6, 500.0, 250.0),
        (1.0, 298.15, 350.0),
    ] {
        let h = convection::radiation_coefficient(e, tw, ts);
        let exact = e * sigma * (tw.powi(4) - ts.powi(4));
        assert!((h * (tw - ts) / exact - 1.0).abs() < 1e-12);
    }
    let t: f64 = 300.0;
    let linear = convection::radiation_coefficient(0.5, t, t);
    assert!((linear / (4.0 * 0.5 * sigma * t.powi(3)) - 1.0).abs() < 1e-15);
}
