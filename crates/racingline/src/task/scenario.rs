//! Scenario files (YAML): a robot, a tool, a workpiece frame and the tasks, in the same format for the
//! built-in scenarios (`crates/racingline/data/scenarios/*.yaml`, loaded by name) and for users' files.
//!
//! ```yaml
//! name: plastic-cover
//! robot: kr30l16                    # a preset name (kinematics::PRESET_NAMES), or a robot model inline:
//!                                   # the mapping of a robot file (docs/robot-format.md), base and tool identity
//! tool_length: 0.25                 # m, along the flange z axis (of the mount frame with tool_mount)
//! tool_mount: {xyz: [0, 0, 0.05], rpy_deg: [10, 0, 0]}   # optional: the tool's adapter, a frame in tool0
//! home_deg: [0, -90, 90, 0, 0, 0]   # optional; where the c1 baseline starts
//! workpiece:                        # optional frame of the task coordinates in the robot base frame
//!   origin: [1.9, 0.0, 0.5]         # m
//!   rpy_deg: [0, 0, 0]              # degrees, R = Rz(yaw)·Ry(pitch)·Rx(roll)
//! defaults:                         # optional; any task field below except name and geometry
//!   window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}
//!   tolerance: {type: disk, radius: 0.002}   # none | disk | sphere {radius} | box {extent: [x, y, z]}
//!   direction: either                        # ccw | cw | either
//! tasks:
//!   - name: border
//!     kind: contour                 # contour {curve} | segment {from, to, normal} | point {at, normal, reference}
//!     curve: {type: rounded_rectangle, center: [0, 0], width: 0.9, height: 0.5, corner_radius: 0.06}
//!     tolerance: {type: disk, radius: 0.003}
//! ```
//!
//! Coordinates of tasks are workpiece coordinates in m (contours in its x-y plane, normal = its +z axis;
//! segment and point normals default to +z; any non-zero direction is taken and normalised; a point's
//! `reference` defaults to the workpiece x axis in the surface plane, or its y axis where the normal is
//! within about 6° of x: `scenario_tasks::default_reference`). Every error names the file, the line of the task, the task
//! and the field: `scenario.yaml:14: tasks[2] (hole-2).window_deg.a = [150, 30]: lower bound must not
//! exceed upper bound`.

use super::entry::ConfigFilter;
use super::entry::{Cell, EntryPoint};
use super::model::Task;
pub use super::scenario_robot::scenario_robot;
use super::scenario_robot::{mount_of, reason, RawMount};
use super::scenario_solids::{with_solids, SOLIDS_SUFFIX};
use super::scenario_tasks::{build_tasks, Defaults};
use super::solids::{collision_model, CellSolids, RawSolids, SharedModel};
use super::track::{track_exit, TrackSettings};
use crate::collision::Mode;
use crate::geometry::{Frame, Rotation};
use crate::kinematics::Joints;
use crate::{Error, Result};
use nalgebra::Isometry3;
use serde::Deserialize;
use serde_norway::Value;
use std::path::Path;
use std::sync::Arc;

/// The built-in scenarios, by name.
pub const BUILTIN_SCENARIOS: [(&str, &str); 2] = [
    (
        "plastic-cover",
        include_str!("../../data/scenarios/plastic-cover.yaml"),
    ),
    (
        "dashboard-casing",
        include_str!("../../data/scenarios/dashboard-casing.yaml"),
    ),
];

/// A cell and its tasks.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// The robot's preset name as written, or the name of the inline robot model.
    pub robot_name: String,
    /// Robot and tool.
    pub cell: Cell,
    /// The tasks, in file order.
    pub tasks: Vec<Task>,
    /// The tool body, the workpiece's body, the obstacles, the floor ([`super::solids`]).
    pub solids: CellSolids,
    /// The collision model of the cell built from `solids` ([`super::solids::collision_model`]); the
    /// cell's IK keeps only configurations it finds free in processing mode.
    pub collision: Option<SharedModel>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: String,
    robot: Value,
    tool_length: f64,
    #[serde(default)]
    tool_mount: Option<RawMount>,
    #[serde(default)]
    home_deg: Option<[f64; 6]>,
    #[serde(default)]
    workpiece: Option<RawFrame>,
    #[serde(default)]
    defaults: Option<Defaults>,
    tasks: Vec<Value>,
    #[serde(default)]
    tool_radius: Option<Value>,
    #[serde(default)]
    obstacles: Option<Value>,
    #[serde(default)]
    collision: Option<Value>,
    #[serde(default, deserialize_with = "super::solids::present")]
    floor: Option<Value>,
}

/// The workpiece frame as written: origin in m, roll-pitch-yaw in degrees (`R = Rz(yaw)·Ry(pitch)·Rx(roll)`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFrame {
    origin: [f64; 3],
    #[serde(default)]
    rpy_deg: [f64; 3],
    #[serde(default)]
    body: Option<Value>,
}

/// The 1-based line of the top-level key `key` (or of `workpiece` for `workpiece.body`); 0 when not found.
fn key_line(text: &str, key: &str) -> usize {
    crate::io::text::yaml_line(text, &[key.split('.').next().unwrap_or(key)])
}

impl Scenario {
    /// A built-in scenario by name (see [`BUILTIN_SCENARIOS`]); `NAME-solids` is `NAME` with its
    /// workpiece's body and the floor (`task/scenario_solids.rs`).
    pub fn builtin(name: &str) -> Result<Scenario> {
        let base = name.strip_suffix(SOLIDS_SUFFIX).unwrap_or(name);
        let text = BUILTIN_SCENARIOS
            .iter()
            .find(|(n, _)| *n == base)
            .and_then(|(n, text)| {
                if base == name {
                    Some(text.to_string())
                } else {
                    with_solids(n, text)
                }
            });
        match text {
            Some(text) => Scenario::from_yaml(&text, &format!("{name}.yaml")),
            None => Err(Error::invalid(
                "scenario",
                None,
                name,
                format!(
                    "unknown built-in scenario; known: {} (each also as NAME{SOLIDS_SUFFIX}: with the \
                     workpiece's body and the floor), or give a scenario file (.yaml)",
                    BUILTIN_SCENARIOS.map(|(n, _)| n).join(", ")
                ),
            )),
        }
    }
    /// A built-in name or a file path.
    pub fn load(name_or_path: &str) -> Result<Scenario> {
        let p = Path::new(name_or_path);
        if p.exists() || name_or_path.ends_with(".yaml") || name_or_path.ends_with(".yml") {
            Scenario::from_file(p)
        } else {
            Scenario::builtin(name_or_path)
        }
    }
    /// Reads a scenario file.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.display().to_string(),
            source,
        })?;
        Scenario::from_yaml(&text, &path.display().to_string())
    }
    /// Parses scenario YAML; `path` names the source in messages.
    pub fn from_yaml(text: &str, path: &str) -> Result<Scenario> {
        let raw: RawScenario = serde_norway::from_str(text).map_err(|e| {
            let (line, msg) = crate::io::text::yaml_message(&e);
            Error::parse(path, line, "scenario", "", msg)
        })?;
        let line_of = |i: usize| crate::io::text::yaml_line(text, &[&format!("tasks[{i}]")]);
        let robot = scenario_robot(&raw.robot, path)?;
        let home = raw
            .home_deg
            .map(|h| h.map(f64::to_radians))
            .unwrap_or_else(default_home);
        if !robot.within_limits(&home) {
            return Err(Error::parse(
                path,
                0,
                "home_deg",
                format!("{:?}", raw.home_deg),
                "must be within the joint limits",
            ));
        }
        let mount = mount_of(raw.tool_mount, path)?;
        let cell = Cell::with_mount(&robot, mount, raw.tool_length, home)
            .map_err(|e| Error::parse(path, 0, "tool_length", raw.tool_length, reason(&e)))?;
        let (frame, body) = raw.workpiece.map_or_else(
            || (Frame::new([0.0; 3], Default::default()), None),
            |w| {
                let [r, p, y] = w.rpy_deg.map(f64::to_radians);
                (Frame::new(w.origin, Rotation::rpy(r, p, y)), w.body)
            },
        );
        frame
            .validate("workpiece")
            .map_err(|e| Error::parse(path, 0, "workpiece", "", e.to_string()))?;
        let solids = RawSolids {
            tool_radius: raw.tool_radius,
            body,
            obstacles: raw.obstacles,
            collision: raw.collision,
            floor: raw.floor,
        }
        .build(
            path,
            Path::new(path).parent().unwrap_or(Path::new("")),
            &Isometry3::from_parts(
                nalgebra::Translation3::from(frame.origin()),
                nalgebra::UnitQuaternion::from_rotation_matrix(
                    &nalgebra::Rotation3::from_matrix_unchecked(*frame.rotation.matrix()),
                ),
            ),
            |key| key_line(text, key),
        )?;
        let defaults = raw.defaults.unwrap_or_default();
        if raw.tasks.is_empty() {
            return Err(Error::parse(
                path,
                0,
                "tasks",
                "[]",
                "a scenario needs at least one task",
            ));
        }
        let tasks = build_tasks(raw.tasks, path, &line_of, &frame, &defaults)?;
        let robot_name = match &raw.robot {
            Value::String(name) => name.clone(),
            _ => robot.name().to_string(),
        };
        let mut sc = Scenario {
            name: raw.name,
            robot_name,
            cell,
            tasks,
            solids,
            collision: None,
        };
        let mut free = Vec::with_capacity(sc.tasks.len());
        for (i, t) in sc.tasks.iter().enumerate() {
            match sc.reachable_entry(i) {
                Some(e) => free.push(e),
                None => return Err(Error::parse(
                    path,
                    line_of(i),
                    format!("tasks[{i}] ({})", t.name),
                    t.kind_name(),
                    "the robot cannot reach this task anywhere inside its window and joint limits",
                )),
            }
        }
        sc.attach_collision(path, text, &free, &line_of)?;
        Ok(sc)
    }

    /// Builds the collision model, refuses a home in collision and tasks whose every entry collides
    /// (`free[i]`: task `i`'s entry found without the check, for naming what it hits), and hands the cell
    /// its configuration filter.
    fn attach_collision(
        &mut self,
        path: &str,
        text: &str,
        free: &[EntryPoint],
        line_of: &dyn Fn(usize) -> usize,
    ) -> Result<()> {
        if !self.solids.declared {
            return Ok(());
        }
        let model = collision_model(&self.cell, &self.solids).map_err(|e| match e {
            Error::InvalidInput {
                field,
                value,
                reason,
                ..
            } => Error::parse(path, 0, field, value, reason),
            other => other,
        })?;
        let home = self.cell.home;
        if let Some(c) = model.check(&home, Mode::Supporting) {
            return Err(Error::parse(
                path,
                key_line(text, "home_deg"),
                "home_deg",
                format!("{:.6?}", home.map(f64::to_degrees)),
                format!(
                    "the robot collides at home: {} with {} (distance {:.4} m)",
                    c.a, c.b, c.distance
                ),
            ));
        }
        let model = Arc::new(model);
        let m = model.clone();
        self.cell.accept = Some(ConfigFilter(Arc::new(move |q: &Joints| {
            m.check(q, Mode::Processing).is_none()
        })));
        self.collision = Some(SharedModel(model.clone()));
        for (i, t) in self.tasks.iter().enumerate() {
            if self.reachable_entry(i).is_some() {
                continue;
            }
            let q = free[i].q.expect("reachable");
            let c = model.check(&q, Mode::Processing);
            let what = c.map_or("a solid".to_string(), |c| {
                let kind = if self.solids.obstacles.iter().any(|o| o.name == c.b) {
                    "obstacle "
                } else {
                    ""
                };
                format!("{kind}{} ({} at the window's middle)", c.b, c.a)
            });
            return Err(Error::parse(
                path,
                line_of(i),
                format!("tasks[{i}] ({})", t.name),
                t.kind_name(),
                format!("every entry in the window collides with {what}"),
            ));
        }
        Ok(())
    }

    /// A reachable entry of task `i` (middle of the window, several `k`), with its configurations; `None`
    /// when none is found.
    pub fn reachable_entry(&self, i: usize) -> Option<EntryPoint> {
        let t = &self.tasks[i];
        let ks: Vec<f64> = if t.k_is_free() {
            (0..8).map(|j| j as f64 / 8.0).collect()
        } else {
            vec![0.0]
        };
        let angles = t.window.middle();
        let s = TrackSettings::solver();
        for &k in &ks {
            for &dir in t.direction.allowed() {
                let mut ep = EntryPoint::new(i, k, [0.0; 3], angles, dir);
                let mut sols = self.cell.ik(&ep.goal(t, self.cell.tool_length));
                let home = self.cell.home;
                sols.sort_by(|a, b| {
                    let (da, db) = (
                        crate::kinematics::metrics::cspace_distance(&a.q, &home),
                        crate::kinematics::metrics::cspace_distance(&b.q, &home),
                    );
                    da.total_cmp(&db)
                });
                for sol in sols {
                    if let Some(tr) = track_exit(&self.cell, t, &ep, &sol.q, &s) {
                        ep.q = Some(sol.q);
                        ep.q_exit = Some(tr.q_exit);
                        return Some(ep);
                    }
                }
            }
        }
        None
    }
}

/// The home configuration of the issue, rad: (0°, −90°, 90°, 0°, 0°, 0°).
pub fn default_home() -> Joints {
    [0.0, -90.0, 90.0, 0.0, 0.0, 0.0].map(f64::to_radians)
}

#[cfg(test)]
#[path = "scenario_tests.rs"]
mod tests;
