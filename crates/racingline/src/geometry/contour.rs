//! Closed-contour regions: the region is the curve itself (a polyline, circle, rounded rectangle or
//! stadium), not the area inside it — a closed-contour task (Section 3.2 of the dissertation) may be
//! entered at any point `k` in `[0, 1)` of the curve, measured by arc length from its start.
//!
//! A contour lies in the plane z = 0 (`dim() == 2`) or, with a [`Frame`], in the local x-y plane of a
//! tilted workpiece (`dim() == 3`). Point constriction minimises the detour over every piece of the curve
//! in local coordinates: exactly on segments (closed form, [`super::minimise`]), by a bracketed 1-D search
//! to the accuracy `mu` on arcs ([`super::arc`]); the best piece wins, ties going to the point nearest the
//! current one.

pub use super::curve::Curve;
use super::curve::Piece;
use super::frame::Frame;
use super::minimise::{keep_better, nearest, Best};
use super::{Aabb, Point, Region};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// A closed curve, optionally placed in 3-D by a frame.
#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contour {
    /// The curve in local coordinates.
    pub curve: Curve,
    /// Placement of the local axes; without it the curve lies in z = 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<Frame>,
    /// The curve's pieces and their lengths, built on first use: the Smoothed RBA's guard looks the
    /// contour up at every arc sample, and building a rounded rectangle's pieces (their corner arcs) for
    /// each look-up was a third of a plan's time (perf, the demo job). A contour's curve is not changed
    /// after it is made.
    #[serde(skip)]
    table: OnceLock<PieceTable>,
}

/// The pieces of a curve in order, their lengths and the total.
#[derive(Clone)]
struct PieceTable {
    pieces: Vec<(Piece, f64)>,
    length: f64,
}

impl PartialEq for Contour {
    fn eq(&self, other: &Self) -> bool {
        self.curve == other.curve && self.frame == other.frame
    }
}

impl std::fmt::Debug for Contour {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Contour")
            .field("curve", &self.curve)
            .field("frame", &self.frame)
            .finish()
    }
}

impl Contour {
    /// A contour in the plane z = 0.
    pub fn planar(curve: Curve) -> Self {
        Contour::new(curve, None)
    }
    /// A contour placed by `frame`.
    pub fn placed(curve: Curve, frame: Frame) -> Self {
        Contour::new(curve, Some(frame))
    }
    /// A contour in the plane z = 0 (`frame` = `None`) or placed by `frame`.
    pub fn new(curve: Curve, frame: Option<Frame>) -> Self {
        Contour {
            curve,
            frame,
            table: OnceLock::new(),
        }
    }

    #[inline]
    fn local(&self, p: &Point) -> Point {
        self.frame.as_ref().map_or(*p, |f| f.to_local(p))
    }
    #[inline]
    fn global(&self, q: &Point) -> Point {
        self.frame.as_ref().map_or(*q, |f| f.to_global(q))
    }
    fn table(&self) -> &PieceTable {
        self.table.get_or_init(|| {
            let pieces: Vec<(Piece, f64)> = self.curve.pieces().map(|p| (p, p.length())).collect();
            // Summed in the pieces' order (as the uncached sum was: the same value to the bit).
            let length = pieces.iter().map(|(_, l)| l).sum();
            PieceTable { pieces, length }
        })
    }

    /// The pieces of the curve, in order (local coordinates).
    #[inline]
    pub(crate) fn pieces(&self) -> impl Iterator<Item = Piece> + '_ {
        self.table().pieces.iter().map(|(p, _)| *p)
    }

    /// Length of the curve.
    pub fn length(&self) -> f64 {
        self.table().length
    }

    /// The point at parameter `k` (arc length / total length, taken modulo 1).
    pub fn point_at(&self, k: f64) -> Point {
        let (piece, s) = self.locate(k);
        self.global(&piece.at(s))
    }

    /// Unit tangent, in the direction of increasing `k`, at parameter `k`.
    pub fn tangent_at(&self, k: f64) -> Point {
        let (piece, s) = self.locate(k);
        let t = piece.tangent(s);
        self.frame.as_ref().map_or(t, |f| f.rotate(&t))
    }

    /// The parameter `k` in `[0, 1)` of the curve point closest to `p`.
    pub fn param_of(&self, p: &Point) -> f64 {
        let q = self.local(p);
        let (mut acc, mut best, mut best_d2) = (0.0, 0.0, f64::INFINITY);
        for (piece, l) in &self.table().pieces {
            let (s, c) = piece.closest(&q);
            let d2 = (q - c).norm_squared();
            if d2 < best_d2 {
                best_d2 = d2;
                best = acc + s;
            }
            acc += l;
        }
        if acc > 0.0 {
            (best / acc).rem_euclid(1.0)
        } else {
            0.0
        }
    }

    /// The piece holding parameter `k` and the arc length within it.
    fn locate(&self, k: f64) -> (Piece, f64) {
        let table = self.table();
        let mut s = k.rem_euclid(1.0) * table.length;
        let mut last = None;
        for &(piece, l) in &table.pieces {
            if s <= l {
                return (piece, s);
            }
            s -= l;
            last = Some((piece, l));
        }
        // Rounding past the end: the end of the last piece.
        last.expect("a curve has at least one piece")
    }

    /// The closest curve point to `p`, in local coordinates.
    fn closest_local(&self, q: &Point) -> Point {
        nearest(q, self.pieces().map(|piece| piece.closest(q).1))
    }
}

impl Region for Contour {
    fn kind(&self) -> &'static str {
        "contour"
    }
    fn dim(&self) -> usize {
        if self.frame.is_some() {
            3
        } else {
            2
        }
    }
    /// A point of the curve: its start (`k = 0`), since the centre of a closed curve is not on it.
    fn center(&self) -> Point {
        self.point_at(0.0)
    }
    fn bbox(&self) -> Aabb {
        let mut out: Option<Aabb> = None;
        let mut add = |p: Point, h: Point| {
            let b = Aabb::new(p - h, p + h);
            out = Some(out.map_or(b, |o| o.union(&b)));
        };
        for piece in self.pieces() {
            match piece {
                Piece::Seg(p, q) => {
                    add(self.global(&p), Point::zeros());
                    add(self.global(&q), Point::zeros());
                }
                // The box of the arc's full circle: exact for circles, stadiums and rounded rectangles, whose
                // corner circles together span the same box as the curve.
                Piece::Arc(a) => {
                    let (u, v) = match &self.frame {
                        Some(f) => (f.rotate(&a.u), f.rotate(&a.v)),
                        None => (a.u, a.v),
                    };
                    let h = Point::from_fn(|i, _| a.r * u[i].hypot(v[i]));
                    add(self.global(&a.c), h);
                }
            }
        }
        out.expect("a curve has at least one piece")
    }
    fn distance(&self, p: &Point) -> f64 {
        let q = self.local(p);
        (q - self.closest_local(&q)).norm()
    }
    fn closest_point(&self, p: &Point) -> Point {
        self.global(&self.closest_local(&self.local(p)))
    }
    /// Arc-length parametrisation of the curve ([`Contour::point_at`]).
    fn boundary_point(&self, t: f64) -> Option<Point> {
        Some(self.point_at(t))
    }
    fn constrict(&self, a: &Point, b: &Point, current: &Point, mu: f64) -> Point {
        let (la, lb) = (self.local(a), self.local(b));
        let mut best = Best::new(&self.local(current));
        for piece in self.pieces() {
            piece.offer_detour(&la, &lb, mu, &mut best);
        }
        keep_better(self, a, b, current, self.global(&best.p))
    }
    fn validate(&self) -> crate::Result<()> {
        self.curve.validate()?;
        if let Some(f) = &self.frame {
            f.validate("frame")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::frame::Rotation;
    use crate::geometry::{detour, feasibility_tolerance};
    use std::f64::consts::FRAC_PI_2;

    fn p(x: f64, y: f64, z: f64) -> Point {
        Point::new(x, y, z)
    }

    fn circle() -> Contour {
        Contour::planar(Curve::Circle {
            center: [1.0, 2.0],
            radius: 2.0,
        })
    }

    fn brute(c: &Contour, a: &Point, b: &Point) -> f64 {
        (0..100_000)
            .map(|k| detour(a, &c.point_at(k as f64 / 1e5), b))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_region_is_the_curve_not_the_area() {
        let c = circle();
        assert!(!c.contains(&p(1.0, 2.0, 0.0), 1e-9));
        assert!((c.distance(&p(1.0, 2.5, 0.0)) - 1.5).abs() < 1e-15);
        assert!(c.contains(&p(3.0, 2.0, 0.0), 1e-12));
        // Neighbours inside the circle: the best point is on the curve, not between them.
        let (a, b) = (p(1.5, 2.0, 0.0), p(1.5, 2.2, 0.0));
        let q = c.constrict(&a, &b, &c.center(), 1e-12);
        assert!(c.contains(&q, 1e-12));
        assert!(detour(&a, &q, &b) <= brute(&c, &a, &b) + 1e-12);
    }

    #[test]
    fn crossing_neighbours_pick_the_crossing_nearest_current() {
        let c = circle();
        let (a, b) = (p(-5.0, 2.0, 0.0), p(7.0, 2.0, 0.0));
        let q = c.constrict(&a, &b, &p(-1.0, 2.5, 0.0), 1e-12);
        assert!((q - p(-1.0, 2.0, 0.0)).norm() < 1e-9, "{q:?}");
        let sq = Contour::planar(Curve::Polyline {
            vertices: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]],
        });
        let q = sq.constrict(
            &p(1.0, 1.0, 0.0),
            &p(1.0, 5.0, 0.0),
            &p(0.0, 0.0, 0.0),
            1e-12,
        );
        assert!((q - p(1.0, 2.0, 0.0)).norm() < 1e-15, "{q:?}");
    }

    #[test]
    fn parametrisation_is_by_arc_length() {
        let sq = Contour::planar(Curve::Polyline {
            vertices: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]],
        });
        assert_eq!(sq.length(), 12.0);
        assert_eq!(sq.point_at(0.25), p(3.0, 0.0, 0.0));
        assert_eq!(sq.point_at(1.25), p(3.0, 0.0, 0.0));
        assert_eq!(sq.point_at(0.5), p(4.0, 2.0, 0.0));
        assert_eq!(sq.tangent_at(0.4), p(0.0, 1.0, 0.0));
        assert!((sq.param_of(&p(3.0, -1.0, 0.0)) - 0.25).abs() < 1e-15);
        assert!((sq.param_of(&p(-1.0, 0.1, 0.0)) - (1.0 - 0.1 / 12.0)).abs() < 1e-15);
        let c = circle();
        assert!((c.point_at(0.25) - p(1.0, 4.0, 0.0)).norm() < 1e-15);
        assert!((c.tangent_at(0.5) - p(0.0, -1.0, 0.0)).norm() < 1e-15);
        for k in [0.0, 0.1, 0.37, 0.8] {
            assert!((c.param_of(&c.point_at(k)) - k).abs() < 1e-12);
        }
        assert_eq!(c.center(), c.point_at(0.0));
    }

    #[test]
    fn tilted_contour_on_a_workpiece() {
        let f = Frame::new([0.0, 0.0, 1.0], Rotation::rpy(FRAC_PI_2, 0.0, 0.0));
        let c = Contour::placed(
            Curve::RoundedRectangle {
                center: [0.0, 0.0],
                width: 2.0,
                height: 1.0,
                corner_radius: 0.25,
                angle: 0.0,
            },
            f,
        );
        c.validate().unwrap();
        assert_eq!(c.dim(), 3);
        // The local y axis points along global z: the top side lies at z = 1.5.
        assert!((c.point_at(0.0) - p(1.0, 0.0, 1.0)).norm() < 1e-15);
        let bb = c.bbox();
        assert!(
            (bb.min - p(-1.0, 0.0, 0.5)).norm() < 1e-15
                && (bb.max - p(1.0, 0.0, 1.5)).norm() < 1e-15
        );
        let (a, b) = (p(-3.0, 2.0, 4.0), p(3.0, -1.0, 3.0));
        let q = c.constrict(&a, &b, &c.center(), 1e-12);
        assert!(c.contains(&q, feasibility_tolerance(&q)));
        assert!(detour(&a, &q, &b) <= brute(&c, &a, &b) + 1e-12);
        assert!((c.tangent_at(0.0) - p(0.0, 0.0, 1.0)).norm() < 1e-15);
    }

    #[test]
    fn stadium_and_sharp_rectangle_constrictions_match_sampling() {
        let shapes = [
            Curve::Stadium {
                center: [0.5, -1.0],
                length: 3.0,
                width: 1.0,
                angle: 0.4,
            },
            Curve::RoundedRectangle {
                center: [0.0, 0.0],
                width: 3.0,
                height: 2.0,
                corner_radius: 0.0,
                angle: -0.2,
            },
        ];
        for curve in shapes {
            let c = Contour::planar(curve);
            for (a, b) in [
                (p(4.0, 3.0, 0.0), p(-4.0, 2.0, 0.5)),
                (p(0.2, -0.9, 0.0), p(0.4, -1.1, 0.0)),
            ] {
                let q = c.constrict(&a, &b, &c.center(), 1e-12);
                assert!(c.contains(&q, 1e-12));
                assert!(detour(&a, &q, &b) <= brute(&c, &a, &b) + 1e-12);
            }
        }
    }

    #[test]
    fn serde_round_trip_and_unknown_fields() {
        let json = r#"{"curve":{"type":"circle","center":[0,0],"radius":1},"frame":{"origin":[0,0,1],"rotation":{"rpy":[0,0.5,0]}}}"#;
        let c: Contour = serde_json::from_str(json).unwrap();
        assert_eq!(c.dim(), 3);
        let back: Contour = serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
        assert_eq!(back, c);
        assert!(serde_json::from_str::<Contour>(
            r#"{"curve":{"type":"circle","center":[0,0],"radius":1,"r":2}}"#
        )
        .is_err());
        let c: Contour = serde_json::from_str(
            r#"{"curve":{"type":"rounded_rectangle","center":[0,0],"width":2,"height":1}}"#,
        )
        .unwrap();
        assert_eq!(c.dim(), 2);
        assert!((c.length() - 6.0).abs() < 1e-15);
    }

    #[test]
    fn invalid_frame_is_named() {
        let c = Contour::placed(
            Curve::Circle {
                center: [0.0, 0.0],
                radius: 1.0,
            },
            Frame::new([0.0, 0.0, f64::NAN], Rotation::identity()),
        );
        assert_eq!(
            c.validate().unwrap_err().to_string(),
            "frame.origin.z: NaN: must be a finite number"
        );
        let c = Contour::planar(Curve::Circle {
            center: [0.0, 0.0],
            radius: -1.0,
        });
        assert_eq!(
            c.validate().unwrap_err().to_string(),
            "curve.radius: -1: must be positive"
        );
    }
}
