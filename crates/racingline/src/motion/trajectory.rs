//! Sampled C-space trajectories, their cost (Equation 7.1: the maximal absolute joint jerk) and their
//! feasibility against joint position, velocity and acceleration limits.
//!
//! Jerk is never obtained by differencing: every sample carries the analytic derivatives of the
//! composed spline trajectory (see the Smoothed RBA's `smoothed::trajectory`), so the cost is the maximum of the
//! exact jerk over the sampling instants. Tests compare it with central differences of the sampled
//! accelerations.

use crate::kinematics::{Joints, Robot, LIMIT_TOLERANCE};

/// A trajectory sampled at a fixed time step: joint positions and their first three time derivatives.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CspaceTrajectory {
    /// Sampling period, s.
    pub dt: f64,
    /// Joint positions, rad, one row per sample (`t_i = i · dt`).
    pub q: Vec<Joints>,
    /// Joint velocities, rad/s.
    pub qd: Vec<Joints>,
    /// Joint accelerations, rad/s².
    pub qdd: Vec<Joints>,
    /// Joint jerks, rad/s³.
    pub qddd: Vec<Joints>,
}

/// Which limit a trajectory violates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    /// Joint position limit.
    Position,
    /// Maximum joint velocity.
    Velocity,
    /// Maximum joint acceleration.
    Acceleration,
}

impl LimitKind {
    /// `position`, `velocity`, `acceleration`.
    pub fn name(self) -> &'static str {
        match self {
            LimitKind::Position => "position",
            LimitKind::Velocity => "velocity",
            LimitKind::Acceleration => "acceleration",
        }
    }
    /// The unit of the value.
    pub fn unit(self) -> &'static str {
        match self {
            LimitKind::Position => "rad",
            LimitKind::Velocity => "rad/s",
            LimitKind::Acceleration => "rad/s²",
        }
    }
}

/// The worst limit violation of a trajectory, relative to its limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// Which limit.
    pub kind: LimitKind,
    /// Joint index, 0-based (axis 1 = 0).
    pub joint: usize,
    /// Time, s.
    pub time: f64,
    /// The value (rad, rad/s or rad/s²).
    pub value: f64,
    /// The limit it exceeds (the bound crossed, for positions).
    pub limit: f64,
    /// Velocity or acceleration as a multiple of its limit (1 for positions); ≥ 1.
    pub ratio: f64,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "joint {} {} {:.4} {} exceeds the limit {:.4} {} at t = {:.3} s",
            self.joint + 1,
            self.kind.name(),
            self.value,
            self.kind.unit(),
            self.limit,
            self.kind.unit(),
            self.time
        )
    }
}

/// Streaming checker of limits and jerk: feed samples, read the cost and the worst violation.
#[derive(Debug, Clone)]
pub struct LimitCheck {
    min: Joints,
    max: Joints,
    vmax: Joints,
    amax: Joints,
    /// Maximum |jerk| so far, rad/s³.
    pub max_jerk: f64,
    /// Sum over samples and joints of jerk⁸ (a smooth companion of the maximum, used to break ties).
    pub sum8: f64,
    /// Worst violation so far (largest ratio; positions first).
    pub violation: Option<Violation>,
}

impl LimitCheck {
    /// A checker for the limits of `robot`.
    pub fn new(robot: &Robot) -> Self {
        let s = robot.spec();
        LimitCheck {
            min: s.min,
            max: s.max,
            vmax: s.max_velocity,
            amax: s.max_acceleration,
            max_jerk: 0.0,
            sum8: 0.0,
            violation: None,
        }
    }
    /// Clears the running values.
    pub fn reset(&mut self) {
        self.max_jerk = 0.0;
        self.sum8 = 0.0;
        self.violation = None;
    }
    /// Adds one sample at time `t`.
    #[inline]
    pub fn push(&mut self, t: f64, q: &Joints, qd: &Joints, qdd: &Joints, qddd: &Joints) {
        for i in 0..6 {
            let j = qddd[i].abs();
            let j2 = j * j;
            let j4 = j2 * j2;
            self.sum8 += j4 * j4;
            if j > self.max_jerk || j.is_nan() {
                self.max_jerk = if j.is_nan() { f64::INFINITY } else { j };
            }
            if q[i] < self.min[i] - LIMIT_TOLERANCE
                || q[i] > self.max[i] + LIMIT_TOLERANCE
                || q[i].is_nan()
            {
                let limit = if q[i] < self.min[i] {
                    self.min[i]
                } else {
                    self.max[i]
                };
                self.note(Violation {
                    kind: LimitKind::Position,
                    joint: i,
                    time: t,
                    value: q[i],
                    limit,
                    ratio: f64::INFINITY,
                });
            }
            // The ratios are only formed for a violation (no division per sample).
            if qd[i].abs() > self.vmax[i] || qd[i].is_nan() {
                let rv = qd[i].abs() / self.vmax[i];
                self.note(Violation {
                    kind: LimitKind::Velocity,
                    joint: i,
                    time: t,
                    value: qd[i],
                    limit: self.vmax[i],
                    ratio: rv,
                });
            }
            if qdd[i].abs() > self.amax[i] || qdd[i].is_nan() {
                let ra = qdd[i].abs() / self.amax[i];
                self.note(Violation {
                    kind: LimitKind::Acceleration,
                    joint: i,
                    time: t,
                    value: qdd[i],
                    limit: self.amax[i],
                    ratio: ra,
                });
            }
        }
    }
    fn note(&mut self, v: Violation) {
        let worse = match &self.violation {
            None => true,
            Some(w) => v.ratio > w.ratio || v.ratio.is_nan(),
        };
        if worse {
            self.violation = Some(v);
        }
    }
}

impl CspaceTrajectory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.q.len()
    }
    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }
    /// Duration, s.
    pub fn duration(&self) -> f64 {
        self.dt * self.q.len().saturating_sub(1) as f64
    }
    /// Equation 7.1: the maximum over joints and samples of |jerk|, rad/s³.
    pub fn max_jerk(&self) -> f64 {
        self.qddd
            .iter()
            .flat_map(|r| r.iter())
            .fold(0.0, |m, j| if j.abs() > m { j.abs() } else { m })
    }
    /// The worst violation of the position, velocity and acceleration limits of `robot`, if any.
    pub fn check_limits(&self, robot: &Robot) -> Option<Violation> {
        let mut c = LimitCheck::new(robot);
        for i in 0..self.len() {
            c.push(
                i as f64 * self.dt,
                &self.q[i],
                &self.qd[i],
                &self.qdd[i],
                &self.qddd[i],
            );
        }
        c.violation
    }
    /// Jerk estimated by central differences of the sampled accelerations (for tests and plots), rad/s³;
    /// the end samples use one-sided differences.
    pub fn jerk_by_differences(&self) -> Vec<Joints> {
        let n = self.len();
        (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                let h = (b - a) as f64 * self.dt;
                std::array::from_fn(|k| (self.qdd[b][k] - self.qdd[a][k]) / h)
            })
            .collect()
    }
}
