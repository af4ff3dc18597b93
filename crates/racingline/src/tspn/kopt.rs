//! Classic tour improvement on fixed placements — 2-Opt and 3-Opt (the two reconnections of Figure 4.2) —
//! and their alternation with mRBA, "2-Impr." and "3-Impr." (Section 7.1.1).
//!
//! Edge costs are assumed symmetric here (reversing a segment keeps its internal cost).

use super::Counts;
use crate::budget::Budget;
use crate::tpp::{mrba, Constrict, RbaSettings, Tour};

fn reverse<P>(tour: &mut Tour<P>, from: usize, to: usize) {
    tour.order[from..to].reverse();
    tour.places[from..to].reverse();
}

/// 2-Opt with first improvement until no improving exchange remains. Returns the number of exchanges.
pub fn two_opt<C: Constrict>(step: &C, tour: &mut Tour<C::Place>, budget: &Budget) -> usize {
    let n = tour.len();
    if n < 4 {
        return 0;
    }
    let mut moves = 0;
    let mut improved = true;
    while improved && !budget.expired() {
        improved = false;
        for i in 0..n - 2 {
            for j in i + 2..n {
                if i == 0 && j == n - 1 {
                    continue;
                }
                let p = &tour.places;
                let (a, b, c, d) = (&p[i], &p[i + 1], &p[j], &p[(j + 1) % n]);
                let gain = step.cost(a, b) + step.cost(c, d) - step.cost(a, c) - step.cost(b, d);
                if gain > 1e-12 * (1.0 + step.cost(a, b)) {
                    reverse(tour, i + 1, j + 1);
                    moves += 1;
                    improved = true;
                }
            }
        }
    }
    moves
}

/// 3-Opt with the two reconnections of Figure 4.2 (segment exchange, and exchange with the first segment
/// reversed), first improvement, until no improving exchange remains. Returns the number of exchanges.
pub fn three_opt<C: Constrict>(step: &C, tour: &mut Tour<C::Place>, budget: &Budget) -> usize {
    let n = tour.len();
    if n < 4 {
        return 0;
    }
    let mut moves = 0;
    let mut improved = true;
    while improved && !budget.expired() {
        improved = false;
        'scan: for i in 1..n - 1 {
            for j in i + 1..n {
                for k in j + 1..=n {
                    let p = &tour.places;
                    // Removed edges: (i-1, i), (j-1, j), (k-1, k mod n).
                    let (a, b) = (&p[i - 1], &p[i]);
                    let (c, d) = (&p[j - 1], &p[j]);
                    let (e, f) = (&p[k - 1], &p[k % n]);
                    let removed = step.cost(a, b) + step.cost(c, d) + step.cost(e, f);
                    // NewTour1: prefix, [j, k), [i, j), tail.
                    let add1 = step.cost(a, d) + step.cost(e, b) + step.cost(c, f);
                    // NewTour2: prefix, [j, k), reversed [i, j), tail.
                    let add2 = step.cost(a, d) + step.cost(e, c) + step.cost(b, f);
                    let tol = 1e-12 * (1.0 + removed);
                    if add1 < removed - tol || add2 < removed - tol {
                        let rev = add2 < add1;
                        let mut order = Vec::with_capacity(n);
                        let mut places = Vec::with_capacity(n);
                        order.extend_from_slice(&tour.order[..i]);
                        places.extend(tour.places[..i].iter().cloned());
                        order.extend_from_slice(&tour.order[j..k]);
                        places.extend(tour.places[j..k].iter().cloned());
                        let seg = i..j;
                        if rev {
                            order.extend(tour.order[seg.clone()].iter().rev());
                            places.extend(tour.places[seg].iter().rev().cloned());
                        } else {
                            order.extend_from_slice(&tour.order[seg.clone()]);
                            places.extend(tour.places[seg].iter().cloned());
                        }
                        order.extend_from_slice(&tour.order[k..]);
                        places.extend(tour.places[k..].iter().cloned());
                        *tour = Tour { order, places };
                        moves += 1;
                        improved = true;
                        if budget.expired() {
                            break 'scan;
                        }
                    }
                }
            }
        }
    }
    moves
}

/// Which k-Opt the alternation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KOpt {
    /// 2-Opt.
    Two,
    /// 3-Opt.
    Three,
}

/// k-Impr.: k-Opt on the current placements alternated with mRBA until neither changes the tour.
pub fn k_impr<C: Constrict>(
    step: &C,
    tour: &mut Tour<C::Place>,
    k: KOpt,
    rba: &RbaSettings,
    budget: &Budget,
    counts: &mut Counts,
) {
    let mut last = tour.cost(step);
    for _ in 0..10_000 {
        let moves = match k {
            KOpt::Two => two_opt(step, tour, budget),
            KOpt::Three => three_opt(step, tour, budget),
        };
        counts.improvements += moves;
        if moves == 0 {
            break;
        }
        counts.add(&mrba(step, tour, rba));
        let now = tour.cost(step);
        if now >= last - rba.eps || budget.expired() {
            break;
        }
        last = now;
    }
}
