//! The driver of `racingline` (= `cih+ils`): the construction on the start threads, the neighbour lists,
//! the iterated local search of [`super::ils`] and the exact placement, every stage inside the budget
//! (issue 16: the final placement fits inside `--time-limit`, and every stage honours Ctrl-C).

use super::{
    ils, neighbour_lists_within, BoundingSpheres, Construction, Counts, IlsSettings, SolveSettings,
    TspnResult,
};
use crate::budget::Budget;
use crate::geometry::{Point, Shape};
use crate::tpp::{mrba, Euclidean, RbaSettings, Tour};
use crate::Result;
use rand::SeedableRng;

/// Seconds since the budget started at the end of a stage of `racingline` ([`SolveSettings::trace`]
/// prints them to stderr: where the time goes on large instances).
fn log_stage(settings: &SolveSettings, budget: &Budget, stage: &str) {
    if settings.trace {
        eprintln!("{stage}: {:.3} s", budget.elapsed());
    }
}

/// Seconds the search leaves for the exact placement of `n` regions (Clarabel's interior point, about
/// 25 iterations of a sparse factorisation linear in n; a guess on the safe side, and Clarabel is stopped
/// at the limit anyway).
fn socp_reserve(n: usize) -> f64 {
    0.01 + 2e-4 * n as f64
}

/// Share of the time left that Clarabel is given as its own limit.
const CLARABEL_SHARE: f64 = 0.8;

/// At most this share of the time left is reserved for the exact placement.
const SOCP_SHARE: f64 = 0.25;

/// The exact SOCP placement runs from this many regions on. Below, the fine mRBA polish is as short: on
/// the 24 Gentilini instances (seeds 0-4) the lengths agree to 1e-6, on the seven Mennell instances under
/// 100 regions to 1.4e-8 relative, and the SOCP was a third of a 16-ellipse solve's instructions
/// (callgrind, issue 16).
const EXACT_FROM: usize = 100;

/// The local search's settings for `n` regions: its μ (see [`ils_solve`]), the stagnation rule of a timed
/// or work-limited run, the work cap and the study's tuning.
fn search_settings(settings: &SolveSettings, n: usize, mu: f64, scale: f64) -> IlsSettings {
    let ils_mu = if n <= super::ils::SMALL_FROM {
        mu.min(1e-4 * scale)
    } else {
        mu.min(1e-7 * scale)
    };
    let mut s = IlsSettings::for_size(n, ils_mu, scale, settings.seed);
    if settings.time_limit.is_some() || settings.work.is_some() {
        s.stagnation = s.stagnation_timed;
    }
    if let Some(w) = settings.work {
        s.max_work = w;
    }
    settings.tuning.apply(&mut s, scale);
    s
}

/// The `racingline` algorithm: the construction on every start thread (once when it is deterministic),
/// the iterated local search, the fine mRBA polish, and exact SOCP placement from [`EXACT_FROM`] regions
/// when every region is convex (kept only when shorter and feasible).
#[allow(clippy::too_many_arguments)]
pub(super) fn ils_solve<F>(
    regions: &[Shape],
    settings: &SolveSettings,
    budget: &Budget,
    construct: F,
    random_start: bool,
    scale: f64,
    mu: f64,
    polish: RbaSettings,
) -> Result<TspnResult>
where
    F: Fn(&mut rand_chacha::ChaCha8Rng, &mut Counts) -> Tour<Point> + Sync,
{
    let step = Euclidean::new(regions);
    let n = regions.len();
    let alg = settings.algorithm;
    let mut counts = Counts::default();
    // The local search constricts to at least 1e-7 of the scale from SMALL_FROM regions on: gains of a
    // move are exact for its placements, so a finer μ only costs time where the placement is already
    // good. Up to SMALL_FROM regions to 1e-4 of it: on the 24 Gentilini instances × seeds 0-9 the same
    // deviations (max 0.0002 %) with 8 % fewer instructions, since the second Gauss–Seidel sweep of a
    // move evaluation then runs only where a placement really moved (callgrind, issue 16).
    let s = search_settings(settings, n, mu, scale);
    let neighbours = settings.tuning.neighbour_count();
    let use_exact = settings.tuning.exact;
    let deterministic = !(alg.construction == Construction::Cih && random_start);
    // A deterministic start is built while the neighbour lists are (another thread): on a 16-ellipse
    // instance they are a third of the instructions before the search each.
    let (shared, nb) = std::thread::scope(|sc| {
        let lists = sc.spawn(|| neighbour_lists_within(regions, neighbours, budget));
        let shared = deterministic.then(|| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(settings.seed);
            construct(&mut rng, &mut counts)
        });
        (
            shared,
            lists.join().expect("neighbour-list thread panicked"),
        )
    });
    log_stage(settings, budget, "construction and neighbour lists");
    let thread_counts = std::sync::Mutex::new(Counts::default());
    let starts = |t: usize| -> Tour<Point> {
        if let Some(t0) = &shared {
            return t0.clone();
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(settings.seed.wrapping_add(t as u64));
        let mut c = Counts::default();
        let tour = construct(&mut rng, &mut c);
        let mut all = thread_counts.lock().expect("counts lock");
        all.constrictions += c.constrictions;
        all.rba_sweeps += c.rba_sweeps;
        all.improvements += c.improvements;
        tour
    };
    let mut lb = BoundingSpheres::new(regions);
    // Up to SMALL_FROM regions the new edges of a move are bounded by the list distances too: on the 24
    // Gentilini instances × seeds 0-9 the same deviations with 17 % fewer instructions (callgrind).
    if settings
        .tuning
        .tight_bounds
        .unwrap_or(n <= super::ils::SMALL_FROM)
    {
        lb.tighten(&nb);
    }
    // The search leaves time for the exact placement inside the limit.
    let search = match budget.remaining() {
        Some(left) => {
            let left = left.as_secs_f64();
            budget.sub((left - socp_reserve(n).min(SOCP_SHARE * left)).max(0.0))
        }
        None => *budget,
    };
    let (mut tour, stats) = ils(&step, starts, &nb, &lb, &s, &search);
    log_stage(settings, budget, "search");
    if settings.trace {
        eprintln!("{stats:?}");
    }
    let tc = thread_counts.into_inner().expect("counts lock");
    counts.constrictions += tc.constrictions + stats.constrictions;
    counts.rba_sweeps += tc.rba_sweeps;
    counts.candidates += stats.evaluations;
    counts.improvements += tc.improvements + stats.moves;
    // Exact placement where every region is convex (RBA's fine polish is then only the fallback), both
    // inside the limit: Clarabel gets the time left, and nothing runs once the budget is spent (the
    // search's placements are feasible already).
    // Clarabel checks its limit once per interior-point iteration (and not during set-up): it gets
    // `CLARABEL_SHARE` of the time left, so its last iteration still ends inside the limit.
    let left = budget.remaining().map(|d| CLARABEL_SHARE * d.as_secs_f64());
    let use_exact = use_exact.unwrap_or(n >= EXACT_FROM);
    let exact = (use_exact && !budget.expired())
        .then(|| super::exact::polish_within(regions, &tour, left))
        .flatten();
    log_stage(settings, budget, "exact placement");
    match exact {
        Some(exact) => tour = exact,
        None if !budget.expired() => counts.add(&mrba(&step, &mut tour, &polish)),
        None => {}
    }
    // Never worse than the (shared) start with the same polish.
    if let Some(mut start) = shared.filter(|_| !budget.expired()) {
        counts.add(&mrba(&step, &mut start, &polish));
        if start.cost(&step) < tour.cost(&step) {
            tour = start;
        }
    }
    Ok(TspnResult::new(
        tour,
        budget.expired() || stats.timed_out,
        budget,
        counts,
        alg,
    ))
}
