//! The exit configuration of a task by continuous IK tracking of its processing path.
//!
//! From the entry configuration `q`, the tool follows the nominal path with the entry's offset and angles
//! held in the moving frame `M_w` (for a closed contour `k → k ± 1`, one full revolution of the frame).
//! Each sample is solved by IK and continued by the nearest solution on the same branch; consecutive
//! samples are at most [`TrackSettings::max_rotation`] and [`TrackSettings::max_step`] apart: the path
//! starts with one sample per `max_rotation` of a revolution, intervals too long are bisected, and
//! intervals short enough but turned too far (a tight arc; the tangent jump at a sharp corner) are
//! interpolated in pose. Tracking fails — the entry is
//! unreachable — when a sample has no solution on the branch within the limits, or the nearest one is more
//! than [`TrackSettings::max_joint_step`] away (a wrist singularity on the way).

use super::entry::{Cell, EntryPoint};
use super::model::{Task, TaskKind};
use super::window::get_goal;
use crate::kinematics::{rotation_angle, Joints};
use nalgebra::{Isometry3, Vector3};
use std::f64::consts::TAU;

/// Sampling of the tracked path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSettings {
    /// Largest flange rotation between samples, rad.
    pub max_rotation: f64,
    /// Largest flange displacement between samples, m.
    pub max_step: f64,
    /// Largest joint change between samples, rad.
    pub max_joint_step: f64,
}

impl Default for TrackSettings {
    /// 5° and 1 cm between samples, at most 0.25 rad per joint: the independent check's settings.
    fn default() -> Self {
        TrackSettings {
            max_rotation: 5f64.to_radians(),
            max_step: 0.01,
            max_joint_step: 0.25,
        }
    }
}

impl TrackSettings {
    /// What the solvers use: the default with at most 0.2 rad per joint, a margin so that an entry the
    /// solver accepts never fails the check's 0.25 rad by roundoff near a singularity (measured: with the
    /// same threshold on both sides, one entry in about a hundred accepted flipped).
    pub fn solver() -> Self {
        TrackSettings {
            max_joint_step: 0.2,
            ..TrackSettings::default()
        }
    }
    /// The coarse filter of the Nested RBA's Stage 2: 20° and 10 cm between samples, 0.8 rad per joint.
    pub fn coarse() -> Self {
        TrackSettings {
            max_rotation: 20f64.to_radians(),
            max_step: 0.1,
            max_joint_step: 0.8,
        }
    }
}

/// What tracking found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracked {
    /// The exit configuration, rad.
    pub q_exit: Joints,
    /// IK calls made.
    pub ik_calls: usize,
}

struct Tracker<'a> {
    cell: &'a Cell,
    task: &'a Task,
    ep: &'a EntryPoint,
    s: TrackSettings,
    ik_calls: usize,
}

impl Tracker<'_> {
    fn goal(&self, t: f64) -> Isometry3<f64> {
        let (p, m) = self.task.along(self.ep.k, self.ep.dir, t);
        get_goal(
            &(p + m * Vector3::from(self.ep.offset)),
            &m,
            &self.ep.angles,
            self.cell.tool_length,
        )
    }
    fn nearest(&mut self, g: &Isometry3<f64>, q: &Joints) -> Option<Joints> {
        self.ik_calls += 1;
        let branch = self.cell.robot().branch(q);
        let mut best: Option<(f64, Joints)> = None;
        for sol in self.cell.ik(g) {
            if sol.branch != branch {
                continue;
            }
            let jump = (0..6).map(|i| (sol.q[i] - q[i]).abs()).fold(0.0, f64::max);
            if jump <= self.s.max_joint_step && best.map_or(true, |(b, _)| jump < b) {
                best = Some((jump, sol.q));
            }
        }
        best.map(|(_, q)| q)
    }
    fn advance(
        &mut self,
        t0: f64,
        g0: &Isometry3<f64>,
        t1: f64,
        g1: &Isometry3<f64>,
        q: Joints,
    ) -> Option<Joints> {
        let rot = rotation_angle(&g0.rotation, &g1.rotation);
        let dist = (g1.translation.vector - g0.translation.vector).norm();
        if rot <= self.s.max_rotation && dist <= self.s.max_step {
            return self.nearest(g1, &q);
        }
        if dist <= self.s.max_step || t1 - t0 < 1e-9 {
            // Close enough in position but turned further (a tight arc, or the tangent jump at a sharp
            // corner): interpolate the pose, a few mm off the path at most, instead of bisecting.
            let m = (rot / self.s.max_rotation)
                .max(dist / self.s.max_step)
                .ceil()
                .min(1e4) as usize;
            let mut q = q;
            for j in 1..=m {
                let f = j as f64 / m as f64;
                let g = g0.lerp_slerp(g1, f);
                q = self.nearest(&g, &q)?;
            }
            return Some(q);
        }
        let tm = 0.5 * (t0 + t1);
        let gm = self.goal(tm);
        let q = self.advance(t0, g0, tm, &gm, q)?;
        self.advance(tm, &gm, t1, g1, q)
    }
}

/// Tracks the processing of `ep` from the entry configuration `q` and returns the exit configuration, or
/// `None` when the path leaves the joint limits or its branch. Point tasks exit where they enter.
pub fn track_exit(
    cell: &Cell,
    task: &Task,
    ep: &EntryPoint,
    q: &Joints,
    s: &TrackSettings,
) -> Option<Tracked> {
    if matches!(task.kind, TaskKind::Point { .. }) {
        return Some(Tracked {
            q_exit: *q,
            ik_calls: 0,
        });
    }
    let mut tr = Tracker {
        cell,
        task,
        ep,
        s: *s,
        ik_calls: 0,
    };
    // One sample per max_rotation of a full revolution, at least 8.
    let n = ((std::f64::consts::TAU / s.max_rotation).ceil() as usize).max(8);
    let mut g0 = tr.goal(0.0);
    let mut cur = *q;
    for j in 1..=n {
        let (t0, t1) = ((j - 1) as f64 / n as f64, j as f64 / n as f64);
        let g1 = tr.goal(t1);
        cur = tr.advance(t0, &g0, t1, &g1, cur)?;
        g0 = g1;
    }
    Some(Tracked {
        q_exit: cur,
        ik_calls: tr.ik_calls,
    })
}

/// For a closed contour: the joint winding `(q_exit − q) / 2π`, one integer per joint, found by tracking;
/// `None` if tracking fails or the difference is not a whole number of turns.
pub fn winding(
    cell: &Cell,
    task: &Task,
    ep: &EntryPoint,
    q: &Joints,
    s: &TrackSettings,
) -> Option<[i8; 6]> {
    let t = track_exit(cell, task, ep, q, s)?;
    let mut w = [0i8; 6];
    for i in 0..6 {
        let turns = (t.q_exit[i] - q[i]) / TAU;
        if (turns - turns.round()).abs() * TAU > 1e-6 {
            return None;
        }
        w[i] = turns.round() as i8;
    }
    Some(w)
}

/// `q + 2π · w`.
pub fn apply_winding(q: &Joints, w: &[i8; 6]) -> Joints {
    std::array::from_fn(|i| q[i] + TAU * f64::from(w[i]))
}
