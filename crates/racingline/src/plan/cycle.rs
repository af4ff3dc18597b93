//! From a closed tour of entries to the robot's cycle: the program starts and ends at the home
//! configuration, so the tour is opened between two consecutive tasks — where replacing that supporting
//! motion by the two motions to and from home costs least.

use crate::kinematics::{Joints, Metric, Robot};
use crate::strategy::SequenceEntry;

/// Costs of one sequence as a closed tour and as a cycle from home, in the metric and in PTP time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleCost {
    /// Closed tour (Table 7.4): every motion from a task's exit to the next task's entry, the last back to
    /// the first; in the metric.
    pub tour: f64,
    /// The cycle home → first task … last task → home; in the metric.
    pub cycle: f64,
    /// The cycle's PTP time, s.
    pub cycle_time: f64,
    /// Index in the tour of the task the cycle starts with.
    pub first: usize,
}

/// The supporting motions of a cycle, in order: (from, to) configurations.
pub fn supporting_motions(
    entries: &[SequenceEntry],
    first: usize,
    home: &Joints,
) -> Vec<(Joints, Joints)> {
    let n = entries.len();
    let mut out = Vec::with_capacity(n + 1);
    let mut prev = *home;
    for i in 0..n {
        let e = &entries[(first + i) % n];
        out.push((prev, e.q));
        prev = e.q_exit;
    }
    out.push((prev, *home));
    out
}

/// The best way to open the closed tour `entries` at home, and its costs.
pub fn open_at_home(
    robot: &Robot,
    metric: &Metric,
    entries: &[SequenceEntry],
    home: &Joints,
) -> CycleCost {
    let n = entries.len();
    let edge = |a: &Joints, b: &Joints| robot.metric(metric, a, b);
    let tour = closed_tour(robot, metric, entries);
    let mut best = (f64::INFINITY, 0);
    for j in 0..n {
        let last = &entries[(j + n - 1) % n];
        let c = tour - edge(&last.q_exit, &entries[j].q)
            + edge(home, &entries[j].q)
            + edge(&last.q_exit, home);
        if c < best.0 - 1e-12 {
            best = (c, j);
        }
    }
    let first = best.1;
    let rotated: Vec<SequenceEntry> = (0..n).map(|i| entries[(first + i) % n].clone()).collect();
    CycleCost {
        first,
        ..cycle_cost(robot, metric, &rotated, home)
    }
}

/// The cheapest cycle from home that visits the tasks in `order` (task indices), taking for each task one
/// of its `candidates[task]` entries, opened at the best rotation: a dynamic programme over the
/// positions with the entry choice as state. Returns the entries in cycle order and the cycle's cost in
/// the metric; `None` when a task has no candidate.
pub fn best_cycle(
    robot: &Robot,
    metric: &Metric,
    order: &[usize],
    candidates: &[Vec<SequenceEntry>],
    home: &Joints,
) -> Option<(Vec<SequenceEntry>, f64)> {
    best_cycle_by(order, candidates, home, &|a, b| robot.metric(metric, a, b))
}

/// [`best_cycle`] with the supporting motions' costs given by `edge` (from, to) — e.g. the metric with
/// the true costs of the detours planned so far.
pub fn best_cycle_by(
    order: &[usize],
    candidates: &[Vec<SequenceEntry>],
    home: &Joints,
    edge: &dyn Fn(&Joints, &Joints) -> f64,
) -> Option<(Vec<SequenceEntry>, f64)> {
    let n = order.len();
    if n == 0 || order.iter().any(|&t| candidates[t].is_empty()) {
        return None;
    }
    let mut best: Option<(Vec<SequenceEntry>, f64)> = None;
    for r in 0..n {
        let tasks: Vec<usize> = (0..n).map(|i| order[(r + i) % n]).collect();
        // cost[i][c]: cheapest from home through position i ending with candidate c; back-pointers.
        let mut cost: Vec<f64> = candidates[tasks[0]]
            .iter()
            .map(|e| edge(home, &e.q))
            .collect();
        let mut back: Vec<Vec<usize>> = vec![vec![0; cost.len()]];
        for i in 1..n {
            let (prev, cur) = (&candidates[tasks[i - 1]], &candidates[tasks[i]]);
            let mut next = vec![f64::INFINITY; cur.len()];
            let mut ptr = vec![0; cur.len()];
            for (c, e) in cur.iter().enumerate() {
                for (p, f) in prev.iter().enumerate() {
                    let v = cost[p] + edge(&f.q_exit, &e.q);
                    if v < next[c] {
                        next[c] = v;
                        ptr[c] = p;
                    }
                }
            }
            cost = next;
            back.push(ptr);
        }
        let last = &candidates[tasks[n - 1]];
        let (mut c, total) = (0..last.len())
            .map(|c| (c, cost[c] + edge(&last[c].q_exit, home)))
            .fold((0, f64::INFINITY), |b, x| if x.1 < b.1 { x } else { b });
        if best.as_ref().is_some_and(|(_, b)| total >= *b - 1e-12) {
            continue;
        }
        let mut picked = vec![0; n];
        for i in (0..n).rev() {
            picked[i] = c;
            c = back[i][c];
        }
        let entries = (0..n)
            .map(|i| candidates[tasks[i]][picked[i]].clone())
            .collect();
        best = Some((entries, total));
    }
    best
}

/// The closed tour of `entries` in the metric: each exit to the next entry, the last back to the first.
fn closed_tour(robot: &Robot, metric: &Metric, entries: &[SequenceEntry]) -> f64 {
    let n = entries.len();
    (0..n)
        .map(|i| robot.metric(metric, &entries[i].q_exit, &entries[(i + 1) % n].q))
        .sum()
}

/// The costs of `entries` taken as a cycle in the given order (the first is visited first).
pub fn cycle_cost(
    robot: &Robot,
    metric: &Metric,
    entries: &[SequenceEntry],
    home: &Joints,
) -> CycleCost {
    let edge = |a: &Joints, b: &Joints| robot.metric(metric, a, b);
    let tour = closed_tour(robot, metric, entries);
    let motions = supporting_motions(entries, 0, home);
    let cycle = motions.iter().map(|(a, b)| edge(a, b)).sum();
    let cycle_time = motions.iter().map(|(a, b)| robot.ptp_time(a, b)).sum();
    CycleCost {
        tour,
        cycle,
        cycle_time,
        first: 0,
    }
}
