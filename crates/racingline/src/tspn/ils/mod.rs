//! `racingline`: an anytime iterated local search (ILS) for the TSPN, beyond the dissertation (issue 7).
//!
//! Each start (one per thread, thread `t` seeded with `seed + t`) improves a construction's tour by
//!
//! 1. a local search over neighbour lists ([`crate::tspn::neighbours`]) with don't-look bits: 2-opt and
//!    Or-opt (segments of 1..=3 regions, both orientations), each move's gain evaluated after
//!    re-constricting only the regions next to its junctions (see [`state`]);
//! 2. a kick — two adjacent short segments swap places (a local double bridge) — followed by the local
//!    search around the kicked regions;
//! 3. acceptance of the better: the kicked tour is kept when shorter than the best of this start, otherwise
//!    the best is restored;
//!
//! until `stagnation` kicks in a row bring no improvement, `max_kicks` kicks are done, or the [`Budget`]
//! runs out. Without a time limit the result depends only on the seed (the threads never communicate
//! until the end; the shortest tour wins, ties to the lower thread). The construction the caller passes
//! is the start, and a start's best never gets longer, so the result is never worse than it.
//!
//! Generic over [`Constrict`], so a robot-space constricting step (Component2) can reuse it; the
//! neighbour lists are passed in.
//!
//! The iterated local search follows Lourenço, Martin and Stützle, "Iterated Local Search" (2003), with
//! the local double bridge of Applegate et al.'s Chained Lin–Kernighan; the neighbour lists and don't-look
//! bits are Bentley's, "Fast algorithms for geometric traveling salesman problems" (1992).

mod moves;
mod state;

use super::neighbours::{BoundingSpheres, NeighbourLists};
use super::Budget;
use crate::tpp::{Constrict, Tour};
use moves::LocalSearch;
use rand::{Rng, SeedableRng};
use state::State;

/// Where the overlap exploitation ([`IlsSettings::overlap`]) runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overlap {
    /// Nowhere: every region stays in the searched tour.
    Off,
    /// On every start.
    On,
    /// On the odd threads only: a portfolio of the two searches, the shorter tour wins.
    OddThreads,
}

/// The untimed stagnation rule up to [`SMALL_FROM`] regions (kicks in a row without improvement).
const SMALL_STAGNATION: usize = 4;
/// See [`SMALL_STAGNATION`].
pub(crate) const SMALL_FROM: usize = 30;

/// Settings of the iterated local search.
#[derive(Debug, Clone, PartialEq)]
pub struct IlsSettings {
    /// Independent starts, one thread each (thread `t` uses seed `seed + t`); fixed (not the machine's
    /// core count), so results do not depend on the machine.
    pub threads: usize,
    /// Seed of the first thread.
    pub seed: u64,
    /// Placement accuracy μ of the point constrictions (length unit).
    pub mu: f64,
    /// After an applied move, a re-constricted region passes the change on to its neighbours when it
    /// moved by more than this (length unit; the local mRBA's μ).
    pub settle_tol: f64,
    /// Constrictions of that local mRBA: `settle_base + settle_per ×` the regions the move touched.
    pub settle_base: usize,
    /// See `settle_base`.
    pub settle_per: usize,
    /// Regions within this many tour positions of a changed edge are re-constricted when a move is
    /// evaluated.
    pub window: usize,
    /// Gauss–Seidel sweeps of a move evaluation.
    pub sweeps: usize,
    /// Longest Or-opt segment.
    pub max_segment: usize,
    /// Longest segment of a segment-swap kick.
    pub kick_segment: usize,
    /// Segment lengths of a kick log-uniform in 1..=`kick_segment` instead of uniform.
    pub kick_log: bool,
    /// Regions of a ruin-and-recreate kick (at most); 0 = segment-swap kicks only. The kind of each kick
    /// is drawn at random, half and half, when both are on.
    pub ruin: usize,
    /// Stop a start after this many kicks in a row without improvement.
    pub stagnation: usize,
    /// The stagnation rule that `solve` uses instead when a time limit is given (the time limit is then
    /// the upper bound and the search may be more patient).
    pub stagnation_timed: usize,
    /// Stop a start after this many kicks.
    pub max_kicks: usize,
    /// Stop a start once its point constrictions reach this (checked between kicks): the deterministic
    /// work budget of [`crate::tspn::SolveSettings::work`].
    pub max_work: u64,
    /// A move is applied when it shortens the tour by more than this (length unit).
    pub min_gain: f64,
    /// Overlap exploitation: regions that the tour passes through anyway leave the searched tour
    /// (attached to the edge through them) and come back when no edge covers them any more. Measured at
    /// 10 s on both threads it helps team3_300 (4.95 % -> 0.2-0.9 % above the best known) but the coverage
    /// churn (the moves do not see which attached regions they uncover) slows the kicks 10x and costs
    /// bubbles9 (3.5-5.6 % -> 12-18 %) and bonus1000 (2.4 % -> 5.8 %); so by default it runs on the odd
    /// threads only, a portfolio, from 100 regions on.
    pub overlap: Overlap,
    /// An edge covers a region when its detour through the region is at most this (length unit).
    pub cover_tol: f64,
    /// Rounds of local search, strip and repair per descent of the overlap exploitation.
    pub overlap_rounds: usize,
}

impl IlsSettings {
    /// Defaults for `n` regions with accuracy `mu` and instance scale `scale` (bounding-box diagonal).
    pub fn for_size(n: usize, mu: f64, scale: f64, seed: u64) -> Self {
        IlsSettings {
            threads: 2,
            seed,
            mu,
            settle_tol: 1e-4 * scale,
            settle_base: 8,
            settle_per: 4,
            window: 1,
            sweeps: 2,
            max_segment: 3,
            kick_segment: 60,
            kick_log: false,
            ruin: 0,
            // Up to 30 regions 4 kicks in a row without improvement: at 3 one of the 24 Gentilini
            // instances stays 1.36 % above its optimum (seeds 0-9); at 4 and 6 none over seeds 0-9 (max
            // 0.0002 %), and 4 takes a quarter fewer instructions than 6 (callgrind, issue 16, 1 ms per
            // solve). Above 30 regions max(10, n) as before (untested there).
            stagnation: if n <= SMALL_FROM {
                SMALL_STAGNATION
            } else {
                n.max(10)
            },
            stagnation_timed: (100 * n).max(1000),
            max_kicks: usize::MAX,
            max_work: u64::MAX,
            min_gain: 1e-5 * scale,
            // Below 100 regions the plain search alone reached every optimum / best known value of the
            // bundled sets, and the overlap thread only costs time (Gentilini: 6 ms mean, 25 ms max with it).
            overlap: if n >= 100 {
                Overlap::OddThreads
            } else {
                Overlap::Off
            },
            cover_tol: 1e-6 * scale,
            overlap_rounds: 4,
        }
    }
}

/// Work counters and the stopping reason of an ILS run (summed over the starts).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IlsStats {
    /// Kicks done.
    pub kicks: usize,
    /// Kicks that improved their start's best tour.
    pub improving_kicks: usize,
    /// Local-search moves applied.
    pub moves: usize,
    /// Moves evaluated.
    pub evaluations: usize,
    /// Point constrictions.
    pub constrictions: usize,
    /// Regions attached to a covering edge, and re-inserted, by the overlap exploitation.
    pub stripped: usize,
    /// See `stripped`.
    pub reinserted: usize,
    /// Whether the budget ended the run (otherwise the stagnation rule or `max_kicks`).
    pub timed_out: bool,
}

/// One start of the ILS from `start`; returns the best tour found and its counters.
pub fn ils_single<C: Constrict>(
    step: &C,
    start: &Tour<C::Place>,
    nb: &NeighbourLists,
    lb: &BoundingSpheres,
    s: &IlsSettings,
    seed: u64,
    budget: &Budget,
) -> (Tour<C::Place>, IlsStats) {
    let mut stats = IlsStats::default();
    let n = start.len();
    if n < 5 || budget.expired() {
        stats.timed_out = budget.expired();
        return (start.clone(), stats);
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let overlap = match s.overlap {
        Overlap::Off => false,
        Overlap::On => true,
        Overlap::OddThreads => seed.wrapping_sub(s.seed) % 2 == 1,
    };
    let new_state = |track: bool| {
        let mut st = State::new(step, start, s.mu, s.window, s.sweeps);
        st.settle_tol = s.settle_tol;
        st.settle_base = s.settle_base;
        st.settle_per = s.settle_per;
        st.cover_tol = s.cover_tol;
        st.track = track;
        st
    };
    let mut cur = new_state(overlap);
    let mut ls = LocalSearch::new(nb, lb, s.max_segment, s.min_gain);
    ls.rounds = s.overlap_rounds.max(1);
    for i in 0..n {
        ls.push(cur.order[i]);
    }
    let completed = ls.descend(&mut cur, budget, overlap);
    cur.recompute_cost();
    let mut best = new_state(false);
    if cur.cost < best.cost {
        best.copy_from(&cur);
    } else {
        cur.copy_from(&best);
    }
    stats.timed_out = !completed;
    let mut since = 0usize;
    let work =
        |cur: &State<'_, C>, best: &State<'_, C>| (cur.constrictions + best.constrictions) as u64;
    while completed
        && stats.kicks < s.max_kicks
        && since < s.stagnation
        && work(&cur, &best) < s.max_work
    {
        if budget.expired() {
            stats.timed_out = true;
            break;
        }
        stats.kicks += 1;
        if s.ruin > 0 && (s.kick_segment == 0 || rng.random_bool(0.5)) {
            ls.ruin_recreate(&mut cur, &mut rng, s.ruin);
        } else {
            // Segments of the same geometric reach when attached regions are out of the tour.
            let len = (s.kick_segment * cur.n).div_ceil(n).max(3);
            ls.kick(&mut cur, &mut rng, len, s.kick_log);
        }
        let done = ls.descend(&mut cur, budget, overlap);
        if !done {
            stats.timed_out = true;
            break;
        }
        if cur.cost < best.cost - s.min_gain {
            cur.recompute_cost();
        }
        if cur.cost < best.cost - s.min_gain {
            best.copy_from(&cur);
            stats.improving_kicks += 1;
            since = 0;
        } else {
            ls.clear();
            cur.copy_from(&best);
            since += 1;
        }
    }
    stats.moves = ls.moves;
    stats.stripped = ls.stripped;
    stats.reinserted = ls.reinserted;
    stats.evaluations = cur.evaluations + best.evaluations;
    stats.constrictions = cur.constrictions + best.constrictions;
    ls.reinsert_all(&mut best);
    best.recompute_cost();
    let tour = best.tour();
    // The start is never beaten by a worse tour (the bookkeeping is exact up to rounding; check anyway).
    if tour.cost(step) <= start.cost(step) {
        (tour, stats)
    } else {
        (start.clone(), stats)
    }
}

/// The ILS from one start per thread: `starts(t)` builds thread `t`'s start tour (on that thread).
/// Returns the shortest result (ties to the lower thread) and the counters summed over the threads.
pub fn ils<C, F>(
    step: &C,
    starts: F,
    nb: &NeighbourLists,
    lb: &BoundingSpheres,
    s: &IlsSettings,
    budget: &Budget,
) -> (Tour<C::Place>, IlsStats)
where
    C: Constrict,
    F: Fn(usize) -> Tour<C::Place> + Sync,
{
    let threads = s.threads.max(1);
    let run = |t: usize| {
        let start = starts(t);
        ils_single(
            step,
            &start,
            nb,
            lb,
            s,
            s.seed.wrapping_add(t as u64),
            budget,
        )
    };
    // Thread 0 runs on the caller's thread: one spawn fewer per solve (a 10-region solve is about a
    // millisecond, of which a thread spawn is a measurable part).
    let results: Vec<(Tour<C::Place>, IlsStats)> = std::thread::scope(|sc| {
        let handles: Vec<_> = (1..threads).map(|t| sc.spawn(move || run(t))).collect();
        let first = run(0);
        std::iter::once(first)
            .chain(
                handles
                    .into_iter()
                    .map(|h| h.join().expect("ILS thread panicked")),
            )
            .collect()
    });
    let mut total = IlsStats::default();
    let mut best: Option<(f64, Tour<C::Place>)> = None;
    for (tour, st) in results {
        total.kicks += st.kicks;
        total.improving_kicks += st.improving_kicks;
        total.moves += st.moves;
        total.stripped += st.stripped;
        total.reinserted += st.reinserted;
        total.evaluations += st.evaluations;
        total.constrictions += st.constrictions;
        total.timed_out |= st.timed_out;
        let c = tour.cost(step);
        if best.as_ref().map_or(true, |(b, _)| c < *b) {
            best = Some((c, tour));
        }
    }
    (best.expect("at least one thread").1, total)
}
