//! Component3: the Smoothed RBA (Algorithm 6.1 of the dissertation) — the jerk-optimal tool path inside
//! a relaxed effective task under a given motion law — and motion-law optimisation for a fixed path
//! (case "B" of Section 7.3).
//!
//! The relaxed task ([`task::SmoothTask`]) is discretised into via-neighbourhoods at
//! `k ∈ {0, 1/m, …, 1}`. The search starts from the nominal path (every via at its nominal point and
//! angles), computes the C-space trajectory with GetTrajectory ([`trajectory`], Algorithm 6.2) and its cost
//! (Equation 7.1, the maximal joint jerk; an infeasible trajectory costs +∞), then sweeps the via points
//! one by one. At each via a pattern search polls `±h` on every free variable (tip offset in the disk,
//! angles a, b, c, tool length), the polls of one via evaluated on two threads; the best improving poll is
//! taken (up to [`SmoothSettings::moves_per_visit`] moves per visit), otherwise that via's step halves.
//! Steps persist across iterations as in the RBA. Given an entry configuration (from Component2) the entry
//! via is fixed, and for a closed contour so is the exit via (same pose, A6 one turn further); when the
//! task runs alone (no entry given) the entry via is searched as well, moved together with the exit via.
//! When the pattern search has converged (or after [`SmoothSettings::global_after`] of the budget) a
//! global CMA-ES stage ([`cma`]) moves every free variable of every via at once from the current point,
//! ranking samples by the L^32 norm of the jerk, and keeps the best trajectory (by the maximum) it meets;
//! the pattern search then resumes from there.
//! Stopping rule: the time budget (the default budget, [`DEFAULT_TIME_LIMIT`]: the search is anytime), an
//! iteration cap only when one is set, or every step below [`SmoothSettings::min_step`] × its range (and a
//! CMA-ES stage that no longer improves); it ends with a [`Termination`] of the one vocabulary
//! ([`crate::budget`]).
//!
//! Layout: [`search`] is the solver state advanced by `next_iter`; `pattern` the pattern-search stage
//! (one via visit); `cma` the global stage; `start` the start path; [`trajectory`] GetTrajectory.
//! The result is never worse than the start; the cost after every iteration is reported (Figure 7.10).

mod cma;
pub mod deviation;
pub mod law_opt;
pub mod heading;
mod lead;
pub mod limits;
mod pattern;
pub mod scenario;
pub mod search;
mod start;
pub mod task;
pub mod trajectory;

use std::sync::atomic::AtomicBool;

pub use crate::budget::Termination;
use crate::kinematics::{Joints, Robot};
use crate::motion::{CspaceTrajectory, MotionLaw};
use crate::{Error, Result};
pub use law_opt::{optimise_law, LawOptResult};
pub use pattern::{BLOCK, RESOLVED_RTOL};
pub use scenario::{run_scenario, LawChoice, ScenarioRun, SmoothScenario, SMOOTH_SCENARIOS};
pub use search::Search;
use start::too_short;
pub use start::{
    chain_ik, entry_candidates, nominal_start, tip_offset, via_params, via_params_spaced, winding,
    INFEASIBLE_SCALE,
};
pub use task::{Neighbourhood, NominalPath, SmoothTask, Via, ViaVars};
pub use trajectory::{ik_nearest, Evaluation, Evaluator};

/// Largest joint change between consecutive via points, rad (a 90° corner turns A6 by π/2 in one step).
pub const MAX_VIA_STEP: f64 = 2.4;

/// The tool path is kept inside the relaxation shrunk by this factor at the arc samples, so that it stays
/// inside the full relaxation between them at the output frequency.
pub const GUARD_MARGIN: f64 = 0.95;

/// Settings and stopping rule of the Smoothed RBA.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothSettings {
    /// Number of via intervals m (m + 1 via points).
    pub vias: usize,
    /// Output frequency, Hz.
    pub frequency: f64,
    /// Iteration cap (sweeps over all via points); `None` (the default): the time budget alone decides.
    pub iterations: Option<usize>,
    /// Time budget, s (the default budget; values above a year mean unlimited).
    pub time_limit: f64,
    /// A cap on the trajectory evaluations (`None`, the default: none). A budget in work instead of time,
    /// for figures that do not depend on the machine's speed or load; reaching it ends the search as
    /// [`Termination::IterationLimit`].
    pub max_evaluations: Option<usize>,
    /// Steps below this fraction of their range end the search.
    pub min_step: f64,
    /// Accepted moves per via and visit.
    pub moves_per_visit: usize,
    /// Worker threads for the polls of one via (1 = serial).
    pub threads: usize,
    /// The search samples the trajectory at `min(frequency, search_frequency)` Hz; the returned trajectory
    /// and its reported cost are at `frequency`, and a result that is not better there than the start is
    /// not returned. Default: search at the output frequency (measured: searching the rectangle at 250 Hz
    /// for a 500 Hz output ran 200 iterations in 83 s but ended at 174.9 rad/s³ against 143.7 after 30
    /// iterations at 500 Hz — the corner peaks are under-sampled).
    pub search_frequency: f64,
    /// Initial step of the global CMA-ES stage ([`cma`]) in half-ranges of the variables; 0 disables it.
    /// The stage runs whenever the pattern search has converged, from its point; if it improves, the
    /// pattern search resumes from the CMA-ES result.
    pub global_sigma: f64,
    /// Seed of the CMA-ES samples.
    pub seed: u64,
    /// After this fraction of the budget (of the evaluations when [`SmoothSettings::max_evaluations`] is
    /// set, else of the iteration cap when [`SmoothSettings::iterations`] is, else of the time limit) the
    /// CMA-ES stage also runs when the pattern search has not converged yet (once; afterwards only on
    /// convergence).
    pub global_after: f64,
    /// Via placement: 0 = uniform in the path parameter `k` (`k_j = j / m`); 1 = uniform in the law's time
    /// (`k_j = ML(j·T/m)`: dense where the tool moves slowly, in the ramps); in between, the blend
    /// `(1 − w)·j/m + w·ML(j·T/m)`. The spline knots follow the vias.
    pub via_spacing: f64,
    /// Whether a start path that leaves the guard between its via points (e.g. the knife turning late at a
    /// tight bend) is searched from, to be moved inside (the repair phase, [`start::GUARD_SCALE`]); `false`:
    /// such a start is the error [`Error::BetweenVias`] and the caller adds via points (the planner does,
    /// and repairs only when more via points do not give a feasible start path).
    pub repair_outside: bool,
    /// The led start path's smoothing length, m: the knife's heading follows the contour's tangent
    /// averaged over this length ([`lead`]); 0: the tangent itself. Only with a given entry (plans).
    pub lead: f64,
    /// Whether the start path's knife follows the designed heading of least max jerk inside the window
    /// ([`heading`]) instead of the tangent or the led heading. Only with a given entry (plans).
    pub designed_lead: bool,
}

impl Default for SmoothSettings {
    fn default() -> Self {
        SmoothSettings {
            vias: 44,
            frequency: 500.0,
            iterations: None,
            time_limit: DEFAULT_TIME_LIMIT,
            max_evaluations: None,
            min_step: 1e-3,
            moves_per_visit: 3,
            threads: 2,
            search_frequency: f64::INFINITY,
            global_sigma: 0.05,
            seed: 0,
            global_after: 0.1,
            via_spacing: 0.0,
            repair_outside: true,
            lead: 0.0,
            designed_lead: false,
        }
    }
}

/// The default time budget of one Smoothed RBA run, s (`racingline smooth`; a plan gives each task its
/// share of the job's limit instead).
pub const DEFAULT_TIME_LIMIT: f64 = 30.0;

/// What the Smoothed RBA returns.
#[derive(Debug, Clone)]
pub struct SmoothResult {
    /// Cost of the nominal path, rad/s³.
    pub initial_max_jerk: f64,
    /// Cost of the returned trajectory, rad/s³.
    pub final_max_jerk: f64,
    /// The returned trajectory (feasible).
    pub trajectory: CspaceTrajectory,
    /// The initial (nominal-path) trajectory.
    pub initial_trajectory: CspaceTrajectory,
    /// Parameters `k` of the via points.
    pub via_k: Vec<f64>,
    /// Final via variables `[dy, dz, a, b, c, R]`.
    pub via_vars: Vec<ViaVars>,
    /// Final via configurations, rad.
    pub via_q: Vec<Joints>,
    /// Cost after iteration 0 (the start), 1, 2, … (sampled at the search frequency)
    pub history: Vec<f64>,
    /// Iterations done.
    pub iterations: usize,
    /// Trajectory evaluations.
    pub evaluations: usize,
    /// Wall time, s.
    pub seconds: f64,
    /// Why it stopped (`Interrupted`: a stop request; the best path so far is returned all the same).
    pub status: Termination,
    /// Largest excess of the sampled tool path over the relaxation: (position m, angle rad); 0 = inside.
    pub max_deviation: (f64, f64),
    /// The returned path's max jerk resampled at twice the frequency, rad/s³ (no hidden impulses: close
    /// to `final_max_jerk`).
    pub final_max_jerk_double_frequency: f64,
}

impl SmoothResult {
    /// Whether a stop request ended the search.
    pub fn interrupted(&self) -> bool {
        self.status == Termination::Interrupted
    }
}

/// The Smoothed RBA (Algorithm 6.1) for `task` with the TCP of `robot` at `tool0`.
pub fn smooth(
    robot: &Robot,
    task: &SmoothTask,
    law: &MotionLaw,
    entry: Option<Joints>,
    exit: Option<Joints>,
    settings: &SmoothSettings,
    progress: impl FnMut(usize, f64),
) -> Result<SmoothResult> {
    smooth_until(robot, task, law, entry, exit, settings, None, progress)
}

/// [`smooth`] that also stops, with the best trajectory so far, when `stop` is set (checked before each
/// via visit, so within one pattern-search poll): a [`Search`] run to its end, then [`finish`].
#[allow(clippy::too_many_arguments)]
pub fn smooth_until(
    robot: &Robot,
    task: &SmoothTask,
    law: &MotionLaw,
    entry: Option<Joints>,
    exit: Option<Joints>,
    settings: &SmoothSettings,
    stop: Option<&AtomicBool>,
    mut progress: impl FnMut(usize, f64),
) -> Result<SmoothResult> {
    let mut search = Search::new(robot, task, law, entry, exit, settings, stop)?;
    progress(0, search.cost());
    let status = loop {
        let before = search.iterations;
        let t = search.next_iter()?;
        if search.iterations > before {
            progress(search.iterations, search.cost());
        }
        if let Some(t) = t {
            break t;
        }
    };
    finish(search, status)
}

/// The result of a finished search: the path at the output frequency, checked against the limits and
/// the relaxation (the start path if the result is not better there), its max jerk at twice the frequency.
pub fn finish(search: Search<'_>, status: Termination) -> Result<SmoothResult> {
    let evaluations = search.evaluations();
    let Search {
        robot,
        task,
        law,
        settings,
        clock,
        ks,
        vias,
        mut xs,
        mut q_via,
        q_start,
        start_feasible,
        history,
        iterations,
        ..
    } = search;
    let output = |hz: f64| -> Result<Evaluator> {
        let mut e = Evaluator::new(robot, tip_offset(task), law, hz)?;
        if settings.via_spacing != 0.0 {
            e.set_knots(&ks);
        }
        Ok(e)
    };
    let mut out = output(settings.frequency)?;
    let initial_trajectory = out.trajectory(&q_start)?;
    let deviation = |tr: &CspaceTrajectory| {
        tr.q.iter().fold((0.0f64, 0.0f64), |d, q| {
            let e = task.deviation(&robot.fk(q));
            (d.0.max(e.0), d.1.max(e.1))
        })
    };
    // The start's trajectory is the result's when the search did not move it (a probe).
    let moved = q_via != q_start;
    let mut trajectory = if moved {
        out.trajectory(&q_via)?
    } else {
        initial_trajectory.clone()
    };
    let mut dev = deviation(&trajectory);
    let worse = moved
        && ((start_feasible && trajectory.max_jerk() > initial_trajectory.max_jerk())
            || trajectory.check_limits(robot).is_some()
            || dev != (0.0, 0.0));
    if worse {
        // Not better at the output frequency than the start: return the start.
        q_via = q_start;
        xs = vias.iter().map(|v| v.nominal()).collect();
        trajectory = initial_trajectory.clone();
        dev = deviation(&trajectory);
    }
    if dev != (0.0, 0.0) {
        // The start path itself leaves the relaxation between its via points and the search did not
        // repair it: more via points (the planner doubles them).
        return Err(Error::BetweenVias {
            task: task.name.clone(),
            vias: vias.len(),
        });
    }
    if let Some(v) = trajectory.check_limits(robot) {
        if !start_feasible && v.kind != crate::motion::LimitKind::Position {
            let what = if iterations == 0 {
                "the nominal path".to_string()
            } else {
                format!(
                    "the nominal path, and the search inside the relaxation ({iterations} iteration{}) did not repair it",
                    if iterations == 1 { "" } else { "s" }
                )
            };
            return Err(too_short(law.duration(), &v, &what));
        }
        return Err(Error::Infeasible(format!(
            "the nominal path violates a joint limit at {} Hz ({v})",
            settings.frequency
        )));
    }
    let double = output(2.0 * settings.frequency)?
        .trajectory(&q_via)?
        .max_jerk();
    Ok(SmoothResult {
        initial_max_jerk: initial_trajectory.max_jerk(),
        final_max_jerk: trajectory.max_jerk(),
        trajectory,
        initial_trajectory,
        via_k: ks,
        via_vars: xs,
        via_q: q_via,
        history,
        iterations,
        evaluations,
        seconds: clock.elapsed().as_secs_f64(),
        status,
        max_deviation: dev,
        final_max_jerk_double_frequency: double,
    })
}

/// Component2 → Component3: the Smoothed RBA of `task` of the relaxed-task model entered at `ep` (its
/// `k`, direction, tip offset, angles, entry and exit configurations, e.g. from the Nested RBA), with the
/// cell's robot and tool. The entry (and, for a closed contour, the exit) via stays at the entry point.
pub fn smooth_entry(
    cell: &crate::task::Cell,
    task: &crate::task::Task,
    ep: &crate::task::EntryPoint,
    law: &MotionLaw,
    settings: &SmoothSettings,
    stop: Option<&AtomicBool>,
    progress: impl FnMut(usize, f64),
) -> Result<SmoothResult> {
    let Some(q) = ep.q else {
        return Err(Error::task_infeasible(
            &task.name,
            "the entry point has no configuration",
        ));
    };
    let mut st = SmoothTask::from_task(task, cell.tool_length, ep.k, ep.dir)?;
    st.lead = settings.lead;
    if settings.designed_lead {
        let spec = cell.robot().spec();
        st.designed_lead = Some(heading::HeadingLimits {
            speed: st.length() * law.peak_speed(),
            velocity: spec.max_velocity[5],
            acceleration: spec.max_acceleration[5],
        });
    }
    st.entry = Some([
        ep.offset[1],
        ep.offset[2],
        ep.angles[0],
        ep.angles[1],
        ep.angles[2],
        cell.tool_length,
    ]);
    smooth_until(
        cell.robot(),
        &st,
        law,
        Some(q),
        ep.q_exit,
        settings,
        stop,
        progress,
    )
}

/// A worker: its evaluator and via-configuration buffer.
pub(crate) type Worker = (Evaluator, Vec<Joints>);

/// Runs `run(worker, first item, chunk)` over `items` items split in equal chunks, one per worker thread
/// (on the calling thread when one worker suffices); the results in worker order.
fn on_workers<T: Send>(
    workers: &mut [Worker],
    items: usize,
    run: impl Fn(&mut Worker, usize, usize) -> Result<T> + Sync,
) -> Vec<Result<T>> {
    let n = workers.len().min(items).max(1);
    let chunk = items.div_ceil(n);
    if n == 1 {
        return vec![run(&mut workers[0], 0, chunk)];
    }
    std::thread::scope(|s| {
        let handles: Vec<_> = workers[..n]
            .iter_mut()
            .enumerate()
            .map(|(t, w)| {
                let run = &run;
                s.spawn(move || run(w, t * chunk, chunk))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("worker panicked"))
            .collect()
    })
}
