//! The configuration queries of [`CollisionModel`]: the boolean fast path [`CollisionModel::collides`],
//! [`CollisionModel::check`] (its first pair with the distance), [`CollisionModel::clearance`] and the
//! slack the certified checks advance by. The moving solids are posed once per query into a buffer on
//! the stack (no allocation for up to [`STACK_SOLIDS`] solids).

use nalgebra::Isometry3;
use parry3d_f64::math::Pose;

use super::engine::{self, Aabb};
use super::model::{mode_index, Clearance, CollisionModel, Contact, Mode, Other};
use super::motion::{Advance, Group, MOTION_TOLERANCE, SLACK_CAP};
use crate::kinematics::Joints;

/// A moving solid posed at a configuration: its index in the model, pose and world box.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Posed {
    pub i: usize,
    pub pose: Pose,
    pub aabb: Aabb,
}

/// Moving solids posed on the stack; models with more use a heap buffer.
const STACK_SOLIDS: usize = 16;

const UNPOSED: Posed = Posed {
    i: 0,
    pose: Pose::IDENTITY,
    aabb: Aabb {
        mins: [0.0; 3],
        maxs: [0.0; 3],
    },
};

impl CollisionModel {
    /// Calls `f` with the moving solids of `mode` posed at `q`, in the order of `by_mode` (the slots of
    /// `self_slots`).
    pub(crate) fn with_posed<R>(&self, q: &Joints, mode: Mode, f: impl FnOnce(&[Posed]) -> R) -> R {
        self.with_posed_at(&self.frames(q), mode, f)
    }

    /// [`CollisionModel::with_posed`] at the robot frames `frames` ([`CollisionModel::frames`]).
    pub(crate) fn with_posed_at<R>(
        &self,
        frames: &[Isometry3<f64>; 8],
        mode: Mode,
        f: impl FnOnce(&[Posed]) -> R,
    ) -> R {
        let ids = &self.by_mode[mode_index(mode)];
        let pose = |out: &mut [Posed]| {
            for (o, &i) in out.iter_mut().zip(ids) {
                let b = &self.moving[i];
                let p = engine::pose(&(frames[b.frame] * b.offset));
                *o = Posed {
                    i,
                    pose: p,
                    aabb: b.geom.aabb(&p),
                };
            }
        };
        if ids.len() <= STACK_SOLIDS {
            let mut buf = [UNPOSED; STACK_SOLIDS];
            pose(&mut buf[..ids.len()]);
            f(&buf[..ids.len()])
        } else {
            let mut buf = vec![UNPOSED; ids.len()];
            pose(&mut buf);
            f(&buf)
        }
    }

    /// Whether some checked pair is closer than the margin at `q` — the boolean fast path: intersection
    /// tests of the solids grown by the margin, the first hit ends it, no distance is computed.
    pub fn collides(&self, q: &Joints, mode: Mode) -> bool {
        self.with_posed(q, mode, |posed| self.first_within(posed, mode).is_some())
    }

    /// The first checked pair closer than the margin at `q` with its distance (`None`: `q` is free with
    /// the margin). The pair is found as by [`CollisionModel::collides`]; only its distance is computed.
    pub fn check(&self, q: &Joints, mode: Mode) -> Option<Contact> {
        let m = self.settings.margin;
        let (i, other, p, po) = self.with_posed(q, mode, |posed| self.first_within(posed, mode))?;
        let b = &self.moving[i];
        let (name, geom) = match other {
            Other::Floor => ("floor", &self.floor_geom),
            Other::Fixed(f) => (self.fixed[f].name.as_str(), &self.fixed[f].geom),
            Other::Moving(j) => (self.moving[j].name.as_str(), &self.moving[j].geom),
        };
        let d = b
            .geom
            .distance_upto(&p, geom, &po, 2.0 * m + 1e-9)
            .unwrap_or(m);
        Some(Contact {
            a: b.name.clone(),
            b: name.to_string(),
            distance: d.min(m),
        })
    }

    /// The first pair within the margin: moving solid, the other solid, and their poses. Order: every
    /// solid against the floor (the cheapest test and, at random configurations, the likeliest hit), then
    /// each solid against the static solids near its box, then the moving pairs.
    fn first_within(&self, posed: &[Posed], mode: Mode) -> Option<(usize, Other, Pose, Pose)> {
        let m = self.settings.margin;
        let nf = self.fixed.len();
        if let Some(fp) = &self.floor {
            for s in posed {
                if !self.skip[s.i][nf]
                    && self.moving[s.i].geom.within(&s.pose, &self.floor_geom, fp)
                {
                    return Some((s.i, Other::Floor, s.pose, *fp));
                }
            }
        }
        for s in posed {
            let (i, b) = (s.i, &self.moving[s.i]);
            let mut found = None;
            self.tree.near(&s.aabb, m, |f| {
                if found.is_none() && !self.skip[i][f] {
                    let fx = &self.fixed[f];
                    if b.geom.within(&s.pose, &fx.geom, &fx.pose) {
                        found = Some(f);
                    }
                }
            });
            if let Some(f) = found {
                return Some((i, Other::Fixed(f), s.pose, self.fixed[f].pose));
            }
        }
        for &(x, y) in &self.self_slots[mode_index(mode)] {
            let (pi, pj) = (&posed[x], &posed[y]);
            // Boxes farther apart than the margin hold solids farther apart (at margin 0, touching
            // boxes still need the test).
            if pi.aabb.distance(&pj.aabb) > m {
                continue;
            }
            if self.moving[pi.i]
                .geom
                .within(&pi.pose, &self.moving[pj.i].geom, &pj.pose)
            {
                return Some((pi.i, Other::Moving(pj.i), pi.pose, pj.pose));
            }
        }
        None
    }

    /// The smallest distance over the checked pairs at `q` and the pair that has it (exact up to the
    /// library's tolerance; 0 in contact).
    pub fn clearance(&self, q: &Joints, mode: Mode) -> Clearance {
        let (s, a, b) = self.slack(q, mode, 0.0, 1.0, f64::INFINITY);
        Clearance {
            distance: s,
            a: a.to_string(),
            b: b.to_string(),
        }
    }

    /// `min_p (d_p − margin)/w_p` over the checked pairs (`w` = 1 against static solids, `w_self` between
    /// moving ones), at most `cap`, with the pair that attains it (`("", "")` when nothing is below `cap`).
    pub(crate) fn slack(
        &self,
        q: &Joints,
        mode: Mode,
        margin: f64,
        w_self: f64,
        cap: f64,
    ) -> (f64, &str, &str) {
        self.with_posed(q, mode, |posed| {
            self.slack_posed(posed, mode, margin, w_self, cap)
        })
    }

    fn slack_posed<'s>(
        &'s self,
        posed: &[Posed],
        mode: Mode,
        margin: f64,
        w_self: f64,
        cap: f64,
    ) -> (f64, &'s str, &'s str) {
        let mut best = (cap, "", "");
        let nf = self.fixed.len();
        for s in posed {
            let (p, bb, b) = (&s.pose, &s.aabb, &self.moving[s.i]);
            if let Some(fp) = &self.floor {
                if !self.skip[s.i][nf] {
                    if let Some(d) = b
                        .geom
                        .distance_upto(p, &self.floor_geom, fp, margin + best.0)
                    {
                        best = (d - margin, &b.name, "floor");
                    }
                }
            }
            let check = |f: usize, best: &mut (f64, &'s str, &'s str)| {
                let fx = &self.fixed[f];
                if self.skip[s.i][f] || bb.distance(&fx.aabb) >= margin + best.0 {
                    return;
                }
                if let Some(d) = b.geom.distance_upto(p, &fx.geom, &fx.pose, margin + best.0) {
                    *best = (d - margin, b.name.as_str(), fx.name.as_str());
                }
            };
            if best.0.is_finite() {
                self.each_near(bb, margin + best.0, |f| check(f, &mut best));
            } else {
                (0..nf).for_each(|f| check(f, &mut best));
            }
        }
        for &(x, y) in &self.self_slots[mode_index(mode)] {
            let (pi, pj) = (&posed[x], &posed[y]);
            let limit = margin + w_self * best.0;
            if pi.aabb.distance(&pj.aabb) >= limit {
                continue;
            }
            let (a, b) = (&self.moving[pi.i], &self.moving[pj.i]);
            if let Some(d) = a.geom.distance_upto(&pi.pose, &b.geom, &pj.pose, limit) {
                best = ((d - margin) / w_self, &a.name, &b.name);
            }
        }
        best
    }

    /// One sample of the per-solid advancement (`motion.rs`) at the robot frames `frames`: `groups[g]`
    /// bounds how far group `g` (the moving solids of `mode` in slot order, then `self_slots`) moves over a
    /// step, `left` is the fraction of the segment still ahead. Writes each group's slack `d − margin` (m)
    /// into `low`, computed up to `clamp(D_g(step), 2 tol, SLACK_CAP)` with `step` the smallest step found
    /// so far (a lower bound beyond that), and returns the step (`left` at most, each group's
    /// [`Group::step`] at most) and the smallest slack with its pair.
    pub(crate) fn advance(
        &self,
        frames: &[Isometry3<f64>; 8],
        mode: Mode,
        groups: &[Group],
        left: f64,
        low: &mut [f64],
    ) -> Advance<'_> {
        self.with_posed_at(frames, mode, |posed| {
            self.advance_posed(posed, mode, groups, left, low)
        })
    }

    fn advance_posed<'s>(
        &'s self,
        posed: &[Posed],
        mode: Mode,
        groups: &[Group],
        left: f64,
        low: &mut [f64],
    ) -> Advance<'s> {
        let m = self.settings.margin;
        let nf = self.fixed.len();
        let mut step = left;
        let mut out_low = (f64::INFINITY, "", "");
        let cutoff = |g: &Group, step: f64| g.moved(step).clamp(2.0 * MOTION_TOLERANCE, SLACK_CAP);
        let mut settle = |g: usize, s: f64, a: &'s str, b: &'s str, step: &mut f64| {
            low[g] = s;
            *step = step.min(groups[g].step(s));
            if s < out_low.0 {
                out_low = (s, a, b);
            }
        };
        for (g, s) in posed.iter().enumerate() {
            let (p, bb, b) = (&s.pose, &s.aabb, &self.moving[s.i]);
            let mut best = (cutoff(&groups[g], step), "");
            if let Some(fp) = &self.floor {
                if !self.skip[s.i][nf] {
                    if let Some(d) = b.geom.distance_upto(p, &self.floor_geom, fp, m + best.0) {
                        best = (d - m, "floor");
                    }
                }
            }
            self.each_near(bb, m + best.0, |f| {
                let fx = &self.fixed[f];
                if self.skip[s.i][f] || bb.distance(&fx.aabb) >= m + best.0 {
                    return;
                }
                if let Some(d) = b.geom.distance_upto(p, &fx.geom, &fx.pose, m + best.0) {
                    best = (d - m, fx.name.as_str());
                }
            });
            settle(g, best.0, b.name.as_str(), best.1, &mut step);
        }
        let k0 = posed.len();
        for (k, &(x, y)) in self.self_slots[mode_index(mode)].iter().enumerate() {
            let (pi, pj) = (&posed[x], &posed[y]);
            let (a, b) = (&self.moving[pi.i], &self.moving[pj.i]);
            let mut s = cutoff(&groups[k0 + k], step);
            if pi.aabb.distance(&pj.aabb) < m + s {
                if let Some(d) = a.geom.distance_upto(&pi.pose, &b.geom, &pj.pose, m + s) {
                    s = d - m;
                }
            }
            settle(k0 + k, s, &a.name, &b.name, &mut step);
        }
        Advance {
            step,
            low: out_low,
        }
    }

    /// Calls `f` with each static solid whose box lies within `r` of `bb`, listed first (so that `f`
    /// may tighten its own cut-off while the hierarchy is not borrowed).
    fn each_near(&self, bb: &Aabb, r: f64, mut f: impl FnMut(usize)) {
        let mut cands = [0usize; 64];
        let mut n = 0;
        let mut more = Vec::new();
        self.tree.near(bb, r, |k| {
            if n < cands.len() {
                cands[n] = k;
                n += 1;
            } else {
                more.push(k);
            }
        });
        cands[..n].iter().chain(&more).for_each(|&k| f(k));
    }
}
