//! The one private door to the collision library (parry3d-f64 0.31, glam-based): shapes are turned into
//! parry shapes here, poses converted from nalgebra, and the few queries the model needs — bounding boxes,
//! distance, "within a margin", containment in a closed mesh, a bounding-volume hierarchy of obstacles —
//! are wrapped so that no other module names a parry type (as `kinematics/opw.rs` does for the OPW crate).

use nalgebra::{Isometry3, Point3};
use parry3d_f64::bounding_volume::Aabb as PAabb;
use parry3d_f64::math::Matrix;
use parry3d_f64::math::{Pose, Rot3, Vec3};
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{HalfSpace, Shape as PShape, SharedShape, TriMeshFlags};

use super::Shape;
use crate::error::{Error, Result};

#[path = "engine_prim.rs"]
mod prim;
use prim::{mesh_convex_distance, mesh_hits, mesh_segment_sq, prim_gap, Obb, Prim};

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
    /// The shape grown by `grown_by` (its Minkowski sum with a ball: capsule and ball radii grown, boxes,
    /// cylinders and hulls rounded), so that "closer than the margin" is an intersection test; `None` for
    /// meshes and the floor (the other solid of the pair is grown instead).
    grown: Option<SharedShape>,
    grown_by: f64,
    /// Closed oriented mesh: queries add the containment test (parry's mesh distance is to the surface).
    closed_mesh: bool,
    /// A point of the solid (its local origin or first vertex), used to detect containment in a mesh.
    probe: Point3<f64>,
    /// The shape as a primitive with closed-form queries (`closest.rs`), when it is one.
    prim: Prim,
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
            prim: Prim::of(&s),
            shape: s,
            grown: None,
            grown_by: 0.0,
            closed_mesh,
            probe,
        })
    }

    /// Prepares the boolean test "closer than `m`" ([`Geom::within`]): the shape grown by `m`.
    pub fn grow(&mut self, m: f64) {
        let s = &self.shape;
        self.grown_by = m;
        self.grown = if m <= 0.0 {
            (s.as_trimesh().is_none() && s.as_halfspace().is_none()).then(|| s.clone())
        } else if let Some(b) = s.as_ball() {
            Some(SharedShape::ball(b.radius + m))
        } else if let Some(c) = s.as_capsule() {
            Some(SharedShape::capsule(c.segment.a, c.segment.b, c.radius + m))
        } else if let Some(c) = s.as_cuboid() {
            let h = c.half_extents;
            Some(SharedShape::round_cuboid(h.x, h.y, h.z, m))
        } else if let Some(c) = s.as_cylinder() {
            Some(SharedShape::round_cylinder(c.half_height, c.radius, m))
        } else if let Some(c) = s.as_convex_polyhedron() {
            SharedShape::round_convex_hull(c.points(), m)
        } else {
            None
        };
    }

    /// Whether `self` at `p1` and `o` at `p2` are closer than the margin both were grown by ([`Geom::grow`])
    /// — touching or overlapping, or one inside the other's closed mesh. An intersection test of the grown
    /// shape (early exit on the first triangle of a mesh within reach), no distance computed.
    pub fn within(&self, p1: &Pose, o: &Geom, p2: &Pose) -> bool {
        // Capsules, balls, boxes and the floor: the closed forms (neither is a mesh, so no containment).
        if let Some((sq, radii)) = prim_gap(&self.prim, p1, &o.prim, p2) {
            let m = if self.grown.is_some() {
                self.grown_by
            } else {
                o.grown_by
            };
            let reach = radii + m.max(0.0);
            return sq <= reach * reach;
        }
        // A capsule or ball against a mesh: closed-form triangle distances, then containment.
        if let Some((seg, ps, mesh, pm)) = self.segment_and_mesh(p1, o, p2) {
            let (Prim::Segment { r, .. }, Some(tm)) = (seg.prim, mesh.shape.as_trimesh()) else {
                unreachable!()
            };
            let reach = r + self.grown_by.max(o.grown_by).max(0.0);
            let hit = mesh_segment_sq(&seg.prim, ps, tm, pm, reach, true).is_some();
            return hit || self.inside(p1, o, p2);
        }
        // A cylinder (the flange): apart when the capsule holding it is; against a mesh, the library's
        // test only on the triangles near that capsule.
        let m = self.grown_by.max(o.grown_by);
        if let Some(d) = self.cylinder_bound(p1, o, p2, m, true) {
            return d.is_some();
        }
        // The grown solid's oriented box against the other's world box first (neither can then touch or
        // hold the other).
        let apart = |g: &SharedShape, pg: &Pose, other: &Geom, po: &Pose| {
            let b = other.aabb(po);
            !Obb::new(&**g, pg).overlaps(Vec3::from_array(b.mins), Vec3::from_array(b.maxs))
        };
        match (&self.grown, &o.grown) {
            (Some(g), _) if o.shape.as_halfspace().is_none() && apart(g, p1, o, p2) => {
                return false
            }
            (None, Some(g)) if self.shape.as_halfspace().is_none() && apart(g, p2, self, p1) => {
                return false
            }
            _ => {}
        }
        let hit = match (&self.grown, &o.grown) {
            (Some(g), _) => intersects(p1, &**g, p2, &*o.shape),
            (None, Some(g)) => intersects(p1, &*self.shape, p2, &**g),
            (None, None) => {
                let m = self.grown_by.max(o.grown_by);
                !matches!(
                    query::closest_points(p1, &*self.shape, p2, &*o.shape, m),
                    Ok(ClosestPoints::Disjoint)
                )
            }
        };
        hit || self.inside(p1, o, p2)
    }

    /// `(capsule or ball, its pose, mesh, its pose)` when one of `self` at `p1` and `o` at `p2` is a
    /// capsule or ball and the other a mesh.
    fn segment_and_mesh<'g>(
        &'g self,
        p1: &'g Pose,
        o: &'g Geom,
        p2: &'g Pose,
    ) -> Option<(&'g Geom, &'g Pose, &'g Geom, &'g Pose)> {
        self.with_mesh(p1, o, p2, |p| matches!(p, Prim::Segment { .. }))
    }

    /// `(solid, its pose, mesh, its pose)` when one of `self` at `p1` and `o` at `p2` is a mesh and the
    /// other's primitive passes `kind`.
    fn with_mesh<'g>(
        &'g self,
        p1: &'g Pose,
        o: &'g Geom,
        p2: &'g Pose,
        kind: impl Fn(&Prim) -> bool,
    ) -> Option<(&'g Geom, &'g Pose, &'g Geom, &'g Pose)> {
        let mesh = |g: &Geom| g.shape.as_trimesh().is_some();
        if kind(&self.prim) && mesh(o) {
            Some((self, p1, o, p2))
        } else if kind(&o.prim) && mesh(self) {
            Some((o, p2, self, p1))
        } else {
            None
        }
    }

    /// A cylinder against a primitive with closed forms or a mesh, through the capsule that holds the
    /// cylinder (its axis, its radius: a triangle or solid farther than `limit` from the capsule is
    /// farther from the cylinder). `Some(None)`: at least `limit` apart (proven by the capsule; not
    /// inside a mesh); `Some(Some(d))`: against a mesh, the distance `d < limit` (with `first`: some
    /// distance `≤ limit`) from the triangles near the capsule; `None`: not decided here.
    fn cylinder_bound(
        &self,
        p1: &Pose,
        o: &Geom,
        p2: &Pose,
        limit: f64,
        first: bool,
    ) -> Option<Option<f64>> {
        let cyl = |p: &Prim| matches!(p, Prim::Cylinder { .. });
        if !(cyl(&self.prim) || cyl(&o.prim)) || !limit.is_finite() {
            return None;
        }
        let limit = limit.max(0.0);
        if let Some((sq, radii)) = prim_gap(&self.prim.outer(), p1, &o.prim.outer(), p2) {
            let reach = radii + limit;
            return (sq > reach * reach).then_some(None);
        }
        let (c, pc, mesh, pm) = self.with_mesh(p1, o, p2, cyl)?;
        let tm = mesh.shape.as_trimesh()?;
        let d = mesh_convex_distance(&c.prim.outer(), &*c.shape, pc, tm, pm, limit, first);
        if d.is_none_or(|d| d > 0.0) && self.inside(p1, o, p2) {
            return Some(Some(0.0));
        }
        Some(d.filter(|d| first || *d < limit))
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
            grown: None,
            grown_by: 0.0,
            closed_mesh: false,
            probe: Point3::origin(),
            prim: Prim::Plane,
        }
    }

    /// The world box of the shape at `pos`.
    pub fn aabb(&self, pos: &Pose) -> Aabb {
        let around = |c: Vec3, half: Vec3| Aabb {
            mins: (c - half).to_array(),
            maxs: (c + half).to_array(),
        };
        match self.prim {
            Prim::Segment { a, b, r } => {
                let (x, y) = (pos.transform_point(a), pos.transform_point(b));
                let g = Vec3::splat(r);
                Aabb {
                    mins: (x.min(y) - g).to_array(),
                    maxs: (x.max(y) + g).to_array(),
                }
            }
            Prim::Cuboid { h } => {
                let r = Matrix::from_quat(pos.rotation);
                around(
                    pos.translation,
                    r.x_axis.abs() * h.x + r.y_axis.abs() * h.y + r.z_axis.abs() * h.z,
                )
            }
            Prim::Cylinder { hh, r } => {
                // Axis u (local y): extent along k is hh |u_k| + r sqrt(1 − u_k²).
                let u = pos.rotation * Vec3::Y;
                let disc = (Vec3::ONE - u * u).max(Vec3::ZERO);
                let disc = Vec3::new(disc.x.sqrt(), disc.y.sqrt(), disc.z.sqrt());
                around(pos.translation, u.abs() * hh + disc * r)
            }
            _ => Aabb::from_parry(self.shape.compute_aabb(pos)),
        }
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
        if let Some((sq, radii)) = prim_gap(&self.prim, p1, &o.prim, p2) {
            let d = (sq.sqrt() - radii).max(0.0);
            return (d < limit).then_some(d);
        }
        if let Some((seg, ps, mesh, pm)) = self.segment_and_mesh(p1, o, p2) {
            let (Prim::Segment { a, r, .. }, Some(tm)) = (seg.prim, mesh.shape.as_trimesh()) else {
                unreachable!()
            };
            // Without a limit, start from the distance to one vertex (an upper bound).
            let core = if limit.is_finite() {
                limit.max(0.0) + r
            } else {
                (pm.inverse_transform_point(ps.transform_point(a)) - tm.vertices()[0]).length()
                    * (1.0 + 1e-9)
                    + 1e-12
            };
            let sq = mesh_segment_sq(&seg.prim, ps, tm, pm, core, false).unwrap_or(f64::INFINITY);
            let d = (sq.sqrt() - r).max(0.0);
            if d > 0.0 && self.inside(p1, o, p2) {
                return Some(0.0);
            }
            return (d < limit).then_some(d);
        }
        if let Some(d) = self.cylinder_bound(p1, o, p2, limit, false) {
            return d;
        }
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

    /// The distance by the library alone (its GJK and mesh queries, no closed form of `closest.rs`;
    /// 0 in contact or inside a closed mesh): the reference the tests hold the fast paths to.
    #[cfg(test)]
    pub fn distance_by_library(&self, p1: &Pose, o: &Geom, p2: &Pose) -> f64 {
        let d = query::distance(p1, &*self.shape, p2, &*o.shape).map_or(0.0, |d| d.distance);
        if d > 0.0 && self.inside(p1, o, p2) {
            0.0
        } else {
            d.max(0.0)
        }
    }

    /// Whether one of two disjoint solids lies inside the other's closed mesh (its probe point inside the
    /// mesh; the probe is first tested against the mesh's own bounding box, which holds every solid inside).
    fn inside(&self, p1: &Pose, o: &Geom, p2: &Pose) -> bool {
        let contains = |mesh: &Geom, pm: &Pose, probe: Vec3| {
            let local = pm.inverse_transform_point(probe);
            mesh.shape.compute_local_aabb().contains_local_point(local)
                && mesh.shape.contains_local_point(local)
        };
        (o.closed_mesh && contains(o, p2, p1.transform_point(v(&self.probe))))
            || (self.closed_mesh && contains(self, p1, p2.transform_point(v(&o.probe))))
    }
}

/// Whether two shapes intersect: a mesh against a convex shape by [`mesh_hits`], anything else by the
/// library's test (its distance where the pair has no test).
fn intersects(p1: &Pose, g1: &dyn PShape, p2: &Pose, g2: &dyn PShape) -> bool {
    match (g1.as_trimesh(), g2.as_trimesh()) {
        (Some(m), None) => mesh_hits(m, p1, g2, p2),
        (None, Some(m)) => mesh_hits(m, p2, g1, p1),
        _ => query::intersection_test(p1, g1, p2, g2).map_or_else(
            |_| query::distance(p1, g1, p2, g2).map_or(true, |d| d.distance <= 0.0),
            |r| r.intersecting,
        ),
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
