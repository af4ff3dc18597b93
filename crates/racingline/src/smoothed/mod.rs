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
//! the pattern search then resumes from there. A stage may spend as many evaluations as the remaining
//! iterations would at the mean cost of a sweep, and counts as that many iterations.
//! Stopping rule: iterations, time budget, or every step below [`SmoothSettings::min_step`] × its range
//! (and a CMA-ES stage that no longer improves).
//! The result is never worse than the start; the cost after every iteration is reported (Figure 7.10).

mod cma;
pub mod law_opt;
pub mod limits;
pub mod scenario;
mod start;
pub mod task;
pub mod trajectory;

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crate::kinematics::{Joints, Robot};
use crate::motion::{CspaceTrajectory, MotionLaw};
use crate::{Error, Result};
pub use law_opt::{optimise_law, LawOptResult};
pub use scenario::{run_scenario, LawChoice, ScenarioRun, SmoothScenario, SMOOTH_SCENARIOS};
pub use start::{
    chain_ik, entry_candidates, nominal_start, tip_offset, via_params, via_params_spaced, winding,
    INFEASIBLE_SCALE,
};
use start::{search_key, start_path, too_short};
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
    /// Maximum number of iterations (sweeps over all via points).
    pub iterations: usize,
    /// Time budget, s.
    pub time_limit: f64,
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
    /// After this fraction of the time budget the CMA-ES stage also runs when the pattern search has not
    /// converged yet (once; afterwards only on convergence).
    pub global_after: f64,
    /// Via placement: 0 = uniform in the path parameter `k` (`k_j = j / m`); 1 = uniform in the law's time
    /// (`k_j = ML(j·T/m)`: dense where the tool moves slowly, in the ramps); in between, the blend
    /// `(1 − w)·j/m + w·ML(j·T/m)`. The spline knots follow the vias.
    pub via_spacing: f64,
}

impl Default for SmoothSettings {
    fn default() -> Self {
        SmoothSettings {
            vias: 44,
            frequency: 500.0,
            iterations: 25,
            time_limit: 100.0,
            min_step: 1e-3,
            moves_per_visit: 3,
            threads: 2,
            search_frequency: f64::INFINITY,
            global_sigma: 0.05,
            seed: 0,
            global_after: 0.1,
            via_spacing: 0.0,
        }
    }
}

/// Why the search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SmoothStatus {
    /// Every step fell below the minimum.
    Converged,
    /// The iteration limit was reached.
    IterationLimit,
    /// The time budget ran out.
    TimeLimit,
}

impl SmoothStatus {
    /// `converged`, `iteration-limit`, `time-limit`.
    pub fn name(self) -> &'static str {
        match self {
            SmoothStatus::Converged => "converged",
            SmoothStatus::IterationLimit => "iteration-limit",
            SmoothStatus::TimeLimit => "time-limit",
        }
    }
}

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
    /// Why it stopped.
    pub status: SmoothStatus,
    /// Largest excess of the sampled tool path over the relaxation: (position m, angle rad); 0 = inside.
    pub max_deviation: (f64, f64),
    /// The returned path's max jerk resampled at twice the frequency, rad/s³ (no hidden impulses: close
    /// to `final_max_jerk`).
    pub final_max_jerk_double_frequency: f64,
    /// Whether a stop request ended the search (`status` is then `TimeLimit`).
    pub interrupted: bool,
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
/// via visit, so within one pattern-search poll).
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
    let clock = Instant::now();
    limits::check(settings, law.duration())?;
    let mut interrupted = false;
    let m = settings.vias;
    let mut ev = Evaluator::new(
        robot,
        tip_offset(task),
        law,
        settings.frequency.min(settings.search_frequency),
    )?;
    ev.set_guard(task, GUARD_MARGIN);
    let ks = if m >= 3 {
        via_params_spaced(m, law, settings.via_spacing)
    } else {
        via_params(m)
    };
    if settings.via_spacing != 0.0 {
        ev.set_knots(&ks);
    }
    let (mut q_via, start) = start_path(robot, task, &mut ev, &ks, entry, exit, true)?;
    let start_feasible = start.feasible();
    let q_start = q_via.clone();
    let mut out = Evaluator::new(robot, tip_offset(task), law, settings.frequency)?;
    if settings.via_spacing != 0.0 {
        out.set_knots(&ks);
    }
    let vias = task.discretise_at(&ks);
    let mut xs: Vec<ViaVars> = vias.iter().map(|v| v.nominal()).collect();
    let mut steps: Vec<ViaVars> = vias.iter().map(|v| v.ranges().map(|r| 0.5 * r)).collect();
    let mut cost = search_key(&start);
    let mut history = vec![cost.0];
    progress(0, cost.0);
    let last_free = if task.is_closed() { m - 1 } else { m };
    // Without a given entry the task runs alone and its entry via is searched too (for a closed contour
    // together with the exit via, which has the same pose).
    let first_free = if entry.is_none() { 0 } else { 1 };
    let mut status = SmoothStatus::IterationLimit;
    let mut restart_cost = cost.0;
    let mut iterations = 0;
    let threads = settings.threads.max(1);
    let mut workers: Vec<(Evaluator, Vec<Joints>)> =
        (0..threads).map(|_| (ev.clone(), q_via.clone())).collect();
    let mut global_done = false;
    // Checks every accepted path at twice the search frequency (see `resolved`).
    let mut fine = Evaluator::new(
        robot,
        tip_offset(task),
        law,
        2.0 * settings.frequency.min(settings.search_frequency),
    )?;
    fine.set_guard(task, GUARD_MARGIN);
    if settings.via_spacing != 0.0 {
        fine.set_knots(&ks);
    }
    // Evaluations of the pattern-search sweeps so far: a CMA-ES stage may spend as many evaluations as the
    // remaining sweeps would at their mean cost, and counts as that many iterations.
    let (mut sweep_evals, mut sweeps) = (0usize, 0usize);
    let mut it = 0;
    'outer: while it < settings.iterations {
        it += 1;
        let evals_before = workers.iter().map(|w| w.0.evaluations).sum::<usize>();
        let mut active = false;
        for j in first_free..=last_free {
            if clock.elapsed().as_secs_f64() > settings.time_limit {
                status = SmoothStatus::TimeLimit;
                break 'outer;
            }
            if stop.is_some_and(|f| f.load(Ordering::Relaxed)) {
                status = SmoothStatus::TimeLimit;
                interrupted = true;
                break 'outer;
            }
            let ranges = vias[j].ranges();
            for _ in 0..settings.moves_per_visit {
                let h = steps[j];
                if (0..6).all(|v| ranges[v] == 0.0 || h[v] < settings.min_step * ranges[v]) {
                    break;
                }
                active = true;
                let mut cands: Vec<Move> = Vec::with_capacity(24);
                for v in 0..6 {
                    if ranges[v] == 0.0 || h[v] < settings.min_step * ranges[v] {
                        continue;
                    }
                    for sgn in [-1.0, 1.0] {
                        // The via alone, and a block of 2·BLOCK + 1 vias around it with tapered weights.
                        for block in [0, BLOCK] {
                            let lo = j.saturating_sub(block).max(first_free);
                            let hi = (j + block).min(last_free);
                            let mut mv: Move = Vec::with_capacity(hi - lo + 1);
                            for i in lo..=hi {
                                let w = 1.0 - (i as f64 - j as f64).abs() / (block as f64 + 1.0);
                                let mut x = xs[i];
                                x[v] += sgn * w * h[v];
                                if !vias[i].contains(&x) {
                                    mv.clear();
                                    break;
                                }
                                match ik_nearest(robot, &vias[i].pose(&x), &q_via[i], 0.5) {
                                    Some(q) => mv.push((i, x, q)),
                                    None => {
                                        mv.clear();
                                        break;
                                    }
                                }
                                if i == 0 && task.is_closed() {
                                    match ik_nearest(robot, &vias[m].pose(&x), &q_via[m], 0.5) {
                                        Some(q) => mv.push((m, x, q)),
                                        None => {
                                            mv.clear();
                                            break;
                                        }
                                    }
                                }
                            }
                            if !mv.is_empty() {
                                cands.push(mv);
                            }
                        }
                    }
                }
                let best = poll(&mut workers, &q_via, &cands)?;
                let accept = match best {
                    Some((c, i)) if better(c, cost) => {
                        let mut q_try = q_via.clone();
                        for &(k, _, q) in &cands[i] {
                            q_try[k] = q;
                        }
                        resolved(&mut fine, &q_try, c)?
                    }
                    _ => false,
                };
                match best {
                    Some((c, i)) if accept => {
                        cost = c;
                        for &(k, x, q) in &cands[i] {
                            xs[k] = x;
                            q_via[k] = q;
                            for w in workers.iter_mut() {
                                w.1[k] = q;
                            }
                        }
                    }
                    _ => {
                        steps[j] = h.map(|s| 0.5 * s);
                        break;
                    }
                }
            }
        }
        sweep_evals += workers.iter().map(|w| w.0.evaluations).sum::<usize>() - evals_before;
        sweeps += 1;
        iterations = it;
        history.push(cost.0);
        progress(it, cost.0);
        let late = !global_done
            && clock.elapsed().as_secs_f64() > settings.global_after * settings.time_limit;
        if !active || (late && settings.global_sigma > 0.0) {
            // Every step is below the minimum: a global CMA-ES stage from here, then restart the steps (at
            // a quarter of the ranges) as long as the previous restart improved the cost.
            if settings.global_sigma > 0.0 {
                global_done = true;
                let space = cma_space(
                    robot,
                    &vias,
                    first_free,
                    last_free,
                    task.is_closed().then_some(m),
                );
                let deadline = limits::deadline(clock, settings.time_limit);
                let before = cost;
                let per_sweep = (sweep_evals / sweeps).max(1);
                let budget = per_sweep * (settings.iterations - it);
                let o = cma::cma_stage(
                    &space,
                    &mut workers,
                    &mut xs,
                    &mut q_via,
                    &mut cost,
                    settings.global_sigma,
                    settings.seed.wrapping_add(it as u64),
                    deadline,
                    budget,
                    &mut fine,
                    stop,
                    search_key,
                    better,
                )?;
                for w in workers.iter_mut() {
                    w.1.clone_from(&q_via);
                }
                it = (it + o.evaluations.div_ceil(per_sweep)).min(settings.iterations);
                iterations = it;
                if o.improved && better(cost, before) {
                    *history.last_mut().expect("pushed") = cost.0;
                    steps = vias.iter().map(|v| v.ranges().map(|r| 0.25 * r)).collect();
                    restart_cost = cost.0;
                    continue;
                }
                if active {
                    continue;
                }
            }
            if cost.0 < restart_cost * (1.0 - 1e-6) {
                restart_cost = cost.0;
                steps = vias.iter().map(|v| v.ranges().map(|r| 0.25 * r)).collect();
                continue;
            }
            status = SmoothStatus::Converged;
            break;
        }
    }
    let evaluations = ev.evaluations + workers.iter().map(|w| w.0.evaluations).sum::<usize>();

    let initial_trajectory = out.trajectory(&q_start)?;
    let deviation = |tr: &CspaceTrajectory| {
        tr.q.iter().fold((0.0f64, 0.0f64), |d, q| {
            let e = task.deviation(&robot.fk(q));
            (d.0.max(e.0), d.1.max(e.1))
        })
    };
    let mut trajectory = out.trajectory(&q_via)?;
    let worse = (start_feasible && trajectory.max_jerk() > initial_trajectory.max_jerk())
        || trajectory.check_limits(robot).is_some()
        || deviation(&trajectory) != (0.0, 0.0);
    if worse {
        // Not better at the output frequency than the start: return the start.
        q_via = q_start;
        xs = vias.iter().map(|v| v.nominal()).collect();
        trajectory = initial_trajectory.clone();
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
    let mut ev2 = Evaluator::new(robot, tip_offset(task), law, 2.0 * settings.frequency)?;
    if settings.via_spacing != 0.0 {
        ev2.set_knots(&ks);
    }
    let double = ev2.trajectory(&q_via)?.max_jerk();
    let dev = deviation(&trajectory);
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
        interrupted,
    })
}

/// The free variables of the vias `first..=last` (via-major), and the exit via that mirrors a free entry
/// via of a closed contour.
fn cma_space<'a>(
    robot: &'a Robot,
    vias: &'a [Via],
    first: usize,
    last: usize,
    closed: Option<usize>,
) -> cma::Space<'a> {
    let mut free = Vec::new();
    let mut scale = Vec::new();
    for (j, via) in vias.iter().enumerate().take(last + 1).skip(first) {
        for (v, &r) in via.ranges().iter().enumerate() {
            if r > 0.0 {
                free.push((j, v));
                scale.push(r);
            }
        }
    }
    let mirror = closed.filter(|_| first == 0);
    cma::Space {
        robot,
        vias,
        free,
        scale,
        mirror,
    }
}

/// Largest relative rise of the maximal jerk allowed when an accepted path is resampled at twice the
/// search frequency.
pub const RESOLVED_RTOL: f64 = 0.02;

/// Whether the path through `q` with search key `key` keeps its feasibility and its maximal jerk (within
/// [`RESOLVED_RTOL`]) at the doubled frequency of `fine`: no narrow jerk peak hides between the samples
/// (measured: without this check the C-arm with the optimised law reached 0.400 rad/s³ at 500 Hz and
/// 0.698 at 1000 Hz). Paths of the repair phase (limit-ratio keys) are not checked.
fn resolved(fine: &mut Evaluator, q: &[Joints], key: (f64, f64)) -> Result<bool> {
    if key.0 >= INFEASIBLE_SCALE {
        return Ok(true);
    }
    let e = fine.evaluate(q)?;
    Ok(e.feasible() && e.max_jerk <= key.0 * (1.0 + RESOLVED_RTOL))
}

/// The best poll: `((max jerk, L8), candidate index)`.
type PollBest = Option<((f64, f64), usize)>;

/// A candidate move: new variables and configuration of one or several vias.
type Move = Vec<(usize, ViaVars, Joints)>;

/// Half-width of the via blocks that the pattern search also moves together (tapered weights), so that
/// neighbouring vias can lean or turn coherently (the "tuples of via points" suggested in Chapter 8).
pub const BLOCK: usize = 3;

/// Whether `(max, l8)` improves on `cur`: a lower maximum, or the same maximum and a lower L8 norm (the
/// maximum is never allowed to grow).
fn better(c: (f64, f64), cur: (f64, f64)) -> bool {
    c.0 < cur.0 * (1.0 - 1e-9) || (c.0 <= cur.0 && c.1 < cur.1 * (1.0 - 1e-6))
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
        return Err(Error::Infeasible(format!(
            "task {}: the entry point has no configuration",
            task.name
        )));
    };
    let mut st = SmoothTask::from_task(task, cell.tool_length, ep.k, ep.dir)?;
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

/// Evaluates the candidate moves on the workers; the best `((max, l8), index)`.
fn poll(
    workers: &mut [(Evaluator, Vec<Joints>)],
    q_via: &[Joints],
    cands: &[Move],
) -> Result<PollBest> {
    if cands.is_empty() {
        return Ok(None);
    }
    let results = on_workers(workers, cands.len(), |w, lo, chunk| -> Result<PollBest> {
        let mut best: PollBest = None;
        for (i, c) in cands.iter().enumerate().skip(lo).take(chunk) {
            for &(k, _, q) in c {
                w.1[k] = q;
            }
            let e = w.0.evaluate(&w.1)?;
            for &(k, _, _) in c {
                w.1[k] = q_via[k];
            }
            let key = search_key(&e);
            if key.0.is_finite() && best.map_or(true, |(b, _)| better(key, b)) {
                best = Some((key, i));
            }
        }
        Ok(best)
    });
    let mut best: PollBest = None;
    for r in results {
        if let Some((c, i)) = r? {
            if best.map_or(true, |(b, _)| better(c, b)) {
                best = Some((c, i));
            }
        }
    }
    Ok(best)
}

/// A worker: its evaluator and via-configuration buffer.
type Worker = (Evaluator, Vec<Joints>);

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
