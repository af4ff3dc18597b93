//! Solid ellipsoids in 3-D, optionally rotated.
//!
//! Point constriction: when the segment between the neighbours crosses the ellipsoid every chord point is
//! optimal and its midpoint is taken (a quadratic in coordinates scaled to the unit
//! ball). Otherwise the optimum lies on the surface, parametrised by the unit sphere (`x(u) = c + R D u`,
//! `|u| = 1`), and is found by a projected pattern search on that sphere: polling the projected negative
//! gradient and the four tangent compass directions, expanding the step after a gradient success and
//! halving it after a failed poll, until the step moves the surface point by less than `mu`. It starts
//! from the best of the current point's direction, the direction of the segment point nearest the centre,
//! and 26 fixed directions.
//!
//! Three zero semi-axes make the ellipsoid its centre (a point target, issue 16); one or two zero
//! semi-axes (a flat ellipse or a segment in 3-D) are refused — write a planar ellipse or a point.

use super::frame::Rotation;
use super::minimise::{chord_midpoint, keep_better, unit_ball_chord};
use super::sphere::perpendicular;
use super::{check_finite, check_nonnegative, detour, Aabb, Point, Region};
use serde::{Deserialize, Serialize};

/// A solid ellipsoid `|D^-1 R^T (p - center)| <= 1`, `D = diag(semi_axes)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ellipsoid {
    /// Centre (x, y, z).
    pub center: [f64; 3],
    /// Semi-axes along the local x, y, z axes.
    pub semi_axes: [f64; 3],
    /// Orientation of the local axes (identity: axis-aligned).
    #[serde(default)]
    pub rotation: Rotation,
}

/// Upper bound on detour evaluations of one pattern search.
const MAX_EVALS: usize = 4000;

impl Ellipsoid {
    /// An axis-aligned ellipsoid.
    pub fn axis_aligned(center: [f64; 3], semi_axes: [f64; 3]) -> Self {
        Ellipsoid {
            center,
            semi_axes,
            rotation: Rotation::identity(),
        }
    }
    /// A rotated ellipsoid.
    pub fn rotated(center: [f64; 3], semi_axes: [f64; 3], rotation: Rotation) -> Self {
        Ellipsoid {
            center,
            semi_axes,
            rotation,
        }
    }
    /// Whether all three semi-axes are 0 (the ellipsoid is its centre).
    #[inline]
    fn is_point(&self) -> bool {
        self.semi_axes == [0.0; 3]
    }
    #[inline]
    fn c(&self) -> Point {
        Point::from(self.center)
    }
    #[inline]
    fn e(&self) -> Point {
        Point::from(self.semi_axes)
    }
    /// Local (rotated, centred) coordinates.
    #[inline]
    fn local(&self, p: &Point) -> Point {
        self.rotation.matrix().tr_mul(&(p - self.c()))
    }
    /// Coordinates in which the ellipsoid is the unit ball.
    #[inline]
    fn scaled(&self, p: &Point) -> Point {
        self.local(p).component_div(&self.e())
    }
    /// The surface point of direction `u` (unit).
    #[inline]
    fn surface(&self, u: &Point) -> Point {
        self.c() + self.rotation.matrix() * u.component_mul(&self.e())
    }

    /// The closest surface point to a local point `y` outside: `x_i = e_i^2 y_i / (t + e_i^2)` with the
    /// root `t > 0` of `sum (e_i y_i / (t + e_i^2))^2 = 1`, found by bisection (the left side decreases in
    /// `t`; Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid").
    fn closest_local_outside(&self, y: &Point) -> Point {
        let e2 = self.e().component_mul(&self.e());
        let g = |t: f64| {
            (0..3)
                .map(|i| (self.semi_axes[i] * y[i] / (t + e2[i])).powi(2))
                .sum::<f64>()
                - 1.0
        };
        let (mut lo, mut hi) = (0.0, self.e().amax() * y.norm());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if g(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let t = 0.5 * (lo + hi);
        Point::from_fn(|i, _| e2[i] * y[i] / (t + e2[i]))
    }

    /// Pattern search for the detour minimum on the surface; returns the best direction.
    fn search(&self, a: &Point, b: &Point, u0: Point, mu: f64) -> Point {
        let f = |u: &Point| detour(a, &self.surface(u), b);
        let (mut u, mut fu) = (u0, f(&u0));
        let scale = self.e().amax();
        let mut h = 0.25f64;
        let mut evals = 1;
        while h * scale > 0.25 * mu && h > 1e-15 && evals < MAX_EVALS {
            // Tangent basis and the projected negative gradient at u.
            let x = self.surface(&u);
            let (ga, gb) = (x - a, x - b);
            let g = ga / ga.norm().max(1e-300) + gb / gb.norm().max(1e-300);
            let gu = self.rotation.matrix().tr_mul(&g).component_mul(&self.e());
            let gt = gu - u * gu.dot(&u);
            let t1 = if gt.norm() > 1e-14 * gu.norm().max(1e-300) {
                -gt.normalize()
            } else {
                perpendicular(&u)
            };
            let t2 = u.cross(&t1);
            let mut moved = false;
            for (k, d) in [t1, t2, -t2, -t1].iter().enumerate() {
                let cand = (u + d * h).normalize();
                let fc = f(&cand);
                evals += 1;
                if fc < fu {
                    (u, fu) = (cand, fc);
                    moved = true;
                    if k == 0 {
                        h = (2.0 * h).min(1.0);
                    }
                    break;
                }
            }
            if !moved {
                h *= 0.5;
            }
        }
        u
    }
}

/// The 26 directions of the cube's faces, edges and corners (not normalised).
fn cube_directions() -> impl Iterator<Item = Point> {
    (0..27).filter(|&k| k != 13).map(|k| {
        Point::new(
            (k % 3) as f64 - 1.0,
            ((k / 3) % 3) as f64 - 1.0,
            (k / 9) as f64 - 1.0,
        )
    })
}

impl Region for Ellipsoid {
    fn kind(&self) -> &'static str {
        "ellipsoid"
    }
    fn dim(&self) -> usize {
        3
    }
    fn center(&self) -> Point {
        self.c()
    }
    fn bbox(&self) -> Aabb {
        let m = self.rotation.matrix();
        let h = Point::from_fn(|i, _| {
            (0..3)
                .map(|j| (m[(i, j)] * self.semi_axes[j]).powi(2))
                .sum::<f64>()
                .sqrt()
        });
        Aabb::new(self.c() - h, self.c() + h)
    }
    fn distance(&self, p: &Point) -> f64 {
        (p - self.closest_point(p)).norm()
    }
    fn closest_point(&self, p: &Point) -> Point {
        if self.is_point() {
            return self.c();
        }
        if self.scaled(p).norm_squared() <= 1.0 {
            return *p;
        }
        let x = self.closest_local_outside(&self.local(p));
        self.c() + self.rotation.matrix() * x
    }
    fn contains(&self, p: &Point, tol: f64) -> bool {
        if self.is_point() {
            return (p - self.c()).norm() <= tol;
        }
        self.scaled(p).norm_squared() <= 1.0 || self.distance(p) <= tol
    }
    fn boundary_point(&self, _t: f64) -> Option<Point> {
        None
    }
    fn constrict(&self, a: &Point, b: &Point, current: &Point, mu: f64) -> Point {
        if self.is_point() {
            return self.c();
        }
        let (sa, sb) = (self.scaled(a), self.scaled(b));
        if let Some((s0, s1)) = unit_ball_chord(&sa, &sb) {
            return chord_midpoint(a, b, s0, s1);
        }
        // Start directions: current, the scaled segment point nearest the centre, the cube directions.
        let mut start = (f64::INFINITY, Point::x());
        let mut offer = |d: Point| {
            let n = d.norm();
            if n > 0.0 {
                let u = d / n;
                let f = detour(a, &self.surface(&u), b);
                if f < start.0 {
                    start = (f, u);
                }
            }
        };
        offer(self.scaled(current));
        let d = sb - sa;
        let s = if d.norm_squared() > 0.0 {
            (-sa.dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        offer(sa + d * s);
        cube_directions().for_each(&mut offer);
        let u = self.search(a, b, start.1, mu);
        keep_better(self, a, b, current, self.surface(&u))
    }
    fn validate(&self) -> crate::Result<()> {
        for (name, x) in ["center.x", "center.y", "center.z"]
            .iter()
            .zip(&self.center)
        {
            check_finite(name, None, *x)?;
        }
        for (name, x) in ["semi_axes.a", "semi_axes.b", "semi_axes.c"]
            .iter()
            .zip(&self.semi_axes)
        {
            check_nonnegative(name, None, *x)?;
            if *x == 0.0 && !self.is_point() {
                return Err(crate::Error::invalid(
                    *name,
                    None,
                    x,
                    "must be positive unless all three semi-axes are 0 (a point)",
                ));
            }
        }
        self.rotation.validate("rotation")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::sphere::tests::unit_sphere_grid;

    fn brute(e: &Ellipsoid, a: &Point, b: &Point) -> f64 {
        unit_sphere_grid(500)
            .map(|u| detour(a, &e.surface(&u), b))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn chord_case_returns_the_chord_midpoint() {
        let e = Ellipsoid::axis_aligned([0.0, 0.0, 0.0], [3.0, 1.0, 0.5]);
        let q = e.constrict(
            &Point::new(-1.0, 0.0, 0.0),
            &Point::new(5.0, 0.0, 0.0),
            &Point::new(1.0, 0.3, 0.1),
            1e-9,
        );
        assert!((q - Point::new(1.0, 0.0, 0.0)).norm() < 1e-15, "{q:?}");
    }

    #[test]
    fn surface_case_matches_sampling() {
        let e = Ellipsoid::rotated(
            [1.0, 0.0, -1.0],
            [3.0, 1.0, 0.5],
            Rotation::rpy(0.3, -0.4, 1.1),
        );
        e.validate().unwrap();
        let cases = [
            (Point::new(5.0, 4.0, 1.0), Point::new(-4.0, 3.0, 2.0)),
            (Point::new(1.0, 0.0, 3.0), Point::new(1.5, 0.5, 2.0)),
            (Point::new(-3.0, -3.0, -3.0), Point::new(4.0, -3.0, -2.0)),
        ];
        for (a, b) in cases {
            let q = e.constrict(&a, &b, &e.c(), 1e-10);
            assert!(e.contains(&q, 1e-9), "{q:?}");
            let f = brute(&e, &a, &b);
            assert!(
                detour(&a, &q, &b) <= f * (1.0 + 1e-9),
                "{} vs {f}",
                detour(&a, &q, &b)
            );
        }
    }

    #[test]
    fn closest_point_and_bbox() {
        let e = Ellipsoid::axis_aligned([0.0, 0.0, 0.0], [3.0, 2.0, 1.0]);
        assert!(
            (e.closest_point(&Point::new(0.0, 0.0, 4.0)) - Point::new(0.0, 0.0, 1.0)).norm()
                < 1e-12
        );
        assert!((e.distance(&Point::new(5.0, 0.0, 0.0)) - 2.0).abs() < 1e-12);
        assert_eq!(e.distance(&Point::new(1.0, 1.0, 0.1)), 0.0);
        let x = Point::new(2.0, 3.0, 1.5);
        let q = e.closest_point(&x);
        assert!((e.scaled(&q).norm() - 1.0).abs() < 1e-12);
        // The difference is normal to the surface: parallel to the gradient q_i / e_i^2.
        let n = Point::new(q.x / 9.0, q.y / 4.0, q.z);
        assert!((x - q).cross(&n).norm() < 1e-9 * n.norm());
        let r = Ellipsoid::rotated(
            [0.0, 0.0, 0.0],
            [3.0, 2.0, 1.0],
            Rotation::rpy(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        );
        let bb = r.bbox();
        assert!((bb.max - Point::new(2.0, 3.0, 1.0)).norm() < 1e-12);
    }

    #[test]
    fn invalid_parameters_are_named() {
        let err = |e: Ellipsoid| e.validate().unwrap_err().to_string();
        assert_eq!(
            err(Ellipsoid::axis_aligned([0.0; 3], [1.0, 0.0, 1.0])),
            "semi_axes.b: 0: must be positive unless all three semi-axes are 0 (a point)"
        );
        assert_eq!(
            err(Ellipsoid::axis_aligned([0.0; 3], [1.0, 1.0, -2.0])),
            "semi_axes.c: -2: must not be negative"
        );
        let pt = Ellipsoid::axis_aligned([1.0, 2.0, 3.0], [0.0; 3]);
        pt.validate().unwrap();
        let (a, b) = (Point::new(5.0, 0.0, 0.0), Point::new(0.0, 5.0, 1.0));
        assert_eq!(pt.constrict(&a, &b, &a, 1e-9), Point::new(1.0, 2.0, 3.0));
        assert!(pt.contains(&Point::new(1.0, 2.0, 3.0), 0.0) && !pt.contains(&a, 1e-6));
        assert_eq!(
            err(Ellipsoid::axis_aligned([f64::NAN, 0.0, 0.0], [1.0; 3])),
            "center.x: NaN: must be a finite number"
        );
        assert_eq!(
            err(Ellipsoid::rotated(
                [0.0; 3],
                [1.0; 3],
                Rotation::rpy(f64::NAN, 0.0, 0.0)
            )),
            "rotation.rpy.roll: NaN: must be a finite number"
        );
    }
}
