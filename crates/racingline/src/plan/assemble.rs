//! Stages 4 and 5 of a plan: the supporting motions between the effective motions, and the whole cycle
//! as one uniformly sampled trajectory with its segments and cost summary.

use super::cycle::CycleCost;
use super::run::Run;
use super::{Plan, PlanCost, PlanSegment, PlanStatus, PlanTask, SegmentKind};
use crate::kinematics::Joints;
use crate::motion::{ptp_trajectory, CspaceTrajectory};
use crate::task::Scenario;
use crate::Result;

/// The plan of `run` from its tasks in visiting order and the costs of its cycle and of the baseline.
pub(super) fn assemble_plan(
    run: Run,
    tasks: Vec<PlanTask>,
    c_plan: CycleCost,
    c_base: CycleCost,
) -> Result<Plan> {
    let (scenario, settings, dt) = (run.scenario, run.settings, run.dt);
    let home = scenario.cell.home;
    let (trajectory, segments, segment_of) = assemble(scenario, &tasks, &home, dt)?;
    let effective_time = segments
        .iter()
        .filter(|s| s.kind == SegmentKind::Effective)
        .map(|s| (s.end + 1 - s.start) as f64 * dt)
        .sum();
    let max_jerk = tasks
        .iter()
        .filter_map(|t| t.effective.as_ref())
        .map(|e| e.final_max_jerk)
        .fold(0.0, f64::max);
    let nominal_max_jerk = tasks
        .iter()
        .filter_map(|t| t.effective.as_ref())
        .map(|e| e.initial_max_jerk)
        .fold(0.0, f64::max);
    let cycle_time = (trajectory.len() - 1) as f64 * dt;
    Ok(Plan {
        strategy: settings.sequence.strategy,
        status: if run.interrupted {
            PlanStatus::Interrupted
        } else {
            PlanStatus::Complete
        },
        notes: run.notes,
        seconds: run.clock.elapsed().as_secs_f64(),
        home,
        tasks,
        segments,
        trajectory,
        segment_of,
        cost: PlanCost {
            metric: settings.sequence.nested.metric.clone(),
            plan: c_plan,
            c1: c_base,
            effective_time,
            cycle_time,
            max_jerk,
            nominal_max_jerk,
        },
    })
}

type Assembled = (CspaceTrajectory, Vec<PlanSegment>, Vec<usize>);

fn assemble(s: &Scenario, tasks: &[PlanTask], home: &Joints, dt: f64) -> Result<Assembled> {
    let robot = s.cell.robot();
    let mut tr = CspaceTrajectory {
        dt,
        q: vec![*home],
        qd: vec![[0.0; 6]],
        qdd: vec![[0.0; 6]],
        qddd: vec![[0.0; 6]],
    };
    let mut segments: Vec<PlanSegment> = Vec::new();
    let mut segment_of = vec![0usize];
    let mut at = *home;
    let mut from = "home".to_string();
    let mut push =
        |tr: &mut CspaceTrajectory, part: &CspaceTrajectory, skip_first: bool, seg: PlanSegment| {
            let k0 = usize::from(skip_first);
            let start = if segments.is_empty() { 0 } else { tr.len() };
            tr.q.extend_from_slice(&part.q[k0..]);
            tr.qd.extend_from_slice(&part.qd[k0..]);
            tr.qdd.extend_from_slice(&part.qdd[k0..]);
            tr.qddd.extend_from_slice(&part.qddd[k0..]);
            let end = tr.len() - 1;
            segment_of.resize(end + 1, segments.len());
            segments.push(PlanSegment { start, end, ..seg });
        };
    for (i, t) in tasks.iter().enumerate() {
        let name = s.tasks[t.task].name.clone();
        let q = t.entry.q.expect("entries of a plan are reachable");
        let ptp = ptp_trajectory(robot, &at, &q, dt);
        let seg = PlanSegment {
            kind: SegmentKind::Supporting,
            motion: "ptp",
            task: None,
            from: from.clone(),
            to: name.clone(),
            start: 0,
            end: 0,
        };
        push(&mut tr, &ptp, false, seg);
        at = q;
        if let Some(e) = &t.effective {
            let seg = PlanSegment {
                kind: SegmentKind::Effective,
                motion: e.motion.name(),
                task: Some(i),
                from: name.clone(),
                to: name.clone(),
                start: 0,
                end: 0,
            };
            push(&mut tr, &e.trajectory, true, seg);
            at = *tr.q.last().expect("non-empty");
        }
        from = name;
    }
    let ptp = ptp_trajectory(robot, &at, home, dt);
    let seg = PlanSegment {
        kind: SegmentKind::Supporting,
        motion: "ptp",
        task: None,
        from,
        to: "home".into(),
        start: 0,
        end: 0,
    };
    push(&mut tr, &ptp, false, seg);
    Ok((tr, segments, segment_of))
}
