//! GetTrajectory (Algorithm 6.2 of the dissertation): from via configurations to a C-space trajectory
//! that moves the tool along the interpolated path under a motion law.
//!
//! Steps, for via poses `P_0 … P_m` and an entry configuration:
//! 1. IK at every via pose on the entry's configuration branch, each the solution nearest (max-norm) to
//!    its predecessor ([`ik_nearest`]); for a closed contour the last via continues to about
//!    `q_entry + 2π` in A6 and is checked against the expected exit configuration when one is given.
//! 2. A not-a-knot cubic spline `Q(u)` through the via configurations at `u_j = j / m`.
//! 3. Arc length: `Q` is sampled at [`ARC_SAMPLES`] points per via interval (independent of the output
//!    frequency, so the cost does not depend on it), the tool tip of each sample is found by FK, and the
//!    cumulative chord lengths, normalised to 1, are interpolated by a not-a-knot spline `σ(u)`.
//! 4. For every output instant `t_i = i·T/N`, `N = round(Frequency·T)`: `s = ML(t_i)`, `u = σ⁻¹(s)` by
//!    safeguarded Newton iteration (warm-started from the previous sample), and `q(t) = Q(σ⁻¹(ML(t)))`.
//!
//! # How jerk is computed
//! Analytically, by the chain rule — never by differencing. With `g(t) = σ⁻¹(ML(t))`, `u_s = 1/σ'`,
//! `u_ss = −σ''/σ'³`, `u_sss = (3σ''² − σ'σ''')/σ'⁵`:
//! `g' = u_s ṡ`, `g'' = u_ss ṡ² + u_s s̈`, `g''' = u_sss ṡ³ + 3u_ss ṡ s̈ + u_s s⃛`, and
//! `q̇ = Q' g'`, `q̈ = Q'' g'² + Q' g''`, `q⃛ = Q''' g'³ + 3Q'' g' g'' + Q' g'''`.
//! `Q'''` and `σ'''` are piecewise constant (they jump at knots by finite amounts) and the laws are C², so
//! jerk is bounded and piecewise continuous: its sampled maximum converges as the frequency grows (no hidden
//! impulses; tested). Tests check q̇, q̈, q⃛ against central differences of the samples.
//!
//! # Cost of one evaluation
//! [`Evaluator`] keeps both splines and every work array between calls: an evaluation allocates nothing
//! and costs `m·ARC_SAMPLES` FK calls plus `N` spline evaluations (IK is done by the caller, once per
//! changed via point).

use nalgebra::{Isometry3, Point3, Vector3};

use super::task::SmoothTask;
use crate::kinematics::{Joints, Robot};
use crate::motion::{
    Boundary, CspaceTrajectory, CubicSpline, Derivatives, LawPoint, LimitCheck, MotionLaw, Violation,
};
use crate::{Error, Result};

/// Samples per via interval for the arc-length function.
pub const ARC_SAMPLES: usize = 8;

/// The IK solution of `pose` (TCP pose of `robot`) on the branch of `reference` nearest to it (largest
/// joint change smallest), if that change is at most `max_step` rad.
pub fn ik_nearest(
    robot: &Robot,
    pose: &Isometry3<f64>,
    reference: &Joints,
    max_step: f64,
) -> Option<Joints> {
    let branch = robot.branch(reference);
    let mut best: Option<(f64, Joints)> = None;
    for sol in robot.ik(pose) {
        if sol.branch != branch {
            continue;
        }
        let d = (0..6)
            .map(|i| (sol.q[i] - reference[i]).abs())
            .fold(0.0, f64::max);
        if d <= max_step && best.map_or(true, |(b, _)| d < b) {
            best = Some((d, sol.q));
        }
    }
    best.map(|(_, q)| q)
}

/// What one evaluation found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Equation 7.1: maximal |jerk| over joints and samples, rad/s³ (infinite when the path is degenerate).
    pub max_jerk: f64,
    /// The worst limit violation, if any.
    pub violation: Option<Violation>,
    /// `(Σ jerk⁸)^(1/8)` over samples and joints: breaks ties of the maximum in the search.
    pub l8: f64,
    /// Largest excess of the arc samples over the guard relaxation (see [`Evaluator::set_guard`]), in
    /// units of its position and angle half-widths; 0 inside or when not graded ([`Evaluator::set_graded`]:
    /// such a path is then degenerate). A path with an excess is infeasible.
    pub outside: f64,
    /// The sum of the excesses over the arc samples (same units; graded paths only): ranks the paths of
    /// the repair phase that start outside the guard ([`super::start::search_key`]).
    pub outside_sum: f64,
    /// `(Σ |jerk|^LP)^(1/LP)` over samples and joints ([`LP`]): a smooth stand-in for the maximum that
    /// the CMA-ES stage ranks by.
    pub lp: f64,
}

/// Exponent of [`Evaluation::lp`].
pub const LP: i32 = 32;

impl Evaluation {
    /// Within every limit and finite.
    pub fn feasible(&self) -> bool {
        self.violation.is_none() && self.max_jerk.is_finite() && self.outside == 0.0
    }
    /// The cost the optimiser compares: the maximal jerk if feasible, else +∞.
    pub fn cost(&self) -> f64 {
        if self.feasible() {
            self.max_jerk
        } else {
            f64::INFINITY
        }
    }
}

/// GetTrajectory with reusable buffers (see the module documentation).
#[derive(Debug, Clone)]
pub struct Evaluator {
    robot: Robot,
    /// Tool tip in the TCP frame of `robot`, m (the point whose arc length the law follows).
    tip: Vector3<f64>,
    law: MotionLaw,
    /// Output samples minus one.
    n_out: usize,
    /// The law at the output instants `(t_i, ML(t_i))`, `i = 0..=n_out` (fixed for the evaluator's life:
    /// every evaluation samples the same instants).
    law_samples: Vec<(f64, LawPoint)>,
    u_via: Vec<f64>,
    path: CubicSpline<6>,
    u_sub: Vec<f64>,
    sigma: Vec<[f64; 1]>,
    arc: CubicSpline<1>,
    check: LimitCheck,
    /// If set, the tool path must stay inside this task's (shrunk) relaxation at every arc sample.
    guard: Option<SmoothTask>,
    /// Largest guard excess of the last build (see [`Evaluation::outside`]) and their sum.
    outside: f64,
    outside_sum: f64,
    /// Scale of the jerk in the L^p sum (keeps the powers finite), rad/s³.
    lp_scale: f64,
    /// Whether a path outside the guard is still evaluated (its jerk, limits and excess), not only rejected.
    graded: bool,
    /// Evaluations made.
    pub evaluations: usize,
}

impl Evaluator {
    /// An evaluator for `robot` (poses are its TCP poses), the tool tip `tip` in the TCP frame (m), the law
    /// and the output frequency (Hz).
    pub fn new(robot: &Robot, tip: Vector3<f64>, law: &MotionLaw, frequency: f64) -> Result<Self> {
        if !(frequency.is_finite() && frequency > 0.0) {
            return Err(Error::invalid(
                "frequency",
                None,
                frequency,
                "must be a positive number of Hz",
            ));
        }
        super::limits::check_samples(frequency, law.duration())?;
        let n_out = ((frequency * law.duration()).round() as usize).max(2);
        Ok(Evaluator {
            robot: robot.clone(),
            tip,
            law: law.clone(),
            n_out,
            law_samples: law_samples(law, n_out),
            u_via: Vec::new(),
            path: CubicSpline::default(),
            u_sub: Vec::new(),
            sigma: Vec::new(),
            arc: CubicSpline::default(),
            check: LimitCheck::new(robot),
            guard: None,
            outside: 0.0,
            outside_sum: 0.0,
            lp_scale: 1.0,
            graded: false,
            evaluations: 0,
        })
    }

    /// Requires the tool path to stay inside `task`'s relaxation shrunk by the factor `margin` (≤ 1) at
    /// every arc sample (ARC_SAMPLES per via interval); paths that leave it are infeasible.
    pub fn set_guard(&mut self, task: &SmoothTask, margin: f64) {
        let mut t = task.clone();
        t.hood = t.hood.shrunk(margin);
        self.guard = Some(t);
    }

    /// With `true`, a path outside the guard is evaluated in full and reported with its excess
    /// ([`Evaluation::outside`]) instead of rejected as degenerate at the first arc sample outside (cheap).
    pub fn set_graded(&mut self, graded: bool) {
        self.graded = graded;
    }

    /// Sets the jerk scale of the L^p sum (e.g. the current maximum), rad/s³.
    pub fn set_lp_scale(&mut self, scale: f64) {
        if scale.is_finite() && scale > 0.0 {
            self.lp_scale = scale;
        }
    }

    /// The motion law.
    pub fn law(&self) -> &MotionLaw {
        &self.law
    }

    /// Replaces the motion law (same frequency).
    pub fn set_law(&mut self, law: &MotionLaw) {
        let f = self.n_out as f64 / self.law.duration();
        self.n_out = ((f * law.duration()).round() as usize).max(2);
        self.law = law.clone();
        self.law_samples = law_samples(law, self.n_out);
    }

    /// Sampling period of the output, s.
    pub fn dt(&self) -> f64 {
        self.law.duration() / self.n_out as f64
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The tool tip of `q` (world, m).
    pub fn tip_of(&self, q: &Joints) -> Vector3<f64> {
        (self.robot.fk(q) * Point3::from(self.tip)).coords
    }

    /// Places the knots of `Q(u)` at `ks` (increasing from 0 to 1, one per via; default `j / m`), with
    /// [`ARC_SAMPLES`] arc samples in every interval.
    pub fn set_knots(&mut self, ks: &[f64]) {
        self.u_via.clear();
        self.u_via.extend_from_slice(ks);
        self.u_sub.clear();
        self.u_sub.push(ks[0]);
        for w in ks.windows(2) {
            self.u_sub.extend(
                (1..=ARC_SAMPLES).map(|i| w[0] + (w[1] - w[0]) * i as f64 / ARC_SAMPLES as f64),
            );
        }
        self.sigma.resize(self.u_sub.len(), [0.0]);
    }

    /// Builds `Q(u)` and `σ(u)` for the via configurations; `false` if the tool path is degenerate (the tip
    /// does not advance between two arc samples). The guard excess is left in `self.outside`.
    fn build(&mut self, q_via: &[Joints]) -> Result<bool> {
        self.outside = 0.0;
        self.outside_sum = 0.0;
        let m = q_via.len();
        if m < 4 {
            return Err(Error::invalid(
                "via points",
                None,
                m,
                "at least 4 via points are needed",
            ));
        }
        if self.u_via.len() != m {
            self.u_via.clear();
            self.u_via.extend((0..m).map(|j| j as f64 / (m - 1) as f64));
            let k = (m - 1) * ARC_SAMPLES;
            self.u_sub.clear();
            self.u_sub.extend((0..=k).map(|i| i as f64 / k as f64));
            self.sigma.resize(k + 1, [0.0]);
        }
        self.path.refit(&self.u_via, q_via, Boundary::NotAKnot)?;
        let mut prev = self.tip_of(&self.path.value(0.0));
        let mut total = 0.0;
        self.sigma[0] = [0.0];
        for i in 1..self.u_sub.len() {
            let pose = self.robot.fk(&self.path.value(self.u_sub[i]));
            if let Some(g) = &self.guard {
                let (dp, da) = g.deviation(&pose);
                if dp > 0.0 || da > 0.0 {
                    let h = &g.hood;
                    let pos = h.radius.max(0.5 * (h.length[1] - h.length[0])).max(1e-4);
                    let ang = h
                        .cone
                        .unwrap_or(0.5 * (h.window[1][1] - h.window[1][0]))
                        .max(1e-3);
                    let x = (dp / pos).max(da / ang);
                    self.outside = self.outside.max(x);
                    self.outside_sum += x;
                    if !self.graded {
                        return Ok(false);
                    }
                }
            }
            let p = (pose * Point3::from(self.tip)).coords;
            let d = (p - prev).norm();
            if d.is_nan() || d <= 1e-12 {
                return Ok(false);
            }
            total += d;
            self.sigma[i] = [total];
            prev = p;
        }
        for s in self.sigma.iter_mut() {
            s[0] /= total;
        }
        let last = self.sigma.len() - 1;
        self.sigma[last] = [1.0];
        // u_sub doubles as the knots; σ is the data.
        let (u, s) = (
            std::mem::take(&mut self.u_sub),
            std::mem::take(&mut self.sigma),
        );
        let r = self.arc.refit(&u, &s, Boundary::NotAKnot);
        self.u_sub = u;
        self.sigma = s;
        r?;
        Ok(true)
    }

    /// Runs the output samples through `sink(t, q, q̇, q̈, q⃛)`; `false` if σ is not monotone.
    fn sweep(&mut self, mut sink: impl FnMut(f64, &Joints, &Joints, &Joints, &Joints)) -> bool {
        // The previous sample's (u, σ derivatives at u): where its inversion starts.
        let mut prev: Option<(f64, Derivatives<1>)> = None;
        for &(t, l) in &self.law_samples {
            let Some((u, d)) = invert(&self.arc, l.s, prev) else {
                return false;
            };
            prev = Some((u, d));
            let (s1, s2, s3) = (d.d1[0], d.d2[0], d.d3[0]);
            let us = 1.0 / s1;
            let uss = -s2 * us * us * us;
            let usss = (3.0 * s2 * s2 - s1 * s3) * us.powi(5);
            let g1 = us * l.v;
            let g2 = uss * l.v * l.v + us * l.a;
            let g3 = usss * l.v * l.v * l.v + 3.0 * uss * l.v * l.a + us * l.j;
            let p = self.path.eval(u);
            let q = p.y;
            let qd: Joints = std::array::from_fn(|k| p.d1[k] * g1);
            let qdd: Joints = std::array::from_fn(|k| p.d2[k] * g1 * g1 + p.d1[k] * g2);
            let qddd: Joints = std::array::from_fn(|k| {
                p.d3[k] * g1 * g1 * g1 + 3.0 * p.d2[k] * g1 * g2 + p.d1[k] * g3
            });
            sink(t, &q, &qd, &qdd, &qddd);
        }
        true
    }

    /// Cost and feasibility of the trajectory through `q_via` (no allocation).
    pub fn evaluate(&mut self, q_via: &[Joints]) -> Result<Evaluation> {
        self.evaluations += 1;
        let degenerate = Evaluation {
            max_jerk: f64::INFINITY,
            violation: None,
            l8: f64::INFINITY,
            outside: 0.0,
            outside_sum: 0.0,
            lp: f64::INFINITY,
        };
        if !self.build(q_via)? {
            return Ok(degenerate);
        }
        let mut check = std::mem::replace(&mut self.check, LimitCheck::new(&self.robot));
        check.reset();
        let (inv, mut sum_p) = (1.0 / self.lp_scale, 0.0f64);
        let ok = self.sweep(|t, q, qd, qdd, qddd| {
            check.push(t, q, qd, qdd, qddd);
            for j in qddd {
                sum_p += (j.abs() * inv).powi(LP);
            }
        });
        let e = Evaluation {
            max_jerk: check.max_jerk,
            violation: check.violation,
            l8: check.sum8.powf(0.125),
            outside: self.outside,
            outside_sum: self.outside_sum,
            lp: self.lp_scale * sum_p.powf(1.0 / LP as f64),
        };
        self.check = check;
        Ok(if ok { e } else { degenerate })
    }

    /// The sampled trajectory through `q_via`.
    pub fn trajectory(&mut self, q_via: &[Joints]) -> Result<CspaceTrajectory> {
        if !self.build(q_via)? || self.outside > 0.0 {
            return Err(Error::Infeasible(
                "the tool tip does not advance along the via points, or leaves the relaxation"
                    .into(),
            ));
        }
        let mut tr = CspaceTrajectory {
            dt: self.dt(),
            ..Default::default()
        };
        let ok = self.sweep(|_, q, qd, qdd, qddd| {
            tr.q.push(*q);
            tr.qd.push(*qd);
            tr.qdd.push(*qdd);
            tr.qddd.push(*qddd);
        });
        if !ok {
            return Err(Error::Infeasible(
                "the arc length of the tool path is not monotone".into(),
            ));
        }
        Ok(tr)
    }
}

/// The law at the `n_out + 1` output instants `t_i = i·T/n_out`.
fn law_samples(law: &MotionLaw, n_out: usize) -> Vec<(f64, LawPoint)> {
    let dur = law.duration();
    (0..=n_out)
        .map(|i| {
            let t = dur * i as f64 / n_out as f64;
            (t, law.eval(t))
        })
        .collect()
}

/// `u` with `σ(u) = s`, by Newton's method safeguarded by bisection on `[lo, 1]` (σ is increasing),
/// started at the previous sample's `(lo, σ(lo) and its derivatives)` (`None`: `lo = 0`, evaluated here).
fn invert(
    arc: &CubicSpline<1>,
    s: f64,
    start: Option<(f64, Derivatives<1>)>,
) -> Option<(f64, Derivatives<1>)> {
    let lo = start.map_or(0.0, |(u, _)| u);
    let (mut a, mut b) = (lo, 1.0);
    let mut u = lo;
    let mut known = start.map(|(_, d)| d);
    for _ in 0..60 {
        let d = known.take().unwrap_or_else(|| arc.eval(u));
        let f = d.y[0] - s;
        if f.abs() <= 1e-14 {
            return (d.d1[0] > 0.0).then_some((u, d));
        }
        if f < 0.0 {
            a = u;
        } else {
            b = u;
        }
        let mut next = if d.d1[0] > 0.0 {
            u - f / d.d1[0]
        } else {
            f64::NAN
        };
        if !(next > a && next < b) {
            next = 0.5 * (a + b);
        }
        if (next - u).abs() <= 1e-15 {
            let d = arc.eval(next);
            return (d.d1[0] > 0.0).then_some((next, d));
        }
        u = next;
    }
    let d = arc.eval(u);
    (d.d1[0] > 0.0 && (d.y[0] - s).abs() < 1e-9).then_some((u, d))
}
