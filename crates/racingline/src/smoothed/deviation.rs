//! How far a tool pose is outside the neighbourhood of the Smoothed RBA's task ([`SmoothTask::deviation`]):
//! the guard the search keeps its paths inside at the arc samples, and the final check of the returned
//! path at every output sample (Section 6.3.1: the via points lie in their neighbourhoods, the path
//! between them must too).
//!
//! # Contours: the neighbourhood of Definition 12, as the independent verifier reads it
//! The point being processed is the nominal point nearest to the tool tip. The tip's offset in its frame
//! `M_w` must lie in the disk's true shape: in the plane (Y_w, Z_w) within the radius, off the plane (X_w)
//! within [`Neighbourhood::plane`] ([`PLANE_TOLERANCE`] for a disk). The orientation must lie in the window
//! — all three angles `a`, `b`, `c` (`b`, `c` modulo a turn) — in the frame of the nearest point, or of
//! another point whose disk holds the tip: the candidates are the points within the disk's radius (arc
//! length) of the nearest one, on the grid of the verifier (`verify::tasks::check_pose`: steps of at most
//! 0.2 mm), so that a pose the guard accepts is one the verifier accepts (the guard's candidates are a
//! subset of the verifier's, with the same frames). At a sharp corner among them (the tangent jumps) the
//! frame may be any one turning about the normal from the incoming to the outgoing tangent (the knife turns
//! on the spot, the corner rule of [`SmoothTask::discretise_at`]).
//!
//! The case-study files of the dissertation ([`SmoothTask::case_study`]) keep the discretised model their
//! figures were measured with: between the vias a ball of the disk's radius and `a`, `b` in the nearest
//! frame; `c` at the vias only (a sharp corner's via window spans both tangents, and the spline spreads the
//! knife's turn over the neighbouring intervals — measured: with `c` guarded between the vias the
//! rectangle case study reaches 36.7 % at 27 000 evaluations instead of 91.1 %). Plans use the check above.
//!
//! An earlier version measured a disk as a ball and left `c` out; the independent verifier found both
//! (docs/verify.md, *Findings*).

use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};

#[cfg(doc)]
use super::task::Neighbourhood;
use super::task::{NominalPath, SmoothTask};
use crate::geometry::{Contour, Point};
use crate::task::angles_of;

/// The tool tip's largest offset off a disk relaxation's plane, m: 0.15 mm, under a third of the
/// independent verifier's allowance (`verify::tasks::PLANE_SLACK`, 0.5 mm) and above what the start paths
/// through the planner's via points leave the plane by on the example jobs (up to 0.104 mm, docs/verify.md).
pub const PLANE_TOLERANCE: f64 = 1.5e-4;

/// Frames tried across a sharp corner's turn (every 1/FAN of it), as the verifier does.
const FAN: usize = 16;

/// Largest spacing of the candidate points along the path, m (the verifier's grid).
const GRID: f64 = 2e-4;

/// How far `v` lies outside `[lo, hi]` (0 inside); with `periodic`, `v` modulo 2π (spans below a turn).
pub(super) fn excess(v: f64, [lo, hi]: [f64; 2], periodic: bool) -> f64 {
    let tau = std::f64::consts::TAU;
    if periodic && hi - lo >= tau - 1e-12 {
        return 0.0;
    }
    let v = if periodic {
        let mid = 0.5 * (lo + hi);
        mid + (v - mid + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI
    } else {
        v
    };
    (lo - v).max(v - hi).max(0.0)
}

/// A frame `M_w` with the same normal `x` and the tangent `z` (projected into the plane ⟂ x).
fn frame_with(x: &Vector3<f64>, z: &Vector3<f64>) -> Matrix3<f64> {
    let z = (z - x * x.dot(z)).normalize();
    Matrix3::from_columns(&[*x, z.cross(x), z])
}

impl SmoothTask {
    /// How far a flange pose (with the tool tip at `R` along its z axis for contours) is outside the
    /// neighbourhood (module documentation): `(position excess m, angle excess rad)`, both 0 when inside.
    pub fn deviation(&self, flange: &Isometry3<f64>) -> (f64, f64) {
        match &self.path {
            NominalPath::Contour { contour, k0, dir } => {
                self.contour_deviation(contour, *k0, *dir, flange)
            }
            NominalPath::Arc {
                isocentre: centre,
                axis,
                start: first,
                sweep,
            } => {
                let (h, start) = (&self.hood, first);
                let z = flange.rotation * Vector3::z();
                let v = flange.translation.vector - centre;
                let dist = v.norm();
                let pos = (h.length[0] - dist).max(dist - h.length[1]).max(0.0);
                // Angle of the source direction from the nominal arc (its plane and its ends).
                let dir = v / dist;
                let inplane = dir - axis * axis.dot(&dir);
                let phi =
                    axis.dot(&start.cross(&inplane)).atan2(start.dot(&inplane)) * sweep.signum();
                let phi_c = phi.clamp(0.0, sweep.abs());
                let (_, m) = self.frame(phi_c / sweep.abs());
                let nominal_dir = m.column(0).into_owned();
                let cone = h.cone.unwrap_or(0.0);
                let dev_pos = dir.dot(&nominal_dir).clamp(-1.0, 1.0).acos();
                let dev_axis = (-z).dot(&nominal_dir).clamp(-1.0, 1.0).acos();
                (pos, (dev_pos.max(dev_axis) - cone).max(0.0))
            }
        }
    }

    /// The window excess of the orientation `r` in frame `m` (all three angles).
    fn window_excess(&self, r: &UnitQuaternion<f64>, m: &Matrix3<f64>) -> f64 {
        let w = &self.hood.window;
        let [a, b, c] = angles_of(r, m);
        excess(a, w[0], false)
            .max(excess(b, w[1], true))
            .max(excess(c, w[2], true))
    }

    /// The tip offset `tip − p` in frame `m`: whether it lies in the disk (in-plane radius, plane).
    fn holds(&self, p: &Point, m: &Matrix3<f64>, tip: &Vector3<f64>) -> bool {
        let d = m.transpose() * (tip - p);
        d.y.hypot(d.z) <= self.hood.radius * (1.0 + 1e-12) && d.x.abs() <= self.hood.plane
    }

    fn contour_deviation(
        &self,
        contour: &Contour,
        k0: f64,
        dir: f64,
        flange: &Isometry3<f64>,
    ) -> (f64, f64) {
        let h = &self.hood;
        let tip = flange.translation.vector + flange.rotation * Vector3::z() * h.nominal_length;
        let kk = contour.param_of(&tip);
        let k = ((kk - k0) * dir).rem_euclid(1.0);
        let (p, m) = self.frame(k);
        let d = m.transpose() * (tip - p);
        if self.case_study {
            let [a, b, _] = angles_of(&flange.rotation, &m);
            let ang = excess(a, h.window[0], false).max(excess(b, h.window[1], true));
            return ((d.norm() - h.radius).max(0.0), ang);
        }
        let pos = (d.y.hypot(d.z) - h.radius)
            .max(d.x.abs() - h.plane)
            .max(0.0);
        let mut ang = self.window_excess(&flange.rotation, &m);
        let length = contour.length();
        if ang == 0.0 || length <= 0.0 || h.radius <= 0.0 {
            return (pos, ang);
        }
        // Other points whose disk holds the tip: the verifier's grid within the radius, nearest first.
        let n = ((h.radius / GRID).ceil() as usize).min(50);
        let frac = |j: f64| {
            if n == 0 {
                0.0
            } else {
                j / n as f64 * h.radius / length
            }
        };
        for i in 1..=n {
            for s in [-1.0, 1.0] {
                let (pj, mj) = self.frame(k + frac(s * i as f64));
                if self.holds(&pj, &mj, &tip) {
                    ang = ang.min(self.window_excess(&flange.rotation, &mj));
                    if ang == 0.0 {
                        return (pos, 0.0);
                    }
                }
            }
        }
        // Sharp corners within the radius whose disk holds the tip: the fan of frames.
        for kc in self.corners(k, h.radius / length) {
            let (pc, mc) = self.frame(kc);
            if !self.holds(&pc, &mc, &tip) {
                continue;
            }
            for f in self.fan(kc) {
                ang = ang.min(self.window_excess(&flange.rotation, &f));
                if ang == 0.0 {
                    return (pos, 0.0);
                }
            }
        }
        (pos, ang)
    }

    /// Parameters (path `k`, within `span` of `k`) of the sharp corners: the joints between pieces of the
    /// curve where the tangent jumps (by more than 1e-4 rad, the verifier's threshold).
    fn corners(&self, k: f64, span: f64) -> Vec<f64> {
        let NominalPath::Contour { contour, k0, dir } = &self.path else {
            return vec![];
        };
        let total = contour.length();
        let mut out = Vec::new();
        let (mut acc, mut first, mut last) = (0.0, None, None::<Point>);
        let mut push = |acc: f64, t_in: &Point, t_out: &Point| {
            if t_in.dot(t_out).clamp(-1.0, 1.0).acos() > 1e-4 {
                let kc = ((acc / total - k0) * dir).rem_euclid(1.0);
                let delta = (kc - k + 0.5).rem_euclid(1.0) - 0.5;
                if delta.abs() < span {
                    out.push(k + delta);
                }
            }
        };
        for piece in contour.pieces() {
            let l = piece.length();
            if l <= 1e-12 {
                continue;
            }
            let t0 = piece.tangent(0.0);
            match &last {
                Some(t) => push(acc, t, &t0),
                None => first = Some(t0),
            }
            last = Some(piece.tangent(l));
            acc += l;
        }
        if let (Some(t_in), Some(t_out)) = (last, first) {
            push(0.0, &t_in, &t_out);
        }
        out
    }

    /// The frames at a sharp corner `kc`, turning about the normal from the incoming to the outgoing
    /// tangent.
    fn fan(&self, kc: f64) -> Vec<Matrix3<f64>> {
        let (_, before) = self.frame(kc - 1e-9);
        let (_, after) = self.frame(kc + 1e-9);
        let x = before.column(0).into_owned();
        let (zb, za) = (before.column(2).into_owned(), after.column(2).into_owned());
        let theta = x.dot(&zb.cross(&za)).atan2(zb.dot(&za));
        (0..=FAN)
            .map(|i| {
                let (s, c) = (theta * i as f64 / FAN as f64).sin_cos();
                frame_with(&x, &(zb * c + x.cross(&zb) * s))
            })
            .collect()
    }
}

#[cfg(test)]
#[path = "deviation_tests.rs"]
mod tests;
