//! The knife's heading of least max jerk inside its window: the designed start path of a plan's task.
//!
//! # The problem
//! Along a planar contour the tangent's heading `φ(s)` (its turn about the surface normal, unwrapped) is
//! piecewise linear in the arc length at a rounded rectangle or a slot: constant along the sides, rising
//! at `κ` rad/m through each fillet. The knife's heading `θ(s)` may differ from `φ(s)` by the window of
//! `c` only. [`least_jerk_heading`] finds a `θ` of least max `|d³θ/ds³|` (at a constant speed `v` the
//! heading's jerk in time is `v³` times it) with `θ − φ` inside the window and given at both ends, on a
//! grid of the arc length, by two programs that Clarabel solves:
//!
//! `min J` subject to `|Δ³θᵢ| ≤ J`, `loᵢ ≤ θᵢ − φᵢ ≤ hiᵢ`, `θ₀ − φ₀ = e₀`, `θₙ − φₙ = eₙ`
//!
//! (`Δ³` the third difference; optionally bounds of `Δθ` and `Δ²θ`, a joint's velocity and acceleration),
//! then, among the headings whose max jerk is within [`JERK_SLACK`] of that least `J`, the one of least
//! `Σ (Δ³θᵢ)²`: the least max alone has many optima, most of which swing from one edge of the window to
//! the other wherever it lets them (a minimax optimum equioscillates).
//!
//! # Why
//! The led start path of [`super::lead`] averages the tangent symmetrically: at each end of a fillet its
//! heading leads the tangent on one side only, so it uses half the window's width. The optimum turns the
//! knife *against* the coming turn on the side before a fillet, then through the fillet to the other edge
//! (an S-curve over the whole window: the jerk bound falls with the square of the usable width).
//!
//! # The bound
//! The same program on a time grid gives a lower bound of any effective motion whose knife stays in its
//! window and whose A6 carries the knife's turn about the tool axis. On the plastic cover's rectangle
//! (10 mm fillets, 30 mm/s mean under the trapezoidal law: 37.5 mm/s cruising), from four entries:
//! 66.7–67.3 rad/s³ inside ±5° (the same with A6's velocity and acceleration bounds), 69.8–70.4 rad/s³
//! inside the guard's 95 % (`cargo run --release -p racingline --example heading_bound`, a 5 ms grid).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Bounds of the heading's first and second differences per grid step (from a joint's velocity and
/// acceleration bounds at the path's speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// Max `|θᵢ₊₁ − θᵢ|`.
    pub first: f64,
    /// Max `|θᵢ₊₂ − 2θᵢ₊₁ + θᵢ|`.
    pub second: f64,
}

/// What bounds a designed heading besides its window: the path's peak speed, m/s, and the velocity
/// (rad/s) and acceleration (rad/s²) bounds of the joint that turns the knife (A6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingLimits {
    /// The path's peak speed, m/s.
    pub speed: f64,
    /// The joint's velocity bound, rad/s.
    pub velocity: f64,
    /// The joint's acceleration bound, rad/s².
    pub acceleration: f64,
}

/// The shares of A6's velocity and acceleration bounds the designed heading may use (the rest for the
/// arm's own contribution to A6 and the spline between the vias). On the demo's rectangle 0.8 leaves no
/// feasible designed start path (the least max jerk rises from 76 to 104 rad/s³ and A6 turns later);
/// 0.9 and 1.0 give 130.9 and 128.6 rad/s³ through 96 vias; 0.9 keeps a margin for the arm's own share.
pub const RATE_SHARES: [f64; 2] = [0.9, 0.9];

impl HeadingLimits {
    /// The [`Rates`] of a grid of step `ds` m.
    pub fn rates(&self, ds: f64) -> Rates {
        let v = self.speed.max(1e-9);
        Rates {
            first: RATE_SHARES[0] * self.velocity * ds / v,
            second: RATE_SHARES[1] * self.acceleration * (ds / v).powi(2),
        }
    }
}

/// The smoothing stage's jerk cap, as a factor of the least max jerk. On the demo's rectangle (window
/// 0.95 of the guard) 1.0, 1.1 and 1.3 give start paths of 134.5, 130.9 and 127.9 rad/s³ through 96 vias
/// and plans of 129.4, 113.7 and 125.9 rad/s³ (one run each, the loaded machine; the search is anytime).
pub const JERK_SLACK: f64 = 1.1;

/// The third difference.
const D3: [f64; 4] = [-1.0, 3.0, -3.0, 1.0];

/// The heading `θ` on the grid of `phi` (uniform in the arc length) with `θᵢ − φᵢ` in `window[i]`,
/// `θ₀ − φ₀ = ends.0`, `θₙ − φₙ = ends.1` and within `rates` (module documentation), whose max third
/// difference is at most [`JERK_SLACK`] times the least possible, of least sum of squared third
/// differences among those: `θ` and its max `|Δ³θ|`. `None` when the program has no solution (e.g. an
/// end outside its window) or the grid has fewer than 5 points.
pub fn least_jerk_heading(
    phi: &[f64],
    window: &[(f64, f64)],
    ends: (f64, f64),
    rates: Option<Rates>,
) -> Option<(Vec<f64>, f64)> {
    let n = phi.len();
    let inside = |e: f64, (lo, hi): (f64, f64)| lo <= e && e <= hi;
    if n < 5 || window.len() != n || !inside(ends.0, window[0]) || !inside(ends.1, window[n - 1]) {
        return None;
    }
    let p = Program {
        phi,
        window,
        ends,
        rates,
    };
    let least = p.solve(None)?;
    let cap = JERK_SLACK * max_third(&least).max(1e-15);
    let theta = p.solve(Some(cap)).unwrap_or(least);
    let worst = max_third(&theta);
    Some((theta, worst))
}

/// The largest `|Δ³θᵢ|`.
fn max_third(theta: &[f64]) -> f64 {
    theta
        .windows(4)
        .map(|w| w.iter().zip(D3).map(|(t, d)| t * d).sum::<f64>().abs())
        .fold(0.0, f64::max)
}

/// The constraints of [`least_jerk_heading`].
struct Program<'a> {
    phi: &'a [f64],
    window: &'a [(f64, f64)],
    ends: (f64, f64),
    rates: Option<Rates>,
}

impl Program<'_> {
    /// `cap` `None`: the least max `|Δ³θ|` (columns x and J); `Some(cap)`: the least `Σ (Δ³θ / cap)²`
    /// with `|Δ³θ| ≤ cap` (columns x). The columns are `x = (θ − φ) / w`, `w` the window's largest
    /// half-width, and every row is scaled to order one (the jerk rows by the tangent's largest third
    /// difference or by `cap`, the rates by their bounds).
    fn solve(&self, cap: Option<f64>) -> Option<Vec<f64>> {
        let (phi, n) = (self.phi, self.phi.len());
        let w = self
            .window
            .iter()
            .map(|(lo, hi)| lo.abs().max(hi.abs()))
            .fold(1e-12, f64::max);
        let scale = cap.unwrap_or_else(|| max_third(phi).max(1e-12));
        let nx = if cap.is_some() { n } else { n + 1 };
        let mut a = Rows::default();
        for (i, e) in [(0, self.ends.0), (n - 1, self.ends.1)] {
            a.row(&[(i, 1.0)], e / w);
        }
        let jerk = match cap {
            None => (Some(n), 0.0),
            Some(_) => (None, 1.0),
        };
        for i in 0..n - 3 {
            a.difference(phi, w, &D3, i, scale, jerk);
        }
        if let Some(r) = self.rates {
            const D: [&[f64]; 2] = [&[-1.0, 1.0], &[1.0, -2.0, 1.0]];
            for (d, bound) in D.iter().zip([r.first, r.second]) {
                for i in 0..=n - d.len() {
                    a.difference(phi, w, d, i, bound, (None, 1.0));
                }
            }
        }
        for (i, (lo, hi)) in self.window.iter().enumerate() {
            a.row(&[(i, 1.0)], hi / w);
            a.row(&[(i, -1.0)], -lo / w);
        }
        let (q, pm) = match cap {
            None => {
                let mut q = vec![0.0; nx];
                q[n] = 1.0;
                (q, CscMatrix::zeros((nx, nx)))
            }
            Some(c) => smoothness(phi, w, c),
        };
        let rows = a.b.len();
        let m = CscMatrix::new_from_triplets(rows, nx, a.ri, a.ci, a.vi);
        let cones = [
            SupportedConeT::ZeroConeT(2),
            SupportedConeT::NonnegativeConeT(rows - 2),
        ];
        let mut settings = DefaultSettings::default();
        settings.verbose = false;
        settings.max_iter = 200;
        let mut solver = DefaultSolver::new(&pm, &q, &m, &a.b, &cones, settings).ok()?;
        solver.solve();
        let sol = &solver.solution;
        matches!(sol.status, SolverStatus::Solved | SolverStatus::AlmostSolved)
            .then(|| (0..n).map(|i| phi[i] + w * sol.x[i]).collect())
    }
}

/// `½ xᵀ P x + qᵀ x = Σ ((w·D₃x + D₃φ) / cap)² / N` up to a constant (`N` third differences): `q` and
/// the upper triangle of `P`.
fn smoothness(phi: &[f64], w: f64, cap: f64) -> (Vec<f64>, CscMatrix<f64>) {
    let n = phi.len();
    let f = 2.0 / (cap * cap * (n - 3) as f64);
    let mut q = vec![0.0; n];
    let mut upper = std::collections::BTreeMap::<(usize, usize), f64>::new();
    for i in 0..n - 3 {
        let dphi: f64 = (0..4).map(|k| D3[k] * phi[i + k]).sum();
        for j in 0..4 {
            q[i + j] += f * w * D3[j] * dphi;
            for k in j..4 {
                *upper.entry((i + j, i + k)).or_default() += f * w * w * D3[j] * D3[k];
            }
        }
    }
    // Column-major order for the triplets (the map's order is by row).
    let mut entries: Vec<((usize, usize), f64)> = upper.into_iter().collect();
    entries.sort_by_key(|((r, c), _)| (*c, *r));
    let (ri, ci, vi) = entries
        .into_iter()
        .fold((vec![], vec![], vec![]), |(mut r, mut c, mut v), ((i, j), x)| {
            r.push(i);
            c.push(j);
            v.push(x);
            (r, c, v)
        });
    (q, CscMatrix::new_from_triplets(n, n, ri, ci, vi))
}

/// Constraint rows `a x ≤ b` (the first two: `a x = b`) as triplets.
#[derive(Default)]
struct Rows {
    ri: Vec<usize>,
    ci: Vec<usize>,
    vi: Vec<f64>,
    b: Vec<f64>,
}

impl Rows {
    fn row(&mut self, coefficients: &[(usize, f64)], b: f64) {
        let r = self.b.len();
        for &(c, v) in coefficients {
            self.ri.push(r);
            self.ci.push(c);
            self.vi.push(v);
        }
        self.b.push(b);
    }

    /// The difference `d` of `θ = φ + w·x` at `i` over `bound`, both signs: `±(w·d·x + d·φ)/bound − J ≤
    /// rhs` (`extra.0`: the column of `J`, if any).
    fn difference(
        &mut self,
        phi: &[f64],
        w: f64,
        d: &[f64],
        i: usize,
        bound: f64,
        (extra, rhs): (Option<usize>, f64),
    ) {
        let dphi: f64 = d.iter().enumerate().map(|(k, c)| c * phi[i + k]).sum();
        for sign in [1.0, -1.0] {
            let mut r: Vec<(usize, f64)> = d
                .iter()
                .enumerate()
                .map(|(k, c)| (i + k, sign * w * c / bound))
                .collect();
            if let Some(j) = extra {
                r.push((j, -1.0));
            }
            self.row(&r, rhs - sign * dphi / bound);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 90° fillet between two straights: the optimum uses the whole window (it starts turning against
    /// the fillet), stays inside it, and its max jerk is far below the tangent's own.
    #[test]
    fn a_fillet_is_turned_as_an_s_curve_over_the_whole_window() {
        let (n, ds, r) = (400, 0.0005, 0.01);
        let arc = 0.5 * std::f64::consts::PI * r;
        let phi: Vec<f64> = (0..n)
            .map(|i| {
                let s = i as f64 * ds - 0.5 * (n as f64 * ds - arc);
                (s / r).clamp(0.0, 0.5 * std::f64::consts::PI)
            })
            .collect();
        let w = 5f64.to_radians();
        let window = vec![(-w, w); n];
        let (theta, worst) = least_jerk_heading(&phi, &window, (0.0, 0.0), None).expect("solved");
        for (t, p) in theta.iter().zip(&phi) {
            assert!((t - p).abs() <= w * (1.0 + 1e-6), "{} {}", t, p);
        }
        // Both window edges are used: against the turn before it, ahead of it in it.
        let e: Vec<f64> = theta.iter().zip(&phi).map(|(t, p)| t - p).collect();
        assert!(e.iter().cloned().fold(f64::INFINITY, f64::min) < -0.9 * w);
        assert!(e.iter().cloned().fold(f64::NEG_INFINITY, f64::max) > 0.9 * w);
        let tangent = max_third(&phi);
        assert!(worst < 0.05 * tangent, "{worst} vs the tangent's {tangent}");
        // A window that does not contain an end: no solution.
        assert!(least_jerk_heading(&phi, &window, (2.0 * w, 0.0), None).is_none());
    }
}

