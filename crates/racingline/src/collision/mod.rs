//! Collision checking of a robot cell (issue 13): the robot's links, its tool, the workpiece's body, the
//! obstacles and the floor as solids, with the queries a planner needs — is a configuration free, how far
//! is it from everything (the closest pair named), and is the straight joint-space motion between two
//! configurations free — plus a sampling-based planner for the motions that are not ([`planner`]).
//!
//! The dissertation checks every configuration against the environment (Section 7.2) and names
//! collision-free supporting motions (Sections 2.1.3, 3.1.2, 8.2) as the next step; this module provides
//! both.
//!
//! # The model
//! - [`Shape`]s (box, cylinder, capsule, sphere, convex hull, closed triangle mesh) posed as [`Solid`]s.
//! - The robot: per link a list of solids in the frames of
//!   [`SerialChain::frames`](crate::kinematics::chain::SerialChain::frames) — link 0 is the base
//!   (base frame), link *i* the frame of joint *i* (after its rotation) — and the tool ([`ToolBody`]) on
//!   the flange · mount, split into the shaft `"tool"` and the `"tool-tip"` (see [`ToolBody`]).
//!   [`LinkModel::preset`] gives the link model of every preset ([`links`], sources cited there);
//!   [`robot_links`] a URDF robot's collision meshes (`links_robot.rs`).
//! - Obstacles in the cell frame (held in a bounding-volume hierarchy), the workpiece's body, the floor
//!   (the plane `z = floor` of the robot base frame, a half-space) and the robot's own base (link 0).
//! - Pairs checked: every moving solid (links 1–6, tool, tool-tip) against every static solid (base, floor,
//!   obstacles, workpiece), and pairs of moving solids that are not neighbours in the chain (links *i* and
//!   *i*+1, link 6 and the tool, the tool and its tip are neighbours and may touch). Pairs named in
//!   [`CollisionSettings::allow`] are skipped (names are those of the solids: `base`, `link1`…`link6`,
//!   `tool`, `tool-tip`, `floor`, `workpiece`, the obstacles' names). The floor and the base (link 0) are
//!   neighbours (the robot stands on it). No other pair is skipped: pairs that can never touch cost little
//!   after the bounding-box test, and the certified motion check needs them all.
//! - A configuration is *free* when every checked pair is at least [`CollisionSettings::margin`] apart.
//!   A solid wholly inside a closed mesh counts as colliding (parry's mesh distance is to the surface; a
//!   containment test is added).
//!
//! # Queries
//! [`CollisionModel::collides`] is the boolean fast path: the solids are grown by the margin when the
//! model is built (their Minkowski sum with a ball), so "closer than the margin" is an intersection test
//! that stops at the first pair; meshes are culled by the moving solid's oriented box and axis and stop at
//! the first triangle within reach. Capsules and balls against boxes, capsules, balls, the floor and mesh
//! triangles use exact closed-form distances (`closest.rs`, `engine_prim.rs`) instead of the library's GJK. [`CollisionModel::check`] adds the distance of the pair it found;
//! [`CollisionModel::clearance`] and the motion check compute distances (with cut-offs).
//!
//! # Modes
//! [`Mode::Processing`]: the tool tip may touch the workpiece (that is the task); the shaft, the links and
//! everything else keep the margin. [`Mode::Supporting`]: the tool tip is checked against the workpiece
//! too, with the tip solid stopping `radius + margin + 1 mm` short of the tip point, so that an entry whose
//! tip touches the workpiece surface is free as long as the tool is tilted less than
//! `acos((r + m)/(2r + m + 1 mm))` from the surface normal (55° for r = 12 mm, m = 5 mm).
//!
//! # The certified motion check
//! [`CollisionModel::check_motion`] decides the straight joint-space segment `q(t) = q0 + t (q1 − q0)`,
//! `t ∈ [0, 1]` — the path a controller's synchronised PTP runs — by conservative advancement (Schwarzer,
//! Saha and Latombe, IEEE T-RO 21(3), 2005). With `R_j` a bound on the distance of any point of any solid
//! beyond joint *j* from that joint's axis (sum of the joint offsets beyond it plus the solid's reach),
//! no point moves more than `D = Σ_j R_j |Δq_j|` between two configurations. At a sample with distances
//! `d_p` per pair the *slack* `s = min_p (d_p − margin)/w_p` (`w_p` = 1 against static solids, 2 between two
//! moving solids) is 1-Lipschitz in that displacement, so the next sample is taken where `D` has used up
//! the slack. The check itself steps by each solid's own bound (`motion.rs`: `D_i = Σ_j R_ij |Δq_j|`
//! for solid *i*, and tighter from its distances to the joint axes at the sample), so a slow solid near
//! an obstacle does not hold the whole arm to the fastest point's step; `D` stays the planner's metric.
//! **Guarantee**: when it returns `Ok(c)`, every checked pair stays at least `margin` apart at
//! every `t ∈ [0, 1]` — no collision between samples is possible, whatever their spacing — and `c ≥ margin`
//! is a certified lower bound on the clearance along the segment. It reports a contact when a sample is
//! within the margin, or when the slack falls below [`MOTION_TOLERANCE`] (a motion grazing the margin by
//! less than 0.1 mm is refused rather than crept along). Not a fixed joint step (Tesseract, MoveIt and
//! OMPL sample at a fixed step and guarantee nothing between samples).
//! [`CollisionModel::check_samples`] gives the same guarantee for the polyline through a sampled
//! trajectory (the plan's effective motions and the verifier's re-check; `path.rs`).
//!
//! # Library
//! parry3d-f64 0.31.1 (the maintained line, glam maths, rustc ≥ 1.90; 0.22 is the last on nalgebra), kept
//! behind the private module `engine` — the only place a parry type appears — with lean features
//! (`required-features`, `std`, `alloc`: no 2-D triangulation).

mod closest;
mod engine;
pub mod links;
mod links_fitted;
mod links_robot;
mod model;
mod motion;
mod path;
pub mod planner;
mod query;
mod shape;

pub use links::LinkModel;
pub use links_robot::robot_links;
pub use model::{Clearance, CollisionModel, Contact, Mode};
pub use motion::{MotionContact, MOTION_TOLERANCE};
pub use path::SampledContact;
pub use shape::{Shape, Solid, ToolBody};

use crate::error::{Error, Result};

/// How strictly the cell is checked.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionSettings {
    /// The clearance every check keeps, m (default 0.005).
    pub margin: f64,
    /// Pairs of solid names that may touch (an allowed-collision matrix; order within a pair is free).
    pub allow: Vec<(String, String)>,
    /// The floor: the plane `z = floor` of the robot base frame (default `Some(0.0)`); `None`: no floor.
    pub floor: Option<f64>,
}

impl Default for CollisionSettings {
    fn default() -> Self {
        CollisionSettings {
            margin: 0.005,
            allow: Vec::new(),
            floor: Some(0.0),
        }
    }
}

impl CollisionSettings {
    fn validate(&self) -> Result<()> {
        if !(self.margin.is_finite() && self.margin >= 0.0) {
            return Err(Error::invalid(
                "collision.margin",
                None,
                self.margin,
                "must be a finite number >= 0 (m)",
            ));
        }
        if let Some(f) = self.floor {
            if !f.is_finite() {
                return Err(Error::invalid(
                    "collision.floor",
                    None,
                    f,
                    "must be finite (m)",
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_path;
#[cfg(test)]
mod tests_planner;
