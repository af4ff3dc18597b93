//! The one private door to the collision library (parry3d-f64 0.31, glam-based): shapes are turned into
//! parry shapes here, poses converted from nalgebra, and the few queries the model needs — bounding boxes,
//! distance, "within a margin", containment in a closed mesh, a bounding-volume hierarchy of obstacles —
//! are wrapped so that no other module names a parry type (as `kinematics/opw.rs` does for the OPW crate).

use nalgebra::{Isometry3, Point3};
use parry3d_f64::bounding_volume::Aabb as PAabb;
use parry3d_f64::math::{Pose, Rot3, Vec3};
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{HalfSpace, SharedShape, TriMeshFlags};

use super::Shape;
use crate::error::{Error, Result};

/// An axis-aligned box in world coordinates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Aabb {
    pub mins: [f64; 3],
    pub maxs: [f64; 3],
}

impl Aabb {
    /// The distance between two boxes (0 when they overlap): a lower bound on the distance of their contents.
    pub fn distance(&self, o: &Aabb) -> f64 {
        let mut s = 0.0;
        for k in 0..3 {
            let gap = (o.mins[k] - self.maxs[k])
                .max(self.mins[k] - o.maxs[k])
                .max(0.0);
            s += gap * gap;
        }
        s.sqrt()
    }

    fn to_parry(self, grow: f64) -> PAabb {
        let g = Vec3::splat(grow);
        PAabb::new(
            Vec3::from_array(self.mins) - g,
            Vec3::from_array(self.maxs) + g,
        )
    }

    fn from_parry(a: PAabb) -> Aabb {
        Aabb {
            mins: a.mins.to_array(),
            maxs: a.maxs.to_array(),
        }
    }
}

/// A shape ready for queries.
#[derive(Clone)]
pub(crate) struct Geom {
    shape: SharedShape,
    /// Closed oriented mesh: queries add the containment test (parry's mesh distance is to the surface).
    closed_mesh: bool,
    /// A point of the solid (its local origin or first vertex), used to detect containment in a mesh.
    probe: Point3<f64>,
}

impl std::fmt::Debug for Geom {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Geom({:?})", self.shape.shape_type())
    }
}

/// The parry pose of a nalgebra isometry.
pub(crate) fn pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vec3::new(t.x, t.y, t.z),
        Rot3::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

fn v(p: &Point3<f64>) -> Vec3 {
    Vec3::new(p.x, p.y, p.z)
}

impl Geom {
    /// The parry shape of `shape` (validated by [`Shape::validate`] before).
    pub fn new(shape: &Shape) -> Result<Geom> {
        let (s, closed_mesh, probe) = match shape {
            Shape::Box { size } => (
                SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
                false,
                Point3::origin(),
            ),
            Shape::Cylinder { radius, length } => (
                SharedShape::cylinder(length / 2.0, *radius),
                false,
                Point3::origin(),
            ),
            Shape::Capsule { radius, length } => (
                SharedShape::capsule_z(length / 2.0, *radius),
                false,
                Point3::origin(),
            ),
            Shape::Sphere { radius } => (SharedShape::ball(*radius), false, Point3::origin()),
            Shape::Convex { points } => {
                let pts: Vec<Vec3> = points.iter().map(v).collect();
                let s = SharedShape::convex_hull(&pts).ok_or_else(|| {
                    Error::invalid(
                        "convex.points",
                        None,
                        points.len(),
                        "the points span no volume",
                    )
                })?;
                (s, false, points[0])
            }
            Shape::Mesh {
                vertices,
                triangles,
            } => {
                let pts: Vec<Vec3> = vertices.iter().map(v).collect();
                let s = SharedShape::trimesh_with_flags(
                    pts,
                    triangles.clone(),
                    TriMeshFlags::ORIENTED | TriMeshFlags::MERGE_DUPLICATE_VERTICES,
                )
                .map_err(|e| Error::invalid("mesh", None, triangles.len(), format!("{e:?}")))?;
                (s, true, vertices[triangles[0][0] as usize])
            }
        };
        Ok(Geom {
            shape: s,
            closed_mesh,
            probe,
        })
    }

    /// The pose of the parry shape in the solid's frame: parry's cylinder runs along y, ours along z.
    pub fn local(shape: &Shape) -> Isometry3<f64> {
        match shape {
            Shape::Cylinder { .. } => {
                Isometry3::rotation(nalgebra::Vector3::x() * std::f64::consts::FRAC_PI_2)
            }
            _ => Isometry3::identity(),
        }
    }

    /// The half-space `z ≤ height` of the frame it is posed in (the floor, seen from above).
    pub fn floor() -> Geom {
        Geom {
            shape: SharedShape::new(HalfSpace::new(Vec3::Z)),
            closed_mesh: false,
            probe: Point3::origin(),
        }
    }

    /// The world box of the shape at `pos`.
    pub fn aabb(&self, pos: &Pose) -> Aabb {
        Aabb::from_parry(self.shape.compute_aabb(pos))
    }

    /// Whether the shape is a ball about its origin.
    pub fn is_ball(&self) -> bool {
        self.shape.as_ball().is_some()
    }

    /// The radius of a ball about the local origin that holds the shape (infinite for the floor).
    pub fn reach(&self) -> f64 {
        let b = self.shape.compute_local_bounding_sphere();
        let a = self.shape.compute_local_aabb();
        let corner = a.mins.abs().max(a.maxs.abs()).length();
        (b.center().length() + b.radius()).min(corner)
    }

    /// The distance between `self` at `p1` and `o` at `p2` when it is below `limit` (0 when they touch,
    /// overlap or one lies inside the other's closed mesh), `None` when they are at least `limit` apart.
    pub fn distance_upto(&self, p1: &Pose, o: &Geom, p2: &Pose, limit: f64) -> Option<f64> {
        if !limit.is_finite() {
            let d = query::distance(p1, &*self.shape, p2, &*o.shape).map_or(0.0, |d| d.distance);
            return Some(if d > 0.0 && self.inside(p1, o, p2) {
                0.0
            } else {
                d.max(0.0)
            });
        }
        let d = match query::closest_points(p1, &*self.shape, p2, &*o.shape, limit.max(0.0)) {
            Ok(ClosestPoints::Intersecting) => 0.0,
            Ok(ClosestPoints::WithinMargin(a, b)) => (b - a).length(),
            Ok(ClosestPoints::Disjoint) => f64::INFINITY,
            Err(_) => query::distance(p1, &*self.shape, p2, &*o.shape).map_or(0.0, |d| d.distance),
        };
        if d > 0.0 && self.inside(p1, o, p2) {
            Some(0.0)
        } else {
            (d < limit).then_some(d.max(0.0))
        }
    }

    /// Whether one of two disjoint solids lies inside the other's closed mesh.
    fn inside(&self, p1: &Pose, o: &Geom, p2: &Pose) -> bool {
        (o.closed_mesh
            && o.shape
                .contains_point(p2, p1.transform_point(v(&self.probe))))
            || (self.closed_mesh
                && self
                    .shape
                    .contains_point(p1, p2.transform_point(v(&o.probe))))
    }
}

/// A bounding-volume hierarchy of world boxes (the static obstacles).
pub(crate) struct Tree {
    bvh: Bvh,
}

impl Tree {
    pub fn new(boxes: &[Aabb]) -> Tree {
        let leaves: Vec<PAabb> = boxes.iter().map(|b| b.to_parry(0.0)).collect();
        Tree {
            bvh: Bvh::from_leaves(BvhBuildStrategy::default(), &leaves),
        }
    }

    /// The leaves whose boxes overlap `b` grown by `grow` on every side.
    pub fn near(&self, b: &Aabb, grow: f64, mut f: impl FnMut(usize)) {
        let a = b.to_parry(grow);
        for i in self.bvh.intersect_aabb(&a) {
            f(i as usize);
        }
    }
}
