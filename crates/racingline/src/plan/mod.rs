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
//! status says `interrupted` ([`crate::budget::Termination`], the one vocabulary of every component).

mod assemble;
pub mod cycle;
pub mod effective;
mod effective_check;
mod effective_stage;
mod entries;
mod law_spec;
pub mod limits;
mod run;
mod sequence;
mod start_paths;
pub mod settings;
pub mod supporting;

pub use cycle::{
    best_cycle, best_cycle_by, cycle_cost, open_at_home, supporting_motions, CycleCost,
};
pub use effective::{effective_motion, nominal_trajectory, smoothable, Effective, EffectiveMotion};
pub use settings::{LawSpec, PlanSettings, TaskMotion, DEFAULT_SPEED};

use std::sync::atomic::AtomicBool;

use nalgebra::Vector3;

use crate::budget::{Termination, Work};
use crate::kinematics::{Joints, Metric, Robot};
use crate::motion::CspaceTrajectory;
use crate::strategy::{SequenceEntry, Strategy};
use crate::task::{EntryPoint, Scenario};
use crate::{Error, Result};
use effective_stage::{effective_stage, Maker};
use run::Run;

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
    /// A detour's via points, where it rests between `from` and `to` (empty for a straight PTP and for
    /// effective segments).
    pub vias: Vec<Joints>,
    /// The segment's clearance (`None`: the cell has no collision model).
    pub clearance: Option<SegmentClearance>,
}

/// How close a segment comes to anything: the smallest distance over its samples with the pair that has
/// it, and for supporting segments the certified lower bound along the whole motion.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SegmentClearance {
    /// Smallest distance over the samples, m.
    pub distance: f64,
    /// The moving solid of the closest pair (a link or tool solid).
    pub a: String,
    /// The other solid.
    pub b: String,
    /// Certified lower bound on the clearance between the samples too (the motion check), m.
    pub certified: Option<f64>,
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
    /// How the run ended, in the one vocabulary of [`crate::budget`]: the most severe of its stages'
    /// terminations (`interrupted` over `time_limit` over `iteration_limit` over `converged`).
    pub status: Termination,
    /// Work of all stages: Component2's main-loop iterations and configuration evaluations plus the
    /// Smoothed RBA's iterations and trajectory evaluations of every task.
    pub work: Work,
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

/// Runs the whole job on `scenario`; see the module documentation.
pub fn plan(
    scenario: &Scenario,
    settings: &PlanSettings,
    stop: Option<&AtomicBool>,
    mut progress: impl FnMut(&PlanProgress),
) -> Result<Plan> {
    check_inputs(scenario, settings)?;
    limits::processing_times(scenario, settings)?;
    let mut run = Run::new(scenario, settings, stop, &mut progress);
    // 1. Sequence, the c1 baseline, the cycle from home.
    let seq = sequence::sequence_stage(&mut run)?;
    // 2. Which entries have an effective motion; the cheapest cycle over them. A task whose effective
    // motion cannot be made from the chosen entry (Component2 optimises the supporting motions only)
    // takes the baseline's entry of that task.
    let mut maker = Maker::new(&run);
    let candidates = entries::candidates(&mut run, &seq, &mut maker)?;
    let (entries, c_plan) = entries::choose_cycle(&mut run, &seq, &candidates)?;
    // 3. The effective motions of the cycle's entries.
    let tasks = effective_stage(&mut run, &mut maker, &entries, c_plan.first)?;
    // 4.–5. Supporting motions and the assembled trajectory.
    run.report(run.total, "assemble".into());
    let mut out = assemble::assemble_plan(run, tasks, c_plan, seq.c_base)?;
    if scenario.collision.is_none() {
        out.notes.push(
            "not collision-checked: the job describes no cell solids (obstacles, workpiece body, \
             collision, floor or tool radius; docs/collision.md)"
                .into(),
        );
    }
    // 6. The independent check.
    // Every violation refuses the plan (the Smoothed RBA's guard keeps the disk's plane and the whole
    // window between its via points: docs/verify.md, Findings).
    if let Err(v) = crate::verify::check_plan(scenario, &out) {
        return Err(Error::Unverified(Box::new(v)));
    }
    Ok(out)
}

/// The checks of the inputs `plan` makes before it starts.
fn check_inputs(scenario: &Scenario, settings: &PlanSettings) -> Result<()> {
    if scenario.tasks.is_empty() {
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
    Ok(())
}

/// The exit configuration of a plan task: where its effective motion ends (the entry for a point task).
pub fn exit_of(t: &PlanTask) -> Joints {
    match &t.effective {
        Some(e) => *e.trajectory.q.last().expect("non-empty"),
        None => t.entry.q.expect("reachable"),
    }
}
