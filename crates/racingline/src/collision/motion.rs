//! The certified motion check on the straight joint-space segment (module docs of [`crate::collision`],
//! "The certified motion check"): conservative advancement after Schwarzer, Saha and Latombe (IEEE T-RO
//! 21(3), 2005), with a displacement bound per moving solid, `D_i = Σ_j R_ij |Δq_j|`, from the solid's own
//! joint reaches `R_ij` ([`CollisionModel::body_rates`]); the whole arm's `D = Σ_j R_j |Δq_j|` with
//! `R_j = max_i R_ij` is the planner's metric ([`CollisionModel::displacement_bound`]).
//!
//! **Per-solid advancement.** A moving solid `i` moves no point more than `D_i · Δt` over the fraction
//! `Δt` of the segment, so a pair of it and a static solid at distance `d` keeps the margin `m` for
//! `Δt ≤ (d − m)/D_i`, and a pair of two moving solids for `Δt ≤ (d − m)/(D_i + D_k)`. The next sample
//! is taken at the smallest of these over the *groups* — each moving solid against every static solid,
//! each checked moving pair — so a slow solid close to an obstacle (the lower arm under a board while
//! the wrist turns) no longer stops the whole arm at the wrist's speed. Each group's slack `d − m` is
//! computed only up to the slack that could still set the step (`D_g` times the smallest step found so
//! far), a lower bound that keeps the step and the clearance bound valid.

use super::model::{mode_index, CollisionModel, Contact, Mode};
use crate::kinematics::Joints;

/// Slack below which a motion is refused rather than crept along, m (0.1 mm above the margin).
pub const MOTION_TOLERANCE: f64 = 1e-4;

/// Where a motion first comes closer than the margin (or within [`MOTION_TOLERANCE`] of it).
#[derive(Debug, Clone, PartialEq)]
pub struct MotionContact {
    /// Fraction of the segment, 0 at `q0`, 1 at `q1`.
    pub fraction: f64,
    /// The configuration there.
    pub q: Joints,
    /// The closest pair there and its distance.
    pub contact: Contact,
}

/// Largest slack a step looks for, m: beyond this the step length is capped (keeps the distance queries'
/// search radius, and so their cost, bounded).
pub(crate) const SLACK_CAP: f64 = 0.25;

/// One sample of the per-solid advancement: the largest safe step (fraction of the segment) and the
/// smallest group slack with its pair (`""` names when every group is at its cut-off).
pub(crate) struct Advance<'a> {
    pub step: f64,
    pub low: (f64, &'a str, &'a str),
}

/// How far the points of a group (a moving solid, or a pair of them) can move over a step `τ` (fraction of
/// the segment) from the current sample: at most `rate · τ` (the solid's joint reaches `R_ij`) and at most
/// `lin · τ + grow · τ²/2` (its distances from the joint axes at the sample, `lin`, and how fast these
/// distances can grow, `grow`; see [`CollisionModel::check_motion_counted`]).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Group {
    pub rate: f64,
    pub lin: f64,
    pub grow: f64,
}

impl Group {
    /// The bound on the displacement over a step `τ`, m.
    pub fn moved(&self, tau: f64) -> f64 {
        (self.rate * tau).min(self.lin * tau + 0.5 * self.grow * tau * tau)
    }

    /// The largest step over which the displacement bound stays within the slack `s` (infinite for a
    /// group that does not move).
    pub fn step(&self, s: f64) -> f64 {
        let by_rate = s / self.rate;
        let root = (self.lin * self.lin + 2.0 * self.grow * s).sqrt();
        let by_axes = 2.0 * s / (self.lin + root);
        match (self.rate > 0.0, self.lin + root > 0.0) {
            (true, true) => by_rate.max(by_axes),
            (true, false) => by_rate,
            (false, true) => by_axes,
            (false, false) => f64::INFINITY,
        }
    }
}

impl CollisionModel {
    /// `D(Δq) = Σ_j R_j |Δq_j|`: a bound on how far any point of any moving solid moves between two
    /// configurations `Δq` apart on a straight joint-space segment, m.
    pub fn displacement_bound(&self, q0: &Joints, q1: &Joints) -> f64 {
        (0..6).map(|j| self.reach[j] * (q1[j] - q0[j]).abs()).sum()
    }

    /// `R_ij`: for each moving solid `i` and joint `j`, a bound on the distance from the joint's axis of
    /// any point of the solid (0 when the solid does not ride beyond the joint). In the joint's own frame
    /// (which turns about the axis, so the axis stays put) a point is `o + v`, `o` the next joint's origin
    /// — or the solid's own offset when it rides on this joint — and `v` the rest; its distance from the
    /// axis is at most the part of `o` across the axis plus `|v|`, which is at most the lengths of the
    /// origins further out (rotations keep lengths) plus the solid's offset and reach about its frame.
    pub(crate) fn body_rates(&self) -> Vec<[f64; 6]> {
        let tv = |k: usize| {
            if k < 6 {
                self.chain.joints[k].origin.translation.vector
            } else {
                self.chain.tip.translation.vector
            }
        };
        self.moving
            .iter()
            .map(|b| {
                std::array::from_fn(|j| {
                    if b.frame <= j {
                        return 0.0;
                    }
                    let axis = self.chain.joints[j].axis.into_inner();
                    let across = |v: nalgebra::Vector3<f64>| (v - axis * axis.dot(&v)).norm();
                    let o = b.offset.translation.vector;
                    if b.frame == j + 1 {
                        across(o) + b.geom.reach()
                    } else {
                        // From joint j+1 (frame j+1) out to the body's frame b.frame.
                        let rest: f64 = (j + 2..b.frame).map(|k| tv(k).norm()).sum();
                        across(tv(j + 1)) + rest + o.norm() + b.geom.reach()
                    }
                })
            })
            .collect()
    }

    /// Checks the straight joint-space segment from `q0` to `q1` in `mode`; cannot miss a collision
    /// (module docs). `Ok(c)`: every checked pair keeps at least the margin all along, and `c` (≥ margin) is
    /// a certified lower bound on the clearance along the segment; `Err`: the first sample found within the
    /// margin (or within [`MOTION_TOLERANCE`] of it).
    pub fn check_motion(&self, q0: &Joints, q1: &Joints, mode: Mode) -> Result<f64, MotionContact> {
        self.check_motion_counted(q0, q1, mode, &mut 0)
    }

    /// [`CollisionModel::check_motion`], adding the number of configurations it queried (distance queries
    /// of the advancement) to `samples`.
    pub(crate) fn check_motion_counted(
        &self,
        q0: &Joints,
        q1: &Joints,
        mode: Mode,
        samples: &mut usize,
    ) -> Result<f64, MotionContact> {
        let m = self.settings.margin;
        let mi = mode_index(mode);
        let dq: [f64; 6] = std::array::from_fn(|j| (q1[j] - q0[j]).abs());
        let ids = &self.by_mode[mi];
        let pairs = &self.self_slots[mi];
        let mut solid = self.solid_groups(ids, &dq);
        let reach: Vec<f64> = ids.iter().map(|&i| self.moving[i].geom.reach()).collect();
        let mut groups = vec![Group::default(); ids.len() + pairs.len()];
        let at = |t: f64| -> Joints { std::array::from_fn(|j| q0[j] + t * (q1[j] - q0[j])) };
        let (mut low, mut low_next) = (vec![0.0; groups.len()], vec![0.0; groups.len()]);
        let mut probe = |t: f64, low: &mut [f64], groups: &mut [Group]| {
            let q = at(t);
            *samples += 1;
            let frames = self.frames(&q);
            self.axis_distances(&frames, ids, &reach, &dq, &mut solid);
            groups[..ids.len()].copy_from_slice(&solid);
            for (k, &(x, y)) in pairs.iter().enumerate() {
                let (a, b) = (&solid[x], &solid[y]);
                groups[ids.len() + k] = Group {
                    rate: a.rate + b.rate,
                    lin: a.lin + b.lin,
                    grow: a.grow + b.grow,
                };
            }
            let a = self.advance(&frames, mode, groups, 1.0 - t, low);
            let (s, x, y) = a.low;
            if s < MOTION_TOLERANCE {
                return Err(MotionContact {
                    fraction: t,
                    q,
                    contact: Contact {
                        a: x.to_string(),
                        b: y.to_string(),
                        distance: (m + s).max(0.0),
                    },
                });
            }
            Ok(a.step)
        };
        let mut t = 0.0;
        let mut step = probe(0.0, &mut low, &mut groups)?;
        let mut lower = f64::INFINITY;
        let mut ahead = groups.clone();
        while t < 1.0 {
            let next = (t + step).min(1.0);
            let step_next = probe(next, &mut low_next, &mut ahead)?;
            // Between the samples group g moves at most M = the larger of its bounds over the step from
            // either end, and at most the fraction x/Δ of M over a part x of it (each bound is the smaller
            // of a linear and a convex function of the step, zero at zero): its slack stays at least
            // (low + low_next − M)/2, and at least low − M from the first sample (the step keeps that ≥ 0).
            let span = next - t;
            for (g, (x, y)) in groups.iter().zip(&ahead).enumerate() {
                let (a, b) = (low[g], low_next[g]);
                let moved = x.moved(span).max(y.moved(span));
                let fwd = a - x.moved(span);
                let both = 0.5 * (a + b - moved);
                lower = lower.min(fwd.max(both).max(0.0).min(a.min(b)));
            }
            t = next;
            step = step_next;
            std::mem::swap(&mut low, &mut low_next);
            std::mem::swap(&mut groups, &mut ahead);
        }
        Ok(m + lower.min(SLACK_CAP))
    }

    /// Per moving solid `ids[k]` of a segment with joint motions `dq`: its group with the whole-segment
    /// displacement `rate = Σ_j R_ij |Δq_j|` and the growth rate of its axis distances,
    /// `grow = Σ_j |Δq_j| Σ_{k>j} R_ik |Δq_k|` (joints beyond j move its points relative to axis j;
    /// joint j itself and those before it keep that distance); `lin` is set per sample
    /// ([`CollisionModel::axis_distances`]).
    fn solid_groups(&self, ids: &[usize], dq: &[f64; 6]) -> Vec<Group> {
        ids.iter()
            .map(|&i| {
                let r = &self.rates[i];
                Group {
                    rate: (0..6).map(|j| r[j] * dq[j]).sum(),
                    lin: 0.0,
                    grow: (0..6)
                        .map(|j| dq[j] * (j + 1..6).map(|k| r[k] * dq[k]).sum::<f64>())
                        .sum(),
                }
            })
            .collect()
    }

    /// The groups of the moving solids of `mode` at the point `t` of the segment `q0 → q1` (tests).
    #[cfg(test)]
    pub(crate) fn groups_at(&self, q0: &Joints, q1: &Joints, mode: Mode, t: f64) -> Vec<Group> {
        let dq: [f64; 6] = std::array::from_fn(|j| (q1[j] - q0[j]).abs());
        let ids = &self.by_mode[mode_index(mode)];
        let mut g = self.solid_groups(ids, &dq);
        let reach: Vec<f64> = ids.iter().map(|&i| self.moving[i].geom.reach()).collect();
        let q: Joints = std::array::from_fn(|j| q0[j] + t * (q1[j] - q0[j]));
        self.axis_distances(&self.frames(&q), ids, &reach, &dq, &mut g);
        g
    }

    /// Sets `lin` of each solid's group: `Σ_j |Δq_j| r_ij` with `r_ij` the distance of solid `i` from
    /// joint j's axis at the sample (its local origin's distance plus its reach about it; never more
    /// than `R_ij`).
    fn axis_distances(
        &self,
        frames: &[nalgebra::Isometry3<f64>; 8],
        ids: &[usize],
        reach: &[f64],
        dq: &[f64; 6],
        solid: &mut [Group],
    ) {
        let axes: [(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>); 6] = std::array::from_fn(|j| {
            let f = &frames[j + 1];
            (f.translation.vector, f.rotation * self.chain.joints[j].axis.into_inner())
        });
        for ((&i, g), rho) in ids.iter().zip(solid.iter_mut()).zip(reach) {
            let b = &self.moving[i];
            let c = (frames[b.frame] * b.offset).translation.vector;
            g.lin = (0..b.frame.min(6))
                .map(|j| {
                    let (o, a) = &axes[j];
                    let r = (c - o).cross(a).norm() + rho;
                    dq[j] * r.min(self.rates[i][j])
                })
                .sum();
        }
    }
}
