//! Sizes that follow from a user's numbers, bounded before anything is allocated.
//!
//! A job's speeds, durations, dwell times, sample rate and via count decide how many samples a plan
//! holds; a careless `speed: 1e-6` or `duration: 1e5` would ask for gigabytes (and abort the process on
//! the allocation) long before any limit could stop it. [`processing_times`] computes every task's
//! processing time as the planner will (its length at its speed, or its duration; plus its dwell), and
//! refuses a plan whose samples would exceed [`MAX_SAMPLES`], before the run starts. [`super::plan`] calls
//! it first, and `racingline plan --check` calls it too, so the check refuses everything the plan would.
//!
//! Decision (issue 15 item 8): one million samples per plan (2.8 h of program at 100 Hz, about 200 MB of
//! trajectory arrays) is far beyond any cell program and far below what a workstation can hold.

use crate::task::Scenario;
use crate::{Error, Result};

use super::PlanSettings;

/// The most samples one plan may hold (every task at the sample rate, its largest slow-down included).
pub use crate::smoothed::limits::MAX_SAMPLES;

/// Per task (file order): the processing time (s) at its speed or duration, without the dwell, and its
/// dwell (s). Errors name the settings field that makes the plan too large.
pub fn processing_times(scenario: &Scenario, settings: &PlanSettings) -> Result<Vec<(f64, f64)>> {
    let freq = settings.smooth.frequency;
    let mut total = 0.0;
    let mut out = Vec::with_capacity(scenario.tasks.len());
    for (i, task) in scenario.tasks.iter().enumerate() {
        let m = settings.task(i);
        let time = m.duration_for(task.length());
        let samples = (time * settings.slow_down + m.dwell) * freq;
        total += samples;
        if !(samples.is_finite() && samples <= MAX_SAMPLES && total <= MAX_SAMPLES) {
            let (field, value) = match (m.duration, m.speed) {
                _ if m.dwell * freq > 0.5 * MAX_SAMPLES => ("dwell", m.dwell),
                (Some(d), _) => ("duration", d),
                (None, Some(v)) => ("speed", v),
                (None, None) => ("speed", super::DEFAULT_SPEED),
            };
            return Err(Error::invalid(
                format!("settings.tasks[{i}].{field}"),
                None,
                num(value),
                format!(
                    "task {} would take {} s ({:.3e} samples at {} Hz{}); a plan holds at most {:.0e} \
                     samples",
                    task.name,
                    fmt_secs(time + m.dwell),
                    samples,
                    freq,
                    if total > samples { ", with the tasks before it" } else { "" },
                    MAX_SAMPLES
                ),
            ));
        }
        out.push((time, m.dwell));
    }
    Ok(out)
}

/// A number as a message shows it: plainly in the usual range, else in scientific notation (a
/// `speed: 1e-300` printed as three hundred zeros).
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e9).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn fmt_secs(s: f64) -> String {
    if s.is_finite() && s < 1e6 {
        format!("{s:.1}")
    } else {
        format!("{s:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::DEFAULT_SPEED;

    fn times(json: &str) -> Result<Vec<(f64, f64)>> {
        let sc = Scenario::builtin("plastic-cover").unwrap();
        processing_times(&sc, &PlanSettings::from_json(json).unwrap())
    }

    #[test]
    fn ordinary_plans_pass_with_the_planners_times() {
        let sc = Scenario::builtin("plastic-cover").unwrap();
        let t = times(r#"{"tasks": [{"duration": 3.0, "dwell": 0.5}, {"speed": 0.05}]}"#).unwrap();
        assert_eq!(t.len(), 6);
        assert_eq!(t[0], (3.0, 0.5));
        assert!(
            (t[1].0 - sc.tasks[1].length() / 0.05).abs() < 1e-12,
            "{t:?}"
        );
        assert!(
            (t[2].0 - sc.tasks[2].length() / DEFAULT_SPEED).abs() < 1e-12,
            "{t:?}"
        );
    }

    #[test]
    fn sizes_beyond_the_bound_are_refused_naming_the_field() {
        for (json, field) in [
            (
                r#"{"tasks": [{}, {"speed": 1e-6}]}"#,
                "settings.tasks[1].speed",
            ),
            (
                r#"{"tasks": [{}, {"duration": 1e5}]}"#,
                "settings.tasks[1].duration",
            ),
            (
                r#"{"tasks": [{"dwell": 1e308}]}"#,
                "settings.tasks[0].dwell",
            ),
            (
                r#"{"tasks": [{}, {"speed": 1e-300}]}"#,
                "settings.tasks[1].speed",
            ),
            (
                r#"{"frequency": 10000, "tasks": [{"duration": 60}, {"duration": 60}]}"#,
                "settings.tasks[1].duration",
            ),
        ] {
            match times(json).unwrap_err() {
                Error::InvalidInput { field: f, .. } => assert_eq!(f, field, "{json}"),
                other => panic!("{json}: {other}"),
            }
        }
    }
}
