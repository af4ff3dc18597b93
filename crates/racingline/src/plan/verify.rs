//! The independent check of a plan: recomputed from the trajectory and the scenario, not from what the
//! planner believes.

use super::{exit_of, tool_robot, Plan, SegmentKind};
use crate::kinematics::LIMIT_TOLERANCE;
use crate::task::Scenario;

/// Relative slack on the velocity and acceleration bounds.
const BOUND_SLACK: f64 = 1e-6;
/// Slack on the position relaxation, m.
const POSITION_SLACK: f64 = 1e-6;

/// Checks `plan` against `scenario`; the first violation found:
/// - the segments partition the samples in time order, `segment_of` agrees, samples 0 and last are home;
/// - every sample is within the joint position limits and the velocity and acceleration bounds, and no
///   joint moves further between two samples than its speed bound allows;
/// - each task's supporting segment ends in its entry configuration, whose tool tip (forward kinematics)
///   lies on the task's nominal path within its position relaxation; its effective segment ends in its
///   exit configuration, and the tool tip stays within the relaxation at every sample of it;
/// - every task of the scenario is visited exactly once.
pub fn verify_plan(scenario: &Scenario, plan: &Plan) -> std::result::Result<(), String> {
    let tr = &plan.trajectory;
    let n = tr.len();
    if n == 0
        || tr.qd.len() != n
        || tr.qdd.len() != n
        || tr.qddd.len() != n
        || plan.segment_of.len() != n
    {
        return Err("the trajectory's arrays differ in length".into());
    }
    let mut next = 0;
    for (j, s) in plan.segments.iter().enumerate() {
        if s.start != next || s.end < s.start || s.end >= n {
            return Err(format!(
                "segment {j} covers {}..={}, expected to start at {next}",
                s.start, s.end
            ));
        }
        if plan.segment_of[s.start..=s.end].iter().any(|&x| x != j) {
            return Err(format!("segment_of disagrees with segment {j}"));
        }
        next = s.end + 1;
    }
    if next != n {
        return Err(format!("the segments end at sample {next} of {n}"));
    }
    let close = |a: &[f64; 6], b: &[f64; 6], tol: f64| (0..6).all(|i| (a[i] - b[i]).abs() <= tol);
    if !close(&tr.q[0], &plan.home, 1e-12) || !close(&tr.q[n - 1], &plan.home, 1e-12) {
        return Err("the cycle does not start and end at home".into());
    }
    let robot = scenario.cell.robot();
    let spec = robot.spec();
    for k in 0..n {
        if !robot.within_limits(&tr.q[k]) {
            return Err(format!(
                "sample {k}: q = {:?} outside the joint limits",
                tr.q[k]
            ));
        }
        for i in 0..6 {
            if tr.qd[k][i].abs() > spec.max_velocity[i] * (1.0 + BOUND_SLACK) {
                return Err(format!(
                    "sample {k}: joint {} velocity {} > {}",
                    i + 1,
                    tr.qd[k][i],
                    spec.max_velocity[i]
                ));
            }
            if tr.qdd[k][i].abs() > spec.max_acceleration[i] * (1.0 + BOUND_SLACK) {
                return Err(format!(
                    "sample {k}: joint {} acceleration {} > {}",
                    i + 1,
                    tr.qdd[k][i],
                    spec.max_acceleration[i]
                ));
            }
            if k > 0
                && (tr.q[k][i] - tr.q[k - 1][i]).abs()
                    > spec.max_velocity[i] * tr.dt * (1.0 + BOUND_SLACK) + LIMIT_TOLERANCE
            {
                return Err(format!(
                    "samples {} → {k}: joint {} jumps by {}",
                    k - 1,
                    i + 1,
                    tr.q[k][i] - tr.q[k - 1][i]
                ));
            }
        }
    }
    let tip_robot = tool_robot(scenario).map_err(|e| e.to_string())?;
    let mut seen = vec![false; scenario.tasks.len()];
    for (idx, t) in plan.tasks.iter().enumerate() {
        let task = scenario
            .tasks
            .get(t.task)
            .ok_or(format!("task index {} out of range", t.task))?;
        if std::mem::replace(&mut seen[t.task], true) {
            return Err(format!("task {} is visited twice", task.name));
        }
        let q = t
            .entry
            .q
            .ok_or(format!("task {}: no entry configuration", task.name))?;
        let radius = task.tolerance.radius() + POSITION_SLACK;
        let tip = tip_robot.fk(&q).translation.vector;
        let d = task.distance(&tip);
        if d > radius {
            return Err(format!(
                "task {}: the entry's tool tip is {d:.6} m from the nominal path",
                task.name
            ));
        }
        let effective = plan.segments.iter().position(|s| s.task == Some(idx));
        let arrival = match effective {
            Some(j) if j > 0 => plan.segments[j - 1].end,
            Some(_) => {
                return Err(format!(
                    "task {}: no supporting motion before it",
                    task.name
                ))
            }
            None => plan
                .segments
                .iter()
                .filter(|s| s.kind == SegmentKind::Supporting && s.to == task.name)
                .map(|s| s.end)
                .next()
                .ok_or(format!("task {}: no motion reaches it", task.name))?,
        };
        if !close(&tr.q[arrival], &q, 1e-9) {
            return Err(format!(
                "task {}: the supporting motion ends at {:?}, not the entry {:?}",
                task.name, tr.q[arrival], q
            ));
        }
        if let Some(j) = effective {
            let s = &plan.segments[j];
            if !close(&tr.q[s.end], &exit_of(t), 1e-9) {
                return Err(format!(
                    "task {}: the effective motion does not end in the exit configuration",
                    task.name
                ));
            }
            for k in s.start..=s.end {
                let p = tip_robot.fk(&tr.q[k]).translation.vector;
                let d = task.distance(&p);
                if d > radius {
                    return Err(format!(
                        "task {}: sample {k}: the tool tip is {d:.6} m from the nominal path",
                        task.name
                    ));
                }
            }
        }
    }
    if let Some(i) = seen.iter().position(|s| !s) {
        return Err(format!("task {} is not visited", scenario.tasks[i].name));
    }
    Ok(())
}
