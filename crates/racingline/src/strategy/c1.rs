//! Component1 for robot tasks and the `c1` baseline's configurations (Section 7.2).

use crate::geometry::{PointRegion, Shape};
use crate::kinematics::metrics::cspace_distance;
use crate::task::{track_exit, EntryPoint, Scenario, TaskKind, TrackSettings};
use crate::tspn::{solve, SolveSettings};
use crate::{Error, Result};
use nalgebra::Point3;

/// CIH + 2-Opt (Table 7.4's Component1) on the tool-tip positions: the order and one point per task.
pub fn component1(s: &Scenario) -> Result<Vec<(usize, Point3<f64>)>> {
    let regions: Vec<Shape> = s
        .tasks
        .iter()
        .map(|t| match &t.kind {
            TaskKind::Contour(c) => Shape::Contour(c.clone()),
            TaskKind::Segment { from, .. } => {
                Shape::Point(PointRegion::new_3d(from.x, from.y, from.z))
            }
            TaskKind::Point { at, .. } => Shape::Point(PointRegion::new_3d(at.x, at.y, at.z)),
        })
        .collect();
    if regions.len() == 1 {
        return Ok(vec![(
            0,
            Point3::from(crate::geometry::Region::center(&regions[0])),
        )]);
    }
    let settings = SolveSettings {
        algorithm: "cih+2opt".parse()?,
        ..SolveSettings::default()
    };
    let r = solve(&regions, &settings)?;
    Ok(r.order
        .iter()
        .zip(&r.points)
        .map(|(&t, p)| (t, Point3::from(*p)))
        .collect())
}

/// The `c1` entries: each point with the window's middle orientation, and, in tour order from the home
/// configuration, the direction and IK solution closest in joint space to the previous exit configuration
/// whose processing tracks within the limits.
pub fn c1_entries(s: &Scenario, order: &[(usize, Point3<f64>)]) -> Result<Vec<EntryPoint>> {
    let mut prev = s.cell.home;
    let mut out = Vec::with_capacity(order.len());
    let track = TrackSettings::solver();
    for &(t, p) in order {
        let task = &s.tasks[t];
        let k = task.param_of(&p.coords);
        let mut cands = Vec::new();
        for &dir in task.direction.allowed() {
            let ep = EntryPoint::new(t, k, [0.0; 3], task.window.middle(), dir);
            for sol in s.cell.ik(&ep.goal(task, s.cell.tool_length)) {
                cands.push((cspace_distance(&prev, &sol.q), ep.clone(), sol.q));
            }
        }
        cands.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut chosen = None;
        for (_, mut ep, q) in cands {
            if let Some(tr) = track_exit(&s.cell, task, &ep, &q, &track) {
                ep.q = Some(q);
                ep.q_exit = Some(tr.q_exit);
                chosen = Some(ep);
                break;
            }
        }
        let ep = match chosen.or_else(|| s.reachable_entry(t)) {
            Some(ep) => ep,
            None => {
                return Err(Error::Infeasible(format!(
                    "task {t} ({}) is unreachable",
                    task.name
                )))
            }
        };
        prev = ep.q_exit.expect("reachable");
        out.push(ep);
    }
    Ok(out)
}
