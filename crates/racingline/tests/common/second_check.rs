//! A second check of a plan of the plastic cover (KR 30 L16) that shares no code with the planner or with
//! `racingline::verify`: the arm posed by the test's own product-of-exponentials FK from the robot's
//! published dimensions, the knife tip `tool_length` along the flange's x axis (KUKA's flange; the tool0
//! convention turns it to z), joint speeds by finite differences of `q` over the sample time, home at both
//! ends, and every effective sample's tip against the task's contour by its distance to 20 000 points of the
//! contour. `plan()` runs the verifier before it returns; this is the assertion that can still fail.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use racingline::plan::{Plan, SegmentKind};
use racingline::task::{Relaxation, Scenario, TaskKind};

/// The KR 30 L16's flange by the product of exponentials in the base frame: joint axes [−z, +y, +y, −x,
/// +y, −x] at all-zero joints, link offsets of the KUKA data sheet (0.815, 0.350, 1.200, 1.545 + 0.145,
/// flange 0.158 m).
pub fn poe_kr30l16_flange(q: &[f64; 6]) -> Isometry3<f64> {
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    let offsets = [
        0.815 * z,
        0.350 * x,
        1.200 * x,
        1.545 * x + 0.145 * z,
        Vector3::zeros(),
        Vector3::zeros(),
    ];
    let axes = [-z, y, y, -x, y, -x];
    let mut point = Vector3::zeros();
    let mut t = Isometry3::identity();
    for i in 0..6 {
        point += offsets[i];
        let r = UnitQuaternion::from_axis_angle(&Unit::new_normalize(axes[i]), q[i]);
        // exp([S_i] q_i) for a revolute joint about `axes[i]` through `point`.
        t *= Isometry3::from_parts(Translation3::from(point - r * point), r);
    }
    t * Isometry3::translation(point.x + 0.158, point.y, point.z)
}

/// The KR 30 L16's joint speed bounds (rad/s), the preset's data.
pub fn kr30l16_vmax() -> [f64; 6] {
    racingline::kinematics::preset("kr30l16")
        .unwrap()
        .spec()
        .max_velocity
}

/// The knife tip at `q`: `tool_length` along the flange's x axis.
pub fn tip(q: &[f64; 6], tool_length: f64) -> Vector3<f64> {
    let f = poe_kr30l16_flange(q);
    f.translation.vector + f.rotation * Vector3::new(tool_length, 0.0, 0.0)
}

/// The largest distance the tip may keep from the nominal contour: the relaxation's radius with the
/// verifier's out-of-plane slack (0.5 mm) and the contour sampling's chord error.
fn allowed(rel: &Relaxation, spacing: f64) -> f64 {
    let r = match rel {
        Relaxation::None => 0.0,
        Relaxation::Disk { radius } | Relaxation::Sphere { radius } => *radius,
        other => panic!("the cover has disks only, not {other:?}"),
    };
    (r * r + 0.0005f64.powi(2)).sqrt() + spacing + 1e-6
}

/// `Err(first problem)` unless the plan holds by the checks above (`vmax`: joint speed bounds, rad/s).
pub fn recheck(sc: &Scenario, p: &Plan, vmax: &[f64; 6]) -> Result<(), String> {
    let q = &p.trajectory.q;
    let dt = p.trajectory.dt;
    for (end, k) in [("start", 0), ("end", q.len() - 1)] {
        if (0..6).any(|i| (q[k][i] - sc.cell.home[i]).abs() > 1e-9) {
            return Err(format!("the plan does not {end} at home: {:?}", q[k]));
        }
    }
    for k in 1..q.len() {
        for i in 0..6 {
            let v = (q[k][i] - q[k - 1][i]) / dt;
            if v.abs() > vmax[i] * (1.0 + 1e-6) {
                return Err(format!(
                    "sample {k}: joint {} at {v} rad/s > {}",
                    i + 1,
                    vmax[i]
                ));
            }
        }
    }
    let mut seen = vec![false; sc.tasks.len()];
    for seg in p
        .segments
        .iter()
        .filter(|s| s.kind == SegmentKind::Effective)
    {
        let j = p.tasks[seg.task.ok_or("an effective segment without a task")?].task;
        if std::mem::replace(&mut seen[j], true) {
            return Err(format!("task {} processed twice", sc.tasks[j].name));
        }
        let TaskKind::Contour(c) = &sc.tasks[j].kind else {
            continue;
        };
        let n = 20_000;
        let points: Vec<Vector3<f64>> = (0..n).map(|m| c.point_at(m as f64 / n as f64)).collect();
        let bound = allowed(&sc.tasks[j].tolerance, 0.5 * c.length() / n as f64);
        for k in seg.start..=seg.end {
            let tp = tip(&q[k], sc.cell.tool_length);
            let d = points
                .iter()
                .map(|x| (x - tp).norm())
                .fold(f64::INFINITY, f64::min);
            if d > bound {
                let name = &sc.tasks[j].name;
                return Err(format!(
                    "sample {k}: tip {:.2} mm from {name} (bound {:.2} mm)",
                    d * 1e3,
                    bound * 1e3
                ));
            }
        }
    }
    match seen.iter().position(|s| !s) {
        Some(j) => Err(format!("task {} not processed", sc.tasks[j].name)),
        None => Ok(()),
    }
}
