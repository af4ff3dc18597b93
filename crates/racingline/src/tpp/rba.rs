//! The Rubber-Band Algorithm (Algorithm 4.2 of the dissertation, after Pan et al.) and mRBA.
//!
//! RBA places every point at its region's start point and then sweeps the tour, constricting each point
//! between its two neighbours (line 4), until one sweep shortens the tour by less than `eps`. mRBA is the
//! same from given points (Section 4.4: line 1 of Algorithm 4.2 omitted).
//!
//! Implementation: a sweep visits the points in tour order, as in the pseudo-code, but skips a point whose
//! two neighbours have not moved by more than `mu / 4` since it was last constricted (re-constricting it
//! would return the same point). A constriction is accepted only if it does not lengthen the tour, so RBA
//! never lengthens its input. This makes a trial insertion in CIH cost a few constrictions instead of a
//! sweep over the whole tour.

use super::{Constrict, Tour};

/// Stopping rule of the RBA.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RbaSettings {
    /// Accuracy on the tour length: stop when a sweep shortens the tour by less than `eps` (length unit).
    pub eps: f64,
    /// Placement accuracy of the point constriction (length unit).
    pub mu: f64,
    /// Upper bound on the number of sweeps.
    pub max_sweeps: usize,
}

impl RbaSettings {
    /// Settings with accuracies `eps` and `mu` and at most 10 000 sweeps.
    pub fn new(eps: f64, mu: f64) -> Self {
        RbaSettings {
            eps,
            mu,
            max_sweeps: 10_000,
        }
    }
}

/// What an RBA run did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RbaResult {
    /// Cost of the closed tour at the end ([`mrba`], [`rba`]); the total decrease for [`mrba_dirty`].
    pub cost: f64,
    /// Sweeps performed.
    pub sweeps: usize,
    /// Point constrictions evaluated.
    pub constrictions: usize,
}

/// RBA (Algorithm 4.2): start from the regions' start points in `order` and constrict.
pub fn rba<C: Constrict>(
    step: &C,
    order: Vec<usize>,
    settings: &RbaSettings,
) -> (Tour<C::Place>, RbaResult) {
    let mut tour = Tour::from_order(step, order);
    let res = mrba(step, &mut tour, settings);
    (tour, res)
}

/// mRBA: constrict the points of `tour` in place, all of them considered in the first sweep.
pub fn mrba<C: Constrict>(
    step: &C,
    tour: &mut Tour<C::Place>,
    settings: &RbaSettings,
) -> RbaResult {
    let n = tour.len();
    let mut dirty = vec![true; n];
    let mut res = mrba_dirty(step, tour, settings, &mut dirty, None);
    res.cost = tour.cost(step);
    res
}

/// One undo record of [`mrba_dirty`]: position and the placement it had.
pub type Undo<P> = Vec<(usize, P)>;

/// mRBA that starts with the positions flagged in `dirty` (length = tour length) and records every change
/// into `undo` when given, so a trial can be reverted. Flags are cleared on return. The returned `cost` is
/// the total *decrease* of the tour cost (the tour is not re-measured, so a local run stays local).
pub fn mrba_dirty<C: Constrict>(
    step: &C,
    tour: &mut Tour<C::Place>,
    settings: &RbaSettings,
    dirty: &mut [bool],
    mut undo: Option<&mut Undo<C::Place>>,
) -> RbaResult {
    let n = tour.len();
    let mut res = RbaResult::default();
    if n < 3 {
        dirty.iter_mut().for_each(|d| *d = false);
        return res;
    }
    let move_tol = settings.mu * 0.25;
    let mut next_dirty = vec![false; n];
    let mut any = dirty.iter().any(|&d| d);
    while any && res.sweeps < settings.max_sweeps {
        res.sweeps += 1;
        let mut gain = 0.0;
        for i in 0..n {
            if !dirty[i] {
                continue;
            }
            dirty[i] = false;
            let (ip, inx) = ((i + n - 1) % n, (i + 1) % n);
            let region = tour.order[i];
            let (prev, next, cur) = (&tour.places[ip], &tour.places[inx], &tour.places[i]);
            let cand = step.constrict(region, prev, next, cur, settings.mu);
            res.constrictions += 1;
            let before = step.cost(prev, cur) + step.cost(cur, next);
            let after = step.cost(prev, &cand) + step.cost(&cand, next);
            if after < before {
                let moved = step.moved(&cand, cur);
                gain += before - after;
                let old = std::mem::replace(&mut tour.places[i], cand);
                if let Some(u) = undo.as_deref_mut() {
                    u.push((i, old));
                }
                if moved > move_tol {
                    // Neighbours see a new point: revisit them (later in this sweep or in the next one).
                    if ip > i {
                        dirty[ip] = true;
                    } else {
                        next_dirty[ip] = true;
                    }
                    if inx > i {
                        dirty[inx] = true;
                    } else {
                        next_dirty[inx] = true;
                    }
                }
            }
        }
        res.cost += gain;
        for (d, nd) in dirty.iter_mut().zip(next_dirty.iter_mut()) {
            *d |= std::mem::take(nd);
        }
        any = dirty.iter().any(|&d| d);
        if gain < settings.eps {
            break;
        }
    }
    dirty.iter_mut().for_each(|d| *d = false);
    res
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Disk, Point, Region, Shape};
    use crate::tpp::Euclidean;

    #[test]
    fn rba_on_three_disks_reaches_known_length() {
        // Three unit disks on a line at x = 0, 10, 20: the optimal closed tour goes 1 -> 19 and back: 36.
        let regions: Vec<Shape> = (0..3)
            .map(|i| Shape::Disk(Disk::new(10.0 * i as f64, 0.0, 1.0)))
            .collect();
        let step = Euclidean::new(&regions);
        let (tour, res) = rba(&step, vec![0, 1, 2], &RbaSettings::new(1e-12, 1e-12));
        assert!((res.cost - 36.0).abs() < 1e-6, "{}", res.cost);
        for (r, p) in tour.order.iter().zip(&tour.places) {
            assert!(regions[*r].contains(p, 1e-9));
        }
    }

    #[test]
    fn mrba_never_lengthens() {
        let regions: Vec<Shape> = (0..8)
            .map(|i| {
                Shape::Disk(Disk::new(
                    (i * 7 % 5) as f64 * 3.0,
                    (i * 3 % 7) as f64 * 2.0,
                    0.8,
                ))
            })
            .collect();
        let step = Euclidean::new(&regions);
        let mut tour = Tour::from_order(&step, (0..8).collect());
        let before = tour.cost(&step);
        let res = mrba(&step, &mut tour, &RbaSettings::new(1e-9, 1e-9));
        assert!(res.cost <= before + 1e-12);
        let _ = Point::zeros();
    }
}
