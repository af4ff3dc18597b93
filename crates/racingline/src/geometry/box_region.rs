//! Solid axis-aligned boxes in 3-D.
//!
//! Point constriction is exact. When the segment between the neighbours crosses the box every chord point
//! is optimal and its midpoint is taken. Otherwise the optimum lies on the surface,
//! that is on one of the six faces; on a face's plane the detour is minimised where the line from `a` to
//! `b` (reflected through the plane when both lie on one side) meets it, and when that point misses the
//! face, the face's minimum lies on its edges, where it has a closed form ([`super::minimise`]). So the
//! best of the in-face plane points and the twelve edge minima is the optimum.

use super::minimise::{chord_midpoint, keep_better, plane_meet, segment_detour, Best};
use super::{check_finite, detour, Aabb, Point, Region};
use serde::{Deserialize, Serialize};

/// A solid box `min <= p <= max` (component-wise).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxRegion {
    /// Corner with the smallest coordinates (x, y, z).
    pub min: [f64; 3],
    /// Corner with the largest coordinates (x, y, z).
    pub max: [f64; 3],
}

const AXES: [&str; 3] = ["x", "y", "z"];

impl BoxRegion {
    /// The box spanned by two corners.
    pub fn new(min: [f64; 3], max: [f64; 3]) -> Self {
        BoxRegion { min, max }
    }
    #[inline]
    fn lo(&self) -> Point {
        Point::from(self.min)
    }
    #[inline]
    fn hi(&self) -> Point {
        Point::from(self.max)
    }

    /// The part `[s0, s1]` of `a + s (b - a)`, `s` in `[0, 1]`, inside the box (slab clipping).
    fn clip(&self, a: &Point, b: &Point) -> Option<(f64, f64)> {
        let (mut s0, mut s1) = (0.0f64, 1.0f64);
        for i in 0..3 {
            let d = b[i] - a[i];
            if d == 0.0 {
                if a[i] < self.min[i] || a[i] > self.max[i] {
                    return None;
                }
            } else {
                let (t0, t1) = ((self.min[i] - a[i]) / d, (self.max[i] - a[i]) / d);
                s0 = s0.max(t0.min(t1));
                s1 = s1.min(t0.max(t1));
                if s0 > s1 {
                    return None;
                }
            }
        }
        Some((s0, s1))
    }
}

impl Region for BoxRegion {
    fn kind(&self) -> &'static str {
        "box"
    }
    fn dim(&self) -> usize {
        3
    }
    fn center(&self) -> Point {
        (self.lo() + self.hi()) * 0.5
    }
    fn bbox(&self) -> Aabb {
        Aabb::new(self.lo(), self.hi())
    }
    fn distance(&self, p: &Point) -> f64 {
        (p - self.closest_point(p)).norm()
    }
    fn closest_point(&self, p: &Point) -> Point {
        p.sup(&self.lo()).inf(&self.hi())
    }
    fn boundary_point(&self, _t: f64) -> Option<Point> {
        None
    }
    fn constrict(&self, a: &Point, b: &Point, current: &Point, _mu: f64) -> Point {
        if let Some((s0, s1)) = self.clip(a, b) {
            return chord_midpoint(a, b, s0, s1);
        }
        let mut best = Best::new(current);
        for axis in 0..3 {
            let (j, k) = ((axis + 1) % 3, (axis + 2) % 3);
            let inside = |q: &Point| {
                q[j] >= self.min[j]
                    && q[j] <= self.max[j]
                    && q[k] >= self.min[k]
                    && q[k] <= self.max[k]
            };
            for level in [self.min[axis], self.max[axis]] {
                if let Some(q) = plane_meet(a, b, axis, level) {
                    if inside(&q) {
                        best.offer(q, detour(a, &q, b));
                    }
                }
            }
            // The four edges parallel to `axis`.
            for (yj, yk) in [
                (self.min[j], self.min[k]),
                (self.max[j], self.min[k]),
                (self.min[j], self.max[k]),
                (self.max[j], self.max[k]),
            ] {
                let mut p0 = Point::zeros();
                p0[j] = yj;
                p0[k] = yk;
                let mut p1 = p0;
                p0[axis] = self.min[axis];
                p1[axis] = self.max[axis];
                segment_detour(a, b, &p0, &p1, &mut best);
            }
        }
        keep_better(self, a, b, current, best.p)
    }
    fn validate(&self) -> crate::Result<()> {
        for (axis, (lo, hi)) in AXES.iter().zip(self.min.iter().zip(&self.max)) {
            check_finite(&format!("min.{axis}"), None, *lo)?;
            check_finite(&format!("max.{axis}"), None, *hi)?;
        }
        for (axis, (lo, hi)) in AXES.iter().zip(self.min.iter().zip(&self.max)) {
            if hi <= lo {
                return Err(crate::Error::invalid(
                    format!("max.{axis}"),
                    None,
                    hi,
                    format!("must be greater than min.{axis} ({lo})"),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> BoxRegion {
        BoxRegion::new([0.0, 0.0, 0.0], [1.0, 2.0, 3.0])
    }

    fn brute(bx: &BoxRegion, a: &Point, b: &Point) -> f64 {
        let n = 300;
        let mut best = f64::INFINITY;
        for axis in 0..3 {
            let (j, k) = ((axis + 1) % 3, (axis + 2) % 3);
            for level in [bx.min[axis], bx.max[axis]] {
                for u in 0..=n {
                    for v in 0..=n {
                        let mut p = Point::zeros();
                        p[axis] = level;
                        p[j] = bx.min[j] + (bx.max[j] - bx.min[j]) * u as f64 / n as f64;
                        p[k] = bx.min[k] + (bx.max[k] - bx.min[k]) * v as f64 / n as f64;
                        best = best.min(detour(a, &p, b));
                    }
                }
            }
        }
        best
    }

    #[test]
    fn chord_case() {
        let q = unit().constrict(
            &Point::new(-1.0, 1.0, 1.0),
            &Point::new(2.0, 1.0, 1.0),
            &Point::new(0.9, 0.0, 0.0),
            1e-9,
        );
        assert!((q - Point::new(0.5, 1.0, 1.0)).norm() < 1e-15, "{q:?}");
        let q = unit().constrict(
            &Point::new(0.5, 0.5, 0.5),
            &Point::new(0.5, 0.5, 9.0),
            &Point::zeros(),
            1e-9,
        );
        assert!((q - Point::new(0.5, 0.5, 1.75)).norm() < 1e-15, "{q:?}");
    }

    #[test]
    fn face_edge_and_corner_optima_match_sampling() {
        let bx = unit();
        let cases = [
            (Point::new(0.5, 1.0, 5.0), Point::new(0.2, 1.5, 4.0)), // face z = 3 (reflection)
            (Point::new(-1.0, 1.0, 4.0), Point::new(2.0, 1.0, 4.0)), // edge
            (Point::new(-1.0, -1.0, 4.0), Point::new(3.0, 3.0, 5.0)), // corner region
            (Point::new(-2.0, 3.0, 1.0), Point::new(-1.0, -4.0, 2.0)),
        ];
        for (a, b) in cases {
            let q = bx.constrict(&a, &b, &bx.center(), 1e-12);
            assert!(bx.contains(&q, 1e-12), "{q:?}");
            assert!(
                detour(&a, &q, &b) <= brute(&bx, &a, &b) + 1e-12,
                "{a:?} {b:?}"
            );
        }
        let q = bx.constrict(
            &Point::new(0.5, 1.0, 5.0),
            &Point::new(0.5, 1.0, 4.0),
            &bx.center(),
            1e-12,
        );
        assert_eq!(q, Point::new(0.5, 1.0, 3.0));
    }

    #[test]
    fn distance_and_closest_point() {
        let bx = unit();
        assert_eq!(
            bx.closest_point(&Point::new(2.0, -1.0, 1.0)),
            Point::new(1.0, 0.0, 1.0)
        );
        assert_eq!(bx.distance(&Point::new(2.0, -1.0, 1.0)), 2f64.sqrt());
        assert_eq!(bx.distance(&Point::new(0.5, 0.5, 0.5)), 0.0);
        assert_eq!(bx.center(), Point::new(0.5, 1.0, 1.5));
        assert_eq!(bx.boundary_point(0.0), None);
    }

    #[test]
    fn invalid_parameters_are_named() {
        let err = |min: [f64; 3], max: [f64; 3]| {
            BoxRegion::new(min, max).validate().unwrap_err().to_string()
        };
        assert_eq!(
            err([0.0, 0.0, 0.0], [1.0, 0.0, 1.0]),
            "max.y: 0: must be greater than min.y (0)"
        );
        assert_eq!(
            err([0.0, 0.0, 2.0], [1.0, 1.0, 1.0]),
            "max.z: 1: must be greater than min.z (2)"
        );
        assert_eq!(
            err([f64::NAN, 0.0, 0.0], [1.0, 1.0, 1.0]),
            "min.x: NaN: must be a finite number"
        );
        assert_eq!(
            err([0.0, 0.0, 0.0], [1.0, f64::INFINITY, 1.0]),
            "max.y: inf: must be a finite number"
        );
    }
}
