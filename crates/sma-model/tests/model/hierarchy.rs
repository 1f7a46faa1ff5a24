//! The bipennate mechanics and its N-level generalisation (eqs 7–13).

use sma_model::bipennate::Bipennate;
use sma_model::params::{Level, Parameters};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Eq (10) as printed, with the stroke taken positive in contraction, and
/// eq (11): a fixed point in (Δx, ε) solved here by plain iteration.
fn eq10_eq11(p: &Parameters, sigma: f64, e: f64) -> (f64, f64) {
    let (n, a, l0) = (f64::from(p.branches), p.wire_area(), p.wire_length);
    let (s, c) = p.pennation_angle.sin_cos();
    let kx0 = p.spring_stiffness * p.spring_predisplacement;
    let mut eps = 0.0;
    let mut dx = 0.0;
    for _ in 0..200 {
        dx = -l0 * (1.0 - eps) * (n * sigma * a * c - kx0)
            / (n * a * (sigma * s * s - e * (1.0 - eps) * c * c));
        eps = (l0 - (l0 * l0 + dx * dx - 2.0 * l0 * dx * c).sqrt()) / l0;
    }
    (dx, eps)
}

#[test]
fn one_level_closure_is_eqs_10_and_11() {
    let p = Parameters::table1();
    let geo = Bipennate::new(&p);
    for (sigma, e) in [(60e6, 30e9), (104e6, 32e9), (200e6, 60e9)] {
        let c = geo.close(sigma, e, 0.0).unwrap();
        let (dx, eps) = eq10_eq11(&p, sigma, e);
        assert!(rel(c.stroke, dx) < 1e-12, "{} vs {dx}", c.stroke);
        assert!(rel(c.strain, eps) < 1e-10, "{} vs {eps}", c.strain);
    }
}

#[test]
fn at_the_preload_stress_there_is_no_stroke_and_no_force() {
    let p = Parameters::table1();
    let geo = Bipennate::new(&p);
    let c = geo.close(p.initial_stress(), 28e9, 0.0).unwrap();
    assert!(c.stroke.abs() < 1e-18 && c.strain.abs() < 1e-15);
    assert!(geo.muscle_force(p.initial_stress(), 0.0).abs() < 1e-10);
}

#[test]
fn the_closures_strain_follows_the_kinematics_of_eqs_12_and_13() {
    for levels in 1..=3 {
        let mut p = Parameters::table1();
        p.hierarchy_levels = levels;
        let geo = Bipennate::new(&p);
        let c = geo.close(1.5 * p.initial_stress(), 30e9, 0.0).unwrap();
        // Along a stress change, dε = (kinematic strain rate per unit stroke rate) dΔx.
        let along = geo.strain_rate(c.stroke, c.d_stroke[0]);
        assert!(rel(c.d_strain_d_stress, along) < 1e-9, "N = {levels}");
        // And against a central difference of the closure itself.
        let h = 1e3;
        let up = geo.close(1.5 * p.initial_stress() + h, 30e9, 0.0).unwrap();
        let dn = geo.close(1.5 * p.initial_stress() - h, 30e9, 0.0).unwrap();
        let fd = (up.strain - dn.strain) / (2.0 * h);
        assert!(rel(c.d_strain_d_stress, fd) < 1e-6, "N = {levels}");
        let fd_x = (up.stroke - dn.stroke) / (2.0 * h);
        assert!(rel(c.d_stroke[0], fd_x) < 1e-6, "N = {levels}");
    }
}

#[test]
fn eq_7_multiplies_one_fibre_force_by_the_geometric_factor() {
    let mut p = Parameters::table1();
    p.hierarchy_levels = 3;
    p.levels[0] = Level {
        branches: 2,
        pennation_angle: 0.5,
        branch_length: 0.05,
    };
    p.levels[1] = Level {
        branches: 3,
        pennation_angle: 0.3,
        branch_length: 0.04,
    };
    let geo = Bipennate::new(&p);
    let sigma = 80e6;
    let ff = sigma * p.wire_area();
    let factor = 12.0 * p.pennation_angle.cos() * 2.0 * 0.5f64.cos() * 3.0 * 0.3f64.cos();
    let expected = ff * factor - p.spring_stiffness * p.spring_predisplacement;
    assert!(rel(geo.muscle_force(sigma, 0.0), expected) < 1e-12);
    assert_eq!(p.wire_count(), 72.0);
    assert!(rel(p.total_wire_length(), 72.0 * p.wire_length) < 1e-15);
}

#[test]
fn more_levels_of_the_same_wire_stiffen_the_actuator() {
    // Same level-1 wire, more levels: the top arm moves less per unit stress.
    let mut last = f64::INFINITY;
    for levels in 1..=5 {
        let mut p = Parameters::table1();
        p.hierarchy_levels = levels;
        let geo = Bipennate::new(&p);
        let c = geo.close(p.initial_stress() * 2.0, 30e9, 0.0).unwrap();
        assert!(
            c.stroke > 0.0 && c.stroke < last,
            "N = {levels}: {}",
            c.stroke
        );
        last = c.stroke;
    }
}

#[test]
fn bad_levels_are_rejected_by_name() {
    let mut p = Parameters::table1();
    p.hierarchy_levels = 6;
    assert_eq!(p.validated().unwrap_err().name, "hierarchy_levels");
    let mut p = Parameters::table1();
    p.hierarchy_levels = 2;
    p.levels[0].branches = 0;
    assert_eq!(p.validated().unwrap_err().name, "level[2].branches");
    let mut p = Parameters::table1();
    p.set("hierarchy_levels", 3.0).unwrap();
    p.set("level[3].pennation_angle", 2.0).unwrap();
    assert_eq!(p.validated().unwrap_err().name, "level[3].pennation_angle");
}
