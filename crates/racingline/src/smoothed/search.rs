//! The Smoothed RBA as a solver state ([`Search`]) advanced one iteration at a time by
//! [`Search::next_iter`], the pattern of argmin's `Solver::next_iter`: a caller can run it to its end
//! ([`super::smooth_until`]), interleave it with other work, or stop it and keep the best path so far
//! ([`Search::finish`]).
//!
//! One iteration is a sweep of the pattern search over the free vias ([`super::pattern::visit`]). When
//! the sweep finds every step below the minimum (or, once, after [`SmoothSettings::global_after`] of the
//! budget) the global CMA-ES stage ([`super::cma`]) runs from the current point; if it improves, the
//! steps restart at a quarter of the ranges, and so they do after a converged sweep as long as the
//! previous restart improved the cost.
//!
//! # Budget (anytime defaults)
//! The budget is the time limit; an iteration cap applies only when [`SmoothSettings::iterations`] is
//! set. With a cap, a CMA-ES stage may spend as many evaluations as the remaining iterations would at the
//! mean cost of a sweep and counts as that many iterations (as before); without one it runs to its own
//! stagnation rule or the time limit, and counts as the sweeps its evaluations would have paid for.
//! Under a cap the schedule is work too: the late CMA-ES stage comes after `global_after` of the cap's
//! iterations (not of the time limit), and the repair of a start path outside the guard, whose sweeps do
//! not count against the cap, ends after [`REPAIR_SWEEPS`] of them: a capped run that its time limit does
//! not cut ends the same on any machine.

use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use super::cma::{self, cma_space};
use super::pattern::{better, visit};
use super::start::{search_key, start_path};
use super::task::{SmoothTask, Via, ViaVars};
use super::trajectory::Evaluator;
use super::{via_params, via_params_spaced, SmoothSettings, Worker, GUARD_MARGIN};
use crate::budget::{Budget, Termination, MAX_TIME_LIMIT};
use crate::kinematics::{Joints, Robot};
use crate::motion::MotionLaw;
use crate::Result;

/// The state of one Smoothed RBA run (see the module documentation); the time budget starts at
/// [`Search::new`] and `stop` ends the search at the next via visit.
pub struct Search<'a> {
    pub(super) robot: &'a Robot,
    pub(super) task: &'a SmoothTask,
    pub(super) law: &'a MotionLaw,
    pub(super) settings: SmoothSettings,
    pub(super) budget: Budget<'a>,
    stop: Option<&'a AtomicBool>,
    pub(super) clock: Instant,
    /// Parameters `k` of the vias and the via neighbourhoods.
    pub(super) ks: Vec<f64>,
    pub(super) vias: Vec<Via>,
    /// The current via variables, steps and configurations.
    pub(super) xs: Vec<ViaVars>,
    pub(super) steps: Vec<ViaVars>,
    pub(super) q_via: Vec<Joints>,
    /// The start path and whether it is feasible.
    pub(super) q_start: Vec<Joints>,
    pub(super) start_feasible: bool,
    /// Search key `(max jerk, L8)` of the current path.
    pub(super) cost: (f64, f64),
    /// Cost after iteration 0 (the start), 1, 2, …
    pub(super) history: Vec<f64>,
    /// The evaluator of the start path, the workers and the doubled-frequency checker.
    pub(super) start_evaluations: usize,
    pub(super) workers: Vec<Worker>,
    pub(super) fine: Evaluator,
    /// Free vias `first_free..=last_free`.
    pub(super) first_free: usize,
    pub(super) last_free: usize,
    /// Iterations counted so far (sweeps, and the sweeps a CMA-ES stage stands for).
    pub(super) iterations: usize,
    restart_cost: f64,
    global_done: bool,
    sweep_evals: usize,
    sweeps: usize,
    /// Sweeps that ended with the path still outside the guard.
    repairs: usize,
    termination: Option<Termination>,
}

/// Under an iteration cap ([`SmoothSettings::iterations`]), the most sweeps that may end with the path
/// still outside the guard (the repair of a start path, which does not count against the cap): a work
/// bound, so a capped run ends the same on any machine (without a cap the time limit bounds the repair).
pub const REPAIR_SWEEPS: usize = 8;

impl<'a> Search<'a> {
    /// The start of a search of `task` entered at `entry` (exit `exit`; both `None` when the task runs
    /// alone): the via parameters, the start path (repaired into the limits if needed) and its cost.
    pub fn new(
        robot: &'a Robot,
        task: &'a SmoothTask,
        law: &'a MotionLaw,
        entry: Option<Joints>,
        exit: Option<Joints>,
        settings: &SmoothSettings,
        stop: Option<&'a AtomicBool>,
    ) -> Result<Self> {
        let clock = Instant::now();
        super::limits::check(settings, law.duration())?;
        let budget = Budget::new(Some(settings.time_limit), stop);
        let m = settings.vias;
        let search_hz = settings.frequency.min(settings.search_frequency);
        let evaluator = |hz: f64, guard: bool| -> Result<Evaluator> {
            let mut e = Evaluator::new(robot, super::tip_offset(task), law, hz)?;
            if guard {
                e.set_guard(task, GUARD_MARGIN);
            }
            Ok(e)
        };
        let mut ev = evaluator(search_hz, true)?;
        let ks = if m >= 3 {
            via_params_spaced(m, law, settings.via_spacing)
        } else {
            via_params(m)
        };
        let mut fine = evaluator(2.0 * search_hz, true)?;
        if settings.via_spacing != 0.0 {
            ev.set_knots(&ks);
            fine.set_knots(&ks);
        }
        let repair = (true, settings.repair_outside);
        let (q_via, start) = start_path(robot, task, &mut ev, &ks, entry, exit, repair)?;
        let vias = task.discretise_at(&ks);
        let xs = vias.iter().map(|v| v.nominal()).collect();
        let steps = vias.iter().map(|v| v.ranges().map(|r| 0.5 * r)).collect();
        let cost = search_key(&start);
        let threads = settings.threads.max(1);
        let workers = (0..threads).map(|_| (ev.clone(), q_via.clone())).collect();
        Ok(Search {
            robot,
            task,
            law,
            settings: *settings,
            budget,
            stop,
            clock,
            xs,
            steps,
            q_start: q_via.clone(),
            q_via,
            start_feasible: start.feasible(),
            cost,
            history: vec![cost.0],
            start_evaluations: ev.evaluations,
            workers,
            fine,
            // Without a given entry the task runs alone and its entry via is searched too (for a closed
            // contour together with the exit via, which has the same pose).
            first_free: usize::from(entry.is_some()),
            last_free: if task.is_closed() { m - 1 } else { m },
            iterations: 0,
            restart_cost: cost.0,
            global_done: false,
            sweep_evals: 0,
            sweeps: 0,
            repairs: 0,
            termination: None,
            vias,
            ks,
        })
    }

    /// The cost (max jerk at the search frequency, rad/s³) of the current path.
    pub fn cost(&self) -> f64 {
        self.cost.0
    }

    /// How the search ended, once it has (`None` while it can go on).
    pub fn termination(&self) -> Option<Termination> {
        self.termination
    }

    /// Runs one iteration (a sweep, and the global stage when it is due); `Some(termination)` once the
    /// search has ended (then further calls do nothing).
    pub fn next_iter(&mut self) -> Result<Option<Termination>> {
        if self.termination.is_none() {
            self.termination = self.step()?;
        }
        Ok(self.termination)
    }

    fn step(&mut self) -> Result<Option<Termination>> {
        // The repair of a start path outside the guard is not bounded by the cap (see below), but by
        // REPAIR_SWEEPS of its own under a cap.
        let outside = self.cost.0 >= super::start::GUARD_SCALE;
        if let Some(cap) = self.settings.iterations {
            if (!outside && self.iterations >= cap) || (outside && self.repairs >= REPAIR_SWEEPS) {
                return Ok(Some(Termination::IterationLimit));
            }
        }
        let evals_before = self.worker_evaluations();
        let mut active = false;
        for j in self.first_free..=self.last_free {
            if let Some(t) = self.budget.reason() {
                return Ok(Some(t));
            }
            if self.work_left() == 0 {
                return Ok(Some(Termination::IterationLimit));
            }
            active |= visit(self, j)?;
        }
        self.sweep_evals += self.worker_evaluations() - evals_before;
        self.sweeps += 1;
        // Sweeps that leave the path outside the guard (the repair of a start path, see
        // `SmoothSettings::repair_outside`) do not count against an iteration cap: a capped run still ends
        // with a path inside the relaxation, or at its time limit.
        if self.cost.0 < super::start::GUARD_SCALE {
            self.iterations += 1;
        } else {
            self.repairs += 1;
        }
        self.history.push(self.cost.0);
        let late = !self.global_done && self.spent() > self.settings.global_after;
        if !active || (late && self.settings.global_sigma > 0.0) {
            return self.after_sweep(active);
        }
        Ok(None)
    }

    /// After a converged sweep (or the late one): the CMA-ES stage, restarts, or convergence.
    fn after_sweep(&mut self, active: bool) -> Result<Option<Termination>> {
        if self.settings.global_sigma > 0.0 {
            self.global_done = true;
            let before = self.cost;
            let improved = self.global_stage()?;
            if improved && better(self.cost, before) {
                *self.history.last_mut().expect("pushed") = self.cost.0;
                self.restart_steps();
                return Ok(None);
            }
            if active {
                return Ok(None);
            }
        }
        if self.cost.0 < self.restart_cost * (1.0 - 1e-6) {
            self.restart_steps();
            return Ok(None);
        }
        Ok(Some(Termination::Converged))
    }

    /// Steps at a quarter of the ranges, from the current cost.
    fn restart_steps(&mut self) {
        self.restart_cost = self.cost.0;
        self.steps = self
            .vias
            .iter()
            .map(|v| v.ranges().map(|r| 0.25 * r))
            .collect();
    }

    /// One CMA-ES stage from the current point; whether it improved the path.
    fn global_stage(&mut self) -> Result<bool> {
        let m = self.vias.len() - 1;
        let space = cma_space(
            self.robot,
            &self.vias,
            self.first_free,
            self.last_free,
            self.task.is_closed().then_some(m),
        );
        let left = self
            .budget
            .remaining()
            .unwrap_or(Duration::from_secs_f64(MAX_TIME_LIMIT));
        let deadline = Instant::now() + left;
        let per_sweep = (self.sweep_evals / self.sweeps.max(1)).max(1);
        let max_evaluations = match self.settings.iterations {
            Some(cap) => per_sweep * cap.saturating_sub(self.iterations),
            None => usize::MAX,
        }
        .min(self.work_left());
        let o = cma::cma_stage(
            &space,
            &mut self.workers,
            &mut self.xs,
            &mut self.q_via,
            &mut self.cost,
            self.settings.global_sigma,
            self.settings.seed.wrapping_add(self.iterations as u64),
            deadline,
            max_evaluations,
            &mut self.fine,
            self.stop,
            search_key,
            better,
        )?;
        for w in self.workers.iter_mut() {
            w.1.clone_from(&self.q_via);
        }
        self.iterations += o.evaluations.div_ceil(per_sweep);
        if let Some(cap) = self.settings.iterations {
            self.iterations = self.iterations.min(cap);
        }
        Ok(o.improved)
    }

    /// The fraction of the budget spent: of the evaluations under [`SmoothSettings::max_evaluations`]
    /// (runs at equal work follow the same schedule on any machine), else of the iteration cap (likewise),
    /// else of the time limit.
    fn spent(&self) -> f64 {
        match (self.settings.max_evaluations, self.settings.iterations) {
            (Some(cap), _) => self.evaluations() as f64 / cap.max(1) as f64,
            (None, Some(cap)) => self.iterations as f64 / cap.max(1) as f64,
            (None, None) => self.clock.elapsed().as_secs_f64() / self.settings.time_limit,
        }
    }

    /// Evaluations left under [`SmoothSettings::max_evaluations`] (`usize::MAX` without a cap).
    fn work_left(&self) -> usize {
        self.settings
            .max_evaluations
            .map_or(usize::MAX, |cap| cap.saturating_sub(self.evaluations()))
    }

    /// Trajectory evaluations of the workers.
    fn worker_evaluations(&self) -> usize {
        self.workers.iter().map(|w| w.0.evaluations).sum()
    }

    /// All trajectory evaluations so far.
    pub fn evaluations(&self) -> usize {
        self.start_evaluations + self.worker_evaluations()
    }
}
