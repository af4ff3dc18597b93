//! Bindings of `racingline::plan`: `plan(scenario, settings_json, ...)` runs the whole job and returns the
//! plan as JSON text in the layout of docs/plan-format.md (without the `job` key, which the Python layer
//! adds). The run holds no GIL; progress reports reach the Python callback; Ctrl-C ends the current stage
//! at its next iteration boundary and returns the plan found so far, marked interrupted.

use crate::conversions::guard;
use crate::errors::CoreError;
use crate::interrupt::run_interruptible;
use crate::robot::PyRobot;
use pyo3::prelude::*;
use racingline::kinematics::AngleUnit;
use racingline::plan::limits::processing_times;
use racingline::plan::{
    plan as run_plan, tool_robot, Plan, PlanProgress, PlanSettings, PlanStatus,
};
use racingline::strategy::metric_name;
use racingline::task::{Cell, Scenario, TaskKind};
use serde_json::{json, Value};

/// Samples of a task's nominal path (world, m) as processed from its entry; closed paths repeat the
/// first point.
fn nominal_path(s: &Scenario, t: &racingline::plan::PlanTask) -> Vec<[f64; 3]> {
    let task = &s.tasks[t.task];
    let n = match task.kind {
        TaskKind::Contour(_) => 128,
        TaskKind::Segment { .. } => 1,
        TaskKind::Point { .. } => 0,
    };
    (0..=n)
        .map(|j| {
            let f = if n == 0 { 0.0 } else { j as f64 / n as f64 };
            let (p, _) = task.along(t.entry.k, t.entry.dir, f);
            [p.x, p.y, p.z]
        })
        .collect()
}

fn plan_json(s: &Scenario, p: &Plan) -> PyResult<Value> {
    let robot = s.cell.robot();
    let spec = robot.spec();
    let tip = tool_robot(s).map_err(CoreError::from)?;
    let tasks: Vec<Value> = p
        .tasks
        .iter()
        .map(|t| {
            let task = &s.tasks[t.task];
            let pt = t.entry.point(task);
            let eff = t.effective.as_ref().map(|e| {
                json!({"law": e.law, "motion": e.motion.name(), "duration": e.duration,
                       "initial_max_jerk": e.initial_max_jerk, "final_max_jerk": e.final_max_jerk,
                       "iterations": e.iterations, "status": e.status,
                       "max_deviation_m": e.max_deviation.0, "max_deviation_rad": e.max_deviation.1})
            });
            json!({
                "task": t.task, "name": task.name, "kind": task.kind_name(), "direction": t.entry.dir.name(),
                "k": t.entry.k, "entry_point": [pt.x, pt.y, pt.z],
                "angles_deg": t.entry.angles.map(f64::to_degrees),
                "q_entry": t.entry.q, "q_exit": racingline::plan::exit_of(t),
                "nominal_path": nominal_path(s, t), "tolerance": task.tolerance.radius(), "effective": eff,
            })
        })
        .collect();
    let dt = p.trajectory.dt;
    let segments: Vec<Value> = p
        .segments
        .iter()
        .map(|g| {
            json!({"kind": g.kind.name(), "motion": g.motion, "task": g.task, "from": g.from, "to": g.to,
                   "start": g.start, "end": g.end, "t_start": g.start as f64 * dt, "t_end": g.end as f64 * dt})
        })
        .collect();
    let tr = &p.trajectory;
    let t: Vec<f64> = (0..tr.len()).map(|i| i as f64 * dt).collect();
    let c = &p.cost;
    let improvement = |plan: f64, base: f64| if base > 0.0 { 1.0 - plan / base } else { 0.0 };
    Ok(json!({
        "format": "racingline-plan",
        "version": 1,
        "racingline_version": racingline::VERSION,
        "status": p.status.name(),
        "notes": p.notes,
        "seconds": p.seconds,
        "robot": {
            "name": s.robot_name, "joint_names": ["a1", "a2", "a3", "a4", "a5", "a6"],
            "lower": spec.min, "upper": spec.max, "max_velocity": spec.max_velocity,
            "max_acceleration": spec.max_acceleration, "tool_length": s.cell.tool_length, "home": p.home,
            "yaml": tip.to_yaml(AngleUnit::Deg),
        },
        "strategy": p.strategy.name(),
        "metric": metric_name(&c.metric),
        "tasks": tasks,
        "segments": segments,
        "trajectory": {"dt": dt, "t": t, "q": tr.q, "qd": tr.qd, "qdd": tr.qdd, "jerk": tr.qddd, "segment": p.segment_of},
        "cost": {
            "metric": metric_name(&c.metric),
            "tour": {"plan": c.plan.tour, "c1": c.c1.tour, "improvement": improvement(c.plan.tour, c.c1.tour)},
            "supporting": {"plan": c.plan.cycle, "c1": c.c1.cycle, "improvement": improvement(c.plan.cycle, c.c1.cycle)},
            "supporting_time": {"plan": c.plan.cycle_time, "c1": c.c1.cycle_time},
            "effective_time": c.effective_time,
            "cycle_time": c.cycle_time,
            "max_jerk": {"plan": c.max_jerk, "nominal": c.nominal_max_jerk},
        },
    }))
}

/// Runs the whole job; see `racingline.plan`. `scenario` is scenario YAML text (`text=True`) or a name
/// or path; `robot` replaces the scenario's preset (its tool is replaced by the scenario's tool length).
#[pyfunction]
#[pyo3(signature = (scenario, settings, text = true, source = "<job>", robot = None, progress = None))]
fn plan(
    py: Python<'_>,
    scenario: &str,
    settings: &str,
    text: bool,
    source: &str,
    robot: Option<PyRef<'_, PyRobot>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    guard(|| {
        let mut sc = if text {
            Scenario::from_yaml(scenario, source)
        } else {
            Scenario::load(scenario)
        }
        .map_err(CoreError::from)?;
        if let Some(r) = robot {
            sc.cell = Cell::with_mount(&r.inner, sc.cell.mount, sc.cell.tool_length, sc.cell.home)
                .map_err(CoreError::from)?;
            sc.robot_name = r.inner.name().to_string();
        }
        let settings = PlanSettings::from_json(settings).map_err(CoreError::from)?;
        let (result, interrupted) = run_interruptible(
            py,
            |stop, report| {
                run_plan(&sc, &settings, Some(stop), |p: &PlanProgress| {
                    report(p.clone())
                })
            },
            |py, p: PlanProgress| match &progress {
                Some(cb) => cb.call1(py, (p.done, p.total, p.stage)).map(|_| ()),
                None => Ok(()),
            },
        )?;
        let mut p = result.map_err(CoreError::from)?;
        if interrupted && p.status != PlanStatus::Interrupted {
            p.status = PlanStatus::Interrupted;
            p.notes
                .push("interrupted (Ctrl-C) after the last stage had finished".into());
        }
        let v = plan_json(&sc, &p)?;
        Ok(v.to_string())
    })
}

/// Checks a job's scenario and settings as `plan` does before it starts (every field, every size bound)
/// and returns per task (file order) `(name, processing time s, dwell s)`; plans nothing.
#[pyfunction]
#[pyo3(signature = (scenario, settings, text = true, source = "<job>"))]
fn plan_check(
    scenario: &str,
    settings: &str,
    text: bool,
    source: &str,
) -> PyResult<Vec<(String, f64, f64)>> {
    guard(|| {
        let sc = if text {
            Scenario::from_yaml(scenario, source)
        } else {
            Scenario::load(scenario)
        }
        .map_err(CoreError::from)?;
        let settings = PlanSettings::from_json(settings).map_err(CoreError::from)?;
        let times = processing_times(&sc, &settings).map_err(CoreError::from)?;
        Ok(sc
            .tasks
            .iter()
            .zip(times)
            .map(|(t, (time, dwell))| (t.name.clone(), time, dwell))
            .collect())
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan_check, m)?)?;
    Ok(())
}
