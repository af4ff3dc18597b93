//! The independent check of a plan (issue 15): re-checks a plan file — racingline's or another tool's in
//! the format of docs/plan-format.md — from its time stamps `t` and joint positions `q` alone, plus the
//! job's scenario. It shares no code path with the planner (except the collision model's code, which the
//! clearance re-check uses; [`clearance`] says precisely what is shared):
//!
//! - structure ([`structure`]): segments partition the samples, each job task visited exactly once, home
//!   at both ends, segment ends equal to the tasks' entry and exit configurations;
//! - joints ([`motion`]): position limits; velocity and acceleration by finite differences of `q` over
//!   `t` (a jump is a velocity beyond its bound); jerk by third differences, reported;
//! - tasks ([`tasks`]): at every effective sample the tool tip within the task's relaxation at the point
//!   being processed (its true shape: disk in-plane radius and out-of-plane offset, sphere, box extents),
//!   the orientation window in the neighbourhood frame at that point, the point advancing in the task's
//!   direction from entry to exit; poses by an independent FK and tool ([`pose`]);
//! - costs ([`cost`]) recomputed by formula from `q`;
//! - clearance ([`clearance`]): when the job declares solids, every segment re-checked by the certified
//!   check of its samples against a collision model built afresh from the job; [`verify_with`] takes any
//!   other [`ClearanceCheck`];
//! - one configuration's clearance ([`sampled`]) bounded by sampling, with distances of its own (a second
//!   computation of what the cell's IK filter decides, for chosen entries).
//!
//! The result is the first violation as a typed [`Violation`] (structure first, then in sample order,
//! then the costs), or the [`Summary`] of a plan that holds. Decisions and tolerances: docs/verify.md.

pub mod clearance;
pub mod cost;
pub mod motion;
pub mod pose;
pub mod sampled;
pub mod structure;
pub mod tasks;
pub mod violation;

pub use violation::{Summary, Violation, ViolationKind};

use crate::io::plan_file::PlanFile;
use crate::task::Scenario;

/// The clearance re-check the collision model plugs in: the first sample (or motion between two samples)
/// closer to an obstacle than allowed, as a [`ViolationKind::Clearance`] violation.
pub trait ClearanceCheck {
    /// Checks the whole trajectory of `plan`.
    fn check(&self, scenario: &Scenario, plan: &PlanFile) -> Option<Violation>;
}

/// Rank of a kind at the same sample: a sample's pose is checked before the motion into it (a spike in
/// one sample that turns the tool out of its window is an orientation violation first).
fn rank(kind: ViolationKind) -> u8 {
    match kind {
        ViolationKind::JointLimit => 0,
        ViolationKind::Position | ViolationKind::OutOfPlane | ViolationKind::Orientation => 1,
        ViolationKind::Direction => 2,
        ViolationKind::Velocity => 3,
        ViolationKind::Acceleration => 4,
        _ => 5,
    }
}

/// The earlier of two violations by (sample, rank).
fn earlier(a: Option<Violation>, b: Option<Violation>) -> Option<Violation> {
    match (a, b) {
        (Some(x), Some(y)) => {
            let key = |v: &Violation| (v.sample.unwrap_or(0), rank(v.kind));
            Some(if key(&y) < key(&x) { y } else { x })
        }
        (x, y) => x.or(y),
    }
}

/// Verifies `plan` against `scenario`: `Ok(summary)` when it holds, else the first violation. When the
/// job declares solids, every segment is re-checked for collisions ([`clearance::CertifiedClearance`]).
pub fn verify(scenario: &Scenario, plan: &PlanFile) -> Result<Summary, Violation> {
    match clearance::CertifiedClearance::of(scenario) {
        None => verify_with(scenario, plan, None),
        Some(Ok(c)) => verify_with(scenario, plan, Some(&c)),
        Some(Err(v)) => Err(v),
    }
}

/// [`verify`] of a plan in memory (the planner's check before it returns): the same checks on the plan
/// as it will be written.
pub fn check_plan(scenario: &Scenario, plan: &crate::plan::Plan) -> Result<Summary, Violation> {
    let file = PlanFile::from_plan(scenario, plan)
        .map_err(|e| Violation::new(ViolationKind::Structure, e.to_string()))?;
    verify(scenario, &file)
}

/// [`verify`] with a clearance check.
pub fn verify_with(
    scenario: &Scenario,
    plan: &PlanFile,
    clearance: Option<&dyn ClearanceCheck>,
) -> Result<Summary, Violation> {
    structure::check_arrays(plan)?;
    structure::check_home(scenario, plan)?;
    structure::check_segments(plan)?;
    structure::check_visits(scenario, plan)?;
    let visits = structure::visits(scenario, plan)?;
    let spec = scenario.cell.robot().spec();
    let mut summary = Summary {
        samples: plan.trajectory.q.len(),
        tasks: plan.tasks.len(),
        cycle_time: plan.trajectory.t[plan.trajectory.t.len() - 1] - plan.trajectory.t[0],
        window_margin: f64::INFINITY,
        ..Summary::default()
    };
    let mut first = motion::check_joints(spec, plan, &mut summary);
    let tool = pose::ToolModel::new(scenario);
    for v in &visits {
        let task = &scenario.tasks[v.task];
        first = earlier(
            first,
            tasks::check_visit(&tool, task, v, plan, &mut summary),
        );
        summary.max_jerk = summary
            .max_jerk
            .max(motion::max_jerk(plan, v.arrival, v.end));
    }
    if let Some(c) = clearance {
        first = earlier(first, c.check(scenario, plan));
    }
    if let Some(v) = first {
        return Err(v);
    }
    summary.costs_checked = cost::check_costs(spec, plan, &visits)?;
    Ok(summary)
}
