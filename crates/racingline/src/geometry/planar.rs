//! Planar 2-D regions (ellipse, disk, convex polygon) embedded in 3-D by a [`Frame`]: a filled region in
//! the local x-y plane of a tilted workpiece.
//!
//! Every operation maps points into the local frame, calls the 2-D region — whose point constriction
//! already handles neighbours off its plane by reflection — and maps the result back; rigid motions keep
//! distances, so the result is exactly as good as the 2-D one.

use super::frame::Frame;
use super::{Aabb, Disk, Ellipse, Point, Polygon, Region};
use serde::{Deserialize, Serialize};

/// The 2-D region kinds that can be embedded in a plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PlaneRegion {
    /// A filled ellipse in the local plane.
    Ellipse(Ellipse),
    /// A filled disk in the local plane.
    Disk(Disk),
    /// A filled convex polygon in the local plane.
    Polygon(Polygon),
}

macro_rules! plane_dispatch {
    ($self:ident, $r:ident => $e:expr) => {
        match $self {
            PlaneRegion::Ellipse($r) => $e,
            PlaneRegion::Disk($r) => $e,
            PlaneRegion::Polygon($r) => $e,
        }
    };
}

impl PlaneRegion {
    fn region(&self) -> &dyn Region {
        plane_dispatch!(self, r => r)
    }
}

/// A planar region placed in 3-D.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Planar {
    /// The region in local coordinates (z = 0 of the frame).
    pub region: PlaneRegion,
    /// Placement of the local axes.
    pub frame: Frame,
}

impl Planar {
    /// `region` placed by `frame`.
    pub fn new(region: PlaneRegion, frame: Frame) -> Self {
        Planar { region, frame }
    }

    /// Box of a conic with centre `c` and local half-axis vectors `u`, `v`.
    fn conic_bbox(&self, c: [f64; 2], a: f64, b: f64, angle: f64) -> Aabb {
        let (s, co) = angle.sin_cos();
        let u = self.frame.rotate(&Point::new(co * a, s * a, 0.0));
        let v = self.frame.rotate(&Point::new(-s * b, co * b, 0.0));
        let h = Point::from_fn(|i, _| u[i].hypot(v[i]));
        let c = self.frame.to_global(&Point::new(c[0], c[1], 0.0));
        Aabb::new(c - h, c + h)
    }
}

impl Region for Planar {
    fn kind(&self) -> &'static str {
        "planar"
    }
    fn dim(&self) -> usize {
        3
    }
    fn center(&self) -> Point {
        self.frame.to_global(&self.region.region().center())
    }
    fn bbox(&self) -> Aabb {
        match &self.region {
            PlaneRegion::Ellipse(e) => self.conic_bbox(e.center, e.a, e.b, e.angle),
            PlaneRegion::Disk(d) => self.conic_bbox(d.center, d.radius, d.radius, 0.0),
            PlaneRegion::Polygon(p) => {
                let mut it = p
                    .vertices()
                    .iter()
                    .map(|v| self.frame.to_global(&Point::new(v[0], v[1], 0.0)));
                let first = it.next().expect("a polygon has vertices");
                it.fold(Aabb::new(first, first), |b, q| b.union(&Aabb::new(q, q)))
            }
        }
    }
    fn distance(&self, p: &Point) -> f64 {
        self.region.region().distance(&self.frame.to_local(p))
    }
    fn closest_point(&self, p: &Point) -> Point {
        self.frame
            .to_global(&self.region.region().closest_point(&self.frame.to_local(p)))
    }
    fn contains(&self, p: &Point, tol: f64) -> bool {
        self.region.region().contains(&self.frame.to_local(p), tol)
    }
    fn boundary_point(&self, t: f64) -> Option<Point> {
        self.region
            .region()
            .boundary_point(t)
            .map(|q| self.frame.to_global(&q))
    }
    fn constrict(&self, a: &Point, b: &Point, current: &Point, mu: f64) -> Point {
        let f = &self.frame;
        let (la, lb, lc) = (f.to_local(a), f.to_local(b), f.to_local(current));
        let region = &self.region;
        let q = plane_dispatch!(region, r => r.constrict(&la, &lb, &lc, mu));
        f.to_global(&q)
    }
    fn validate(&self) -> crate::Result<()> {
        self.region.region().validate().map_err(|e| match e {
            crate::Error::InvalidInput {
                field,
                index,
                value,
                reason,
            } => crate::Error::InvalidInput {
                field: format!("region.{field}"),
                index,
                value,
                reason,
            },
            other => other,
        })?;
        self.frame.validate("frame")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::frame::Rotation;
    use crate::geometry::{detour, feasibility_tolerance};

    fn tilted() -> Frame {
        Frame::new([1.0, 2.0, 3.0], Rotation::rpy(0.7, -0.3, 0.2))
    }

    #[test]
    fn constriction_agrees_with_the_local_problem() {
        let f = tilted();
        let regions = [
            PlaneRegion::Disk(Disk::new(0.5, 0.0, 1.0)),
            PlaneRegion::Ellipse(Ellipse::rotated(0.0, 0.0, 2.0, 0.5, 0.4)),
            PlaneRegion::Polygon(Polygon::new(vec![[0.0, 0.0], [2.0, 0.0], [1.0, 1.5]])),
        ];
        for r in regions {
            let pl = Planar::new(r, f.clone());
            pl.validate().unwrap();
            let (la, lb) = (Point::new(-3.0, 1.0, 2.0), Point::new(4.0, 2.5, 1.0));
            let (a, b) = (f.to_global(&la), f.to_global(&lb));
            let q = pl.constrict(&a, &b, &pl.center(), 1e-12);
            assert!(pl.contains(&q, feasibility_tolerance(&q)), "{q:?}");
            let local = pl
                .region
                .region()
                .constrict(&la, &lb, &pl.region.region().center(), 1e-12);
            assert!((detour(&a, &q, &b) - detour(&la, &local, &lb)).abs() < 1e-12);
            // The bounding box holds the boundary.
            let bb = pl.bbox();
            for k in 0..100 {
                let p = pl.boundary_point(k as f64 / 100.0).unwrap();
                assert!((0..3).all(|i| p[i] >= bb.min[i] - 1e-12 && p[i] <= bb.max[i] + 1e-12));
            }
            assert_eq!(pl.dim(), 3);
        }
    }

    #[test]
    fn distance_is_measured_in_3d() {
        let pl = Planar::new(PlaneRegion::Disk(Disk::new(0.0, 0.0, 1.0)), tilted());
        let p = tilted().to_global(&Point::new(0.0, 0.0, 2.0));
        assert!((pl.distance(&p) - 2.0).abs() < 1e-12);
        assert!((pl.closest_point(&p) - tilted().origin()).norm() < 1e-12);
    }

    #[test]
    fn serde_and_invalid_parameters() {
        let json =
            r#"{"region":{"kind":"disk","center":[0,0],"radius":1},"frame":{"origin":[0,0,1]}}"#;
        let pl: Planar = serde_json::from_str(json).unwrap();
        assert_eq!(pl.center(), Point::new(0.0, 0.0, 1.0));
        assert!(serde_json::from_str::<Planar>(
            r#"{"region":{"kind":"sphere","center":[0,0,0],"radius":1},"frame":{"origin":[0,0,1]}}"#
        )
        .is_err());
        let bad = Planar::new(PlaneRegion::Disk(Disk::new(0.0, 0.0, -1.0)), tilted());
        assert_eq!(
            bad.validate().unwrap_err().to_string(),
            "region.radius: -1: must not be negative"
        );
        let bad = Planar::new(
            PlaneRegion::Disk(Disk::new(0.0, 0.0, 1.0)),
            Frame::new([f64::INFINITY, 0.0, 0.0], Rotation::identity()),
        );
        assert_eq!(
            bad.validate().unwrap_err().to_string(),
            "frame.origin.x: inf: must be a finite number"
        );
    }
}
