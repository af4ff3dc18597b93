//! The tour construction of `c1+c2`: the Constricting Insertion Heuristic (Algorithm 4.3) whose
//! constricting step is Component2, the Nested RBA (Algorithm 5.1) — its initial configurations by the
//! layered graph over the whole tour (Section 5.3.2), then its stages ([`NestedStep`]) on the entries
//! that changed.
//!
//! It differs from [`crate::tspn::cih`] with [`NestedStep`] (the construction before issue 17 round 5) in
//! the trial and kept insertions: those ran mRBA on the new entry and its two neighbours only, from the
//! new task's start entry with its configuration nearest home, and never revisited the configurations of
//! the rest of the tour. Measured on the plastic cover (benchmarks/strategies/README.md): on one and the
//! same order the Nested RBA reaches 1.35 rad from the start entries with the layered graph first and
//! 2.78 rad with mRBA first — which configurations the tour starts from decides the local optimum more
//! than the order does. Line 15 of Algorithm 4.3 constricts the whole trial tour; here the whole trial
//! tour gets its configurations and every entry whose configuration changed is constricted again.

//!
//! Work (issue 17 round 7, measured in Stage 3 evaluations, benchmarks/strategies/README.md): every
//! position of a trial insertion is first *screened* — the layered graph's configurations and one
//! constriction of the new entry between its neighbours, a few thousand evaluations — and only the
//! [`TRIAL_SETTLED`] positions with the cheapest screens are constricted in full (the sweeps over every
//! changed entry, ~10⁵ evaluations each on the dashboard casing). Trials are independent: they run two at
//! a time where [`NestedStep::two_threads`] says so (the same results, in the same order). The best trial
//! tour becomes the tour when every entry it changed passes full tracking (otherwise the insertion is
//! constricted again at the kept accuracies, as before).

use super::step::NestedStep;
use crate::budget::Budget;
use crate::task::EntryPoint;
use crate::tpp::rba::mrba_dirty;
use crate::tpp::{mrba, Constrict, RbaSettings, Tour};
use crate::tspn::construct::convex_hull_order;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Sweeps of the constricting mRBA stop below this gain (rad or s): the Nested RBA that closes `c1+c2`
/// refines at its own relative accuracy (at 1e-4 the constricting sweeps crept on for minutes).
pub(super) const SWEEP_GAIN: f64 = 5e-2;

/// Placement accuracy of the kept insertions (CIH's `mu`); the trials use [`super::TRIAL_MU`].
const KEPT_MU: f64 = 1e-4;

/// How many positions of a trial insertion, the cheapest by their screen, are constricted in full.
pub(super) const TRIAL_SETTLED: usize = 6;

/// A trial tour: the tour with one entry inserted or moved, its configurations from the layered graph and
/// the new entry constricted once (`screen` is its cost then), and the entries still to constrict.
pub(super) struct Trial {
    pub(super) tour: Tour<EntryPoint>,
    pub(super) dirty: Vec<bool>,
    pub(super) screen: f64,
}

/// The tour CIH builds with Component2 as its constricting step (see the module documentation).
pub(super) fn cih_nested(step: &NestedStep<'_>, budget: &Budget<'_>) -> Tour<EntryPoint> {
    let n = step.len();
    let starts: Vec<EntryPoint> = (0..n).map(|r| step.start(r)).collect();
    let pos: Vec<_> = starts.iter().map(|p| step.position(p)).collect();
    let hull = convex_hull_order(&pos);
    let mut tour = Tour {
        order: hull.clone(),
        places: hull.iter().map(|&r| starts[r].clone()).collect(),
    };
    let mut rest: Vec<usize> = (0..n).filter(|r| !hull.contains(r)).collect();
    let (trial, kept) = (
        RbaSettings::new(SWEEP_GAIN, super::TRIAL_MU),
        RbaSettings::new(SWEEP_GAIN, KEPT_MU),
    );
    while !rest.is_empty() {
        // S2: the remaining task whose start entry is nearest to an entry of the tour.
        let near = |r: usize| {
            tour.places
                .iter()
                .map(|t| (pos[r] - step.position(t)).norm_squared())
                .fold(f64::INFINITY, f64::min)
        };
        let k = (0..rest.len())
            .min_by(|&a, &b| near(rest[a]).total_cmp(&near(rest[b])))
            .expect("a task left");
        let r = rest.swap_remove(k);
        let m = tour.len();
        if budget.expired() {
            // Out of time: the cheapest position without constriction.
            let at = (0..m)
                .min_by(|&a, &b| {
                    added(step, &tour, a, &starts[r]).total_cmp(&added(step, &tour, b, &starts[r]))
                })
                .map_or(m, |i| i + 1);
            tour.insert(at, r, starts[r].clone());
            continue;
        }
        // S3: every position screened, the cheapest screens constricted in full, the cheapest kept.
        let trials = screen_all(
            step,
            (0..m).map(|i| (i + 1, inserted(&tour, i + 1, r, &starts[r]))),
        );
        let (at, best) = settle_best(
            step,
            trials,
            TRIAL_SETTLED,
            &trial,
        );
        match best {
            Some(t) if adopt(step, &tour, &t.tour) => tour = t.tour,
            _ => {
                tour.insert(at, r, starts[r].clone());
                let mut t = configure(step, tour, at, false);
                mrba_dirty(step, &mut t.tour, &kept, &mut t.dirty, None);
                tour = t.tour;
            }
        }
    }
    if !budget.expired() {
        mrba(step, &mut tour, &kept);
    }
    tour
}

/// `tour` with `r`'s entry `p` inserted at `at`.
fn inserted(tour: &Tour<EntryPoint>, at: usize, r: usize, p: &EntryPoint) -> Tour<EntryPoint> {
    let mut t = tour.clone();
    t.insert(at, r, p.clone());
    t
}

/// The cost the entry `p` adds between positions `i` and `i + 1` of `tour`.
fn added(step: &NestedStep<'_>, tour: &Tour<EntryPoint>, i: usize, p: &EntryPoint) -> f64 {
    let m = tour.len();
    let (a, b) = (&tour.places[i], &tour.places[(i + 1) % m]);
    step.cost(a, p) + step.cost(p, b) - step.cost(a, b)
}

/// Component2's first step on `tour` after its entry at `at` was inserted or moved: the layered graph's
/// configurations for the whole tour (kept when cheaper); the new entry, its neighbours and every entry
/// whose configuration changed are marked for constriction.
fn configure(step: &NestedStep<'_>, mut tour: Tour<EntryPoint>, at: usize, trial: bool) -> Trial {
    let m = tour.len();
    let mut dirty = vec![false; m];
    for d in [at + m - 1, at, at + 1] {
        dirty[d % m] = true;
    }
    if let Some((l, c)) = step.layered(&tour.places, trial) {
        if c < tour.cost(step) {
            for (i, (old, new)) in tour.places.iter().zip(&l).enumerate() {
                if old.q != new.q || old.dir != new.dir {
                    dirty[i] = true;
                }
            }
            tour.places = l;
        }
    }
    let screen = tour.cost(step);
    Trial {
        tour,
        dirty,
        screen,
    }
}

/// Screens of trial tours `(at, tour)`: [`configure`], then one constriction of the entry at `at` at the
/// trial accuracies (kept when cheaper; its neighbours stay marked). Two at a time where the step says so.
pub(super) fn screen_all(
    step: &NestedStep<'_>,
    tours: impl Iterator<Item = (usize, Tour<EntryPoint>)>,
) -> Vec<Trial> {
    par_map(step.two_threads(), tours.collect(), |(at, tour)| {
        let mut t = configure(step, tour, at, true);
        let m = t.tour.len();
        let (ip, inx) = ((at + m - 1) % m, (at + 1) % m);
        let (prev, next, cur) = (&t.tour.places[ip], &t.tour.places[inx], &t.tour.places[at]);
        let cand = step.constrict(t.tour.order[at], prev, next, cur, super::TRIAL_MU);
        if step.cost(prev, &cand) + step.cost(&cand, next)
            < step.cost(prev, cur) + step.cost(cur, next)
        {
            t.tour.places[at] = cand;
            t.dirty[at] = false;
            t.screen = t.tour.cost(step);
        }
        t
    })
}

/// The `keep` trials with the cheapest screens constricted in full at the `rba` settings; the index of
/// the cheapest result among all trials (the first on a tie) with that trial, or the cheapest screen's
/// index and `None` when every screen is infinite.
pub(super) fn settle_best(
    step: &NestedStep<'_>,
    trials: Vec<Trial>,
    keep: usize,
    rba: &RbaSettings,
) -> (usize, Option<Trial>) {
    let mut rank: Vec<usize> = (0..trials.len()).collect();
    rank.sort_by(|&a, &b| trials[a].screen.total_cmp(&trials[b].screen));
    let first = rank.first().copied().unwrap_or(0);
    rank.truncate(keep.max(1));
    rank.retain(|&i| trials[i].screen.is_finite());
    rank.sort_unstable();
    let mut slots: Vec<Option<Trial>> = trials.into_iter().map(Some).collect();
    let chosen: Vec<(usize, Trial)> = rank
        .iter()
        .map(|&i| (i, slots[i].take().expect("each once")))
        .collect();
    let done = par_map(step.two_threads(), chosen, |(i, mut t)| {
        mrba_dirty(step, &mut t.tour, rba, &mut t.dirty, None);
        (i, t.tour.cost(step), t)
    });
    let best = done
        .into_iter()
        .fold(None, |b: Option<(usize, f64, Trial)>, x| match b {
            Some(b) if b.1 <= x.1 => Some(b),
            _ => Some(x),
        });
    match best {
        Some((i, _, t)) => (i, Some(t)),
        None => (first, None),
    }
}

/// Whether the trial tour `t` may be kept as it is: every entry it does not share with `before` passes
/// full tracking (trials check by coarse tracking only).
pub(super) fn adopt(
    step: &NestedStep<'_>,
    before: &Tour<EntryPoint>,
    t: &Tour<EntryPoint>,
) -> bool {
    t.places
        .iter()
        .all(|e| before.places.iter().any(|b| b == e) || step.verified(e))
}

/// `f` over `items`, in order; on two threads pulling items in turn when `two` is set.
fn par_map<T: Send, R: Send>(two: bool, items: Vec<T>, f: impl Fn(T) -> R + Sync) -> Vec<R> {
    if !two || items.len() < 2 {
        return items.into_iter().map(f).collect();
    }
    let n = items.len();
    let slots: Vec<Mutex<Option<T>>> = items.into_iter().map(|t| Mutex::new(Some(t))).collect();
    let out: Vec<Mutex<Option<R>>> = (0..n).map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    let work = || loop {
        let i = next.fetch_add(1, Ordering::Relaxed);
        if i >= n {
            break;
        }
        let item = slots[i].lock().expect("slot").take().expect("each once");
        let r = f(item);
        *out[i].lock().expect("slot") = Some(r);
    };
    std::thread::scope(|s| {
        s.spawn(&work);
        work();
    });
    out.into_iter()
        .map(|m| m.into_inner().expect("slot").expect("every item done"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::par_map;

    #[test]
    fn par_map_keeps_the_order_on_two_threads() {
        let items: Vec<u64> = (0..37).collect();
        let f = |x: u64| (0..x * 1000).fold(x, |a, b| a.wrapping_mul(31).wrapping_add(b));
        let one = par_map(false, items.clone(), f);
        let two = par_map(true, items.clone(), f);
        assert_eq!(one, two);
        assert_eq!(one, items.into_iter().map(f).collect::<Vec<_>>());
        assert!(par_map(true, Vec::<u64>::new(), f).is_empty());
    }
}
