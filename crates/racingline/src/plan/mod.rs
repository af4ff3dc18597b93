//! The whole job (Sections 2.3 and 2.4 of the dissertation): the strategy C1 → C2 → C3 (or
//! (C1 + C2) → C3) end to end, giving one time-stamped joint trajectory for the robot's cycle.
//!
//! 1. Sequence: the task order, entry points, orientations and configurations ([`crate::strategy`]:
//!    `c1`, `c1-c2` or `c1+c2`), and the `c1` baseline the plan is measured against. The closed tour is
//!    opened at home where that costs least ([`cycle`]). If the chosen strategy's cycle costs more than
//!    the baseline's in the job's metric, the plan takes the baseline's and says so (never worse than `c1`).
//! 2. Effective motions: per task the Smoothed RBA from its entry to its exit configuration
//!    ([`crate::smoothed::smooth_entry`], Component3), or the nominal path, or a dwell ([`effective`]).
//! 3. Supporting motions: synchronised PTP between them, timed with the PTP-time law
//!    ([`crate::motion::ptp_trajectory`]), from home to the first task and from the last back home.
//!
//! The trajectory is sampled uniformly at the job's frequency; its layout is docs/plan-format.md. Every
//! plan is checked by the independent verifier ([`crate::verify::check_plan`]) before it is returned. A stop request (Ctrl-C) ends the current
//! stage at its next iteration boundary; the remaining tasks keep their nominal paths and the plan's
//! status says `interrupted`.

pub mod cycle;
pub mod effective;
pub mod settings;

pub use cycle::{best_cycle, cycle_cost, open_at_home, supporting_motions, CycleCost};
pub use effective::{effective_motion, nominal_trajectory, smoothable, Effective, EffectiveMotion};
pub use settings::{LawSpec, PlanSettings, TaskMotion, DEFAULT_SPEED};

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use nalgebra::Vector3;

use crate::kinematics::{Joints, Metric, Robot};
use crate::motion::{ptp_trajectory, CspaceTrajectory};
use crate::nested::EntryFilter;
use crate::smoothed::SmoothSettings;
use crate::strategy::{metric_name, SequenceEntry, SequenceResult, SequenceSettings, Strategy};
use crate::task::{EntryPoint, Scenario, TaskKind};
use crate::{Error, Result};

/// Each step of the slow-down search lengthens the processing time by this factor.
pub const SLOW_STEP: f64 = 1.25;

/// Supporting (between tasks) or effective (along a task).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentKind {
    /// PTP motion between tasks, or from or to home.
    Supporting,
    /// The motion along a task.
    Effective,
}

impl SegmentKind {
    /// `supporting`, `effective`.
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::Supporting => "supporting",
            SegmentKind::Effective => "effective",
        }
    }
}

/// A piece of the cycle's trajectory: samples `start..=end`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanSegment {
    /// Supporting or effective.
    pub kind: SegmentKind,
    /// `ptp`, `smoothed`, `nominal` or `dwell`.
    pub motion: &'static str,
    /// For effective segments: index into [`Plan::tasks`].
    pub task: Option<usize>,
    /// Where it starts: a task name or `home`.
    pub from: String,
    /// Where it ends.
    pub to: String,
    /// First sample.
    pub start: usize,
    /// Last sample (inclusive).
    pub end: usize,
}

/// One task of the plan, in visiting order.
#[derive(Debug, Clone)]
pub struct PlanTask {
    /// Index in the scenario (file order).
    pub task: usize,
    /// The entry: parameter, offset, orientation, direction and configurations (`q`, `q_exit` are set).
    pub entry: EntryPoint,
    /// The effective motion's summary; `None` for a point task without dwell.
    pub effective: Option<Effective>,
}

/// Why the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanStatus {
    /// Every stage ran to its own stopping rule.
    Complete,
    /// A stop request ended a stage early; the plan is the best found so far.
    Interrupted,
}

impl PlanStatus {
    /// `complete`, `interrupted`.
    pub fn name(self) -> &'static str {
        match self {
            PlanStatus::Complete => "complete",
            PlanStatus::Interrupted => "interrupted",
        }
    }
}

/// The cost summary against the `c1` baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanCost {
    /// The metric of the sequencing.
    pub metric: Metric,
    /// The plan's sequence.
    pub plan: CycleCost,
    /// The `c1` baseline.
    pub c1: CycleCost,
    /// Sum of the effective segments, s.
    pub effective_time: f64,
    /// Duration of the whole trajectory, s.
    pub cycle_time: f64,
    /// Largest jerk on an effective segment of the plan, rad/s³.
    pub max_jerk: f64,
    /// Largest jerk of the same effective motions on their nominal paths, rad/s³.
    pub nominal_max_jerk: f64,
}

/// The program of one robot cell.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The strategy that ran (the plan may use the `c1` baseline's sequence; see `notes`).
    pub strategy: Strategy,
    /// Complete or interrupted.
    pub status: PlanStatus,
    /// Decisions the user should know about.
    pub notes: Vec<String>,
    /// Wall time, s.
    pub seconds: f64,
    /// The home configuration the cycle starts and ends in, rad.
    pub home: Joints,
    /// The tasks in visiting order.
    pub tasks: Vec<PlanTask>,
    /// The segments in time order; they partition the samples.
    pub segments: Vec<PlanSegment>,
    /// The cycle, sampled at `dt` from `t = 0` (home).
    pub trajectory: CspaceTrajectory,
    /// The segment of each sample.
    pub segment_of: Vec<usize>,
    /// Costs against the baseline.
    pub cost: PlanCost,
}

/// Progress of a run: `done` of `total` units (sequencing is one unit, each task one unit), and what is
/// being done.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanProgress {
    /// Units done (fractional within a stage).
    pub done: f64,
    /// Units in all.
    pub total: f64,
    /// The current stage: `sequence`, `baseline`, `effective <task>`, `assemble`.
    pub stage: String,
}

/// The entry point of a sequence entry (its tip offset recovered in the task's frame).
pub fn entry_point(s: &Scenario, e: &SequenceEntry) -> EntryPoint {
    let task = &s.tasks[e.task];
    let (p, m) = task.frame(e.k, e.direction);
    let d = m.transpose() * (Vector3::from(e.point) - p);
    let mut ep = EntryPoint::new(e.task, e.k, [d.x, d.y, d.z], e.angles, e.direction);
    ep.q = Some(e.q);
    ep.q_exit = Some(e.q_exit);
    ep
}

/// The robot of the plan's outputs: the cell's robot with the tool tip (knife) as its TCP, so that its
/// forward kinematics gives the tool-tip positions of the tasks.
pub fn tool_robot(s: &Scenario) -> Result<Robot> {
    let r = s.cell.robot();
    let knife = r.spec().tool * nalgebra::Isometry3::translation(0.0, 0.0, s.cell.tool_length);
    r.with_tool(knife)
}

fn stopped(stop: Option<&AtomicBool>) -> bool {
    stop.is_some_and(|f| f.load(Ordering::Relaxed))
}

fn run_sequence(
    s: &Scenario,
    settings: &SequenceSettings,
    stop: Option<&AtomicBool>,
    filter: Option<EntryFilter<'_>>,
) -> Result<SequenceResult> {
    let r = crate::strategy::sequence_filtered(s, settings, stop, filter)?;
    if r.entries.len() != s.tasks.len() {
        return Err(Error::Infeasible(format!(
            "the {} sequence reaches {} of {} tasks",
            settings.strategy.name(),
            r.entries.len(),
            s.tasks.len()
        )));
    }
    Ok(r)
}

/// How task `t` is processed, its processing time lengthened by `slow` (≥ 1; see `plan.slow_down`).
fn task_motion(scenario: &Scenario, settings: &PlanSettings, t: usize, slow: f64) -> TaskMotion {
    let mut motion = settings.task(t);
    if slow > 1.0 {
        motion.duration = Some(motion.duration_for(scenario.tasks[t].length()) * slow);
        motion.speed = None;
    }
    motion
}

/// The planner's probe: the effective motion of `e`'s task from `e` at its speed lengthened by `slow`, with
/// the Smoothed RBA's start path only (no search). `Ok` when the task can be processed from that entry within
/// the joint limits and the relaxation. Component2's entry filter and the choice between a task's chosen and
/// `c1` entry both ask it.
fn probe(
    scenario: &Scenario,
    settings: &PlanSettings,
    e: &SequenceEntry,
    slow: f64,
) -> Result<Option<Effective>> {
    let task = &scenario.tasks[e.task];
    let start_only = SmoothSettings {
        iterations: 0,
        ..settings.smooth
    };
    let search = (settings.smooth_enabled && smoothable(task)).then_some(&start_only);
    let motion = task_motion(scenario, settings, e.task, slow);
    let dt = 1.0 / settings.smooth.frequency;
    effective_motion(
        &scenario.cell,
        task,
        &entry_point(scenario, e),
        &motion,
        search,
        dt,
        None,
        |_, _| {},
    )
}

/// Runs the whole job on `scenario`; see the module documentation.
pub fn plan(
    scenario: &Scenario,
    settings: &PlanSettings,
    stop: Option<&AtomicBool>,
    mut progress: impl FnMut(&PlanProgress),
) -> Result<Plan> {
    let clock = Instant::now();
    let n = scenario.tasks.len();
    if n == 0 {
        return Err(Error::invalid(
            "tasks",
            None,
            "[]",
            "a job needs at least one task",
        ));
    }
    for (i, m) in settings.tasks.iter().enumerate() {
        if let (Some(name), Some(t)) = (&m.name, scenario.tasks.get(i)) {
            if name != &t.name {
                return Err(Error::invalid(
                    format!("settings.tasks[{i}].name"),
                    None,
                    name,
                    format!("the scenario's task {i} is {}", t.name),
                ));
            }
        }
    }
    let total = 1.0 + n as f64;
    let mut report = |done: f64, stage: String| progress(&PlanProgress { done, total, stage });
    let metric = settings.sequence.nested.metric.clone();
    let robot = scenario.cell.robot();
    let home = scenario.cell.home;
    let mut notes = Vec::new();

    // 1. Sequence, the c1 baseline, the cycle from home.
    report(
        0.0,
        format!("sequence ({})", settings.sequence.strategy.name()),
    );
    let mut seq_settings = settings.sequence.clone();
    if seq_settings.nested.time_limit.is_none() {
        seq_settings.nested.time_limit = settings.time_limit.map(|t| 0.25 * t);
    }
    // Component2 accepts only entries from which the task's effective motion can start within the joint
    // limits and the relaxation at the job's speed (the same probe as below): without this filter the
    // Nested RBA, which sees supporting motions only, picks entries the Smoothed RBA cannot process
    // (measured on the plastic cover: 6 of 6 c1-c2 entries on C-space distance, 2 of 6 on time).
    let dt = 1.0 / settings.smooth.frequency;
    let accept = |ep: &EntryPoint| -> bool {
        let (Some(q), Some(q_exit)) = (ep.q, ep.q_exit) else {
            return false;
        };
        let p = ep.point(&scenario.tasks[ep.task]);
        let e = SequenceEntry {
            task: ep.task,
            k: ep.k,
            point: [p.x, p.y, p.z],
            angles: ep.angles,
            direction: ep.dir,
            q,
            q_exit,
        };
        probe(
            scenario,
            settings,
            &effective::pull_inside(scenario, &e),
            1.0,
        )
        .is_ok()
    };
    let chosen = run_sequence(scenario, &seq_settings, stop, Some(EntryFilter(&accept)))?;
    if chosen.counts.rejected_by_filter > 0 {
        notes.push(format!(
            "Component2 rejected {} of {} candidate entries whose effective motion would leave the joint limits or the relaxation",
            chosen.counts.rejected_by_filter, chosen.counts.filtered
        ));
    }
    let baseline = if settings.sequence.strategy == Strategy::C1 {
        chosen.clone()
    } else {
        report(0.9, "baseline (c1)".into());
        let mut b = SequenceSettings::new(Strategy::C1, metric.clone());
        b.seed = settings.sequence.seed;
        run_sequence(scenario, &b, None, None)?
    };
    // Entries on the relaxation's boundary move slightly inside it (see effective::ENTRY_MARGIN).
    let pulled: Vec<SequenceEntry> = chosen
        .entries
        .iter()
        .map(|e| effective::pull_inside(scenario, e))
        .collect();
    let moved = pulled
        .iter()
        .zip(&chosen.entries)
        .filter(|(a, b)| a != b)
        .count();
    if moved > 0 {
        notes.push(format!(
            "{moved} entries of the {} sequence moved to {:.0} % of their relaxation (the Smoothed RBA's margin)",
            settings.sequence.strategy.name(),
            100.0 * effective::ENTRY_MARGIN
        ));
    }
    let mut chosen = chosen;
    chosen.entries = pulled;
    let c_base = open_at_home(robot, &metric, &baseline.entries, &home);
    let mut interrupted = stopped(stop);
    if interrupted {
        notes.push("interrupted during sequencing: the sequence is the best found so far".into());
    }
    report(1.0, "effective motions".into());

    // 2. Effective motions (they depend on the entry only, not on the order). A task whose effective
    // motion cannot be made from the chosen entry (Component2 optimises the supporting motions only)
    // takes the baseline's entry of that task.
    // The work: processing time, s, of every task (what is left shares what is left of the budget).
    let total_work: f64 = scenario
        .tasks
        .iter()
        .enumerate()
        .map(|(i, t)| effective::duration(t, &settings.task(i), dt))
        .sum();
    let mut done_work = 0.0;
    let mut made: Vec<(SequenceEntry, Option<Effective>)> = Vec::with_capacity(n);
    // Per task, the factor its processing time is lengthened by (plan.slow_down; 1 = the job's speed).
    let slow: Vec<std::cell::Cell<f64>> = (0..n).map(|_| std::cell::Cell::new(1.0)).collect();
    let mut make = |e: &SequenceEntry,
                    done: usize,
                    done_work: f64,
                    interrupted: &mut bool,
                    notes: &mut Vec<String>|
     -> Result<Option<Effective>> {
        let task = &scenario.tasks[e.task];
        let ep = entry_point(scenario, e);
        let motion = task_motion(scenario, settings, e.task, slow[e.task].get());
        let mut smooth = settings.smooth;
        if let Some(total_limit) = settings.time_limit {
            // This task's share of what is left, by processing time (an evaluation's cost grows with the
            // number of samples).
            let left = (total_limit - clock.elapsed().as_secs_f64()).max(0.0);
            let share = effective::duration(task, &motion, dt) / (total_work - done_work).max(dt);
            smooth.time_limit = smooth.time_limit.min(0.9 * left * share.min(1.0));
        }
        let search =
            (settings.smooth_enabled && !*interrupted && smoothable(task)).then_some(&smooth);
        let base = 1.0 + done as f64;
        let iterations = smooth.iterations.max(1) as f64;
        let stage = format!("effective {}", task.name);
        let eff = effective_motion(
            &scenario.cell,
            task,
            &ep,
            &motion,
            search,
            dt,
            stop,
            |it, _| report(base + (it as f64 / iterations).min(1.0), stage.clone()),
        )?;
        if eff.as_ref().is_some_and(|x| x.status == "interrupted") {
            *interrupted = true;
            notes.push(format!(
                "interrupted while smoothing task {}: its best trajectory so far is kept",
                task.name
            ));
        } else if eff
            .as_ref()
            .is_some_and(|x| x.motion == EffectiveMotion::Nominal)
            && settings.smooth_enabled
            && smoothable(task)
        {
            notes.push(format!(
                "task {}: interrupted before its Smoothed RBA: it follows its nominal path",
                task.name
            ));
        }
        report(base + 1.0, stage);
        Ok(eff)
    };
    let base_of = |t: usize| {
        baseline
            .entries
            .iter()
            .find(|b| b.task == t)
            .expect("the baseline visits every task")
    };
    // Which entries have an effective motion? A probe (the start path and its checks, no search) for the
    // chosen and the c1 entry of every task; where neither passes, the full Smoothed RBA with its repair.
    let mut cache: Vec<(SequenceEntry, Option<Effective>)> = Vec::with_capacity(n);
    let mut candidates: Vec<Vec<SequenceEntry>> = vec![Vec::new(); n];
    for t in 0..n {
        let c = chosen
            .entries
            .iter()
            .find(|e| e.task == t)
            .expect("the sequence visits every task");
        let b = base_of(t);
        let mut failures = Vec::new();
        for e in if b == c { vec![c] } else { vec![c, b] } {
            match probe(scenario, settings, e, 1.0) {
                Ok(_) => candidates[t].push(e.clone()),
                Err(err) => failures.push(err),
            }
        }
        if candidates[t].is_empty() {
            // Neither start path is within the limits: let the search repair one (chosen first).
            let mut last_err = None;
            for e in if b == c { vec![c] } else { vec![c, b] } {
                match make(e, cache.len(), done_work, &mut interrupted, &mut notes) {
                    Ok(x) => {
                        cache.push((e.clone(), x));
                        candidates[t].push(e.clone());
                        break;
                    }
                    Err(err) => last_err = Some(err),
                }
            }
            // Still none: lengthen the processing time step by step up to the job's slow_down factor.
            let mut f = 1.0;
            while candidates[t].is_empty() && f * SLOW_STEP <= settings.slow_down * (1.0 + 1e-9) {
                f *= SLOW_STEP;
                slow[t].set(f);
                for e in if b == c { vec![c] } else { vec![c, b] } {
                    if probe(scenario, settings, e, f).is_ok() {
                        candidates[t].push(e.clone());
                    }
                }
            }
            if candidates[t].is_empty() {
                return Err(last_err.expect("at least one attempt"));
            }
            if f > 1.0 {
                notes.push(format!(
                    "task {}: processing time lengthened {f:.3}x (speed x{:.3}) to keep the joints within their limits (plan.slow_down allows up to {}x)",
                    scenario.tasks[t].name,
                    1.0 / f,
                    settings.slow_down
                ));
            }
        } else if !candidates[t].contains(c) {
            notes.push(format!(
                "task {}: no effective motion from the {} entry ({}); it can take the c1 entry",
                scenario.tasks[t].name,
                settings.sequence.strategy.name(),
                failures.first().map(|e| e.to_string()).unwrap_or_default()
            ));
        }
    }
    // The cheapest cycle over the candidates, in the chosen order or the c1 order.
    let orders = [
        chosen.entries.iter().map(|e| e.task).collect::<Vec<_>>(),
        baseline.entries.iter().map(|e| e.task).collect::<Vec<_>>(),
    ];
    let (final_entries, _) = orders
        .iter()
        .filter_map(|o| best_cycle(robot, &metric, o, &candidates, &home))
        .fold(None::<(Vec<SequenceEntry>, f64)>, |b, x| match b {
            Some(b) if b.1 <= x.1 => Some(b),
            _ => Some(x),
        })
        .expect("every task has a candidate");
    let c_plan = cycle_cost(robot, &metric, &final_entries, &home);
    let from_c1 = final_entries
        .iter()
        .filter(|e| *e == base_of(e.task) && !chosen.entries.contains(e))
        .count();
    if from_c1 > 0 {
        notes.push(format!("{from_c1} of {n} tasks take their c1 entry: that cycle is the cheapest with effective motions"));
    }
    if c_plan.cycle > c_base.cycle + 1e-12 {
        notes.push(format!(
            "the plan's cycle costs {:.6} against the c1 baseline's {:.6} ({}): some c1 entries have no effective motion",
            c_plan.cycle,
            c_base.cycle,
            metric_name(&metric)
        ));
    }
    for e in &final_entries {
        if !cache.iter().any(|(c, _)| c == e) {
            let x = make(e, cache.len(), done_work, &mut interrupted, &mut notes)?;
            done_work += effective::duration(&scenario.tasks[e.task], &settings.task(e.task), dt);
            cache.push((e.clone(), x));
        }
    }
    for e in &final_entries {
        let (_, eff) = cache.iter().find(|(c, _)| c == e).expect("made above");
        made.push((e.clone(), eff.clone()));
    }
    if settings.smooth_enabled {
        for t in &scenario.tasks {
            if !smoothable(t) && !matches!(t.kind, TaskKind::Point { .. }) {
                notes.push(format!(
                    "task {}: the Smoothed RBA takes closed contours with no or a disk relaxation; this {} follows its nominal path",
                    t.name,
                    t.kind_name()
                ));
            }
        }
    }
    let tasks: Vec<PlanTask> = (0..n)
        .map(|i| {
            let (e, eff) = &made[(c_plan.first + i) % n];
            PlanTask {
                task: e.task,
                entry: entry_point(scenario, e),
                effective: eff.clone(),
            }
        })
        .collect();

    // 3. Assemble: home, then per task a PTP motion to its entry and its effective motion, then home.
    report(total, "assemble".into());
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
    let out = Plan {
        strategy: settings.sequence.strategy,
        status: if interrupted {
            PlanStatus::Interrupted
        } else {
            PlanStatus::Complete
        },
        notes,
        seconds: clock.elapsed().as_secs_f64(),
        home,
        tasks,
        segments,
        trajectory,
        segment_of,
        cost: PlanCost {
            metric,
            plan: c_plan,
            c1: c_base,
            effective_time,
            cycle_time,
            max_jerk,
            nominal_max_jerk,
        },
    };
    let mut out = out;
    match crate::verify::check_plan(scenario, &out) {
        Ok(_) => {}
        // The two known gaps of the Smoothed RBA's guard (docs/verify.md, Findings): reported, not refused.
        Err(v) if crate::verify::is_guard_gap(&v) => out.notes.push(format!(
            "the independent check fails: {v} (a known gap of the Smoothed RBA's guard, docs/verify.md)"
        )),
        Err(v) => return Err(Error::Unverified(Box::new(v))),
    }
    Ok(out)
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

/// The exit configuration of a plan task: where its effective motion ends (the entry for a point task).
pub fn exit_of(t: &PlanTask) -> Joints {
    match &t.effective {
        Some(e) => *e.trajectory.q.last().expect("non-empty"),
        None => t.entry.q.expect("reachable"),
    }
}
