//! Filled ellipses in the plane z = 0 (the regions of Gentilini et al.'s TSPN instances).
//!
//! Point constriction (RBA step) is exact where geometry allows: when the segment between the two tour
//! neighbours crosses the ellipse every point of the chord is optimal, and the chord's midpoint is taken. Otherwise the optimum lies on the boundary, where `g(t) = |a - P(t)| + |P(t) - b|` is minimised
//! over the angle parameter `t` by bracketing the sign change of `g'(t)` and the Illinois variant of regula
//! falsi (a safeguarded bisection, as Section 4.4 of the dissertation suggests, converging superlinearly).
//! Neighbours off the plane are handled by reflecting one of them through the plane.
//!
//! A zero semi-axis (issue 16) makes the ellipse a segment along the other axis, two zero semi-axes (a
//! disk of radius 0) its centre: [`Conic`] then measures, projects and constricts on that segment (the
//! exact segment minimiser of [`super::minimise::segment_detour`]).

use super::minimise::{segment_closest, segment_detour, Best};
use super::{check_finite, check_nonnegative, detour, Aabb, Point, Region};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A filled ellipse `((u / a)^2 + (v / b)^2 <= 1)` in local axes rotated by `angle` about z.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ellipse {
    /// Centre (x, y).
    pub center: [f64; 2],
    /// Semi-axis along the local x axis.
    pub a: f64,
    /// Semi-axis along the local y axis.
    pub b: f64,
    /// Rotation of the local x axis from the global x axis, radians (0 = axis-aligned).
    #[serde(default)]
    pub angle: f64,
}

impl Ellipse {
    /// An axis-aligned ellipse.
    pub fn axis_aligned(cx: f64, cy: f64, a: f64, b: f64) -> Self {
        Ellipse {
            center: [cx, cy],
            a,
            b,
            angle: 0.0,
        }
    }
    /// A rotated ellipse; `angle` in radians.
    pub fn rotated(cx: f64, cy: f64, a: f64, b: f64, angle: f64) -> Self {
        Ellipse {
            center: [cx, cy],
            a,
            b,
            angle,
        }
    }
    pub(crate) fn conic(&self) -> Conic {
        Conic::new(self.center, self.a, self.b, self.angle)
    }
}

impl Region for Ellipse {
    fn kind(&self) -> &'static str {
        "ellipse"
    }
    fn dim(&self) -> usize {
        2
    }
    fn center(&self) -> Point {
        Point::new(self.center[0], self.center[1], 0.0)
    }
    fn bbox(&self) -> Aabb {
        let (c, s) = (self.angle.cos(), self.angle.sin());
        let hx = ((self.a * c).powi(2) + (self.b * s).powi(2)).sqrt();
        let hy = ((self.a * s).powi(2) + (self.b * c).powi(2)).sqrt();
        Aabb::new(
            Point::new(self.center[0] - hx, self.center[1] - hy, 0.0),
            Point::new(self.center[0] + hx, self.center[1] + hy, 0.0),
        )
    }
    fn distance(&self, p: &Point) -> f64 {
        (p - self.closest_point(p)).norm()
    }
    fn closest_point(&self, p: &Point) -> Point {
        self.conic().closest_point(p)
    }
    fn contains(&self, p: &Point, tol: f64) -> bool {
        self.conic().contains(p, tol)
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
        check_nonnegative("a", None, self.a)?;
        check_nonnegative("b", None, self.b)?;
        check_finite("angle", None, self.angle)
    }
}

/// The shared machinery of disks and ellipses: a filled conic in z = 0.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Conic {
    cx: f64,
    cy: f64,
    a: f64,
    b: f64,
    cos: f64,
    sin: f64,
}

impl Conic {
    #[inline]
    pub(crate) fn new(center: [f64; 2], a: f64, b: f64, angle: f64) -> Self {
        // Axis-aligned ellipses (all of Gentilini's) skip the two trigonometric calls: this runs once per
        // constriction, the inner loop of RBA and C3-Opt.
        let (sin, cos) = if angle == 0.0 {
            (0.0, 1.0)
        } else {
            angle.sin_cos()
        };
        Conic {
            cx: center[0],
            cy: center[1],
            a,
            b,
            cos,
            sin,
        }
    }

    /// Local (rotated, unscaled) coordinates of the projection of `p` onto the plane.
    #[inline]
    fn local(&self, p: &Point) -> (f64, f64) {
        let (dx, dy) = (p.x - self.cx, p.y - self.cy);
        (
            self.cos * dx + self.sin * dy,
            -self.sin * dx + self.cos * dy,
        )
    }

    #[inline]
    fn global(&self, u: f64, v: f64) -> Point {
        Point::new(
            self.cx + self.cos * u - self.sin * v,
            self.cy + self.sin * u + self.cos * v,
            0.0,
        )
    }

    /// Boundary point at angle parameter `t`.
    #[inline]
    pub(crate) fn at(&self, t: f64) -> Point {
        self.global(self.a * t.cos(), self.b * t.sin())
    }

    /// Scaled coordinates: the ellipse becomes the unit disk.
    #[inline]
    fn scaled(&self, p: &Point) -> (f64, f64) {
        let (u, v) = self.local(p);
        (u / self.a, v / self.b)
    }

    /// The end points of the segment a conic with a zero semi-axis degenerates to (equal for a point),
    /// `None` for a proper ellipse.
    #[inline]
    fn segment(&self) -> Option<(Point, Point)> {
        if self.a > 0.0 && self.b > 0.0 {
            return None;
        }
        let (u, v) = if self.a > 0.0 {
            (self.a, 0.0)
        } else {
            (0.0, self.b)
        };
        Some((self.global(-u, -v), self.global(u, v)))
    }

    pub(crate) fn contains(&self, p: &Point, tol: f64) -> bool {
        if p.z.abs() > tol {
            return false;
        }
        if let Some((p0, p1)) = self.segment() {
            return (p - segment_closest(p, &p0, &p1).1).norm() <= tol;
        }
        let (s, t) = self.scaled(p);
        let r2 = s * s + t * t;
        if r2 <= 1.0 {
            return true;
        }
        // Outside the implicit form: measure the true distance (only near the boundary).
        let p2 = Point::new(p.x, p.y, 0.0);
        let q = self.closest_point(&p2);
        ((p2 - q).norm_squared() + p.z * p.z).sqrt() <= tol
    }

    /// Closest point in the filled ellipse (Eberly's robust bisection on the Lagrange multiplier).
    pub(crate) fn closest_point(&self, p: &Point) -> Point {
        if let Some((p0, p1)) = self.segment() {
            return segment_closest(&Point::new(p.x, p.y, 0.0), &p0, &p1).1;
        }
        let (u, v) = self.local(p);
        if (u / self.a).powi(2) + (v / self.b).powi(2) <= 1.0 {
            return Point::new(p.x, p.y, 0.0);
        }
        // Solve in the first quadrant, with e0 >= e1.
        let (swap, e0, e1, y0, y1) = if self.a >= self.b {
            (false, self.a, self.b, u.abs(), v.abs())
        } else {
            (true, self.b, self.a, v.abs(), u.abs())
        };
        let (x0, x1) = if y1 > 0.0 {
            if y0 > 0.0 {
                let z0 = y0 / e0;
                let z1 = y1 / e1;
                let g = z0 * z0 + z1 * z1 - 1.0;
                let r0 = (e0 / e1).powi(2);
                let sbar = bisect_root(r0, z0, z1, g);
                (r0 * y0 / (sbar + r0), y1 / (sbar + 1.0))
            } else {
                (0.0, e1)
            }
        } else {
            let numer0 = e0 * y0;
            let denom0 = e0 * e0 - e1 * e1;
            if numer0 < denom0 {
                let xde0 = numer0 / denom0;
                (e0 * xde0, e1 * (1.0 - xde0 * xde0).max(0.0).sqrt())
            } else {
                (e0, 0.0)
            }
        };
        let (mut lu, mut lv) = if swap { (x1, x0) } else { (x0, x1) };
        lu = lu.copysign(u);
        lv = lv.copysign(v);
        self.global(lu, lv)
    }

    /// Point constriction: see the module documentation.
    pub(crate) fn constrict(&self, a: &Point, b: &Point, current: &Point, mu: f64) -> Point {
        if let Some((p0, p1)) = self.segment() {
            let mut best = Best::new(current);
            segment_detour(a, b, &p0, &p1, &mut best);
            return best.p;
        }
        // Reflect b through the plane when both neighbours lie on the same side of it.
        let b_ref = if a.z * b.z > 0.0 {
            Point::new(b.x, b.y, -b.z)
        } else {
            *b
        };
        let dz = a.z - b_ref.z;
        let on_plane =
            a.z.abs() <= 1e-12 * (1.0 + a.amax()) && b_ref.z.abs() <= 1e-12 * (1.0 + b_ref.amax());
        let near; // a point of the plane on the neighbours' line, giving the near side of the boundary
        if on_plane {
            let (sa, ta) = self.scaled(a);
            let (sb, tb) = self.scaled(b);
            let (ds, dt) = (sb - sa, tb - ta);
            let aa = ds * ds + dt * dt;
            let bb = 2.0 * (sa * ds + ta * dt);
            let cc = sa * sa + ta * ta - 1.0;
            if aa <= 1e-300 {
                if cc <= 0.0 {
                    return Point::new(a.x, a.y, 0.0);
                }
                near = *a;
            } else {
                let disc = bb * bb - 4.0 * aa * cc;
                if disc >= 0.0 {
                    let sq = disc.sqrt();
                    let s0 = ((-bb - sq) / (2.0 * aa)).max(0.0);
                    let s1 = ((-bb + sq) / (2.0 * aa)).min(1.0);
                    if s0 <= s1 {
                        let d = b - a;
                        // The segment crosses the region: every chord point is optimal. The chord's
                        // midpoint is taken. (Taking the chord point nearest the current point lets the
                        // coordinate descent of RBA stall where regions overlap: on tspn2DE7_1, RBA on the
                        // optimal order then ended 2.5 % above the optimum.)
                        let s = 0.5 * (s0 + s1);
                        let p = a + d * s;
                        return Point::new(p.x, p.y, 0.0);
                    }
                }
                let s = (-(sa * ds + ta * dt) / aa).clamp(0.0, 1.0);
                near = a + (b - a) * s;
            }
        } else {
            // The line a -> b_ref crosses the plane at one point q (or a lies on the plane).
            let s = if dz.abs() > 0.0 { a.z / dz } else { 0.0 };
            let q = a + (b_ref - a) * s;
            let q = Point::new(q.x, q.y, 0.0);
            let (sq, tq) = self.scaled(&q);
            if sq * sq + tq * tq <= 1.0 {
                return q;
            }
            near = q;
        }
        self.constrict_boundary(a, b, current, &near, !on_plane, mu)
    }

    /// Minimise `g(t)` over the boundary, starting from the better of the current point's parameter and the
    /// near-side direction.
    ///
    /// With neighbours off the plane the detour can have two local minima on the boundary: then a coarse
    /// sample of the boundary (`multimodal`) supplies a third start, and the best start is descended.
    fn constrict_boundary(
        &self,
        a: &Point,
        b: &Point,
        current: &Point,
        near: &Point,
        multimodal: bool,
        mu: f64,
    ) -> Point {
        let param = |p: &Point| {
            let (s, t) = self.scaled(p);
            if s * s + t * t < 1e-24 {
                None
            } else {
                Some(t.atan2(s))
            }
        };
        let g = |t: f64| detour(a, &self.at(t), b);
        let t_near = param(near).unwrap_or(0.0);
        let mut t0 = t_near;
        let mut g0 = g(t_near);
        if let Some(tc) = param(current) {
            let gc = g(tc);
            if gc < g0 {
                t0 = tc;
                g0 = gc;
            }
        }
        if multimodal {
            const SAMPLES: usize = 24;
            for k in 0..SAMPLES {
                let t = 2.0 * PI * k as f64 / SAMPLES as f64;
                let gt = g(t);
                if gt < g0 {
                    t0 = t;
                    g0 = gt;
                }
            }
        }
        let tol = (mu / self.a.max(self.b)).max(1e-15);
        let p = self.descend(a, b, t0, tol);
        self.best_of(p, current, a, b)
    }

    /// `g'(t)`, `g''(t)` of the detour `g(t) = |p(t) − a| + |p(t) − b|` and the boundary point `p(t)`, from
    /// one `sin_cos`: with `p' = R(−a sin t, b cos t)` and `p'' = −(p − centre)`, each term `n = |p − q|`
    /// has `n' = p'·u / n` and `n'' = (p''·u + |p'|²) / n − n'² / n` (`u = p − q`).
    #[inline]
    fn detour_derivatives(&self, a: &Point, b: &Point, t: f64) -> (f64, f64, Point) {
        let (sn, cs) = t.sin_cos();
        let (lu, lv) = (self.a * cs, self.b * sn);
        let p = self.global(lu, lv);
        let (du, dv) = (-self.a * sn, self.b * cs);
        let (tx, ty) = (self.cos * du - self.sin * dv, self.sin * du + self.cos * dv);
        let (px, py) = (-(p.x - self.cx), -(p.y - self.cy));
        let speed2 = tx * tx + ty * ty;
        let (mut d1, mut d2) = (0.0, 0.0);
        for q in [a, b] {
            let u = p - q;
            let n = u.norm().max(1e-300);
            let n1 = (tx * u.x + ty * u.y) / n;
            d1 += n1;
            d2 += (px * u.x + py * u.y + speed2) / n - n1 * n1 / n;
        }
        (d1, d2, p)
    }

    /// The boundary point of the local minimum of the detour reached downhill from `t0`, to `tol` in the
    /// angle parameter: Newton steps on `g'` (at most 0.5 rad each; a fixed 0.05 rad step downhill where
    /// `g'' ≤ 0`), bisection inside the bracket once `g'` has changed sign.
    fn descend(&self, a: &Point, b: &Point, t0: f64, tol: f64) -> Point {
        let (mut t, (mut f, mut h, mut p)) = (t0, self.detour_derivatives(a, b, t0));
        // `bracket`: (t, g'(t)) on each side of the root, once g' has changed sign.
        let mut bracket: Option<[(f64, f64); 2]> = None;
        let mut walked = 0.0;
        for _ in 0..200 {
            if f == 0.0 {
                break;
            }
            let step = if h > 0.0 { -f / h } else { -f.signum() * 0.05 };
            let mut tn = t + step.clamp(-0.5, 0.5);
            if let Some([(ta, _), (tb, _)]) = bracket {
                let (lo, hi) = (ta.min(tb), ta.max(tb));
                if !(lo < tn && tn < hi) {
                    tn = 0.5 * (ta + tb);
                }
            }
            let (fn_, hn, pn) = self.detour_derivatives(a, b, tn);
            bracket = match bracket {
                None if fn_ * f < 0.0 => Some([(t, f), (tn, fn_)]),
                Some([ea, eb]) => Some(if fn_ * ea.1 > 0.0 {
                    [(tn, fn_), eb]
                } else {
                    [ea, (tn, fn_)]
                }),
                none => none,
            };
            walked += (tn - t).abs();
            let converged = (tn - t).abs() <= tol
                || bracket.is_some_and(|[(ta, _), (tb, _)]| (ta - tb).abs() <= tol);
            (t, f, h, p) = (tn, fn_, hn, pn);
            if converged || (bracket.is_none() && walked > 2.0 * PI) {
                break;
            }
        }
        p
    }

    /// The better of a boundary point and the current point (when the current point is in the region).
    fn best_of(&self, p: Point, current: &Point, a: &Point, b: &Point) -> Point {
        let (s, t) = self.scaled(current);
        if current.z == 0.0 && s * s + t * t <= 1.0 && detour(a, current, b) < detour(a, &p, b) {
            *current
        } else {
            p
        }
    }
}

/// Root of `F(s) = (r0 z0 / (s + r0))^2 + (z1 / (s + 1))^2 - 1` by bisection (Eberly, "Distance from a
/// point to an ellipse").
fn bisect_root(r0: f64, z0: f64, z1: f64, g: f64) -> f64 {
    let n0 = r0 * z0;
    let mut s0 = z1 - 1.0;
    let mut s1 = if g < 0.0 {
        0.0
    } else {
        (n0 * n0 + z1 * z1).sqrt() - 1.0
    };
    let mut s = 0.0;
    for _ in 0..1100 {
        s = 0.5 * (s0 + s1);
        if s == s0 || s == s1 {
            break;
        }
        let ratio0 = n0 / (s + r0);
        let ratio1 = z1 / (s + 1.0);
        let gs = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
        if gs > 0.0 {
            s0 = s;
        } else if gs < 0.0 {
            s1 = s;
        } else {
            break;
        }
    }
    s
}

#[cfg(test)]
#[path = "ellipse_tests.rs"]
mod tests;
