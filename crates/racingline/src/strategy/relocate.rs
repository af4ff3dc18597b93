//! `c1+c2`'s closing local search over the order (issue 17 round 7): or-opt moves of one task, evaluated
//! with the robot metric. After the Nested RBA has converged on CIH's tour, every move of one entry to
//! another gap of the tour is screened and the cheapest screens are constricted in full, as CIH's trial
//! insertions are (`strategy/insertion.rs`); from the cheapest trial, when every entry it changed passes
//! full tracking, the Nested RBA runs to convergence, and its result is kept when it is below the tour's.
//! Repeated for at most [`ROUNDS`] rounds, while a round gains.
//!
//! Why (benchmarks/strategies/README.md): CIH fixes each task's position when it inserts it, with the
//! configurations of a partial tour; on the plastic cover (time) the order it builds differs from
//! C1→C2's in one task, and on C1→C2's order the same entries end 3 % lower.

use super::insertion::{adopt, screen_all, settle_best, SWEEP_GAIN, TRIAL_SETTLED};
use super::step::NestedStep;
use super::TRIAL_MU;
use crate::budget::Budget;
use crate::nested::{nested_rba, NestedCounts, NestedResult, Problem};
use crate::task::EntryPoint;
use crate::tpp::{RbaSettings, Tour};
use std::sync::atomic::AtomicBool;

/// Rounds of moves at most (each: screens of every move, some in full ([`SETTLED_ALL`]), one Nested RBA).
pub(super) const ROUNDS: usize = 3;

/// A round with at most this many moves constricts every one in full; a larger round the
/// [`super::insertion::TRIAL_SETTLED`] cheapest by their screen. Measured: the plastic cover's kept move
/// (24 moves) ranks below the sixth screen (6 settled: 1.345 rad and 1.841 s; all: 1.201 rad and 1.775 s);
/// on the dashboard casing (195 moves) settling 24 instead of 6 cost 7.0·10⁶ more Stage 3 evaluations
/// (+45 %, C-space) and kept no move.
pub(super) const SETTLED_ALL: usize = 24;

/// What the local search did.
#[derive(Debug, Default)]
pub(super) struct Relocated {
    /// The Nested RBA's cost history of every kept move (each starts below the cost before it).
    pub(super) history: Vec<f64>,
    /// The work of those Nested RBA runs (the screens and trials are counted by the step).
    pub(super) counts: NestedCounts,
}

/// The or-opt local search on the Nested RBA's result `res`; `polish` gives the problem for each new
/// Nested RBA (the time left of `budget`); interruptible through `stop`.
pub(super) fn relocate<'p>(
    step: &NestedStep<'_>,
    polish: impl Fn() -> Problem<'p>,
    mut res: NestedResult,
    budget: &Budget<'_>,
    stop: Option<&AtomicBool>,
) -> (NestedResult, Relocated) {
    let mut done = Relocated::default();
    let rba = RbaSettings::new(SWEEP_GAIN, TRIAL_MU);
    let rounds = ROUNDS;
    for _ in 0..rounds {
        let n = res.entries.len();
        if n < 4 || budget.expired() || !res.cost.is_finite() {
            break;
        }
        let tour = Tour {
            order: res.entries.iter().map(|e| e.task).collect(),
            places: res.entries.clone(),
        };
        let trials = screen_all(step, moves(&tour));
        let all = SETTLED_ALL;
        let keep = match trials.len() {
            m if m <= all => m,
            _ => TRIAL_SETTLED,
        };
        let (_, best) = settle_best(step, trials, keep, &rba);
        // The trial is constricted at the trial accuracies only, the tour to convergence: the Nested RBA
        // decides (measured on the dashboard casing: no trial beat the converged tour by itself).
        let Some(t) = best else {
            break;
        };
        if !adopt(step, &tour, &t.tour) {
            break;
        }
        let problem = polish();
        let next = nested_rba(&problem, &t.tour.places, stop);
        done.counts.add(&next.counts);
        if !(next.cost < res.cost && next.history[0] <= res.cost) {
            break;
        }
        done.history.extend_from_slice(&next.history);
        res = next;
    }
    (res, done)
}

/// Every tour that moves one entry of `tour` to another gap, with the moved entry's position.
fn moves(tour: &Tour<EntryPoint>) -> impl Iterator<Item = (usize, Tour<EntryPoint>)> + '_ {
    let n = tour.len();
    (0..n).flat_map(move |p| {
        // Gap q of the tour without p lies before its element q; gap p % (n - 1) is p's own.
        (0..n - 1).filter(move |&q| q != p % (n - 1)).map(move |q| {
            let mut t = tour.clone();
            let (r, e) = t.remove(p);
            t.insert(q, r, e);
            (q, t)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::Dir;

    /// Whether `a` is `b` read from another start (the same closed tour).
    fn same_cycle(a: &[usize], b: &[usize]) -> bool {
        (0..b.len()).any(|s| (0..b.len()).all(|i| a[i] == b[(s + i) % b.len()]))
    }

    #[test]
    fn the_moves_are_every_other_gap_of_every_entry_and_never_the_tour_itself() {
        let n = 6;
        let tour = Tour {
            order: (0..n).collect::<Vec<_>>(),
            places: (0..n)
                .map(|t| EntryPoint::new(t, 0.0, [0.0; 3], [0.0; 3], Dir::Ccw))
                .collect(),
        };
        let all: Vec<(usize, Tour<EntryPoint>)> = moves(&tour).collect();
        assert_eq!(all.len(), n * (n - 2));
        for (q, t) in &all {
            let mut sorted = t.order.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, tour.order, "a permutation");
            assert_eq!(t.places[*q].task, t.order[*q], "places follow the order");
            assert!(
                !same_cycle(&t.order, &tour.order),
                "{:?} is the tour",
                t.order
            );
        }
        // Distinct cycles but for the swaps of two neighbours, which two moves give (n of them).
        let mut distinct: Vec<&Vec<usize>> = vec![];
        for (_, t) in &all {
            if !distinct.iter().any(|d| same_cycle(d, &t.order)) {
                distinct.push(&t.order);
            }
        }
        assert_eq!(distinct.len(), n * (n - 2) - n);
    }
}
