//! Component2: the Nested RBA (Chapter 5 of the dissertation) — entry poses and robot configurations for
//! a fixed task sequence, minimising a robot metric of the supporting motions.
//!
//! - [`layered`]: the initial configurations: every IK solution of every entry point (both directions of
//!   processing where the task allows it) as a layered graph, and the cheapest closed walk that picks one
//!   configuration per entry, by dynamic programming over the cycle (Section 5.3.2; run once).
//! - [`stages`]: Stage 3 OptimizeConfiguration (Algorithm 5.4), Stage 2 OptimizePose (Algorithm 5.3:
//!   pattern search over the free position offsets and a, b, c inside their bounds, steps halved when no
//!   move improves), Stage 1 OptimizeNeighborhood (Algorithm 5.2: steps on k with halving, first
//!   improvement returned, rollback otherwise).
//! - `ik_cache`: Stage 3's bounded memo of IK solutions per goal pose (bit for bit: a hit returns what
//!   IK would), shared by Stage 1's two threads ([`Problem::goal_solutions`]).
//! - [`nested_rba`]: the main loop (Algorithm 5.1) with a stopping rule by iterations, time budget or a
//!   sweep without improvement; [`NestedResult`] carries the cost per iteration and evaluation counts.
//!
//! Costs ([`Problem`]): every supporting motion from one entry's `q_exit` to the next entry's `q`, with a
//! [`Metric`] (C-space distance or PTP time); an unreachable entry costs ∞ and is never returned. The tour
//! cost never increases: a stage keeps a candidate only when it is strictly cheaper.
//!
//! # Exit configurations in the inner loop (measured decision)
//! Tracking a contour costs 100–400 IK calls (0.4–1.5 ms); Stage 3 runs hundreds of thousands of times.
//! The inner loop therefore uses the *winding* of the task: `q_exit = q + 2π·w`, where `w` (whole turns
//! per joint, mostly `±1` on A6) is found once per task, direction and configuration branch by full
//! tracking ([`crate::task::winding`]) and checked against the joint limits for each candidate. Every
//! entry a stage accepts is verified by full tracking from its `q`; a candidate whose tracked exit differs
//! from `q + 2π·w` or leaves the limits is rejected (counted in [`NestedCounts::rejected`]). So every
//! returned `q_exit` is a tracked one. The winding alone is not enough for a strongly tilted tool: turning
//! it about the normal sweeps the tool axis round a cone, which can pass through the forearm axis (a wrist
//! flip) or drive A4 past its limit. Measured on the plastic cover with `c1+c2`, whose start entries are far
//! apart, every candidate the winding rule accepted with a lean of 30–50° failed full tracking, so Stage 2
//! checks its result by a coarse tracking ([`Problem::plausible`], 20° steps, 26–80 IK calls) and keeps its
//! start pose when that fails. Measured on the dashboard casing: searching again with the check on every
//! move gave the same C-space result (6.614 rad) at 30 coarse trackings per Stage 2 instead of one, four
//! times the run time, so the cheaper rule stays.

mod ik_cache;
pub mod layered;
pub mod stages;

pub use crate::budget::Termination;
use crate::kinematics::{IkSolution, Joints, Metric};
use crate::task::{
    apply_winding, track_exit, winding, Cell, Dir, EntryPoint, Task, TaskKind, TrackSettings,
};
use std::sync::atomic::AtomicBool;

/// Settings of the Nested RBA.
#[derive(Debug, Clone, PartialEq)]
pub struct NestedSettings {
    /// The cost of a supporting motion.
    pub metric: Metric,
    /// Main-loop iterations (one iteration optimises every entry once); `None`: until converged.
    pub iterations: Option<usize>,
    /// Wall-clock budget, s.
    pub time_limit: Option<f64>,
    /// Accuracy: stop when an iteration lowers the tour cost by less than `accuracy × cost` (relative;
    /// 0 disables the rule).
    pub accuracy: f64,
    /// First step on `k` of Stage 1 (fraction of the contour).
    pub k_step: f64,
    /// Smallest step on `k`, as an arc length, m.
    pub k_accuracy: f64,
    /// Smallest angle step of Stage 2, rad.
    pub angle_accuracy: f64,
    /// Smallest position step of Stage 2, m.
    pub position_accuracy: f64,
    /// Tracking of exit configurations.
    pub track: TrackSettings,
    /// Check accepted entries by the coarse tracking only ([`Problem::plausible`]): for trial work whose
    /// result is thrown away (CIH's trial insertions in `c1+c2`), never for returned entries.
    pub coarse_verify: bool,
    /// Run Stage 1's two trial neighbours (`k − Δk`, `k + Δk`) on two threads. The result is the same
    /// either way (both are always searched, in full, and the same one is kept); only the wall time
    /// differs. Default: on where the machine has two or more cores.
    pub parallel: bool,
}

impl NestedSettings {
    /// Defaults for `metric`: at most 100 iterations, stop below a relative gain of 1e-3 per iteration,
    /// first k step 1/4, accuracies 0.1 mm on k, 1e-4 rad, 10 µm.
    pub fn new(metric: Metric) -> Self {
        NestedSettings {
            metric,
            iterations: Some(100),
            time_limit: None,
            accuracy: 1e-3,
            k_step: 0.25,
            k_accuracy: 1e-4,
            angle_accuracy: 1e-4,
            position_accuracy: 1e-5,
            track: TrackSettings::solver(),
            coarse_verify: false,
            parallel: std::thread::available_parallelism().is_ok_and(|n| n.get() >= 2),
        }
    }
}

/// Work counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NestedCounts {
    /// Stage 3 evaluations (one GetGoal + IK each).
    pub configurations: usize,
    /// Stage 2 runs.
    pub poses: usize,
    /// Stage 1 runs.
    pub neighbourhoods: usize,
    /// Full trackings of exit configurations.
    pub trackings: usize,
    /// Coarse trackings (the pattern search's filter).
    pub coarse_trackings: usize,
    /// Accepted-looking candidates rejected by full tracking.
    pub rejected: usize,
    /// Full trackings that reached the end but at an exit other than the winding's `q + 2π·w` (the rest of
    /// the failed trackings left the limits or the branch on the way).
    pub mismatched: usize,
    /// Checks of accepted-looking candidates (full or, for trial work, coarse tracking) that failed on
    /// the way: a sample without a solution on the branch within the limits, or a joint jump past the
    /// tracking's bound (a wrist singularity).
    pub untracked: usize,
    /// Entries put to the [`Problem::filter`].
    pub filtered: usize,
    /// Entries the filter rejected.
    pub rejected_by_filter: usize,
}

impl NestedCounts {
    /// Adds `o` into `self`.
    pub fn add(&mut self, o: &NestedCounts) {
        self.configurations += o.configurations;
        self.poses += o.poses;
        self.neighbourhoods += o.neighbourhoods;
        self.trackings += o.trackings;
        self.coarse_trackings += o.coarse_trackings;
        self.filtered += o.filtered;
        self.rejected_by_filter += o.rejected_by_filter;
        self.rejected += o.rejected;
        self.mismatched += o.mismatched;
        self.untracked += o.untracked;
    }
}

/// The result of [`nested_rba`].
#[derive(Debug, Clone)]
pub struct NestedResult {
    /// The entries, in sequence order, every one reachable (unless `feasible` is false).
    pub entries: Vec<EntryPoint>,
    /// Closed-tour cost of the input. With a [`Problem::penalty`] this and the other costs of the result
    /// are the objective, [`Problem::objective`]: the tour cost plus the entries' own costs.
    pub input_cost: f64,
    /// Cost after the layered-graph configurations.
    pub layered_cost: f64,
    /// The entries with the layered-graph configurations (`None` if the graph had an empty layer).
    pub layered_entries: Option<Vec<EntryPoint>>,
    /// Final cost.
    pub cost: f64,
    /// Cost after the layered graph (index 0) and after every iteration.
    pub history: Vec<f64>,
    /// Main-loop iterations run.
    pub iterations: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Why it stopped ([`crate::budget::Termination`], the one vocabulary). An infeasible input (some
    /// entry without a reachable configuration, see `feasible`) ends at once as `Converged`: no move of
    /// the stages can make an unreachable tour reachable.
    pub status: Termination,
    /// Whether every entry has a reachable configuration (the cost is finite). Infeasibility is an
    /// outcome, not a way of stopping.
    pub feasible: bool,
    /// Work counters.
    pub counts: NestedCounts,
}

/// The wall-clock budget and stop flag of the Nested RBA: the same type as the sequencing solvers'.
pub use crate::tspn::Budget as Deadline;

/// An extra test an entry must pass to be accepted (after its tracking), e.g. that the task's effective
/// motion from it stays within the joint limits at the process's speed (the planner's, [`crate::plan`]).
#[derive(Clone, Copy)]
pub struct EntryFilter<'a>(pub &'a (dyn Fn(&EntryPoint) -> bool + Sync));

impl std::fmt::Debug for EntryFilter<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("EntryFilter(..)")
    }
}

/// A cost of an entry itself, added to the cost of its two supporting motions: `≥ 0`, `∞` for an entry
/// that must not be taken. The planner's `plan.effective_weight` ([`crate::plan`]) makes it a weight times
/// the max jerk of the task's effective motion from the entry (the Smoothed RBA's start path), so that
/// Component2 chooses entries with Component3 in view. The Nested RBA asks it only for entries it is about
/// to accept (Stage 1's candidates whose supporting cost alone is an improvement) and for the tour's
/// current entries, so the closure should remember its answers.
#[derive(Clone, Copy)]
pub struct EntryPenalty<'a>(pub &'a (dyn Fn(&EntryPoint) -> f64 + Sync));

impl std::fmt::Debug for EntryPenalty<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("EntryPenalty(..)")
    }
}

/// The optimisation problem: the cell, the tasks, the metric and the cached windings.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    /// Robot and tool.
    pub cell: &'a Cell,
    /// Tasks, indexed by [`EntryPoint::task`].
    pub tasks: &'a [Task],
    /// Settings.
    pub settings: NestedSettings,
    /// Entries that fail this filter are not accepted (see [`Problem::verify`]).
    pub filter: Option<EntryFilter<'a>>,
    /// The cost of an entry itself (`None`: none; see [`EntryPenalty`]).
    pub penalty: Option<EntryPenalty<'a>>,
    /// Per task, the winding of each (direction, branch): index `8 · dir + branch` (a table, not a hash
    /// map: Stage 3 looks one up for every IK solution).
    windings: Vec<[Option<[i8; 6]>; 16]>,
    /// Stage 3's memo of IK solutions per goal pose ([`ik_cache`]).
    ik_cache: ik_cache::IkCache,
}

/// The slot of (direction, branch index) in [`Problem`]'s winding table.
fn winding_slot(dir: Dir, branch: usize) -> usize {
    8 * usize::from(dir == Dir::Cw) + branch
}

impl<'a> Problem<'a> {
    /// The problem for `tasks`; finds the winding of every contour, direction and branch by tracking from
    /// entries at k = 0, 1/4, 1/2, 3/4 in the middle of the window.
    pub fn new(cell: &'a Cell, tasks: &'a [Task], settings: NestedSettings) -> Self {
        let mut windings = vec![[None; 16]; tasks.len()];
        for (t, task) in tasks.iter().enumerate() {
            if !matches!(task.kind, TaskKind::Contour(_)) {
                continue;
            }
            for &dir in task.direction.allowed() {
                for k in [0.0, 0.25, 0.5, 0.75] {
                    let ep = EntryPoint::new(t, k, [0.0; 3], task.window.middle(), dir);
                    for sol in cell.ik(&ep.goal(task, cell.tool_length)) {
                        let slot = &mut windings[t][winding_slot(dir, sol.branch.index())];
                        if slot.is_some() {
                            continue;
                        }
                        *slot = winding(cell, task, &ep, &sol.q, &settings.track);
                    }
                }
            }
        }
        Problem {
            cell,
            tasks,
            settings,
            filter: None,
            penalty: None,
            windings,
            ik_cache: ik_cache::IkCache::default(),
        }
    }
    /// Every IK solution of the flange pose `goal` that the cell accepts ([`Cell::ik`]), from Stage 3's
    /// memo when the same pose (bit for bit) was solved before.
    pub fn goal_solutions(&self, goal: &nalgebra::Isometry3<f64>) -> std::sync::Arc<[IkSolution]> {
        self.ik_cache.solutions(self.cell, goal)
    }
    /// How many [`Problem::goal_solutions`] lookups the memo answered and how many it solved afresh.
    pub fn goal_solution_stats(&self) -> (usize, usize) {
        self.ik_cache.stats()
    }
    /// The metric between two configurations.
    #[inline]
    pub fn cost(&self, from: &Joints, to: &Joints) -> f64 {
        self.cell.robot().metric(&self.settings.metric, from, to)
    }
    /// Cost of the supporting motion from `a` to `b` (∞ if either is unreachable).
    pub fn edge(&self, a: &EntryPoint, b: &EntryPoint) -> f64 {
        match (a.q_exit, b.q) {
            (Some(x), Some(q)) => self.cost(&x, &q),
            _ => f64::INFINITY,
        }
    }
    /// Closed-tour cost of a sequence (∞ if any entry is unreachable).
    pub fn tour_cost(&self, eps: &[EntryPoint]) -> f64 {
        let n = eps.len();
        (0..n).map(|i| self.edge(&eps[i], &eps[(i + 1) % n])).sum()
    }
    /// The cost of `ep` itself ([`Problem::penalty`]; 0 without one or for an unreachable entry).
    pub fn penalty_of(&self, ep: &EntryPoint) -> f64 {
        match self.penalty {
            Some(f) if ep.is_reachable() => (f.0)(ep),
            _ => 0.0,
        }
    }
    /// What the Nested RBA minimises: the closed-tour cost plus every entry's [`Problem::penalty_of`].
    pub fn objective(&self, eps: &[EntryPoint]) -> f64 {
        let own: f64 = match self.penalty {
            Some(_) => eps.iter().map(|e| self.penalty_of(e)).sum(),
            None => 0.0,
        };
        self.tour_cost(eps) + own
    }
    /// The inner-loop exit configuration of `ep` entered in `q`: `q + 2π·w` for contours (within the
    /// limits), `q` for points, tracked for segments.
    pub fn exit_of(
        &self,
        ep: &EntryPoint,
        q: &Joints,
        counts: &mut NestedCounts,
    ) -> Option<Joints> {
        let branch = self.cell.robot().branch(q);
        self.exit_of_solution(ep, &IkSolution { q: *q, branch }, counts)
    }
    /// As [`Problem::exit_of`] for an IK solution, whose branch is known.
    #[inline]
    pub fn exit_of_solution(
        &self,
        ep: &EntryPoint,
        sol: &IkSolution,
        counts: &mut NestedCounts,
    ) -> Option<Joints> {
        let q = &sol.q;
        let task = &self.tasks[ep.task];
        match task.kind {
            TaskKind::Point { .. } => Some(*q),
            TaskKind::Segment { .. } => {
                counts.trackings += 1;
                track_exit(self.cell, task, ep, q, &self.settings.track).map(|t| t.q_exit)
            }
            TaskKind::Contour(_) => {
                let w = self.windings[ep.task][winding_slot(ep.dir, sol.branch.index())]?;
                let x = apply_winding(q, &w);
                self.cell.robot().within_limits(&x).then_some(x)
            }
        }
    }
    /// Coarse tracking of `ep` ([`TrackSettings::coarse`]): a cheap filter
    /// against entries whose processing crosses a wrist singularity or leaves the limits (a strongly tilted
    /// tool turning about the normal), run on each move of the pattern search. Full tracking still decides.
    pub fn plausible(&self, ep: &EntryPoint, counts: &mut NestedCounts) -> bool {
        let (Some(q), Some(x)) = (ep.q, ep.q_exit) else {
            return false;
        };
        let task = &self.tasks[ep.task];
        if !matches!(task.kind, TaskKind::Contour(_)) {
            return true;
        }
        counts.coarse_trackings += 1;
        match track_exit(self.cell, task, ep, &q, &TrackSettings::coarse()) {
            Some(t) => (0..6).all(|i| (t.q_exit[i] - x[i]).abs() <= 1e-6),
            None => false,
        }
    }
    /// Full tracking of `ep` from its `q`: whether the tracked exit is its `q_exit` (to 1e-6 rad); the
    /// coarse check instead when [`NestedSettings::coarse_verify`] is set.
    pub fn verify(&self, ep: &EntryPoint, counts: &mut NestedCounts) -> bool {
        let tracked = self.verify_tracking(ep, counts);
        if !tracked {
            return false;
        }
        match self.filter {
            None => true,
            Some(f) => {
                counts.filtered += 1;
                let ok = (f.0)(ep);
                if !ok {
                    counts.rejected_by_filter += 1;
                }
                ok
            }
        }
    }

    fn verify_tracking(&self, ep: &EntryPoint, counts: &mut NestedCounts) -> bool {
        if self.settings.coarse_verify {
            let ok = self.plausible(ep, counts);
            counts.untracked += usize::from(!ok);
            return ok;
        }
        let (Some(q), Some(x)) = (ep.q, ep.q_exit) else {
            return false;
        };
        let task = &self.tasks[ep.task];
        if matches!(task.kind, TaskKind::Point { .. }) {
            return q == x;
        }
        counts.trackings += 1;
        match track_exit(self.cell, task, ep, &q, &self.settings.track) {
            Some(t) => {
                let same = (0..6).all(|i| (t.q_exit[i] - x[i]).abs() <= 1e-6);
                counts.mismatched += usize::from(!same);
                same
            }
            None => {
                counts.untracked += 1;
                false
            }
        }
    }
}

/// Algorithm 5.1: Nested RBA on the sequence `input` (entries in visiting order).
///
/// Starts from the layered-graph configurations (never worse than `input`), then sweeps Stage 1 over
/// every entry until the iteration limit, the time budget, or a sweep that gains less than the accuracy.
/// The Nested RBA's cost often creeps on by small amounts for many iterations (the dissertation's Figure
/// 7.6; here: k and the offset along the tangent are nearly the same freedom, so the coordinate-wise search
/// zig-zags); on the plastic cover the cost after the iteration the 1e-3 rule stops at is within 2 % of the
/// cost after 100 iterations, at an eighth of the time.
pub fn nested_rba(
    problem: &Problem<'_>,
    input: &[EntryPoint],
    stop: Option<&AtomicBool>,
) -> NestedResult {
    let deadline = Deadline::new(problem.settings.time_limit, stop);
    let mut counts = NestedCounts::default();
    let input_cost = problem.objective(input);
    let layered = layered::layered_configurations(problem, input, &mut counts).map(|(l, c)| {
        let c = match problem.penalty {
            Some(_) => problem.objective(&l),
            None => c,
        };
        (l, c)
    });
    let (mut eps, layered_cost) = match &layered {
        Some((eps, c)) if *c <= input_cost => (eps.clone(), *c),
        _ => (input.to_vec(), input_cost),
    };
    let mut history = vec![layered_cost];
    let mut cost = layered_cost;
    let n = eps.len();
    let mut status = Termination::Converged;
    let mut iterations = 0;
    if n >= 2 && cost.is_finite() {
        loop {
            if problem.settings.iterations.is_some_and(|m| iterations >= m) {
                status = Termination::IterationLimit;
                break;
            }
            if let Some(t) = deadline.reason() {
                status = t;
                break;
            }
            iterations += 1;
            let mut improved = false;
            for i in 0..n {
                if deadline.expired() {
                    break;
                }
                let prev = eps[(i + n - 1) % n].q_exit.expect("reachable");
                let next = eps[(i + 1) % n].q.expect("reachable");
                if let Some((ep, _)) = stages::optimize_neighborhood(
                    problem,
                    &eps[i],
                    &prev,
                    &next,
                    &deadline,
                    &mut counts,
                ) {
                    eps[i] = ep;
                    improved = true;
                }
            }
            let now = problem.objective(&eps);
            debug_assert!(now <= cost + 1e-9 * (1.0 + cost));
            let gain = cost - now;
            cost = now;
            history.push(cost);
            if !improved || gain < problem.settings.accuracy * cost {
                // A sweep cut short by the deadline is not convergence.
                status = deadline.reason().unwrap_or(Termination::Converged);
                break;
            }
        }
    }
    NestedResult {
        entries: eps,
        input_cost,
        layered_cost,
        layered_entries: layered.map(|(l, _)| l),
        cost,
        history,
        iterations,
        seconds: deadline.elapsed(),
        status,
        feasible: cost.is_finite(),
        counts,
    }
}
