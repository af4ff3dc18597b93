//! The certified check of a sampled trajectory: the polyline through its samples in joint space, each
//! piece decided as in the motion check (module docs of [`crate::collision`], "The certified motion
//! check"), with the slack of each sample computed once and shared by the two pieces that meet there.
//!
//! Between samples `k` and `k + 1`, `L_k = D(q_k, q_{k+1})` bounds how far any point moves; the slack is
//! 1-Lipschitz in that displacement, so along the piece it is at least `(s_k + s_{k+1} − L_k)/2`. When
//! that is at least [`MOTION_TOLERANCE`] the piece is free without another query (at the output rate of a
//! plan almost every piece is); otherwise the piece goes to [`CollisionModel::check_motion`], which
//! subdivides it. **Guarantee**: `Ok(c)` means every checked pair keeps at least the margin at every point
//! of the polyline — exactly the motion of a supporting PTP (its samples lie on one straight segment) and
//! of a controller replaying the samples with linear joint interpolation — and `c ≥ margin` is a certified
//! lower bound on the clearance along it.

use super::model::{CollisionModel, Contact, Mode};
use super::motion::{MotionContact, MOTION_TOLERANCE};
use crate::kinematics::Joints;

/// Largest slack asked of a sample, m: above it no piece of an output-rate trajectory needs more.
const SAMPLE_SLACK_CAP: f64 = 0.25;

/// Where a sampled trajectory first comes within the margin: on the piece from sample `sample` to the
/// next (`contact.fraction` along it; 0 is the sample itself).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledContact {
    /// Index of the piece's first sample.
    pub sample: usize,
    /// The contact on that piece.
    pub contact: MotionContact,
}

impl CollisionModel {
    /// Checks the polyline through `qs` in `mode`; cannot miss a collision on it (module docs of
    /// `collision::path`). `Ok(c)`: free all along with certified clearance `c` (≥ margin; at most margin
    /// + 0.25 m: slacks are capped there); `Err`: the first piece that is not.
    pub fn check_samples(&self, qs: &[Joints], mode: Mode) -> Result<f64, SampledContact> {
        self.check_samples_counted(qs, mode, &mut 0)
    }

    /// [`CollisionModel::check_samples`], adding the number of configurations it queried to `samples`.
    pub(crate) fn check_samples_counted(
        &self,
        qs: &[Joints],
        mode: Mode,
        samples: &mut usize,
    ) -> Result<f64, SampledContact> {
        let queried = std::cell::Cell::new(0usize);
        let r = self.check_samples_in(qs, mode, &queried);
        *samples += queried.get();
        r
    }

    fn check_samples_in(
        &self,
        qs: &[Joints],
        mode: Mode,
        queried: &std::cell::Cell<usize>,
    ) -> Result<f64, SampledContact> {
        let m = self.settings.margin;
        let motion = |a: &Joints, b: &Joints| {
            let mut n = 0;
            let r = self.check_motion_counted(a, b, mode, &mut n);
            queried.set(queried.get() + n);
            r
        };
        let slack = |k: usize| -> Result<f64, SampledContact> {
            queried.set(queried.get() + 1);
            let (s, a, b) = self.slack(&qs[k], mode, m, 2.0, SAMPLE_SLACK_CAP);
            if s >= MOTION_TOLERANCE {
                return Ok(s);
            }
            let w = if self.is_moving(b) { 2.0 } else { 1.0 };
            Err(SampledContact {
                sample: k,
                contact: MotionContact {
                    fraction: 0.0,
                    q: qs[k],
                    contact: Contact {
                        a: a.to_string(),
                        b: b.to_string(),
                        distance: (m + w * s).max(0.0),
                    },
                },
            })
        };
        if qs.is_empty() {
            return Ok(m + SAMPLE_SLACK_CAP);
        }
        let mut s = slack(0)?;
        let mut lower = s;
        for k in 0..qs.len() - 1 {
            let s_next = match slack(k + 1) {
                Ok(x) => x,
                // The first contact may lie inside this piece: the motion check finds it (or the sample).
                Err(at_next) => {
                    return Err(match motion(&qs[k], &qs[k + 1]) {
                        Err(contact) => SampledContact { sample: k, contact },
                        Ok(_) => at_next,
                    })
                }
            };
            let travelled = self.displacement_bound(&qs[k], &qs[k + 1]);
            let between = 0.5 * (s + s_next - travelled);
            if between >= MOTION_TOLERANCE {
                lower = lower.min(between.min(s.min(s_next)));
            } else {
                match motion(&qs[k], &qs[k + 1]) {
                    Ok(c) => lower = lower.min(c - m),
                    Err(contact) => return Err(SampledContact { sample: k, contact }),
                }
            }
            s = s_next;
        }
        Ok(m + lower)
    }
}
