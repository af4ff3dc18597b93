//! The closest point of a filled conic (a child of [`super`], so it sees [`Conic`]'s fields): Eberly's
//! reduction ("Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid") to the root of a
//! secular equation in the first quadrant, solved by Newton's method.

use super::super::minimise::segment_closest;
use super::{Conic, Point};

impl Conic {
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
                let sbar = secular_root(r0, z0, z1, g);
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
}

/// Root of `F(s) = (r0 z0 / (s + r0))^2 + (z1 / (s + 1))^2 - 1` (Eberly's secular equation; `r0 ≥ 1`,
/// `z0, z1 > 0`). `F` is convex and decreasing right of its poles, and `F ≥ 0` where either term is 1, so
/// Newton's method from the larger of those two points rises monotonically to the root (quadratically
/// near it: about 6 steps instead of the 60 of a bisection to full precision). The bracket
/// `[lo, hi]` with `F(lo) ≥ 0 ≥ F(hi)` is kept, and a step leaving it (rounding only) bisects it instead.
fn secular_root(r0: f64, z0: f64, z1: f64, g: f64) -> f64 {
    let n0 = r0 * z0;
    let mut lo = (z1 - 1.0).max(n0 - r0);
    let mut hi = if g < 0.0 {
        0.0
    } else {
        (n0 * n0 + z1 * z1).sqrt() - 1.0
    };
    let mut s = lo;
    for _ in 0..200 {
        let (q0, q1) = (n0 / (s + r0), z1 / (s + 1.0));
        let f = q0 * q0 + q1 * q1 - 1.0;
        if f > 0.0 {
            lo = s;
        } else if f < 0.0 {
            hi = s;
        } else {
            break;
        }
        let df = -2.0 * (q0 * q0 / (s + r0) + q1 * q1 / (s + 1.0));
        let mut next = s - f / df;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        let done = (next - s).abs() <= 1e-15 * (1.0 + s.abs());
        s = next;
        if done || next == lo || next == hi {
            break;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The old bisection (Eberly's), the reference of the Newton root.
    fn bisect_root(r0: f64, z0: f64, z1: f64) -> f64 {
        let n0 = r0 * z0;
        let (mut s0, mut s1) = (z1 - 1.0, (n0 * n0 + z1 * z1).sqrt() - 1.0);
        for _ in 0..2000 {
            let s = 0.5 * (s0 + s1);
            if s == s0 || s == s1 {
                break;
            }
            let (q0, q1) = (n0 / (s + r0), z1 / (s + 1.0));
            if q0 * q0 + q1 * q1 > 1.0 {
                s0 = s;
            } else {
                s1 = s;
            }
        }
        0.5 * (s0 + s1)
    }

    #[test]
    fn newton_root_equals_bisection_root() {
        let mut worst = 0.0f64;
        for i in 1..60 {
            for j in 1..60 {
                // Points outside the ellipse from just off its boundary to 10^4 semi-axes away, axes ratio
                // up to 10^3.
                let r0 = 1.0 + (i as f64).powi(2) * 0.3;
                let (z0, z1) = (1e-4 * (j as f64).powi(3), 1e-3 * (i * j) as f64);
                let g = z0 * z0 + z1 * z1 - 1.0;
                if g <= 0.0 {
                    continue;
                }
                let (a, b) = (secular_root(r0, z0, z1, g), bisect_root(r0, z0, z1));
                worst = worst.max((a - b).abs() / (1.0 + b.abs()));
            }
        }
        assert!(worst < 1e-13, "largest relative difference {worst}");
    }
}
