//! The three nested stages of the Nested RBA (Section 5.3.3), for one entry between fixed neighbours:
//! the supporting motions it touches are `prev_exit → q` and `q_exit → next`, so the change of the
//! sequence cost (GetSequenceCost) is the change of this local cost.

use super::{Deadline, NestedCounts, Problem};
use crate::kinematics::Joints;
use crate::task::{Dir, EntryPoint};

/// Moves Stage 2 takes at one step size before it halves the steps anyway: along the valley where `k` and
/// the offset along the tangent trade against each other the cost falls by tiny amounts for thousands of
/// moves at the finest step (measured: minutes of CPU for `c1+c2` on the dashboard casing).
const MOVES_PER_LEVEL: usize = 10;

/// Relative margin a candidate must beat the current cost by to count as an improvement.
const IMPROVE_RTOL: f64 = 1e-12;

fn better(c: f64, cur: f64) -> bool {
    c < cur - IMPROVE_RTOL * (1.0 + cur.abs())
}

/// Stage 3, OptimizeConfiguration (Algorithm 5.4): GetGoal, every IK solution, the one with the least
/// `cost(prev_exit, q) + cost(q_exit, next)`. Sets `ep.q` / `ep.q_exit` and returns that cost; ∞ (and no
/// configuration) when the goal is unreachable or no solution leaves room for the task.
pub fn optimize_configuration(
    p: &Problem<'_>,
    ep: &mut EntryPoint,
    prev_exit: &Joints,
    next: &Joints,
    counts: &mut NestedCounts,
) -> f64 {
    counts.configurations += 1;
    let task = &p.tasks[ep.task];
    let goal = ep.goal(task, p.cell.tool_length);
    let mut best = (f64::INFINITY, None, None);
    for sol in p.goal_solutions(&goal).iter() {
        let c0 = p.cost(prev_exit, &sol.q);
        if c0 >= best.0 {
            continue;
        }
        let Some(x) = p.exit_of_solution(ep, &sol, counts) else {
            continue;
        };
        let c = c0 + p.cost(&x, next);
        if c < best.0 {
            best = (c, Some(sol.q), Some(x));
        }
    }
    ep.q = best.1;
    ep.q_exit = best.2;
    best.0
}

/// The local cost of `ep` as it stands (∞ if unreachable).
pub fn local_cost(p: &Problem<'_>, ep: &EntryPoint, prev_exit: &Joints, next: &Joints) -> f64 {
    match (ep.q, ep.q_exit) {
        (Some(q), Some(x)) => p.cost(prev_exit, &q) + p.cost(&x, next),
        _ => f64::INFINITY,
    }
}

/// Stage 2, OptimizePose (Algorithm 5.3): pattern search over the free offset axes and a, b, c from the
/// entry's current values (clamped into the window), first steps half the window per angle and half the
/// tolerance radius per offset; in every round each variable is tried at ± its step (a value outside its
/// bounds halves that step, line 14), the best improving move is taken, and all steps are halved when none
/// improves (line 19) or after [`MOVES_PER_LEVEL`] moves at one step size; stops when every step is below its accuracy. When the result fails the coarse
/// tracking ([`Problem::plausible`]), the start pose is returned with its best configuration.
pub fn optimize_pose(
    p: &Problem<'_>,
    start: &EntryPoint,
    prev_exit: &Joints,
    next: &Joints,
    counts: &mut NestedCounts,
) -> (EntryPoint, f64) {
    counts.poses += 1;
    let (ep, c) = pattern_search(p, start, prev_exit, next, counts);
    if !c.is_finite() || p.plausible(&ep, counts) {
        return (ep, c);
    }
    // The searched pose fails the coarse tracking: keep the start pose, with its best configuration.
    let mut e = start.clone();
    let c = optimize_configuration(p, &mut e, prev_exit, next, counts);
    (e, c)
}

fn pattern_search(
    p: &Problem<'_>,
    start: &EntryPoint,
    prev_exit: &Joints,
    next: &Joints,
    counts: &mut NestedCounts,
) -> (EntryPoint, f64) {
    let task = &p.tasks[start.task];
    let w = task.window;
    let mut ep = start.clone();
    for i in 0..3 {
        let [lo, hi] = w.bounds(i);
        ep.angles[i] = ep.angles[i].clamp(lo, hi);
    }
    if !task.tolerance.contains(&ep.offset, 1e-12) {
        ep.offset = [0.0; 3];
    }
    let mut cost = optimize_configuration(p, &mut ep, prev_exit, next, counts);
    // Variables: 0..3 angles, 3.. offsets (axis index).
    let mut vars: Vec<(usize, f64, f64)> = Vec::with_capacity(6); // (var, step, accuracy)
    for i in 0..3 {
        let [lo, hi] = w.bounds(i);
        if hi > lo {
            vars.push((i, 0.5 * (hi - lo), p.settings.angle_accuracy));
        }
    }
    for (axis, step) in task.tolerance.free_axes() {
        if step > 0.0 {
            vars.push((3 + axis, step, p.settings.position_accuracy));
        }
    }
    let mut guard = 0;
    let mut round: Vec<(EntryPoint, f64)> = Vec::with_capacity(12);
    let mut moves = 0;
    while vars.iter().any(|v| v.1 >= v.2) && guard < 10_000 {
        guard += 1;
        round.clear();
        for v in vars.iter_mut() {
            let (var, step, acc) = *v;
            if step < acc {
                continue;
            }
            for sign in [-1.0, 1.0] {
                let mut cand = ep.clone();
                let inside = if var < 3 {
                    cand.angles[var] += sign * step;
                    let [lo, hi] = w.bounds(var);
                    cand.angles[var] >= lo && cand.angles[var] <= hi
                } else {
                    cand.offset[var - 3] += sign * step;
                    task.tolerance.contains(&cand.offset, 1e-12)
                };
                if !inside {
                    v.1 *= 0.5;
                    continue;
                }
                let c = optimize_configuration(p, &mut cand, prev_exit, next, counts);
                if better(c, cost) {
                    round.push((cand, c));
                }
            }
        }
        round.sort_by(|a, b| a.1.total_cmp(&b.1));
        let best = round.drain(..).next();
        match best {
            Some((e, c)) if moves < MOVES_PER_LEVEL => {
                ep = e;
                cost = c;
                moves += 1;
            }
            Some((e, c)) => {
                ep = e;
                cost = c;
                moves = 0;
                vars.iter_mut().for_each(|v| v.1 *= 0.5);
            }
            None => {
                moves = 0;
                vars.iter_mut().for_each(|v| v.1 *= 0.5);
            }
        }
    }
    (ep, cost)
}

/// Stage 1, OptimizeNeighborhood (Algorithm 5.2): tries `k ± Δk` (wrapping around a closed contour), each
/// with Stage 2, and returns the first improving entry (verified by full tracking) with its local cost
/// (plus its [`Problem::penalty_of`], which decides with it);
/// halves `Δk` otherwise until it is below the accuracy, or the two costs stop changing (rollback:
/// `None`, the entry is unchanged). Tasks whose `k` is not free run Stage 2 only. Where the task allows
/// both directions, the first round also tries the other direction at the current `k`.
pub fn optimize_neighborhood(
    p: &Problem<'_>,
    ep: &EntryPoint,
    prev_exit: &Joints,
    next: &Joints,
    deadline: &Deadline<'_>,
    counts: &mut NestedCounts,
) -> Option<(EntryPoint, f64)> {
    counts.neighbourhoods += 1;
    let task = &p.tasks[ep.task];
    let cur = local_cost(p, ep, prev_exit, next) + p.penalty_of(ep);
    let accept = |cands: &mut Vec<(EntryPoint, f64)>,
                  counts: &mut NestedCounts|
     -> Option<(EntryPoint, f64)> {
        cands.sort_by(|a, b| a.1.total_cmp(&b.1));
        for (e, c) in cands.drain(..) {
            // The penalty is ≥ 0: no candidate after one whose supporting cost alone is no gain can win.
            if !better(c, cur) {
                break;
            }
            if !p.verify(&e, counts) {
                counts.rejected += 1;
                continue;
            }
            let total = c + p.penalty_of(&e);
            if better(total, cur) {
                return Some((e, total));
            }
        }
        None
    };
    let mut cands = Vec::with_capacity(3);
    // The other direction at the current k, from the middle of the window.
    if task.direction.allowed().len() == 2 {
        let mut flipped = ep.clone();
        flipped.dir = if ep.dir == Dir::Ccw {
            Dir::Cw
        } else {
            Dir::Ccw
        };
        flipped.angles = task.window.middle();
        cands.push(optimize_pose(p, &flipped, prev_exit, next, counts));
    }
    if !task.k_is_free() {
        cands.push(optimize_pose(p, ep, prev_exit, next, counts));
        return accept(&mut cands, counts);
    }
    let len = task.length().max(1e-12);
    let dk_min = p.settings.k_accuracy / len;
    let mut dk = p.settings.k_step;
    let mut last = (f64::NAN, f64::NAN);
    while dk >= dk_min && !deadline.expired() {
        let mut minus = ep.clone();
        minus.k = (ep.k - dk).rem_euclid(1.0);
        let mut plus = ep.clone();
        plus.k = (ep.k + dk).rem_euclid(1.0);
        let (m, pl) = pose_pair(p, (&minus, &plus), prev_exit, next, counts);
        let costs = (m.1, pl.1);
        cands.push(m);
        cands.push(pl);
        if let Some(r) = accept(&mut cands, counts) {
            return Some(r);
        }
        if costs == last {
            break;
        }
        last = costs;
        dk *= 0.5;
    }
    None
}

/// Stage 2 from two starts, on two threads when [`super::NestedSettings::parallel`] is set (the same
/// results and counts as one after the other).
fn pose_pair(
    p: &Problem<'_>,
    (a, b): (&EntryPoint, &EntryPoint),
    prev_exit: &Joints,
    next: &Joints,
    counts: &mut NestedCounts,
) -> ((EntryPoint, f64), (EntryPoint, f64)) {
    if !p.settings.parallel {
        let ra = optimize_pose(p, a, prev_exit, next, counts);
        let rb = optimize_pose(p, b, prev_exit, next, counts);
        return (ra, rb);
    }
    let mut counts_b = NestedCounts::default();
    let pair = std::thread::scope(|s| {
        let hb = s.spawn(|| optimize_pose(p, b, prev_exit, next, &mut counts_b));
        let ra = optimize_pose(p, a, prev_exit, next, counts);
        (ra, hb.join().expect("Stage 2 thread panicked"))
    });
    counts.add(&counts_b);
    pair
}
