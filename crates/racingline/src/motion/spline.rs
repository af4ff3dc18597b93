//! Cubic interpolating splines of `D`-dimensional values (joint vectors, `D = 6`; scalars, `D = 1`).
//!
//! A [`CubicSpline`] interpolates values `y_i` at strictly increasing knots `x_i` with a piecewise cubic
//! that is twice continuously differentiable; its third derivative is piecewise constant (it jumps at the
//! knots, by a finite amount). End conditions ([`Boundary`]):
//! - [`Boundary::NotAKnot`]: the third derivative is continuous across the second and the last-but-one
//!   knot (MATLAB's and SciPy's default); needs at least 4 knots.
//! - [`Boundary::Clamped`]: the first derivative is given at both ends.
//! - [`Boundary::Natural`]: zero second derivative at both ends.
//!
//! The system for the knot second derivatives is tridiagonal (the not-a-knot rows are reduced to
//! tridiagonal form first) and solved by the Thomas algorithm. [`CubicSpline::refit`] rebuilds a spline
//! in place without allocating when the number of knots is unchanged; evaluation never allocates.

use crate::{Error, Result};

/// End conditions of a [`CubicSpline`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Boundary<const D: usize> {
    /// Continuous third derivative at the second and the last-but-one knot (at least 4 knots).
    NotAKnot,
    /// Given first derivatives at the first and the last knot.
    Clamped([f64; D], [f64; D]),
    /// Zero second derivative at both ends.
    Natural,
}

/// Value and first three derivatives at a point, per component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivatives<const D: usize> {
    /// Value.
    pub y: [f64; D],
    /// First derivative.
    pub d1: [f64; D],
    /// Second derivative.
    pub d2: [f64; D],
    /// Third derivative (piecewise constant; the right-hand value at a knot).
    pub d3: [f64; D],
}

/// A C² cubic interpolating spline (see the module documentation).
#[derive(Debug, Clone, Default)]
pub struct CubicSpline<const D: usize> {
    x: Vec<f64>,
    /// Per interval and component: `[c0, c1, c2, c3]` of `c0 + c1 t + c2 t² + c3 t³`, `t = x − x_i`.
    coef: Vec<[[f64; 4]; D]>,
    /// Knots equally spaced: interval lookup by division.
    uniform: bool,
    // Work arrays of the solver.
    m: Vec<[f64; D]>,
    diag: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl<const D: usize> CubicSpline<D> {
    /// The spline through `(x[i], y[i])`; `x` strictly increasing and finite.
    pub fn new(x: &[f64], y: &[[f64; D]], boundary: Boundary<D>) -> Result<Self> {
        let mut s = CubicSpline::default();
        s.refit(x, y, boundary)?;
        Ok(s)
    }

    /// Rebuilds the spline in place (no allocation when the number of knots is unchanged).
    pub fn refit(&mut self, x: &[f64], y: &[[f64; D]], boundary: Boundary<D>) -> Result<()> {
        let n = x.len();
        if y.len() != n {
            return Err(Error::invalid(
                "spline values",
                None,
                y.len(),
                format!("expected {n} values, one per knot"),
            ));
        }
        let min = if matches!(boundary, Boundary::NotAKnot) {
            4
        } else {
            2
        };
        if n < min {
            return Err(Error::invalid(
                "spline knots",
                None,
                n,
                format!("at least {min} knots are needed"),
            ));
        }
        for i in 0..n {
            if !x[i].is_finite() || (i > 0 && x[i] <= x[i - 1]) {
                return Err(Error::invalid(
                    "spline knots",
                    Some(i),
                    x[i],
                    "knots must be finite and strictly increasing",
                ));
            }
        }
        let h0 = x[1] - x[0];
        self.uniform =
            (1..n).all(|i| ((x[i] - x[i - 1]) - h0).abs() <= 1e-12 * h0.max(x[n - 1].abs()));
        self.x.clear();
        self.x.extend_from_slice(x);
        self.solve(y, boundary);
        self.coef.clear();
        for i in 0..n - 1 {
            let h = x[i + 1] - x[i];
            let c: [[f64; 4]; D] = std::array::from_fn(|k| {
                let (m0, m1) = (self.m[i][k], self.m[i + 1][k]);
                let b = (y[i + 1][k] - y[i][k]) / h - h * (2.0 * m0 + m1) / 6.0;
                [y[i][k], b, 0.5 * m0, (m1 - m0) / (6.0 * h)]
            });
            self.coef.push(c);
        }
        Ok(())
    }

    /// Second derivatives at the knots: a tridiagonal system per component (shared matrix).
    // Index arithmetic over several arrays at once (i ± 1, per component k): ranges read clearer here.
    #[allow(clippy::needless_range_loop)]
    fn solve(&mut self, y: &[[f64; D]], boundary: Boundary<D>) {
        let x = &self.x;
        let n = x.len();
        let h = |i: usize| x[i + 1] - x[i];
        let slope = |i: usize, k: usize| (y[i + 1][k] - y[i][k]) / h(i);
        self.diag.clear();
        self.lower.clear();
        self.upper.clear();
        self.m.clear();
        self.diag.resize(n, 0.0);
        self.lower.resize(n, 0.0);
        self.upper.resize(n, 0.0);
        self.m.resize(n, [0.0; D]);
        let rhs = &mut self.m;
        for i in 1..n - 1 {
            self.lower[i] = h(i - 1);
            self.diag[i] = 2.0 * (h(i - 1) + h(i));
            self.upper[i] = h(i);
            for k in 0..D {
                rhs[i][k] = 6.0 * (slope(i, k) - slope(i - 1, k));
            }
        }
        match boundary {
            Boundary::Natural => {
                self.diag[0] = 1.0;
                self.diag[n - 1] = 1.0;
            }
            Boundary::Clamped(d0, dn) => {
                self.diag[0] = 2.0 * h(0);
                self.upper[0] = h(0);
                self.lower[n - 1] = h(n - 2);
                self.diag[n - 1] = 2.0 * h(n - 2);
                for k in 0..D {
                    rhs[0][k] = 6.0 * (slope(0, k) - d0[k]);
                    rhs[n - 1][k] = 6.0 * (dn[k] - slope(n - 2, k));
                }
            }
            Boundary::NotAKnot => {
                // Not-a-knot: M0 = ((h0 + h1) M1 − h0 M2) / h1 (and its mirror at the end) substituted into
                // rows 1 and n−2; rows 0 and n−1 are decoupled and recovered after the solve.
                let (h0, h1) = (h(0), h(1));
                self.diag[1] += h0 * (h0 + h1) / h1;
                self.upper[1] -= h0 * h0 / h1;
                self.lower[1] = 0.0;
                let (ha, hb) = (h(n - 3), h(n - 2));
                self.diag[n - 2] += hb * (ha + hb) / ha;
                self.lower[n - 2] -= hb * hb / ha;
                self.upper[n - 2] = 0.0;
                self.diag[0] = 1.0;
                self.diag[n - 1] = 1.0;
            }
        }
        // Thomas algorithm.
        for i in 1..n {
            let w = self.lower[i] / self.diag[i - 1];
            self.diag[i] -= w * self.upper[i - 1];
            let prev = rhs[i - 1];
            for k in 0..D {
                rhs[i][k] -= w * prev[k];
            }
        }
        for k in 0..D {
            rhs[n - 1][k] /= self.diag[n - 1];
        }
        for i in (0..n - 1).rev() {
            let next = rhs[i + 1];
            for k in 0..D {
                rhs[i][k] = (rhs[i][k] - self.upper[i] * next[k]) / self.diag[i];
            }
        }
        if matches!(boundary, Boundary::NotAKnot) {
            let (h0, h1, ha, hb) = (h(0), h(1), h(n - 3), h(n - 2));
            for k in 0..D {
                rhs[0][k] = ((h0 + h1) * rhs[1][k] - h0 * rhs[2][k]) / h1;
                rhs[n - 1][k] = ((ha + hb) * rhs[n - 2][k] - hb * rhs[n - 3][k]) / ha;
            }
        }
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// First and last knot.
    pub fn domain(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// Index of the interval containing `x` (clamped to the domain).
    #[inline]
    pub fn interval(&self, x: f64) -> usize {
        let n = self.x.len();
        let i = if self.uniform {
            let h = (self.x[n - 1] - self.x[0]) / (n - 1) as f64;
            // Truncation is the floor for r ≥ 0 (and NaN or a negative r gives interval 0), without
            // the libm call `floor` is on targets without SSE4.1.
            let r = (x - self.x[0]) / h;
            if r > 0.0 {
                r as usize
            } else {
                0
            }
        } else {
            self.x.partition_point(|&k| k <= x).saturating_sub(1)
        };
        i.min(n - 2)
    }

    /// Value at `x` (outside the domain the end cubics are extended).
    #[inline]
    pub fn value(&self, x: f64) -> [f64; D] {
        let i = self.interval(x);
        let t = x - self.x[i];
        let c = &self.coef[i];
        std::array::from_fn(|k| c[k][0] + t * (c[k][1] + t * (c[k][2] + t * c[k][3])))
    }

    /// Value and first three derivatives at `x`.
    #[inline]
    pub fn eval(&self, x: f64) -> Derivatives<D> {
        self.eval_in(self.interval(x), x)
    }

    /// As [`CubicSpline::eval`] with the interval index given (from [`CubicSpline::interval`]).
    #[inline]
    pub fn eval_in(&self, i: usize, x: f64) -> Derivatives<D> {
        let t = x - self.x[i];
        let c = &self.coef[i];
        Derivatives {
            y: std::array::from_fn(|k| c[k][0] + t * (c[k][1] + t * (c[k][2] + t * c[k][3]))),
            d1: std::array::from_fn(|k| c[k][1] + t * (2.0 * c[k][2] + 3.0 * t * c[k][3])),
            d2: std::array::from_fn(|k| 2.0 * c[k][2] + 6.0 * t * c[k][3]),
            d3: std::array::from_fn(|k| 6.0 * c[k][3]),
        }
    }

    /// Smallest first derivative of component `k` over the whole domain (exact: a quadratic per interval).
    pub fn min_slope(&self, k: usize) -> (f64, f64) {
        let mut best = (f64::INFINITY, self.x[0]);
        for (i, c) in self.coef.iter().enumerate() {
            let h = self.x[i + 1] - self.x[i];
            let [_, c1, c2, c3] = c[k];
            let d = |t: f64| c1 + t * (2.0 * c2 + 3.0 * t * c3);
            let mut cand = [(0.0, d(0.0)), (h, d(h)), (0.0, f64::INFINITY)];
            if c3 != 0.0 {
                let t = -c2 / (3.0 * c3);
                if t > 0.0 && t < h {
                    cand[2] = (t, d(t));
                }
            }
            for (t, v) in cand {
                if v < best.0 {
                    best = (v, self.x[i] + t);
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cubic(x: f64) -> f64 {
        1.0 - 2.0 * x + 0.5 * x * x + 0.3 * x * x * x
    }

    #[test]
    fn not_a_knot_reproduces_a_cubic_exactly() {
        let x = [0.0, 0.4, 1.0, 1.3, 2.2, 3.0];
        let y: Vec<[f64; 1]> = x.iter().map(|&v| [cubic(v)]).collect();
        let s = CubicSpline::new(&x, &y, Boundary::NotAKnot).unwrap();
        for v in [0.1, 0.7, 1.9, 2.9] {
            let d = s.eval(v);
            assert!((d.y[0] - cubic(v)).abs() < 1e-12);
            assert!((d.d1[0] - (-2.0 + v + 0.9 * v * v)).abs() < 1e-11);
            assert!((d.d2[0] - (1.0 + 1.8 * v)).abs() < 1e-10);
            assert!((d.d3[0] - 1.8).abs() < 1e-9);
        }
    }

    #[test]
    fn clamped_matches_end_slopes_and_is_c2() {
        let x: Vec<f64> = (0..7).map(|i| i as f64 * 0.5).collect();
        let y: Vec<[f64; 2]> = x.iter().map(|&v| [v.sin(), v * v]).collect();
        let s = CubicSpline::new(&x, &y, Boundary::Clamped([1.0, 0.0], [3f64.cos(), 6.0])).unwrap();
        assert!((s.eval(0.0).d1[0] - 1.0).abs() < 1e-12 && (s.eval(3.0).d1[1] - 6.0).abs() < 1e-12);
        for &k in &x[1..6] {
            let (a, b) = (s.eval_in(s.interval(k) - 1, k), s.eval(k));
            for c in 0..2 {
                assert!((a.y[c] - b.y[c]).abs() < 1e-12 && (a.d1[c] - b.d1[c]).abs() < 1e-12);
                assert!((a.d2[c] - b.d2[c]).abs() < 1e-10);
            }
        }
        assert!(s.min_slope(1).0.abs() < 1e-12);
    }

    #[test]
    fn bad_knots_are_reported() {
        let e = CubicSpline::<1>::new(&[0.0, 1.0, 1.0, 2.0], &[[0.0]; 4], Boundary::NotAKnot)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "spline knots of item 2: 1: knots must be finite and strictly increasing"
        );
        let e =
            CubicSpline::<1>::new(&[0.0, 1.0, 2.0], &[[0.0]; 3], Boundary::NotAKnot).unwrap_err();
        assert_eq!(
            e.to_string(),
            "spline knots: 3: at least 4 knots are needed"
        );
    }
}
