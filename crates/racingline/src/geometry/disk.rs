//! Filled disks in the plane z = 0 (the regions of the Close-Enough TSP).

use super::ellipse::Conic;
use super::{check_finite, check_positive, Aabb, Point, Region};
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
        Disk { center: [cx, cy], radius }
    }
    fn conic(&self) -> Conic {
        Conic::new(self.center, self.radius, self.radius, 0.0)
    }
    fn c(&self) -> Point {
        Point::new(self.center[0], self.center[1], 0.0)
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
        self.conic().constrict(a, b, current, mu)
    }
    fn validate(&self) -> crate::Result<()> {
        check_finite("center.x", None, self.center[0])?;
        check_finite("center.y", None, self.center[1])?;
        check_positive("radius", None, self.radius)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::detour;

    #[test]
    fn constricted_point_is_optimal_on_circle() {
        let d = Disk::new(0.0, 0.0, 1.0);
        let (a, b) = (Point::new(-3.0, 2.0, 0.0), Point::new(3.0, 2.0, 0.0));
        let q = d.constrict(&a, &b, &d.center(), 1e-12);
        assert!((q - Point::new(0.0, 1.0, 0.0)).norm() < 1e-9, "{q:?}");
        assert!(detour(&a, &q, &b) <= detour(&a, &Point::new(0.0, 1.0, 0.0), &b) + 1e-12);
    }

    #[test]
    fn distance_and_containment() {
        let d = Disk::new(1.0, 1.0, 2.0);
        assert_eq!(d.distance(&Point::new(1.0, 1.0, 0.0)), 0.0);
        assert!((d.distance(&Point::new(5.0, 1.0, 0.0)) - 2.0).abs() < 1e-15);
        assert!(d.contains(&Point::new(3.0, 1.0, 0.0), 1e-12));
    }

    #[test]
    fn zero_radius_is_rejected() {
        assert_eq!(Disk::new(0.0, 0.0, 0.0).validate().unwrap_err().to_string(), "radius: 0: must be positive");
    }
}
