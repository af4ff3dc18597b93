//! Timing of waypoint paths (the planner's collision-free detours, [`crate::collision::planner`]) within
//! the joint velocity and acceleration limits, with **all joints synchronised on each straight segment**:
//! segment `k` is `q(s) = w_k + s (w_{k+1} − w_k)`, `s` on one rest-to-rest trapezoid. Every sample then
//! lies on the straight joint-space segment that the certified motion check validated — the path a
//! controller's synchronised PTP (KRL `PTP`, RAPID `MoveAbsJ`, UR `movej`) runs — which independent
//! per-joint trapezoids would leave (by 4.3° on average over random moves, issue 13).
//!
//! Decision: the robot **rests at every via point**. Blending through a via point (KRL `C_PTP`, RAPID zones,
//! UR blend radius) leaves the checked segments near the corner; it is left for a later version that
//! checks the blend arcs too. The time law of one segment: `s`'s speed bound `V = min_j v_j / |Δq_j|`,
//! acceleration bound `A = min_j a_j / |Δq_j|` (the limiting joint moves at its bounds, the others
//! proportionally slower), the duration rounded up to whole samples of `dt` (the trapezoid is then
//! stretched, staying within both bounds).

use super::ptp::Trapezoid;
use super::CspaceTrajectory;
use crate::error::{Error, Result};
use crate::kinematics::Joints;

/// A timed waypoint path.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    /// Samples at `t = dt, 2 dt, …` (not at 0: the first is the start, as in [`super::ptp_trajectory`]);
    /// the last sample of each segment is its end waypoint, at rest.
    pub trajectory: CspaceTrajectory,
    /// Duration of each segment, s (whole multiples of `dt`).
    pub durations: Vec<f64>,
}

/// The shortest synchronised rest-to-rest duration of the segment `a → b`, s (not rounded).
pub fn segment_time(a: &Joints, b: &Joints, vmax: &Joints, amax: &Joints) -> f64 {
    let (mut v, mut acc) = (f64::INFINITY, f64::INFINITY);
    for j in 0..6 {
        let d = (b[j] - a[j]).abs();
        if d > 0.0 {
            v = v.min(vmax[j] / d);
            acc = acc.min(amax[j] / d);
        }
    }
    if !v.is_finite() {
        return 0.0;
    }
    if v * v / acc >= 1.0 {
        2.0 * (1.0 / acc).sqrt() // triangle: never reaches V
    } else {
        1.0 / v + v / acc
    }
}

/// Times `waypoints` (module docs), sampled every `dt` s; bounds must be positive.
pub fn time_path(waypoints: &[Joints], vmax: &Joints, amax: &Joints, dt: f64) -> Result<TimedPath> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::invalid(
            "dt",
            None,
            dt,
            "must be a positive number of seconds",
        ));
    }
    for (name, b) in [("max_velocity", vmax), ("max_acceleration", amax)] {
        if let Some(j) = (0..6).find(|&j| !(b[j].is_finite() && b[j] > 0.0)) {
            return Err(Error::invalid(name, Some(j), b[j], "must be positive"));
        }
    }
    if waypoints.is_empty() {
        return Err(Error::invalid(
            "waypoints",
            None,
            0,
            "a path needs at least one waypoint",
        ));
    }
    let mut tr = CspaceTrajectory {
        dt,
        ..Default::default()
    };
    let mut durations = Vec::new();
    for w in waypoints.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let t_min = segment_time(a, b, vmax, amax);
        if t_min == 0.0 {
            durations.push(0.0);
            continue;
        }
        let n = ((t_min / dt - 1e-9).ceil().max(1.0)) as usize;
        let t = n as f64 * dt;
        let acc = (0..6)
            .filter(|&j| b[j] != a[j])
            .map(|j| amax[j] / (b[j] - a[j]).abs())
            .fold(f64::INFINITY, f64::min);
        let law = Trapezoid::new(1.0, acc, t);
        for k in 1..=n {
            let (s, sd, sdd) = if k == n {
                (1.0, 0.0, 0.0)
            } else {
                law.eval(k as f64 * dt)
            };
            tr.q.push(if k == n {
                *b
            } else {
                std::array::from_fn(|j| a[j] + s * (b[j] - a[j]))
            });
            tr.qd.push(std::array::from_fn(|j| sd * (b[j] - a[j])));
            tr.qdd.push(std::array::from_fn(|j| sdd * (b[j] - a[j])));
            tr.qddd.push([0.0; 6]);
        }
        durations.push(t);
    }
    Ok(TimedPath {
        trajectory: tr,
        durations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::preset;

    #[test]
    fn samples_stay_on_the_straight_segments_within_the_limits_at_the_optimal_time() {
        let robot = preset("kr30l16").unwrap();
        let (v, a) = (robot.spec().max_velocity, robot.spec().max_acceleration);
        let w = [
            [0.1, -1.5, 1.6, 0.0, 0.5, 0.0],
            [1.2, -1.0, 1.9, 2.0, -0.4, 5.0],
            [1.2, -1.0, 1.9, 2.0, -0.4, 5.0],
            [1.25, -1.0, 1.9, 2.0, -0.4, 5.0],
            [-0.5, -1.2, 1.0, -1.0, 0.3, 0.0],
        ];
        let dt = 0.004;
        let p = time_path(&w, &v, &a, dt).unwrap();
        let tr = &p.trajectory;
        assert_eq!(p.durations.len(), 4);
        assert_eq!(p.durations[1], 0.0);
        let mut k = 0;
        for (s, d) in p.durations.iter().enumerate() {
            let (q0, q1) = (w[s], w[s + 1]);
            let n = (d / dt).round() as usize;
            // At most one sample longer than the time-optimal synchronised profile.
            let t_min = segment_time(&q0, &q1, &v, &a);
            assert!(
                *d >= t_min - 1e-12 && *d < t_min + dt + 1e-12,
                "segment {s}: {d} vs {t_min}"
            );
            let dq: Vec<f64> = (0..6).map(|j| q1[j] - q0[j]).collect();
            let norm = dq.iter().map(|x| x * x).sum::<f64>().sqrt();
            let mut peak = 0.0f64;
            for i in k..k + n {
                // On the segment: the offset from q0 is parallel to q1 − q0, between 0 and 1 of it.
                let off: Vec<f64> = (0..6).map(|j| tr.q[i][j] - q0[j]).collect();
                let s_par = off.iter().zip(&dq).map(|(x, y)| x * y).sum::<f64>() / (norm * norm);
                let perp = off
                    .iter()
                    .zip(&dq)
                    .map(|(x, y)| (x - s_par * y).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(
                    perp < 1e-12 && (-1e-12..=1.0 + 1e-12).contains(&s_par),
                    "{perp} {s_par}"
                );
                for j in 0..6 {
                    assert!(tr.qd[i][j].abs() <= v[j] * (1.0 + 1e-9));
                    assert!(tr.qdd[i][j].abs() <= a[j] * (1.0 + 1e-9));
                    peak = peak.max(tr.qdd[i][j].abs() / a[j]);
                }
            }
            if n > 0 {
                assert_eq!(tr.q[k + n - 1], q1, "segment {s} ends at its waypoint");
                assert_eq!(tr.qd[k + n - 1], [0.0; 6], "at rest");
                assert!(
                    peak > 0.9,
                    "the limiting joint accelerates at its bound: {peak}"
                );
            }
            k += n;
        }
        assert_eq!(k, tr.q.len());
        assert!(time_path(&w, &v, &a, 0.0)
            .unwrap_err()
            .to_string()
            .contains("dt"));
    }
}
