//! Bindings of `racingline::collision`: the `CollisionModel` class (configuration and certified motion
//! checks, clearance with the closest pair, batch forms on numpy arrays with the GIL released, the
//! planner). Solids come as dicts — `{"name", one of "box": [sx, sy, sz], "cylinder": [r, l],
//! "capsule": [r, l], "sphere": r, "convex": (n, 3), "mesh": {"vertices": (n, 3), "triangles": (m, 3)},
//! "stl": path (with optional "scale"), and "pose": 4x4}` — converted here, nothing else.
//! `CollisionModel.from_scenario` hands out the very model a scenario's plan is checked with (shared,
//! not rebuilt), for the report's solids and clearance plot.

use std::sync::Arc;

use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use racingline::budget::Budget;
use racingline::collision::planner::{plan, PlannerSettings};
use racingline::collision::{
    robot_links, CollisionModel, CollisionSettings, Contact, LinkModel, Mode, Shape, Solid,
    ToolBody,
};
use racingline::kinematics::Joints;

use crate::arrays::{bad, isometry, joint_rows, joints, rows_to_array, to_array44};
use crate::collision_solids::solid;
use crate::errors::CoreError;
use crate::robot::PyRobot;

fn mode(name: &str) -> PyResult<Mode> {
    match name {
        "supporting" => Ok(Mode::Supporting),
        "processing" => Ok(Mode::Processing),
        _ => Err(bad(format!(
            "mode: {name}: must be 'supporting' or 'processing'"
        ))),
    }
}

fn contact<'py>(py: Python<'py>, c: &Contact) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("a", &c.a)?;
    d.set_item("b", &c.b)?;
    d.set_item("distance", c.distance)?;
    Ok(d)
}

/// A robot cell as solids (see `racingline.collision` for the documented wrapper).
#[pyclass(name = "CollisionModel", module = "racingline._core", frozen)]
pub struct PyCollisionModel {
    inner: Arc<CollisionModel>,
    lo: Joints,
    hi: Joints,
}

#[pymethods]
impl PyCollisionModel {
    #[new]
    #[pyo3(signature = (robot, obstacles=None, tool=None, workpiece=None, margin=0.005, allow=None, floor=Some(0.0), links=true))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        robot: &PyRobot,
        obstacles: Option<&Bound<'_, PyList>>,
        tool: Option<&Bound<'_, PyDict>>,
        workpiece: Option<&Bound<'_, PyAny>>,
        margin: f64,
        allow: Option<Vec<(String, String)>>,
        floor: Option<f64>,
        links: bool,
    ) -> PyResult<Self> {
        let r = &robot.inner;
        let obs: Vec<Solid> = match obstacles {
            Some(l) => l
                .iter()
                .enumerate()
                .map(|(i, o)| solid(&o, &format!("obstacles[{i}]")))
                .collect::<PyResult<_>>()?,
            None => Vec::new(),
        };
        let wp = workpiece.map(|w| solid(w, "workpiece")).transpose()?;
        let tool = match tool {
            Some(t) => {
                let f = |k: &str| -> PyResult<Option<f64>> {
                    t.get_item(k)?.map(|v| v.extract()).transpose()
                };
                let length = f("length")?.ok_or_else(|| bad("tool.length: missing".into()))?;
                let radius = f("radius")?.ok_or_else(|| bad("tool.radius: missing".into()))?;
                let mut b = ToolBody::new(length, radius);
                if let Some(tl) = f("tip_length")? {
                    b.tip_length = tl;
                }
                if let Some(m) = t.get_item("mount")? {
                    let a: PyReadonlyArray2<'_, f64> = m.extract()?;
                    b.mount = isometry(a.as_array(), "tool.mount")?;
                }
                Some(b)
            }
            None => None,
        };
        let link_model = if links {
            robot_links(r).map_err(CoreError::from)?
        } else {
            LinkModel::empty()
        };
        let settings = CollisionSettings {
            margin,
            allow: allow.unwrap_or_default(),
            floor,
        };
        let inner = CollisionModel::new(
            r.chain(),
            r.spec().base,
            &link_model,
            tool.as_ref(),
            &obs,
            wp.as_ref(),
            settings,
        )
        .map_err(CoreError::from)?;
        Ok(PyCollisionModel {
            inner: Arc::new(inner),
            lo: r.spec().min,
            hi: r.spec().max,
        })
    }

    /// The collision model of a scenario (YAML text, or a name or path with `text=False`), the one its
    /// plan is checked with; None when the scenario describes no solids (planned unchecked).
    #[staticmethod]
    #[pyo3(signature = (scenario, text=true, source="scenario"))]
    fn from_scenario(scenario: &str, text: bool, source: &str) -> PyResult<Option<Self>> {
        let sc = crate::plan::load_scenario(scenario, text, source)?;
        let spec = sc.cell.robot().spec();
        Ok(sc.collision.as_ref().map(|m| PyCollisionModel {
            inner: m.0.clone(),
            lo: spec.min,
            hi: spec.max,
        }))
    }

    /// The first pair within the margin at `q` as a dict (a, b, distance), or None when free.
    #[pyo3(signature = (q, mode="supporting"))]
    fn check<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArrayDyn<'_, f64>,
        mode: &str,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        let q = joints(&q.as_array(), "q")?;
        let m = self::mode(mode)?;
        self.inner.check(&q, m).map(|c| contact(py, &c)).transpose()
    }

    /// The smallest distance over the checked pairs: dict (distance, a, b).
    #[pyo3(signature = (q, mode="supporting"))]
    fn clearance<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArrayDyn<'_, f64>,
        mode: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let q = joints(&q.as_array(), "q")?;
        let c = self.inner.clearance(&q, self::mode(mode)?);
        contact(
            py,
            &Contact {
                a: c.a,
                b: c.b,
                distance: c.distance,
            },
        )
    }

    /// The certified motion check: dict (free, clearance) or (free=False, fraction, q, a, b, distance).
    #[pyo3(signature = (q0, q1, mode="supporting"))]
    fn check_motion<'py>(
        &self,
        py: Python<'py>,
        q0: PyReadonlyArrayDyn<'_, f64>,
        q1: PyReadonlyArrayDyn<'_, f64>,
        mode: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (a, b) = (joints(&q0.as_array(), "q0")?, joints(&q1.as_array(), "q1")?);
        let m = self::mode(mode)?;
        let d = PyDict::new(py);
        match py.detach(|| self.inner.check_motion(&a, &b, m)) {
            Ok(c) => {
                d.set_item("free", true)?;
                d.set_item("clearance", c)?;
            }
            Err(c) => {
                d.set_item("free", false)?;
                d.set_item("fraction", c.fraction)?;
                d.set_item("q", c.q.to_vec())?;
                d.set_item("a", &c.contact.a)?;
                d.set_item("b", &c.contact.b)?;
                d.set_item("distance", c.contact.distance)?;
            }
        }
        Ok(d)
    }

    /// Collision verdicts of the rows of `qs` (n, 6): True where a pair is within the margin.
    #[pyo3(signature = (qs, mode="supporting"))]
    fn check_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArrayDyn<'_, f64>,
        mode: &str,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let rows = joint_rows(&qs.as_array(), "qs")?;
        let m = self::mode(mode)?;
        let out: Vec<bool> = py.detach(|| {
            rows.iter()
                .map(|q| self.inner.collides(q, m))
                .collect()
        });
        Ok(Array1::from(out).into_pyarray(py))
    }

    /// Clearances of the rows of `qs` (n, 6), m.
    #[pyo3(signature = (qs, mode="supporting"))]
    fn clearance_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArrayDyn<'_, f64>,
        mode: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let rows = joint_rows(&qs.as_array(), "qs")?;
        let m = self::mode(mode)?;
        let out: Vec<f64> = py.detach(|| {
            rows.iter()
                .map(|q| self.inner.clearance(q, m).distance)
                .collect()
        });
        Ok(Array1::from(out).into_pyarray(py))
    }

    /// Certified motion verdicts of the segments `q0s[i] -> q1s[i]`: True where the motion collides.
    #[pyo3(signature = (q0s, q1s, mode="supporting"))]
    fn check_motion_batch<'py>(
        &self,
        py: Python<'py>,
        q0s: PyReadonlyArrayDyn<'_, f64>,
        q1s: PyReadonlyArrayDyn<'_, f64>,
        mode: &str,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let (a, b) = (
            joint_rows(&q0s.as_array(), "q0s")?,
            joint_rows(&q1s.as_array(), "q1s")?,
        );
        if a.len() != b.len() {
            return Err(bad(format!(
                "q0s and q1s: {} and {} rows",
                a.len(),
                b.len()
            )));
        }
        let m = self::mode(mode)?;
        let out: Vec<bool> = py.detach(|| {
            a.iter()
                .zip(&b)
                .map(|(x, y)| self.inner.check_motion(x, y, m).is_err())
                .collect()
        });
        Ok(Array1::from(out).into_pyarray(py))
    }

    /// The bound `sum_j R_j |q1_j - q0_j|` on any point's displacement between two configurations, m.
    fn displacement_bound(
        &self,
        q0: PyReadonlyArrayDyn<'_, f64>,
        q1: PyReadonlyArrayDyn<'_, f64>,
    ) -> PyResult<f64> {
        Ok(self.inner.displacement_bound(
            &joints(&q0.as_array(), "q0")?,
            &joints(&q1.as_array(), "q1")?,
        ))
    }

    /// Every solid at `q` (static first, then moving): list of dicts (name, kind, size or radius/length,
    /// vertices/triangles for meshes, points for hulls, pose 4x4) in the cell frame.
    /// With `moving_only`, only the moving ones (the static ones do not change with `q`).
    #[pyo3(signature = (q, mode="supporting", moving_only=false))]
    fn solids<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArrayDyn<'_, f64>,
        mode: &str,
        moving_only: bool,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let q = joints(&q.as_array(), "q")?;
        let m = self::mode(mode)?;
        let all = self.inner.solids(&q, m);
        let skip = if moving_only {
            all.len() - self.inner.moving_count(m)
        } else {
            0
        };
        all[skip..]
            .iter()
            .map(|s| {
                let d = PyDict::new(py);
                d.set_item("name", &s.name)?;
                d.set_item("kind", s.shape.kind())?;
                match &s.shape {
                    Shape::Box { size } => d.set_item("size", size.to_vec())?,
                    Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                        d.set_item("radius", radius)?;
                        d.set_item("length", length)?;
                    }
                    Shape::Sphere { radius } => d.set_item("radius", radius)?,
                    Shape::Convex { points } => d.set_item(
                        "points",
                        points.iter().map(|p| [p.x, p.y, p.z]).collect::<Vec<_>>(),
                    )?,
                    Shape::Mesh {
                        vertices,
                        triangles,
                    } => {
                        d.set_item(
                            "vertices",
                            vertices.iter().map(|p| [p.x, p.y, p.z]).collect::<Vec<_>>(),
                        )?;
                        d.set_item("triangles", triangles.clone())?;
                    }
                }
                d.set_item("pose", to_array44(py, &s.pose))?;
                Ok(d)
            })
            .collect()
    }

    /// The poses (4x4, cell frame) of every solid of `solids()` at each row of `qs` (n, 6): (n, m, 4, 4).
    #[pyo3(signature = (qs, mode="supporting"))]
    fn poses_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArrayDyn<'_, f64>,
        mode: &str,
    ) -> PyResult<Bound<'py, numpy::PyArray4<f64>>> {
        let rows = joint_rows(&qs.as_array(), "qs")?;
        let m = self::mode(mode)?;
        let poses: Vec<Vec<[[f64; 4]; 4]>> = py.detach(|| {
            rows.iter()
                .map(|q| {
                    let s = self.inner.solids(q, m);
                    s.iter()
                        .map(|x| {
                            let h = x.pose.to_homogeneous();
                            std::array::from_fn(|r| std::array::from_fn(|c| h[(r, c)]))
                        })
                        .collect()
                })
                .collect()
        });
        let k = poses.first().map_or(0, Vec::len);
        let flat: Vec<f64> = poses
            .iter()
            .flatten()
            .flatten()
            .flatten()
            .copied()
            .collect();
        let a = numpy::ndarray::Array4::from_shape_vec((rows.len(), k, 4, 4), flat)
            .expect("every configuration has the same solids");
        Ok(a.into_pyarray(py))
    }

    /// The clearance every check keeps, m.
    #[getter]
    fn margin(&self) -> f64 {
        self.inner.settings().margin
    }

    /// The checked pairs as index pairs into `solids()` (the second None for the floor).
    #[pyo3(signature = (mode="supporting"))]
    fn checked_pairs(&self, mode: &str) -> PyResult<Vec<(usize, Option<usize>)>> {
        Ok(self.inner.checked_pairs(self::mode(mode)?))
    }

    /// The floor height in the robot base frame, or None; and the base pose (4x4).
    fn floor<'py>(&self, py: Python<'py>) -> Option<(f64, Bound<'py, PyArray2<f64>>)> {
        self.inner
            .floor_height()
            .map(|(b, z)| (z, to_array44(py, &b)))
    }

    /// A collision-free path (RRT-Connect): dict (found, waypoints (k, 6), clearance, termination,
    /// iterations, evaluations) or (found=False, reason, termination).
    #[pyo3(signature = (start, goal, mode="supporting", seed=1, time_limit=None, max_iterations=20000))]
    #[allow(clippy::too_many_arguments)]
    fn plan<'py>(
        &self,
        py: Python<'py>,
        start: PyReadonlyArrayDyn<'_, f64>,
        goal: PyReadonlyArrayDyn<'_, f64>,
        mode: &str,
        seed: u64,
        time_limit: Option<f64>,
        max_iterations: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (a, b) = (
            joints(&start.as_array(), "start")?,
            joints(&goal.as_array(), "goal")?,
        );
        let m = self::mode(mode)?;
        let settings = PlannerSettings {
            seed,
            max_iterations,
            ..Default::default()
        };
        let r = py.detach(|| {
            plan(
                &self.inner,
                &a,
                &b,
                &self.lo,
                &self.hi,
                m,
                &settings,
                &Budget::new(time_limit, None),
            )
        });
        let d = PyDict::new(py);
        match r {
            Ok(p) => {
                d.set_item("found", true)?;
                d.set_item("waypoints", rows_to_array(py, &p.waypoints))?;
                d.set_item("clearance", p.clearance)?;
                d.set_item("termination", p.termination.name())?;
                d.set_item("iterations", p.work.iterations)?;
                d.set_item("evaluations", p.work.evaluations)?;
                d.set_item("configuration_checks", p.checks.configurations)?;
                d.set_item("certified_checks", p.checks.certified)?;
                d.set_item("certified_samples", p.checks.certified_samples)?;
                d.set_item("cut_edges", p.checks.cut_edges)?;
            }
            Err(e) => {
                d.set_item("found", false)?;
                d.set_item("reason", e.to_string())?;
                let t = match &e {
                    racingline::collision::planner::PlanFailure::NotFound {
                        termination, ..
                    } => termination.name(),
                    _ => "converged",
                };
                d.set_item("termination", t)?;
            }
        }
        Ok(d)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCollisionModel>()
}
