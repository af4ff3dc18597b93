//! Motion: motion laws, cubic splines in joint space, sampled C-space trajectories, their jerk cost
//! (Equation 7.1 of the dissertation) and their limit check (Table 7.5).
//!
//! - [`law`]: motion laws `ML: [0, T] → [0, 1]` — trapezoidal velocity with blended corners, minimum-jerk
//!   quintic, sampled (monotone-checked C² spline) — with their time derivatives.
//! - [`spline`]: C² cubic splines of `D`-vectors (not-a-knot, clamped, natural), rebuilt in place and
//!   evaluated (value and first three derivatives) without allocation.
//! - [`path`]: waypoint paths (the planner's detours) timed with all joints synchronised on each straight
//!   joint-space segment, so the executed path is the checked one.
//! - [`trajectory`]: [`CspaceTrajectory`] (dt, q, q̇, q̈, q⃛ per sample), the maximal jerk and the
//!   position/velocity/acceleration check that reports the worst violation.
//!
//! Which boundary condition is used where: the joint-space path of the Smoothed RBA and its arc-length
//! function are not-a-knot splines (no end slopes are known; the trajectory starts and ends at rest
//! through the motion law, whatever the path's end slopes); a sampled or optimised motion law is clamped
//! to zero velocity at both ends (rest to rest).

pub mod law;
pub mod path;
pub mod ptp;
pub mod spline;
pub mod trajectory;

pub use law::{LawPoint, MotionLaw};
pub use ptp::{ptp_duration, ptp_trajectory};
pub use spline::{Boundary, CubicSpline, Derivatives};
pub use trajectory::{CspaceTrajectory, LimitCheck, LimitKind, Violation};
