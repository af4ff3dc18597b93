//! The plan's structure: array lengths and time stamps, the segments partitioning the samples, every task
//! of the job visited exactly once, home at both ends, and the configurations at the segment ends equal
//! to the tasks' entry and exit configurations. Gives the [`Visit`]s the sample checks walk.

use super::violation::{Violation, ViolationKind};
use crate::io::plan_file::PlanFile;
use crate::kinematics::Joints;
use crate::task::{Dir, Scenario};

/// Slack on configurations that must be equal (segment ends, home), rad.
const SAME_Q: f64 = 1e-9;

/// One task as the plan visits it.
#[derive(Debug, Clone)]
pub struct Visit {
    /// Index into the scenario's tasks.
    pub task: usize,
    /// Entry parameter.
    pub k: f64,
    /// Direction of processing.
    pub dir: Dir,
    /// The sample where the tool arrives at the entry (last of the supporting segment before).
    pub arrival: usize,
    /// The last sample of the effective motion (= `arrival` without one).
    pub end: usize,
}

fn structure(what: String) -> Violation {
    Violation::new(ViolationKind::Structure, what)
}

fn close(a: &Joints, b: &Joints) -> bool {
    (0..6).all(|i| (a[i] - b[i]).abs() <= SAME_Q)
}

/// Lengths, finiteness and time stamps of the trajectory.
pub fn check_arrays(p: &PlanFile) -> Result<(), Violation> {
    let tr = &p.trajectory;
    let n = tr.q.len();
    if n < 2 || tr.t.len() != n || tr.segment.len() != n {
        return Err(structure(format!(
            "trajectory: t, q and segment must have one entry per sample (at least 2); they have {}, {n}, {}",
            tr.t.len(),
            tr.segment.len()
        )));
    }
    if !(tr.dt.is_finite() && tr.dt > 0.0) {
        return Err(structure(format!(
            "trajectory.dt = {}: must be a positive number of s",
            tr.dt
        )));
    }
    for k in 0..n {
        if !tr.q[k].iter().all(|x| x.is_finite()) || !tr.t[k].is_finite() {
            return Err(structure(format!("trajectory: sample {k} is not finite")).at(k, tr.t[k]));
        }
        if k > 0 && ((tr.t[k] - tr.t[k - 1]) - tr.dt).abs() > 1e-9 * (1.0 + tr.t[k].abs()) {
            return Err(structure(format!(
                "trajectory.t: t[{k}] − t[{}] = {} s, not dt = {} s (samples must be uniform)",
                k - 1,
                tr.t[k] - tr.t[k - 1],
                tr.dt
            ))
            .at(k, tr.t[k]));
        }
    }
    Ok(())
}

/// The segments partition the samples in time order and agree with `trajectory.segment`.
pub fn check_segments(p: &PlanFile) -> Result<(), Violation> {
    let tr = &p.trajectory;
    let n = tr.q.len();
    let mut next = 0;
    for (j, s) in p.segments.iter().enumerate() {
        if s.start != next || s.end < s.start || s.end >= n {
            return Err(structure(format!(
                "segments[{j}] covers samples {}..={}; expected it to start at {next} and end before {n}",
                s.start, s.end
            )));
        }
        if let Some(k) = (s.start..=s.end).find(|&k| tr.segment[k] != j) {
            return Err(structure(format!(
                "trajectory.segment[{k}] = {}, but segments[{j}] covers it",
                tr.segment[k]
            ))
            .at(k, tr.t[k]));
        }
        let kind_ok = match s.kind.as_str() {
            "supporting" => s.task.is_none(),
            "effective" => s.task.is_some_and(|t| t < p.tasks.len()) && s.start > 0,
            _ => false,
        };
        if !kind_ok {
            return Err(structure(format!(
                "segments[{j}]: kind {:?} with task {:?} (supporting: null; effective: an index into tasks, after a supporting segment)",
                s.kind, s.task
            )));
        }
        next = s.end + 1;
    }
    if next != n {
        return Err(structure(format!(
            "the segments end at sample {next} of {n}"
        )));
    }
    Ok(())
}

/// Every task of the job exactly once; names agree.
pub fn check_visits(s: &Scenario, p: &PlanFile) -> Result<(), Violation> {
    let mut seen = vec![false; s.tasks.len()];
    for (i, t) in p.tasks.iter().enumerate() {
        let Some(task) = s.tasks.get(t.task) else {
            return Err(structure(format!(
                "tasks[{i}].task = {}: the job has {} tasks",
                t.task,
                s.tasks.len()
            )));
        };
        if task.name != t.name {
            return Err(structure(format!(
                "tasks[{i}]: name {:?}, but task {} of the job is {:?}",
                t.name, t.task, task.name
            )));
        }
        if std::mem::replace(&mut seen[t.task], true) {
            return Err(
                Violation::new(ViolationKind::Visits, "visited more than once").task(&task.name),
            );
        }
    }
    if let Some(i) = seen.iter().position(|v| !v) {
        return Err(Violation::new(ViolationKind::Visits, "not visited").task(&s.tasks[i].name));
    }
    let mut effective = vec![0usize; p.tasks.len()];
    for g in &p.segments {
        if let Some(i) = g.task {
            effective[i] += 1;
        }
    }
    if let Some(i) = effective.iter().position(|&c| c > 1) {
        return Err(
            Violation::new(ViolationKind::Visits, "has more than one effective segment")
                .task(&p.tasks[i].name),
        );
    }
    Ok(())
}

/// The first and the last sample are the job's home configuration.
pub fn check_home(s: &Scenario, p: &PlanFile) -> Result<(), Violation> {
    let tr = &p.trajectory;
    let n = tr.q.len();
    for k in [0, n - 1] {
        if !close(&tr.q[k], &s.cell.home) {
            let d = (0..6)
                .map(|i| (tr.q[k][i] - s.cell.home[i]).abs())
                .fold(0.0, f64::max);
            return Err(Violation::new(
                ViolationKind::Home,
                format!(
                    "the cycle must {} at home; largest joint difference",
                    if k == 0 { "start" } else { "end" }
                ),
            )
            .at(k, tr.t[k])
            .values(d, SAME_Q, "rad"));
        }
    }
    Ok(())
}

/// The visits in visiting order; checks that the supporting motion before each task ends in its entry
/// configuration and its effective motion in its exit configuration.
pub fn visits(s: &Scenario, p: &PlanFile) -> Result<Vec<Visit>, Violation> {
    let tr = &p.trajectory;
    let mut out = Vec::with_capacity(p.tasks.len());
    for (i, t) in p.tasks.iter().enumerate() {
        let name = &s.tasks[t.task].name;
        let dir = match t.direction.as_str() {
            "ccw" => Dir::Ccw,
            "cw" => Dir::Cw,
            other => {
                return Err(structure(format!(
                    "tasks[{i}].direction = {other:?}: must be \"ccw\" or \"cw\""
                ))
                .task(name))
            }
        };
        let eff = p.segments.iter().position(|g| g.task == Some(i));
        let (arrival, end) = match eff {
            Some(j) => {
                let prev = &p.segments[j - 1];
                if prev.kind != "supporting" {
                    return Err(structure(format!(
                        "segments[{j}]: no supporting segment before the effective motion"
                    ))
                    .task(name));
                }
                (prev.end, p.segments[j].end)
            }
            None => {
                let g = p
                    .segments
                    .iter()
                    .find(|g| g.kind == "supporting" && &g.to == name)
                    .ok_or_else(|| structure("no segment reaches it".into()).task(name))?;
                (g.end, g.end)
            }
        };
        if !close(&tr.q[arrival], &t.q_entry) {
            return Err(structure(format!(
                "the supporting motion must end in q_entry at sample {arrival}"
            ))
            .task(name)
            .at(arrival, tr.t[arrival]));
        }
        if eff.is_some() && !close(&tr.q[end], &t.q_exit) {
            return Err(structure(format!(
                "the effective motion must end in q_exit at sample {end}"
            ))
            .task(name)
            .at(end, tr.t[end]));
        }
        out.push(Visit {
            task: t.task,
            k: t.k,
            dir,
            arrival,
            end,
        });
    }
    Ok(out)
}
