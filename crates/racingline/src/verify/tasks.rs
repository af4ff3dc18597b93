//! The effective samples against their task: from the entry (the supporting motion's last sample) to the
//! exit, the tool tip must lie within the task's relaxation at the point being processed, the tool
//! orientation within the window in the task's frame at that point, and the point must advance in the
//! direction of processing from the entry to the exit.
//!
//! The point being processed at a sample is found from the tip alone: the nominal point nearest to the tip
//! within a short stretch of the path after (and a little before) the previous sample's point — never the
//! nearest point of the whole path, which would accept a tip beside another part of the contour, or a
//! contour's exit as its entry. The offset is taken in that point's frame `M_w` and tested against the
//! relaxation's true shape: a disk's in-plane radius (Y_w, Z_w) and out-of-plane offset (X_w) up to
//! [`PLANE_SLACK`], a sphere's radius, a box's half extents per axis. The orientation is admissible if it
//! lies in the window of some point whose relaxation contains the tip, within the relaxation's reach of
//! the nearest point (the neighbourhood of Definition 12 at that point; at a corner of the path the frame
//! may be any one turning from the incoming to the outgoing tangent).

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::pose::{margin, point_and_frame, window_angles, ToolModel};
use super::structure::Visit;
use super::violation::{Summary, Violation, ViolationKind};
use crate::io::plan_file::PlanFile;
use crate::task::{Relaxation, Task, TaskKind};

/// Slack on the position relaxation, m.
pub const POSITION_SLACK: f64 = 1e-6;
/// Out-of-plane offset allowed on a disk relaxation, m: 0.5 mm. The joint-space spline between the Smoothed
/// RBA's via points (each in the plane) may leave the plane; its guard keeps it within 0.15 mm
/// (`smoothed::deviation::PLANE_TOLERANCE`, docs/verify.md, *Findings*).
pub const PLANE_SLACK: f64 = 5e-4;
/// Slack on the orientation window, rad: 0.5°. The Smoothed RBA's guard keeps all three angles inside the
/// window (shrunk to 95 %) at its arc samples and inside it at every output sample (docs/verify.md).
pub const WINDOW_SLACK: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// The largest admissible distance of the tip from its nominal point, m.
fn reach(r: &Relaxation) -> f64 {
    match *r {
        Relaxation::None => 0.0,
        Relaxation::Disk { radius } | Relaxation::Sphere { radius } => radius,
        Relaxation::Box { extent } => {
            0.5 * (extent[0].powi(2) + extent[1].powi(2) + extent[2].powi(2)).sqrt()
        }
    }
}

/// The processing fraction of the point nearest to `tip` on `[lo, hi]` (clamped to the task's range).
fn nearest(task: &Task, v: &Visit, tip: &Vector3<f64>, lo: f64, hi: f64) -> f64 {
    let d = |f: f64| (point_and_frame(task, v.k, v.dir, f).0 - tip).norm();
    let (lo, hi) = match task.kind {
        TaskKind::Contour(_) => (lo, hi),
        TaskKind::Segment { .. } => (lo.max(0.0), hi.min(1.0)),
        TaskKind::Point { .. } => return 0.0,
    };
    let length = task.length().max(1e-9);
    let steps = (((hi - lo) * length / 2e-4).ceil() as usize).clamp(8, 20_000);
    let h = (hi - lo) / steps as f64;
    let best = (0..=steps)
        .map(|i| lo + h * i as f64)
        .map(|f| (d(f), f))
        .fold((f64::INFINITY, lo), |a, b| if b.0 < a.0 { b } else { a })
        .1;
    // Golden-section refinement on the bracket around the best grid point.
    let (mut a, mut b) = ((best - h).max(lo), (best + h).min(hi));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c, e) = (b - g * (b - a), a + g * (b - a));
        if d(c) < d(e) {
            b = e;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// Use of the relaxation by the offset `d` (M_w coordinates, m): (used / allowed, violation).
fn relaxation(
    r: &Relaxation,
    d: &[f64; 3],
) -> (f64, Option<(ViolationKind, &'static str, f64, f64)>) {
    let use_of = |v: f64, bound: f64| {
        if bound > 0.0 {
            v / bound
        } else if v <= POSITION_SLACK {
            0.0
        } else {
            f64::INFINITY
        }
    };
    let pos = ViolationKind::Position;
    match *r {
        Relaxation::None => {
            let v = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            (
                use_of(v, 0.0),
                (v > POSITION_SLACK).then_some((
                    pos,
                    "distance of the tool tip from the nominal point (no relaxation)",
                    v,
                    0.0,
                )),
            )
        }
        Relaxation::Disk { radius } => {
            if d[0].abs() > PLANE_SLACK {
                return (
                    0.0,
                    Some((
                        ViolationKind::OutOfPlane,
                        "offset of the tool tip along the surface normal X_w (disk relaxation)",
                        d[0],
                        PLANE_SLACK,
                    )),
                );
            }
            let v = d[1].hypot(d[2]);
            (
                use_of(v, radius),
                (v > radius + POSITION_SLACK).then_some((
                    pos,
                    "in-plane offset of the tool tip (disk relaxation)",
                    v,
                    radius,
                )),
            )
        }
        Relaxation::Sphere { radius } => {
            let v = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            (
                use_of(v, radius),
                (v > radius + POSITION_SLACK).then_some((
                    pos,
                    "distance of the tool tip from the nominal point (sphere relaxation)",
                    v,
                    radius,
                )),
            )
        }
        Relaxation::Box { extent } => {
            let mut worst = 0.0f64;
            for i in 0..3 {
                let half = 0.5 * extent[i];
                worst = worst.max(use_of(d[i].abs(), half));
                if d[i].abs() > half + POSITION_SLACK {
                    const AXES: [&str; 3] = [
                        "offset along X_w (box relaxation)",
                        "offset along Y_w (box relaxation)",
                        "offset along Z_w (box relaxation)",
                    ];
                    return (worst, Some((pos, AXES[i], d[i], half)));
                }
            }
            (worst, None)
        }
    }
}

/// The frames `M_w` at fraction `f`: one, or at a corner of the path (the tangent turns within ±1 µm)
/// the fan of frames turning about the normal from the incoming to the outgoing tangent — the knife may
/// turn on the spot at a corner, as the planner's via windows allow.
fn frames_at(task: &Task, v: &Visit, f: f64, length: f64) -> Vec<Matrix3<f64>> {
    let eps = 1e-6 / length;
    let (_, before) = point_and_frame(task, v.k, v.dir, f - eps);
    let (_, after) = point_and_frame(task, v.k, v.dir, f + eps);
    let (x, zb, za) = (
        before.column(0).into_owned(),
        before.column(2).into_owned(),
        after.column(2).into_owned(),
    );
    let theta = x.dot(&zb.cross(&za)).atan2(zb.dot(&za));
    if theta.abs() < 1e-4 || matches!(task.kind, TaskKind::Point { .. }) {
        return vec![point_and_frame(task, v.k, v.dir, f).1];
    }
    (0..=16)
        .map(|i| {
            let (s, c) = (theta * i as f64 / 16.0).sin_cos();
            let z = zb * c + x.cross(&zb) * s;
            Matrix3::from_columns(&[x, z.cross(&x), z])
        })
        .collect()
}

/// The corners of the path between consecutive fractions of `grid` (where the tangent turns by more than
/// 0.5° between two of them), located by bisection on the tangent's jump to within 1e-12 of the length.
fn corners(task: &Task, v: &Visit, grid: &[f64], length: f64) -> Vec<f64> {
    if !matches!(task.kind, TaskKind::Contour(_)) {
        return vec![];
    }
    let z = |f: f64| {
        point_and_frame(task, v.k, v.dir, f)
            .1
            .column(2)
            .into_owned()
    };
    let turn = |a: f64, b: f64| z(a).dot(&z(b)).clamp(-1.0, 1.0).acos();
    let mut out = Vec::new();
    for w in grid.windows(2) {
        let (mut a, mut b) = (w[0], w[1]);
        if turn(a, b) < 0.5f64.to_radians() {
            continue;
        }
        while (b - a) * length > 1e-12 {
            let mid = 0.5 * (a + b);
            if turn(a, mid) >= turn(mid, b) {
                b = mid;
            } else {
                a = mid;
            }
        }
        out.push(0.5 * (a + b));
    }
    out
}

/// The smallest window margin of `angles` (rad; negative: outside) and the angle it belongs to.
fn window_margin(window: &crate::task::Window, angles: &[f64; 3]) -> (f64, usize) {
    (0..3)
        .map(|i| {
            let b = window.bounds(i);
            let wrap = i > 0 && b[1] - b[0] < std::f64::consts::TAU - 1e-9;
            (margin(angles[i], b, wrap), i)
        })
        .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a })
}

/// The pose at one sample against the neighbourhoods near fraction `f` (the nearest point): the
/// candidate points within the relaxation's reach of it, each with its frame (or corner fan). A pose is
/// admissible if some candidate's relaxation contains the tip and its window the orientation (the
/// neighbourhood of Definition 12 at that point). The first failure as a violation.
fn check_pose(
    task: &Task,
    v: &Visit,
    m: &Isometry3<f64>,
    tip: &Vector3<f64>,
    f: f64,
    summary: &mut Summary,
) -> Result<(), Violation> {
    let length = task.length().max(1e-9);
    let r = reach(&task.tolerance);
    let n = ((r / 2e-4).ceil() as usize).min(50);
    let rot = *m.rotation.to_rotation_matrix().matrix();
    let mut nearest_bad = None;
    let mut best: Option<(f64, usize, [f64; 3], f64)> = None;
    let mut grid: Vec<f64> = (0..=2 * n)
        .map(|j| {
            if n == 0 {
                f
            } else {
                f + (j as f64 - n as f64) / n as f64 * r / length
            }
        })
        .collect();
    grid.extend(corners(task, v, &grid, length));
    for (j, &fj) in grid.iter().enumerate() {
        let (point, m_w) = point_and_frame(task, v.k, v.dir, fj);
        let off = m_w.transpose() * (tip - point);
        let (used, bad) = relaxation(&task.tolerance, &[off.x, off.y, off.z]);
        if j == n {
            summary.position_use = summary.position_use.max(used);
            if matches!(task.tolerance, Relaxation::Disk { .. }) {
                summary.max_out_of_plane = summary.max_out_of_plane.max(off.x.abs());
            }
            nearest_bad = bad;
        }
        if bad.is_some() {
            continue;
        }
        for frame in frames_at(task, v, fj, length) {
            let angles = window_angles(&rot, &frame);
            let (mg, i) = window_margin(&task.window, &angles);
            if best.is_none_or(|b| mg > b.0) {
                best = Some((mg, i, angles, fj));
            }
        }
    }
    let Some((mg, i, angles, fj)) = best else {
        let (kind, what, value, bound) =
            nearest_bad.expect("the nearest point fails when none passes");
        return Err(
            Violation::new(kind, format!("{what} at {:.1} % of the task", 100.0 * f))
                .values(value, bound, "m"),
        );
    };
    summary.window_margin = summary.window_margin.min(mg);
    if mg < -WINDOW_SLACK {
        let b = task.window.bounds(i);
        let name = ["a", "b", "c"][i];
        let bound = if (angles[i] - b[0]).abs() < (angles[i] - b[1]).abs() {
            b[0]
        } else {
            b[1]
        };
        return Err(Violation::new(
            ViolationKind::Orientation,
            format!("window angle {name} (bounds [{:.3}, {:.3}] deg) in every frame within the relaxation, best at {:.1} % of the task", b[0].to_degrees(), b[1].to_degrees(), 100.0 * fj),
        )
        .values(angles[i].to_degrees(), bound.to_degrees(), "deg"));
    }
    Ok(())
}

/// Checks the samples `v.arrival..=v.end` of one visit; the first violation.
pub fn check_visit(
    tool: &ToolModel,
    task: &Task,
    v: &Visit,
    p: &PlanFile,
    summary: &mut Summary,
) -> Option<Violation> {
    let (t, q) = (&p.trajectory.t, &p.trajectory.q);
    let length = task.length().max(1e-9);
    let r = reach(&task.tolerance);
    let (mut f_prev, mut f_max) = (0.0f64, 0.0f64);
    let mut tip_prev = tool.pose(&q[v.arrival]).1;
    for k in v.arrival..=v.end {
        let (m, tip) = tool.pose(&q[k]);
        let ahead = ((tip - tip_prev).norm() + 2.0 * r + 1e-3) / length;
        let back = (3.0 * r + 2.0 * POSITION_SLACK) / length;
        let f = nearest(task, v, &tip, f_prev - back, f_prev + ahead.min(0.25));
        if let Err(e) = check_pose(task, v, &m, &tip, f, summary) {
            return Some(e.at(k, t[k]).task(&task.name));
        }
        if !matches!(task.kind, TaskKind::Point { .. }) {
            let first = k == v.arrival;
            let lag = (f_max - f) * length;
            if (first && f.abs() * length > r + POSITION_SLACK) || lag > r + POSITION_SLACK {
                let what = if first {
                    "the entry is off the start of the task by (along the path)"
                } else {
                    "the tool goes back along the task (against its direction) by"
                };
                let value = if first { f.abs() * length } else { lag };
                return Some(
                    Violation::new(ViolationKind::Direction, what)
                        .at(k, t[k])
                        .task(&task.name)
                        .values(value, r, "m"),
                );
            }
            f_max = f_max.max(f);
        }
        f_prev = f;
        tip_prev = tip;
    }
    if !matches!(task.kind, TaskKind::Point { .. })
        && v.end > v.arrival
        && (1.0 - f_prev) * length > r + POSITION_SLACK
    {
        return Some(
            Violation::new(
                ViolationKind::Direction,
                format!(
                    "the effective motion stops short of the task's end (at {:.1} %) by",
                    100.0 * f_prev
                ),
            )
            .at(v.end, t[v.end])
            .task(&task.name)
            .values((1.0 - f_prev) * length, r, "m"),
        );
    }
    None
}
