//! Motion laws `ML: [0, T] → [0, 1]`: the fraction of the path travelled at time `t` (Section 6.3 of the
//! dissertation). Every law here is strictly increasing on `(0, T)`, starts at 0 and ends at 1, and is at
//! least twice continuously differentiable, so that a trajectory composed with it has finite jerk that
//! does not grow with the sampling frequency.
//!
//! - [`MotionLaw::trapezoidal`]: trapezoidal velocity profile. The acceleration phase takes the fraction
//!   `accel` of `T`, the deceleration phase `decel`; in each phase the acceleration itself is a trapezoid
//!   whose edges are raised-cosine blends taking the fraction `blend` of the phase (`blend = 1`: a
//!   sin²-shaped acceleration pulse, the smoothest; small `blend`: nearly sharp velocity corners and a
//!   high law jerk `∝ 1/blend`). The law is C³; the tool cruises at `v = 1 / (T (1 − accel/2 − decel/2))`.
//! - [`MotionLaw::min_jerk`]: the minimum-jerk quintic `10τ³ − 15τ⁴ + 6τ⁵`, `τ = t / T` (Flash and Hogan).
//! - [`MotionLaw::sampled`]: a law given by samples `(t_i, s_i)`, interpolated by a C² cubic spline
//!   (clamped to zero velocity at both ends when `rest` is set, else not-a-knot); the samples must increase
//!   strictly and the spline is checked to be monotone everywhere (exactly, per cubic piece).
//!
//! Units: `t` in s; `s` is dimensionless; its derivatives are in 1/s, 1/s², 1/s³.

use std::f64::consts::PI;

use super::spline::{Boundary, CubicSpline};
use crate::{Error, Result};

/// The law and its first three time derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LawPoint {
    /// Path fraction, in [0, 1].
    pub s: f64,
    /// ds/dt, 1/s.
    pub v: f64,
    /// d²s/dt², 1/s².
    pub a: f64,
    /// d³s/dt³, 1/s³.
    pub j: f64,
}

/// A motion law (see the module documentation).
#[derive(Debug, Clone)]
pub enum MotionLaw {
    /// Trapezoidal velocity profile with blended corners.
    Trapezoidal {
        /// Duration T, s.
        duration: f64,
        /// Fraction of T spent accelerating.
        accel: f64,
        /// Fraction of T spent decelerating.
        decel: f64,
        /// Fraction of each phase taken by the raised-cosine edges of the acceleration.
        blend: f64,
    },
    /// The minimum-jerk quintic.
    MinJerk {
        /// Duration T, s.
        duration: f64,
    },
    /// A sampled law, interpolated by a monotone-checked C² cubic spline.
    Sampled {
        /// `s(t)`.
        spline: CubicSpline<1>,
    },
}

/// Intervals of the duration at which [`MotionLaw::peak_speed`] samples the law.
pub const PEAK_SAMPLES: usize = 1000;

impl MotionLaw {
    /// A trapezoidal velocity profile (validated).
    pub fn trapezoidal(duration: f64, accel: f64, decel: f64, blend: f64) -> Result<Self> {
        check_duration(duration)?;
        for (field, v) in [("accel", accel), ("decel", decel)] {
            if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                return Err(Error::invalid(
                    format!("law.{field}"),
                    None,
                    v,
                    "must be a fraction of the duration in (0, 1]",
                ));
            }
        }
        if accel + decel > 1.0 + 1e-12 {
            return Err(Error::invalid(
                "law.accel + law.decel",
                None,
                accel + decel,
                "must not exceed 1",
            ));
        }
        if !(blend.is_finite() && blend > 0.0 && blend <= 1.0) {
            return Err(Error::invalid(
                "law.blend",
                None,
                blend,
                "must be in (0, 1]",
            ));
        }
        Ok(MotionLaw::Trapezoidal {
            duration,
            accel,
            decel,
            blend,
        })
    }

    /// The minimum-jerk quintic (validated).
    pub fn min_jerk(duration: f64) -> Result<Self> {
        check_duration(duration)?;
        Ok(MotionLaw::MinJerk { duration })
    }

    /// A law through the samples `(t[i], s[i])`: `t[0] = 0`, `s[0] = 0`, last `s = 1`, both strictly
    /// increasing. With `rest` the law starts and ends at zero velocity (clamped spline), otherwise the
    /// spline is not-a-knot. Fails when the interpolant is not monotone.
    pub fn sampled(t: &[f64], s: &[f64], rest: bool) -> Result<Self> {
        if t.len() != s.len() {
            return Err(Error::invalid(
                "law.samples",
                None,
                format!("{} times, {} values", t.len(), s.len()),
                "need one value per time",
            ));
        }
        if t.len() < 4 {
            return Err(Error::invalid(
                "law.samples",
                None,
                t.len(),
                "at least 4 samples are needed",
            ));
        }
        if t[0] != 0.0 || s[0] != 0.0 {
            return Err(Error::invalid(
                "law.samples",
                Some(0),
                format!("({}, {})", t[0], s[0]),
                "a law starts at t = 0 with s = 0",
            ));
        }
        let n = t.len();
        if (s[n - 1] - 1.0).abs() > 1e-12 {
            return Err(Error::invalid(
                "law.samples",
                Some(n - 1),
                s[n - 1],
                "a law ends with s = 1",
            ));
        }
        for i in 1..n {
            if t[i].is_nan() || t[i] <= t[i - 1] || !t[i].is_finite() {
                return Err(Error::invalid(
                    "law.t",
                    Some(i),
                    t[i],
                    "sample times must increase strictly",
                ));
            }
            if s[i].is_nan() || s[i] <= s[i - 1] || !s[i].is_finite() {
                return Err(Error::invalid(
                    "law.s",
                    Some(i),
                    format!("{} at t = {} s after {}", s[i], t[i], s[i - 1]),
                    "a motion law must increase strictly",
                ));
            }
        }
        let y: Vec<[f64; 1]> = s.iter().map(|&v| [v]).collect();
        let b = if rest {
            Boundary::Clamped([0.0], [0.0])
        } else {
            Boundary::NotAKnot
        };
        let spline = CubicSpline::new(t, &y, b)?;
        let (slope, at) = spline.min_slope(0);
        if slope < -1e-12 {
            return Err(Error::invalid(
                "law.samples",
                None,
                format!("slope {slope:.3e} 1/s at t = {at:.4} s"),
                "the C² interpolation of the samples decreases there; add samples or smooth them",
            ));
        }
        Ok(MotionLaw::Sampled { spline })
    }

    /// The largest `ds/dt`, 1/s (sampled at [`PEAK_SAMPLES`] intervals of the duration).
    pub fn peak_speed(&self) -> f64 {
        let t = self.duration();
        (0..=PEAK_SAMPLES)
            .map(|i| self.eval(i as f64 / PEAK_SAMPLES as f64 * t).v.abs())
            .fold(0.0, f64::max)
    }

    /// The duration T, s.
    pub fn duration(&self) -> f64 {
        match self {
            MotionLaw::Trapezoidal { duration, .. } | MotionLaw::MinJerk { duration } => *duration,
            MotionLaw::Sampled { spline } => spline.domain().1,
        }
    }

    /// A short name: `trapezoidal`, `min-jerk`, `sampled`.
    pub fn name(&self) -> &'static str {
        match self {
            MotionLaw::Trapezoidal { .. } => "trapezoidal",
            MotionLaw::MinJerk { .. } => "min-jerk",
            MotionLaw::Sampled { .. } => "sampled",
        }
    }

    /// The law and its derivatives at `t` (clamped to `[0, T]`).
    #[inline]
    pub fn eval(&self, t: f64) -> LawPoint {
        let t = t.clamp(0.0, self.duration());
        match *self {
            MotionLaw::Trapezoidal {
                duration,
                accel,
                decel,
                blend,
            } => {
                let (ta, td) = (accel * duration, decel * duration);
                let v = 1.0 / (duration - 0.5 * (ta + td));
                if t <= ta {
                    ramp(t, ta, blend, v)
                } else if t >= duration - td {
                    let r = ramp(duration - t, td, blend, v);
                    LawPoint {
                        s: 1.0 - r.s,
                        v: r.v,
                        a: -r.a,
                        j: r.j,
                    }
                } else {
                    LawPoint {
                        s: 0.5 * ta * v + (t - ta) * v,
                        v,
                        a: 0.0,
                        j: 0.0,
                    }
                }
            }
            MotionLaw::MinJerk { duration } => {
                let tau = t / duration;
                let (t2, t3) = (tau * tau, tau * tau * tau);
                LawPoint {
                    s: t3 * (10.0 - 15.0 * tau + 6.0 * t2),
                    v: 30.0 * t2 * (1.0 - tau) * (1.0 - tau) / duration,
                    a: 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (duration * duration),
                    j: 60.0 * (1.0 - 6.0 * tau + 6.0 * t2) / (duration * duration * duration),
                }
            }
            MotionLaw::Sampled { ref spline } => {
                let d = spline.eval(t);
                LawPoint {
                    s: d.y[0],
                    v: d.d1[0],
                    a: d.d2[0],
                    j: d.d3[0],
                }
            }
        }
    }

    /// `n ≥ 2` equally spaced samples `(t_i, s_i)` of the law, `t_0 = 0`, `t_{n−1} = T`.
    pub fn samples(&self, n: usize) -> (Vec<f64>, Vec<f64>) {
        let dur = self.duration();
        let t: Vec<f64> = (0..n).map(|i| dur * i as f64 / (n - 1) as f64).collect();
        let s = t.iter().map(|&x| self.eval(x).s).collect();
        (t, s)
    }
}

fn check_duration(duration: f64) -> Result<()> {
    if duration.is_finite() && duration > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            "law.duration",
            None,
            duration,
            "must be a positive number of seconds",
        ))
    }
}

/// Acceleration phase from rest of duration `ta` reaching velocity `v`: the acceleration is a trapezoid
/// with raised-cosine edges of length `tb = blend · ta / 2`.
fn ramp(t: f64, ta: f64, blend: f64, v: f64) -> LawPoint {
    let tb = 0.5 * blend * ta;
    let amax = v / (ta - tb);
    // Edge from rest: a = A (1 − cos(π τ / tb)) / 2.
    let edge = |tau: f64| -> LawPoint {
        let w = PI / tb;
        let (sn, cs) = (w * tau).sin_cos();
        LawPoint {
            s: 0.5 * amax * (0.5 * tau * tau + (cs - 1.0) / (w * w)),
            v: 0.5 * amax * (tau - sn / w),
            a: 0.5 * amax * (1.0 - cs),
            j: 0.5 * amax * w * sn,
        }
    };
    if t <= tb {
        edge(t)
    } else if t <= ta - tb {
        let e = edge(tb);
        let d = t - tb;
        LawPoint {
            s: e.s + e.v * d + 0.5 * amax * d * d,
            v: e.v + amax * d,
            a: amax,
            j: 0.0,
        }
    } else {
        // Mirror of the rising edge: v(t) = V − v_edge(ta − t); s(t) = V ta / 2 − V (ta − t) + s_edge(ta − t).
        let e = edge(ta - t);
        LawPoint {
            s: 0.5 * v * ta - v * (ta - t) + e.s,
            v: v - e.v,
            a: e.a,
            j: -e.j,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn laws() -> Vec<MotionLaw> {
        vec![
            MotionLaw::trapezoidal(4.0, 0.2, 0.3, 0.5).unwrap(),
            MotionLaw::trapezoidal(2.0, 0.5, 0.5, 1.0).unwrap(),
            MotionLaw::trapezoidal(3.0, 0.1, 0.1, 0.05).unwrap(),
            MotionLaw::min_jerk(1.5).unwrap(),
            MotionLaw::sampled(&[0.0, 0.5, 1.0, 1.5, 2.0], &[0.0, 0.1, 0.5, 0.9, 1.0], true)
                .unwrap(),
        ]
    }

    #[test]
    fn laws_start_at_0_end_at_1_and_increase() {
        for law in laws() {
            let dur = law.duration();
            assert!(law.eval(0.0).s.abs() < 1e-14, "{}", law.name());
            assert!((law.eval(dur).s - 1.0).abs() < 1e-12, "{}", law.name());
            assert!(law.eval(0.0).v.abs() < 1e-12 && law.eval(dur).v.abs() < 1e-12);
            let mut prev = -1.0;
            for i in 0..=2000 {
                let p = law.eval(dur * i as f64 / 2000.0);
                assert!(p.s > prev || i == 0, "{} not increasing at {i}", law.name());
                assert!(p.v >= -1e-12);
                prev = p.s;
            }
        }
    }

    #[test]
    fn derivatives_agree_with_finite_differences_and_are_continuous() {
        for law in laws() {
            let dur = law.duration();
            let h = 1e-5;
            for i in 1..200 {
                let t = dur * (i as f64 + 0.37) / 200.0;
                let (m, p, c) = (law.eval(t - h), law.eval(t + h), law.eval(t));
                assert!(
                    ((p.s - m.s) / (2.0 * h) - c.v).abs() < 1e-6,
                    "{} v at {t}",
                    law.name()
                );
                assert!(
                    ((p.v - m.v) / (2.0 * h) - c.a).abs() < 1e-5,
                    "{} a at {t}",
                    law.name()
                );
                if !matches!(law, MotionLaw::Sampled { .. }) {
                    assert!(
                        ((p.a - m.a) / (2.0 * h) - c.j).abs() < 1e-3 * (1.0 + c.j.abs()),
                        "{} j at {t}",
                        law.name()
                    );
                }
                // C²: no jumps of the acceleration across a tiny step.
                assert!(
                    (p.a - m.a).abs() < 1e-2 * (1.0 + c.a.abs()),
                    "{} a jumps at {t}",
                    law.name()
                );
            }
        }
    }

    #[test]
    fn trapezoid_has_its_shape() {
        let law = MotionLaw::trapezoidal(10.0, 0.2, 0.3, 0.5).unwrap();
        let cruise = 1.0 / (10.0 * (1.0 - 0.1 - 0.15));
        for t in [2.0, 4.0, 6.9] {
            let p = law.eval(t);
            assert!((p.v - cruise).abs() < 1e-12 && p.a == 0.0 && p.j == 0.0);
        }
        assert!(law.eval(1.0).a > 0.0 && law.eval(8.5).a < 0.0);
        // The acceleration plateau of the ramp: tb = 0.25 · 2 s = 0.5 s.
        let amax = cruise / (2.0 - 0.5);
        assert!((law.eval(1.0).a - amax).abs() < 1e-12);
        let q = MotionLaw::min_jerk(2.0).unwrap();
        assert!(
            (q.eval(1.0).s - 0.5).abs() < 1e-15
                && (q.eval(1.0).v - 15.0 / 16.0 * 2.0 / 2.0).abs() < 1e-12
        );
    }

    #[test]
    fn bad_laws_are_reported() {
        let e = |r: Result<MotionLaw>| r.unwrap_err().to_string();
        assert_eq!(
            e(MotionLaw::trapezoidal(0.0, 0.2, 0.2, 1.0)),
            "law.duration: 0: must be a positive number of seconds"
        );
        assert_eq!(
            e(MotionLaw::trapezoidal(1.0, 0.7, 0.6, 1.0)),
            "law.accel + law.decel: 1.2999999999999998: must not exceed 1"
        );
        assert_eq!(
            e(MotionLaw::trapezoidal(1.0, 0.2, 0.2, 0.0)),
            "law.blend: 0: must be in (0, 1]"
        );
        assert_eq!(
            e(MotionLaw::sampled(
                &[0.0, 1.0, 2.0, 3.0],
                &[0.0, 0.6, 0.5, 1.0],
                true
            )),
            "law.s of item 2: 0.5 at t = 2 s after 0.6: a motion law must increase strictly"
        );
        let r = e(MotionLaw::sampled(
            &[0.0, 1.0, 1.1, 2.0, 3.0],
            &[0.0, 0.01, 0.9, 0.95, 1.0],
            true,
        ));
        assert!(
            r.contains("the C² interpolation of the samples decreases there"),
            "{r}"
        );
    }
}
