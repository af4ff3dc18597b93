//! Orientation windows and GetGoal (Equation 5.1 of the dissertation).
//!
//! A window `[a_l, a_u] × [b_l, b_u] × [c_l, c_u]` bounds the polar angle `a` and azimuth `b` of the tool
//! axis and the rotation `c` about it, in the neighbourhood frame `M_w` (radians here; degrees in files).
//! [`get_goal`] builds the flange (`tool0`) pose of an entry point exactly as Equation 5.1:
//! `M_rot = RotZ(b)·RotY(a)·RotZ(c)`, flange position = task point + `R·(sin a cos b, sin a sin b, cos a)`
//! in `M_w`, then `RotX(180°)` so the flange z axis points at the task point. [`angles_of`] inverts it.

use crate::geometry::Point;
use crate::{Error, Result};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Tolerance (rad) of [`Window::contains`]: angles recovered from a pose carry roundoff.
pub const WINDOW_TOLERANCE: f64 = 1e-7;

/// An orientation window in radians: polar angle `a`, azimuth `b`, rotation about the tool axis `c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// `[a_l, a_u]`, rad, within `[0, π]`.
    pub a: [f64; 2],
    /// `[b_l, b_u]`, rad, a span of at most 2π.
    pub b: [f64; 2],
    /// `[c_l, c_u]`, rad, a span of at most 2π.
    pub c: [f64; 2],
}

/// A window as written in a file: degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindowDeg {
    /// `[a_l, a_u]`, degrees.
    pub a: [f64; 2],
    /// `[b_l, b_u]`, degrees.
    pub b: [f64; 2],
    /// `[c_l, c_u]`, degrees.
    pub c: [f64; 2],
}

impl From<WindowDeg> for Window {
    fn from(w: WindowDeg) -> Self {
        let r = |x: [f64; 2]| [x[0].to_radians(), x[1].to_radians()];
        Window {
            a: r(w.a),
            b: r(w.b),
            c: r(w.c),
        }
    }
}

impl From<Window> for WindowDeg {
    fn from(w: Window) -> Self {
        let d = |x: [f64; 2]| [x[0].to_degrees(), x[1].to_degrees()];
        WindowDeg {
            a: d(w.a),
            b: d(w.b),
            c: d(w.c),
        }
    }
}

fn deg_text(x: [f64; 2]) -> String {
    let f = |v: f64| {
        let d = (v.to_degrees() * 1e9).round() / 1e9;
        format!("{}", d + 0.0)
    };
    format!("[{}, {}]", f(x[0]), f(x[1]))
}

impl Window {
    /// The window of Section 7.2 (Figure 7.3): a ∈ [30°, 150°], b ∈ [−15°, 15°], c ∈ [−5°, 5°].
    pub fn knife() -> Self {
        WindowDeg {
            a: [30.0, 150.0],
            b: [-15.0, 15.0],
            c: [-5.0, 5.0],
        }
        .into()
    }
    /// The middle of the window (the start values of Stage 2, Section 5.3.3.2).
    pub fn middle(&self) -> [f64; 3] {
        [
            0.5 * (self.a[0] + self.a[1]),
            0.5 * (self.b[0] + self.b[1]),
            0.5 * (self.c[0] + self.c[1]),
        ]
    }
    /// Bounds of angle `i` (0 = a, 1 = b, 2 = c).
    pub fn bounds(&self, i: usize) -> [f64; 2] {
        [self.a, self.b, self.c][i]
    }
    /// Whether `(a, b, c)` lies in the window, up to `tol` rad.
    pub fn contains(&self, angles: &[f64; 3], tol: f64) -> bool {
        (0..3).all(|i| {
            let [lo, hi] = self.bounds(i);
            angles[i] >= lo - tol && angles[i] <= hi + tol
        })
    }
    /// Checks the bounds; `field` is the window's path for the message (`"window_deg"`).
    pub fn validate(&self, field: &str, index: Option<usize>) -> Result<()> {
        for (name, [lo, hi], span) in [
            ("a", self.a, PI),
            ("b", self.b, 2.0 * PI),
            ("c", self.c, 2.0 * PI),
        ] {
            let text = deg_text([lo, hi]);
            let path = format!("{field}.{name}");
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(Error::invalid(
                    path,
                    index,
                    text,
                    "bounds must be finite numbers of degrees",
                ));
            }
            if lo > hi {
                return Err(Error::invalid(
                    path,
                    index,
                    text,
                    "lower bound must not exceed upper bound",
                ));
            }
            if hi - lo > span + 1e-12 {
                return Err(Error::invalid(
                    path,
                    index,
                    text,
                    format!("span must not exceed {} deg", span.to_degrees()),
                ));
            }
            if name == "a" && (lo < -1e-12 || hi > PI + 1e-12) {
                return Err(Error::invalid(
                    path,
                    index,
                    text,
                    "the polar angle must lie within [0, 180] deg",
                ));
            }
        }
        Ok(())
    }
}

fn rot_y(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::y_axis(), a).matrix()
}
fn rot_z(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::z_axis(), a).matrix()
}

/// `RotX(180°)`.
const ROT_X_PI: Matrix3<f64> = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);

/// `M_rot = RotZ(b)·RotY(a)·RotZ(c)`.
pub fn m_rot(angles: &[f64; 3]) -> Matrix3<f64> {
    rot_z(angles[1]) * rot_y(angles[0]) * rot_z(angles[2])
}

/// Unit tool direction from the task point to the flange in `M_w` coordinates: `(sin a cos b, sin a sin b, cos a)`.
pub fn approach(angles: &[f64; 3]) -> Vector3<f64> {
    let (sa, ca) = angles[0].sin_cos();
    let (sb, cb) = angles[1].sin_cos();
    Vector3::new(sa * cb, sa * sb, ca)
}

/// GetGoal (Equation 5.1): the flange (`tool0`) pose for the task point `point` (world frame, m), the
/// neighbourhood frame `m_w` (columns X_w, Y_w, Z_w in world coordinates), angles `(a, b, c)` (rad) and tool
/// length `r` (m). The flange z axis points from the flange at the task point.
pub fn get_goal(point: &Point, m_w: &Matrix3<f64>, angles: &[f64; 3], r: f64) -> Isometry3<f64> {
    let pos = point + m_w * (approach(angles) * r);
    let rot = m_w * m_rot(angles) * ROT_X_PI;
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rot));
    Isometry3::from_parts(Translation3::from(pos), q)
}

/// The angles `(a, b, c)` (rad) of a flange rotation in the frame `m_w` — the inverse of [`get_goal`]'s
/// orientation. `b` and `c` are taken in `(−π, π]`; at `a = 0` or `π` the split between `b` and `c` is
/// arbitrary (`b = 0`).
pub fn angles_of(flange: &UnitQuaternion<f64>, m_w: &Matrix3<f64>) -> [f64; 3] {
    let m = m_w.transpose() * flange.to_rotation_matrix().matrix() * ROT_X_PI;
    let z = m.column(2);
    let a = z[2].clamp(-1.0, 1.0).acos();
    let b = if z[0].hypot(z[1]) < 1e-12 {
        0.0
    } else {
        z[1].atan2(z[0])
    };
    let rc = rot_y(-a) * rot_z(-b) * m;
    let c = rc[(1, 0)].atan2(rc[(0, 0)]);
    [a, b, c]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn middle_of_the_knife_window_points_the_tool_along_the_normal() {
        let w = Window::knife();
        let mid = w.middle();
        assert!((mid[0] - PI / 2.0).abs() < 1e-15 && mid[1].abs() < 1e-15 && mid[2].abs() < 1e-15);
        // M_w: X_w = +z (normal), Z_w = +x (tangent), Y_w = Z_w x X_w = -y.
        let m_w = Matrix3::from_columns(&[Vector3::z(), -Vector3::y(), Vector3::x()]);
        let p = Point::new(1.9, 0.1, 0.5);
        let g = get_goal(&p, &m_w, &mid, 0.25);
        assert!((g.translation.vector - Point::new(1.9, 0.1, 0.75)).norm() < 1e-15);
        // The flange z axis points down at the task point.
        let z = g.rotation * Vector3::z();
        assert!((z + Vector3::z()).norm() < 1e-15);
        assert!((g.translation.vector + z * 0.25 - p).norm() < 1e-15);
    }

    #[test]
    fn goal_follows_equation_5_1_and_angles_invert_it() {
        let m_w = *Rotation3::from_euler_angles(0.3, -0.4, 1.1).matrix();
        let p = Point::new(0.5, -0.2, 0.9);
        for angles in [[0.6, -0.2, 0.05], [2.4, 0.25, -0.08], [PI / 2.0, 0.0, 0.0]] {
            let g = get_goal(&p, &m_w, &angles, 0.3);
            let (sa, ca) = angles[0].sin_cos();
            let (sb, cb) = angles[1].sin_cos();
            let ef = p + m_w * Vector3::new(0.3 * sa * cb, 0.3 * sa * sb, 0.3 * ca);
            assert!((g.translation.vector - ef).norm() < 1e-15);
            let back = angles_of(&g.rotation, &m_w);
            for i in 0..3 {
                assert!(
                    (back[i] - angles[i]).abs() < 1e-12,
                    "{angles:?} -> {back:?}"
                );
            }
        }
    }

    #[test]
    fn window_bounds_and_membership() {
        let w = Window::knife();
        assert!(w.contains(&[PI / 6.0, 0.0, 0.0], 0.0));
        assert!(!w.contains(&[PI / 6.0 - 1e-6, 0.0, 0.0], 1e-7));
        assert!(w.contains(&[PI / 6.0 - 1e-8, 0.0, 0.0], 1e-7));
        assert!(!w.contains(&[PI / 2.0, 16f64.to_radians(), 0.0], 1e-7));
        assert!(!w.contains(&[PI / 2.0, 0.0, -6f64.to_radians()], 1e-7));
        assert_eq!(w.bounds(2), w.c);
    }

    #[test]
    fn invalid_windows_are_named() {
        let bad = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
            Window::from(WindowDeg { a, b, c })
                .validate("window_deg", Some(3))
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            bad([150.0, 30.0], [-15.0, 15.0], [-5.0, 5.0]),
            "window_deg.a of item 3: [150, 30]: lower bound must not exceed upper bound"
        );
        assert_eq!(
            bad([0.0, 200.0], [-15.0, 15.0], [-5.0, 5.0]),
            "window_deg.a of item 3: [0, 200]: span must not exceed 180 deg"
        );
        assert_eq!(
            bad([-10.0, 100.0], [-15.0, 15.0], [-5.0, 5.0]),
            "window_deg.a of item 3: [-10, 100]: the polar angle must lie within [0, 180] deg"
        );
        assert_eq!(
            bad([30.0, 150.0], [-15.0, f64::NAN], [-5.0, 5.0]),
            "window_deg.b of item 3: [-15, NaN]: bounds must be finite numbers of degrees"
        );
        assert_eq!(
            bad([30.0, 150.0], [-15.0, 15.0], [5.0, -5.0]),
            "window_deg.c of item 3: [5, -5]: lower bound must not exceed upper bound"
        );
        assert_eq!(
            bad([30.0, 150.0], [-200.0, 200.0], [-5.0, 5.0]),
            "window_deg.b of item 3: [-200, 200]: span must not exceed 360 deg"
        );
        assert_eq!(
            bad([30.0, 190.0], [-15.0, 15.0], [-5.0, 5.0]),
            "window_deg.a of item 3: [30, 190]: the polar angle must lie within [0, 180] deg"
        );
        assert!(Window::knife().validate("window_deg", None).is_ok());
    }
}
