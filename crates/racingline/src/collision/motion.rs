//! The certified motion check on the straight joint-space segment (module docs of [`crate::collision`],
//! "The certified motion check"): conservative advancement after Schwarzer, Saha and Latombe (IEEE T-RO
//! 21(3), 2005), with the displacement bound `D = Σ_j R_j |Δq_j|` of [`CollisionModel`]'s joint reaches.

use super::model::{CollisionModel, Contact, Mode};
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
const SLACK_CAP: f64 = 0.25;

impl CollisionModel {
    /// `D(Δq) = Σ_j R_j |Δq_j|`: a bound on how far any point of any moving solid moves between two
    /// configurations `Δq` apart on a straight joint-space segment, m.
    pub fn displacement_bound(&self, q0: &Joints, q1: &Joints) -> f64 {
        (0..6).map(|j| self.reach[j] * (q1[j] - q0[j]).abs()).sum()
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
        let queried = std::cell::Cell::new(0usize);
        let total = self.displacement_bound(q0, q1);
        let at = |t: f64| -> Joints { std::array::from_fn(|j| q0[j] + t * (q1[j] - q0[j])) };
        let probe = |t: f64, cap: f64| -> Result<f64, MotionContact> {
            let q = at(t);
            queried.set(queried.get() + 1);
            let (s, a, b) = self.slack(&q, mode, m, 2.0, cap);
            if s < MOTION_TOLERANCE {
                // Report the pair with its true distance (slack of a moving pair is halved).
                let w = if self.is_moving(b) { 2.0 } else { 1.0 };
                let d = (m + w * s).max(0.0);
                return Err(MotionContact {
                    fraction: t,
                    q,
                    contact: Contact {
                        a: a.to_string(),
                        b: b.to_string(),
                        distance: d,
                    },
                });
            }
            Ok(s)
        };
        let cap = |t: f64| (total * (1.0 - t)).clamp(MOTION_TOLERANCE * 2.0, SLACK_CAP);
        let result = (|| {
            let mut t = 0.0;
            let mut s = probe(0.0, cap(0.0))?;
            let mut lower = s;
            while t < 1.0 {
                // No point moves more than `total · Δt`; the slack is 1-Lipschitz in that displacement.
                let step = if total > 0.0 { s / total } else { 1.0 };
                let next = (t + step).min(1.0);
                let s_next = probe(next, cap(next))?;
                let travelled = total * (next - t);
                // Between two samples the slack is at least max(s − x, s_next − (L − x)) ≥ (s + s_next − L)/2.
                lower = lower.min((0.5 * (s + s_next - travelled)).max(0.0).min(s.min(s_next)));
                t = next;
                s = s_next;
            }
            Ok(m + lower)
        })();
        *samples += queried.get();
        result
    }
}
