//! The relaxed effective task as the Smoothed RBA sees it: a nominal tool path `k ∈ [0, 1]` with a
//! neighbourhood at every `k`, discretised into via-neighbourhoods at `k ∈ {0, 1/m, …, 1}` (Section 6.3.1).
//!
//! Component3-local types that cover the two kinds of the case studies — a tool-tip path on a
//! closed contour with a disk relaxation and an orientation window (the knife of Section 7.2), and an arc
//! of a source around an isocentre with a truncated-cone relaxation (the C-arm of Section 7.3.1, which the
//! relaxed-task model of [`crate::task`] does not describe: its tool length varies) — built from a
//! [`crate::task::Task`] by [`SmoothTask::from_task`] where they can be, and using that model's
//! neighbourhood frame convention and its GetGoal ([`crate::task::get_goal`], Equation 5.1): X_w = surface
//! normal (for the arc: from the isocentre to the nominal source), Z_w = tangent in the direction of
//! processing, Y_w = Z_w × X_w; flange position = task point + R·(sin a cos b, sin a sin b, cos a) in M_w,
//! orientation `M_w·RotZ(b)·RotY(a)·RotZ(c)·RotX(180°)` (flange z axis pointing at the task point).

use nalgebra::{Isometry3, Matrix3, Rotation3, Vector3};

use crate::geometry::{Contour, Point, Region};
use crate::{Error, Result};

/// The nominal path of a task.
#[derive(Debug, Clone)]
pub enum NominalPath {
    /// The tool tip follows a closed contour from `k0` once round, counter-clockwise (`dir = 1`) or
    /// clockwise (`dir = −1`) about the contour's normal.
    Contour {
        /// The contour.
        contour: Contour,
        /// Entry parameter.
        k0: f64,
        /// +1 or −1.
        dir: f64,
    },
    /// The tool points at `isocentre` from a source moving on an arc of `sweep` rad about `axis`, starting
    /// in the direction `start` (unit, ⟂ axis); the nominal distance is the tool length.
    Arc {
        /// The point of interest, m.
        isocentre: Point,
        /// Unit rotation axis of the arc.
        axis: Vector3<f64>,
        /// Unit direction from the isocentre to the first source position.
        start: Vector3<f64>,
        /// Swept angle, rad (positive about `axis`).
        sweep: f64,
    },
}

/// The neighbourhood of every `k`: tip offsets in a disk of the surface plane (Y_w, Z_w), angles in a
/// window, optionally within a cone about the nominal approach, and a tool-length range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbourhood {
    /// Radius of the tip-offset disk in the Y_w–Z_w plane, m.
    pub radius: f64,
    /// Largest offset of the tool tip off that plane (along X_w), m: the via points lie in the plane, the
    /// path between them may leave it by this much ([`super::deviation::PLANE_TOLERANCE`] for a disk).
    pub plane: f64,
    /// `[a_l, a_u]`, `[b_l, b_u]`, `[c_l, c_u]`, rad.
    pub window: [[f64; 2]; 3],
    /// The nominal angles (start of the search), rad.
    pub nominal: [f64; 3],
    /// If set: the approach direction must stay within this angle (rad) of the nominal one.
    pub cone: Option<f64>,
    /// Tool length range `[R_l, R_u]`, m (the nominal length is `nominal_length`).
    pub length: [f64; 2],
    /// Nominal tool length, m.
    pub nominal_length: f64,
}

/// A via point inside its neighbourhood: `x = [dy, dz, a, b, c, R]` (m, rad, m).
pub type ViaVars = [f64; 6];

/// One via-neighbourhood: its parameter, nominal task point, frame `M_w` and neighbourhood.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Via {
    /// Parameter `k` on the nominal path.
    pub k: f64,
    /// Nominal task point, m.
    pub point: Point,
    /// Frame `M_w`.
    pub frame: Matrix3<f64>,
    /// The neighbourhood (at a sharp corner of a contour the window of `c` spans both tangents).
    pub hood: Neighbourhood,
    /// Start variables other than the nominal ones (those of Component2's entry point, at every via).
    pub start: Option<ViaVars>,
}

impl Via {
    /// The flange pose with variables `x`.
    pub fn pose(&self, x: &ViaVars) -> Isometry3<f64> {
        goal(
            &(self.point + self.frame * Vector3::new(0.0, x[0], x[1])),
            &self.frame,
            [x[2], x[3], x[4]],
            x[5],
        )
    }
    /// The nominal variables.
    pub fn nominal(&self) -> ViaVars {
        let h = &self.hood;
        self.start.unwrap_or([
            0.0,
            0.0,
            h.nominal[0],
            h.nominal[1],
            h.nominal[2],
            h.nominal_length,
        ])
    }
    /// Half-ranges of the variables (0: not searched).
    pub fn ranges(&self) -> ViaVars {
        let h = &self.hood;
        let w = |i: usize| 0.5 * (h.window[i][1] - h.window[i][0]);
        [
            h.radius,
            h.radius,
            w(0),
            w(1),
            w(2),
            0.5 * (h.length[1] - h.length[0]),
        ]
    }
    /// Whether `x` lies in the neighbourhood.
    pub fn contains(&self, x: &ViaVars) -> bool {
        self.hood.contains(x)
    }
}

impl Neighbourhood {
    /// Whether `x` lies in the neighbourhood.
    pub fn contains(&self, x: &ViaVars) -> bool {
        if x[0].hypot(x[1]) > self.radius * (1.0 + 1e-12) {
            return false;
        }
        for i in 0..3 {
            if x[2 + i] < self.window[i][0] || x[2 + i] > self.window[i][1] {
                return false;
            }
        }
        if let Some(cone) = self.cone {
            let d = approach(x[2], x[3])
                .dot(&approach(self.nominal[0], self.nominal[1]))
                .clamp(-1.0, 1.0)
                .acos();
            if d > cone {
                return false;
            }
        }
        x[5] >= self.length[0] && x[5] <= self.length[1]
    }
    /// The neighbourhood shrunk by `f` (< 1) about its nominal values (a safety margin).
    pub fn shrunk(&self, f: f64) -> Neighbourhood {
        let mut h = *self;
        h.radius *= f;
        h.plane *= f;
        for i in 0..3 {
            let [lo, hi] = h.window[i];
            h.window[i] = [
                h.nominal[i] - f * (h.nominal[i] - lo),
                h.nominal[i] + f * (hi - h.nominal[i]),
            ];
        }
        h.cone = h.cone.map(|c| c * f);
        let [lo, hi] = h.length;
        h.length = [
            h.nominal_length - f * (h.nominal_length - lo),
            h.nominal_length + f * (hi - h.nominal_length),
        ];
        h
    }
}

/// A relaxed task for the Smoothed RBA.
#[derive(Debug, Clone)]
pub struct SmoothTask {
    /// Name.
    pub name: String,
    /// Nominal path.
    pub path: NominalPath,
    /// Neighbourhood of every `k`.
    pub hood: Neighbourhood,
    /// Variables of the entry via (and of the exit via of a closed contour) when they are given, e.g. by
    /// an entry point of Component2; `None`: the nominal ones.
    pub entry: Option<ViaVars>,
    /// The dissertation's case studies ([`super::scenario`], `racingline smooth`): between the via points
    /// the guard keeps the tip in a ball of the disk's radius and the angles `a`, `b` in the nearest frame,
    /// and leaves `c` to the vias (whose window spans both tangents at a sharp corner) — the discretised model
    /// of Section 6.3.1 that the Component3 figures were measured with. `false` (from
    /// [`SmoothTask::from_task`], plans): the disk's true shape and all three angles, as the independent
    /// verifier checks ([`SmoothTask::deviation`]).
    pub case_study: bool,
    /// The led start path's smoothing length, m (0: none; [`super::lead`], plans only).
    pub lead: f64,
    /// With the path's peak speed and A6's bounds, the start path follows the designed heading of least
    /// max jerk instead ([`super::heading`], plans only; it takes precedence over `lead`).
    pub designed_lead: Option<super::heading::HeadingLimits>,
}

/// Unit approach `(sin a cos b, sin a sin b, cos a)`.
pub fn approach(a: f64, b: f64) -> Vector3<f64> {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    Vector3::new(sa * cb, sa * sb, ca)
}

/// GetGoal (Equation 5.1) of the relaxed-task model: the flange (`tool0`) pose for task point `p`, frame
/// `m_w`, angles and tool length `r`.
pub fn goal(p: &Point, m_w: &Matrix3<f64>, angles: [f64; 3], r: f64) -> Isometry3<f64> {
    crate::task::get_goal(p, m_w, &angles, r)
}

impl SmoothTask {
    /// The Smoothed RBA's view of a task of the relaxed-task model ([`crate::task::Task`]): a closed contour
    /// with no or a disk relaxation, processed from `k0` in `dir` with a tool of `tool_length` m; the search
    /// starts at the middle of the window.
    pub fn from_task(
        task: &crate::task::Task,
        tool_length: f64,
        k0: f64,
        dir: crate::task::Dir,
    ) -> Result<SmoothTask> {
        use crate::task::{Relaxation, TaskKind};
        let TaskKind::Contour(contour) = &task.kind else {
            return Err(Error::invalid(
                "task",
                None,
                &task.name,
                "the Smoothed RBA takes closed contours (or arcs of its own files)",
            ));
        };
        let radius = match task.tolerance {
            Relaxation::None => 0.0,
            Relaxation::Disk { radius } => radius,
            other => {
                return Err(Error::invalid(
                    "tolerance",
                    None,
                    format!("{other:?}"),
                    "the Smoothed RBA takes no or a disk relaxation",
                ))
            }
        };
        let w = &task.window;
        let t = SmoothTask {
            name: task.name.clone(),
            path: NominalPath::Contour {
                contour: contour.clone(),
                k0,
                dir: dir.sign(),
            },
            hood: Neighbourhood {
                radius,
                plane: if radius > 0.0 {
                    super::deviation::PLANE_TOLERANCE
                } else {
                    0.0
                },
                window: [w.a, w.b, w.c],
                nominal: w.middle(),
                cone: None,
                length: [tool_length, tool_length],
                nominal_length: tool_length,
            },
            entry: None,
            case_study: false,
            lead: 0.0,
            designed_lead: None,
        };
        t.validate()?;
        Ok(t)
    }

    /// Checks the neighbourhood; messages name the field.
    pub fn validate(&self) -> Result<()> {
        let h = &self.hood;
        if !(h.radius.is_finite() && h.radius >= 0.0) {
            return Err(Error::invalid(
                "tolerance.radius",
                None,
                h.radius,
                "must be a finite length >= 0 in m",
            ));
        }
        for (i, name) in ["a", "b", "c"].iter().enumerate() {
            let [lo, hi] = h.window[i];
            if !(lo <= hi && lo <= h.nominal[i] && h.nominal[i] <= hi) {
                return Err(Error::invalid(
                    format!("window_deg.{name}"),
                    None,
                    format!(
                        "[{}, {}] with nominal {}",
                        lo.to_degrees(),
                        hi.to_degrees(),
                        h.nominal[i].to_degrees()
                    ),
                    "bounds must be ordered and contain the nominal angle",
                ));
            }
        }
        if !(h.length[0] <= h.nominal_length
            && h.nominal_length <= h.length[1]
            && h.length[0] >= 0.0)
        {
            return Err(Error::invalid(
                "tool_length",
                None,
                format!("{:?}", h.length),
                "range must contain the nominal length",
            ));
        }
        if let NominalPath::Contour { contour, .. } = &self.path {
            contour.validate()?;
            let len = contour.length();
            if len.is_nan() || len <= 0.0 {
                return Err(Error::invalid(
                    "curve",
                    None,
                    contour.length(),
                    "the task is empty: its path has no length",
                ));
            }
        }
        if let NominalPath::Arc {
            sweep, axis, start, ..
        } = &self.path
        {
            if !(sweep.is_finite() && *sweep != 0.0)
                || (axis.norm() - 1.0).abs() > 1e-9
                || axis.dot(start).abs() > 1e-9
            {
                return Err(Error::invalid(
                    "arc",
                    None,
                    sweep,
                    "needs a unit axis, a start direction ⟂ axis and a sweep ≠ 0",
                ));
            }
        }
        Ok(())
    }

    /// Whether the path is closed (the tool turns a full revolution).
    pub fn is_closed(&self) -> bool {
        matches!(self.path, NominalPath::Contour { .. })
    }

    /// Length of the nominal tool-tip (contour) or source (arc) path, m.
    pub fn length(&self) -> f64 {
        match &self.path {
            NominalPath::Contour { contour, .. } => contour.length(),
            NominalPath::Arc { sweep, .. } => sweep.abs() * self.hood.nominal_length,
        }
    }

    /// Nominal task point and frame `M_w` at `k ∈ [0, 1]`.
    pub fn frame(&self, k: f64) -> (Point, Matrix3<f64>) {
        match &self.path {
            NominalPath::Contour { contour, k0, dir } => {
                let kk = (k0 + dir * k).rem_euclid(1.0);
                let x = contour
                    .frame
                    .as_ref()
                    .map_or(Vector3::z(), |f| f.rotate(&Vector3::z()));
                let z = contour.tangent_at(kk) * *dir;
                let z = (z - x * x.dot(&z)).normalize();
                (
                    contour.point_at(kk),
                    Matrix3::from_columns(&[x, z.cross(&x), z]),
                )
            }
            NominalPath::Arc {
                isocentre,
                axis,
                start,
                sweep,
            } => {
                let r =
                    Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*axis), sweep * k);
                let x = r * start;
                let z = axis.cross(&x) * sweep.signum();
                (*isocentre, Matrix3::from_columns(&[x, z.cross(&x), z]))
            }
        }
    }

    /// The via-neighbourhoods at `k = j / m`, `j = 0..=m`. At a sharp corner of a contour (the tangent
    /// turns by θ > 1°) the frame takes the bisecting tangent and the window of `c` grows by θ/2 on each
    /// side: every tangent direction between the two sides is a tangent of the corner.
    pub fn discretise(&self, m: usize) -> Vec<Via> {
        self.discretise_at(&super::via_params(m))
    }

    /// The via-neighbourhoods at the parameters `ks` (increasing, from 0 to 1).
    pub fn discretise_at(&self, ks: &[f64]) -> Vec<Via> {
        let designed = self.designed_heading();
        ks.iter()
            .map(|&k| {
                let (point, frame) = self.frame(k);
                // With a given entry (Component2's), every via starts at the entry's variables: the start
                // path is the nominal path as processed from that entry (what Component2 tracked to its
                // exit configuration), not a jump from the entry to the middle of the window.
                let mut via = Via {
                    k,
                    point,
                    frame,
                    hood: self.hood,
                    start: self.entry,
                };
                if let NominalPath::Contour { contour, k0, dir } = &self.path {
                    let eps = 1e-9;
                    let kk = (k0 + dir * k).rem_euclid(1.0);
                    let (t0, t1) = (
                        contour.tangent_at(kk - eps) * *dir,
                        contour.tangent_at(kk + eps) * *dir,
                    );
                    let turn = t0.dot(&t1).clamp(-1.0, 1.0).acos();
                    if turn > 1f64.to_radians() {
                        let x = frame.column(0).into_owned();
                        let z = (t0 + t1) - x * x.dot(&(t0 + t1));
                        let z = z.normalize();
                        via.frame = Matrix3::from_columns(&[x, z.cross(&x), z]);
                        via.hood.window[2] = [
                            self.hood.window[2][0] - 0.5 * turn,
                            self.hood.window[2][1] + 0.5 * turn,
                        ];
                    }
                }
                // A led start path (plans with a lead): the knife's heading smoothed along the path.
                let start = match &designed {
                    Some(d) => self.designed_start(&via, d),
                    None => self.led_start(&via),
                };
                if let Some(x) = start {
                    via.start = Some(x);
                }
                via
            })
            .collect()
    }
}
