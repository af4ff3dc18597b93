//! The led start path of a plan's task: the knife's heading follows the contour's tangent smoothed along
//! the path, instead of the tangent itself.
//!
//! # Why
//! The start path puts every via at the entry's variables, so the knife's heading (its turn about the
//! surface normal) is the tangent's. Where the tangent turns abruptly — a sharp corner of a polyline, the
//! start of a small fillet or of a slot's end — a spline through those vias either overshoots the window of
//! `c` between the vias (few vias) or turns A6 from rest at the tangent's full rate within one short via
//! interval (many vias: the acceleration grows as the interval shrinks). Neither is repaired by adding vias.
//!
//! # The led heading
//! With [`SmoothTask::lead`] = `L` > 0 (m), the via at arc length `s` takes the frame whose tangent is the
//! mean of the contour's tangent over `[s − L/2, s + L/2]` under a triangular weight (shrunk near the entry
//! and the exit so that both keep the entry's variables). The entry's variables are held in that frame and
//! blended toward the middle of the neighbourhood (cosine ramps from the entry and to the exit): the angle
//! `c` over the first and the last `L` of the path, so that the lead has the window's whole half-width on
//! either side; the tip offset and the angles `a`, `b` over the first and the last [`BLEND`] of the path
//! (at least `L`). The pose is then read in the via's own frame; every via stays inside its neighbourhood
//! shrunk by [`super::GUARD_MARGIN`] (clamped).
//!
//! # Why the blend
//! Component2 puts entries on the boundary of their relaxation (the planner pulls them to 94 % of it,
//! `plan::effective::ENTRY_MARGIN`), a start path that keeps the entry's variables all round keeps that
//! pose in the moving frame: 1 % inside the guard (95 %) at every sample, and the entry's tilt turned
//! with the tangent round the whole contour. Measured on the plastic cover's border (60 mm fillets at
//! 0.1 m/s, entries with the tip 2.8 mm along the tangent, `a` = 71°, `c` = ±4.7°): such start paths
//! leave the guard at 44 to 352 vias (the tool 8.5 mm off the board's plane between 44 vias where A4 swings
//! at the far side, `c` beyond its window at every count) or exceed A4's or A6's acceleration bound; the
//! blended ones are feasible at 88 to 352 vias. The middle of the neighbourhood is the dissertation's
//! start (every via at its nominal point and angles); the blend keeps the entry and the exit where
//! Component2 put them and tracked them.

//! # Bounds (a heading `θ` along the path, curvature `κ`, speed `v`)
//! The triangular mean of half-width `h = L/2` is a linear filter with unit weight, so the lead `θ̄ − θ`:
//! - at a sharp corner of turn `Δ` is at most `Δ/2` (at the corner, where the corner's fan of frames
//!   admits any heading between the two tangents), and `Δ (1 − d/h)² / 2` at a distance `d < h` past it;
//! - along a constant curvature is zero (the mean of a linear heading is the heading), and at a jump of the
//!   curvature by `κ` (a fillet's ends) at most `κ h / 6 = κ L / 12`;
//!
//! and the led heading's second derivative along the path is bounded by the weight's: at a corner of turn
//! `Δ`, `|θ̄''| ≤ Δ / h²`, i.e. an angular acceleration of at most `Δ v² / h²` about the normal; at a
//! curvature jump `κ`, `|θ̄''| ≤ κ / h`, i.e. `κ v² / h`. The spline through vias spaced `δ` along the path
//! follows a heading with a bounded second derivative to `O(δ²)`, so doubling the vias converges to the led
//! heading instead of sharpening the knife's turn (the acceleration blow-up of the tangent-following start
//! path). Example: the dashboard's instrument cluster (Δ ≈ 9° every 21 mm, 50 mm/s) with `L` = 20 mm:
//! lead below 4.5° from the corner's disk on, acceleration below 0.16·0.0025/1e-4 ≈ 3.9 rad/s² (A6's bound
//! 17.45); the plastic cover's slot ends (κ = 40 /m, 30 mm/s): lead ≤ 3.8°, ≤ 3.6 rad/s².

use nalgebra::{Matrix3, Vector3};

use super::task::{NominalPath, SmoothTask, Via, ViaVars};
use super::heading::HeadingLimits;
use super::GUARD_MARGIN;
use crate::geometry::Point;
use crate::task::angles_of;

/// Points of the triangular weight on each side of `s` (the mean is a sum over `2 N + 1` tangents).
const N: usize = 12;

/// The fraction of the path over which the tip offset and the angles `a`, `b` blend from the entry's
/// values to the middle of the neighbourhood (and back to the exit's). Measured on the plastic cover's
/// border at 88 vias: blended over `L` = 53 mm alone (two via intervals), the spline rings after the
/// blend and leaves the board's plane by 0.57 mm; over 10 % of the path, 9 µm.
pub const BLEND: f64 = 0.1;

impl SmoothTask {
    /// The led start variables of `via` (module documentation); `None` when the task has no lead, no
    /// given entry, is a case study, or is not a contour.
    pub(super) fn led_start(&self, via: &Via) -> Option<ViaVars> {
        let (NominalPath::Contour { .. }, Some(entry)) = (&self.path, self.entry) else {
            return None;
        };
        if self.lead <= 0.0 || self.case_study {
            return None;
        }
        let len = self.length();
        if len <= 0.0 {
            return None;
        }
        let s = via.k * len;
        let edge = s.min(len - s).max(0.0);
        let h = (0.5 * self.lead).min(edge);
        if h <= 0.0 {
            return Some(entry);
        }
        let x = via.frame.column(0).into_owned();
        let mut z = Vector3::zeros();
        for i in 0..=2 * N {
            let u = (i as f64 - N as f64) / N as f64;
            let w = 1.0 - u.abs();
            let (_, m) = self.frame(via.k + u * h / len);
            z += m.column(2) * w;
        }
        let z = z - x * x.dot(&z);
        if z.norm() < 1e-9 {
            return None;
        }
        let z = z.normalize();
        let led = Matrix3::from_columns(&[x, z.cross(&x), z]);
        Some(self.held(via, &led, entry, edge, None))
    }

    /// The entry's variables blended toward the middle of the neighbourhood (cosine ramps: `c` over the
    /// lead, the rest over [`BLEND`] of the path), held in the frame `led`, read in the via's frame and
    /// clamped into its window shrunk by the guard's margin; `c`: the angle `c` instead of its blend.
    fn held(
        &self,
        via: &Via,
        led: &Matrix3<f64>,
        entry: ViaVars,
        edge: f64,
        c: Option<f64>,
    ) -> ViaVars {
        let len = self.length();
        let hood = via.hood.shrunk(GUARD_MARGIN);
        let ramp = |l: f64| {
            let t = (edge / l.max(1e-12)).min(1.0);
            0.5 * (1.0 - (std::f64::consts::PI * t).cos())
        };
        let (rc, rt) = (ramp(self.lead), ramp(self.lead.max(BLEND * len)));
        let mix = |v: f64, middle: f64, r: f64| v + r * (middle - v);
        let (dy, dz) = (mix(entry[0], 0.0, rt), mix(entry[1], 0.0, rt));
        let angles = [
            mix(entry[2], self.hood.nominal[0], rt),
            mix(entry[3], self.hood.nominal[1], rt),
            c.unwrap_or_else(|| mix(entry[4], self.hood.nominal[2], rc)),
        ];
        // That pose read in the via's frame.
        let offset = led * Vector3::new(0.0, dy, dz);
        let pose = super::task::goal(&(via.point + offset), led, angles, entry[5]);
        let [a, b, c] = angles_of(&pose.rotation, &via.frame);
        let d = via.frame.transpose() * offset;
        let clamp = |v: f64, [lo, hi]: [f64; 2]| v.clamp(lo.min(hi), hi.max(lo));
        [
            d.y,
            d.z,
            clamp(a, hood.window[0]),
            clamp(b, hood.window[1]),
            clamp(c, hood.window[2]),
            entry[5],
        ]
    }

    /// The designed start variables of `via` from the task's designed heading ([`Designed`]).
    pub(super) fn designed_start(&self, via: &Via, designed: &Designed) -> Option<ViaVars> {
        let entry = self.entry?;
        let len = self.length();
        let s = via.k * len;
        let edge = s.min(len - s).max(0.0);
        if edge <= 0.0 {
            return Some(entry);
        }
        Some(self.held(via, &via.frame, entry, edge, Some(designed.c_at(via.k))))
    }

    /// The designed heading of the task ([`super::heading`]): the knife's angle `c` of least max jerk
    /// along the path inside the window shrunk by [`DESIGN_MARGIN`], from the entry's `c` back to it;
    /// `None` without a given entry, for a case study, a path that is not a planar contour, or when the
    /// program has no solution.
    pub(super) fn designed_heading(&self) -> Option<std::sync::Arc<Designed>> {
        let (NominalPath::Contour { k0, dir, .. }, Some(entry)) = (&self.path, self.entry) else {
            return None;
        };
        let limits = self.designed_lead?;
        if self.case_study || self.length() <= 0.0 {
            return None;
        }
        // The same task from the same entry gets the same heading at every via count: solved once.
        let mut key: Vec<u64> = [*k0, *dir, limits.speed, limits.velocity, limits.acceleration]
            .iter()
            .chain(&entry)
            .chain(self.hood.window.iter().flatten())
            .map(|x| x.to_bits())
            .collect();
        key.extend(self.name.bytes().map(u64::from));
        let found = DESIGNED.with(|c| c.borrow().iter().find(|(k, _)| *k == key).map(|(_, d)| d.clone()));
        if let Some(d) = found {
            return d;
        }
        let d = self.solve_designed(entry, limits).map(std::sync::Arc::new);
        DESIGNED.with(|c| {
            let mut c = c.borrow_mut();
            if c.len() >= DESIGNED_KEPT {
                c.remove(0);
            }
            c.push((key, d.clone()));
        });
        d
    }

    /// [`SmoothTask::designed_heading`] solved.
    fn solve_designed(&self, entry: ViaVars, limits: HeadingLimits) -> Option<Designed> {
        let len = self.length();
        let n = ((len / DESIGN_STEP).ceil() as usize).clamp(200, 2000) + 1;
        let frames: Vec<(Point, Matrix3<f64>)> =
            (0..n).map(|i| self.frame(i as f64 / (n - 1) as f64)).collect();
        let x0 = frames[0].1.column(0).into_owned();
        if frames.iter().any(|(_, f)| (f.column(0) - x0).norm() > 1e-6) {
            return None;
        }
        let phi = unwrapped_heading(&frames, &x0);
        let sign = self.c_sign(&frames[0]);
        let nominal = self.hood.nominal[2];
        let [lo, hi] = self.hood.shrunk(GUARD_MARGIN * DESIGN_MARGIN).window[2];
        let (lo, hi) = (lo.min(hi) - nominal, hi.max(lo) - nominal);
        let (lo, hi) = if sign > 0.0 { (lo, hi) } else { (-hi, -lo) };
        let e0 = sign * (entry[4] - nominal);
        // Near the ends the window widens to the entry's angle (Component2 puts entries near the edge).
        let window: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let s = i as f64 / (n - 1) as f64 * len;
                if s.min(len - s) < BLEND * len {
                    (lo.min(e0), hi.max(e0))
                } else {
                    (lo, hi)
                }
            })
            .collect();
        let rates = limits.rates(len / (n - 1) as f64);
        let (theta, _) = super::heading::least_jerk_heading(&phi, &window, (e0, e0), Some(rates))?;
        let c = theta
            .iter()
            .zip(&phi)
            .map(|(t, p)| nominal + sign * (t - p))
            .collect();
        Some(Designed { c })
    }

    /// `+1` when the angle `c` grows with a turn of the frame about its normal (the frame's first
    /// column), else `−1` (the window's convention, read once by a small turn).
    fn c_sign(&self, (p, m): &(Point, Matrix3<f64>)) -> f64 {
        let x = nalgebra::Unit::new_normalize(m.column(0).into_owned());
        let turned = nalgebra::Rotation3::from_axis_angle(&x, 1e-3).matrix() * m;
        let pose = super::task::goal(p, &turned, self.hood.nominal, 0.1);
        let [_, _, c] = angles_of(&pose.rotation, m);
        if c >= self.hood.nominal[2] {
            1.0
        } else {
            -1.0
        }
    }
}

/// The grid step of the designed heading, m (at least 200, at most 2 000 intervals along the path):
/// 31 points on the quarter circle of a 10 mm fillet. At 1 mm the heading through 192 vias of the
/// rectangle in the tests had a 3.6 times larger third difference (0.067 against 0.019 rad).
const DESIGN_STEP: f64 = 0.0005;

/// Designed headings kept per thread (the last ones solved).
const DESIGNED_KEPT: usize = 16;

/// A designed heading (or none) by its task and entry ([`SmoothTask::designed_heading`]).
type Kept = Vec<(Vec<u64>, Option<std::sync::Arc<Designed>>)>;

thread_local! {
    static DESIGNED: std::cell::RefCell<Kept> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The designed heading's window, as a fraction of the guard's: the spline through the vias overshoots
/// the heading between them. Measured on the demo job (plastic cover, rectangle-140x80, one run each
/// on the loaded machine): 0.8 and 1.0 give no feasible designed start path; 0.9, 0.95 and 0.97 give
/// 135.5, 130.9 and 125.3 rad/s³ through 96 vias (the led one: 196.9 through 48).
pub const DESIGN_MARGIN: f64 = 0.95;

/// The designed angle `c` at `n` points uniform in the path parameter `k` ([`SmoothTask::designed_heading`]).
#[derive(Debug, Clone)]
pub struct Designed {
    c: Vec<f64>,
}

impl Designed {
    /// The angle `c` at `k` in `[0, 1]` (linear between the grid points).
    fn c_at(&self, k: f64) -> f64 {
        let last = self.c.len() - 1;
        let x = k.clamp(0.0, 1.0) * last as f64;
        let i = (x.floor() as usize).min(last - 1);
        let f = x - i as f64;
        self.c[i] + f * (self.c[i + 1] - self.c[i])
    }
}

/// The tangent's heading about the normal `x`, unwrapped along the frames (0 at the first).
fn unwrapped_heading(frames: &[(Point, Matrix3<f64>)], x: &Vector3<f64>) -> Vec<f64> {
    let z0 = frames[0].1.column(2).into_owned();
    let y0 = x.cross(&z0);
    let raw = |m: &Matrix3<f64>| {
        let z = m.column(2);
        z.dot(&y0).atan2(z.dot(&z0))
    };
    let mut out = Vec::with_capacity(frames.len());
    let (mut prev, mut acc) = (0.0, 0.0);
    for (_, m) in frames {
        let a = raw(m);
        let mut d = a - prev;
        d -= (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        acc += d;
        prev = a;
        out.push(acc);
    }
    out
}
