//! Robot-space metrics of Section 7.2 of the dissertation, used by Component2 to compare supporting
//! movements: the C-space distance and the PTP (point-to-point) time.
//!
//! PTP time: the rest-to-rest time OpenRAVE's parabolic retimer (`RetimeActiveDOFTrajectory`, the
//! dissertation's "Time" metric) gives a straight joint segment. Each joint i moves d = |Δq_i| on its own
//! bang-coast-bang profile: T_i = 2·sqrt(d / a_i) if d ≤ v_i²/a_i (triangular: the speed limit is never
//! reached), else T_i = d / v_i + v_i / a_i (trapezoidal); the segment takes T = max_i T_i. A tour's time
//! is the sum over its segments.
//!
//! The synchronised variant moves all joints on one shared trapezoid in the path parameter s ∈ [0, 1]
//! (q(t) = q0 + s(t)·Δq, so the motion stays on the straight joint-space segment, as a controller's
//! synchronised PTP does): the profile's limits are V = min_i v_i / d_i and A = min_i a_i / d_i, and
//! T = 2·sqrt(1/A) if 1 ≤ V²/A, else 1/V + V/A. It is never shorter than the independent time.

use super::Joints;
use crate::{Error, Result};

/// A metric between two robot configurations (house style: strategies are documented enums).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Metric {
    /// Euclidean norm of the joint difference, rad (Section 7.2 uses it without weights, after [56]).
    CSpaceDistance,
    /// `sqrt(Σ (w_i·Δq_i)²)` with per-joint weights `w_i ≥ 0`.
    WeightedCSpaceDistance(Joints),
    /// Rest-to-rest time, s, independent joint profiles (OpenRAVE's parabolic retimer, Section 7.2).
    PtpTime,
    /// Rest-to-rest time, s, all joints on one shared trapezoid along the straight segment.
    PtpTimeSynchronised,
}

impl Metric {
    /// The metric between `q0` and `q1` for joint bounds `vmax` (rad/s) and `amax` (rad/s²).
    pub fn eval(&self, q0: &Joints, q1: &Joints, vmax: &Joints, amax: &Joints) -> f64 {
        match self {
            Metric::CSpaceDistance => cspace_distance(q0, q1),
            Metric::WeightedCSpaceDistance(w) => cspace_distance_weighted(q0, q1, w),
            Metric::PtpTime => ptp_time(q0, q1, vmax, amax),
            Metric::PtpTimeSynchronised => ptp_time_synchronised(q0, q1, vmax, amax),
        }
    }

    /// Checks the weights of [`Metric::WeightedCSpaceDistance`] (finite, non-negative).
    pub fn validate(&self) -> Result<()> {
        if let Metric::WeightedCSpaceDistance(w) = self {
            if let Some((i, v)) = w
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
            {
                return Err(Error::invalid(
                    "weights",
                    Some(i),
                    v,
                    "must be finite and non-negative",
                ));
            }
        }
        Ok(())
    }

    /// The metric for each pair `(q0s[j], q1s[j])`.
    pub fn eval_batch(
        &self,
        q0s: &[Joints],
        q1s: &[Joints],
        vmax: &Joints,
        amax: &Joints,
    ) -> Result<Vec<f64>> {
        if q0s.len() != q1s.len() {
            return Err(Error::invalid(
                "q1",
                None,
                q1s.len(),
                format!("must have as many rows as q0 ({})", q0s.len()),
            ));
        }
        Ok(q0s
            .iter()
            .zip(q1s)
            .map(|(a, b)| self.eval(a, b, vmax, amax))
            .collect())
    }

    /// The metric between every `a[i]` and `b[j]`, row-major (`a.len()` × `b.len()`).
    pub fn pairwise(&self, a: &[Joints], b: &[Joints], vmax: &Joints, amax: &Joints) -> Vec<f64> {
        a.iter()
            .flat_map(|x| b.iter().map(move |y| self.eval(x, y, vmax, amax)))
            .collect()
    }

    /// Sum over the consecutive segments of `tour`, plus the closing segment if `closed`.
    pub fn tour(&self, tour: &[Joints], closed: bool, vmax: &Joints, amax: &Joints) -> f64 {
        let open: f64 = tour
            .windows(2)
            .map(|w| self.eval(&w[0], &w[1], vmax, amax))
            .sum();
        match (closed, tour.first(), tour.last()) {
            (true, Some(first), Some(last)) if tour.len() > 1 => {
                open + self.eval(last, first, vmax, amax)
            }
            _ => open,
        }
    }
}

/// Euclidean norm of `q1 − q0`, rad.
pub fn cspace_distance(q0: &Joints, q1: &Joints) -> f64 {
    q0.iter()
        .zip(q1)
        .map(|(a, b)| (b - a) * (b - a))
        .sum::<f64>()
        .sqrt()
}

/// `sqrt(Σ (w_i·(q1_i − q0_i))²)`.
pub fn cspace_distance_weighted(q0: &Joints, q1: &Joints, weights: &Joints) -> f64 {
    (0..6)
        .map(|i| (weights[i] * (q1[i] - q0[i])).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Rest-to-rest time (s) of one joint moving `d` rad (sign ignored) with speed bound `v` and acceleration
/// bound `a`: triangular profile if `d ≤ v²/a`, trapezoidal otherwise.
pub fn ptp_joint_time(d: f64, v: f64, a: f64) -> f64 {
    let d = d.abs();
    if d <= v * v / a {
        2.0 * (d / a).sqrt()
    } else {
        d / v + v / a
    }
}

/// PTP time (s) of the segment `q0 → q1`: the slowest joint's [`ptp_joint_time`].
pub fn ptp_time(q0: &Joints, q1: &Joints, vmax: &Joints, amax: &Joints) -> f64 {
    (0..6)
        .map(|i| ptp_joint_time(q1[i] - q0[i], vmax[i], amax[i]))
        .fold(0.0, f64::max)
}

/// PTP time (s) with all joints on one shared trapezoid (see the module documentation).
pub fn ptp_time_synchronised(q0: &Joints, q1: &Joints, vmax: &Joints, amax: &Joints) -> f64 {
    let (mut v, mut a) = (f64::INFINITY, f64::INFINITY);
    for i in 0..6 {
        let d = (q1[i] - q0[i]).abs();
        if d > 0.0 {
            v = v.min(vmax[i] / d);
            a = a.min(amax[i] / d);
        }
    }
    if v.is_infinite() {
        0.0
    } else {
        ptp_joint_time(1.0, v, a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_validated() {
        let e = Metric::WeightedCSpaceDistance([1.0, 1.0, -2.0, 1.0, 1.0, 1.0])
            .validate()
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "weights of item 2: -2: must be finite and non-negative"
        );
        assert!(Metric::PtpTime.validate().is_ok());
    }

    #[test]
    fn batch_length_mismatch_is_an_error() {
        let z = [0.0; 6];
        let e = Metric::CSpaceDistance
            .eval_batch(&[z, z], &[z], &[1.0; 6], &[1.0; 6])
            .unwrap_err();
        assert_eq!(e.to_string(), "q1: 1: must have as many rows as q0 (2)");
    }

    #[test]
    fn tour_sums_segments_and_closes() {
        let a = [0.0; 6];
        let mut b = a;
        b[0] = 3.0;
        let mut c = a;
        c[1] = 4.0;
        let m = Metric::CSpaceDistance;
        let (v, acc) = ([1.0; 6], [1.0; 6]);
        assert_eq!(m.tour(&[a, b, c], false, &v, &acc), 3.0 + 5.0);
        assert_eq!(m.tour(&[a, b, c], true, &v, &acc), 3.0 + 5.0 + 4.0);
        assert_eq!(m.tour(&[a], true, &v, &acc), 0.0);
    }
}
