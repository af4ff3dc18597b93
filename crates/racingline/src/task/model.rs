//! The relaxed effective task (Definitions 10–13): kinds, position relaxations, directions of processing
//! and the neighbourhood frame `M_w` of every parameter value `k`.

use super::window::Window;
use crate::geometry::{Contour, Point, Region};
use crate::{Error, Result};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// The position relaxation of a neighbourhood: where the tool tip may be around the nominal point.
/// Offsets are taken in the neighbourhood frame `M_w` (x = surface normal, y sideways, z along the path).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Relaxation {
    /// The nominal point exactly.
    #[default]
    None,
    /// A disk of `radius` m in the surface plane (offsets in Y_w, Z_w).
    Disk {
        /// Radius, m.
        radius: f64,
    },
    /// A ball of `radius` m.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A box with edge lengths `extent` m along X_w, Y_w, Z_w, centred on the nominal point.
    Box {
        /// Edge lengths, m.
        extent: [f64; 3],
    },
}

impl Relaxation {
    /// The largest distance (m) of an admissible tip position from the nominal point.
    pub fn radius(&self) -> f64 {
        match *self {
            Relaxation::None => 0.0,
            Relaxation::Disk { radius } | Relaxation::Sphere { radius } => radius,
            Relaxation::Box { extent } => 0.5 * Vector3::from(extent).norm(),
        }
    }
    /// Whether the offset (M_w coordinates, m) is admissible, up to `tol` m.
    pub fn contains(&self, d: &[f64; 3], tol: f64) -> bool {
        match *self {
            Relaxation::None => d.iter().all(|x| x.abs() <= tol),
            Relaxation::Disk { radius } => d[0].abs() <= tol && d[1].hypot(d[2]) <= radius + tol,
            Relaxation::Sphere { radius } => Vector3::from(*d).norm() <= radius + tol,
            Relaxation::Box { extent } => (0..3).all(|i| d[i].abs() <= 0.5 * extent[i] + tol),
        }
    }
    /// The offset components Stage 2 searches (indices into x, y, z) and their first step, m.
    pub fn free_axes(&self) -> Vec<(usize, f64)> {
        match *self {
            Relaxation::None => vec![],
            Relaxation::Disk { radius } => vec![(1, 0.5 * radius), (2, 0.5 * radius)],
            Relaxation::Sphere { radius } => (0..3).map(|i| (i, 0.5 * radius)).collect(),
            Relaxation::Box { extent } => (0..3)
                .filter(|&i| extent[i] > 0.0)
                .map(|i| (i, 0.25 * extent[i]))
                .collect(),
        }
    }
    fn validate(&self) -> Result<()> {
        let check = |field: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(
                    field,
                    None,
                    v,
                    "must be a finite length >= 0 in m",
                ))
            }
        };
        match *self {
            Relaxation::None => Ok(()),
            Relaxation::Disk { radius } | Relaxation::Sphere { radius } => {
                check("tolerance.radius", radius)
            }
            Relaxation::Box { extent } => {
                for (i, e) in extent.iter().enumerate() {
                    check(&format!("tolerance.extent[{i}]"), *e)?;
                }
                Ok(())
            }
        }
    }
}

/// The direction of processing a task may be given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Counter-clockwise about the surface normal (a contour's increasing `k`; a segment from `from` to `to`).
    #[default]
    Ccw,
    /// Clockwise (decreasing `k`; a segment from `to` to `from`).
    Cw,
    /// Either: the optimiser chooses.
    Either,
}

/// A resolved direction: the one a solution processes the task in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dir {
    /// Counter-clockwise / forward.
    Ccw,
    /// Clockwise / backward.
    Cw,
}

impl Dir {
    /// +1 for [`Dir::Ccw`], −1 for [`Dir::Cw`].
    pub fn sign(self) -> f64 {
        match self {
            Dir::Ccw => 1.0,
            Dir::Cw => -1.0,
        }
    }
    /// `"ccw"` or `"cw"`.
    pub fn name(self) -> &'static str {
        match self {
            Dir::Ccw => "ccw",
            Dir::Cw => "cw",
        }
    }
}

impl Direction {
    /// The directions a solution may use.
    pub fn allowed(self) -> &'static [Dir] {
        match self {
            Direction::Ccw => &[Dir::Ccw],
            Direction::Cw => &[Dir::Cw],
            Direction::Either => &[Dir::Ccw, Dir::Cw],
        }
    }
}

/// What the tool does.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskKind {
    /// A closed contour, entered and left at any point `k ∈ [0, 1)`; the window is tied to the tangent,
    /// so processing turns the tool through a full revolution about the normal.
    Contour(Contour),
    /// One directed half of an open segment (Section 2.5): entered at its start, left at its end; the
    /// window is tied to the segment direction. `k` is not free.
    Segment {
        /// Start point (world, m).
        from: Point,
        /// End point (world, m).
        to: Point,
        /// Surface normal (unit).
        normal: Vector3<f64>,
    },
    /// A point (area) task such as a camera shot: entry = exit pose; the window's Z_w is `reference`.
    Point {
        /// The point (world, m).
        at: Point,
        /// Surface normal (unit).
        normal: Vector3<f64>,
        /// A unit direction perpendicular to the normal that fixes Z_w.
        reference: Vector3<f64>,
    },
}

/// A relaxed effective task with its neighbourhoods.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// Name, for messages and output.
    pub name: String,
    /// Geometry.
    pub kind: TaskKind,
    /// Position relaxation of every neighbourhood.
    pub tolerance: Relaxation,
    /// Orientation window of every neighbourhood (rad).
    pub window: Window,
    /// The directions of processing allowed.
    pub direction: Direction,
}

impl Task {
    /// Whether `k` is a free parameter (closed contours only).
    pub fn k_is_free(&self) -> bool {
        matches!(self.kind, TaskKind::Contour(_))
    }
    /// The surface normal (X_w) at `k`.
    fn normal(&self) -> Vector3<f64> {
        match &self.kind {
            TaskKind::Contour(c) => c
                .frame
                .as_ref()
                .map_or(Vector3::z(), |f| f.rotate(&Vector3::z())),
            TaskKind::Segment { normal, .. } | TaskKind::Point { normal, .. } => *normal,
        }
    }
    /// The nominal point at `k` processed in `dir` and the frame `M_w` there: X_w = normal, Z_w = unit
    /// tangent in the direction of processing, Y_w = Z_w × X_w.
    pub fn frame(&self, k: f64, dir: Dir) -> (Point, Matrix3<f64>) {
        let x = self.normal();
        let (p, z) = match &self.kind {
            TaskKind::Contour(c) => (c.point_at(k), c.tangent_at(k) * dir.sign()),
            TaskKind::Segment { from, to, .. } => {
                let t = (to - from).normalize();
                match dir {
                    Dir::Ccw => (*from, t),
                    Dir::Cw => (*to, -t),
                }
            }
            TaskKind::Point { at, reference, .. } => (*at, *reference),
        };
        // Re-orthogonalise against roundoff: the tangent of a contour lies in its plane.
        let z = (z - x * x.dot(&z)).normalize();
        (p, Matrix3::from_columns(&[x, z.cross(&x), z]))
    }
    /// The nominal point and frame at fraction `s ∈ [0, 1]` of processing from entry `k` in `dir`
    /// (what the tool follows while it processes the task).
    pub fn along(&self, k: f64, dir: Dir, s: f64) -> (Point, Matrix3<f64>) {
        match &self.kind {
            // After a full revolution exactly the entry frame: at a sharp corner k + 1 may round onto the
            // other edge and take its tangent (found by the property tests).
            TaskKind::Contour(_) if s >= 1.0 => self.frame(k, dir),
            TaskKind::Contour(_) => self.frame(k + dir.sign() * s, dir),
            TaskKind::Segment { from, to, .. } => {
                let (_, m) = self.frame(k, dir);
                let p = match dir {
                    Dir::Ccw => from + (to - from) * s,
                    Dir::Cw => to + (from - to) * s,
                };
                (p, m)
            }
            TaskKind::Point { .. } => self.frame(k, dir),
        }
    }
    /// Length of the nominal path (m); 0 for a point.
    pub fn length(&self) -> f64 {
        match &self.kind {
            TaskKind::Contour(c) => c.length(),
            TaskKind::Segment { from, to, .. } => (to - from).norm(),
            TaskKind::Point { .. } => 0.0,
        }
    }
    /// Distance (m) of `p` from the nominal path.
    pub fn distance(&self, p: &Point) -> f64 {
        match &self.kind {
            TaskKind::Contour(c) => c.distance(p),
            TaskKind::Segment { from, to, .. } => {
                let d = to - from;
                let t = ((p - from).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
                (p - (from + d * t)).norm()
            }
            TaskKind::Point { at, .. } => (p - at).norm(),
        }
    }
    /// The parameter of the entry nearest to `p` (contours; 0 otherwise).
    pub fn param_of(&self, p: &Point) -> f64 {
        match &self.kind {
            TaskKind::Contour(c) => c.param_of(p),
            _ => 0.0,
        }
    }
    /// Checks geometry, window and tolerance; messages name the field (the caller adds the task).
    pub fn validate(&self) -> Result<()> {
        match &self.kind {
            TaskKind::Contour(c) => c.validate()?,
            TaskKind::Segment { from, to, normal } => {
                let d = to - from;
                if !(d.norm() > 1e-9 && d.iter().all(|x| x.is_finite())) {
                    return Err(Error::invalid(
                        "to",
                        None,
                        fmt3(to),
                        "a segment must have two distinct finite ends",
                    ));
                }
                check_normal(normal, Some(&d))?;
            }
            TaskKind::Point {
                at,
                normal,
                reference,
            } => {
                if !at.iter().all(|x| x.is_finite()) {
                    return Err(Error::invalid("at", None, fmt3(at), "must be finite"));
                }
                check_normal(normal, Some(reference))?;
            }
        }
        self.window.validate("window_deg", None)?;
        self.tolerance.validate()
    }
}

fn fmt3(p: &Vector3<f64>) -> String {
    format!("[{}, {}, {}]", p.x, p.y, p.z)
}

fn check_normal(n: &Vector3<f64>, other: Option<&Vector3<f64>>) -> Result<()> {
    let off_unit = (n.norm() - 1.0).abs();
    if off_unit.is_nan() || off_unit >= 1e-9 {
        return Err(Error::invalid(
            "normal",
            None,
            fmt3(n),
            "must be a unit vector",
        ));
    }
    if let Some(o) = other {
        if o.normalize().cross(n).norm() < 1e-6 {
            return Err(Error::invalid(
                "normal",
                None,
                fmt3(n),
                "must not be parallel to the path direction",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Curve, Frame, Rotation};

    fn circle_task(direction: Direction) -> Task {
        let f = Frame::new([1.0, 0.0, 0.5], Rotation::rpy(0.0, -0.3, 0.0));
        Task {
            name: "c".into(),
            kind: TaskKind::Contour(Contour::placed(
                Curve::Circle {
                    center: [0.0, 0.0],
                    radius: 0.1,
                },
                f,
            )),
            tolerance: Relaxation::Disk { radius: 0.002 },
            window: Window::knife(),
            direction,
        }
    }

    #[test]
    fn frame_convention_normal_tangent_side() {
        let t = circle_task(Direction::Either);
        for dir in [Dir::Ccw, Dir::Cw] {
            let (p, m) = t.frame(0.3, dir);
            assert!((m.transpose() * m - Matrix3::identity()).amax() < 1e-14);
            assert!((m.determinant() - 1.0).abs() < 1e-14);
            let n = Vector3::new(-(0.3f64).sin(), 0.0, (0.3f64).cos());
            assert!((m.column(0) - n).norm() < 1e-14);
            let TaskKind::Contour(c) = &t.kind else {
                unreachable!()
            };
            assert!((m.column(2) - c.tangent_at(0.3) * dir.sign()).norm() < 1e-14);
            assert!((p - c.point_at(0.3)).norm() < 1e-15);
        }
        // Processing a full revolution returns to the entry frame.
        let (p0, m0) = t.along(0.3, Dir::Cw, 0.0);
        let (p1, m1) = t.along(0.3, Dir::Cw, 1.0);
        assert!((p0 - p1).norm() < 1e-12 && (m0 - m1).amax() < 1e-12);
    }

    #[test]
    fn relaxations_contain_and_search_their_axes() {
        let d = Relaxation::Disk { radius: 0.003 };
        assert!(d.contains(&[0.0, 0.002, 0.002], 0.0));
        assert!(!d.contains(&[0.001, 0.0, 0.0], 1e-9));
        assert!(!d.contains(&[0.0, 0.003, 0.001], 1e-9));
        assert_eq!(d.free_axes(), vec![(1, 0.0015), (2, 0.0015)]);
        let b = Relaxation::Box {
            extent: [0.0, 0.02, 0.04],
        };
        assert!(b.contains(&[0.0, 0.01, -0.02], 1e-12) && !b.contains(&[0.0, 0.011, 0.0], 1e-9));
        assert_eq!(b.free_axes().len(), 2);
        assert!(Relaxation::None.free_axes().is_empty());
        assert!((Relaxation::Sphere { radius: 0.5 }.radius() - 0.5).abs() < 1e-15);
    }

    #[test]
    fn invalid_fields_are_named() {
        let mut t = circle_task(Direction::Ccw);
        t.tolerance = Relaxation::Disk { radius: -0.001 };
        assert_eq!(
            t.validate().unwrap_err().to_string(),
            "tolerance.radius: -0.001: must be a finite length >= 0 in m"
        );
        t.tolerance = Relaxation::Box {
            extent: [0.0, f64::NAN, 0.0],
        };
        assert_eq!(
            t.validate().unwrap_err().to_string(),
            "tolerance.extent[1]: NaN: must be a finite length >= 0 in m"
        );
        let s = Task {
            kind: TaskKind::Segment {
                from: Point::zeros(),
                to: Point::zeros(),
                normal: Vector3::z(),
            },
            ..circle_task(Direction::Ccw)
        };
        assert_eq!(
            s.validate().unwrap_err().to_string(),
            "to: [0, 0, 0]: a segment must have two distinct finite ends"
        );
        let s = Task {
            kind: TaskKind::Segment {
                from: Point::zeros(),
                to: Point::x(),
                normal: Vector3::x(),
            },
            ..circle_task(Direction::Ccw)
        };
        assert_eq!(
            s.validate().unwrap_err().to_string(),
            "normal: [1, 0, 0]: must not be parallel to the path direction"
        );
        let p = Task {
            kind: TaskKind::Point {
                at: Point::zeros(),
                normal: Vector3::new(0.0, 0.0, 2.0),
                reference: Vector3::x(),
            },
            ..circle_task(Direction::Ccw)
        };
        assert_eq!(
            p.validate().unwrap_err().to_string(),
            "normal: [0, 0, 2]: must be a unit vector"
        );
    }
}
