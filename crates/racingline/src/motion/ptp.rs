//! Sampled PTP (point-to-point) motions as a controller runs them: a KRL `PTP`, a RAPID `MoveAbsJ` and a
//! UR `movej` move all joints synchronised on the **straight joint-space segment** `q0 + s(t)·(q1 − q0)`,
//! so the planned, the collision-checked ([`crate::collision::CollisionModel::check_motion`] decides
//! exactly that segment) and the exported supporting motion are one and the same path (issue 13 item 4).
//!
//! The path parameter `s` runs rest to rest on one trapezoid with the bounds every joint allows:
//! acceleration `A = min_i a_i/|d_i|`, speed `V = min_i v_i/|d_i|`; its time-optimal duration is
//! [`crate::kinematics::metrics::ptp_time_synchronised`], rounded up to a whole number of samples `T`,
//! and the cruise speed `(A T − √(A² T² − 4 A)) / 2` makes the trapezoid cover the segment in `T`. So
//! every joint stays within its bounds. The synchronised time is never shorter than the per-joint PTP-time
//! law ([`crate::kinematics::metrics::ptp_time`], the slowest joint alone), which the sequencing still
//! uses as its cost (the dissertation's law); the two agree when one joint limits both speed and
//! acceleration. Until issue 13, each joint ran its own trapezoid in the common duration, which left the
//! straight segment (by 4.3° on average over 2000 random moves, 142 mm at the flange).

use super::CspaceTrajectory;
use crate::kinematics::metrics::ptp_time_synchronised;
use crate::kinematics::{Joints, Robot};

/// One joint's rest-to-rest trapezoid over `[0, T]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Trapezoid {
    d: f64,
    a: f64,
    v: f64,
    ta: f64,
    t: f64,
}

impl Trapezoid {
    pub(crate) fn new(d: f64, a: f64, t: f64) -> Self {
        let dist = d.abs();
        if dist == 0.0 {
            return Trapezoid {
                d,
                a: 0.0,
                v: 0.0,
                ta: 0.0,
                t,
            };
        }
        // T ≥ 2√(d/a) for the rounded-up duration, so the root is real; guard roundoff.
        let disc = (a * a * t * t - 4.0 * a * dist).max(0.0);
        let v = 0.5 * (a * t - disc.sqrt());
        Trapezoid {
            d,
            a,
            v,
            ta: v / a,
            t,
        }
    }

    /// (position from 0, velocity, acceleration) at `t`, signed like `d`.
    pub(crate) fn eval(&self, t: f64) -> (f64, f64, f64) {
        if self.v == 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let s = self.d.signum();
        let (a, v, ta, tt) = (self.a, self.v, self.ta, self.t);
        let (x, xd, xdd) = if t <= ta {
            (0.5 * a * t * t, a * t, a)
        } else if t < tt - ta {
            (0.5 * a * ta * ta + v * (t - ta), v, 0.0)
        } else if t < tt {
            let r = tt - t;
            (self.d.abs() - 0.5 * a * r * r, a * r, -a)
        } else {
            (self.d.abs(), 0.0, 0.0)
        };
        (s * x, s * xd, s * xdd)
    }
}

/// Duration (s) of the synchronised PTP motion `q0 → q1` rounded up to whole samples of `dt`, at least one
/// sample.
pub fn ptp_duration(robot: &Robot, q0: &Joints, q1: &Joints, dt: f64) -> f64 {
    let s = robot.spec();
    let t = ptp_time_synchronised(q0, q1, &s.max_velocity, &s.max_acceleration);
    ((t / dt - 1e-9).ceil().max(1.0)) * dt
}

/// The PTP motion `q0 → q1` sampled at `t = dt, 2 dt, …, T` (not at 0: the sample there is the previous
/// motion's last), `T` = [`ptp_duration`]. Jerk is zero at the samples (piecewise-constant acceleration).
pub fn ptp_trajectory(robot: &Robot, q0: &Joints, q1: &Joints, dt: f64) -> CspaceTrajectory {
    let t_total = ptp_duration(robot, q0, q1, dt);
    let n = (t_total / dt).round() as usize;
    let amax = robot.spec().max_acceleration;
    // The path parameter's acceleration bound: the joint with the least acceleration per radian to go.
    let a = (0..6)
        .filter(|&i| q1[i] != q0[i])
        .map(|i| amax[i] / (q1[i] - q0[i]).abs())
        .fold(f64::INFINITY, f64::min);
    let profile = Trapezoid::new(1.0, if a.is_finite() { a } else { 1.0 }, t_total);
    let mut tr = CspaceTrajectory {
        dt,
        ..Default::default()
    };
    for k in 1..=n {
        let (s, sd, sdd) = profile.eval(k as f64 * dt);
        let d: Joints = std::array::from_fn(|i| q1[i] - q0[i]);
        let mut q: Joints = std::array::from_fn(|i| q0[i] + s * d[i]);
        let mut qd: Joints = std::array::from_fn(|i| sd * d[i]);
        let qdd: Joints = std::array::from_fn(|i| sdd * d[i]);
        if k == n {
            q = *q1;
            qd = [0.0; 6];
        }
        tr.q.push(q);
        tr.qd.push(qd);
        tr.qdd.push(qdd);
        tr.qddd.push([0.0; 6]);
    }
    tr
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::preset;

    #[test]
    fn ptp_motion_ends_at_the_goal_within_the_bounds_in_the_ptp_time() {
        let robot = preset("kr30l16").unwrap();
        let q0 = [0.1, -1.5, 1.6, 0.0, 0.5, 0.0];
        let q1 = [1.2, -1.0, 1.9, 2.0, -0.4, 5.0];
        let dt = 0.01;
        let tr = ptp_trajectory(&robot, &q0, &q1, dt);
        let s = robot.spec();
        let t_law = ptp_time_synchronised(&q0, &q1, &s.max_velocity, &s.max_acceleration);
        assert!(t_law >= robot.ptp_time(&q0, &q1) - 1e-12);
        let t = tr.len() as f64 * dt;
        assert!(
            t >= t_law - 1e-12 && t < t_law + dt + 1e-12,
            "{t} vs {t_law}"
        );
        assert_eq!(tr.q[tr.len() - 1], q1);
        let mut prev = q0;
        for k in 0..tr.len() {
            for i in 0..6 {
                assert!(
                    tr.qd[k][i].abs() <= s.max_velocity[i] * (1.0 + 1e-9),
                    "velocity of joint {i}"
                );
                assert!(tr.qdd[k][i].abs() <= s.max_acceleration[i] * (1.0 + 1e-9));
                // Positions advance consistently with the velocities (trapezoid rule within a sample).
                let step = tr.q[k][i] - prev[i];
                assert!(step.abs() <= s.max_velocity[i] * dt * (1.0 + 1e-9));
            }
            prev = tr.q[k];
        }
        // Numerical derivative of the positions agrees with the reported velocity mid-motion.
        let k = tr.len() / 2;
        for i in 0..6 {
            let fd = (tr.q[k + 1][i] - tr.q[k - 1][i]) / (2.0 * dt);
            assert!(
                (fd - tr.qd[k][i]).abs() < 1e-6 + 0.01 * tr.qd[k][i].abs(),
                "joint {i}: {fd} vs {}",
                tr.qd[k][i]
            );
        }
    }

    #[test]
    fn every_sample_lies_on_the_straight_joint_segment() {
        let robot = preset("kr30l16").unwrap();
        let q0 = [0.1, -1.5, 1.6, 0.0, 0.5, 0.0];
        let q1 = [1.2, -1.0, 1.9, 2.0, -0.4, 5.0];
        let tr = ptp_trajectory(&robot, &q0, &q1, 0.01);
        for q in &tr.q {
            // The fraction of joint 6 (the longest move) predicts every other joint.
            let s = (q[5] - q0[5]) / (q1[5] - q0[5]);
            assert!((-1e-12..=1.0 + 1e-12).contains(&s));
            for i in 0..6 {
                let on = q0[i] + s * (q1[i] - q0[i]);
                assert!(
                    (q[i] - on).abs() < 1e-9,
                    "joint {i}: {} off the segment",
                    q[i] - on
                );
            }
        }
    }

    #[test]
    fn a_motion_between_equal_configurations_lasts_one_sample() {
        let robot = preset("kr30l16").unwrap();
        let q = [0.1, -1.5, 1.6, 0.0, 0.5, 0.0];
        let tr = ptp_trajectory(&robot, &q, &q, 0.01);
        assert_eq!(tr.len(), 1);
        assert_eq!(tr.q[0], q);
    }
}
