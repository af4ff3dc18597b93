//! Building blocks of the point constrictions (the RBA step, Algorithm 4.2 line 4): exact minimisers of
//! the detour `|a - p| + |p - b|` on a segment and on a plane, the chord of a convex region, and a
//! best-point accumulator that breaks ties towards the current point.
//!
//! The detour is convex in `p`. On a segment it is minimised in closed form: rotating `b` about the
//! segment's line into the half-plane opposite `a` keeps both distances, and the straight line between
//! the two then crosses the line at the optimum (the reflection trick of Pan et al.'s RBA), clamped to the
//! segment because a convex function of one variable has its constrained minimum at the clamp.
//!
//! Ties: on a chord (a continuum of optimal points) the midpoint is taken, as DEVELOPERS.md requires of
//! every region kind; among isolated optimal points (two crossings of a contour) the one nearest the
//! current point.

use super::{detour, feasibility_tolerance, Point, Region};

/// The best candidate seen so far: the lowest detour; among values equal to within a relative `1e-13`,
/// the candidate nearest `current`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Best {
    /// Best point so far (`current` until something is offered).
    pub p: Point,
    /// Its detour (`+inf` until something is offered).
    pub f: f64,
    d2: f64,
    cur: Point,
}

impl Best {
    #[inline]
    pub(crate) fn new(current: &Point) -> Self {
        Best {
            p: *current,
            f: f64::INFINITY,
            d2: f64::INFINITY,
            cur: *current,
        }
    }

    /// Offers `p` with detour `f`.
    #[inline]
    pub(crate) fn offer(&mut self, p: Point, f: f64) {
        let tie = 1e-13 * self.f;
        if f < self.f - tie {
            *self = Best {
                p,
                f,
                d2: (p - self.cur).norm_squared(),
                cur: self.cur,
            };
        } else if f <= self.f + tie {
            let d2 = (p - self.cur).norm_squared();
            if d2 < self.d2 {
                *self = Best {
                    p,
                    f,
                    d2,
                    cur: self.cur,
                };
            }
        }
    }
}

/// Offers the exact minimiser of the detour over the segment `p0`-`p1` (3-D, any neighbours) to `best`.
#[inline]
pub(crate) fn segment_detour(a: &Point, b: &Point, p0: &Point, p1: &Point, best: &mut Best) {
    let e = p1 - p0;
    let l2 = e.norm_squared();
    if l2 == 0.0 {
        best.offer(*p0, detour(a, p0, b));
        return;
    }
    let l = l2.sqrt();
    let eh = e / l;
    let (wa, wb) = (a - p0, b - p0);
    let (sa, sb) = (wa.dot(&eh), wb.dot(&eh));
    let ra = (wa - eh * sa).norm();
    let rb = (wb - eh * sb).norm();
    let s = if ra + rb > 0.0 {
        sa + (sb - sa) * (ra / (ra + rb))
    } else {
        // Both neighbours on the line: every point of the segment between them is optimal; take the
        // midpoint of its overlap with this segment (the nearer end when they do not overlap).
        0.5 * (sa.min(sb).clamp(0.0, l) + sa.max(sb).clamp(0.0, l))
    };
    let p = if s <= 0.0 {
        *p0
    } else if s >= l {
        *p1
    } else {
        p0 + eh * s
    };
    best.offer(p, detour(a, &p, b));
}

/// The point of the segment `v`-`w` closest to `p`, and its fraction along the segment.
#[inline]
pub(crate) fn segment_closest(p: &Point, v: &Point, w: &Point) -> (f64, Point) {
    let e = w - v;
    let l2 = e.norm_squared();
    let s = if l2 > 0.0 {
        ((p - v).dot(&e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (s, v + e * s)
}

/// The candidate nearest `p` (`p` itself when there is none).
#[inline]
pub(crate) fn nearest(p: &Point, candidates: impl Iterator<Item = Point>) -> Point {
    candidates
        .map(|c| ((p - c).norm_squared(), c))
        .fold((f64::INFINITY, *p), |m, x| if x.0 < m.0 { x } else { m })
        .1
}

/// The midpoint of the chord `a + s (b - a)`, `s` in `[s0, s1]`: the choice among its equally optimal
/// points (DEVELOPERS.md, "Point constriction: ties": the chord point nearest the current point lets RBA's
/// coordinate descent stall where regions overlap).
#[inline]
pub(crate) fn chord_midpoint(a: &Point, b: &Point, s0: f64, s1: f64) -> Point {
    a + (b - a) * (0.5 * (s0 + s1))
}

/// The part `[s0, s1]` of the segment `sa + s (sb - sa)`, `s` in `[0, 1]`, inside the unit ball (`None`
/// when the segment misses it). Spheres and ellipsoids call it in coordinates scaled to the unit ball.
#[inline]
pub(crate) fn unit_ball_chord(sa: &Point, sb: &Point) -> Option<(f64, f64)> {
    let d = sb - sa;
    let aa = d.norm_squared();
    let cc = sa.norm_squared() - 1.0;
    if aa <= 1e-300 {
        return (cc <= 0.0).then_some((0.0, 1.0));
    }
    let bb = sa.dot(&d);
    let disc = bb * bb - aa * cc;
    if disc < 0.0 {
        return None;
    }
    let sq = disc.sqrt();
    let s0 = ((-bb - sq) / aa).max(0.0);
    let s1 = ((-bb + sq) / aa).min(1.0);
    (s0 <= s1).then_some((s0, s1))
}

/// The minimiser over the plane `x[axis] = level` of the detour: where the line from `a` to `b` crosses the
/// plane, `b` first reflected through it when both lie on the same side. `None` when both lie on the plane
/// (the minimisers are then the whole segment, a case the callers treat as a chord).
#[inline]
pub(crate) fn plane_meet(a: &Point, b: &Point, axis: usize, level: f64) -> Option<Point> {
    let da = a[axis] - level;
    let db = b[axis] - level;
    if da == 0.0 && db == 0.0 {
        return None;
    }
    let db = if da * db > 0.0 { -db } else { db };
    let s = da / (da - db);
    let mut q = a + (b - a) * s;
    q[axis] = level;
    Some(q)
}

/// Whether both neighbours lie in the plane z = 0 up to rounding (planar 2-D regions switch to 2-D
/// clipping then, as the reflection would divide by almost zero).
#[inline]
pub(crate) fn both_on_plane(a: &Point, b: &Point) -> bool {
    let tol = 1e-12 * (1.0 + a.amax().max(b.amax()));
    a.z.abs() <= tol && b.z.abs() <= tol
}

/// `p`, unless `current` is feasible and strictly better: constriction never returns a point worse than
/// the current one.
#[inline]
pub(crate) fn keep_better<R: Region + ?Sized>(
    region: &R,
    a: &Point,
    b: &Point,
    current: &Point,
    p: Point,
) -> Point {
    if detour(a, current, b) < detour(a, &p, b)
        && region.contains(current, feasibility_tolerance(current))
    {
        *current
    } else {
        p
    }
}

/// The sign change of `df` in `[lo, hi]` (`df(lo) < 0 < df(hi)`), to a bracket of width `tol`: the Illinois
/// variant of regula falsi, with a bisection whenever three steps in a row failed to halve the bracket (so
/// it converges also at a kink). Stops early once a step moves the estimate by less than `tol / 2` and the
/// bracket is small. Returns the final bracket.
pub(crate) fn refine_sign_change(
    df: impl Fn(f64) -> f64,
    mut lo: f64,
    mut flo: f64,
    mut hi: f64,
    mut fhi: f64,
    tol: f64,
) -> (f64, f64) {
    let mut side = 0i8;
    let mut slow = 0u8;
    let mut last_halving = hi - lo;
    let mut prev_t = f64::NAN;
    for _ in 0..200 {
        let width = hi - lo;
        if width <= tol {
            break;
        }
        let mut t = lo - flo * width / (fhi - flo);
        if slow >= 3 || !(t > lo && t < hi) {
            t = 0.5 * (lo + hi);
            slow = 0;
        }
        let ft = df(t);
        if ft == 0.0 {
            return (t, t);
        }
        if ft < 0.0 {
            lo = t;
            flo = ft;
            if side < 0 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            hi = t;
            fhi = ft;
            if side > 0 {
                flo *= 0.5;
            }
            side = 1;
        }
        if hi - lo <= 0.5 * last_halving {
            last_halving = hi - lo;
            slow = 0;
        } else {
            slow += 1;
        }
        if (t - prev_t).abs() < 0.5 * tol {
            return (t, t);
        }
        prev_t = t;
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_segment(a: &Point, b: &Point, p0: &Point, p1: &Point) -> f64 {
        (0..=100_000)
            .map(|k| detour(a, &(p0 + (p1 - p0) * (k as f64 / 1e5)), b))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn segment_minimum_is_exact_in_3d() {
        let cases = [
            (Point::new(-1.0, 2.0, 3.0), Point::new(4.0, 1.0, -2.0)),
            (Point::new(5.0, 5.0, 0.0), Point::new(6.0, -1.0, 0.5)),
            (Point::new(-3.0, 0.5, 0.0), Point::new(-2.0, 0.7, 0.0)),
        ];
        let (p0, p1) = (Point::new(0.0, 0.0, 0.0), Point::new(2.0, 1.0, 0.5));
        for (a, b) in cases {
            let mut best = Best::new(&p0);
            segment_detour(&a, &b, &p0, &p1, &mut best);
            let brute = brute_segment(&a, &b, &p0, &p1);
            assert!(
                best.f <= brute + 1e-12 && best.f >= brute - 1e-6,
                "{} vs {brute}",
                best.f
            );
            assert!((detour(&a, &best.p, &b) - best.f).abs() < 1e-12);
        }
    }

    #[test]
    fn collinear_neighbours_take_the_middle_of_the_overlap() {
        let (p0, p1) = (Point::new(0.0, 0.0, 0.0), Point::new(10.0, 0.0, 0.0));
        let mut best = Best::new(&Point::new(5.0, 3.0, 0.0));
        segment_detour(
            &Point::new(2.0, 0.0, 0.0),
            &Point::new(6.0, 0.0, 0.0),
            &p0,
            &p1,
            &mut best,
        );
        assert_eq!((best.p, best.f), (Point::new(4.0, 0.0, 0.0), 4.0));
        let mut best = Best::new(&p0);
        segment_detour(
            &Point::new(8.0, 0.0, 0.0),
            &Point::new(14.0, 0.0, 0.0),
            &p0,
            &p1,
            &mut best,
        );
        assert_eq!((best.p, best.f), (Point::new(9.0, 0.0, 0.0), 6.0));
        let mut best = Best::new(&p0);
        segment_detour(
            &Point::new(12.0, 0.0, 0.0),
            &Point::new(14.0, 0.0, 0.0),
            &p0,
            &p1,
            &mut best,
        );
        assert_eq!(best.p, p1);
    }

    #[test]
    fn ties_go_to_the_point_nearest_current() {
        let mut best = Best::new(&Point::new(1.0, 0.0, 0.0));
        best.offer(Point::new(-1.0, 0.0, 0.0), 2.0);
        best.offer(Point::new(0.9, 0.0, 0.0), 2.0);
        best.offer(Point::new(0.0, 0.0, 0.0), 2.5);
        assert_eq!(best.p, Point::new(0.9, 0.0, 0.0));
        best.offer(Point::new(5.0, 0.0, 0.0), 1.0);
        assert_eq!((best.p.x, best.f), (5.0, 1.0));
    }

    #[test]
    fn plane_meet_reflects_same_side_neighbours() {
        let q = plane_meet(
            &Point::new(0.0, 0.0, 1.0),
            &Point::new(4.0, 0.0, 3.0),
            2,
            0.0,
        )
        .unwrap();
        assert!((q - Point::new(1.0, 0.0, 0.0)).norm() < 1e-15);
        let q = plane_meet(
            &Point::new(0.0, 2.0, 0.0),
            &Point::new(0.0, -2.0, 4.0),
            1,
            1.0,
        )
        .unwrap();
        assert!((q - Point::new(0.0, 1.0, 1.0)).norm() < 1e-15);
        assert!(plane_meet(
            &Point::new(0.0, 0.0, 0.0),
            &Point::new(1.0, 0.0, 0.0),
            2,
            0.0
        )
        .is_none());
    }

    #[test]
    fn unit_ball_chord_clips_to_the_segment() {
        let (s0, s1) =
            unit_ball_chord(&Point::new(-2.0, 0.0, 0.0), &Point::new(2.0, 0.0, 0.0)).unwrap();
        assert!((s0 - 0.25).abs() < 1e-15 && (s1 - 0.75).abs() < 1e-15);
        assert!(unit_ball_chord(&Point::new(-2.0, 1.5, 0.0), &Point::new(2.0, 1.5, 0.0)).is_none());
        assert!(unit_ball_chord(&Point::new(2.0, 0.0, 0.0), &Point::new(3.0, 0.0, 0.0)).is_none());
        assert_eq!(
            unit_ball_chord(&Point::new(0.1, 0.0, 0.0), &Point::new(0.1, 0.0, 0.0)),
            Some((0.0, 1.0))
        );
    }

    #[test]
    fn refine_finds_smooth_roots_and_kinks() {
        let (lo, hi) = refine_sign_change(|t| t * t * t - 2.0, 0.0, -2.0, 2.0, 6.0, 1e-12);
        assert!((lo - 2f64.cbrt()).abs() < 1e-12 && hi - lo <= 1e-12);
        let kink = |t: f64| if t < 0.3 { -1.0 } else { 1.0 };
        let (lo, hi) = refine_sign_change(kink, 0.0, -1.0, 1.0, 1.0, 1e-10);
        assert!(lo <= 0.3 && hi >= 0.3 && hi - lo <= 1e-10);
    }
}
