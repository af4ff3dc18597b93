//! A single point as a region: radius 0 (the depot of a Close-Enough TSP instance).

use super::{check_finite, Aabb, Point, Region};
use serde::{Deserialize, Serialize};

/// A region consisting of one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointRegion {
    /// The point (z = 0 for 2-D data).
    pub at: [f64; 3],
    /// 2 or 3: the dimension of the instance the point belongs to.
    #[serde(default = "two")]
    pub dim: usize,
}

fn two() -> usize {
    2
}

impl PointRegion {
    /// A point in the plane z = 0.
    pub fn new_2d(x: f64, y: f64) -> Self {
        PointRegion {
            at: [x, y, 0.0],
            dim: 2,
        }
    }
    /// A point in 3-D.
    pub fn new_3d(x: f64, y: f64, z: f64) -> Self {
        PointRegion {
            at: [x, y, z],
            dim: 3,
        }
    }
    fn p(&self) -> Point {
        Point::new(self.at[0], self.at[1], self.at[2])
    }
}

impl Region for PointRegion {
    fn kind(&self) -> &'static str {
        "point"
    }
    fn dim(&self) -> usize {
        self.dim
    }
    fn center(&self) -> Point {
        self.p()
    }
    fn bbox(&self) -> Aabb {
        Aabb::new(self.p(), self.p())
    }
    fn distance(&self, p: &Point) -> f64 {
        (p - self.p()).norm()
    }
    fn closest_point(&self, _p: &Point) -> Point {
        self.p()
    }
    fn boundary_point(&self, _t: f64) -> Option<Point> {
        Some(self.p())
    }
    fn constrict(&self, _a: &Point, _b: &Point, _current: &Point, _mu: f64) -> Point {
        self.p()
    }
    fn validate(&self) -> crate::Result<()> {
        for (k, x) in self.at.iter().enumerate() {
            check_finite(["x", "y", "z"][k], None, *x)?;
        }
        if self.dim != 2 && self.dim != 3 {
            return Err(crate::Error::invalid(
                "dim",
                None,
                self.dim,
                "must be 2 or 3",
            ));
        }
        Ok(())
    }
}
