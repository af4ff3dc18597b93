//! The effective motion of one task of a plan: the Smoothed RBA from the task's entry (Component3), or
//! the nominal path at the entry's offset and orientation where the Smoothed RBA does not apply (open
//! segments, sphere or box relaxations) or is switched off, or a dwell at a point task.

use std::sync::atomic::AtomicBool;

use nalgebra::Vector3;

use super::settings::TaskMotion;
use crate::budget::{Termination, Work};
use crate::kinematics::Joints;
use crate::motion::{CspaceTrajectory, MotionLaw};
use crate::smoothed::{chain_ik, smooth_entry, Evaluator, SmoothSettings, SmoothTask};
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

/// Trajectory evaluations a probe (the start path only, `iterations: Some(0)`) may spend repairing a start
/// path that no via count or lead makes feasible: a work bound, so a probe decides the same on any machine
/// (the repair sweeps do not count against the iteration cap). About one pattern-search sweep over 44 vias
/// (up to 10 polls per free variable and via); the probe repairs that succeeded on the rounded cover
/// (hole-d100, 44 vias) took 290 to 313 evaluations.
pub const PROBE_REPAIR_EVALUATIONS: usize = 1000;

/// The smoothing lengths of the led start paths tried, in turn, when the tangent-following start path is
/// outside the guard or the limits at every via count (m; `smoothed::lead`): [`LEADS`]`[i]` or the
/// distance the task covers in [`LEAD_TIMES`]`[i]` at its mean speed, the longer. Measured on the example
/// jobs (2 Smoothed RBA iterations): 16 mm gives a feasible start path at 48 vias to the plastic cover's
/// rectangle (10 mm fillets at 30 mm/s; 10 and 12 mm: A6 at 109 % and 104 % of its acceleration bound) and
/// to the dashboard's instrument cluster (9° corners every 21 mm), cutout-2 and rect-vent-1; 24 mm is the
/// second try (longer smoothing: lower acceleration, more lead).
pub const LEADS: [f64; 2] = [0.016, 0.024];

/// The lead's time scale, s: 16 mm and 24 mm at the rectangle's 30 mm/s. The knife's heading accelerates
/// by up to `κ v² / h` at a curvature jump `κ` (`smoothed::lead`): at a faster task the same length turns
/// A6 faster. Measured on the plastic cover's border (60 mm fillets at 0.1 m/s, entries tilted and offset
/// at 94 % of their relaxation): 16 mm leaves A6 at 125 % of its acceleration bound at 176 vias (A6's
/// acceleration grows with the vias: the heading's turn sharpens), 53 mm (0.53 s) is feasible at 88, 176
/// and 352 vias.
pub const LEAD_TIMES: [f64; 2] = [0.53, 0.8];

/// The led start paths' lengths for a task of `length` m processed in `duration` s ([`LEADS`],
/// [`LEAD_TIMES`]).
fn leads(length: f64, duration: f64) -> [f64; 2] {
    let speed = length / duration.max(1e-9);
    std::array::from_fn(|i| LEADS[i].max(speed * LEAD_TIMES[i]))
}

/// The most via intervals of a start path, tangent-following or led: four times the settings' count, at
/// least [`MIN_DOUBLED`], at most [`MAX_VIAS`]. Every start path of the example jobs and the plan tests that
/// is feasible at all is so at two or four times 24 or 44 (the rounded cover's probes, tests/plan.rs: 62
/// tangent-following start paths through 352 vias, none feasible); beyond, the probes only cost time.
fn max_vias(vias: usize) -> usize {
    (4 * vias).max(MIN_DOUBLED).min(MAX_VIAS)
}

/// The fewest via intervals the doubling may reach (for settings with few vias).
const MIN_DOUBLED: usize = 96;

/// The Smoothed RBA of `task` from `ep` in stages (the settings' budget shared). The start paths: the one
/// following the tangent and the led ones of [`leads`], each through the settings' vias doubled (up to
/// [`max_vias`]) while it leaves the guard between them (the knife turning at a tight bend: through fewer
/// vias the spline overshoots the window, through more it turns faster than A6 may accelerate). A probe
/// (`iterations: Some(0)`) takes the first feasible one; a search starts from the feasible one of least
/// max jerk (measured on the demo job, plastic cover: the slot's start path 19.7 rad/s³ instead of the
/// first feasible one's 37.0; its search then ended at 18.5 instead of 37.0). Failing all, the
/// search repairs the tangent-following start path at the settings' count (a probe within
/// [`PROBE_REPAIR_EVALUATIONS`]).
#[allow(clippy::too_many_arguments)]
fn smooth_staged(
    cell: &Cell,
    task: &Task,
    ep: &EntryPoint,
    law: &MotionLaw,
    s: &SmoothSettings,
    frequency: f64,
    stop: Option<&AtomicBool>,
    mut progress: impl FnMut(usize, f64),
) -> Result<crate::smoothed::SmoothResult> {
    let started = std::time::Instant::now();
    let left = || (s.time_limit - started.elapsed().as_secs_f64()).max(0.0);
    let stopped = || stop.is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed));
    let probe = s.iterations == Some(0);
    let start_only = SmoothSettings {
        frequency,
        repair_outside: false,
        iterations: Some(0),
        ..*s
    };
    let (mut first, mut best) = (None, None::<(SmoothSettings, f64)>);
    for lead in std::iter::once(0.0).chain(leads(task.length(), law.duration())) {
        let base = SmoothSettings { lead, ..start_only };
        match feasible_start(cell, task, ep, law, &base, stop, &left, &mut progress) {
            Ok((_, r)) if probe => return Ok(r),
            Ok((found, r)) => {
                if best.is_none_or(|(_, jerk)| r.initial_max_jerk < jerk) {
                    best = Some((found, r.initial_max_jerk));
                }
            }
            // Not a guard failure of the settings' start path: the error as it is (e.g. a duration too
            // short for the joint limits).
            Err((e, vias)) if lead == 0.0 && vias == s.vias => return Err(named(task, e)),
            Err((e, _)) => {
                first.get_or_insert(e);
            }
        }
        if stopped() {
            break;
        }
    }
    if let Some((found, _)) = best {
        let settings = SmoothSettings {
            iterations: s.iterations,
            time_limit: left(),
            ..found
        };
        return smooth_entry(cell, task, ep, law, &settings, stop, &mut progress)
            .map_err(|e| named(task, e));
    }
    let first = first.expect("at least one stage ran");
    if stopped() {
        return Err(named(task, first));
    }
    // The search repairs the tangent-following start path at the settings' count.
    let settings = SmoothSettings {
        frequency,
        repair_outside: true,
        time_limit: left(),
        max_evaluations: if probe {
            Some(s.max_evaluations.map_or(PROBE_REPAIR_EVALUATIONS, |m| {
                m.min(PROBE_REPAIR_EVALUATIONS)
            }))
        } else {
            s.max_evaluations
        },
        ..*s
    };
    smooth_entry(cell, task, ep, law, &settings, stop, &mut progress).map_err(|e| named(task, e))
}

/// The start path of `base` (its lead, the start only) through the fewest of its vias doubled (up to
/// [`max_vias`]) that is inside the guard and the limits: the settings that give it and the probe's result;
/// else the last error and the via count it came at.
#[allow(clippy::too_many_arguments)]
fn feasible_start(
    cell: &Cell,
    task: &Task,
    ep: &EntryPoint,
    law: &MotionLaw,
    base: &SmoothSettings,
    stop: Option<&AtomicBool>,
    left: &dyn Fn() -> f64,
    progress: &mut impl FnMut(usize, f64),
) -> std::result::Result<(SmoothSettings, crate::smoothed::SmoothResult), (Error, usize)> {
    let mut settings = SmoothSettings {
        time_limit: left(),
        ..*base
    };
    loop {
        match smooth_entry(cell, task, ep, law, &settings, stop, &mut *progress) {
            Ok(r) => return Ok((settings, r)),
            Err(Error::BetweenVias { .. })
                if 2 * settings.vias <= max_vias(base.vias)
                    && !stop.is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed)) =>
            {
                settings.vias *= 2;
                settings.time_limit = left();
            }
            Err(e) => return Err((e, settings.vias)),
        }
    }
}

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
            // The start paths of `smooth_staged`: tangent-following, then led, each through doubled via
            // counts, then the search's repair; a retry gets what is left of the budget.
            let r = smooth_staged(cell, task, ep, &law, s, frequency, stop, progress)?;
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
fn named(task: &Task, e: Error) -> Error {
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
