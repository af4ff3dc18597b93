//! The effective motion of one task of a plan: the Smoothed RBA from the task's entry (Component3), or
//! the nominal path at the entry's offset and orientation where the Smoothed RBA does not apply (open
//! segments, sphere or box relaxations) or is switched off, or a dwell at a point task.

use std::sync::atomic::AtomicBool;

use nalgebra::Vector3;

use super::settings::TaskMotion;
use crate::budget::{Termination, Work};
use crate::kinematics::Joints;
use crate::motion::{CspaceTrajectory, MotionLaw};
use super::start_paths::Staged;
use crate::smoothed::{chain_ik, Evaluator, SmoothSettings, SmoothTask};
use crate::task::{get_goal, Cell, EntryPoint, Relaxation, Task, TaskKind};
use crate::{Error, Result};

/// How the effective motion was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EffectiveMotion {
    /// The Smoothed RBA's trajectory.
    Smoothed,
    /// The nominal path through the entry's offset and orientation.
    Nominal,
    /// Standing still at a point task.
    Dwell,
}

impl EffectiveMotion {
    /// `smoothed`, `nominal`, `dwell`.
    pub fn name(self) -> &'static str {
        match self {
            EffectiveMotion::Smoothed => "smoothed",
            EffectiveMotion::Nominal => "nominal",
            EffectiveMotion::Dwell => "dwell",
        }
    }
}

/// One task's effective motion.
#[derive(Debug, Clone)]
pub struct Effective {
    /// How it was made.
    pub motion: EffectiveMotion,
    /// Sampled from the entry (`t = 0`, included) to the exit, at the plan's `dt`.
    pub trajectory: CspaceTrajectory,
    /// The law's name (`trapezoidal`, `min-jerk`, `sampled`; `dwell`).
    pub law: String,
    /// Processing time, s.
    pub duration: f64,
    /// Max jerk on the nominal path, rad/s³.
    pub initial_max_jerk: f64,
    /// Max jerk of `trajectory`, rad/s³.
    pub final_max_jerk: f64,
    /// Smoothed RBA iterations (0 otherwise).
    pub iterations: usize,
    /// `converged`, `iteration_limit`, `time_limit`, `interrupted` (the Smoothed RBA's
    /// [`Termination::name`]), `nominal`, `dwell`.
    pub status: String,
    /// How the Smoothed RBA ended (`None`: not smoothed, a nominal path or a dwell).
    pub termination: Option<Termination>,
    /// The Smoothed RBA's iterations and trajectory evaluations (zero otherwise).
    pub work: Work,
    /// Largest excess of the sampled tool path over the relaxation (m, rad).
    pub max_deviation: (f64, f64),
}

/// The most via intervals a task gets when its start path needs more than the settings give.
pub const MAX_VIAS: usize = 400;

/// Whether the Smoothed RBA takes this task (closed contour, no or a disk relaxation).
pub fn smoothable(task: &Task) -> bool {
    matches!(task.kind, TaskKind::Contour(_))
        && matches!(task.tolerance, Relaxation::None | Relaxation::Disk { .. })
}

/// The processing time of `task` rounded up to whole samples of `dt` (at least 4).
pub fn duration(task: &Task, motion: &TaskMotion, dt: f64) -> f64 {
    let t = motion.duration_for(task.length());
    ((t / dt - 1e-9).ceil().max(4.0)) * dt
}

/// The effective motion of `task` entered at `ep`; `smooth` carries the search budget for this task.
#[allow(clippy::too_many_arguments)]
pub fn effective_motion(
    cell: &Cell,
    task: &Task,
    ep: &EntryPoint,
    motion: &TaskMotion,
    smooth: Option<&SmoothSettings>,
    dt: f64,
    stop: Option<&AtomicBool>,
    progress: impl FnMut(usize, f64),
) -> Result<Option<Effective>> {
    let q0 =
        ep.q.ok_or_else(|| Error::task_infeasible(&task.name, "no entry configuration"))?;
    if let TaskKind::Point { .. } = task.kind {
        let n = (motion.dwell / dt).round() as usize;
        if n == 0 {
            return Ok(None);
        }
        let trajectory = CspaceTrajectory {
            dt,
            q: vec![q0; n + 1],
            qd: vec![[0.0; 6]; n + 1],
            qdd: vec![[0.0; 6]; n + 1],
            qddd: vec![[0.0; 6]; n + 1],
        };
        return Ok(Some(Effective {
            motion: EffectiveMotion::Dwell,
            trajectory,
            law: "dwell".into(),
            duration: n as f64 * dt,
            initial_max_jerk: 0.0,
            final_max_jerk: 0.0,
            iterations: 0,
            status: "dwell".into(),
            termination: None,
            work: Work::default(),
            max_deviation: (0.0, 0.0),
        }));
    }
    let t = duration(task, motion, dt);
    let law = motion.law.law(t).map_err(|e| named(task, e))?;
    let frequency = 1.0 / dt;
    match smooth {
        Some(s) if smoothable(task) => {
            // The start paths of `Staged::run`: tangent-following, then led, each through doubled via
            // counts, then the search's repair; a retry gets what is left of the budget.
            let staged = Staged {
                cell,
                task,
                ep,
                law: &law,
                s,
                frequency,
                stop,
            };
            let r = staged.run(progress)?;
            let status = r.status.name();
            Ok(Some(Effective {
                motion: EffectiveMotion::Smoothed,
                law: law.name().into(),
                duration: t,
                initial_max_jerk: r.initial_max_jerk,
                final_max_jerk: r.final_max_jerk,
                iterations: r.iterations,
                status: status.into(),
                termination: Some(r.status),
                work: Work {
                    iterations: r.iterations,
                    evaluations: r.evaluations,
                },
                max_deviation: r.max_deviation,
                trajectory: r.trajectory,
            }))
        }
        _ => {
            let vias = smooth.map_or(24, |s| s.vias);
            let trajectory = nominal_trajectory(cell, task, ep, &law, vias, frequency, &q0)?;
            let j = trajectory.max_jerk();
            Ok(Some(Effective {
                motion: EffectiveMotion::Nominal,
                law: law.name().into(),
                duration: t,
                initial_max_jerk: j,
                final_max_jerk: j,
                iterations: 0,
                status: "nominal".into(),
                termination: None,
                work: Work::default(),
                max_deviation: (0.0, 0.0),
                trajectory,
            }))
        }
    }
}

/// The error with the task named.
pub(super) fn named(task: &Task, e: Error) -> Error {
    match e {
        Error::InvalidInput {
            field,
            index,
            value,
            reason,
        } => Error::InvalidInput {
            field: format!("task {} ({}): {field}", task.name, task.kind_name()),
            index,
            value,
            reason,
        },
        Error::Infeasible(reason) => Error::TaskInfeasible {
            task: task.name.clone(),
            reason,
        },
        other => other,
    }
}

/// The nominal path of `task` from `ep` (the entry's offset and orientation kept along the path) through
/// `vias + 1` via poses on one IK branch from `q0`, composed with `law` at `frequency`.
pub fn nominal_trajectory(
    cell: &Cell,
    task: &Task,
    ep: &EntryPoint,
    law: &MotionLaw,
    vias: usize,
    frequency: f64,
    q0: &Joints,
) -> Result<CspaceTrajectory> {
    // Double the via points until the sampled tool tip stays within the position relaxation (and, where
    // the Smoothed RBA's task model applies, the disk's plane and the orientation window).
    let radius = task.tolerance.radius();
    let guard = smoothable(task)
        .then(|| SmoothTask::from_task(task, cell.tool_length, ep.k, ep.dir))
        .transpose()?;
    let mut m = vias.max(3);
    let tr = loop {
        let poses: Vec<_> = (0..=m)
            .map(|j| {
                let (p, frame) = task.along(ep.k, ep.dir, j as f64 / m as f64);
                get_goal(
                    &(p + frame * Vector3::from(ep.offset)),
                    &frame,
                    &ep.angles,
                    cell.tool_length,
                )
            })
            .collect();
        let q_via = chain_ik(cell.robot(), &poses, q0).ok_or_else(|| {
            Error::task_infeasible(
                &task.name,
                "no IK branch follows the nominal path from the entry",
            )
        })?;
        let mut ev = Evaluator::new(
            cell.robot(),
            Vector3::new(0.0, 0.0, cell.tool_length),
            law,
            frequency,
        )?;
        let tr = ev.trajectory(&q_via).map_err(|e| named(task, e))?;
        let worst =
            tr.q.iter()
                .map(|q| task.distance(&cell.tip(q)))
                .fold(0.0, f64::max);
        let outside = guard.as_ref().is_some_and(|g| {
            tr.q.iter()
                .any(|q| g.deviation(&cell.robot().fk(q)) != (0.0, 0.0))
        });
        if worst <= radius + 1e-7 && !outside {
            break tr;
        }
        if 2 * m > MAX_VIAS {
            return Err(Error::task_infeasible(
                &task.name,
                format!(
                    "the nominal path through {} via points leaves the relaxation by {:.6} m{}",
                    m + 1,
                    (worst - radius).max(0.0),
                    if outside {
                        " or the orientation window"
                    } else {
                        ""
                    }
                ),
            ));
        }
        m *= 2;
    };
    if let Some(v) = tr.check_limits(cell.robot()) {
        return Err(Error::invalid(
            format!("task {}: duration", task.name),
            None,
            format!("{} s", law.duration()),
            format!("the nominal path violates a joint limit ({v}); give a longer duration or a lower speed"),
        ));
    }
    Ok(tr)
}

/// Entries are moved to this fraction of their relaxation about the nominal values before the effective
/// motions are made: the Smoothed RBA keeps its path inside the relaxation shrunk by
/// [`crate::smoothed::GUARD_MARGIN`] (0.95) so that it stays inside between samples, and Component2 may put
/// an entry on the relaxation's boundary.
pub const ENTRY_MARGIN: f64 = 0.94;

/// `e` with its tip offset and orientation pulled to [`ENTRY_MARGIN`] of their ranges about the nominal
/// values, its entry configuration re-solved on the same IK branch (nearest) and its exit re-tracked;
/// `e` unchanged if it already lies inside or the moved entry is not reachable.
pub fn pull_inside(
    s: &crate::task::Scenario,
    e: &crate::strategy::SequenceEntry,
) -> crate::strategy::SequenceEntry {
    let task = &s.tasks[e.task];
    if matches!(task.kind, TaskKind::Point { .. }) {
        return e.clone();
    }
    let ep = super::entry_point(s, e);
    let mid = task.window.middle();
    let f = ENTRY_MARGIN;
    let offset = ep.offset.map(|x| f * x);
    let angles: [f64; 3] = std::array::from_fn(|i| mid[i] + f * (ep.angles[i] - mid[i]));
    let inside = ep.offset.iter().map(|x| x * x).sum::<f64>().sqrt()
        <= f * task.tolerance.radius() + 1e-12
        && (0..3).all(|i| {
            let [lo, hi] = task.window.bounds(i);
            let (l, h) = (mid[i] - f * (mid[i] - lo), mid[i] + f * (hi - mid[i]));
            ep.angles[i] >= l - 1e-12 && ep.angles[i] <= h + 1e-12
        });
    if inside {
        return e.clone();
    }
    let mut moved = EntryPoint::new(ep.task, ep.k, offset, angles, ep.dir);
    let goal = moved.goal(task, s.cell.tool_length);
    let Some(q) = crate::smoothed::ik_nearest(s.cell.robot(), &goal, &e.q, 0.5) else {
        return e.clone();
    };
    let Some(tracked) = crate::task::track_exit(
        &s.cell,
        task,
        &moved,
        &q,
        &crate::task::TrackSettings::solver(),
    ) else {
        return e.clone();
    };
    moved.q = Some(q);
    let p = moved.point(task);
    crate::strategy::SequenceEntry {
        task: e.task,
        k: e.k,
        point: [p.x, p.y, p.z],
        angles,
        direction: e.direction,
        q,
        q_exit: tracked.q_exit,
    }
}
