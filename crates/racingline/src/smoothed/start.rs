//! The start of the Smoothed RBA: the via parameters, IK along the nominal path on one branch from the
//! entry (to the exit), and the start path — the nominal path, or, when it exceeds a velocity or
//! acceleration bound, the path the repair phase of [`super::smooth_until`] starts from — with the search
//! key that ranks feasible paths by their jerk and infeasible ones by their limit excess.

use nalgebra::{Isometry3, Vector3};

use super::task::{SmoothTask, Via};
use super::trajectory::{ik_nearest, Evaluation, Evaluator};
use super::MAX_VIA_STEP;
use crate::kinematics::{Joints, Robot};
use crate::motion::MotionLaw;
use crate::{Error, Result};

/// IK of every via on one branch, from `entry` (each the nearest continuation of its predecessor).
pub fn chain_ik(robot: &Robot, poses: &[Isometry3<f64>], entry: &Joints) -> Option<Vec<Joints>> {
    let mut out = Vec::with_capacity(poses.len());
    let mut prev = *entry;
    for p in poses {
        let q = ik_nearest(robot, p, &prev, MAX_VIA_STEP)?;
        out.push(q);
        prev = q;
    }
    Some(out)
}

/// `(q1 − q0) / 2π` per joint if every difference is a whole number of turns (to 1e-6 rad): for a closed
/// contour the exit configuration is the entry one with A6 (mostly) one turn further.
pub fn winding(q0: &Joints, q1: &Joints) -> Option<[i32; 6]> {
    let mut w = [0i32; 6];
    for i in 0..6 {
        let turns = (q1[i] - q0[i]) / std::f64::consts::TAU;
        if (turns - turns.round()).abs() * std::f64::consts::TAU > 1e-6 {
            return None;
        }
        w[i] = turns.round() as i32;
    }
    Some(w)
}

/// The tool tip in the TCP (`tool0`) frame: R along z for a contour task, the TCP itself for an arc.
pub fn tip_offset(task: &SmoothTask) -> Vector3<f64> {
    if task.is_closed() {
        Vector3::new(0.0, 0.0, task.hood.nominal_length)
    } else {
        Vector3::zeros()
    }
}

/// The via parameters `k_j = j / m`.
pub fn via_params(m: usize) -> Vec<f64> {
    (0..=m).map(|j| j as f64 / m as f64).collect()
}

/// The via parameters of [`SmoothSettings::via_spacing`] `w` under `law`.
pub fn via_params_spaced(m: usize, law: &MotionLaw, w: f64) -> Vec<f64> {
    let w = w.clamp(0.0, 1.0);
    let mut ks: Vec<f64> = (0..=m)
        .map(|j| {
            let u = j as f64 / m as f64;
            if w == 0.0 {
                u
            } else {
                (1.0 - w) * u + w * law.eval(u * law.duration()).s
            }
        })
        .collect();
    ks[0] = 0.0;
    ks[m] = 1.0;
    ks
}

/// Entry configurations to try when none is given: every IK solution of the first via pose.
pub fn entry_candidates(robot: &Robot, via: &Via) -> Vec<Joints> {
    robot
        .ik(&via.pose(&via.nominal()))
        .into_iter()
        .map(|s| s.q)
        .collect()
}

/// The nominal path's via configurations and evaluation from the best feasible entry (or `entry`).
pub fn nominal_start(
    robot: &Robot,
    task: &SmoothTask,
    ev: &mut Evaluator,
    m: usize,
    entry: Option<Joints>,
    exit: Option<Joints>,
) -> Result<(Vec<Joints>, Evaluation)> {
    start_path(robot, task, ev, &via_params(m), entry, exit, (false, false))
}

/// Velocity or acceleration excess of an infeasible start path is scored as this factor times its worst
/// limit ratio, above any jerk: the pattern search first moves the path inside the relaxation until it
/// is within the limits (repair), then minimises the jerk (see [`smooth_until`]).
pub const INFEASIBLE_SCALE: f64 = 1e12;

/// A path outside the guard (graded, see [`Evaluator::set_graded`]) is scored as this factor times one
/// plus the sum of its excesses over the arc samples, above every path inside it: the repair phase first
/// moves the path into the relaxation (e.g. the knife turning late at a tight corner: the spline between
/// the start path's vias, each in its window, overshoots the window of `c`), then within the limits, then
/// minimises the jerk.
pub const GUARD_SCALE: f64 = 1e18;

/// The search key of an evaluation: `(max jerk, L8)` when feasible; `(INFEASIBLE_SCALE · ratio, ∞)` for a
/// velocity or acceleration violation; `(∞, ∞)` otherwise (position limits, degenerate or outside).
pub(super) fn search_key(e: &Evaluation) -> (f64, f64) {
    if e.feasible() {
        (e.max_jerk, e.l8)
    } else if e.outside > 0.0 && e.max_jerk.is_finite() {
        (GUARD_SCALE * (1.0 + e.outside_sum), f64::INFINITY)
    } else {
        match e.violation {
            Some(v)
                if v.kind != crate::motion::LimitKind::Position
                    && e.max_jerk.is_finite()
                    && e.outside == 0.0 =>
            {
                (
                    (INFEASIBLE_SCALE * v.ratio).min(0.5 * GUARD_SCALE),
                    f64::INFINITY,
                )
            }
            _ => (f64::INFINITY, f64::INFINITY),
        }
    }
}

/// The message for a path that exceeds a velocity or acceleration bound at the law's duration.
pub(super) fn too_short(dur: f64, v: &crate::motion::Violation, what: &str) -> Error {
    let scale = match v.kind {
        crate::motion::LimitKind::Velocity => v.ratio,
        _ => v.ratio.sqrt(),
    };
    Error::invalid(
        "duration",
        None,
        format!("{} s", (dur * 1000.0).round() / 1000.0),
        format!(
            "too short for the joint limits along {what} ({v}); try a duration of at least {:.2} s",
            dur * scale * 1.05
        ),
    )
}

/// [`nominal_start`]; with `repair.0`, a start path that exceeds velocity or acceleration bounds, with
/// `repair.1` one that leaves the guard between its via points, is returned (infeasible) instead of an
/// error, for the search to repair (into the guard first, then into the limits).
#[allow(clippy::too_many_arguments)]
pub(super) fn start_path(
    robot: &Robot,
    task: &SmoothTask,
    ev: &mut Evaluator,
    ks: &[f64],
    entry: Option<Joints>,
    exit: Option<Joints>,
    (repair, repair_outside): (bool, bool),
) -> Result<(Vec<Joints>, Evaluation)> {
    let repair_outside = repair && repair_outside;
    task.validate()?;
    let m = ks.len().saturating_sub(1);
    if m < 3 {
        return Err(Error::invalid(
            "vias",
            None,
            m,
            "at least 3 via intervals are needed",
        ));
    }
    let vias = task.discretise_at(ks);
    let poses: Vec<_> = vias.iter().map(|v| v.pose(&v.nominal())).collect();
    let entries = match entry {
        Some(q) => vec![q],
        None => entry_candidates(robot, &vias[0]),
    };
    if entries.is_empty() {
        return Err(Error::task_infeasible(
            &task.name,
            "the entry pose is unreachable",
        ));
    }
    let mut best: Option<(Vec<Joints>, Evaluation)> = None;
    let mut least_bad: Option<(Vec<Joints>, Evaluation)> = None;
    let mut worst_violation = None;
    let mut outside = false;
    let mut least_outside: Option<(Vec<Joints>, Evaluation)> = None;
    ev.set_graded(repair_outside);
    for q0 in entries {
        let Some(q_via) = chain_ik(robot, &poses, &q0) else {
            continue;
        };
        if task.is_closed() && winding(&q_via[0], &q_via[m]).is_none() {
            // The exit pose equals the entry pose: the configurations must differ by whole turns.
            continue;
        }
        if let Some(qe) = exit {
            let d = (0..6)
                .map(|i| (q_via[m][i] - qe[i]).abs())
                .fold(0.0, f64::max);
            if d > 1e-6 {
                continue;
            }
        }
        let e = ev.evaluate(&q_via)?;
        if repair_outside && e.outside > 0.0 && search_key(&e).0.is_finite() {
            if least_outside
                .as_ref()
                .map_or(true, |(_, b)| search_key(&e) < search_key(b))
            {
                least_outside = Some((q_via, e));
            }
            outside = true;
            continue;
        }
        if e.feasible() {
            if best.as_ref().map_or(true, |(_, b)| e.max_jerk < b.max_jerk) {
                best = Some((q_via, e));
            }
        } else if e.outside > 0.0 {
            outside = true;
        } else if let Some(v) = e.violation {
            worst_violation = Some(v);
            if search_key(&e).0.is_finite()
                && least_bad
                    .as_ref()
                    .map_or(true, |(_, b)| search_key(&e) < search_key(b))
            {
                least_bad = Some((q_via, e));
            }
        } else {
            outside = true;
        }
    }
    ev.set_graded(false);
    match (best, worst_violation) {
        (Some(b), _) => Ok(b),
        (None, Some(_)) if repair && least_bad.is_some() => Ok(least_bad.expect("checked")),
        (None, _) if least_outside.is_some() => Ok(least_outside.expect("checked")),
        (None, Some(v)) if v.kind != crate::motion::LimitKind::Position => {
            Err(too_short(ev.law().duration(), &v, "the nominal path"))
        }
        (None, Some(v)) => Err(Error::task_infeasible(
            &task.name,
            format!("the nominal path leaves the joint limits ({v})"),
        )),
        (None, None) if outside => Err(Error::BetweenVias {
            task: task.name.clone(),
            vias: m + 1,
        }),
        (None, None) => {
            Err(Error::task_infeasible(
                &task.name,
                format!(
                "no IK branch follows the nominal path from the entry within the joint limits{}",
                if exit.is_some() { " to the given exit configuration" } else { "" }
            ),
            ))
        }
    }
}
