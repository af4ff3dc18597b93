//! Filled disks in the plane z = 0 (the regions of the Close-Enough TSP). A disk of radius 0 is its centre
//! (a point target, issue 16): every method then answers for that point.

use super::ellipse::Conic;
use super::{check_finite, check_nonnegative, detour, Aabb, Point, Region};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A filled disk of radius `radius` around `center`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disk {
    /// Centre (x, y).
    pub center: [f64; 2],
    /// Radius.
    pub radius: f64,
}

impl Disk {
    /// A disk around (cx, cy).
    pub fn new(cx: f64, cy: f64, radius: f64) -> Self {
        Disk {
            center: [cx, cy],
            radius,
        }
    }
    fn conic(&self) -> Conic {
        Conic::new(self.center, self.radius, self.radius, 0.0)
    }
    fn c(&self) -> Point {
        Point::new(self.center[0], self.center[1], 0.0)
    }
}

impl Disk {
    /// Fast path of the constriction for neighbours in the plane: the chord midpoint when the segment
    /// crosses the disk, otherwise Newton's method on the boundary angle from the bisector of the directions
    /// to the neighbours (exact for equidistant neighbours, quadratically convergent otherwise).
    /// `None` when Newton does not behave (the general routine then takes over).
    fn constrict_planar(&self, a: &Point, b: &Point, current: &Point, mu: f64) -> Option<Point> {
        let (cx, cy, r) = (self.center[0], self.center[1], self.radius);
        let (ax, ay, bx, by) = (a.x - cx, a.y - cy, b.x - cx, b.y - cy);
        let (dx, dy) = (bx - ax, by - ay);
        let dd = dx * dx + dy * dy;
        // Segment parameter of the point closest to the centre.
        let s = if dd > 0.0 {
            (-(ax * dx + ay * dy) / dd).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (qx, qy) = (ax + s * dx, ay + s * dy);
        if qx * qx + qy * qy <= r * r {
            if dd == 0.0 {
                return Some(*a);
            }
            // Chord of the segment in the disk: solve |A + t D|^2 = r^2.
            let bb = ax * dx + ay * dy;
            let cc = ax * ax + ay * ay - r * r;
            let disc = (bb * bb - dd * cc).max(0.0).sqrt();
            let t0 = ((-bb - disc) / dd).max(0.0);
            let t1 = ((-bb + disc) / dd).min(1.0);
            let t = 0.5 * (t0 + t1);
            return Some(Point::new(a.x + t * dx, a.y + t * dy, 0.0));
        }
        let (na, nb) = ((ax * ax + ay * ay).sqrt(), (bx * bx + by * by).sqrt());
        let (ux, uy) = (ax / na + bx / nb, ay / na + by / nb);
        let mut th = if ux * ux + uy * uy > 1e-24 {
            uy.atan2(ux)
        } else {
            qy.atan2(qx)
        };
        let tol = (mu / r).max(1e-15);
        for _ in 0..30 {
            let (sn, cs) = th.sin_cos();
            let (px, py) = (r * cs, r * sn);
            let (da, db) = (
                ((ax - px).powi(2) + (ay - py).powi(2)).sqrt(),
                ((bx - px).powi(2) + (by - py).powi(2)).sqrt(),
            );
            if da == 0.0 || db == 0.0 {
                return None;
            }
            // u = (cs, sn), u' = (-sn, cs)
            let (aup, bup) = (-ax * sn + ay * cs, -bx * sn + by * cs);
            let (au, bu) = (ax * cs + ay * sn, bx * cs + by * sn);
            let g1 = -r * (aup / da + bup / db);
            let g2 = -r
                * (-au / da + r * aup * aup / (da * da * da) - bu / db
                    + r * bup * bup / (db * db * db));
            if g2.is_nan() || g2 <= 0.0 {
                return None;
            }
            let step = g1 / g2;
            if step.abs() > 0.5 {
                return None;
            }
            th -= step;
            if step.abs() <= tol * 1e-3 {
                break;
            }
        }
        let (sn, cs) = th.sin_cos();
        let p = Point::new(cx + r * cs, cy + r * sn, 0.0);
        let inside =
            (current.x - cx).powi(2) + (current.y - cy).powi(2) <= r * r && current.z == 0.0;
        if inside && detour(a, current, b) < detour(a, &p, b) {
            Some(*current)
        } else {
            Some(p)
        }
    }
}

impl Region for Disk {
    fn kind(&self) -> &'static str {
        "disk"
    }
    fn dim(&self) -> usize {
        2
    }
    fn center(&self) -> Point {
        self.c()
    }
    fn bbox(&self) -> Aabb {
        let r = Point::new(self.radius, self.radius, 0.0);
        Aabb::new(self.c() - r, self.c() + r)
    }
    fn distance(&self, p: &Point) -> f64 {
        let d = Point::new(p.x - self.center[0], p.y - self.center[1], 0.0);
        let planar = (d.norm() - self.radius).max(0.0);
        (planar * planar + p.z * p.z).sqrt()
    }
    fn closest_point(&self, p: &Point) -> Point {
        let d = Point::new(p.x - self.center[0], p.y - self.center[1], 0.0);
        let n = d.norm();
        if n <= self.radius {
            Point::new(p.x, p.y, 0.0)
        } else {
            self.c() + d * (self.radius / n)
        }
    }
    fn boundary_point(&self, t: f64) -> Option<Point> {
        Some(self.conic().at(2.0 * PI * t))
    }
    fn constrict(&self, a: &Point, b: &Point, current: &Point, mu: f64) -> Point {
        if self.radius == 0.0 {
            return self.c();
        }
        if a.z == 0.0 && b.z == 0.0 {
            if let Some(p) = self.constrict_planar(a, b, current, mu) {
                return p;
            }
        }
        self.conic().constrict(a, b, current, mu)
    }
    fn validate(&self) -> crate::Result<()> {
        check_finite("center.x", None, self.center[0])?;
        check_finite("center.y", None, self.center[1])?;
        check_nonnegative("radius", None, self.radius)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constricted_point_is_optimal_on_circle() {
        let d = Disk::new(0.0, 0.0, 1.0);
        let (a, b) = (Point::new(-3.0, 2.0, 0.0), Point::new(3.0, 2.0, 0.0));
        let q = d.constrict(&a, &b, &d.center(), 1e-12);
        assert!((q - Point::new(0.0, 1.0, 0.0)).norm() < 1e-9, "{q:?}");
        assert!(detour(&a, &q, &b) <= detour(&a, &Point::new(0.0, 1.0, 0.0), &b) + 1e-12);
    }

    #[test]
    fn fast_path_agrees_with_dense_sampling() {
        let d = Disk::new(2.0, -1.0, 1.5);
        for (a, b) in [
            ((8.0, 3.0), (-5.0, 4.0)),
            ((7.0, -1.0), (7.5, 0.5)),
            ((2.0, 9.0), (3.0, -9.5)),
            ((-4.0, -6.0), (9.0, -7.0)),
        ] {
            let (a, b) = (Point::new(a.0, a.1, 0.0), Point::new(b.0, b.1, 0.0));
            let q = d.constrict(&a, &b, &d.center(), 1e-12);
            assert!(d.contains(&q, 1e-9));
            let best = (0..200_000)
                .map(|k| d.boundary_point(k as f64 / 200_000.0).unwrap())
                .chain(std::iter::once(d.center()))
                .map(|p| detour(&a, &p, &b))
                .fold(f64::INFINITY, f64::min);
            assert!(
                detour(&a, &q, &b) <= best + 1e-9,
                "{} vs {best}",
                detour(&a, &q, &b)
            );
        }
    }

    #[test]
    fn distance_and_containment() {
        let d = Disk::new(1.0, 1.0, 2.0);
        assert_eq!(d.distance(&Point::new(1.0, 1.0, 0.0)), 0.0);
        assert!((d.distance(&Point::new(5.0, 1.0, 0.0)) - 2.0).abs() < 1e-15);
        assert!(d.contains(&Point::new(3.0, 1.0, 0.0), 1e-12));
    }

    #[test]
    fn zero_radius_is_a_point_and_negative_is_rejected() {
        let d = Disk::new(2.0, 3.0, 0.0);
        d.validate().unwrap();
        let c = Point::new(2.0, 3.0, 0.0);
        let (a, b) = (Point::new(-3.0, 2.0, 0.0), Point::new(3.0, -2.0, 0.0));
        assert_eq!(d.constrict(&a, &b, &a, 1e-9), c);
        assert_eq!(d.closest_point(&a), c);
        assert!((d.distance(&a) - (a - c).norm()).abs() < 1e-15);
        assert!(d.contains(&c, 0.0) && !d.contains(&Point::new(2.0, 3.1, 0.0), 1e-3));
        assert_eq!(d.boundary_point(0.3), Some(c));
        assert_eq!(
            Disk::new(0.0, 0.0, -1.0)
                .validate()
                .unwrap_err()
                .to_string(),
            "radius: -1: must not be negative"
        );
        for bad in [f64::NAN, f64::INFINITY] {
            assert!(Disk::new(0.0, 0.0, bad).validate().is_err());
        }
    }
}
