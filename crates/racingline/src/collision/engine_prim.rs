//! The closed-form fast paths behind `engine.rs` (part of the library door: parry types appear here
//! too): capsules and balls as segments with a radius, boxes, the floor — their distances by
//! `closest.rs` — and a capsule or ball against a mesh, the mesh's hierarchy culled by exact segment–box
//! distances.

use parry3d_f64::math::{Matrix, Pose, Vec3};
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{Shape as PShape, SharedShape, TriMesh};

use super::super::closest;

/// Shapes with closed-form distances and boxes (local frame of the parry shape).
#[derive(Debug, Clone, Copy)]
pub(super) enum Prim {
    /// A capsule (a ball when `a == b`): the points within `r` of the segment `a`–`b`.
    Segment {
        a: Vec3,
        b: Vec3,
        r: f64,
    },
    /// A box `|x_k| ≤ h_k`.
    Cuboid {
        h: Vec3,
    },
    /// The half-space `z ≤ 0`.
    Plane,
    /// A cylinder along y (parry's): half height, radius (world box only).
    Cylinder {
        hh: f64,
        r: f64,
    },
    Other,
}

impl Prim {
    pub(super) fn of(s: &SharedShape) -> Prim {
        if let Some(c) = s.as_capsule() {
            Prim::Segment {
                a: c.segment.a,
                b: c.segment.b,
                r: c.radius,
            }
        } else if let Some(b) = s.as_ball() {
            Prim::Segment {
                a: Vec3::ZERO,
                b: Vec3::ZERO,
                r: b.radius,
            }
        } else if let Some(c) = s.as_cuboid() {
            Prim::Cuboid { h: c.half_extents }
        } else if s.as_halfspace().is_some_and(|h| h.normal == Vec3::Z) {
            Prim::Plane
        } else if let Some(c) = s.as_cylinder() {
            Prim::Cylinder {
                hh: c.half_height,
                r: c.radius,
            }
        } else {
            Prim::Other
        }
    }
}

impl Prim {
    /// A capsule holding the shape: a cylinder's axis with its radius (the other primitives themselves).
    pub(super) fn outer(&self) -> Prim {
        match *self {
            Prim::Cylinder { hh, r } => Prim::Segment {
                a: Vec3::new(0.0, -hh, 0.0),
                b: Vec3::new(0.0, hh, 0.0),
                r,
            },
            p => p,
        }
    }
}

/// Visits the triangles of `mesh` (at `pm`) whose squared distance `sq` to the core segment of a capsule
/// or ball (`prim` at `ps`) is at most `reach²`, as `visit(triangle, sq)`; `visit` returns the squared
/// reach from then on (it may shrink it), `None` to stop. The mesh's hierarchy is culled by the exact distance
/// of the segment to each node's box.
pub(super) fn mesh_segment_visit(
    prim: &Prim,
    ps: &Pose,
    mesh: &TriMesh,
    pm: &Pose,
    reach: f64,
    mut visit: impl FnMut(u32, f64) -> Option<f64>,
) {
    let Prim::Segment { a, b, .. } = *prim else {
        unreachable!("a capsule or ball")
    };
    let rel = pm.inv_mul(ps);
    let (a, b) = (rel.transform_point(a), rel.transform_point(b));
    let best = std::cell::Cell::new(reach * reach);
    let (vs, idx) = (mesh.vertices(), mesh.indices());
    let (lo, hi) = (a.min(b), a.max(b));
    for leaf in mesh.bvh().leaves(|node| {
        // The gap between the segment's box and the node's first (a lower bound), then the exact one.
        let gap = (node.mins() - hi).max(lo - node.maxs()).max(Vec3::ZERO);
        if gap.length_squared() > best.get() {
            return false;
        }
        let (c, h) = (
            (node.mins() + node.maxs()) * 0.5,
            (node.maxs() - node.mins()) * 0.5,
        );
        closest::segment_box_sq((a - c).to_array(), (b - c).to_array(), h.to_array()) <= best.get()
    }) {
        let t = idx[leaf as usize].map(|k| vs[k as usize].to_array());
        let sq = closest::segment_triangle_sq(a.to_array(), b.to_array(), &t);
        if sq <= best.get() {
            match visit(leaf, sq) {
                Some(r2) => best.set(best.get().min(r2)),
                None => return,
            }
        }
    }
}

/// The squared distance from the core segment of a capsule or ball (`prim` at `ps`) to the triangles of
/// `mesh` (at `pm`) when some triangle is within `limit` (`None` otherwise); with `first`, the first
/// triangle within `limit` ends the search. Without `first` the hierarchy is searched closest node
/// first (the library's best-first descent), pruned against the best distance found so far.
pub(super) fn mesh_segment_sq(
    prim: &Prim,
    ps: &Pose,
    mesh: &TriMesh,
    pm: &Pose,
    limit: f64,
    first: bool,
) -> Option<f64> {
    if first {
        let mut found = None;
        mesh_segment_visit(prim, ps, mesh, pm, limit, |_, sq| {
            found = Some(sq);
            None
        });
        return found;
    }
    let Prim::Segment { a, b, .. } = *prim else {
        unreachable!("a capsule or ball")
    };
    let rel = pm.inv_mul(ps);
    let (a, b) = (rel.transform_point(a), rel.transform_point(b));
    let (vs, idx) = (mesh.vertices(), mesh.indices());
    let (lo, hi) = (a.min(b), a.max(b));
    let node_sq = |node: &parry3d_f64::partitioning::BvhNode, best: f64| {
        let gap = (node.mins() - hi).max(lo - node.maxs()).max(Vec3::ZERO);
        let g = gap.length_squared();
        if g >= best {
            return g;
        }
        let (c, h) = (
            (node.mins() + node.maxs()) * 0.5,
            (node.maxs() - node.mins()) * 0.5,
        );
        closest::segment_box_sq((a - c).to_array(), (b - c).to_array(), h.to_array())
    };
    let tri_sq = |leaf: u32, _best: f64| {
        let t = idx[leaf as usize].map(|k| vs[k as usize].to_array());
        Some(closest::segment_triangle_sq(a.to_array(), b.to_array(), &t))
    };
    // Strictly below the next float above `limit²`: at most `limit²`, as the first-hit search.
    let max = (limit * limit).next_up();
    mesh.bvh().find_best(max, node_sq, tri_sq).map(|(_, sq)| sq)
}

/// A convex shape `g` at `pg` held in the capsule `outer` (same frame) against the triangles of `mesh`
/// at `pm`: the smallest distance below `limit` (`None`: none is), or with `first` the first triangle
/// within `limit`. Only triangles within `limit` of the capsule reach the library's GJK (a triangle
/// farther from the capsule is farther from `g`), culled against the best distance found so far.
pub(super) fn mesh_convex_distance(
    outer: &Prim,
    g: &dyn PShape,
    pg: &Pose,
    mesh: &TriMesh,
    pm: &Pose,
    limit: f64,
    first: bool,
) -> Option<f64> {
    let Prim::Segment { r, .. } = *outer else {
        unreachable!("a capsule")
    };
    let rel = pm.inv_mul(pg);
    let mut best: Option<f64> = None;
    let mut lim = limit.max(0.0);
    mesh_segment_visit(outer, pg, mesh, pm, lim + r, |leaf, _| {
        let tri = mesh.triangle(leaf);
        let d = match query::closest_points(&Pose::IDENTITY, &tri, &rel, g, lim) {
            Ok(ClosestPoints::Intersecting) => Some(0.0),
            Ok(ClosestPoints::WithinMargin(a, b)) => Some((b - a).length()),
            Ok(ClosestPoints::Disjoint) => None,
            Err(_) => query::distance(&Pose::IDENTITY, &tri, &rel, g)
                .ok()
                .map(|x| x.distance),
        };
        if let Some(d) = d.filter(|d| *d <= lim) {
            best = Some(d);
            lim = d;
            if first {
                return None;
            }
        }
        Some((lim + r) * (lim + r))
    });
    best
}

/// The squared distance between two primitives posed at `p1` and `p2` less the sum of their radii, as
/// `(squared distance of the cores, radii)`, when closed forms exist (`None` otherwise).
pub(super) fn prim_gap(a: &Prim, p1: &Pose, b: &Prim, p2: &Pose) -> Option<(f64, f64)> {
    let arr = |v: Vec3| v.to_array();
    match (*a, *b) {
        (
            Prim::Segment {
                a: a1,
                b: b1,
                r: r1,
            },
            Prim::Segment {
                a: a2,
                b: b2,
                r: r2,
            },
        ) => {
            let (w1, w2) = (p1.transform_point(a1), p1.transform_point(b1));
            let (w3, w4) = (p2.transform_point(a2), p2.transform_point(b2));
            Some((
                closest::segment_segment_sq(arr(w1), arr(w2), arr(w3), arr(w4)),
                r1 + r2,
            ))
        }
        (Prim::Segment { a, b, r }, Prim::Cuboid { h }) => {
            let rel = p2.inv_mul(p1);
            let (x, y) = (rel.transform_point(a), rel.transform_point(b));
            Some((closest::segment_box_sq(arr(x), arr(y), arr(h)), r))
        }
        (Prim::Cuboid { .. }, Prim::Segment { .. }) => prim_gap(b, p2, a, p1),
        (Prim::Segment { a, b, r }, Prim::Plane) => {
            let rel = p2.inv_mul(p1);
            let z = rel
                .transform_point(a)
                .z
                .min(rel.transform_point(b).z)
                .max(0.0);
            Some((z * z, r))
        }
        (Prim::Plane, Prim::Segment { .. }) => prim_gap(b, p2, a, p1),
        _ => None,
    }
}

/// A shape's oriented bounding box (its local box posed) in some frame, with the separating-axis test
/// against axis-aligned boxes of that frame on the six face axes of the two boxes (conservative: it may
/// report an overlap that the nine edge axes would refute, never the reverse). A capsule also tests a
/// box's bounding ball against its axis.
pub(super) struct Obb {
    centre: Vec3,
    axes: [Vec3; 3],
    half: Vec3,
    /// Extent along each frame axis k: Σ_i half_i |axes_i[k]|.
    reach: Vec3,
    /// A capsule's axis: start, direction (end − start), its squared length, radius.
    axis: Option<(Vec3, Vec3, f64, f64)>,
}

impl Obb {
    /// The box of `g` whose pose in the frame is `rel`.
    pub(super) fn new(g: &dyn PShape, rel: &Pose) -> Obb {
        let local = g.compute_local_aabb();
        let half = local.half_extents();
        let r = Matrix::from_quat(rel.rotation);
        let axes = [r.x_axis, r.y_axis, r.z_axis];
        let reach = axes[0].abs() * half.x + axes[1].abs() * half.y + axes[2].abs() * half.z;
        let axis = g.as_capsule().map(|c| {
            let (a, b) = (
                rel.transform_point(c.segment.a),
                rel.transform_point(c.segment.b),
            );
            (a, b - a, (b - a).length_squared(), c.radius)
        });
        Obb {
            centre: rel.transform_point(local.center()),
            axes,
            half,
            reach,
            axis,
        }
    }

    pub(super) fn overlaps(&self, mins: Vec3, maxs: Vec3) -> bool {
        let (c, h) = ((mins + maxs) * 0.5, (maxs - mins) * 0.5);
        let t = self.centre - c;
        if t.x.abs() > h.x + self.reach.x
            || t.y.abs() > h.y + self.reach.y
            || t.z.abs() > h.z + self.reach.z
        {
            return false;
        }
        // A node's box lies in the ball of its half-diagonal about its centre, which misses the capsule
        // when farther than radius + half-diagonal from its axis.
        if let Some((a, ab, l2, radius)) = self.axis {
            let s = if l2 > 0.0 {
                ((c - a).dot(ab) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let reach = radius + h.length();
            if (a + ab * s - c).length_squared() > reach * reach {
                return false;
            }
        }
        (0..3).all(|i| t.dot(self.axes[i]).abs() <= self.half[i] + h.dot(self.axes[i].abs()))
    }
}

/// Whether the convex shape `g` at `pg` meets a triangle of `mesh` at `pm` (surface only: containment is
/// `Geom::within`'s). The mesh's hierarchy is culled against `g`'s oriented box ([`Obb`]) — tighter
/// than the world box of a long, slanted capsule, which takes in hundreds of triangles — and the first
/// triangle `g` meets ends it.
pub(super) fn mesh_hits(mesh: &TriMesh, pm: &Pose, g: &dyn PShape, pg: &Pose) -> bool {
    let rel = pm.inv_mul(pg);
    let obb = Obb::new(g, &rel);
    mesh.bvh()
        .leaves(|node| obb.overlaps(node.mins(), node.maxs()))
        .any(|leaf| {
            let tri = mesh.triangle(leaf);
            query::intersection_test(&Pose::IDENTITY, &tri, &rel, g)
                .map_or(true, |r| r.intersecting)
        })
}
