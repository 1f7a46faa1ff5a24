//! The rank correlation and the sampling behind the sweep, on data small
//! enough to check by hand.

use sma_actuator_tools::studies::correlation::{pearson, ranks, spearman};
use sma_actuator_tools::studies::sampling::{unit_points, Design};
use sma_actuator_tools::studies::sweep::{design_points, SweepConfig, FACTORS};

#[test]
fn tied_values_share_the_mean_of_their_ranks() {
    // Sorted: 1.0 (rank 1), 2.0 (rank 2), then three 3.0s on ranks 3, 4, 5.
    assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0, 3.0]), [4.0, 1.0, 4.0, 2.0, 4.0]);
    assert_eq!(ranks(&[]), Vec::<f64>::new());
}

#[test]
fn spearman_of_a_hand_checked_set_with_ties() {
    // x ranks: 1, 2.5, 2.5, 4, 5; y ranks: 1, 2.5, 2.5, 5, 4. Deviations
    // from the mean rank 3: dx = −2, −½, −½, 1, 2 and dy = −2, −½, −½, 2, 1,
    // so Σdx·dy = 8.5 and Σdx² = Σdy² = 9.5: ρ = 8.5 / 9.5 = 17/19.
    let x = [1.0, 2.0, 2.0, 3.0, 4.0];
    let y = [10.0, 20.0, 20.0, 40.0, 30.0];
    let rho = spearman(&x, &y).unwrap();
    assert!((rho - 17.0 / 19.0).abs() < 1e-15, "{rho}");
}

#[test]
fn spearman_sees_only_order() {
    let x = [1.0, 2.0, 3.0, 4.0, 5.0];
    let cubes: Vec<f64> = x.iter().map(|v| v * v * v).collect();
    assert_eq!(spearman(&x, &cubes), Some(1.0));
    let falling: Vec<f64> = x.iter().map(|v| (-v).exp()).collect();
    assert_eq!(spearman(&x, &falling), Some(-1.0));
    // Undefined for a constant side or a single pair.
    assert_eq!(spearman(&x, &[2.0; 5]), None);
    assert_eq!(pearson(&[1.0], &[1.0]), None);
}

#[test]
fn designs_are_reproducible_for_a_seed() {
    let a: Vec<[f64; 4]> = unit_points(Design::Lhs, 100, 42);
    assert_eq!(a, unit_points::<4>(Design::Lhs, 100, 42));
    assert_ne!(a, unit_points::<4>(Design::Lhs, 100, 43));
    let u: Vec<[f64; 4]> = unit_points(Design::Uniform, 100, 42);
    assert!(u.iter().flatten().all(|&v| (0.0..1.0).contains(&v)));
}

#[test]
fn the_design_stays_in_the_papers_ranges_and_hits_every_branch_count() {
    let points = design_points(&SweepConfig::default());
    assert_eq!(points.len(), 2500);
    for (d, f) in FACTORS.iter().enumerate() {
        assert!(
            points.iter().all(|p| p[d] >= f.lo && p[d] <= f.hi),
            "{}",
            f.symbol
        );
    }
    let n = FACTORS.iter().position(|f| f.symbol == "n").unwrap();
    for count in 4..=24 {
        let hits = points.iter().filter(|p| p[n] == f64::from(count)).count();
        // A Latin hypercube gives each of the 21 integers 2500/21 ≈ 119.05
        // whole strata, give or take the two it shares with its neighbours.
        assert!((118..=121).contains(&hits), "n = {count}: {hits}");
    }
}
