//! The entry point container `EP = (task, k, x, y, z, a, b, c, conf_best)` of Section 5.3.1, extended by
//! the direction of processing and the exit configuration, and the [`Cell`]: the robot with its tool.

use super::model::{Dir, Task};
use super::window::get_goal;
use crate::geometry::Point;
use crate::kinematics::{IkSolution, Joints, Robot};
use crate::{Error, Result};
use nalgebra::{Isometry3, Vector3};
use std::collections::HashSet;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// The robot and its tool: a straight tool of length `tool_length` m along the z axis of its mount frame,
/// as the knife of Section 7.2. The mount frame is `tool0` (z out of the flange) times `mount`, the identity
/// unless the tool sits on an adapter (offset and/or tilted). IK is solved for the mount-frame pose of
/// [`super::get_goal`]; below, "flange" means that frame.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The robot with its TCP at the mount frame (`tool0 · mount`, whatever the robot's flange convention).
    robot: Robot,
    /// Tool length R, m.
    pub tool_length: f64,
    /// The configuration the `c1` baseline starts from (rad).
    pub home: Joints,
    /// The tool's mount frame in `tool0`.
    pub mount: Isometry3<f64>,
    /// Configurations [`Cell::ik`] keeps (the collision check of the cell; `None`: all).
    pub accept: Option<ConfigFilter>,
}

/// A test a configuration must pass to be an IK solution of the cell (e.g. free of collisions): the one
/// place where entries are chosen (the `c1` baseline, the Nested RBA, exit tracking, the plan's filter)
/// sees it, through [`Cell::ik`].
#[derive(Clone)]
pub struct ConfigFilter(pub Arc<dyn Fn(&Joints) -> bool + Send + Sync>);

/// How often a counted [`ConfigFilter`] was asked and how often it refused ([`Cell::count_filter`]).
#[derive(Debug, Default)]
pub struct FilterCounts {
    /// Configurations put to the filter (every IK solution of every [`Cell::ik`] call).
    pub checked: AtomicUsize,
    /// Configurations it refused (collisions, for a cell with solids).
    pub rejected: AtomicUsize,
    /// The distinct configurations it refused (their bits): the calls repeat a pose when two of the
    /// Nested RBA's threads solve it at once (`nested/ik_cache.rs`), so the two counts above vary by a few
    /// per million between runs, this one does not.
    pub refused: Mutex<HashSet<[u64; 6]>>,
}

impl FilterCounts {
    /// `(checked, rejected, distinct refused)` so far; [`FilterCounts::reset`] sets them to zero.
    pub fn get(&self) -> (usize, usize, usize) {
        (
            self.checked.load(Ordering::Relaxed),
            self.rejected.load(Ordering::Relaxed),
            self.refused.lock().unwrap_or_else(|e| e.into_inner()).len(),
        )
    }
    /// The distinct configurations refused so far, sorted (rad).
    pub fn refused(&self) -> Vec<Joints> {
        let set = self.refused.lock().unwrap_or_else(|e| e.into_inner());
        let mut bits: Vec<[u64; 6]> = set.iter().copied().collect();
        bits.sort_unstable();
        bits.into_iter().map(|b| b.map(f64::from_bits)).collect()
    }
    /// Sets the counts to zero.
    pub fn reset(&self) {
        self.checked.store(0, Ordering::Relaxed);
        self.rejected.store(0, Ordering::Relaxed);
        self.refused.lock().unwrap_or_else(|e| e.into_inner()).clear();
    }
}

impl std::fmt::Debug for ConfigFilter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ConfigFilter")
    }
}

impl Cell {
    /// The cell of `robot` (its own tool is replaced) with a tool of `tool_length` m on the flange and home
    /// `home` rad.
    pub fn new(robot: &Robot, tool_length: f64, home: Joints) -> Result<Cell> {
        Cell::with_mount(robot, Isometry3::identity(), tool_length, home)
    }
    /// [`Cell::new`] with the tool on the mount frame `mount` (in `tool0`).
    pub fn with_mount(
        robot: &Robot,
        mount: Isometry3<f64>,
        tool_length: f64,
        home: Joints,
    ) -> Result<Cell> {
        if !(tool_length.is_finite() && tool_length >= 0.0) {
            return Err(Error::invalid(
                "tool_length",
                None,
                tool_length,
                "must be a finite length >= 0 in m",
            ));
        }
        let t = mount.translation.vector;
        if !t
            .iter()
            .chain(mount.rotation.coords.iter())
            .all(|x| x.is_finite())
        {
            return Err(Error::invalid(
                "tool_mount",
                None,
                format!("{:?}", t.as_slice()),
                "must be finite",
            ));
        }
        let robot = robot.with_tool(robot.spec().flange.in_tool0().inverse() * mount)?;
        Ok(Cell {
            robot,
            tool_length,
            home,
            mount,
            accept: None,
        })
    }
    /// The robot (TCP = the mount frame, `tool0` without a mount).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    /// Every IK solution within the limits for a flange (`tool0`) pose that passes [`Cell::accept`].
    pub fn ik(&self, flange: &Isometry3<f64>) -> Vec<IkSolution> {
        let mut sols = self.robot.ik(flange);
        if let Some(f) = &self.accept {
            sols.retain(|s| (f.0)(&s.q));
        }
        sols
    }
    /// Counts the calls and refusals of [`Cell::accept`] from now on (work counts: how many IK solutions
    /// the collision check removed); `None` when the cell has no filter.
    pub fn count_filter(&mut self) -> Option<Arc<FilterCounts>> {
        let inner = self.accept.clone()?;
        let counts = Arc::new(FilterCounts::default());
        let c = counts.clone();
        self.accept = Some(ConfigFilter(Arc::new(move |q: &Joints| {
            let ok = (inner.0)(q);
            c.checked.fetch_add(1, Ordering::Relaxed);
            if !ok {
                c.rejected.fetch_add(1, Ordering::Relaxed);
                let mut set = c.refused.lock().unwrap_or_else(|e| e.into_inner());
                set.insert(q.map(f64::to_bits));
            }
            ok
        })));
        Some(counts)
    }
    /// Every IK solution within the limits, whether [`Cell::accept`] takes it or not.
    pub fn ik_unfiltered(&self, flange: &Isometry3<f64>) -> Vec<IkSolution> {
        self.robot.ik(flange)
    }
    /// The flange (`tool0`) pose of `q`.
    pub fn flange(&self, q: &Joints) -> Isometry3<f64> {
        self.robot.fk(q)
    }
    /// The tool tip of `q`: flange + R along the flange z axis.
    pub fn tip(&self, q: &Joints) -> Point {
        (self.flange(q) * nalgebra::Point3::new(0.0, 0.0, self.tool_length)).coords
    }
    /// The unit tool axis of `q` (flange z, pointing from the flange to the tip).
    pub fn axis(&self, q: &Joints) -> Vector3<f64> {
        self.flange(q).rotation * Vector3::z()
    }
}

/// An entry point of one task: where and how the tool starts (and, for closed contours and points,
/// ends) the task, and the robot configurations at entry and exit.
#[derive(Debug, Clone, PartialEq)]
pub struct EntryPoint {
    /// Index of the task.
    pub task: usize,
    /// Parameter of the neighbourhood on the nominal path, `[0, 1)` for contours.
    pub k: f64,
    /// Tip offset from the nominal point in `M_w` coordinates (x along the normal), m.
    pub offset: [f64; 3],
    /// Orientation angles `(a, b, c)` in `M_w`, rad.
    pub angles: [f64; 3],
    /// Direction of processing.
    pub dir: Dir,
    /// `conf_best`: the entry configuration (rad); `None` when unreachable.
    pub q: Option<Joints>,
    /// The configuration in which the robot leaves the task (rad); `None` when unreachable.
    pub q_exit: Option<Joints>,
}

impl EntryPoint {
    /// An entry without configurations.
    pub fn new(task: usize, k: f64, offset: [f64; 3], angles: [f64; 3], dir: Dir) -> Self {
        EntryPoint {
            task,
            k,
            offset,
            angles,
            dir,
            q: None,
            q_exit: None,
        }
    }
    /// The tool-tip target (world, m): nominal point + offset in `M_w`.
    pub fn point(&self, task: &Task) -> Point {
        let (p, m) = task.frame(self.k, self.dir);
        p + m * Vector3::from(self.offset)
    }
    /// GetGoal(EP) (Equation 5.1): the flange pose.
    pub fn goal(&self, task: &Task, tool_length: f64) -> Isometry3<f64> {
        let (p, m) = task.frame(self.k, self.dir);
        get_goal(
            &(p + m * Vector3::from(self.offset)),
            &m,
            &self.angles,
            tool_length,
        )
    }
    /// Whether both configurations are known.
    pub fn is_reachable(&self) -> bool {
        self.q.is_some() && self.q_exit.is_some()
    }
}
