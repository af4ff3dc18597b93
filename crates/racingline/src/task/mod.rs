//! Relaxed effective tasks (Sections 2.1.3–2.1.4, 2.5 and 5.3.1 of the dissertation): task kinds,
//! neighbourhoods with a position relaxation and an orientation window, the neighbourhood frame, the entry
//! point container, GetGoal (Equation 5.1), exit configurations and scenario files.
//!
//! # Model
//! - A [`Task`] is a nominal tool-tip path `k ∈ [0, 1]` with a neighbourhood at every `k`: a position
//!   [`Relaxation`] (none, disk in the surface plane, sphere, box; m) and an orientation [`Window`]
//!   `[a_l, a_u] × [b_l, b_u] × [c_l, c_u]` (polar angle, azimuth, rotation about the tool axis), with a tool
//!   of length R ([`Cell::tool_length`]). Kinds ([`TaskKind`]): a closed contour (entry = exit anywhere
//!   on it), a directed segment (one of the two directed tasks an open segment decomposes into, Section
//!   2.5; `direction: either` lets the optimiser pick the half), a point task (a camera shot).
//! - Frame convention of the neighbourhood `M_w` ([`Task::frame`]): **X_w = surface normal pointing to the
//!   robot's side, Z_w = unit tangent in the direction of processing, Y_w = Z_w × X_w**. So a = 90°, b = 0
//!   puts the tool axis along the normal; a ∈ [30°, 150°] leans it ±60° along the cut, b ∈ [−15°, 15°]
//!   tilts it sideways. Position offsets are in the same frame.
//! - [`EntryPoint`] is EP = (task, k, x, y, z, a, b, c, conf_best) with the tip offset for x, y, z, plus the
//!   direction of processing and the exit configuration. [`EntryPoint::goal`] is GetGoal of Equation 5.1
//!   ([`get_goal`]): M_rot = RotZ(b)·RotY(a)·RotZ(c), flange position = task point + R·(sin a cos b,
//!   sin a sin b, cos a) in M_w, then RotX(180°) so the flange z axis points at the task point. IK is solved
//!   for that flange (`tool0`) pose.
//!
//! # Exit configurations (where racingline departs from the dissertation)
//! The window of a closed contour is tied to its tangent (a knife, a welding torch), so processing turns
//! the tool through a full revolution about the normal: the robot leaves the task in the entry *pose* but
//! not in the entry *configuration*. For the KR 30 L16 with a near-vertical tool that is mostly A6 ± 2π, the
//! sign given by the direction of processing (`ccw | cw | either`, [`Direction`]). The dissertation assumes
//! entry = exit (Section 2.5); racingline does not:
//! - the exit configuration is found by continuous IK tracking of the contour from the entry
//!   configuration ([`track`]: nearest solution on the same branch, samples at most 5° and 1 cm apart),
//!   so an entry configuration must leave room for the revolution inside the joint limits, otherwise the
//!   entry is unreachable;
//! - every supporting motion is costed from one task's `q_exit` to the next task's `q`;
//! - the tracked difference `q_exit − q` is a whole number of turns per joint ([`track::winding`]); the
//!   Nested RBA caches it per task, direction and configuration branch and uses `q + 2π·w` in its inner
//!   loop, verifying every accepted entry by full tracking (see [`crate::nested`]).
//!
//! Measured on the built-in scenarios (KR 30 L16, knife of 0.25 m): every tracked exit differs from its
//! entry by exactly one turn of A6 and nothing else — +2π for `ccw` about the normal, −2π for `cw`. With
//! `direction: either` the optimised sequences alternate the direction from task to task, so A6 swings
//! between about −200° and +160° instead of running into its ±350° limit (`tests/test_sequence.py`).

pub mod entry;
pub mod model;
pub mod scenario;
mod scenario_robot;
pub mod scenario_solids;
mod scenario_tasks;
mod scenario_urdf;
pub mod solids;
mod solids_model;
mod solids_parse;
pub mod track;
pub mod window;

pub use entry::{Cell, ConfigFilter, EntryPoint, FilterCounts};
pub use model::{Dir, Direction, Relaxation, Task, TaskKind};
pub use scenario::{default_home, scenario_robot, Scenario, BUILTIN_SCENARIOS};
pub use solids::{collision_model, CellSolids, SharedModel, SolidShape, SolidSpec};
pub use track::{apply_winding, track_exit, winding, TrackSettings, Tracked};
pub use window::{angles_of, get_goal, Window, WindowDeg, WINDOW_TOLERANCE};
