//! The Pareto set: the designs no other design beats in every objective.

/// Indices of the points that no other point dominates (every objective
/// at most, one less), all objectives minimised, in their input order.
pub fn front(points: &[Vec<f64>]) -> Vec<usize> {
    (0..points.len())
        .filter(|&i| !points.iter().any(|q| dominates(q, &points[i])))
        .collect()
}

/// Whether `a` dominates `b`.
fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}
