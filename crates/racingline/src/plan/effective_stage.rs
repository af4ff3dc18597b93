//! Stage 3 of a plan: the effective motions of the chosen entries (they depend on the entry only, not on
//! the order), each with its share of the time budget, made once per entry ([`Maker`] caches them).

use super::effective::{self, smoothable, Effective};
use super::effective_check::checked_motion;
use super::entries::task_motion;
use super::run::Run;
use super::{entry_point, PlanTask};
use crate::budget::Termination;
use crate::strategy::SequenceEntry;
use crate::task::TaskKind;
use crate::Result;

/// Makes effective motions and keeps every one it made.
pub(super) struct Maker {
    /// Processing time, s, of every task (what is left shares what is left of the budget).
    total_work: f64,
    /// Processing time of the tasks made for the final cycle so far, s.
    done_work: f64,
    /// Per task, the factor its processing time is lengthened by (`plan.slow_down`; 1 = the job's speed).
    pub slow: Vec<f64>,
    made: Vec<(SequenceEntry, Option<Effective>)>,
}

impl Maker {
    pub fn new(run: &Run) -> Self {
        let (scenario, settings) = (run.scenario, run.settings);
        let total_work = scenario
            .tasks
            .iter()
            .enumerate()
            .map(|(i, t)| effective::duration(t, &settings.task(i), run.dt))
            .sum();
        Maker {
            total_work,
            done_work: 0.0,
            slow: vec![1.0; scenario.tasks.len()],
            made: Vec::new(),
        }
    }

    /// The effective motion of `e`'s task from `e` (the Smoothed RBA unless switched off, not smoothable
    /// or interrupted), kept for [`Maker::get`] when it succeeds.
    pub fn make(&mut self, run: &mut Run, e: &SequenceEntry) -> Result<Option<Effective>> {
        let (scenario, settings, dt) = (run.scenario, run.settings, run.dt);
        let task = &scenario.tasks[e.task];
        let ep = entry_point(scenario, e);
        let motion = task_motion(scenario, settings, e.task, self.slow[e.task]);
        let mut smooth = settings.smooth;
        if let Some(total_limit) = settings.time_limit {
            // This task's share of what is left, by processing time (an evaluation's cost grows with the
            // number of samples).
            let left = (total_limit - run.clock.elapsed().as_secs_f64()).max(0.0);
            let share =
                effective::duration(task, &motion, dt) / (self.total_work - self.done_work).max(dt);
            smooth.time_limit = smooth.time_limit.min(0.9 * left * share.min(1.0));
        }
        if run.interrupted {
            // After a stop request: the start path only (feasible by construction, or repaired within
            // the probe's work bound), not the nominal path, which may leave the relaxation's window.
            smooth.iterations = Some(0);
        }
        let search = (settings.smooth_enabled && smoothable(task)).then_some(&smooth);
        let base = 1.0 + self.made.len() as f64;
        // Progress within the task: by iterations under a cap, else by its time budget.
        let started = std::time::Instant::now();
        let fraction = |it: usize| match smooth.iterations {
            Some(cap) => it as f64 / cap.max(1) as f64,
            None => started.elapsed().as_secs_f64() / smooth.time_limit.max(1e-9),
        };
        let stage = format!("effective {}", task.name);
        let stop = run.stop;
        let checked = checked_motion(scenario, e.task, &ep, &motion, search, dt, stop, |it, _| {
            run.report(base + fraction(it).min(1.0), stage.clone())
        })?;
        run.notes.extend(checked.note);
        let eff = checked.effective;
        if let Some((t, work)) = eff.as_ref().and_then(|x| Some((x.termination?, x.work))) {
            run.ended(t, work);
        }
        if eff
            .as_ref()
            .is_some_and(|x| x.termination == Some(Termination::Interrupted))
        {
            run.interrupted = true;
            run.notes.push(format!(
                "interrupted while smoothing task {}: its best trajectory so far is kept",
                task.name
            ));
        } else if run.interrupted && search.is_some() {
            run.notes.push(format!(
                "task {}: interrupted before its Smoothed RBA: it follows its start path (no search)",
                task.name
            ));
        }
        run.report(base + 1.0, stage);
        self.made.push((e.clone(), eff.clone()));
        Ok(eff)
    }

    /// The effective motion made from `e`, if any.
    fn get(&self, e: &SequenceEntry) -> Option<&Option<Effective>> {
        self.made.iter().find(|(c, _)| c == e).map(|(_, x)| x)
    }
}

/// The effective motion of every entry of the cycle (made where not made yet), and the plan's tasks in
/// visiting order starting at position `first` of `entries`.
pub(super) fn effective_stage(
    run: &mut Run,
    maker: &mut Maker,
    entries: &[SequenceEntry],
    first: usize,
) -> Result<Vec<PlanTask>> {
    let (scenario, settings) = (run.scenario, run.settings);
    for e in entries {
        if maker.get(e).is_none() {
            maker.make(run, e)?;
            maker.done_work +=
                effective::duration(&scenario.tasks[e.task], &settings.task(e.task), run.dt);
        }
    }
    if settings.smooth_enabled {
        for t in &scenario.tasks {
            if !smoothable(t) && !matches!(t.kind, TaskKind::Point { .. }) {
                run.notes.push(format!(
                    "task {}: the Smoothed RBA takes closed contours with no or a disk relaxation; this {} follows its nominal path",
                    t.name,
                    t.kind_name()
                ));
            }
        }
    }
    let n = entries.len();
    Ok((0..n)
        .map(|i| {
            let e = &entries[(first + i) % n];
            PlanTask {
                task: e.task,
                entry: entry_point(scenario, e),
                effective: maker.get(e).expect("made above").clone(),
            }
        })
        .collect())
}
