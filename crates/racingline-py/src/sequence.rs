//! Bindings of `racingline::strategy` and `racingline::task`: `sequence`, `verify_sequence`,
//! `scenario_info`, `SCENARIO_NAMES`. A scenario is a built-in name, a file path, or scenario YAML/JSON
//! text (`text=True`; what `racingline.sequence.Scenario` sends). Results are plain dicts in the schema of
//! `racingline sequence --json`. A run holds no GIL; Ctrl-C stops it and returns the best sequence so far.

use crate::conversions::{guard, json_to_py, py_to_json};
use crate::errors::{CoreError, InvalidInputError};
use crate::interrupt::run_interruptible;
use pyo3::prelude::*;
use racingline::strategy::{
    metric_name, parse_metric, sequence as run_sequence, verify_sequence as verify, Costs,
    SequenceEntry, SequenceResult, SequenceSettings, Strategy,
};
use racingline::task::{Dir, Scenario, BUILTIN_SCENARIOS};
use serde_json::{json, Value};

fn load(scenario: &str, text: bool) -> PyResult<Scenario> {
    let s = if text {
        Scenario::from_yaml(scenario, "<scenario>")
    } else {
        Scenario::load(scenario)
    };
    Ok(s.map_err(CoreError::from)?)
}

fn costs_json(c: &Costs) -> Value {
    json!({"cartesian_m": c.cartesian_m, "time_s": c.time_s, "cspace_rad": c.cspace_rad})
}

fn deg3(a: &[f64; 3]) -> Vec<f64> {
    a.iter().map(|x| x.to_degrees()).collect()
}

/// The result in the schema of `racingline sequence --json`, plus status, history, counts, c1_layered.
pub fn result_json(s: &Scenario, r: &SequenceResult, interrupted: bool) -> Value {
    let entries: Vec<Value> = r
        .entries
        .iter()
        .map(|e| {
            json!({"task": e.task, "name": s.tasks[e.task].name, "k": e.k, "point": e.point,
                   "angles_deg": deg3(&e.angles), "direction": e.direction.name(), "q": e.q, "q_exit": e.q_exit})
        })
        .collect();
    let c = &r.counts;
    json!({
        "scenario": s.name,
        "strategy": r.strategy.name(),
        "metric": metric_name(&r.metric),
        "seconds": r.seconds,
        "order": r.order,
        "entries": entries,
        "cartesian_m": r.costs.cartesian_m,
        "time_s": r.costs.time_s,
        "cspace_rad": r.costs.cspace_rad,
        "status": if interrupted { racingline::budget::Termination::Interrupted.name() } else { r.status.name() },
        "history": r.history,
        "c1_layered": r.c1_layered.as_ref().map(costs_json),
        "counts": {"configurations": c.configurations, "poses": c.poses, "neighbourhoods": c.neighbourhoods,
                   "trackings": c.trackings, "coarse_trackings": c.coarse_trackings, "rejected": c.rejected},
    })
}

fn bad(msg: String) -> PyErr {
    InvalidInputError::new_err(msg)
}

fn f64s<const N: usize>(v: &Value, what: &str) -> PyResult<[f64; N]> {
    let a = v
        .as_array()
        .filter(|a| a.len() == N)
        .ok_or_else(|| bad(format!("{what}: must be a list of {N} numbers")))?;
    let mut out = [0.0; N];
    for (i, x) in a.iter().enumerate() {
        out[i] = x
            .as_f64()
            .ok_or_else(|| bad(format!("{what}[{i}]: must be a number")))?;
    }
    Ok(out)
}

/// A result dict back into a [`SequenceResult`] (for the check).
fn result_from_json(v: &Value) -> PyResult<SequenceResult> {
    let num = |k: &str| {
        v.get(k)
            .and_then(Value::as_f64)
            .ok_or_else(|| bad(format!("result.{k}: must be a number")))
    };
    let entries = v
        .get("entries")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("result.entries: must be a list".into()))?;
    let mut out = Vec::with_capacity(entries.len());
    for (j, e) in entries.iter().enumerate() {
        let w = |k: &str| format!("result.entries[{j}].{k}");
        let field = |k: &str| e.get(k).ok_or_else(|| bad(format!("{}: missing", w(k))));
        let task = field("task")?
            .as_u64()
            .ok_or_else(|| bad(format!("{}: must be an integer", w("task"))))?
            as usize;
        let direction = match field("direction")?.as_str() {
            Some("ccw") => Dir::Ccw,
            Some("cw") => Dir::Cw,
            _ => {
                return Err(bad(format!(
                    "{}: must be \"ccw\" or \"cw\"",
                    w("direction")
                )))
            }
        };
        out.push(SequenceEntry {
            task,
            k: field("k")?
                .as_f64()
                .ok_or_else(|| bad(format!("{}: must be a number", w("k"))))?,
            point: f64s::<3>(field("point")?, &w("point"))?,
            angles: f64s::<3>(field("angles_deg")?, &w("angles_deg"))?.map(f64::to_radians),
            direction,
            q: f64s::<6>(field("q")?, &w("q"))?,
            q_exit: f64s::<6>(field("q_exit")?, &w("q_exit"))?,
        });
    }
    let metric = parse_metric(v.get("metric").and_then(Value::as_str).unwrap_or("cspace"))
        .map_err(CoreError::from)?;
    Ok(SequenceResult {
        strategy: Strategy::C1,
        metric,
        seconds: 0.0,
        order: out.iter().map(|e| e.task).collect(),
        entries: out,
        costs: Costs {
            cartesian_m: num("cartesian_m")?,
            time_s: num("time_s")?,
            cspace_rad: num("cspace_rad")?,
        },
        c1_layered: None,
        history: vec![],
        status: racingline::budget::Termination::Converged,
        counts: Default::default(),
    })
}

/// Runs a strategy; see `racingline.sequence.sequence`.
#[pyfunction]
#[pyo3(signature = (scenario, strategy = "c1-c2", metric = "cspace", iterations = None, time_limit = None,
                    accuracy = None, seed = 0, text = false))]
#[allow(clippy::too_many_arguments)]
fn sequence<'py>(
    py: Python<'py>,
    scenario: &str,
    strategy: &str,
    metric: &str,
    iterations: Option<usize>,
    time_limit: Option<f64>,
    accuracy: Option<f64>,
    seed: u64,
    text: bool,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let sc = py.detach(|| load(scenario, text))?;
        let st: Strategy = strategy.parse().map_err(CoreError::from)?;
        let mut settings =
            SequenceSettings::new(st, parse_metric(metric).map_err(CoreError::from)?);
        settings.seed = seed;
        if iterations.is_some() {
            settings.nested.iterations = iterations;
        }
        settings.nested.time_limit = time_limit;
        if let Some(a) = accuracy {
            if !(a.is_finite() && a >= 0.0) {
                return Err(bad(format!("accuracy: {a}: must be a number >= 0")));
            }
            settings.nested.accuracy = a;
        }
        let (r, interrupted) = run_interruptible(
            py,
            |stop, _: &dyn Fn(())| run_sequence(&sc, &settings, Some(stop)),
            |_, ()| Ok(()),
        )?;
        let r = r.map_err(CoreError::from)?;
        json_to_py(py, &result_json(&sc, &r, interrupted))
    })
}

/// The independent check of a result dict: `None` when feasible, else the first violation.
#[pyfunction]
#[pyo3(signature = (scenario, result, text = false))]
fn verify_sequence(
    py: Python<'_>,
    scenario: &str,
    result: &Bound<'_, PyAny>,
    text: bool,
) -> PyResult<Option<String>> {
    guard(|| {
        let sc = load(scenario, text)?;
        let r = result_from_json(&py_to_json(result, "result")?)?;
        Ok(py.detach(|| verify(&sc, &r).err()))
    })
}

/// A summary of a scenario: name, robot, tool length and its tasks (name, kind, direction, length in m).
#[pyfunction]
#[pyo3(signature = (scenario, text = false))]
fn scenario_info<'py>(py: Python<'py>, scenario: &str, text: bool) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let sc = py.detach(|| load(scenario, text))?;
        let tasks: Vec<Value> = sc
            .tasks
            .iter()
            .map(|t| {
                let dir = match t.direction {
                    racingline::task::Direction::Ccw => "ccw",
                    racingline::task::Direction::Cw => "cw",
                    _ => "either",
                };
                json!({"name": t.name, "kind": t.kind_name(), "direction": dir, "length_m": t.length()})
            })
            .collect();
        let v = json!({"name": sc.name, "robot": sc.robot_name, "tool_length": sc.cell.tool_length, "tasks": tasks});
        json_to_py(py, &v)
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sequence, m)?)?;
    m.add_function(wrap_pyfunction!(verify_sequence, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_info, m)?)?;
    m.add("SCENARIO_NAMES", BUILTIN_SCENARIOS.map(|(n, _)| n).to_vec())?;
    m.add(
        "STRATEGY_NAMES",
        racingline::strategy::STRATEGY_NAMES.to_vec(),
    )?;
    Ok(())
}
