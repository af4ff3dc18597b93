//! Tour constructions: the Constricting Insertion Heuristic (Algorithm 4.3), Nearest Neighbour, file order
//! and the convex-hull start tour.

use super::Counts;
use crate::budget::Budget;
use crate::geometry::Point;
use crate::tpp::rba::{mrba_dirty, Undo};
use crate::tpp::{mrba, Constrict, RbaSettings, Tour};
use rand::Rng;

/// Settings of the Constricting Insertion Heuristic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CihSettings {
    /// mRBA after each insertion and at the end (ε, μ of Algorithm 4.3, lines 5 and 24).
    pub rba: RbaSettings,
    /// mRBA of the trial insertions (line 15); a coarser ε here is the speed-up of Section 7.1.4.
    pub trial: RbaSettings,
    /// Pick the next region at random instead of the one nearest to the tour (Section 7.1.4, speed-up 1).
    pub random_pick: bool,
}

/// Indices of the points on the border of the convex hull, counter-clockwise (Andrew's monotone chain).
///
/// 3-D points are projected on the plane of their two largest principal axes. Collinear border points are
/// left out; when all points are collinear the two extremes are returned.
pub fn convex_hull_order(points: &[Point]) -> Vec<usize> {
    let n = points.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let xy = project_2d(points);
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| {
        xy[a]
            .partial_cmp(&xy[b])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    idx.dedup_by(|a, b| xy[*a] == xy[*b]);
    if idx.len() <= 2 {
        return idx;
    }
    let cross = |o: usize, a: usize, b: usize| {
        (xy[a].0 - xy[o].0) * (xy[b].1 - xy[o].1) - (xy[a].1 - xy[o].1) * (xy[b].0 - xy[o].0)
    };
    let mut hull: Vec<usize> = Vec::with_capacity(2 * idx.len());
    for &p in &idx {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    let lower = hull.len() + 1;
    for &p in idx.iter().rev().skip(1) {
        while hull.len() >= lower && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop();
    if hull.len() < 2 {
        return vec![idx[0], idx[idx.len() - 1]];
    }
    hull
}

/// 2-D coordinates of the points: (x, y) when they are planar in z, otherwise the principal plane.
fn project_2d(points: &[Point]) -> Vec<(f64, f64)> {
    let planar = points
        .iter()
        .all(|p| (p.z - points[0].z).abs() <= 1e-12 * (1.0 + p.amax()));
    if planar {
        return points.iter().map(|p| (p.x, p.y)).collect();
    }
    let n = points.len() as f64;
    let mean: Point = points.iter().sum::<Point>() / n;
    let mut cov = nalgebra::Matrix3::<f64>::zeros();
    for p in points {
        let d = p - mean;
        cov += d * d.transpose();
    }
    let eig = nalgebra::SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| {
        eig.eigenvalues[b]
            .partial_cmp(&eig.eigenvalues[a])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let (u, v) = (
        eig.eigenvectors.column(order[0]).into_owned(),
        eig.eigenvectors.column(order[1]).into_owned(),
    );
    points
        .iter()
        .map(|p| ((p - mean).dot(&u), (p - mean).dot(&v)))
        .collect()
}

/// Nearest Neighbour on the start positions, from region 0.
pub fn nearest_neighbour_order<C: Constrict>(step: &C) -> Vec<usize> {
    nearest_neighbour_order_within(step, &Budget::unlimited())
}

/// [`nearest_neighbour_order`] (O(n²)) stopped by `budget`: once it is spent, the regions left follow in
/// Hilbert-curve order.
pub fn nearest_neighbour_order_within<C: Constrict>(step: &C, budget: &Budget) -> Vec<usize> {
    let n = step.len();
    if n == 0 {
        return Vec::new();
    }
    let pos: Vec<Point> = (0..n).map(|r| step.position(&step.start(r))).collect();
    let mut left: Vec<usize> = (1..n).collect();
    let mut order = vec![0];
    while !left.is_empty() {
        if left.len() % 64 == 0 && budget.expired() {
            let rest: Vec<Point> = left.iter().map(|&r| pos[r]).collect();
            order.extend(
                super::spacefill::hilbert_order(&rest)
                    .into_iter()
                    .map(|k| left[k]),
            );
            break;
        }
        let last = pos[*order.last().unwrap()];
        let (k, _) = left
            .iter()
            .enumerate()
            .map(|(k, &r)| (k, (pos[r] - last).norm_squared()))
            .fold(
                (0, f64::INFINITY),
                |best, c| if c.1 < best.1 { c } else { best },
            );
        order.push(left.swap_remove(k));
    }
    order
}

/// The Constricting Insertion Heuristic (Algorithm 4.3).
///
/// S1: convex-hull border of the start positions; S2: the remaining region whose start position is nearest
/// to a point of the tour (or a random one); S3: every insertion position is tried with mRBA and the
/// shortest result is kept, then mRBA runs on the new tour. Trial insertions constrict only what the new point
/// disturbs and are then reverted exactly (see [`crate::tpp::rba`]).
pub fn cih<C: Constrict, G: Rng>(
    step: &C,
    s: &CihSettings,
    rng: &mut G,
    budget: &Budget,
    counts: &mut Counts,
) -> Tour<C::Place> {
    let n = step.len();
    let starts: Vec<C::Place> = (0..n).map(|r| step.start(r)).collect();
    let pos: Vec<Point> = starts.iter().map(|p| step.position(p)).collect();
    let hull = convex_hull_order(&pos);
    let mut in_tour = vec![false; n];
    for &h in &hull {
        in_tour[h] = true;
    }
    let mut tour = Tour {
        order: hull.clone(),
        places: hull.iter().map(|&r| starts[r].clone()).collect(),
    };
    let mut rest: Vec<usize> = (0..n).filter(|&r| !in_tour[r]).collect();
    if rest.is_empty() {
        counts.add(&mrba(step, &mut tour, &s.rba));
        return tour;
    }
    // Distance of every remaining region's start position to the nearest tour point (S2).
    let mut undo: Undo<C::Place> = Vec::new();
    let mut dirty: Vec<bool> = Vec::new();
    while !rest.is_empty() {
        if budget.expired() && rest.len() * (tour.len() + rest.len() / 2) > CHEAP_WORK {
            // Out of time with too much left for cheap insertion: the Hilbert-curve tour of all regions.
            tour = Tour {
                order: super::spacefill::hilbert_order(&pos),
                places: Vec::new(),
            };
            tour.places = tour.order.iter().map(|&r| starts[r].clone()).collect();
            break;
        }
        if budget.expired() {
            // Out of time: append the rest greedily so the tour stays complete.
            for &r in &rest {
                let p = starts[r].clone();
                let pos_best = best_cheap_position(step, &tour, &p);
                tour.insert(pos_best, r, p);
            }
            break;
        }
        let k = if s.random_pick {
            rng.random_range(0..rest.len())
        } else {
            let mut best = (0, f64::INFINITY);
            for (k, &r) in rest.iter().enumerate() {
                for t in &tour.places {
                    let d = (pos[r] - step.position(t)).norm_squared();
                    if d < best.1 {
                        best = (k, d);
                    }
                }
            }
            best.0
        };
        let r = rest.swap_remove(k);
        let m = tour.len();
        let mut best = (0usize, f64::INFINITY);
        for i in 0..m {
            // Insert after position i (at position i + 1).
            let (prev, next) = (&tour.places[i], &tour.places[(i + 1) % m]);
            let added =
                step.cost(prev, &starts[r]) + step.cost(&starts[r], next) - step.cost(prev, next);
            tour.insert(i + 1, r, starts[r].clone());
            dirty.clear();
            dirty.resize(m + 1, false);
            dirty[i] = true;
            dirty[i + 1] = true;
            dirty[(i + 2) % (m + 1)] = true;
            undo.clear();
            let res = mrba_dirty(step, &mut tour, &s.trial, &mut dirty, Some(&mut undo));
            counts.constrictions += res.constrictions;
            let delta = added - res.cost;
            if delta < best.1 {
                best = (i + 1, delta);
            }
            for (p, old) in undo.drain(..).rev() {
                tour.places[p] = old;
            }
            tour.remove(i + 1);
        }
        tour.insert(best.0, r, starts[r].clone());
        let m = tour.len();
        dirty.clear();
        dirty.resize(m, false);
        for d in [best.0 + m - 1, best.0, best.0 + 1] {
            dirty[d % m] = true;
        }
        let res = mrba_dirty(step, &mut tour, &s.rba, &mut dirty, None);
        counts.constrictions += res.constrictions;
        counts.rba_sweeps += res.sweeps;
    }
    counts.add(&mrba(step, &mut tour, &super::expiring(s.rba, budget)));
    tour
}

/// Cheap insertions (remaining regions × tour positions) CIH still does when its budget runs out; beyond
/// it the Hilbert-curve tour replaces the partial one (10⁵ regions would otherwise take minutes).
const CHEAP_WORK: usize = 20_000_000;

/// The position (insert before) with the least added cost for `p`, without constriction.
fn best_cheap_position<C: Constrict>(step: &C, tour: &Tour<C::Place>, p: &C::Place) -> usize {
    let m = tour.len();
    if m < 2 {
        return m;
    }
    let mut best = (m, f64::INFINITY);
    for i in 0..m {
        let (a, b) = (&tour.places[i], &tour.places[(i + 1) % m]);
        let d = step.cost(a, p) + step.cost(p, b) - step.cost(a, b);
        if d < best.1 {
            best = (i + 1, d);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_square_with_centre() {
        let pts: Vec<Point> = [
            (0., 0.),
            (1., 0.),
            (1., 1.),
            (0., 1.),
            (0.5, 0.5),
            (0.5, 0.0),
        ]
        .iter()
        .map(|&(x, y)| Point::new(x, y, 0.0))
        .collect();
        let h = convex_hull_order(&pts);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&4) && !h.contains(&5));
    }

    #[test]
    fn hull_of_collinear_points_is_the_two_extremes() {
        let pts: Vec<Point> = (0..5)
            .map(|i| Point::new(i as f64, 2.0 * i as f64, 0.0))
            .collect();
        let mut h = convex_hull_order(&pts);
        h.sort();
        assert_eq!(h, vec![0, 4]);
    }
}
