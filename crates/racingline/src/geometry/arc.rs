//! Circular arcs in 3-D: the curved pieces of closed contours and the great circle on which a sphere's
//! point constriction lies.
//!
//! The detour `g(t) = |a - P(t)| + |P(t) - b|` is minimised over the angle `t` by a 1-D search. Each
//! distance alone has the form `sqrt(A - B cos(t - phi))`: it is extremal at `phi` (the direction of the
//! point's projection onto the circle's plane) and `phi + pi`, convex for `cos(t - phi) > c*` with
//! `c* = B / (A + sqrt(A^2 - B^2))` and concave elsewhere. The arc is cut at a grid of at most 90°, at
//! both distances' extrema and at their inflection angles `phi ± acos(c*)`, so that on each piece each
//! distance is monotone and of one convexity. Where both rise (or both fall) `g` is monotone; where both
//! are convex (or both concave) `g'` is monotone (or `g` concave); either way the signs of `g'` at the ends
//! decide whether the piece holds a minimum. Only a piece where the two distances differ in both respects
//! is cut in four. Every sign change of `g'` from − to + is refined by
//! safeguarded regula falsi to the accuracy `mu`, and the best of the refined points and the cut points
//! wins.

use super::minimise::{refine_sign_change, Best};
use super::{detour, Point};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The arc `c + r (cos t u + sin t v)`, `t` in `[t0, t0 + sweep]` (`u`, `v` orthonormal, `sweep` ≥ 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Arc {
    pub c: Point,
    pub u: Point,
    pub v: Point,
    pub r: f64,
    pub t0: f64,
    pub sweep: f64,
}

/// Upper bound on the number of cut points (a grid of 4 pieces, and per neighbour two extrema and two
/// inflection angles).
const MAX_CUTS: usize = 13;

/// Pieces a mixed-convexity piece is cut into.
const MIXED_SPLIT: usize = 4;

/// One distance `|q - P(t)| = sqrt(A - B cos(t - phi))` seen from the arc.
#[derive(Debug, Clone, Copy)]
struct Term {
    phi: f64,
    /// `c*`: the distance is convex where `cos(t - phi) > c*`.
    cstar: f64,
}

impl Arc {
    /// The point at angle `t`.
    #[inline]
    pub(crate) fn at_angle(&self, t: f64) -> Point {
        let (s, c) = t.sin_cos();
        self.c + (self.u * c + self.v * s) * self.r
    }

    /// Arc length.
    #[inline]
    pub(crate) fn length(&self) -> f64 {
        self.r * self.sweep
    }

    /// The point at arc length `s` from the start.
    pub(crate) fn at(&self, s: f64) -> Point {
        if self.r > 0.0 {
            self.at_angle(self.t0 + s / self.r)
        } else {
            self.c
        }
    }

    /// Unit tangent (direction of increasing `t`) at arc length `s`.
    pub(crate) fn tangent(&self, s: f64) -> Point {
        let t = if self.r > 0.0 {
            self.t0 + s / self.r
        } else {
            self.t0
        };
        let (sn, cs) = t.sin_cos();
        self.v * cs - self.u * sn
    }

    /// The angle of the arc equal to `phi` modulo 2π, if any.
    #[inline]
    fn angle_in(&self, phi: f64) -> Option<f64> {
        let t = self.t0 + (phi - self.t0).rem_euclid(TAU);
        (t <= self.t0 + self.sweep).then_some(t)
    }

    /// Polar angle of the projection of `p` onto the circle's plane (`None` on the axis).
    #[inline]
    fn polar(&self, p: &Point) -> Option<f64> {
        let w = p - self.c;
        let (x, y) = (w.dot(&self.u), w.dot(&self.v));
        (x * x + y * y > (1e-12 * self.r).powi(2)).then(|| y.atan2(x))
    }

    /// The closest point of the arc to `p` and its arc length from the start.
    pub(crate) fn closest(&self, p: &Point) -> (f64, Point) {
        let t = match self.polar(p).and_then(|phi| self.angle_in(phi)) {
            Some(t) => t,
            None => {
                let (p0, p1) = (self.at_angle(self.t0), self.at_angle(self.t0 + self.sweep));
                if (p - p0).norm_squared() <= (p - p1).norm_squared() {
                    self.t0
                } else {
                    self.t0 + self.sweep
                }
            }
        };
        ((t - self.t0) * self.r, self.at_angle(t))
    }

    /// Point, detour and its derivative in `t` at angle `t`.
    #[inline]
    fn eval(&self, a: &Point, b: &Point, t: f64) -> (Point, f64, f64) {
        let (s, c) = t.sin_cos();
        let dir = self.u * c + self.v * s;
        let p = self.c + dir * self.r;
        let tan = self.v * c - self.u * s;
        let (ua, ub) = (p - a, p - b);
        let (na, nb) = (ua.norm(), ub.norm());
        let ga = if na > 0.0 { tan.dot(&ua) / na } else { 0.0 };
        let gb = if nb > 0.0 { tan.dot(&ub) / nb } else { 0.0 };
        (p, na + nb, self.r * (ga + gb))
    }

    /// The distance term of `q`, `None` when `q` lies on the circle's axis (the distance is then constant).
    #[inline]
    fn term(&self, q: &Point) -> Option<Term> {
        let w = q - self.c;
        let (x, y) = (w.dot(&self.u), w.dot(&self.v));
        let rho2 = x * x + y * y;
        if rho2 <= (1e-12 * self.r).powi(2) {
            return None;
        }
        let rho = rho2.sqrt();
        let big_a = w.norm_squared() + self.r * self.r;
        let big_b = 2.0 * rho * self.r;
        let cstar = big_b / (big_a + ((big_a - big_b) * (big_a + big_b)).max(0.0).sqrt());
        Some(Term {
            phi: y.atan2(x),
            cstar,
        })
    }

    /// Offers the minimiser of the detour over the arc (to accuracy `mu` in placement) to `best`.
    pub(crate) fn offer_detour(&self, a: &Point, b: &Point, mu: f64, best: &mut Best) {
        if self.r <= 0.0 || self.sweep <= 0.0 {
            let p = self.at_angle(self.t0);
            best.offer(p, detour(a, &p, b));
            return;
        }
        let mut cuts = [0.0; MAX_CUTS];
        let k = ((self.sweep / FRAC_PI_2).ceil() as usize).clamp(1, 4);
        for (i, c) in cuts.iter_mut().enumerate().take(k + 1) {
            *c = self.t0 + self.sweep * (i as f64 / k as f64);
        }
        let mut n = k + 1;
        let terms = [self.term(a), self.term(b)];
        for term in terms.iter().flatten() {
            let w = term.cstar.clamp(-1.0, 1.0).acos();
            for cand in [term.phi, term.phi + PI, term.phi + w, term.phi - w] {
                if let Some(t) = self.angle_in(cand) {
                    cuts[n] = t;
                    n += 1;
                }
            }
        }
        let cuts = &mut cuts[..n];
        cuts.sort_unstable_by(f64::total_cmp);
        // Whether a piece needs extra cuts: distances of opposite monotonicity and opposite convexity.
        let mixed = |t: f64| match terms {
            [Some(p), Some(q)] => {
                let ((sp, cp), (sq, cq)) = ((t - p.phi).sin_cos(), (t - q.phi).sin_cos());
                (sp > 0.0) != (sq > 0.0) && (cp > p.cstar) != (cq > q.cstar)
            }
            _ => false,
        };
        let tol = (mu / self.r).max(1e-15 * (1.0 + self.t0.abs() + self.sweep));
        let (p, f, mut dprev) = self.eval(a, b, cuts[0]);
        best.offer(p, f);
        let mut tprev = cuts[0];
        for &t in cuts[1..].iter() {
            if t <= tprev {
                continue;
            }
            let mid = 0.5 * (tprev + t);
            let parts = if mixed(mid) { MIXED_SPLIT } else { 1 };
            for j in 1..=parts {
                let s = if j == parts {
                    t
                } else {
                    tprev + (t - tprev) * (j as f64 / parts as f64)
                };
                let lo = tprev + (t - tprev) * ((j - 1) as f64 / parts as f64);
                let (p, f, d) = self.eval(a, b, s);
                best.offer(p, f);
                if dprev < 0.0 && d > 0.0 {
                    let (lo, hi) =
                        refine_sign_change(|t| self.eval(a, b, t).2, lo, dprev, s, d, tol);
                    for x in [lo, hi] {
                        let (p, f, _) = self.eval(a, b, x);
                        best.offer(p, f);
                    }
                }
                dprev = d;
            }
            tprev = t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(r: f64) -> Arc {
        Arc {
            c: Point::zeros(),
            u: Point::x(),
            v: Point::y(),
            r,
            t0: 0.0,
            sweep: TAU,
        }
    }

    fn brute(arc: &Arc, a: &Point, b: &Point) -> f64 {
        (0..=200_000)
            .map(|k| detour(a, &arc.at_angle(arc.t0 + arc.sweep * k as f64 / 2e5), b))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn full_circle_constriction_matches_sampling() {
        let arc = circle(2.0);
        let cases = [
            (Point::new(5.0, 1.0, 0.0), Point::new(-1.0, 6.0, 0.0)),
            (Point::new(0.3, 0.2, 0.0), Point::new(-0.5, 0.1, 0.0)),
            (Point::new(2.01, 0.0, 0.0), Point::new(0.0, 2.5, 1.0)),
            (Point::new(1.0, 1.0, 3.0), Point::new(1.0, 1.0, 3.0)),
        ];
        for (a, b) in cases {
            let mut best = Best::new(&Point::zeros());
            arc.offer_detour(&a, &b, 1e-12, &mut best);
            let f = brute(&arc, &a, &b);
            assert!(best.f <= f + 1e-12, "{} vs {f}", best.f);
            assert!(((best.p - arc.c).norm() - 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn crossing_segment_gives_the_crossing_nearest_current() {
        let arc = circle(1.0);
        let (a, b) = (Point::new(-3.0, 0.0, 0.0), Point::new(3.0, 0.0, 0.0));
        let mut best = Best::new(&Point::new(0.9, 0.1, 0.0));
        arc.offer_detour(&a, &b, 1e-12, &mut best);
        assert!(
            (best.p - Point::new(1.0, 0.0, 0.0)).norm() < 1e-9,
            "{:?}",
            best.p
        );
    }

    #[test]
    fn quarter_arc_endpoint_and_closest_point() {
        let arc = Arc {
            c: Point::zeros(),
            u: Point::x(),
            v: Point::y(),
            r: 1.0,
            t0: 0.0,
            sweep: PI / 2.0,
        };
        let (a, b) = (Point::new(-3.0, -1.0, 0.0), Point::new(-3.0, -2.0, 0.0));
        let mut best = Best::new(&Point::zeros());
        arc.offer_detour(&a, &b, 1e-12, &mut best);
        assert!(best.f <= brute(&arc, &a, &b) + 1e-12);
        let (s, q) = arc.closest(&Point::new(-1.0, -5.0, 0.0));
        assert_eq!(s, 0.0);
        assert!((q - Point::x()).norm() < 1e-15);
        let (s, q) = arc.closest(&Point::new(3.0, 3.0, 1.0));
        assert!((s - PI / 4.0).abs() < 1e-15 && (q.norm() - 1.0).abs() < 1e-15);
        assert!((arc.tangent(PI / 2.0) + Point::x()).norm() < 1e-15);
    }
}
