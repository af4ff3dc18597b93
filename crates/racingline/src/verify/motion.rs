//! Joint limits and the joint bounds by finite differences of `q` over `t` — never the file's `qd`,
//! `qdd`, `jerk`. Sound for sampled motion: the first difference is the mean velocity over the interval
//! and the second difference a weighted mean of the acceleration over the two intervals, so neither can
//! exceed a bound the continuous motion keeps; a jump between two samples shows as a velocity beyond its
//! bound.

use super::violation::{Summary, Violation, ViolationKind};
use crate::io::plan_file::PlanFile;
use crate::kinematics::RobotSpec;

/// Relative slack on the velocity and acceleration bounds (roundoff of the differences).
pub const BOUND_SLACK: f64 = 1e-6;
/// Slack on the joint position limits, rad.
pub const LIMIT_SLACK: f64 = 1e-9;

/// The first sample outside the joint limits, or beyond a velocity or acceleration bound; fills the
/// usage figures of `summary`.
pub fn check_joints(spec: &RobotSpec, p: &PlanFile, summary: &mut Summary) -> Option<Violation> {
    let (t, q) = (&p.trajectory.t, &p.trajectory.q);
    let n = q.len();
    for k in 0..n {
        for i in 0..6 {
            let (lo, hi) = (spec.min[i], spec.max[i]);
            if q[k][i] < lo - LIMIT_SLACK || q[k][i] > hi + LIMIT_SLACK {
                let bound = if q[k][i] < lo { lo } else { hi };
                return Some(
                    Violation::new(
                        ViolationKind::JointLimit,
                        "position outside the joint limits",
                    )
                    .at(k, t[k])
                    .joint(i)
                    .values(q[k][i], bound, "rad"),
                );
            }
        }
        if k == 0 {
            continue;
        }
        let h1 = t[k] - t[k - 1];
        for i in 0..6 {
            let v = (q[k][i] - q[k - 1][i]) / h1;
            let vmax = spec.max_velocity[i];
            summary.velocity_use = summary.velocity_use.max(v.abs() / vmax);
            if v.abs() > vmax * (1.0 + BOUND_SLACK) {
                return Some(
                    Violation::new(ViolationKind::Velocity, "velocity (q[k] − q[k−1]) / Δt")
                        .at(k, t[k])
                        .joint(i)
                        .values(v, vmax, "rad/s"),
                );
            }
        }
        if k < 2 {
            continue;
        }
        let h0 = t[k - 1] - t[k - 2];
        for i in 0..6 {
            let v1 = (q[k][i] - q[k - 1][i]) / h1;
            let v0 = (q[k - 1][i] - q[k - 2][i]) / h0;
            let a = 2.0 * (v1 - v0) / (h0 + h1);
            let amax = spec.max_acceleration[i];
            summary.acceleration_use = summary.acceleration_use.max(a.abs() / amax);
            if a.abs() > amax * (1.0 + BOUND_SLACK) + 1e-9 {
                return Some(
                    Violation::new(
                        ViolationKind::Acceleration,
                        "acceleration (second difference of q over samples k−2, k−1, k)",
                    )
                    .at(k, t[k])
                    .joint(i)
                    .values(a, amax, "rad/s²"),
                );
            }
        }
    }
    None
}

/// The largest jerk by third differences over the samples `from..=to` (reported, not bounded: the robot
/// files give no jerk bound).
pub fn max_jerk(p: &PlanFile, from: usize, to: usize) -> f64 {
    let (t, q) = (&p.trajectory.t, &p.trajectory.q);
    let mut worst = 0.0f64;
    for k in (from + 3).max(3)..=to.min(q.len() - 1) {
        let h = (t[k] - t[k - 3]) / 3.0;
        for i in 0..6 {
            let d3 = q[k][i] - 3.0 * q[k - 1][i] + 3.0 * q[k - 2][i] - q[k - 3][i];
            worst = worst.max((d3 / (h * h * h)).abs());
        }
    }
    worst
}
