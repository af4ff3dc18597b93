//! The strategies of Section 2.4 as evaluated in Table 7.4 of the dissertation: thin compositions of
//! [`crate::tspn`] (Component1) and [`crate::nested`] (Component2) — the only place the two meet.
//!
//! - [`Strategy::C1`]: CIH + 2-Opt on Euclidean entry points (tool-tip positions on the contours), the
//!   orientation at the middle of each window, and for each entry in tour order the IK solution (and
//!   direction) closest in joint space to the previous entry's exit configuration, starting from the home
//!   configuration — what OpenRAVE's FindIKSolution gives a Euclidean plan, the dissertation's Component1
//!   baseline. Its cost with layered-graph configurations is reported too ([`SequenceResult::c1_layered`]),
//!   so the gain from configurations and the gain from entry poses can be told apart.
//! - [`Strategy::C1C2`]: `c1`, then the Nested RBA ([`crate::nested::nested_rba`]).
//! - [`Strategy::C1PlusC2`]: CIH (Algorithm 4.3) whose constricting step is Component2 instead of mRBA
//!   (`strategy/insertion.rs`): every trial and kept insertion gives the whole tour the layered graph's
//!   configurations and constricts the new entry, its neighbours and every entry whose configuration
//!   changed with the Nested RBA's stages ([`NestedStep`]), with the robot metric; then, as the closing
//!   polish (Component1 closes with mRBA), the Nested RBA on the constructed sequence, and an or-opt local
//!   search over the order evaluated by the same step (`strategy/relocate.rs`). Why it can still end
//!   above `c1-c2`, measured: benchmarks/strategies/README.md.
//!
//! Every result passes [`verify_sequence`], the independent feasibility check.

mod c1;
mod insertion;
mod relocate;
mod step;
mod verify;

pub use c1::{c1_entries, component1};
pub use step::{Coarsening, NestedStep, TRIAL_MU};
pub use verify::{sequence_costs, verify_sequence, Costs};

use crate::budget::Termination;
use crate::kinematics::{Joints, Metric};
use crate::nested::{nested_rba, NestedCounts, NestedSettings, Problem};
use crate::task::{Dir, EntryPoint, Scenario};
use crate::tspn::Budget;
use crate::{Error, Result};
use std::str::FromStr;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// A solution strategy (Section 2.4; Table 7.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Strategy {
    /// Component1 alone: CIH + 2-Opt, middle of the window, nearest IK solution (Section 7.2).
    C1,
    /// Component1 → Component2: `c1`, then the Nested RBA (Section 2.4).
    C1C2,
    /// Component1 + Component2: CIH with the Nested RBA as its constricting step (Section 2.4).
    C1PlusC2,
}

/// The strategy names accepted by [`Strategy::from_str`].
pub const STRATEGY_NAMES: [&str; 3] = ["c1", "c1-c2", "c1+c2"];

impl Strategy {
    /// `"c1"`, `"c1-c2"`, `"c1+c2"`.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::C1 => "c1",
            Strategy::C1C2 => "c1-c2",
            Strategy::C1PlusC2 => "c1+c2",
        }
    }
}

impl FromStr for Strategy {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "c1" => Ok(Strategy::C1),
            "c1-c2" => Ok(Strategy::C1C2),
            "c1+c2" => Ok(Strategy::C1PlusC2),
            _ => Err(Error::invalid(
                "strategy",
                None,
                s,
                "unknown strategy; use c1, c1-c2 or c1+c2",
            )),
        }
    }
}

/// Parses a metric name: `cspace` (C-space distance, rad) or `time` (PTP time, s).
pub fn parse_metric(s: &str) -> Result<Metric> {
    match s.trim().to_ascii_lowercase().as_str() {
        "cspace" => Ok(Metric::CSpaceDistance),
        "time" => Ok(Metric::PtpTime),
        _ => Err(Error::invalid(
            "metric",
            None,
            s,
            "unknown metric; use cspace or time",
        )),
    }
}

/// The name of a metric for output.
pub fn metric_name(m: &Metric) -> &'static str {
    match m {
        Metric::CSpaceDistance => "cspace",
        Metric::PtpTime => "time",
        _ => "other",
    }
}

/// Settings of [`sequence`].
#[derive(Debug, Clone)]
pub struct SequenceSettings {
    /// The strategy.
    pub strategy: Strategy,
    /// Nested RBA settings, including the metric and the stopping rule.
    pub nested: NestedSettings,
    /// Seed of random choices.
    pub seed: u64,
    /// Stage accuracies of `c1+c2`'s constricting step (default: full accuracy).
    pub coarsening: Coarsening,
}

impl SequenceSettings {
    /// Defaults for `strategy` and `metric`.
    pub fn new(strategy: Strategy, metric: Metric) -> Self {
        SequenceSettings {
            strategy,
            nested: NestedSettings::new(metric),
            seed: 0,
            coarsening: Coarsening::FULL,
        }
    }
}

/// One entry of a result, in visiting order.
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceEntry {
    /// Task index (file order).
    pub task: usize,
    /// Parameter on the task's nominal path.
    pub k: f64,
    /// Tool-tip target, world frame, m.
    pub point: [f64; 3],
    /// Orientation angles (a, b, c) in the neighbourhood frame, rad.
    pub angles: [f64; 3],
    /// Direction of processing.
    pub direction: Dir,
    /// Entry configuration, rad.
    pub q: Joints,
    /// Exit configuration, rad.
    pub q_exit: Joints,
}

/// The result of [`sequence`].
#[derive(Debug, Clone)]
pub struct SequenceResult {
    /// The strategy that ran.
    pub strategy: Strategy,
    /// The metric optimised.
    pub metric: Metric,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Task indices in visiting order.
    pub order: Vec<usize>,
    /// The entries, in visiting order.
    pub entries: Vec<SequenceEntry>,
    /// Costs of the closed tour.
    pub costs: Costs,
    /// For `c1` and `c1-c2`: the costs of `c1`'s entries with layered-graph configurations.
    pub c1_layered: Option<Costs>,
    /// For `c1-c2` and `c1+c2`: the optimised metric's tour cost after construction (index 0) and after
    /// every Nested RBA iteration.
    pub history: Vec<f64>,
    /// Why the optimisation stopped.
    pub status: Termination,
    /// Work counters of Component2.
    pub counts: NestedCounts,
}

fn to_entries(s: &Scenario, eps: &[EntryPoint]) -> Result<Vec<SequenceEntry>> {
    eps.iter()
        .map(|e| {
            let task = &s.tasks[e.task];
            let (Some(q), Some(q_exit)) = (e.q, e.q_exit) else {
                return Err(Error::Infeasible(format!(
                    "task {} ({}) has no reachable entry",
                    e.task, task.name
                )));
            };
            let p = e.point(task);
            Ok(SequenceEntry {
                task: e.task,
                k: e.k,
                point: [p.x, p.y, p.z],
                angles: e.angles,
                direction: e.dir,
                q,
                q_exit,
            })
        })
        .collect()
}

/// Runs `settings.strategy` on `scenario`; interruptible through `stop`.
pub fn sequence(
    scenario: &Scenario,
    settings: &SequenceSettings,
    stop: Option<&AtomicBool>,
) -> Result<SequenceResult> {
    sequence_filtered(scenario, settings, stop, None)
}

/// [`sequence`] whose Component2 accepts only entries that pass `filter` (besides their tracking).
pub fn sequence_filtered(
    scenario: &Scenario,
    settings: &SequenceSettings,
    stop: Option<&AtomicBool>,
    filter: Option<crate::nested::EntryFilter<'_>>,
) -> Result<SequenceResult> {
    sequence_scored(scenario, settings, stop, filter, None)
}

/// [`sequence_filtered`] whose Component2 also counts each entry's own cost `penalty` (see
/// [`crate::nested::EntryPenalty`]); `c1` ignores it.
pub fn sequence_scored(
    scenario: &Scenario,
    settings: &SequenceSettings,
    stop: Option<&AtomicBool>,
    filter: Option<crate::nested::EntryFilter<'_>>,
    penalty: Option<crate::nested::EntryPenalty<'_>>,
) -> Result<SequenceResult> {
    settings.nested.metric.validate()?;
    if let Some(t) = settings.nested.time_limit {
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::invalid(
                "time_limit",
                None,
                t,
                "must be a positive number of seconds",
            ));
        }
    }
    let t0 = Instant::now();
    let mut problem = Problem::new(&scenario.cell, &scenario.tasks, settings.nested.clone());
    problem.filter = filter;
    problem.penalty = penalty;
    let metric = settings.nested.metric.clone();
    let (eps, c1_layered, history, status, counts) = match settings.strategy {
        Strategy::C1 | Strategy::C1C2 => {
            let order = component1(scenario)?;
            let c1 = c1_entries(scenario, &order)?;
            if settings.strategy == Strategy::C1 {
                let mut c = NestedCounts::default();
                let layered = crate::nested::layered::layered_configurations(&problem, &c1, &mut c)
                    .map(|(l, _)| sequence_costs(scenario, &l));
                let cost = problem.tour_cost(&c1);
                (c1, layered, vec![cost], Termination::Converged, c)
            } else {
                let res = nested_rba(&problem, &c1, stop);
                let layered = res
                    .layered_entries
                    .as_ref()
                    .map(|l| sequence_costs(scenario, l));
                (res.entries, layered, res.history, res.status, res.counts)
            }
        }
        Strategy::C1PlusC2 => {
            let step = NestedStep::new(scenario, &problem, settings.coarsening, stop)?;
            let budget = Budget::new(settings.nested.time_limit, stop);
            let tour = insertion::cih_nested(&step, &budget);
            // Final polish, as CIH's closing mRBA in Component1: the Nested RBA on the constructed sequence
            // (layered-graph configurations, then the stages) with what is left of the budget; then the
            // or-opt local search over the order with the robot metric (`strategy/relocate.rs`).
            let polish = || {
                let mut p = problem.clone();
                p.settings.time_limit = settings
                    .nested
                    .time_limit
                    .map(|t| (t - budget.elapsed()).max(1e-3));
                p
            };
            let first = nested_rba(&polish(), &tour.places, stop);
            let mut history = vec![problem.objective(&tour.places)];
            history.extend_from_slice(&first.history[1..]);
            let mut c = first.counts;
            let (res, moved) = relocate::relocate(&step, polish, first, &budget, stop);
            history.extend_from_slice(&moved.history);
            c.add(&moved.counts);
            c.add(&step.counts());
            let status = budget.reason().unwrap_or(res.status);
            (res.entries, None, history, status, c)
        }
    };
    let entries = to_entries(scenario, &eps)?;
    let costs = sequence_costs(scenario, &eps);
    Ok(SequenceResult {
        strategy: settings.strategy,
        metric,
        seconds: t0.elapsed().as_secs_f64(),
        order: entries.iter().map(|e| e.task).collect(),
        entries,
        costs,
        c1_layered,
        history,
        status,
        counts,
    })
}
