//! The independent feasibility check of a TSPN tour: the order is a permutation, every point lies in its
//! region (within [`crate::geometry::FEASIBILITY_RTOL`], relative), and the length is the recomputed one.

use crate::geometry::{closed_length, feasibility_tolerance, Point, Region};

/// Checks a tour; returns a description of the first violation.
pub fn verify_tour<R: Region>(
    regions: &[R],
    order: &[usize],
    points: &[Point],
    length: f64,
) -> Result<(), String> {
    let n = regions.len();
    if order.len() != n {
        return Err(format!(
            "order has {} entries for {} regions",
            order.len(),
            n
        ));
    }
    if points.len() != n {
        return Err(format!("{} points for {} regions", points.len(), n));
    }
    let mut seen = vec![false; n];
    for &r in order {
        if r >= n || seen[r] {
            return Err(format!("order is not a permutation (region {r})"));
        }
        seen[r] = true;
    }
    for (i, (&r, p)) in order.iter().zip(points).enumerate() {
        let tol = feasibility_tolerance(p);
        let d = regions[r].distance(p);
        if d.is_nan() || d > tol {
            return Err(format!(
                "point {i} ({p:?}) is {d:e} outside region {r} (tolerance {tol:e})"
            ));
        }
    }
    let l = closed_length(points);
    let diff = (l - length).abs();
    if diff.is_nan() || diff > 1e-9 * l.max(1.0) {
        return Err(format!(
            "reported length {length} differs from recomputed {l}"
        ));
    }
    Ok(())
}
