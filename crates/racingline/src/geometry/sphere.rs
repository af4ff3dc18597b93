//! Solid spheres (balls) in 3-D; radius 0 is the centre (a point target, issue 16).
//!
//! Point constriction: when the segment between the neighbours crosses the ball every chord point is
//! optimal and its midpoint is taken. Otherwise the optimum lies on the sphere, in
//! the plane through the centre and both neighbours (the problem is symmetric about that plane), and on
//! the arc of that great circle between the directions of `a` and `b` (reflecting a point beyond either
//! end about the line through the centre and that neighbour never lengthens the detour); the arc is
//! searched as in [`super::arc`].

use super::arc::Arc;
use super::minimise::{chord_midpoint, keep_better, unit_ball_chord, Best};
use super::{check_finite, check_nonnegative, Aabb, Point, Region};
use serde::{Deserialize, Serialize};

/// A solid sphere of radius `radius` around `center`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sphere {
    /// Centre (x, y, z).
    pub center: [f64; 3],
    /// Radius.
    pub radius: f64,
}

impl Sphere {
    /// A sphere around (cx, cy, cz).
    pub fn new(cx: f64, cy: f64, cz: f64, radius: f64) -> Self {
        Sphere {
            center: [cx, cy, cz],
            radius,
        }
    }
    #[inline]
    fn c(&self) -> Point {
        Point::new(self.center[0], self.center[1], self.center[2])
    }
}

/// A unit vector perpendicular to `u` (unit).
pub(crate) fn perpendicular(u: &Point) -> Point {
    let other = if u.x.abs() <= u.y.abs() && u.x.abs() <= u.z.abs() {
        Point::x()
    } else if u.y.abs() <= u.z.abs() {
        Point::y()
    } else {
        Point::z()
    };
    u.cross(&other).normalize()
}

impl Region for Sphere {
    fn kind(&self) -> &'static str {
        "sphere"
    }
    fn dim(&self) -> usize {
        3
    }
    fn center(&self) -> Point {
        self.c()
    }
    fn bbox(&self) -> Aabb {
        let r = Point::repeat(self.radius);
        Aabb::new(self.c() - r, self.c() + r)
    }
    fn distance(&self, p: &Point) -> f64 {
        ((p - self.c()).norm() - self.radius).max(0.0)
    }
    fn closest_point(&self, p: &Point) -> Point {
        let d = p - self.c();
        let n = d.norm();
        if n <= self.radius {
            *p
        } else {
            self.c() + d * (self.radius / n)
        }
    }
    fn boundary_point(&self, _t: f64) -> Option<Point> {
        None
    }
    fn constrict(&self, a: &Point, b: &Point, current: &Point, mu: f64) -> Point {
        let (c, r) = (self.c(), self.radius);
        if r == 0.0 {
            return c;
        }
        let (wa, wb) = (a - c, b - c);
        if let Some((s0, s1)) = unit_ball_chord(&(wa / r), &(wb / r)) {
            return chord_midpoint(a, b, s0, s1);
        }
        // Both neighbours are outside the ball.
        let u = wa.normalize();
        let along = wb.dot(&u);
        let perp = wb - u * along;
        let pn = perp.norm();
        let v = if pn > 1e-12 * wb.norm() {
            perp / pn
        } else {
            perpendicular(&u)
        };
        let arc = Arc {
            c,
            u,
            v,
            r,
            t0: 0.0,
            sweep: pn.atan2(along),
        };
        let mut best = Best::new(current);
        arc.offer_detour(a, b, mu, &mut best);
        keep_better(self, a, b, current, best.p)
    }
    fn validate(&self) -> crate::Result<()> {
        for (name, x) in ["center.x", "center.y", "center.z"]
            .iter()
            .zip(&self.center)
        {
            check_finite(name, None, *x)?;
        }
        check_nonnegative("radius", None, self.radius)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::geometry::detour;
    use std::f64::consts::PI;

    /// Points of the unit sphere on an `n` x `2n` latitude-longitude grid.
    pub(crate) fn unit_sphere_grid(n: usize) -> impl Iterator<Item = Point> {
        (0..=n).flat_map(move |i| {
            let th = PI * i as f64 / n as f64;
            (0..2 * n).map(move |j| {
                let ph = PI * j as f64 / n as f64;
                Point::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
            })
        })
    }

    fn brute(s: &Sphere, a: &Point, b: &Point) -> f64 {
        unit_sphere_grid(600)
            .map(|d| detour(a, &(s.c() + d * s.radius), b))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn chord_case_returns_the_chord_midpoint() {
        let s = Sphere::new(1.0, 0.0, 0.0, 1.0);
        let q = s.constrict(
            &Point::new(-3.0, 0.0, 0.0),
            &Point::new(3.0, 0.0, 0.0),
            &Point::new(0.2, 0.5, 0.5),
            1e-12,
        );
        assert!((q - Point::new(1.0, 0.0, 0.0)).norm() < 1e-15, "{q:?}");
        let q = s.constrict(
            &Point::new(1.5, 0.0, 0.0),
            &Point::new(5.0, 0.0, 0.0),
            &Point::zeros(),
            1e-12,
        );
        assert!((q - Point::new(1.75, 0.0, 0.0)).norm() < 1e-15, "{q:?}");
    }

    #[test]
    fn surface_case_matches_sampling() {
        let s = Sphere::new(1.0, -1.0, 2.0, 1.5);
        let cases = [
            (Point::new(4.0, 2.0, 3.0), Point::new(-3.0, 1.0, 4.0)),
            (Point::new(1.0, 3.0, 2.0), Point::new(1.0, 5.0, 2.0)),
            (Point::new(3.0, -1.0, 2.0), Point::new(1.0, -1.0, 4.0)),
        ];
        for (a, b) in cases {
            let q = s.constrict(&a, &b, &s.c(), 1e-12);
            assert!(s.contains(&q, 1e-12));
            assert!(
                detour(&a, &q, &b) <= brute(&s, &a, &b) + 1e-12,
                "{a:?} {b:?}"
            );
        }
        // Neighbours in the same direction: the pole facing them.
        let q = s.constrict(
            &Point::new(1.0, 3.0, 2.0),
            &Point::new(1.0, 5.0, 2.0),
            &s.c(),
            1e-12,
        );
        assert!((q - Point::new(1.0, 0.5, 2.0)).norm() < 1e-12);
    }

    #[test]
    fn distance_and_closest_point() {
        let s = Sphere::new(0.0, 0.0, 0.0, 2.0);
        assert_eq!(s.distance(&Point::new(0.0, 0.0, 5.0)), 3.0);
        assert_eq!(
            s.closest_point(&Point::new(0.0, 0.0, 5.0)),
            Point::new(0.0, 0.0, 2.0)
        );
        assert_eq!(
            s.closest_point(&Point::new(0.5, 0.0, 0.0)),
            Point::new(0.5, 0.0, 0.0)
        );
        assert_eq!(s.boundary_point(0.3), None);
        assert_eq!(s.bbox(), Aabb::new(Point::repeat(-2.0), Point::repeat(2.0)));
    }

    #[test]
    fn invalid_parameters_are_named() {
        assert_eq!(
            Sphere::new(0.0, 0.0, 0.0, -2.0)
                .validate()
                .unwrap_err()
                .to_string(),
            "radius: -2: must not be negative"
        );
        // Radius 0: the centre (a point target).
        let s = Sphere::new(1.0, 2.0, 3.0, 0.0);
        s.validate().unwrap();
        let (a, b) = (Point::new(5.0, 0.0, 0.0), Point::new(-5.0, 1.0, 2.0));
        assert_eq!(s.constrict(&a, &b, &a, 1e-9), Point::new(1.0, 2.0, 3.0));
        assert_eq!(s.closest_point(&a), Point::new(1.0, 2.0, 3.0));
        assert_eq!(
            Sphere::new(0.0, 0.0, f64::NAN, 1.0)
                .validate()
                .unwrap_err()
                .to_string(),
            "center.z: NaN: must be a finite number"
        );
    }
}
