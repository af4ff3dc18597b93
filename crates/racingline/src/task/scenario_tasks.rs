//! The tasks of a scenario file: each `tasks[i]` mapping with the file's `defaults` read into a [`Task`] in
//! the workpiece frame; every error names the file, the line and `tasks[i] (name).field`.

use super::model::{Direction, Relaxation, Task, TaskKind};
use super::window::{Window, WindowDeg};
use crate::geometry::{Contour, Curve, Frame};
use crate::{Error, Result};
use nalgebra::Vector3;
use serde::Deserialize;
use serde_norway::Value;

#[derive(Deserialize, Default, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct Defaults {
    #[serde(default)]
    window_deg: Option<WindowDeg>,
    #[serde(default)]
    tolerance: Option<Relaxation>,
    #[serde(default)]
    direction: Option<Direction>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTask {
    #[serde(default)]
    name: Option<String>,
    kind: String,
    #[serde(default)]
    curve: Option<Curve>,
    #[serde(default)]
    from: Option<[f64; 3]>,
    #[serde(default)]
    to: Option<[f64; 3]>,
    #[serde(default)]
    at: Option<[f64; 3]>,
    #[serde(default)]
    normal: Option<[f64; 3]>,
    #[serde(default)]
    reference: Option<[f64; 3]>,
    #[serde(default)]
    window_deg: Option<WindowDeg>,
    #[serde(default)]
    tolerance: Option<Relaxation>,
    #[serde(default)]
    direction: Option<Direction>,
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// A vector as the file wrote it, for messages: `[0, 0, 2]`.
fn show3(a: [f64; 3]) -> String {
    format!("[{}, {}, {}]", a[0], a[1], a[2])
}

/// The direction written at `field`: any non-zero finite vector, returned as a unit vector.
fn unit(field: &str, written: [f64; 3]) -> Result<Vector3<f64>> {
    let v = v3(written);
    let n = v.norm();
    if !(n.is_finite() && n > 1e-12) {
        return Err(Error::invalid(
            field,
            None,
            show3(written),
            "must be a non-zero direction",
        ));
    }
    Ok(v / n)
}

/// Fails unless the unit directions `u` (written as `written` at `field`) and `v` are at least 1 µrad
/// apart.
fn across(
    field: &str,
    written: [f64; 3],
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    other: &str,
) -> Result<()> {
    if u.cross(v).norm() < 1e-6 {
        return Err(Error::invalid(
            field,
            None,
            show3(written),
            format!("must not be parallel to {other}"),
        ));
    }
    Ok(())
}

/// The reference of a point task that gives none: the workpiece x axis projected into the surface plane
/// (unit `normal`), or its y axis where the normal is within about 6° of x (the projection of x shorter
/// than 0.1; then that of y is longer than 0.99).
pub fn default_reference(normal: &Vector3<f64>) -> Vector3<f64> {
    let project = |axis: Vector3<f64>| axis - normal * normal.dot(&axis);
    let x = project(Vector3::x());
    if x.norm() > 0.1 {
        x.normalize()
    } else {
        project(Vector3::y()).normalize()
    }
}

/// The scenario's tasks from their YAML values (`line_of(i)`: the line of task `i`), in the workpiece
/// `frame` with the `defaults`; messages name the file, line and `tasks[i] (name).field`.
pub(super) fn build_tasks(
    raw_tasks: Vec<Value>,
    path: &str,
    line_of: &dyn Fn(usize) -> usize,
    frame: &Frame,
    defaults: &Defaults,
) -> Result<Vec<Task>> {
    let mut tasks = Vec::with_capacity(raw_tasks.len());
    for (i, v) in raw_tasks.into_iter().enumerate() {
        let label = |name: &str| format!("tasks[{i}] ({name})");
        let hint = v
            .get("name")
            .and_then(|n| n.as_str())
            .unwrap_or("unnamed")
            .to_string();
        let rt: RawTask = serde_norway::from_value(v)
            .map_err(|e| Error::parse(path, line_of(i), label(&hint), "", e.to_string()))?;
        let name = rt.name.clone().unwrap_or_else(|| format!("task{i}"));
        let task = build_task(rt, &name, frame, defaults)
            .and_then(|t| t.validate().map(|_| t))
            .map_err(|e| match e {
                Error::InvalidInput {
                    field,
                    value,
                    reason,
                    ..
                } => Error::parse(
                    path,
                    line_of(i),
                    format!("{}.{field}", label(&name)),
                    value,
                    reason,
                ),
                other => Error::parse(path, line_of(i), label(&name), "", other.to_string()),
            })?;
        tasks.push(task);
    }
    Ok(tasks)
}

fn build_task(rt: RawTask, name: &str, frame: &Frame, d: &Defaults) -> Result<Task> {
    let window: Window = rt
        .window_deg
        .or(d.window_deg)
        .unwrap_or(WindowDeg {
            a: [90.0, 90.0],
            b: [0.0, 0.0],
            c: [0.0, 0.0],
        })
        .into();
    let tolerance = rt.tolerance.or(d.tolerance).unwrap_or_default();
    let direction = rt.direction.or(d.direction).unwrap_or_default();
    let need = |field: &str, v: Option<[f64; 3]>| {
        v.ok_or_else(|| {
            Error::invalid(
                field,
                None,
                "missing",
                format!("a {} task needs `{field}`", rt.kind),
            )
        })
    };
    let normal = rt.normal.unwrap_or([0.0, 0.0, 1.0]);
    let only = |allowed: &[&str]| -> Result<()> {
        let given = [
            ("curve", rt.curve.is_some()),
            ("from", rt.from.is_some()),
            ("to", rt.to.is_some()),
            ("at", rt.at.is_some()),
            ("normal", rt.normal.is_some()),
            ("reference", rt.reference.is_some()),
        ];
        for (f, g) in given {
            if g && !allowed.contains(&f) {
                return Err(Error::invalid(
                    f,
                    None,
                    "given",
                    format!("a {} task has no `{f}`", rt.kind),
                ));
            }
        }
        Ok(())
    };
    let kind = match rt.kind.as_str() {
        "contour" => {
            only(&["curve"])?;
            let curve = rt.curve.clone().ok_or_else(|| {
                Error::invalid("curve", None, "missing", "a contour task needs `curve`")
            })?;
            TaskKind::Contour(Contour::placed(curve, frame.clone()))
        }
        "segment" => {
            only(&["from", "to", "normal"])?;
            let (from, to) = (need("from", rt.from)?, need("to", rt.to)?);
            let n = unit("normal", normal)?;
            let d = v3(to) - v3(from);
            if !(d.norm() > 1e-9) {
                return Err(Error::invalid(
                    "to",
                    None,
                    show3(to),
                    "must differ from `from`",
                ));
            }
            across("normal", normal, &n, &d.normalize(), "the segment")?;
            TaskKind::Segment {
                from: frame.to_global(&v3(from)),
                to: frame.to_global(&v3(to)),
                normal: frame.rotate(&n),
            }
        }
        "point" => {
            only(&["at", "normal", "reference"])?;
            let at = need("at", rt.at)?;
            let n = unit("normal", normal)?;
            let reference = match rt.reference {
                Some(written) => {
                    let r = unit("reference", written)?;
                    across("reference", written, &r, &n, "the normal")?;
                    r
                }
                None => default_reference(&n),
            };
            TaskKind::Point {
                at: frame.to_global(&v3(at)),
                normal: frame.rotate(&n),
                reference: frame.rotate(&reference),
            }
        }
        other => {
            return Err(Error::invalid(
                "kind",
                None,
                other,
                "unknown kind; use contour, segment or point",
            ))
        }
    };
    Ok(Task {
        name: name.to_string(),
        kind,
        tolerance,
        window,
        direction,
    })
}

impl Task {
    /// `"contour"`, `"segment"` or `"point"`.
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            TaskKind::Contour(_) => "contour",
            TaskKind::Segment { .. } => "segment",
            TaskKind::Point { .. } => "point",
        }
    }
}
