//! The closed curves of [`super::Contour`] regions, in local 2-D coordinates (z = 0), as a sequence of
//! pieces: straight segments and circular arcs, iterated without allocation.

use super::arc::Arc;
use super::minimise::{segment_closest, segment_detour, Best};
use super::polygon::{check_vertices, fmt_vertex};
use super::{check_finite, check_positive, Point};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A closed planar curve (local coordinates, length unit; angles in radians).
///
/// Every curve starts (arc-length parameter 0) at a defined point and runs counter-clockwise in its local
/// axes: a polyline at its first vertex, the others on their local +x axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Curve {
    /// The closed polyline through `vertices` (the last vertex joins the first); must not cross itself.
    Polyline {
        /// Vertices (x, y).
        vertices: Vec<[f64; 2]>,
    },
    /// A circle.
    Circle {
        /// Centre (x, y).
        center: [f64; 2],
        /// Radius.
        radius: f64,
    },
    /// A rectangle with rounded corners (0 corner radius: sharp corners), rotated by `angle` about its
    /// centre.
    RoundedRectangle {
        /// Centre (x, y).
        center: [f64; 2],
        /// Extent along the local x axis.
        width: f64,
        /// Extent along the local y axis.
        height: f64,
        /// Radius of the corner arcs, at most half the smaller side.
        #[serde(default)]
        corner_radius: f64,
        /// Rotation of the local x axis from the x axis, radians.
        #[serde(default)]
        angle: f64,
    },
    /// A stadium (slot): a rectangle whose shorter sides are half circles.
    Stadium {
        /// Centre (x, y).
        center: [f64; 2],
        /// Overall extent along the local x axis.
        length: f64,
        /// Overall extent along the local y axis (the diameter of the end arcs when shorter than `length`).
        width: f64,
        /// Rotation of the local x axis from the x axis, radians.
        #[serde(default)]
        angle: f64,
    },
}

/// One piece of a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Piece {
    Seg(Point, Point),
    Arc(Arc),
}

impl Piece {
    pub(crate) fn length(&self) -> f64 {
        match self {
            Piece::Seg(p, q) => (q - p).norm(),
            Piece::Arc(a) => a.length(),
        }
    }
    /// The point at arc length `s` from the piece's start.
    pub(crate) fn at(&self, s: f64) -> Point {
        match self {
            Piece::Seg(p, q) => {
                let l = (q - p).norm();
                if l > 0.0 {
                    p + (q - p) * (s / l).clamp(0.0, 1.0)
                } else {
                    *p
                }
            }
            Piece::Arc(a) => a.at(s),
        }
    }
    /// Unit tangent at arc length `s`.
    pub(crate) fn tangent(&self, s: f64) -> Point {
        match self {
            Piece::Seg(p, q) => (q - p).normalize(),
            Piece::Arc(a) => a.tangent(s),
        }
    }
    /// Closest point to `p` and its arc length from the piece's start.
    pub(crate) fn closest(&self, p: &Point) -> (f64, Point) {
        match self {
            Piece::Seg(v, w) => {
                let (s, c) = segment_closest(p, v, w);
                (s * (w - v).norm(), c)
            }
            Piece::Arc(a) => a.closest(p),
        }
    }
    /// Offers the detour minimiser over the piece to `best`.
    #[inline]
    pub(crate) fn offer_detour(&self, a: &Point, b: &Point, mu: f64, best: &mut Best) {
        match self {
            Piece::Seg(p, q) => segment_detour(a, b, p, q, best),
            Piece::Arc(arc) => arc.offer_detour(a, b, mu, best),
        }
    }
}

/// The pieces of a curve, in order.
// The fixed variant is large on purpose: it lives on the stack for one loop, and boxing it would allocate
// in the RBA inner loop.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Pieces<'a> {
    Poly { v: &'a [[f64; 2]], i: usize },
    Fixed { arr: [Option<Piece>; 9], i: usize },
}

impl Iterator for Pieces<'_> {
    type Item = Piece;
    #[inline]
    fn next(&mut self) -> Option<Piece> {
        match self {
            Pieces::Poly { v, i } => {
                if *i >= v.len() {
                    return None;
                }
                let (p, q) = (v[*i], v[(*i + 1) % v.len()]);
                *i += 1;
                Some(Piece::Seg(
                    Point::new(p[0], p[1], 0.0),
                    Point::new(q[0], q[1], 0.0),
                ))
            }
            Pieces::Fixed { arr, i } => {
                while *i < arr.len() {
                    *i += 1;
                    if let Some(p) = arr[*i - 1] {
                        return Some(p);
                    }
                }
                None
            }
        }
    }
}

/// The pieces of a rounded rectangle: from the middle of the right side, counter-clockwise; zero-length
/// pieces left out.
fn rounded(center: [f64; 2], w: f64, h: f64, rc: f64, angle: f64) -> [Option<Piece>; 9] {
    let (s, c) = angle.sin_cos();
    let (u, v) = (Point::new(c, s, 0.0), Point::new(-s, c, 0.0));
    let o = Point::new(center[0], center[1], 0.0);
    let at = |x: f64, y: f64| o + u * x + v * y;
    let (hx, hy) = (0.5 * w - rc, 0.5 * h - rc);
    let seg = |p: Point, q: Point| ((q - p).norm_squared() > 0.0).then_some(Piece::Seg(p, q));
    let arc = |cx: f64, cy: f64, t0: f64| {
        (rc > 0.0).then_some(Piece::Arc(Arc {
            c: at(cx, cy),
            u,
            v,
            r: rc,
            t0,
            sweep: FRAC_PI_2,
        }))
    };
    let (w2, h2) = (0.5 * w, 0.5 * h);
    [
        seg(at(w2, 0.0), at(w2, hy)),
        arc(hx, hy, 0.0),
        seg(at(hx, h2), at(-hx, h2)),
        arc(-hx, hy, FRAC_PI_2),
        seg(at(-w2, hy), at(-w2, -hy)),
        arc(-hx, -hy, PI),
        seg(at(-hx, -h2), at(hx, -h2)),
        arc(hx, -hy, 1.5 * PI),
        seg(at(w2, -hy), at(w2, 0.0)),
    ]
}

/// Whether the closed segments p-q and r-s share a point.
fn segments_meet(p: &[f64; 2], q: &[f64; 2], r: &[f64; 2], s: &[f64; 2]) -> bool {
    let orient = |a: &[f64; 2], b: &[f64; 2], c: &[f64; 2]| {
        let x = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        (x > 0.0) as i8 - (x < 0.0) as i8
    };
    let on = |a: &[f64; 2], b: &[f64; 2], c: &[f64; 2]| {
        c[0] >= a[0].min(b[0])
            && c[0] <= a[0].max(b[0])
            && c[1] >= a[1].min(b[1])
            && c[1] <= a[1].max(b[1])
    };
    let (o1, o2, o3, o4) = (
        orient(p, q, r),
        orient(p, q, s),
        orient(r, s, p),
        orient(r, s, q),
    );
    (o1 != o2 && o3 != o4)
        || (o1 == 0 && on(p, q, r))
        || (o2 == 0 && on(p, q, s))
        || (o3 == 0 && on(r, s, p))
        || (o4 == 0 && on(r, s, q))
}

impl Curve {
    /// The pieces, in order of the arc-length parametrisation.
    pub(crate) fn pieces(&self) -> Pieces<'_> {
        match self {
            Curve::Polyline { vertices } => Pieces::Poly { v: vertices, i: 0 },
            Curve::Circle { center, radius } => {
                let mut arr = [None; 9];
                arr[0] = Some(Piece::Arc(Arc {
                    c: Point::new(center[0], center[1], 0.0),
                    u: Point::x(),
                    v: Point::y(),
                    r: *radius,
                    t0: 0.0,
                    sweep: TAU,
                }));
                Pieces::Fixed { arr, i: 0 }
            }
            Curve::RoundedRectangle {
                center,
                width,
                height,
                corner_radius,
                angle,
            } => Pieces::Fixed {
                arr: rounded(*center, *width, *height, *corner_radius, *angle),
                i: 0,
            },
            Curve::Stadium {
                center,
                length,
                width,
                angle,
            } => {
                let rc = 0.5 * length.min(*width);
                Pieces::Fixed {
                    arr: rounded(*center, *length, *width, rc, *angle),
                    i: 0,
                }
            }
        }
    }

    /// Total length of the curve (the code uses [`super::Contour::length`], which keeps it).
    #[cfg(test)]
    pub(crate) fn length(&self) -> f64 {
        self.pieces().map(|p| p.length()).sum()
    }

    /// Checks the parameters; field names are prefixed `curve.`.
    pub(crate) fn validate(&self) -> crate::Result<()> {
        let center = |c: &[f64; 2]| {
            check_finite("curve.center.x", None, c[0])?;
            check_finite("curve.center.y", None, c[1])
        };
        match self {
            Curve::Polyline { vertices: v } => {
                check_vertices("curve.vertices", v, |i| i)?;
                let n = v.len();
                for i in 0..n {
                    let (p, q, r) = (&v[(i + n - 1) % n], &v[i], &v[(i + 1) % n]);
                    let cr = (q[0] - p[0]) * (r[1] - q[1]) - (q[1] - p[1]) * (r[0] - q[0]);
                    let dot = (q[0] - p[0]) * (r[0] - q[0]) + (q[1] - p[1]) * (r[1] - q[1]);
                    if cr == 0.0 && dot < 0.0 {
                        return Err(crate::Error::invalid(
                            format!("curve.vertices[{i}]"),
                            None,
                            fmt_vertex(q),
                            "the contour doubles back on itself here",
                        ));
                    }
                }
                for i in 0..n {
                    for j in i + 2..n {
                        if i == 0 && j == n - 1 {
                            continue;
                        }
                        if segments_meet(&v[i], &v[(i + 1) % n], &v[j], &v[(j + 1) % n]) {
                            return Err(crate::Error::invalid(
                                format!("curve.vertices[{j}]"),
                                None,
                                fmt_vertex(&v[j]),
                                format!(
                                    "the edge from here crosses the edge from curve.vertices[{i}] (self-intersecting)"
                                ),
                            ));
                        }
                    }
                }
                Ok(())
            }
            Curve::Circle { center: c, radius } => {
                center(c)?;
                check_positive("curve.radius", None, *radius)
            }
            Curve::RoundedRectangle {
                center: c,
                width,
                height,
                corner_radius,
                angle,
            } => {
                center(c)?;
                check_positive("curve.width", None, *width)?;
                check_positive("curve.height", None, *height)?;
                check_finite("curve.corner_radius", None, *corner_radius)?;
                if *corner_radius < 0.0 {
                    return Err(crate::Error::invalid(
                        "curve.corner_radius",
                        None,
                        corner_radius,
                        "must not be negative",
                    ));
                }
                let half = 0.5 * width.min(*height);
                if *corner_radius > half {
                    return Err(crate::Error::invalid(
                        "curve.corner_radius",
                        None,
                        corner_radius,
                        format!("must not exceed half the smaller side ({half})"),
                    ));
                }
                check_finite("curve.angle", None, *angle)
            }
            Curve::Stadium {
                center: c,
                length,
                width,
                angle,
            } => {
                center(c)?;
                check_positive("curve.length", None, *length)?;
                check_positive("curve.width", None, *width)?;
                if length < width {
                    // The overall length includes both round ends: a shorter slot is no slot (it was
                    // silently drawn turned by 90°).
                    return Err(crate::Error::invalid(
                        "curve.length",
                        None,
                        length,
                        format!("must be at least the width ({width}): the length includes both round ends"),
                    ));
                }
                check_finite("curve.angle", None, *angle)
            }
        }
    }
}

#[cfg(test)]
#[path = "curve_tests.rs"]
mod tests;
