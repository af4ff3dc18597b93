//! Bindings of `racingline::verify`: `verify(plan, scenario, ...)` re-checks plan JSON text against scenario
//! YAML text and returns `{"ok": bool, "summary": str, "violation": dict or None}`; the checks are the
//! core's, the bindings only convert.

use crate::conversions::guard;
use crate::errors::CoreError;
use pyo3::prelude::*;
use racingline::io::plan_file::PlanFile;
use racingline::verify::{verify as run_verify, Violation};
use serde_json::{json, Value};

fn violation_json(v: &Violation) -> Value {
    let num = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
    json!({"kind": v.kind.name(), "sample": v.sample, "time": v.time, "joint": v.joint, "task": v.task,
           "value": num(v.value), "bound": num(v.bound), "unit": v.unit, "what": v.what,
           "message": v.to_string()})
}

/// Verifies plan JSON `plan` (named `plan_source` in messages) against the scenario (YAML text with
/// `text=True`, else a built-in name or path). Returns the result as JSON text.
#[pyfunction]
#[pyo3(signature = (plan, scenario, text = true, plan_source = "<plan>", source = "<job>"))]
fn verify(
    py: Python<'_>,
    plan: &str,
    scenario: &str,
    text: bool,
    plan_source: &str,
    source: &str,
) -> PyResult<String> {
    guard(|| {
        let sc = crate::plan::load_scenario(scenario, text, source)?;
        let file = PlanFile::from_json(plan, plan_source).map_err(CoreError::from)?;
        let r = py.detach(|| run_verify(&sc, &file));
        let out = match r {
            Ok(s) => json!({"ok": true, "summary": s.to_string(), "violation": Value::Null}),
            Err(v) => {
                json!({"ok": false, "summary": v.to_string(), "violation": violation_json(&v)})
            }
        };
        Ok(out.to_string())
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(verify, m)?)?;
    Ok(())
}
