//! Filled convex polygons in the plane z = 0.
//!
//! Point constriction is exact. When the segment between the two tour neighbours crosses the polygon,
//! every point of the chord is optimal and its midpoint is taken. Otherwise the
//! optimum lies on the boundary, and the detour is minimised in closed form on every edge (see
//! [`super::minimise`]); the best edge wins. Neighbours off the plane are handled as in the ellipse: with
//! `b` reflected through the plane when both lie on the same side, the line between them meets the plane
//! at the minimiser over the whole plane, which is the answer when it lies in the polygon.

use super::minimise::{
    both_on_plane, chord_midpoint, keep_better, nearest, plane_meet, segment_closest,
    segment_detour, Best,
};
use super::{check_finite, Aabb, Point, Region};
use serde::{Deserialize, Serialize};

/// A filled convex polygon; the vertices are kept counter-clockwise (clockwise input is reversed, keeping
/// the first vertex first). Two polygons are equal when their stored vertices are.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(from = "PolygonSpec")]
pub struct Polygon {
    /// Vertices (x, y), counter-clockwise.
    vertices: Vec<[f64; 2]>,
    /// Whether the input was clockwise (error messages then name the vertices as written).
    #[serde(skip)]
    reversed: bool,
}

impl PartialEq for Polygon {
    fn eq(&self, other: &Self) -> bool {
        self.vertices == other.vertices
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PolygonSpec {
    vertices: Vec<[f64; 2]>,
}

impl From<PolygonSpec> for Polygon {
    fn from(s: PolygonSpec) -> Self {
        Polygon::new(s.vertices)
    }
}

#[inline]
fn cross(o: &[f64; 2], p: &[f64; 2], q: &[f64; 2]) -> f64 {
    (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])
}

/// Twice the signed area of the closed polygon (positive when counter-clockwise).
pub(crate) fn signed_area2(v: &[[f64; 2]]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| v[i][0] * v[(i + 1) % n][1] - v[(i + 1) % n][0] * v[i][1])
        .sum()
}

/// `[x, y]` as written in an error message.
pub(crate) fn fmt_vertex(v: &[f64; 2]) -> String {
    format!("[{}, {}]", v[0], v[1])
}

/// The checks every closed vertex list shares: at least three vertices, finite coordinates, no zero-length
/// edge (the closing edge included). `field` is the path of the list; `name(i)` maps a stored index to the
/// index as written.
pub(crate) fn check_vertices(
    field: &str,
    v: &[[f64; 2]],
    name: impl Fn(usize) -> usize,
) -> crate::Result<()> {
    let n = v.len();
    if n < 3 {
        return Err(crate::Error::invalid(
            field,
            None,
            n,
            "need at least 3 vertices",
        ));
    }
    for (i, p) in v.iter().enumerate() {
        check_finite(&format!("{field}[{}].x", name(i)), None, p[0])?;
        check_finite(&format!("{field}[{}].y", name(i)), None, p[1])?;
    }
    for i in 0..n {
        let j = (i + 1) % n;
        if v[i] == v[j] {
            let (first, second) = if name(i) < name(j) {
                (name(i), name(j))
            } else {
                (name(j), name(i))
            };
            return Err(crate::Error::invalid(
                format!("{field}[{second}]"),
                None,
                fmt_vertex(&v[j]),
                format!("coincides with {field}[{first}] (zero-length edge)"),
            ));
        }
    }
    Ok(())
}

impl Polygon {
    /// A polygon through `vertices` (either orientation); not validated (see [`Region::validate`]).
    pub fn new(mut vertices: Vec<[f64; 2]>) -> Self {
        let reversed = signed_area2(&vertices) < 0.0;
        if reversed {
            vertices[1..].reverse();
        }
        Polygon { vertices, reversed }
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    #[inline]
    fn vertex(&self, i: usize) -> Point {
        let v = self.vertices[i % self.vertices.len()];
        Point::new(v[0], v[1], 0.0)
    }

    /// Index of stored vertex `i` as written by the user.
    fn written(&self, i: usize) -> usize {
        if self.reversed && i > 0 {
            self.vertices.len() - i
        } else {
            i
        }
    }

    /// Whether the projection of `p` onto the plane lies in the polygon.
    #[inline]
    fn inside(&self, p: &Point) -> bool {
        let q = [p.x, p.y];
        let n = self.vertices.len();
        (0..n).all(|i| cross(&self.vertices[i], &self.vertices[(i + 1) % n], &q) >= 0.0)
    }

    /// The part `[s0, s1]` of `a + s (b - a)`, `s` in `[0, 1]`, inside the polygon (Cyrus-Beck clipping of
    /// the projections onto the plane).
    fn clip(&self, a: &Point, b: &Point) -> Option<(f64, f64)> {
        let (mut s0, mut s1) = (0.0f64, 1.0f64);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let n = self.vertices.len();
        for i in 0..n {
            let (v, w) = (&self.vertices[i], &self.vertices[(i + 1) % n]);
            let (ex, ey) = (w[0] - v[0], w[1] - v[1]);
            let g0 = ex * (a.y - v[1]) - ey * (a.x - v[0]);
            let dg = ex * dy - ey * dx;
            if dg == 0.0 {
                if g0 < 0.0 {
                    return None;
                }
            } else {
                let s = -g0 / dg;
                if dg > 0.0 {
                    s0 = s0.max(s);
                } else {
                    s1 = s1.min(s);
                }
                if s0 > s1 {
                    return None;
                }
            }
        }
        Some((s0, s1))
    }

    /// The closest point of the polygon to the projection of `p` (z = 0).
    fn closest_planar(&self, p: &Point) -> Point {
        let q = Point::new(p.x, p.y, 0.0);
        if self.inside(&q) {
            return q;
        }
        nearest(
            &q,
            (0..self.vertices.len())
                .map(|i| segment_closest(&q, &self.vertex(i), &self.vertex(i + 1)).1),
        )
    }
}

impl Region for Polygon {
    fn kind(&self) -> &'static str {
        "polygon"
    }
    fn dim(&self) -> usize {
        2
    }
    /// The area centroid (the vertex mean for a degenerate polygon).
    fn center(&self) -> Point {
        let v = &self.vertices;
        let n = v.len();
        let a2 = signed_area2(v);
        let o = v[0];
        if a2.abs() <= 1e-300 || n < 3 {
            let s = v.iter().fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
            return Point::new(s[0] / n.max(1) as f64, s[1] / n.max(1) as f64, 0.0);
        }
        // Fan triangles from vertex 0 (relative coordinates keep far-away polygons accurate).
        let (mut cx, mut cy, mut area) = (0.0, 0.0, 0.0);
        for i in 1..n - 1 {
            let w = cross(&o, &v[i], &v[i + 1]);
            cx += w * (v[i][0] + v[i + 1][0] - 2.0 * o[0]);
            cy += w * (v[i][1] + v[i + 1][1] - 2.0 * o[1]);
            area += w;
        }
        Point::new(o[0] + cx / (3.0 * area), o[1] + cy / (3.0 * area), 0.0)
    }
    fn bbox(&self) -> Aabb {
        let (mut lo, mut hi) = (self.vertex(0), self.vertex(0));
        for i in 1..self.vertices.len() {
            lo = lo.inf(&self.vertex(i));
            hi = hi.sup(&self.vertex(i));
        }
        Aabb::new(lo, hi)
    }
    fn distance(&self, p: &Point) -> f64 {
        let q = self.closest_planar(p);
        ((p.x - q.x).powi(2) + (p.y - q.y).powi(2) + p.z * p.z).sqrt()
    }
    fn closest_point(&self, p: &Point) -> Point {
        self.closest_planar(p)
    }
    fn contains(&self, p: &Point, tol: f64) -> bool {
        if p.z.abs() > tol {
            return false;
        }
        self.inside(p) || self.distance(p) <= tol
    }
    /// Arc-length parametrisation of the boundary, starting at the first vertex, counter-clockwise.
    fn boundary_point(&self, t: f64) -> Option<Point> {
        let n = self.vertices.len();
        let perimeter: f64 = (0..n)
            .map(|i| (self.vertex(i + 1) - self.vertex(i)).norm())
            .sum();
        let mut s = t.rem_euclid(1.0) * perimeter;
        for i in 0..n {
            let (v, w) = (self.vertex(i), self.vertex(i + 1));
            let l = (w - v).norm();
            if s <= l && l > 0.0 {
                return Some(v + (w - v) * (s / l));
            }
            s -= l;
        }
        Some(self.vertex(0))
    }
    fn constrict(&self, a: &Point, b: &Point, current: &Point, _mu: f64) -> Point {
        if both_on_plane(a, b) {
            if let Some((s0, s1)) = self.clip(a, b) {
                let (a2, b2) = (Point::new(a.x, a.y, 0.0), Point::new(b.x, b.y, 0.0));
                return chord_midpoint(&a2, &b2, s0, s1);
            }
        } else if let Some(q) = plane_meet(a, b, 2, 0.0) {
            if self.inside(&q) {
                return q;
            }
        }
        let mut best = Best::new(current);
        for i in 0..self.vertices.len() {
            segment_detour(a, b, &self.vertex(i), &self.vertex(i + 1), &mut best);
        }
        keep_better(self, a, b, current, best.p)
    }
    fn validate(&self) -> crate::Result<()> {
        let v = &self.vertices;
        check_vertices("vertices", v, |i| self.written(i))?;
        let n = v.len();
        let scale = self.bbox().diagonal();
        if signed_area2(v) <= 1e-12 * scale * scale {
            return Err(crate::Error::invalid(
                "vertices",
                None,
                n,
                "the polygon has zero area (collinear vertices)",
            ));
        }
        let mut turning = 0.0;
        for i in 0..n {
            let (p, q, r) = (&v[(i + n - 1) % n], &v[i], &v[(i + 1) % n]);
            let c = cross(p, q, r);
            let (e1, e2) = ([q[0] - p[0], q[1] - p[1]], [r[0] - q[0], r[1] - q[1]]);
            let dot = e1[0] * e2[0] + e1[1] * e2[1];
            let len = (e1[0].hypot(e1[1])) * (e2[0].hypot(e2[1]));
            if c < -1e-12 * len || (c.abs() <= 1e-12 * len && dot < 0.0) {
                return Err(crate::Error::invalid(
                    format!("vertices[{}]", self.written(i)),
                    None,
                    fmt_vertex(q),
                    "the polygon is not convex at this vertex",
                ));
            }
            turning += c.atan2(dot);
        }
        if (turning - std::f64::consts::TAU).abs() > 1e-6 {
            return Err(crate::Error::invalid(
                "vertices",
                None,
                n,
                "the boundary winds around more than once (not a simple convex polygon)",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::detour;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y, 0.0)
    }

    fn square() -> Polygon {
        Polygon::new(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    }

    fn brute(poly: &Polygon, a: &Point, b: &Point) -> f64 {
        (0..100_000)
            .map(|k| detour(a, &poly.boundary_point(k as f64 / 1e5).unwrap(), b))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn clockwise_input_is_normalised() {
        let cw = Polygon::new(vec![[0.0, 0.0], [0.0, 2.0], [2.0, 2.0], [2.0, 0.0]]);
        assert_eq!(cw.vertices(), square().vertices());
        assert!(cw.validate().is_ok());
        let json = r#"{"vertices":[[0,0],[0,2],[2,2],[2,0]]}"#;
        let read: Polygon = serde_json::from_str(json).unwrap();
        assert_eq!(read.vertices(), square().vertices());
        assert!((read.center() - p(1.0, 1.0)).norm() < 1e-15);
    }

    #[test]
    fn crossing_segment_returns_the_chord_midpoint() {
        let q = square().constrict(&p(-1.0, 1.0), &p(3.0, 1.0), &p(0.5, 1.7), 1e-12);
        assert!((q - p(1.0, 1.0)).norm() < 1e-15, "{q:?}");
        // A neighbour inside: the chord runs from it to the exit point.
        let q = square().constrict(&p(1.5, 0.5), &p(1.5, 5.0), &p(0.0, 0.0), 1e-12);
        assert!((q - p(1.5, 1.25)).norm() < 1e-15, "{q:?}");
        // Both neighbours on an edge's line: the chord is their overlap with the edge.
        let q = square().constrict(&p(1.0, 0.0), &p(4.0, 0.0), &p(0.0, 0.0), 1e-12);
        assert!((q - p(1.5, 0.0)).norm() < 1e-15, "{q:?}");
    }

    #[test]
    fn boundary_case_is_exact() {
        let poly = Polygon::new(vec![[0.0, 0.0], [3.0, -1.0], [4.0, 2.0], [1.0, 3.0]]);
        for (a, b) in [
            (p(-2.0, 5.0), p(6.0, 5.0)),
            (p(5.0, -2.0), p(6.0, 0.0)),
            (p(-1.0, -1.0), p(-1.0, -1.0)),
        ] {
            let q = poly.constrict(&a, &b, &poly.center(), 1e-12);
            assert!(poly.contains(&q, 1e-12));
            assert!(detour(&a, &q, &b) <= brute(&poly, &a, &b) + 1e-12);
        }
        // The corner (2, 2) of the square is optimal for neighbours beyond it on both sides.
        let q = square().constrict(&p(0.0, 4.0), &p(4.0, 0.0), &p(1.0, 1.0), 1e-12);
        assert!((q - p(2.0, 2.0)).norm() < 1e-12, "{q:?}");
    }

    #[test]
    fn off_plane_neighbours_use_reflection() {
        let sq = square();
        let q = sq.constrict(
            &Point::new(0.5, 1.0, 1.0),
            &Point::new(1.5, 1.0, 3.0),
            &sq.center(),
            1e-12,
        );
        assert!((q - p(0.75, 1.0)).norm() < 1e-15, "{q:?}");
        let (a, b) = (Point::new(-1.0, 1.0, 1.0), Point::new(-3.0, 1.5, 2.0));
        let q = sq.constrict(&a, &b, &sq.center(), 1e-12);
        assert_eq!(q.x, 0.0);
        assert!(detour(&a, &q, &b) <= brute(&sq, &a, &b) + 1e-12);
    }

    #[test]
    fn distance_closest_point_and_boundary() {
        let sq = square();
        assert_eq!(sq.distance(&p(1.0, 1.0)), 0.0);
        assert!((sq.distance(&Point::new(3.0, 3.0, 1.0)) - 3f64.sqrt()).abs() < 1e-15);
        assert_eq!(sq.closest_point(&p(5.0, 1.0)), p(2.0, 1.0));
        assert!(!sq.contains(&Point::new(1.0, 1.0, 1e-6), 1e-9));
        assert_eq!(sq.boundary_point(0.125).unwrap(), p(1.0, 0.0));
        assert_eq!(sq.boundary_point(0.5).unwrap(), p(2.0, 2.0));
        assert_eq!(sq.bbox(), Aabb::new(p(0.0, 0.0), p(2.0, 2.0)));
    }

    #[test]
    fn invalid_polygons_are_named() {
        let err = |v: Vec<[f64; 2]>| Polygon::new(v).validate().unwrap_err().to_string();
        assert_eq!(
            err(vec![[0.0, 0.0], [1.0, 0.0]]),
            "vertices: 2: need at least 3 vertices"
        );
        assert_eq!(
            err(vec![[0.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]]),
            "vertices[1].y: NaN: must be a finite number"
        );
        assert_eq!(
            err(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
            "vertices[2]: [1, 0]: coincides with vertices[1] (zero-length edge)"
        );
        assert_eq!(
            err(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
            "vertices: 3: the polygon has zero area (collinear vertices)"
        );
        assert_eq!(
            err(vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [1.0, 0.5],
                [2.0, 2.0],
                [0.0, 2.0]
            ]),
            "vertices[2]: [1, 0.5]: the polygon is not convex at this vertex"
        );
        // Written clockwise: the message still names the vertex as written.
        assert_eq!(
            err(vec![
                [0.0, 0.0],
                [0.0, 2.0],
                [2.0, 2.0],
                [1.0, 0.5],
                [2.0, 0.0]
            ]),
            "vertices[3]: [1, 0.5]: the polygon is not convex at this vertex"
        );
        let star: Vec<[f64; 2]> = (0..5)
            .map(|k| {
                let t = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                [t.cos(), t.sin()]
            })
            .collect();
        assert_eq!(
            err(star),
            "vertices: 5: the boundary winds around more than once (not a simple convex polygon)"
        );
    }
}
