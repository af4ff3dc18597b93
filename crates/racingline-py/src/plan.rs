//! Bindings of `racingline::plan`: `plan(scenario, settings_json, ...)` runs the whole job and returns the
//! plan as JSON text in the layout of docs/plan-format.md (without the `job` key, which the Python layer
//! adds). The run holds no GIL; progress reports reach the Python callback; Ctrl-C ends the current stage
//! at its next iteration boundary and returns the plan found so far, marked interrupted.

use crate::conversions::guard;
use crate::errors::CoreError;
use crate::interrupt::run_interruptible;
use crate::robot::PyRobot;
use pyo3::prelude::*;
use racingline::budget::Termination;
use racingline::io::plan_file::PlanFile;
use racingline::plan::limits::processing_times;
use racingline::plan::{plan as run_plan, LawSpec, PlanProgress, PlanSettings};
use racingline::task::{Cell, Scenario};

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
        let mut sc = load_scenario(scenario, text, source)?;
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
        if interrupted && p.status != Termination::Interrupted {
            p.status = Termination::Interrupted;
            p.notes
                .push("interrupted (Ctrl-C) after the last stage had finished".into());
        }
        Ok(PlanFile::from_plan(&sc, &p)
            .and_then(|f| f.to_json())
            .map_err(CoreError::from)?)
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
        let sc = load_scenario(scenario, text, source)?;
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

/// A task's motion law as job JSON (`None`: the default law), checked by the core ([`LawSpec::validate`]:
/// the check the planner makes) and returned as JSON with its defaults filled in; raises `InvalidInputError`
/// with `field` (`law`, `law.accel`, `law.t`, ...), `index`, `value` and `reason`.
#[pyfunction]
#[pyo3(signature = (law = None))]
fn check_law(law: Option<&str>) -> PyResult<String> {
    guard(|| Ok(LawSpec::normalise_json(law).map_err(CoreError::from)?))
}

/// Checks plan settings JSON (any subset of the fields; the rest take their defaults) as `plan` does, without
/// a scenario; raises `InvalidInputError` with the settings `field` (`settings.frequency`), `value`, `reason`.
#[pyfunction]
fn check_plan_settings(settings: &str) -> PyResult<()> {
    guard(|| {
        PlanSettings::from_json(settings).map_err(CoreError::from)?;
        Ok(())
    })
}

/// The scenario of a binding call: YAML text (`text`, named `source` in messages) or a name or path.
pub(crate) fn load_scenario(scenario: &str, text: bool, source: &str) -> PyResult<Scenario> {
    let sc = if text {
        Scenario::from_yaml(scenario, source)
    } else {
        Scenario::load(scenario)
    };
    Ok(sc.map_err(CoreError::from)?)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan_check, m)?)?;
    m.add_function(wrap_pyfunction!(check_law, m)?)?;
    m.add_function(wrap_pyfunction!(check_plan_settings, m)?)?;
    Ok(())
}
