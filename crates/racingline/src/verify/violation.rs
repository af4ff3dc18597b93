//! What the verifier reports: the first [`Violation`] as a typed value, and the [`Summary`] of a plan
//! that holds.

use std::fmt;

/// The kind of a violation (the check that found it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ViolationKind {
    /// The file's own structure: array lengths, time stamps, segments, indices, configurations at the
    /// segment ends.
    Structure,
    /// A task of the job is not visited, or visited more than once.
    Visits,
    /// The cycle does not start or end at home.
    Home,
    /// A joint outside its position limits.
    JointLimit,
    /// A joint faster than its bound (finite difference of `q` over `t`; a jump is one of these).
    Velocity,
    /// A joint accelerating faster than its bound (second difference).
    Acceleration,
    /// The tool tip outside the task's position relaxation at the point being processed.
    Position,
    /// The tool tip off the surface plane of a disk relaxation.
    OutOfPlane,
    /// The tool orientation outside the task's window.
    Orientation,
    /// The tool goes backwards along the task, or does not process all of it.
    Direction,
    /// A cost in the file differs from its value recomputed from `q`.
    Cost,
    /// The robot comes closer to an obstacle than allowed (the certified clearance check).
    Clearance,
}

impl ViolationKind {
    /// Lower-case name, for messages and JSON.
    pub fn name(self) -> &'static str {
        match self {
            ViolationKind::Structure => "structure",
            ViolationKind::Visits => "visits",
            ViolationKind::Home => "home",
            ViolationKind::JointLimit => "joint_limit",
            ViolationKind::Velocity => "velocity",
            ViolationKind::Acceleration => "acceleration",
            ViolationKind::Position => "position",
            ViolationKind::OutOfPlane => "out_of_plane",
            ViolationKind::Orientation => "orientation",
            ViolationKind::Direction => "direction",
            ViolationKind::Cost => "cost",
            ViolationKind::Clearance => "clearance",
        }
    }
}

/// One violated requirement, with where and by how much.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Which check.
    pub kind: ViolationKind,
    /// The sample index, if the violation is at a sample.
    pub sample: Option<usize>,
    /// The sample's time, s.
    pub time: Option<f64>,
    /// The joint, 1-based (A1 … A6).
    pub joint: Option<usize>,
    /// The task's name.
    pub task: Option<String>,
    /// The measured value (unit in `unit`).
    pub value: f64,
    /// The bound it exceeds (NaN where there is no number, e.g. a task visited twice).
    pub bound: f64,
    /// Unit of `value` and `bound`: `rad`, `rad/s`, `rad/s²`, `m`, `deg`, `s`, or empty.
    pub unit: &'static str,
    /// What is wrong, in words (the quantity, e.g. "velocity (q[k] − q[k−1]) / Δt").
    pub what: String,
}

impl Violation {
    /// A violation of `kind` described by `what`, no location or numbers yet.
    pub fn new(kind: ViolationKind, what: impl Into<String>) -> Self {
        Violation {
            kind,
            sample: None,
            time: None,
            joint: None,
            task: None,
            value: f64::NAN,
            bound: f64::NAN,
            unit: "",
            what: what.into(),
        }
    }
    /// At sample `k`, time `t`.
    pub fn at(mut self, k: usize, t: f64) -> Self {
        self.sample = Some(k);
        self.time = Some(t);
        self
    }
    /// Of joint `i` (0-based in, 1-based stored).
    pub fn joint(mut self, i: usize) -> Self {
        self.joint = Some(i + 1);
        self
    }
    /// Of task `name`.
    pub fn task(mut self, name: &str) -> Self {
        self.task = Some(name.to_string());
        self
    }
    /// The value, its bound and their unit.
    pub fn values(mut self, value: f64, bound: f64, unit: &'static str) -> Self {
        self.value = value;
        self.bound = bound;
        self.unit = unit;
        self
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.kind.name())?;
        if let Some(k) = self.sample {
            write!(f, ": sample {k}")?;
            if let Some(t) = self.time {
                write!(f, " (t = {t:.4} s)")?;
            }
        }
        if let Some(name) = &self.task {
            write!(f, ": task {name}")?;
        }
        if let Some(j) = self.joint {
            write!(f, ": joint {j}")?;
        }
        write!(f, ": {}", self.what)?;
        if self.value.is_finite() || self.bound.is_finite() {
            let u = if self.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", self.unit)
            };
            write!(f, " = {:.6e}{u}", self.value)?;
            if !self.bound.is_nan() {
                let label = if self.kind == ViolationKind::Cost {
                    "recomputed"
                } else {
                    "bound"
                };
                write!(f, ", {label} {:.6e}{u}", self.bound)?;
            }
        }
        Ok(())
    }
}

/// What a plan that holds measured (the one-line summary of `racingline verify`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Summary {
    /// Samples.
    pub samples: usize,
    /// Tasks visited.
    pub tasks: usize,
    /// Cycle time, s.
    pub cycle_time: f64,
    /// Largest |velocity| / bound over joints and samples.
    pub velocity_use: f64,
    /// Largest |acceleration| / bound.
    pub acceleration_use: f64,
    /// Largest |third difference| / Δt³ on effective segments, rad/s³ (reported, no bound).
    pub max_jerk: f64,
    /// Largest use of a position relaxation (offset / allowed; 0 … 1 when it holds).
    pub position_use: f64,
    /// Largest out-of-plane offset on a disk relaxation, m.
    pub max_out_of_plane: f64,
    /// Smallest distance of an orientation angle from its window's bound, rad (negative: outside).
    pub window_margin: f64,
    /// The costs that were recomputed and agree (their names).
    pub costs_checked: Vec<&'static str>,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} tasks, {} samples, {:.3} s; velocity {:.1} %, acceleration {:.1} % of the bounds; \
             max jerk {:.1} rad/s³; relaxation use {:.1} %, out of plane {:.1} µm, window margin {:.2}°; \
             costs agree ({})",
            self.tasks,
            self.samples,
            self.cycle_time,
            100.0 * self.velocity_use,
            100.0 * self.acceleration_use,
            self.max_jerk,
            100.0 * self.position_use,
            1e6 * self.max_out_of_plane,
            self.window_margin.to_degrees(),
            self.costs_checked.join(", ")
        )
    }
}
