//! The verifier's own kinematics and task frames, written from their definitions and sharing no code with
//! the planner: the tool pose through [`SerialChain`] (the product of the joint transforms, not the OPW
//! solver) with the tool built here from the scenario's tool data (mount frame and tool length, not
//! `plan::tool_robot`); the neighbourhood frame `M_w` (Definition 12: X_w the surface normal, Z_w the unit
//! tangent in the direction of processing, Y_w = Z_w × X_w) and the window angles (a, b, c) of Equation 5.1
//! (`M_rot = RotZ(b)·RotY(a)·RotZ(c)`, the flange z axis pointing at the task point), both written again
//! here instead of calling `task::Task::frame` and `task::angles_of`. What is taken from the task is its
//! definition only: a contour's point and unit tangent at a parameter (`geometry::Contour`), a segment's
//! ends, a point task's point, normal and reference (tests prove the frames equal the planner's).

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use crate::geometry::Point;
use crate::kinematics::{Joints, SerialChain};
use crate::task::{Dir, Scenario, Task, TaskKind};

/// The tool of a scenario on an independent FK.
#[derive(Debug, Clone)]
pub struct ToolModel {
    chain: SerialChain,
    /// Robot base in the world (scenario) frame.
    base: Isometry3<f64>,
    /// Tool mount frame in `tool0`.
    mount: Isometry3<f64>,
    /// Tool length along the mount frame's z axis, m.
    length: f64,
}

impl ToolModel {
    /// The tool of `s`'s cell.
    pub fn new(s: &Scenario) -> ToolModel {
        let spec = s.cell.robot().spec();
        ToolModel {
            chain: s.cell.robot().chain(),
            base: spec.base,
            mount: s.cell.mount,
            length: s.cell.tool_length,
        }
    }
    /// The mount frame (the tool's base: its z axis is the tool axis) in the world, and the tool tip.
    pub fn pose(&self, q: &Joints) -> (Isometry3<f64>, Point) {
        let m = self.base * self.chain.fk(q) * self.mount;
        let tip = (m * Point3::new(0.0, 0.0, self.length)).coords;
        (m, tip)
    }
}

/// A task's nominal point and frame `M_w` at processing fraction `f` (0 at the entry, 1 at the exit).
pub fn point_and_frame(task: &Task, k0: f64, dir: Dir, f: f64) -> (Point, Matrix3<f64>) {
    let sign = match dir {
        Dir::Ccw => 1.0,
        Dir::Cw => -1.0,
    };
    let (p, normal, tangent) = match &task.kind {
        TaskKind::Contour(c) => {
            let k = (k0 + sign * f).rem_euclid(1.0);
            let n = match &c.frame {
                Some(fr) => fr.rotate(&Vector3::new(0.0, 0.0, 1.0)),
                None => Vector3::new(0.0, 0.0, 1.0),
            };
            (c.point_at(k), n, c.tangent_at(k) * sign)
        }
        TaskKind::Segment { from, to, normal } => {
            let (a, b) = if sign > 0.0 { (from, to) } else { (to, from) };
            let f = f.clamp(0.0, 1.0);
            (a + (b - a) * f, *normal, (b - a) / (b - a).norm())
        }
        TaskKind::Point {
            at,
            normal,
            reference,
        } => (*at, *normal, *reference),
    };
    let x = normal / normal.norm();
    let z = tangent - x * x.dot(&tangent);
    let z = z / z.norm();
    let y = z.cross(&x);
    (p, Matrix3::from_columns(&[x, y, z]))
}

/// The window angles (a, b, c), rad, of the tool mount rotation `r` (world) in the frame `m_w`: the
/// approach direction (from the task point to the flange, −z of the tool) is `(sin a cos b, sin a sin b,
/// cos a)` in `M_w`, and `c` is the remaining turn about the tool axis. `b` and `c` in (−π, π].
pub fn window_angles(r: &Matrix3<f64>, m_w: &Matrix3<f64>) -> [f64; 3] {
    // The tool frame in M_w, its y and z axes flipped (the RotX(180°) of Equation 5.1): = M_rot.
    let t = m_w.transpose() * r;
    let m = Matrix3::from_columns(&[
        t.column(0).into_owned(),
        -t.column(1).into_owned(),
        -t.column(2).into_owned(),
    ]);
    let approach = m.column(2);
    let a = approach.z.clamp(-1.0, 1.0).acos();
    let b = if approach.x.hypot(approach.y) < 1e-12 {
        0.0
    } else {
        approach.y.atan2(approach.x)
    };
    // M_rot's first column is RotZ(b)·RotY(a)·(cos c, sin c, 0): undo RotZ(b), RotY(a) on it.
    let (sb, cb) = b.sin_cos();
    let (sa, ca) = a.sin_cos();
    let col = m.column(0);
    let u = Vector3::new(cb * col.x + sb * col.y, -sb * col.x + cb * col.y, col.z);
    let v = Vector3::new(ca * u.x - sa * u.z, u.y, sa * u.x + ca * u.z);
    [a, b, v.y.atan2(v.x)]
}

/// How far `angle` (rad) lies inside `[lo, hi]` (negative: outside), taking angles modulo 2π for spans
/// below a full turn (`wrap`).
pub fn margin(angle: f64, [lo, hi]: [f64; 2], wrap: bool) -> f64 {
    let inside = |x: f64| (x - lo).min(hi - x);
    if !wrap {
        return inside(angle);
    }
    let tau = std::f64::consts::TAU;
    let shifts = [-2.0, -1.0, 0.0, 1.0, 2.0];
    shifts
        .iter()
        .map(|n| inside(angle + n * tau))
        .fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{angles_of, Scenario};
    use rand::{Rng, SeedableRng};

    #[test]
    fn tool_pose_equals_the_planners_tool_robot_by_a_separate_path() {
        let s = Scenario::builtin("plastic-cover").unwrap();
        let tool = ToolModel::new(&s);
        let planner = crate::plan::tool_robot(&s).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..500 {
            let q: Joints = std::array::from_fn(|_| rng.random_range(-2.5..2.5));
            let (m, tip) = tool.pose(&q);
            let want = planner.fk(&q);
            assert!((tip - want.translation.vector).norm() < 1e-9);
            assert!(m.rotation.angle_to(&want.rotation) < 1e-9);
        }
    }

    #[test]
    fn frames_and_angles_equal_the_planners_definitions() {
        let s = Scenario::builtin("dashboard-casing").unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for task in &s.tasks {
            for dir in [Dir::Ccw, Dir::Cw] {
                for _ in 0..20 {
                    let (k0, f) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
                    let (p, m) = point_and_frame(task, k0, dir, f);
                    let (pp, mm) = task.along(k0, dir, f);
                    assert!((p - pp).norm() < 1e-9, "{}", task.name);
                    assert!((m - mm).norm() < 1e-9, "{}", task.name);
                    let angles = [
                        rng.random_range(0.6..2.5),
                        rng.random_range(-3.0..3.0),
                        rng.random_range(-3.0..3.0),
                    ];
                    let goal = crate::task::get_goal(&p, &m, &angles, 0.2);
                    let r = *goal.rotation.to_rotation_matrix().matrix();
                    let got = window_angles(&r, &m);
                    let want = angles_of(&goal.rotation, &m);
                    for i in 0..3 {
                        assert!(
                            (got[i] - angles[i]).abs() < 1e-9 && (want[i] - angles[i]).abs() < 1e-9
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn margins_wrap_only_when_asked() {
        let pi = std::f64::consts::PI;
        assert!((margin(0.5, [0.0, 1.0], false) - 0.5).abs() < 1e-12);
        assert!(margin(-pi + 0.1, [3.0, 3.5], false) < 0.0);
        assert!(margin(-pi + 0.1, [3.0, 3.5], true) > 0.0);
    }
}
