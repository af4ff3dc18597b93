//! The independent feasibility check of a sequence and the costs of Table 7.4.

use super::SequenceResult;
use crate::geometry::Point;
use crate::kinematics::{rotation_angle, Metric};
use crate::task::{angles_of, track_exit, EntryPoint, Scenario, TrackSettings, WINDOW_TOLERANCE};

/// The three costs of a closed tour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Costs {
    /// Closed tour length of the flange positions, m.
    pub cartesian_m: f64,
    /// Sum of the PTP times of the supporting motions (each `q_exit` → next `q`), s.
    pub time_s: f64,
    /// Sum of their C-space distances, rad.
    pub cspace_rad: f64,
}

/// The costs of a sequence of reachable entries (∞ where an entry is unreachable).
pub fn sequence_costs(s: &Scenario, eps: &[EntryPoint]) -> Costs {
    let n = eps.len();
    let r = s.cell.robot();
    let mut c = Costs {
        cartesian_m: 0.0,
        time_s: 0.0,
        cspace_rad: 0.0,
    };
    for i in 0..n {
        let (a, b) = (&eps[i], &eps[(i + 1) % n]);
        match (a.q, a.q_exit, b.q) {
            (Some(qa), Some(xa), Some(qb)) => {
                let (pa, pb) = (
                    s.cell.flange(&qa).translation.vector,
                    s.cell.flange(&qb).translation.vector,
                );
                c.cartesian_m += (pa - pb).norm();
                c.time_s += r.metric(&Metric::PtpTime, &xa, &qb);
                c.cspace_rad += r.metric(&Metric::CSpaceDistance, &xa, &qb);
            }
            _ => {
                return Costs {
                    cartesian_m: f64::INFINITY,
                    time_s: f64::INFINITY,
                    cspace_rad: f64::INFINITY,
                }
            }
        }
    }
    c
}

/// Checks a result against the scenario, independently of how it was found: the order is a permutation;
/// every `q` and `q_exit` is within the joint limits; FK(`q_exit`) = FK(`q`) for closed contours and
/// points; FK(`q`) puts the tool tip on the task's nominal path within the position tolerance + 1e-6 m,
/// at the reported point, with the tool axis inside the orientation window of the neighbourhood at the
/// reported `k`; tracking the task from `q` ends in `q_exit`; the reported costs equal recomputed ones
/// (relative 1e-9). Returns the first violation.
pub fn verify_sequence(s: &Scenario, r: &SequenceResult) -> std::result::Result<(), String> {
    let n = s.tasks.len();
    let mut seen = vec![false; n];
    for e in &r.entries {
        if e.task >= n || seen[e.task] {
            return Err(format!("order: task {} repeated or out of range", e.task));
        }
        seen[e.task] = true;
    }
    if seen.iter().any(|x| !x) || r.order.len() != n {
        return Err("order: not every task is visited".into());
    }
    let robot = s.cell.robot();
    let mut eps = Vec::with_capacity(n);
    for (j, e) in r.entries.iter().enumerate() {
        let task = &s.tasks[e.task];
        let who = format!("entry {j} (task {} {})", e.task, task.name);
        if !robot.within_limits(&e.q) || !robot.within_limits(&e.q_exit) {
            return Err(format!(
                "{who}: a configuration is outside the joint limits"
            ));
        }
        let (f, fx) = (s.cell.flange(&e.q), s.cell.flange(&e.q_exit));
        let closes = task.k_is_free() || matches!(task.kind, crate::task::TaskKind::Point { .. });
        if closes
            && ((f.translation.vector - fx.translation.vector).norm() > 1e-9
                || rotation_angle(&f.rotation, &fx.rotation) > 1e-9)
        {
            return Err(format!("{who}: FK(q_exit) differs from FK(q)"));
        }
        let tip = s.cell.tip(&e.q);
        let tol = task.tolerance.radius() + 1e-6;
        let d = task.distance(&tip);
        if d > tol {
            return Err(format!(
                "{who}: the tool tip is {d:.3e} m from the task (tolerance {tol:.3e})"
            ));
        }
        let (nominal, m_w) = task.frame(e.k, e.direction);
        if (tip - nominal).norm() > tol {
            return Err(format!(
                "{who}: the tool tip is {:.3e} m from the point at k",
                (tip - nominal).norm()
            ));
        }
        if (tip - Point::from(e.point)).norm() > 1e-6 {
            return Err(format!("{who}: the reported point is not the tool tip"));
        }
        let ang = angles_of(&f.rotation, &m_w);
        if !task.window.contains(&ang, WINDOW_TOLERANCE) {
            return Err(format!(
                "{who}: the tool axis is outside the orientation window ({ang:?} rad)"
            ));
        }
        let mut ep = EntryPoint::new(e.task, e.k, [0.0; 3], e.angles, e.direction);
        // The offset is what puts the tip where it is, in M_w.
        let off = m_w.transpose() * (tip - nominal);
        ep.offset = [off.x, off.y, off.z];
        ep.angles = ang;
        match track_exit(&s.cell, task, &ep, &e.q, &TrackSettings::default()) {
            Some(t) if (0..6).all(|i| (t.q_exit[i] - e.q_exit[i]).abs() <= 1e-6) => {}
            _ => {
                return Err(format!(
                    "{who}: processing the task from q does not end in q_exit"
                ))
            }
        }
        ep.q = Some(e.q);
        ep.q_exit = Some(e.q_exit);
        eps.push(ep);
    }
    let c = sequence_costs(s, &eps);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs());
    if !(close(c.cartesian_m, r.costs.cartesian_m)
        && close(c.time_s, r.costs.time_s)
        && close(c.cspace_rad, r.costs.cspace_rad))
    {
        return Err(format!("costs: reported {:?}, recomputed {:?}", r.costs, c));
    }
    Ok(())
}
