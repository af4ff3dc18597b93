//! The Traveling Salesman Problem with Neighbourhoods (Chapter 4 of the dissertation).
//!
//! [`solve`] runs a named combination of a construction and an improvement ([`Algorithm`]) and returns a
//! [`TspnResult`] whose every point lies in its region. Constructions and improvements are generic over the
//! constricting step ([`crate::tpp::Constrict`]); `solve` uses the Euclidean one.
//!
//! - [`construct`]: Constricting Insertion Heuristic (Algorithm 4.3), Nearest Neighbour, file order, hull.
//! - [`c3opt`]: Constricting 3-Opt (Algorithms 4.4, 4.5).
//! - [`kopt`]: 2-Opt / 3-Opt on fixed points and 2-Impr. / 3-Impr.
//! - [`spacefill`]: the Hilbert-curve first tour of large instances (from 3 000 regions).
//! - [`verify`]: the independent feasibility check of a tour.
//! - [`ils`] (with [`neighbours`]): `racingline`, the anytime iterated local search beyond the
//!   dissertation, finished by exact placement ([`crate::tpp::socp`]) where every region is convex.

mod anytime;
pub mod c3opt;
pub mod construct;
pub mod exact;
pub mod ils;
pub mod kopt;
pub mod neighbours;
pub mod spacefill;
pub mod tuning;
pub mod verify;

pub use crate::budget::{Budget, Termination};
pub use c3opt::{c3opt, C3OptSettings};
pub use construct::{
    cih, convex_hull_order, nearest_neighbour_order, nearest_neighbour_order_within, CihSettings,
};
pub use ils::{ils, IlsSettings, IlsStats, Overlap};
pub use kopt::{k_impr, three_opt, two_opt, KOpt};
pub use neighbours::{
    neighbour_lists, neighbour_lists_within, BoundingSpheres, Neighbour, NeighbourLists,
};
pub use tuning::IlsTuning;
pub use verify::verify_tour;

use crate::geometry::{validate_all, Point, Region, Shape};
use crate::tpp::{mrba, Euclidean, RbaResult, RbaSettings, Tour};
use crate::{Error, Result};
use rand::SeedableRng;
use std::str::FromStr;
use std::sync::atomic::AtomicBool;

/// How the first tour is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Construction {
    /// Constricting Insertion Heuristic (Algorithm 4.3 of the dissertation).
    Cih,
    /// Nearest Neighbour on the region centres (the NN→C3-Opt start of Section 7.1.1).
    NearestNeighbour,
    /// The regions in file order ("Rand" of Section 7.1.1).
    FileOrder,
    /// TSP→TPP (Section 7.1.1, after Mennell's LK-SOCP): Nearest Neighbour and 3-Opt on the region centres,
    /// then RBA on that order.
    TspTpp,
}

/// How the tour is improved after construction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Improvement {
    /// No improvement (the construction's final mRBA only).
    None,
    /// Constricting 3-Opt (Algorithm 4.4).
    C3Opt,
    /// 2-Impr.: 2-Opt on fixed points alternated with mRBA (Section 7.1.1).
    TwoImpr,
    /// 3-Impr.: 3-Opt on fixed points alternated with mRBA (Section 7.1.1).
    ThreeImpr,
    /// 2-Opt on fixed points, then mRBA once.
    TwoOpt,
    /// 3-Opt on fixed points, then mRBA once.
    ThreeOpt,
    /// Iterated local search ([`ils`]): 2-opt / Or-opt with local re-constriction, segment-swap kicks,
    /// two seeded starts in parallel, exact SOCP placement at the end from 100 regions (beyond the
    /// dissertation, issue 7).
    Ils,
}

/// A named algorithm combination, e.g. `cih+c3opt`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Algorithm {
    /// The construction.
    pub construction: Construction,
    /// The improvement.
    pub improvement: Improvement,
}

/// The algorithm names of Tables 7.1–7.3, in the order they are benchmarked, then `racingline`
/// (= `cih+ils`, beyond the dissertation).
pub const ALGORITHM_NAMES: &[&str] = &[
    "tsp-tpp",
    "tsp-tpp+3impr",
    "cih",
    "cih+2impr",
    "cih+3impr",
    "nn+c3opt",
    "rand+c3opt",
    "cih+c3opt",
    "racingline",
];

/// The default algorithm: `racingline` (CIH, then the iterated local search of [`ils`]).
pub const DEFAULT_ALGORITHM: &str = "racingline";

impl FromStr for Algorithm {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let bad = || {
            Error::invalid(
                "algorithm",
                None,
                s,
                format!(
                    "unknown algorithm; use CONSTRUCTION[+IMPROVEMENT] with CONSTRUCTION in cih, nn, rand, tsp-tpp \
                     and IMPROVEMENT in c3opt, 2impr, 3impr, 2opt, 3opt, ils (e.g. {})",
                    ALGORITHM_NAMES.join(", ")
                ),
            )
        };
        let lower = s.trim().to_ascii_lowercase();
        if lower == "racingline" {
            return Ok(Algorithm {
                construction: Construction::Cih,
                improvement: Improvement::Ils,
            });
        }
        let (c, i) = match lower.split_once('+') {
            Some((c, i)) => (c, Some(i)),
            None => (lower.as_str(), None),
        };
        let construction = match c {
            "cih" => Construction::Cih,
            "nn" => Construction::NearestNeighbour,
            "rand" | "file" => Construction::FileOrder,
            "tsp-tpp" => Construction::TspTpp,
            _ => return Err(bad()),
        };
        let improvement = match i {
            None => Improvement::None,
            Some("c3opt") => Improvement::C3Opt,
            Some("2impr") => Improvement::TwoImpr,
            Some("3impr") => Improvement::ThreeImpr,
            Some("2opt") => Improvement::TwoOpt,
            Some("3opt") => Improvement::ThreeOpt,
            Some("ils") => Improvement::Ils,
            Some(_) => return Err(bad()),
        };
        Ok(Algorithm {
            construction,
            improvement,
        })
    }
}

impl std::fmt::Display for Algorithm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if (self.construction, self.improvement) == (Construction::Cih, Improvement::Ils) {
            return write!(f, "racingline");
        }
        let c = match self.construction {
            Construction::Cih => "cih",
            Construction::NearestNeighbour => "nn",
            Construction::FileOrder => "rand",
            Construction::TspTpp => "tsp-tpp",
        };
        let i = match self.improvement {
            Improvement::None => "",
            Improvement::C3Opt => "+c3opt",
            Improvement::TwoImpr => "+2impr",
            Improvement::ThreeImpr => "+3impr",
            Improvement::TwoOpt => "+2opt",
            Improvement::ThreeOpt => "+3opt",
            Improvement::Ils => "+ils",
        };
        write!(f, "{c}{i}")
    }
}

/// Settings of [`solve`].
#[derive(Debug, Clone)]
pub struct SolveSettings {
    /// The algorithm combination.
    pub algorithm: Algorithm,
    /// Accuracy ε on tour length (length unit); default `1e-4 ×` the instance's bounding-box diagonal.
    pub eps: Option<f64>,
    /// Placement accuracy μ (length unit); default `1e-4 ×` the instance's bounding-box diagonal.
    pub mu: Option<f64>,
    /// Seed of the random choices (CIH's random pick).
    pub seed: u64,
    /// Wall-clock limit in seconds; the best tour so far is returned when it runs out.
    pub time_limit: Option<f64>,
    /// CIH picks the next region at random (Section 7.1.4 speed-up); default: on for more than 100 regions.
    pub random_pick: Option<bool>,
    /// ε of CIH's trial insertions; default 50 ε (the second speed-up of Section 7.1.4, which used ε = 0.5
    /// for trials and 0.01 elsewhere on the CETSP instances; on the Gentilini set the mean deviation of CIH
    /// stays 0.317 % either way, measured).
    pub trial_eps: Option<f64>,
    /// Deterministic work budget of `racingline`'s search: point constrictions per start (thread), checked
    /// between kicks. With it (and no time limit) the result depends only on the seed and the instance, so
    /// variants of the solver can be compared at equal work on a loaded machine. `None`: no work cap (the
    /// stagnation rule or the time limit ends the search). Other algorithms ignore it.
    pub work: Option<u64>,
    /// Explicit overrides of `racingline`'s search settings (the equal-work study of issue 16); the
    /// default overrides nothing. Validated by `solve` (errors name `tuning.KEY`). Other algorithms ignore it.
    pub tuning: IlsTuning,
    /// Print the seconds at the end of each stage of `racingline` and its search counters to stderr.
    pub trace: bool,
}

impl Default for SolveSettings {
    fn default() -> Self {
        SolveSettings {
            algorithm: DEFAULT_ALGORITHM
                .parse()
                .expect("default algorithm name parses"),
            eps: None,
            mu: None,
            seed: 0,
            time_limit: None,
            random_pick: None,
            trial_eps: None,
            work: None,
            tuning: IlsTuning::default(),
            trace: false,
        }
    }
}

/// Work counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    /// Point constrictions evaluated.
    pub constrictions: usize,
    /// RBA sweeps.
    pub rba_sweeps: usize,
    /// Candidate tours built by C3-Opt.
    pub candidates: usize,
    /// Improving moves applied.
    pub improvements: usize,
}

impl Counts {
    pub(crate) fn add(&mut self, r: &RbaResult) {
        self.constrictions += r.constrictions;
        self.rba_sweeps += r.sweeps;
    }
}

/// The result of [`solve`].
#[derive(Debug, Clone)]
pub struct TspnResult {
    /// Region indices in visiting order (a permutation of `0..n`).
    pub order: Vec<usize>,
    /// `points[i]` lies in region `order[i]`.
    pub points: Vec<Point>,
    /// Length of the closed tour through `points`.
    pub length: f64,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Why the solver stopped.
    /// Why the solver stopped ([`Termination::Converged`], [`Termination::TimeLimit`] or
    /// [`Termination::Interrupted`]).
    pub status: Termination,
    /// Work counters.
    pub counts: Counts,
    /// The algorithm that ran.
    pub algorithm: Algorithm,
}

/// Bounding-box diagonal of the regions (at least a tiny positive number).
pub fn instance_scale<R: Region>(regions: &[R]) -> f64 {
    let mut it = regions.iter();
    let Some(first) = it.next() else { return 1.0 };
    let bb = it.fold(first.bbox(), |acc, r| acc.union(&r.bbox()));
    bb.diagonal().max(1e-12)
}

/// Solves a TSPN instance with the algorithm of `settings`.
pub fn solve(regions: &[Shape], settings: &SolveSettings) -> Result<TspnResult> {
    solve_with_stop(regions, settings, None)
}

/// The numbers of `settings` a solve refuses: ε, μ and the trial ε positive, the time limit a positive
/// number of seconds, the study's tuning knobs in their ranges.
fn validate_settings(settings: &SolveSettings) -> Result<()> {
    for (name, v) in [
        ("eps", settings.eps),
        ("mu", settings.mu),
        ("trial_eps", settings.trial_eps),
    ] {
        if let Some(x) = v {
            if !(x.is_finite() && x > 0.0) {
                return Err(Error::invalid(name, None, x, "must be a positive number"));
            }
        }
    }
    if let Some(t) = settings.time_limit {
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::invalid(
                "time_limit",
                None,
                t,
                "must be a positive number of seconds",
            ));
        }
    }
    settings.tuning.validate()
}

/// [`solve`], interruptible through `stop` (set it from another thread, e.g. on Ctrl-C).
pub fn solve_with_stop(
    regions: &[Shape],
    settings: &SolveSettings,
    stop: Option<&AtomicBool>,
) -> Result<TspnResult> {
    if regions.is_empty() {
        return Err(Error::invalid(
            "regions",
            None,
            0,
            "the instance has no regions",
        ));
    }
    validate_all(regions)?;
    validate_settings(settings)?;
    let budget = Budget::new(settings.time_limit, stop);
    let step = Euclidean::new(regions);
    let scale = instance_scale(regions);
    let eps = settings.eps.unwrap_or(1e-4 * scale);
    let mu = settings.mu.unwrap_or(1e-4 * scale);
    let rba = RbaSettings::new(eps, mu);
    let polish = RbaSettings::new(1e-10 * scale, 1e-10 * scale);
    let mut counts = Counts::default();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(settings.seed);
    let n = regions.len();
    let alg = settings.algorithm;

    let random_pick = settings.random_pick.unwrap_or(n > 100);
    let large = n >= spacefill::SPACEFILL_FROM && alg.improvement == Improvement::Ils;
    let construct = |rng: &mut rand_chacha::ChaCha8Rng, counts: &mut Counts| -> Tour<Point> {
        match alg.construction {
            Construction::Cih if large => {
                let mut quick = rba;
                quick.max_sweeps = QUICK_SWEEPS;
                let pos: Vec<Point> = regions.iter().map(|r| r.center()).collect();
                let mut t = Tour::from_order(&step, spacefill::hilbert_order(&pos));
                counts.add(&mrba(&step, &mut t, &quick));
                t
            }
            Construction::Cih => {
                let s = CihSettings {
                    rba,
                    trial: RbaSettings::new(settings.trial_eps.unwrap_or(50.0 * eps), mu),
                    random_pick,
                };
                cih(&step, &s, rng, &budget, counts)
            }
            Construction::NearestNeighbour => {
                Tour::from_order(&step, nearest_neighbour_order_within(&step, &budget))
            }
            Construction::FileOrder => Tour::from_order(&step, (0..n).collect()),
            Construction::TspTpp => {
                let mut t = Tour::from_order(&step, nearest_neighbour_order_within(&step, &budget));
                counts.improvements += three_opt(&step, &mut t, &budget);
                let mut t = Tour::from_order(&step, t.order);
                counts.add(&mrba(&step, &mut t, &expiring(rba, &budget)));
                t
            }
        }
    };
    if alg.improvement == Improvement::Ils {
        return anytime::ils_solve(
            regions,
            settings,
            &budget,
            construct,
            random_pick && !large,
            scale,
            mu,
            polish,
        );
    }
    let mut tour = construct(&mut rng, &mut counts);
    match alg.improvement {
        Improvement::None => {}
        Improvement::C3Opt => {
            let s = C3OptSettings { rba, mu };
            tour = c3opt(&step, tour, &s, &budget, &mut counts);
        }
        Improvement::TwoImpr => k_impr(&step, &mut tour, KOpt::Two, &rba, &budget, &mut counts),
        Improvement::ThreeImpr => k_impr(&step, &mut tour, KOpt::Three, &rba, &budget, &mut counts),
        Improvement::TwoOpt => {
            counts.improvements += two_opt(&step, &mut tour, &budget);
        }
        Improvement::ThreeOpt => {
            counts.improvements += three_opt(&step, &mut tour, &budget);
        }
        Improvement::Ils => unreachable!("handled by ils_solve above"),
    }
    // Final polish: mRBA at fine accuracy, so every algorithm reports converged placements (a few sweeps
    // only once the budget is spent).
    counts.add(&mrba(&step, &mut tour, &expiring(polish, &budget)));
    Ok(TspnResult::new(
        tour,
        budget.expired(),
        &budget,
        counts,
        alg,
    ))
}

impl TspnResult {
    /// The result for `tour` (its length recomputed), stopped by the budget when `timed_out`.
    fn new(
        tour: Tour<Point>,
        timed_out: bool,
        budget: &Budget,
        counts: Counts,
        algorithm: Algorithm,
    ) -> Self {
        let length = crate::geometry::closed_length(&tour.places);
        let status = match budget.reason() {
            Some(r) => r,
            None if timed_out => Termination::TimeLimit,
            None => Termination::Converged,
        };
        TspnResult {
            order: tour.order,
            points: tour.places,
            length,
            seconds: budget.elapsed(),
            status,
            counts,
            algorithm,
        }
    }
}

/// mRBA sweeps once the budget is spent (the placements are feasible from the start; sweeps only shorten).
const EXPIRED_SWEEPS: usize = 3;

/// `s`, limited to [`EXPIRED_SWEEPS`] sweeps when `budget` is spent.
fn expiring(mut s: RbaSettings, budget: &Budget) -> RbaSettings {
    if budget.expired() {
        s.max_sweeps = s.max_sweeps.min(EXPIRED_SWEEPS);
    }
    s
}

/// Sweeps of the mRBA after the Hilbert-curve start of a large instance (the local search constricts
/// every region it touches anyway).
const QUICK_SWEEPS: usize = 20;

/// Length of the closed tour visiting `points` (convenience re-export).
pub fn tour_length(points: &[Point]) -> f64 {
    crate::geometry::closed_length(points)
}
